#!/usr/bin/env bash
# The split pipeline under the distributed deterministic clock gives the in-process results:
# `dfg run GRAPH --clock deterministic` (every node in one process) and
# `dfg launch GRAPH --clock deterministic` (drone and ground processes over DDS, the step
# clock) record identical messages on every channel -- key images, features, clouds, meshes,
# maps (crossing hosts), controller commands (from service calls across hosts).
#   split_deterministic_test.sh DFG_BINARY GRAPH WORK_DIR [DRONE_CHANNELS GROUND_CHANNELS [SECONDS]]
# exit 77: nodes or recording missing. The channels (space-separated node/port) must have been
# compared with messages on each host (default: the thesis chain's).
set -uo pipefail
dfg=$1; graph=$2; work=$3
drone_channels=${4:-gate/key_image controller/cmd}
ground_channels=${5:-bpa/mesh map/map}
dur=${6:-12}
rm -rf "$work"; mkdir -p "$work"; cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$dfg" validate "$graph" > validate.txt 2>&1 || { cat validate.txt; echo "SKIP: the pipeline's nodes are not all built"; exit 77; }
"$dfg" bag --help > /dev/null 2>&1 || { echo "SKIP: dfg without MCAP recording"; exit 77; }
"$dfg" run "$graph" --clock deterministic --duration $dur --record inproc.mcap --quiet 2> inproc.log || { tail inproc.log; fail "in-process run"; }
timeout 240 "$dfg" launch "$graph" --clock deterministic --duration $dur --record split --quiet > launch.log 2>&1 || { tail -30 launch.log; fail "dfg launch"; }
grep -q "step clock: every host is there" launch.log || fail "the hosts did not use the step clock"
for h in drone ground; do
  "$dfg" bag diff inproc.mcap split-$h.mcap | tee diff-$h.txt | grep -v "only in" || true
  grep -q "^0 of [1-9][0-9]* compared channels differ" diff-$h.txt || fail "host $h differs from the in-process run"
done
for t in $drone_channels; do grep -Eq "^  $t +same +[1-9]" diff-drone.txt || fail "nothing compared on $t"; done
for t in $ground_channels; do grep -Eq "^  $t +same +[1-9]" diff-ground.txt || fail "nothing compared on $t"; done
echo "PASS"
