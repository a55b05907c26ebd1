#!/usr/bin/env bash
# Node faults in the real pipeline (docs/reliability.md "Node faults"). A test node,
# fault_relay_map (test/plugins/fault_nodes.cpp), is spliced between the map and the query
# server, where a fault starves the collision checks of new maps, and fails on purpose:
#
#   throw     graphs/thesis_altitude.yaml (the thesis chain: a map about once a second, so that a
#             few lost maps make it old), deterministic clock: with on_error: drop the
#             node's failing messages are counted and dropped, the graph runs on, and the
#             controller hovers on its map-age fail-safe while no new map arrives; with
#             on_error: stop on the node the run ends with an error that names it.
#   hang      the same graph on the wall clock, the relay blocks 9 s in one callback: its
#             watchdog (1 s in the graph file) reports it by name, the controller holds the
#             drone (fail-safe hover) and flies on once maps come again. (The map is older than
#             the controller's 3 s limit for the last 6 s of the hang, longer than the 4.2 s
#             the autonomous controller may go without a query; see segfault.)
#   segfault  graphs/collision_avoidance_split.yaml under `dfg launch --restart ground`: the
#             ground process dies of SIGSEGV in the relay's callback, dfg launch starts it
#             again 6 s later, the drone process keeps running and hovers while its queries
#             fail, and the pipeline resumes with the new ground; the new ground's map is empty
#             and no forward command comes until a check finds clouds in it. (The autonomous controller
#             asks the map only at its decisions and while it moves horizontally: after a hold
#             (1 s) and a baseline cycle (4 x 0.4 m / 0.5 m/s = 3.2 s) it asks again, so a ground
#             down for 6 s is asked at least once; restarted at once, the ground could be back
#             before the drone asked, and there would be nothing to see.)
#
#   node_fault_test.sh DFG_BINARY FAULT_PLUGIN_DIR REPO WORK_DIR CASE     exit 77: skipped
set -uo pipefail
dfg=$1; plugins=$2; repo=$3; work=$4; case=$5
rm -rf "$work"; mkdir -p "$work"; cd "$work"
export DFG_PLUGIN_PATH="$plugins${DFG_PLUGIN_PATH:+:$DFG_PLUGIN_PATH}"
fail() { echo "FAIL: $*"; exit 1; }
py() { /usr/bin/python3 "$@"; }

# faulty_graph SOURCE DIR FAULT_PARAMS [HOST] [LINE]: DIR/graph.yaml, SOURCE with the relay on the
# map -> query edge (LINE: one more setting of the relay). Where SOURCE includes the pipeline
# subgraph (graphs/pipeline/, include id `pipeline`), that edge is in DIR's copy of the subgraph,
# and the relay is named pipeline.fault there. Sets $fault to the relay's node id.
faulty_graph() {
  local src=$1 dir=$2 params=$3 host=${4:-} line=${5:-}
  local edge="map: {from: map/map, queue: 1, policy: drop_oldest}"
  mkdir -p "$dir"
  cp "$src" "$dir/graph.yaml"
  local into="$dir/graph.yaml"
  fault=fault
  if ! grep -q "$edge" "$src"; then
    grep -q "^  pipeline:$" "$src" && grep -q "include: pipeline/collision_avoidance.yaml" "$src" ||
      fail "$src: no map -> query edge to splice into"
    cp -r "$repo/graphs/pipeline" "$dir/pipeline"
    into="$dir/pipeline/collision_avoidance.yaml"
    fault=pipeline.fault
    grep -q "$edge" "$into" || fail "$into: no map -> query edge to splice into"
  fi
  sed -i "s|$edge|map: {from: fault/out, queue: 1, policy: drop_oldest}|" "$into"
  {
    echo "  fault:"
    [ -n "$host" ] && echo "    host: $host"
    echo "    type: fault_relay_map"
    echo "    inputs: {in: {from: map/map, queue: 4, policy: drop_oldest}}"
    echo "    params: {$params}"
    echo "    watchdog: 1.0"
    [ -n "$line" ] && echo "    $line"
  } >> "$into"
  # scenes are found relative to the graph file's folder
  ln -sfn "$repo/graphs/scenes" "$dir/scenes"
  "$dfg" validate "$dir/graph.yaml" > validate.txt 2>&1 || { cat validate.txt; echo "SKIP: the pipeline's nodes or the fault plugin are not built"; exit 77; }
}

# metric FILE NODE FIELD|counters.NAME: one number from `dfg run --metrics` JSON (0 if absent)
metric() {
  py - "$@" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
node = next((n for n in j["nodes"] if n["id"] == sys.argv[2]), None)
v = node
for k in sys.argv[3].split("."):
    v = v.get(k, 0) if isinstance(v, dict) else 0
print(v if v is not None else 0)
EOF
}

case "$case" in
throw)
  faulty_graph "$repo/graphs/thesis_altitude.yaml" throw "fault: throw, after: 3, count: 8"
  "$dfg" run throw/graph.yaml --quiet --duration 30 --metrics throw.json > throw.log 2>&1
  rc=$?
  [ $rc = 0 ] || { tail -30 throw.log; fail "on_error: drop, a throwing node: the run exited with $rc"; }
  errors=$(metric throw.json "$fault" errors)
  [ "$errors" = 8 ] || { tail -30 throw.log; fail "expected 8 errors counted on node '$fault', got $errors"; }
  passed=$(metric throw.json "$fault" counters.passed)
  [ "$passed" -gt 3 ] || fail "the relay passed $passed maps: it did not recover after its 8 failures"
  map_age=$(metric throw.json controller counters.failsafe_map_age)
  [ "$map_age" -ge 1 ] || { tail -30 throw.log; fail "the controller never hovered on an old map while the relay failed"; }
  echo "on_error: drop: 8 errors counted on '$fault', $passed maps passed, $map_age map-age fail-safes"
  # the same fault with on_error: stop on the node: the run ends, the error names the node
  faulty_graph "$repo/graphs/thesis_altitude.yaml" throw_stop "fault: throw, after: 3, count: 8" "" "on_error: stop"
  "$dfg" run throw_stop/graph.yaml --quiet --duration 30 --metrics stop.json > stop.log 2>&1
  rc=$?
  [ $rc != 0 ] || fail "on_error: stop: a throwing node did not end the run"
  grep -q "fault" stop.log && grep -q "fault injected on message 4" stop.log ||
    { tail -20 stop.log; fail "on_error: stop: the error does not name the node and its message"; }
  [ "$(py -c "import json; print(json.load(open('stop.json'))['ok'])")" = False ] || fail "stop.json does not say the run failed"
  echo "on_error: stop: exit $rc, $(grep -m1 'fault injected' stop.log | sed 's/^.*\] //')"
  echo PASS
  ;;
hang)
  faulty_graph "$repo/graphs/thesis_altitude.yaml" hang "fault: hang, after: 3, hang_s: 9.0"
  "$dfg" run hang/graph.yaml --clock wall --duration 28 --metrics hang.json > hang.log 2>&1
  rc=$?
  [ $rc = 0 ] || { tail -30 hang.log; fail "a hanging node: the run exited with $rc"; }
  grep -q "watchdog: node '$fault' (fault_relay_map) has been in process(in)" hang.log ||
    { grep -i watchdog hang.log; tail -20 hang.log; fail "the watchdog did not report node '$fault' by name"; }
  expired=$(metric hang.json "$fault" counters.watchdog_expired)
  [ "$expired" -ge 1 ] || fail "watchdog_expired not counted on '$fault'"
  # the controller's fail-safe hover while the relay hung (between the start of the hang and
  # the watchdog's "returned after" line): on the map's age, or, on a machine too loaded to
  # keep the pose within its deadline (seen under ASan), on the late pose, which it checks first
  held=$(py - hang.log <<'EOF2'
import re, sys
def t(line):
    # the log line's stamp, not necessarily at its start: another library's unterminated output
    # may precede it (Debian's liboctomap prints "Writing N nodes to output stream..." on
    # stderr when its own copy of the binary writer runs: seen in the -O1 sanitizer build)
    m = re.search(r"\[(\d+):(\d+):(\d+\.\d+)\] \[", line)
    return int(m[1]) * 3600 + int(m[2]) * 60 + float(m[3]) if m else None
lines = open(sys.argv[1]).read().splitlines()
end = next(((t(l), float(re.search(r"returned after ([0-9.]+) s", l)[1])) for l in lines
            if "watchdog: process(in) returned after" in l), None)
if end is None:
    print("none"); sys.exit()
t_end, hung = end
causes = [l.split("hover_failsafe: ", 1)[1] for l in lines if "[controller] hover_failsafe:" in l
          and t(l) is not None and t_end - hung <= t(l) <= t_end]
print(causes[0] if causes else "none")
EOF2
)
  [ "$held" != none ] || { grep -E "controller|hover|watchdog" hang.log | tail -20; fail "the controller did not hold the drone while the map node hung"; }
  map_age=$(metric hang.json controller counters.failsafe_map_age)
  passed=$(metric hang.json "$fault" counters.passed)
  [ "$passed" -gt 4 ] || fail "no map passed after the hang ($passed in all)"
  echo "hang: watchdog reported '$fault' ($expired), held during the hang ($held), $map_age map-age fail-safes, $passed maps passed; PASS"
  ;;
segfault)
  "$dfg" bag --help > /dev/null 2>&1 || { echo "SKIP: dfg without MCAP recording"; exit 77; }
  faulty_graph "$repo/graphs/collision_avoidance_split.yaml" split \
    "fault: segfault, after: 3, once_file: $work/segfaulted" ground
  "$dfg" launch split/graph.yaml --restart ground --restart-delay 6 --set source.duration=30 --record rec \
    > launch.log 2>&1
  rc=$?
  [ $rc = 0 ] || { tail -40 launch.log; fail "dfg launch --restart ground exited with $rc"; }
  [ -f segfaulted ] || fail "the relay never reached its fault"
  grep -q "segfaulting on purpose" launch.log || { tail -40 launch.log; fail "no segfault in the log"; }
  # SIGSEGV kills the process; in the sanitize stage UBSan (halt_on_error) reports the store
  # through a null pointer first, or ASan the SEGV, and the process aborts or exits with status 1
  grep -q "host ground: killed by signal 11" launch.log ||
    { grep -Eq "AddressSanitizer: SEGV|runtime error: store to null pointer" launch.log &&
      grep -Eq "host ground: (killed by signal 6|exited with status)" launch.log; } ||
    { grep "host ground" launch.log; fail "dfg launch did not report the ground's SIGSEGV"; }
  grep -q "restarting host ground (1 of 3) in 6 s" launch.log || { tail -40 launch.log; fail "ground was not restarted"; }
  [ "$(grep -c 'host drone: pid' launch.log)" = 1 ] || fail "the drone was restarted"
  # the fail-safe of a query that failed (no reply, or no server), not of an old or empty map
  grep -Eq "hover_failsafe: map query .*(got no reply|unavailable)" launch.log ||
    { grep '^\[drone\]' launch.log | tail -20; fail "the controller did not go to its fail-safe hover while its queries failed"; }
  # the drone flew on once the new ground answered: commands that move after the restart
  restarted=$(grep -m1 -n "restarting host ground" launch.log | cut -d: -f1)
  [ -f rec-drone.mcap ] || fail "no drone recording"
  moving=$("$dfg" bag echo rec-drone.mcap controller/cmd | tail -60 | grep -vc hover)
  [ "$moving" -gt 5 ] || fail "the drone did not fly on after the ground came back ($moving moving commands at the end)"
  # The restarted ground's map is empty: what lies ahead is unknown, never free. No forward
  # command from a check that found the map emptied by itself until a check finds clouds again.
  "$dfg" bag echo rec-drone.mcap controller/check > checks.txt
  "$dfg" bag echo rec-drone.mcap controller/cmd > cmds.txt
  lost=$(py - checks.txt cmds.txt <<'EOF3'
import re, sys
events = []
for line in open(sys.argv[1]):
    t = float(re.search(r"stamp ([0-9.]+) s", line).group(1))
    events.append((t, 0, "map empty" in line))
for line in open(sys.argv[2]):
    t = float(re.search(r"stamp ([0-9.]+) s", line).group(1))
    events.append((t, 1, float(re.search(r"v \(([-0-9.]+) ", line).group(1))))
held, lost, seen_clouds = 0, False, False
for t, kind, value in sorted(events):
    if kind == 0:
        if value and seen_clouds and not lost:
            lost = True
            held += 1
        elif not value:
            lost, seen_clouds = False, True
    elif lost and value > 0:
        print(f"forward command {value} m/s at {t:.3f} with the map emptied by the restart")
        sys.exit(1)
print(held)
EOF3
) || fail "$lost"
  echo "segfault: ground restarted (log line $restarted), the drone hovered, $lost time(s) on the restarted ground's empty map with no forward command, then $moving of the last 60 commands move; PASS"
  ;;
*) fail "unknown case '$case'" ;;
esac
