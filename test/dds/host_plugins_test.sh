#!/usr/bin/env bash
# A host loads the plugins of its own nodes only: `dfg run --host ground` starts though a drone
# node's type exists nowhere on the ground, and it opens no plugin but the one its node needs
# (LD_DEBUG=files lists what the dynamic linker opened). The edges crossing to it still carry.
set -u
dfg=$1
demo_plugin=$2
. "$(dirname "$0")/test_lib.sh"
test_work dfg_host_plugins

# The ground's plugin folder: the demo plugin under the name of the one type the ground runs.
mkdir "$work/plugins"
cp "$demo_plugin" "$work/plugins/libdfg_printer.so"

cat >"$work/alarm.yaml" <<YAML
graph: alarm
hosts:
  drone: {domain: 186, wait_for_peers: 20}
  ground: {domain: 186}
nodes:
  counter: {type: counter, host: drone, params: {count: 100, rate_hz: 50}}
  alarm: {type: obstacle_alarm, host: drone, inputs: {in: counter/out}}
  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {every: 25}}
YAML

echo "== the whole graph, and the drone, need obstacle_alarm"
"$dfg" validate "$work/alarm.yaml" >"$work/check.out" 2>&1 && fail "validate passed without obstacle_alarm"
grep -q "unknown node type 'obstacle_alarm'" "$work/check.out" || { cat "$work/check.out"; fail "validate did not name the type"; }
"$dfg" run "$work/alarm.yaml" --host drone --duration 1 >"$work/drone_alarm.out" 2>&1 && fail "the drone ran without obstacle_alarm"
grep -q "unknown node type 'obstacle_alarm'" "$work/drone_alarm.out" || { cat "$work/drone_alarm.out"; fail "the drone did not name the type"; }

"$dfg" validate "$work/alarm.yaml" --host ground >"$work/check_ground.out" 2>&1 || { cat "$work/check_ground.out"; fail "validate --host ground needed the drone's node type"; }
grep -q ": ok (3 nodes, 2 edges" "$work/check_ground.out" || { cat "$work/check_ground.out"; fail "validate --host ground: no ok line"; }

echo "== the ground runs without it"
"$dfg" run "$work/alarm.yaml" --host ground --duration 1 >"$work/ground_alarm.out" 2>&1 || { cat "$work/ground_alarm.out"; fail "the ground needed the drone's node type"; }
grep -q "alarm host ground: duration" "$work/ground_alarm.out" || { cat "$work/ground_alarm.out"; fail "the ground did not run for its duration"; }

echo "== a split run: the ground opens its own plugin only, and receives every value"
cat >"$work/split.yaml" <<YAML
graph: split
hosts:
  drone: {domain: 186, wait_for_peers: 20}
  ground: {domain: 186}
nodes:
  counter: {type: counter, host: drone, params: {count: 100, rate_hz: 50}}
  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {every: 25}}
YAML
DFG_PLUGIN_PATH="$work/plugins" LD_DEBUG=files LD_DEBUG_OUTPUT="$work/ld" \
  "$dfg" run "$work/split.yaml" --host ground >"$work/ground.out" 2>&1 &
gp=$!; pids+=($gp)
"$dfg" run "$work/split.yaml" --host drone >"$work/drone.out" 2>&1 || { cat "$work/drone.out"; fail "the drone failed"; }
for i in $(seq 150); do kill -0 $gp 2>/dev/null || break; sleep 0.1; done
kill -0 $gp 2>/dev/null && { cat "$work/ground.out"; fail "the ground still runs 15 s after the drone ended"; }
wait $gp || { cat "$work/ground.out"; fail "the ground failed"; }
grep -q "\[print\] received 100 values" "$work/ground.out" || { cat "$work/ground.out"; fail "the ground did not receive the 100 values"; }
opened=$(cat "$work"/ld.* | grep -o "calling init: [^ ]*/libdfg_[a-z0-9_]*\.so" | awk '{print $3}' |
         grep -v -E "/libdfg_(dds|msg_dds|record)\.so$" | sort -u)
echo "plugins the ground opened: $opened"
[ "$opened" = "$work/plugins/libdfg_printer.so" ] || fail "the ground opened other plugins than its own: $opened"
echo "== the two ends of a crossing edge disagree: each host checks its own, DDS tells the other's"
cat >"$work/mismatch.yaml" <<YAML
graph: mismatch
hosts:
  drone: {domain: 186, wait_for_peers: 20}
  ground: {domain: 186}
nodes:
  counter: {type: counter, host: drone, params: {count: 0, rate_hz: 20}}
  sink: {type: all_types_sink, host: ground, inputs: {pose: counter/out}}
YAML
"$dfg" validate "$work/mismatch.yaml" >"$work/mm_check.out" 2>&1 && fail "validate passed a Scalar output into a Pose input"
grep -q "takes dfg.msg.Pose, but 'counter/out' emits dfg.msg.Scalar" "$work/mm_check.out" || { cat "$work/mm_check.out"; fail "validate did not name both types"; }
# The ground first, and the drone once the ground's reader is up; each ends on its own
# (--duration), so a late discovery fails the test instead of hanging it.
"$dfg" run "$work/mismatch.yaml" --host ground --duration 40 >"$work/mm_ground.out" 2>&1 &
gp=$!; pids+=($gp)
wait_for "$work/mm_ground.out" "host 'ground' on DDS domain"
"$dfg" run "$work/mismatch.yaml" --host drone --duration 30 >"$work/mm_drone.out" 2>&1 && { cat "$work/mm_drone.out"; fail "the drone ran with a reader of another type"; }
grep -q "edge counter/out -> sink/pose (topic dfg/counter/out): this host (drone) writes dfg.msg.Scalar, but a reader on another host reads dfg.msg.Pose" "$work/mm_drone.out" || { cat "$work/mm_drone.out"; fail "the drone did not name the other end's type"; }
wait_for "$work/mm_ground.out" "this host (ground) reads dfg.msg.Pose, but a writer on another host writes dfg.msg.Scalar"
grep -q "edge counter/out -> sink/pose (topic dfg/counter/out): this host (ground) reads dfg.msg.Pose" "$work/mm_ground.out" || { cat "$work/mm_ground.out"; fail "the ground did not name the edge"; }
kill -INT $gp; wait $gp
grep -q "dds_type_mismatch/dfg/counter/out" "$work/mm_ground.out" || { cat "$work/mm_ground.out"; fail "the ground did not count the mismatch"; }
echo PASS
