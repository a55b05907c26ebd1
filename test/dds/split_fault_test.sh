#!/usr/bin/env bash
# The split pipeline loses its ground station mid-flight (SIGKILL) and gets it back: the drone's
# process goes on, the controller's map queries fail and it holds the drone in hover (fail-safe)
# while the ground is gone; a new ground process is started and the pipeline resumes without
# restarting the drone side (key images reach the new ground, the controller flies again).
# Wall clock, two processes over DDS on loopback.
#   split_fault_test.sh DFG_BINARY GRAPH WORK_DIR [GROUND_NODE]  exit 77: nodes or recording missing
# GROUND_NODE: the first ground node of the pipeline, which must have had input on the new
# ground (default sift, the thesis chain's).
set -uo pipefail
dfg=$1; graph=$2; work=$3; first_ground=${4:-sift}
rm -rf "$work"; mkdir -p "$work"; cd "$work"
fail() { echo "FAIL: $*"; kill -9 ${ground:-} ${ground2:-} ${drone:-} 2>/dev/null; exit 1; }
"$dfg" validate "$graph" > validate.txt 2>&1 || { cat validate.txt; echo "SKIP: the pipeline's nodes are not all built"; exit 77; }
"$dfg" bag --help > /dev/null 2>&1 || { echo "SKIP: dfg without MCAP recording"; exit 77; }
"$dfg" run "$graph" --host ground --duration 60 > ground.log 2>&1 & ground=$!
start=$(date +%s.%N)
"$dfg" run "$graph" --host drone --duration 24 --record drone.mcap > drone.log 2>&1 & drone=$!
sleep 6   # the first key images and maps cross within ~3 s
kill -9 $ground; wait $ground 2>/dev/null
killed=$(date +%s.%N)
sleep 6   # no ground: the controller hovers (its first failed query can take ~3 s under ASan)
"$dfg" run "$graph" --host ground --duration 60 > ground2.log 2>&1 & ground2=$!
restarted=$(date +%s.%N)
wait $drone; rc=$?
[ $rc = 0 ] || { tail -30 drone.log; fail "the drone side exited with $rc"; }
for i in $(seq 1 100); do kill -0 $ground2 2>/dev/null || break; sleep 0.1; done
kill -0 $ground2 2>/dev/null && { kill $ground2; fail "the new ground did not end after the drone"; }
grep -q "hover_failsafe" drone.log || { tail -30 drone.log; fail "the controller did not go to its fail-safe hover"; }
grep -Eq "failsafe_(timeout|unavailable)" drone.log || fail "no query fail-safe counted in the drone's metrics"
# The fail-safe begins at the first query after the kill (the segment under way when the ground
# died, e.g. the 1.6 s of baseline motion, is finished as the thesis' controller does).
failsafe=$("$dfg" bag echo drone.mcap controller/state | awk -v k="$killed" '
  { t = substr($1, 2, length($1) - 2) + 0 } t > k && /hover_failsafe/ { printf "%.6f\n", t; exit }')
[ -n "$failsafe" ] || fail "no hover_failsafe state after the kill"
echo "fail-safe $(echo "$failsafe - $killed" | bc) s after the kill"
# commands by phase (log times are wall-clock ns)
"$dfg" bag echo drone.mcap controller/cmd | awk -v k="$failsafe" -v r="$restarted" '
  { t = substr($1, 2, length($1) - 2) + 0 }
  t >= k && t < r { gone++; if ($0 ~ /hover/) gone_hover++ }
  t > r + 3 { back++; if ($0 !~ /hover/) back_moving++ }
  END { printf "ground gone: %d of %d commands hover; ground back: %d of %d commands move\n", gone_hover, gone, back_moving, back
        exit !(gone >= 5 && gone_hover == gone && back_moving > 5) }' || fail "no hover while the ground was gone, or no flight once it was back"
n=$(awk -v node="$first_ground" '$1 == node {print $3}' ground2.log)
[ "${n:-0}" -gt 0 ] || { tail -20 ground2.log; fail "no image reached $first_ground on the new ground"; }
echo "new ground: $n images into $first_ground; PASS"
