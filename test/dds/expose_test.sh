#!/usr/bin/env bash
# Host-local outputs on DDS for inspection: `dfg run --expose node/port` and the graph's
# `expose:`, seen by `dfg topic echo|hz`; an output that crosses hosts is not written twice; an
# output that is on no topic gets a "no writer" message that says which outputs are on DDS.
set -u
dfg=$1
. "$(dirname "$0")/test_lib.sh"
test_work dfg_expose

echo "== --expose on a graph without hosts (the default DDS domain)"
cat >"$work/local.yaml" <<YAML
graph: local
nodes:
  expose_probe: {type: counter, params: {count: 0, rate_hz: 50}}
  print: {type: printer, inputs: {in: expose_probe/out}, params: {every: 0}}
YAML
"$dfg" run "$work/local.yaml" --expose nope/out --duration 1 >"$work/bad.out" 2>&1 && fail "--expose of a missing node ran"
grep -q "<command line>: --expose 'nope/out': no node 'nope' in the graph" "$work/bad.out" || { cat "$work/bad.out"; fail "no error for --expose nope/out"; }
"$dfg" run "$work/local.yaml" --expose expose_probe/out >"$work/local.out" 2>&1 &
lp=$!; pids+=($lp)
wait_for "$work/local.out" "exposes dfg/expose_probe/out (dfg.msg.Scalar) for inspection"
"$dfg" topic echo dfg/expose_probe/out --count 3 >"$work/echo.out" 2>&1 || { cat "$work/echo.out"; fail "topic echo of the exposed output failed"; }
[ "$(grep -c 'value' "$work/echo.out")" = 3 ] || { cat "$work/echo.out"; fail "topic echo did not print 3 samples"; }
kill -INT $lp; wait $lp || { cat "$work/local.out"; fail "the run ended badly after SIGINT"; }

echo "== the graph's expose: on one host; an output not exposed is explained"
cat >"$work/solo.yaml" <<YAML
graph: solo
hosts:
  solo: {domain: 187}
expose: [counter/out]
nodes:
  counter: {type: counter, host: solo, params: {count: 0, rate_hz: 50}}
  twice: {type: scale, host: solo, inputs: {in: counter/out}, params: {factor: 2}}
  print: {type: printer, host: solo, inputs: {in: twice/out}, params: {every: 0}}
YAML
"$dfg" run "$work/solo.yaml" --host solo >"$work/solo.out" 2>&1 &
sp=$!; pids+=($sp)
wait_for "$work/solo.out" "exposes dfg/counter/out"
"$dfg" topic hz dfg/counter/out --graph "$work/solo.yaml" --duration 3.2 --window 1 >"$work/hz.out" 2>&1 || { cat "$work/hz.out"; fail "topic hz failed"; }
rate=$(grep -o "average rate [0-9.]*" "$work/hz.out" | tail -1 | awk '{print $3}')
[ -n "$rate" ] || { cat "$work/hz.out"; fail "topic hz printed no rate"; }
awk -v r="$rate" 'BEGIN {exit !(r > 40 && r < 60)}' || fail "topic hz measured $rate Hz for a 50 Hz counter"
"$dfg" topic echo dfg/twice/out --graph "$work/solo.yaml" --duration 1 >"$work/none.out" 2>&1 && fail "echo of an output not exposed succeeded"
grep -q "only the edges that cross hosts and the outputs exposed with \`dfg run --expose node/port\` or the graph's \`expose:\` are on DDS" "$work/none.out" || { cat "$work/none.out"; fail "the 'no writer' message does not say what is on DDS"; }
kill -INT $sp; wait $sp || { cat "$work/solo.out"; fail "the solo host ended badly after SIGINT"; }

echo "== an exposed output that crosses hosts is written once, by the link"
cat >"$work/split.yaml" <<YAML
graph: split
hosts:
  drone: {domain: 188, wait_for_peers: 20}
  ground: {domain: 188}
expose: [counter/out, print2/out]
nodes:
  counter: {type: counter, host: drone, params: {count: 100, rate_hz: 50}}
  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {every: 25}}
  print2: {type: scale, host: ground, inputs: {in: counter/out}}
YAML
"$dfg" launch "$work/split.yaml" >"$work/launch.out" 2>&1 || { cat "$work/launch.out"; fail "launch failed"; }
grep -q "^\[drone\] .*not exposed here: counter/out: on DDS already (it crosses to host 'ground')" "$work/launch.out" || { cat "$work/launch.out"; fail "the drone did not leave the crossing output to its link"; }
grep -q "^\[ground\] .*exposes dfg/print2/out" "$work/launch.out" || { cat "$work/launch.out"; fail "the ground did not expose its own output"; }
grep -q "^\[ground\] .*not exposed here: counter/out: node 'counter' runs on host 'drone'" "$work/launch.out" || { cat "$work/launch.out"; fail "the ground did not leave the drone's output to the drone"; }
grep -q "^\[ground\] .*\[print\] received 100 values" "$work/launch.out" || { cat "$work/launch.out"; fail "the ground did not receive the 100 values"; }
echo PASS
