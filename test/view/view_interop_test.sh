#!/usr/bin/env bash
# The live view and the view recording, read by Foxglove's own JavaScript libraries:
#  1. `dfg run --view` on a simulated flight (wall clock): a client made of @foxglove/ws-protocol
#     subscribes to every channel and decodes every message with @foxglove/rosmsg2-serialization
#     from the advertised schema; the camera is a 640x360 JPEG, clouds and the map have points,
#     the poses chain to `world`, every topic of tools/view/dfg_layout.json is there (check.js).
#  2. A client that subscribes to everything and then never reads: messages are dropped for it
#     (counted), and the deterministic run's recording equals one without the view (dfg bag
#     diff: every channel, stamps and contents).
#  3. `--record F --profile view`, read with @mcap/core: the same checks, and at most 1.5 MB per
#     simulated second; `dfg bag info` reads it, `dfg replay` says why it cannot replay it.
#  4. `dfg replay RAW --record F --profile view`: a raw recording made into a view recording.
#  5. The main graph (the depth-filter pipeline) recorded with the view profile: its cloud, the
#     map and the poses pass the same checks, and the layout's topics are there (steps 1-4 run
#     GRAPH, the thesis chain, whose key images carry matches to draw).
#   view_interop_test.sh DFG_BINARY GRAPH SOURCE_DIR WORK_DIR MAIN_GRAPH
# Exits 77 (ctest: skipped) when node/npm are missing or the packages cannot be installed.
set -uo pipefail
dfg=$1; graph=$2; src=$3; work=$4; main=$5
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$work"
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "SKIP: node and npm are not installed (apt-get install nodejs npm)"; exit 77
fi
for g in "$graph" "$main"; do
  "$dfg" validate "$g" > "$work/validate.txt" 2>&1 || { cat "$work/validate.txt"; echo "SKIP: the pipeline's nodes are not all built"; exit 77; }
done
npmdir="$work/npm"
packages=(@foxglove/ws-protocol @foxglove/rosmsg @foxglove/rosmsg2-serialization @mcap/core fzstd ws)
missing=0
for p in "${packages[@]}"; do [ -f "$npmdir/node_modules/$p/package.json" ] || missing=1; done
if [ $missing = 1 ]; then
  mkdir -p "$npmdir"
  [ -f "$npmdir/package.json" ] || echo '{"name":"dfg-view-interop","private":true}' > "$npmdir/package.json"
  if ! (cd "$npmdir" && timeout 300 npm install --no-audit --no-fund --loglevel=error "${packages[@]}" >"$npmdir/install.log" 2>&1); then
    echo "SKIP: npm could not install the Foxglove packages (no network?); see $npmdir/install.log"
    tail -5 "$npmdir/install.log" || true
    exit 77
  fi
fi
export NODE_PATH="$npmdir/node_modules"

# The view's URL from dfg's log ("view: ws://127.0.0.1:PORT ..."), waiting for it.
url_of() {
  for _ in $(seq 1 200); do
    u=$(grep -o "ws://127.0.0.1:[0-9]*" "$1" | head -1)
    [ -n "$u" ] && { echo "$u"; return 0; }
    sleep 0.1
  done
  return 1
}

echo "== 1. live view"
"$dfg" run "$graph" --view 0 --clock wall --duration 12 --quiet > "$work/live.log" 2>&1 &
pid=$!
url=$(url_of "$work/live.log") || { kill $pid; cat "$work/live.log"; fail "no view address in the log"; }
node "$src/view_client.js" "$url" 9 "$work/live.json" || fail "client"
wait $pid || { tail "$work/live.log"; fail "the viewed run failed"; }
grep "^view:" "$work/live.log"
node "$src/check.js" "$work/live.json" live "$src/../../tools/view/dfg_layout.json" || { cat "$work/live.json" | head -80; fail "live view"; }

echo "== 2. a client that never reads"
"$dfg" run "$graph" --duration 20 --record "$work/plain.mcap" --quiet 2> "$work/plain.log" || fail "plain run"
"$dfg" run "$graph" --duration 20 --record "$work/viewed.mcap" --view 0 --view-wait 30 --quiet > "$work/viewed.log" 2>&1 &
pid=$!
url=$(url_of "$work/viewed.log") || { kill $pid; cat "$work/viewed.log"; fail "no view address"; }
node "$src/view_client.js" "$url" 60 "$work/stalled.json" --no-read &
client=$!
wait $pid || { tail "$work/viewed.log"; kill $client; fail "the run with a stalled client failed"; }
kill $client 2>/dev/null; wait $client 2>/dev/null
grep "^view:" "$work/viewed.log"
grep -q "^view: 1 clients" "$work/viewed.log" || fail "the stalled client did not connect"
# it did stall: messages were dropped for it (the run's view holds about 1 MB/s; the socket
# buffers and the server's 2 MB per client fill within 20 simulated seconds)
grep -Eq "^view: .* [1-9][0-9]* dropped for slow clients" "$work/viewed.log" || fail "nothing was dropped for the stalled client"
"$dfg" bag diff "$work/plain.mcap" "$work/viewed.mcap" > "$work/diff.txt" || { cat "$work/diff.txt"; fail "a stalled view client changed the run's outputs"; }
grep -Eq "pipeline.map/map +same" "$work/diff.txt" || { cat "$work/diff.txt"; fail "the map was not compared"; }

echo "== 3. view recording"
"$dfg" run "$graph" --duration 8 --record "$work/view.mcap" --profile view --quiet 2> "$work/rec.log" || { tail "$work/rec.log"; fail "view recording"; }
grep "recorded" "$work/rec.log"
node "$src/view_mcap.js" "$work/view.mcap" "$work/rec.json" || fail "reading the view recording"
node "$src/check.js" "$work/rec.json" recording || fail "view recording"
bytes=$(stat -c %s "$work/view.mcap")
echo "view recording: $bytes bytes for 8 simulated seconds"
[ "$bytes" -le $((8 * 1500000)) ] || fail "more than 1.5 MB per second"
"$dfg" bag info "$work/view.mcap" > "$work/info.txt" || { cat "$work/info.txt"; fail "dfg bag info on a view recording"; }
"$dfg" replay "$work/view.mcap" "$graph" --replace source --quiet > "$work/replay.txt" 2>&1 && fail "dfg replay took a view recording"
grep -q "is a view recording" "$work/replay.txt" || { cat "$work/replay.txt"; fail "dfg replay's error does not say why"; }

echo "== 4. a raw recording made into a view recording (dfg replay --profile view)"
"$dfg" replay "$work/plain.mcap" "$graph" --replace source --record "$work/fromraw.mcap" --profile view --quiet 2> "$work/fromraw.log" || { tail "$work/fromraw.log"; fail "replay --profile view"; }
node "$src/view_mcap.js" "$work/fromraw.mcap" "$work/fromraw.json" || fail "reading the replayed view recording"
node "$src/check.js" "$work/fromraw.json" recording || fail "replayed view recording"

echo "== 5. the main graph's view recording"
"$dfg" run "$main" --duration 8 --record "$work/main.mcap" --profile view --quiet 2> "$work/main.log" || { tail "$work/main.log"; fail "main graph view recording"; }
node "$src/view_mcap.js" "$work/main.mcap" "$work/main.json" || fail "reading the main graph's view recording"
node "$src/check.js" "$work/main.json" recording "$src/../../tools/view/dfg_layout.json" || fail "main graph view recording"
grep -q '"/pipeline.depth/cloud"' "$work/main.json" || fail "the main graph's recording has no depth-filter cloud"
echo "PASS"
