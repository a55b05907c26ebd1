#!/usr/bin/env bash
# Recording a split graph: `dfg launch --record` makes each host record its own nodes' outputs;
# replaying the drone's recording on the ground station (every drone node replaced, one process,
# deterministic clock) reproduces the ground side's outputs of the live run, message by message:
# features, matches, relative poses, clouds and meshes identical (stamps and contents). The live
# ground host may stop before the drone's last key image reaches it, so its channels may be a
# prefix of the replay's (--prefix). The map is compared by the clouds it integrated: it crops
# around the drone's latest pose when a cloud arrives, which on the wall clock depends on timing
# (its cell counts differed by a few percent in a sanitizer build). 20 s of flight: under ASan on
# 2 cores the simulator falls behind real time and a 12 s run once gave only 2 key images.
#   split_roundtrip_test.sh DFG_BINARY GRAPH WORK_DIR        exit 77: nodes or DDS missing
set -uo pipefail
dfg=$1; graph=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$dfg" validate "$graph" > validate.txt 2>&1 || { cat validate.txt; echo "SKIP: the pipeline's nodes are not all built"; exit 77; }
"$dfg" launch --help > /dev/null 2>&1 || { echo "SKIP: dfg without the DDS transport"; exit 77; }
timeout 120 "$dfg" launch "$graph" --duration 20 --record flight --quiet > launch.log 2>&1 || { tail -20 launch.log; fail "dfg launch"; }
[ -f flight-drone.mcap ] && [ -f flight-ground.mcap ] || fail "no per-host recordings: $(ls)"
"$dfg" bag info flight-drone.mcap | tee drone-info.txt
"$dfg" bag info flight-ground.mcap | tee ground-info.txt
grep -q "host: *drone" drone-info.txt || fail "the drone file does not say its host"
grep -q "gate/key_image" drone-info.txt || fail "the drone recorded no key images"
grep -q "sift/features" drone-info.txt && fail "the drone recorded a ground node's output"
grep -q "source/image" ground-info.txt && fail "the ground recorded a drone node's output"
drone_nodes=source,pose,gate,controller,log
"$dfg" replay flight-drone.mcap "$graph" --replace $drone_nodes --record ground-replay.mcap --quiet 2> replay.log ||
  { tail replay.log; fail "replay of the drone recording"; }
stages=sift/features,matcher/matches,five_point/relative_pose,triangulator/cloud,bpa/dense_cloud,bpa/mesh
"$dfg" bag diff flight-ground.mcap ground-replay.mcap --topics $stages --prefix | tee diff.txt || fail "the ground's outputs differ"
n=$(grep -E "^  bpa/mesh " diff.txt | awk '{print $7}')
[ "${n:-0}" -ge 5 ] || fail "only ${n:-0} meshes compared"
# the map: the same clouds integrated into each map message (its cells depend on the crop around
# the drone's latest pose at a cloud's arrival, which on the wall clock follows timing)
clouds() { "$dfg" bag echo "$1" map/map | sed -E 's/.*seq ([0-9]+) .* ([0-9]+) clouds.*/\1 \2/'; }
live=$(clouds flight-ground.mcap)
replayed=$(clouds ground-replay.mcap | head -n "$(echo "$live" | wc -l)")
[ -n "$live" ] && [ "$live" = "$replayed" ] || { diff <(echo "$live") <(echo "$replayed"); fail "the maps integrated other clouds"; }
echo "PASS"
