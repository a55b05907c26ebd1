#!/usr/bin/env bash
# The command line of the DDS transport: `dfg launch` (host prefixes, clean end, a failing host
# leaves the others running or, with --stop-on-failure, stops them, --restart), `dfg topic
# list|echo|hz` on a running split graph, and the ROS 2 mirror topics of a ros2_compatible host.
set -u
dfg=$1
. "$(dirname "$0")/test_lib.sh"
test_work dfg_cli_dds

cat >"$work/split.yaml" <<YAML
graph: split
hosts:
  drone: {domain: 181, wait_for_peers: 20}
  ground: {domain: 181}
nodes:
  counter: {type: counter, host: drone, params: {count: 100, rate_hz: 50}}
  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {every: 25}}
YAML

echo "== launch: both hosts, prefixed logs, both end by themselves"
"$dfg" launch "$work/split.yaml" >"$work/launch.out" 2>&1; rc=$?
[ $rc -eq 0 ] || { cat "$work/launch.out"; fail "launch exited with $rc"; }
grep -q "^\[ground\] .*\[print\] received 100 values" "$work/launch.out" || { cat "$work/launch.out"; fail "no prefixed ground log with 100 values"; }
grep -q "^\[drone\] split host drone: sources finished" "$work/launch.out" || fail "no prefixed drone summary"
grep -q "^\[launch\] host ground: exited with status 0" "$work/launch.out" || fail "no exit report"

echo "== launch: a ground killed for good leaves the drone running, which says so; Ctrl-C ends it"
cat >"$work/loop.yaml" <<YAML
graph: loop
hosts:
  drone: {domain: 183, wait_for_peers: 20}
  ground: {domain: 183}
nodes:
  counter: {type: counter, host: drone, params: {count: 0, rate_hz: 50}}
  scale: {type: scale, host: ground, inputs: {in: counter/out}, params: {factor: 2}}
  print: {type: printer, host: drone, inputs: {in: scale/out}, params: {every: 25}}
YAML
"$dfg" launch "$work/loop.yaml" >"$work/gone.out" 2>&1 &
lp=$!; pids+=($lp)
for i in $(seq 150); do grep -q "^\[drone\] .*\[print\] stamp" "$work/gone.out" && break; sleep 0.1; done
grep -q "^\[drone\] .*\[print\] stamp" "$work/gone.out" || { cat "$work/gone.out"; fail "the drone got nothing back from the ground"; }
gp=$(grep -o "host ground: pid [0-9]*" "$work/gone.out" | head -1 | awk '{print $4}')
[ -n "$gp" ] || fail "no ground pid"
kill -9 "$gp"
for i in $(seq 150); do grep -q "^\[drone\] .*the remote producers have gone" "$work/gone.out" && break; sleep 0.1; done
grep -q "^\[drone\] .*the remote producers have gone: this host runs on with its own sources" "$work/gone.out" || { cat "$work/gone.out"; fail "the drone did not report that it runs on without the ground"; }
grep -q "host ground failed: the other hosts run on" "$work/gone.out" || { cat "$work/gone.out"; fail "no report that the other hosts run on"; }
sleep 1
kill -0 $lp 2>/dev/null || { cat "$work/gone.out"; fail "launch ended after the ground failed"; }
grep -q "stopping every host\|host drone: exited\|this host is done" "$work/gone.out" && { cat "$work/gone.out"; fail "the drone was stopped because the ground failed"; }
kill -INT $lp
for i in $(seq 150); do kill -0 $lp 2>/dev/null || break; sleep 0.1; done
kill -0 $lp 2>/dev/null && fail "launch still running 15 s after a Ctrl-C"
wait $lp; rc=$?
[ $rc -eq 137 ] || { cat "$work/gone.out"; fail "launch exited with $rc, not the ground's 137"; }
grep -q "^\[drone\] loop host drone: SIGINT" "$work/gone.out" || { cat "$work/gone.out"; fail "the drone did not run until the Ctrl-C"; }

echo "== launch --stop-on-failure: a host that fails stops the others"
"$dfg" launch "$work/split.yaml" --stop-on-failure --set counter.count=0 --set print.file=/nonexistent/dir/x.txt >"$work/fail.out" 2>&1 &
lp=$!; pids+=($lp)
for i in $(seq 150); do kill -0 $lp 2>/dev/null || break; sleep 0.1; done
kill -0 $lp 2>/dev/null && fail "launch still running 15 s after a host failed"
wait $lp; rc=$?
[ $rc -ne 0 ] || fail "launch exited 0 although a host failed"
grep -q "host ground failed: stopping every host" "$work/fail.out" || { cat "$work/fail.out"; fail "no stop after the failure"; }
grep -q "^\[launch\] host drone: exited with status 0" "$work/fail.out" || { cat "$work/fail.out"; fail "the drone was not stopped cleanly"; }

echo "== launch --restart: a killed ground process comes back, the drone runs on"
"$dfg" launch "$work/split.yaml" --set counter.count=250 --set print.every=1 --restart ground >"$work/restart.out" 2>&1 &
lp=$!; pids+=($lp)
for i in $(seq 100); do grep -q "value 24" "$work/restart.out" && break; sleep 0.1; done
gp=$(grep -o "host ground: pid [0-9]*" "$work/restart.out" | head -1 | awk '{print $4}')
[ -n "$gp" ] || fail "no ground pid"
kill -9 "$gp"
wait $lp; rc=$?
[ $rc -eq 0 ] || { cat "$work/restart.out"; fail "launch --restart exited with $rc"; }
grep -q "restarting host ground (1 of 3)" "$work/restart.out" || { cat "$work/restart.out"; fail "ground was not restarted"; }
grep -q "^\[ground\] .*value 249" "$work/restart.out" || { cat "$work/restart.out"; fail "the restarted ground did not get the end of the stream"; }
[ "$(grep -c 'host drone: pid' "$work/restart.out")" = 1 ] || fail "the drone was restarted"

echo "== launch --restart-delay: the ground comes back after the delay; a Ctrl-C while it waits ends all"
"$dfg" launch "$work/split.yaml" --set counter.count=0 --restart ground --restart-delay 3 >"$work/delay.out" 2>&1 &
lp=$!; pids+=($lp)
for i in $(seq 100); do grep -q "host ground: pid" "$work/delay.out" && break; sleep 0.1; done
gp=$(grep -o "host ground: pid [0-9]*" "$work/delay.out" | head -1 | awk '{print $4}')
[ -n "$gp" ] || { cat "$work/delay.out"; fail "no ground pid"; }
kill -9 "$gp"
sleep 1.5
grep -q "restarting host ground (1 of 3) in 3 s" "$work/delay.out" || { cat "$work/delay.out"; fail "no delayed restart announced"; }
[ "$(grep -c 'host ground: pid' "$work/delay.out")" = 1 ] || { cat "$work/delay.out"; fail "ground restarted before its delay"; }
for i in $(seq 60); do [ "$(grep -c 'host ground: pid' "$work/delay.out")" = 2 ] && break; sleep 0.1; done
[ "$(grep -c 'host ground: pid' "$work/delay.out")" = 2 ] || { cat "$work/delay.out"; fail "ground not restarted after its delay"; }
gp=$(grep -o "host ground: pid [0-9]*" "$work/delay.out" | tail -1 | awk '{print $4}')
kill -9 "$gp"; sleep 0.5
kill -INT $lp
for i in $(seq 100); do kill -0 $lp 2>/dev/null || break; sleep 0.1; done
kill -0 $lp 2>/dev/null && fail "launch still running 10 s after a Ctrl-C while a restart was pending"
wait $lp
[ "$(grep -c 'host ground: pid' "$work/delay.out")" = 2 ] || { cat "$work/delay.out"; fail "ground restarted after the Ctrl-C"; }

echo "== topic list / echo / hz on a running graph, with ROS 2 mirrors"
cat >"$work/ros.yaml" <<YAML
graph: ros
hosts:
  drone: {domain: 182, ros2_compatible: true, wait_for_peers: 20}
  ground: {domain: 182}
nodes:
  counter: {type: counter, host: drone, params: {count: 0, rate_hz: 50}}
  src: {type: all_types_source, host: drone, params: {count: 100000, rate_hz: 10}}
  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {every: 0}}
  sink: {type: all_types_sink, host: ground, inputs: {pose: src/pose}}
YAML
"$dfg" launch "$work/ros.yaml" >"$work/ros.out" 2>&1 &
lp=$!; pids+=($lp)
for i in $(seq 100); do grep -q "ground: pid" "$work/ros.out" && break; sleep 0.1; done
sleep 2
"$dfg" topic list --graph "$work/ros.yaml" >"$work/list.out" 2>&1 || { cat "$work/list.out"; fail "topic list failed"; }
cat "$work/list.out"
grep -qE "^dfg/counter/out +dfg::msg::Scalar +dfg.msg.Scalar +1 +1 +dfg:ros:drone" "$work/list.out" || fail "topic list: no dfg/counter/out line"
grep -qE "^rt/dfg/src/image +sensor_msgs::msg::dds_::Image_ " "$work/list.out" || fail "topic list: no ROS 2 image mirror"
grep -qE "^rt/dfg/src/pose +geometry_msgs::msg::dds_::PoseStamped_ " "$work/list.out" || fail "topic list: no ROS 2 pose mirror"
grep -qE "^rt/dfg/src/point_cloud +sensor_msgs::msg::dds_::PointCloud2_ " "$work/list.out" || fail "topic list: no ROS 2 cloud mirror"
"$dfg" topic echo dfg/counter/out --graph "$work/ros.yaml" --count 3 >"$work/echo.out" 2>&1 || fail "topic echo failed"
cat "$work/echo.out"
[ "$(grep -c 'value' "$work/echo.out")" = 3 ] || fail "topic echo did not print 3 samples"
"$dfg" topic echo rt/dfg/src/pose --graph "$work/ros.yaml" --count 2 >"$work/echo_ros.out" 2>&1 || fail "topic echo (ROS 2) failed"
cat "$work/echo_ros.out"
[ "$(grep -c 'geometry_msgs/PoseStamped' "$work/echo_ros.out")" = 2 ] || fail "topic echo of the ROS 2 mirror"
"$dfg" topic hz dfg/counter/out --graph "$work/ros.yaml" --duration 3.2 --window 1 >"$work/hz.out" 2>&1 || fail "topic hz failed"
cat "$work/hz.out"
rate=$(grep -o "average rate [0-9.]*" "$work/hz.out" | tail -1 | awk '{print $3}')
[ -n "$rate" ] || fail "topic hz printed no rate"
awk -v r="$rate" 'BEGIN {exit !(r > 40 && r < 60)}' || fail "topic hz measured $rate Hz for a 50 Hz counter"
"$dfg" topic echo dfg/no/such --graph "$work/ros.yaml" --duration 1 >"$work/none.out" 2>&1 && fail "echo of a missing topic succeeded"
kill -INT $lp
wait $lp; rc=$?
[ $rc -eq 0 ] || { tail -30 "$work/ros.out"; fail "launch after SIGINT exited with $rc"; }
grep -q "SIGINT: stopping every host" "$work/ros.out" || fail "launch did not report the SIGINT"
grep -q "^\[drone\] ros host drone: SIGINT" "$work/ros.out" || { tail -30 "$work/ros.out"; fail "the drone did not drain on SIGINT"; }

echo "== nothing is left behind: no participant, no topic after the processes ended"
"$dfg" topic list --graph "$work/ros.yaml" >"$work/after.out" 2>&1
grep -q "no topics found on domain 182" "$work/after.out" || { cat "$work/after.out"; fail "topics left after exit"; }
echo PASS
