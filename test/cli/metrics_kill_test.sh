#!/usr/bin/env bash
# `dfg run --metrics` on a graph that never ends, SIGKILLed (no chance to write at exit) after
# the first periodic write: the file must be the last complete metrics, a JSON document with
# the run's outcome and every node's figures, not an empty or truncated file.
set -u
dfg=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
m=$work/metrics.json
"$dfg" run "$src/graphs/examples/demo.yaml" --set counter.count=0 --quiet --metrics "$m" \
  --metrics-every 0.2 >"$work/log.txt" 2>&1 &
pid=$!
# the first periodic write: the file exists and is not empty (on a loaded machine the start-up
# alone may take seconds)
for i in $(seq 1 300); do [ -s "$m" ] && break; sleep 0.1; done
sleep 0.5  # a few more periodic writes: the kill may land during one
kill -KILL $pid
wait $pid 2>/dev/null
cat "$work/log.txt"
[ -s "$m" ] || { echo "FAIL: no metrics in $m after SIGKILL ($(stat -c %s "$m" 2>/dev/null || echo no) bytes)"; exit 1; }
python3 - "$m" <<'PY' || exit 1
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)  # a truncated file fails here
for k in ("graph", "ok", "stop_reason", "wall_seconds", "nodes"):
    assert k in d, f"FAIL: no '{k}' in the metrics"
assert d["graph"] == "demo", d["graph"]
assert d["stop_reason"] == "running", d["stop_reason"]
nodes = {n["id"]: n for n in d["nodes"]}
assert set(nodes) == {"counter", "double", "slow", "add", "total", "monitor", "print"}, sorted(nodes)
for n in nodes.values():
    for k in ("type", "callbacks", "errors", "time_ns", "inputs", "outputs", "counters"):
        assert k in n, f"FAIL: node {n['id']} has no '{k}'"
published = nodes["counter"]["outputs"][0]["published"]
received = nodes["double"]["inputs"][0]["received"]
assert published > 0 and received > 0, f"FAIL: nothing counted yet ({published}, {received})"
print(f"metrics after SIGKILL: counter published {published}, double received {received}")
PY
ls "$work" | grep -q "metrics.json.tmp" && { echo "note: a temporary file was left (killed mid-write)"; }
echo PASS
