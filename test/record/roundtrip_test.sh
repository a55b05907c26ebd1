#!/usr/bin/env bash
# dfg record / replay / bag with the demo nodes (counter -> scale -> printer):
#  1. record a run; replay it with the counter replaced: the printer writes the same file, twice;
#     into a graph whose replaced node is a placeholder with no inputs; --edges records exactly
#     the outputs it names;
#  2. a recorder killed with SIGKILL leaves a file that `dfg bag info` calls truncated and that
#     replays up to its last complete chunk;
#  3. a corrupt file gives a clear error (exit 1), never a crash.
#   roundtrip_test.sh DFG_BINARY WORK_DIR
set -uo pipefail
dfg=$1; work=$2
rm -rf "$work"; mkdir -p "$work"; cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
cat > g.yaml <<'YAML'
graph: roundtrip
clock: deterministic
nodes:
  counter: {type: counter, params: {count: 500, rate_hz: 50}}
  scale: {type: scale, inputs: {in: counter/out}, params: {factor: 3}}
  print: {type: printer, inputs: {in: scale/out}, params: {every: 0, file: live.txt}}
YAML
"$dfg" record g.yaml run.mcap --quiet || fail "dfg record"
"$dfg" bag info run.mcap > info.txt || fail "bag info"
cat info.txt
grep -Eq "counter/out +dfg::msg::Scalar +500 msgs +50.00 Hz" info.txt || fail "info: counter/out"
grep -q "scale/out" info.txt || fail "info: scale/out"
grep -q truncated info.txt && fail "a complete file reported as truncated"
"$dfg" bag echo run.mcap counter/out --count 2 | grep -q "seq 2" || fail "bag echo"
for k in 1 2; do
  "$dfg" replay run.mcap g.yaml --replace counter --set print.file=replay$k.txt --quiet || fail "replay $k"
done
[ "$(wc -l < live.txt)" = 500 ] || fail "live run wrote $(wc -l < live.txt) lines"
cmp live.txt replay1.txt || fail "replay differs from the live run"
cmp replay1.txt replay2.txt || fail "two replays differ"
# the scale replaced too: the printer is fed straight from the file
"$dfg" replay run.mcap g.yaml --replace counter,scale --set print.file=replay3.txt --quiet || fail "replay 3"
cmp live.txt replay3.txt || fail "replay of scale/out differs"
# unknown node, missing channel: clear errors
"$dfg" replay run.mcap g.yaml --replace nobody --quiet 2> err.txt && fail "replaced an unknown node"
grep -q "no node 'nobody'" err.txt || fail "error text: $(cat err.txt)"
# a placeholder for the replaced node needs no inputs: the graph is checked after the replacement
cat > placeholder.yaml <<'YAML'
graph: placeholder
clock: deterministic
nodes:
  scale: {type: scale}
  print: {type: printer, inputs: {in: scale/out}, params: {every: 0, file: placeholder.txt}}
YAML
# Under the sanitize stage LeakSanitizer's own tracer crashes at this process's exit ("Tracer
# caught signal 11", no leak or other report; 2 of 2 runs, google/sanitizers#1353): leak
# detection is off for this one command (ASan and UBSan stay on) until the cause is found.
LSAN_OPTIONS=${LSAN_OPTIONS:+$LSAN_OPTIONS:}detect_leaks=0 \
  "$dfg" replay run.mcap placeholder.yaml --replace scale --quiet 2> perr.txt || fail "replay into a placeholder: $(cat perr.txt)"
cmp live.txt placeholder.txt || fail "the placeholder's replay differs from the live run"
"$dfg" validate placeholder.yaml > pval.txt 2>&1 && fail "a placeholder validated without --replace"
grep -q "input 'in' .* of node 'scale' (scale) is not connected" pval.txt || fail "placeholder error: $(cat pval.txt)"

# 1b. --edges records exactly the outputs named, in whatever order they are named
cat > three.yaml <<'YAML'
graph: three
clock: deterministic
nodes:
  counter: {type: counter, params: {count: 20, rate_hz: 50}}
  scale: {type: scale, inputs: {in: counter/out}, params: {factor: 3}}
  again: {type: scale, inputs: {in: scale/out}, params: {factor: 2}}
  print: {type: printer, inputs: {in: again/out}, params: {every: 0}}
YAML
for edges in counter/out scale/out scale/out,counter/out counter/out,scale/out again/out,counter/out; do
  "$dfg" record three.yaml edges.mcap --edges "$edges" --quiet || fail "record --edges $edges"
  got=$("$dfg" bag info edges.mcap | grep -oE "(counter|scale|again)/out" | sort -u | paste -sd,)
  want=$(echo "$edges" | tr ',' '\n' | sort | paste -sd,)
  [ "$got" = "$want" ] || fail "--edges $edges recorded $got"
done

# 2. SIGKILL mid-run (wall clock, slow counter, large images would be better; scalars suffice
#    with small chunks: the writer flushes a chunk every 1 MiB, so run long enough)
cat > slow.yaml <<'YAML'
graph: slow
clock: wall
nodes:
  counter: {type: counter, params: {count: 1000000, rate_hz: 20000}}
  scale: {type: scale, inputs: {in: counter/out}, params: {factor: 3}}
  print: {type: printer, inputs: {in: scale/out}, params: {every: 0}}
YAML
"$dfg" record slow.yaml killed.mcap --compression none --quiet &
pid=$!
for i in $(seq 1 100); do
  sleep 0.1
  [ -f killed.mcap ] && [ "$(stat -c %s killed.mcap)" -gt 3000000 ] && break
done
kill -9 $pid; wait $pid 2>/dev/null
"$dfg" bag info killed.mcap > kinfo.txt || fail "bag info on a truncated file"
cat kinfo.txt
grep -q "(truncated)" kinfo.txt || fail "info does not say truncated"
n=$(grep -E "counter/out" kinfo.txt | awk '{print $3}')
[ "${n:-0}" -gt 10000 ] || fail "only ${n:-0} messages survived"
"$dfg" replay killed.mcap g.yaml --replace counter --set print.file=killed.txt --quiet 2> kerr.txt || fail "replay of a truncated file"
grep -q truncated kerr.txt || fail "replay does not warn about truncation"
[ "$(wc -l < killed.txt)" = "$n" ] || fail "replayed $(wc -l < killed.txt) of $n messages"

# 3. corrupt files
echo "not an mcap" > junk.mcap
"$dfg" bag info junk.mcap 2> jerr.txt; rc=$?
[ $rc = 1 ] || fail "bag info on junk: exit $rc"
grep -q "not an MCAP file" jerr.txt || fail "junk error: $(cat jerr.txt)"
python3 - <<'PY'
d = bytearray(open("run.mcap", "rb").read())
for i in range(len(d) // 3, len(d) // 3 + 64): d[i] ^= 0xA5
open("corrupt.mcap", "wb").write(d)
PY
"$dfg" replay corrupt.mcap g.yaml --replace counter --set print.file=c.txt --quiet 2> cerr.txt; rc=$?
[ $rc -le 1 ] || fail "replay of a corrupt file: exit $rc (crash?)"
grep -qi "corrupt" cerr.txt || fail "corrupt error: $(cat cerr.txt)"
"$dfg" bag echo corrupt.mcap counter/out > /dev/null 2> cerr2.txt; rc=$?
[ $rc -le 1 ] || fail "echo of a corrupt file: exit $rc (crash?)"
echo "PASS"
