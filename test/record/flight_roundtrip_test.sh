#!/usr/bin/env bash
# A round trip on the thesis pipeline (graphs/thesis_altitude.yaml): record a simulated flight
# (deterministic clock), replay it with the simulator replaced, and get the same key images,
# point clouds, meshes, map and controller commands as the live run -- every channel identical, compared by
# `dfg bag diff` (stamps and serialized contents). Also: two replays are identical, and the
# comparison does see a difference when one exists (another ball radius).
#   flight_roundtrip_test.sh DFG_BINARY GRAPH WORK_DIR        exit 77: nodes not built
set -uo pipefail
dfg=$1; graph=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
"$dfg" validate "$graph" > "$work/validate.txt" 2>&1 || { cat "$work/validate.txt"; echo "SKIP: the pipeline's nodes are not all built"; exit 77; }
dur=16  # simulated seconds: the first evasion and several map updates
"$dfg" run "$graph" --duration $dur --record "$work/live.mcap" --quiet 2> "$work/live.log" || { tail "$work/live.log"; fail "live run"; }
"$dfg" bag info "$work/live.mcap"
for k in 1 2; do
  "$dfg" replay "$work/live.mcap" "$graph" --replace source --record "$work/replay$k.mcap" --quiet 2> "$work/replay$k.log" ||
    { tail "$work/replay$k.log"; fail "replay $k"; }
done
# the graph's pipeline nodes are those of its include `pipeline` (graphs/pipeline/)
p=pipeline.
topics=${p}gate/key_image,${p}matching.sift/features,${p}matching.matcher/matches,${p}five_point/relative_pose,${p}triangulator/cloud,${p}bpa/dense_cloud,${p}bpa/mesh,${p}map/map,${p}pose/pose,controller/cmd,controller/state
"$dfg" bag diff "$work/live.mcap" "$work/replay1.mcap" --topics $topics || fail "the replay differs from the live run"
"$dfg" bag diff "$work/live.mcap" "$work/replay1.mcap" > "$work/all.txt" || { cat "$work/all.txt"; fail "some channel differs"; }
"$dfg" bag diff "$work/replay1.mcap" "$work/replay2.mcap" > "$work/two.txt" || { cat "$work/two.txt"; fail "two replays differ"; }
# something recorded on every compared channel (an empty comparison proves nothing)
for t in ${topics//,/ }; do
  n=$(grep -E "^  $t " "$work/all.txt" | awk '{print $3}')
  [ "${n:-0}" -gt 0 ] || fail "nothing recorded on $t"
done
# the comparison can fail: a replay with another ball radius changes the meshes onwards
"$dfg" replay "$work/live.mcap" "$graph" --replace source --set ${p}bpa.rho=0.25 --record "$work/other.mcap" --quiet 2> /dev/null || fail "replay with rho 0.25"
"$dfg" bag diff "$work/live.mcap" "$work/other.mcap" --topics ${p}triangulator/cloud,${p}bpa/mesh > "$work/other.txt"; rc=$?
cat "$work/other.txt"
[ $rc = 1 ] || fail "bag diff did not report the changed meshes (exit $rc)"
grep -Eq "${p}triangulator/cloud +same" "$work/other.txt" || fail "the unchanged stage was reported as changed"
grep -Eq "${p}bpa/mesh +DIFFERS" "$work/other.txt" || fail "the changed stage was not reported"
echo "PASS"
