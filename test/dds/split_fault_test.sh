#!/usr/bin/env bash
# The split pipeline loses its ground station mid-flight (SIGKILL): the drone's process goes
# on, the controller's map queries fail and it holds the drone in hover (fail-safe) until the
# end of the flight; the drone side ends cleanly. Wall clock, two processes over DDS.
#   split_fault_test.sh DFG_BINARY GRAPH WORK_DIR       exit 77: nodes or recording missing
set -uo pipefail
dfg=$1; graph=$2; work=$3
rm -rf "$work"; mkdir -p "$work"; cd "$work"
fail() { echo "FAIL: $*"; kill -9 ${ground:-} ${drone:-} 2>/dev/null; exit 1; }
"$dfg" validate "$graph" > validate.txt 2>&1 || { cat validate.txt; echo "SKIP: the pipeline's nodes are not all built"; exit 77; }
"$dfg" bag --help > /dev/null 2>&1 || { echo "SKIP: dfg without MCAP recording"; exit 77; }
"$dfg" run "$graph" --host ground --duration 30 > ground.log 2>&1 & ground=$!
"$dfg" run "$graph" --host drone --duration 16 --record drone.mcap > drone.log 2>&1 & drone=$!
# the first key images and maps cross within ~3 s; the flight then goes on for 10 s without ground
sleep 6
kill -9 $ground; wait $ground 2>/dev/null
wait $drone; rc=$?
[ $rc = 0 ] || { tail -30 drone.log; fail "the drone side exited with $rc after the ground was killed"; }
grep -q "hover_failsafe" drone.log || { tail -30 drone.log; fail "the controller did not go to its fail-safe hover"; }
grep -Eq "failsafe_[a-z_]+" drone.log || fail "no fail-safe counted in the drone's metrics"
# the last commands (the ground gone for seconds) are all hover
"$dfg" bag echo drone.mcap controller/cmd | tail -10 > last.txt
[ "$(grep -c hover last.txt)" = 10 ] || { cat last.txt; fail "the drone was not held in hover"; }
echo "PASS"
