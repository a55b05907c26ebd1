#!/usr/bin/env bash
# Two hosts in two network namespaces joined by a veth pair (made here, removed at exit): the
# drone host streams to the ground host over the veth with explicit peers (no loopback, no
# multicast); the link is cut for 3 s mid-run and restored; the stream resumes, nothing crashes.
# Needs root and network namespaces; exits 77 (skipped) with the reason where the machine does
# not allow it.
set -u
dfg=$1
tag=$$
d=dfgd$tag; g=dfgg$tag
work=$(mktemp -d /tmp/dfg_netns_XXXXXX)
cleanup() {
  [ -n "${gpid:-}" ] && kill -9 "$gpid" 2>/dev/null
  [ -n "${dpid:-}" ] && kill -9 "$dpid" 2>/dev/null
  ip netns del "$d" 2>/dev/null
  ip netns del "$g" 2>/dev/null
  [ "${keep:-0}" = 1 ] || rm -rf "$work"
}
trap cleanup EXIT
skip() { echo "SKIP: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root to make network namespaces (ip netns add)"
command -v ip >/dev/null || skip "no 'ip' command (iproute2)"
ip netns add "$d" 2>"$work/err" || skip "cannot make a network namespace here: $(cat "$work/err")"
ip netns add "$g" 2>"$work/err" || skip "cannot make a second network namespace: $(cat "$work/err")"
ip -n "$d" link add vd$tag type veth peer name vg$tag netns "$g" 2>"$work/err" || skip "cannot make a veth pair: $(cat "$work/err")"
ip -n "$d" addr add 10.231.7.1/24 dev vd$tag && ip -n "$d" link set vd$tag up && ip -n "$d" link set lo up
ip -n "$g" addr add 10.231.7.2/24 dev vg$tag && ip -n "$g" link set vg$tag up && ip -n "$g" link set lo up
if command -v ping >/dev/null; then
  ip netns exec "$d" ping -c 1 -W 2 10.231.7.2 >/dev/null 2>&1 || skip "the veth pair does not carry packets here"
fi

cat >"$work/g.yaml" <<YAML
graph: netns_split
hosts:
  drone: {domain: 170, interface: vd$tag, peers: [10.231.7.2], wait_for_peers: 20}
  ground: {domain: 170, interface: vg$tag, peers: [10.231.7.1]}
nodes:
  counter: {type: counter, host: drone, params: {count: 400, rate_hz: 50}}
  print: {type: printer, host: ground, inputs: {in: counter/out}, params: {file: $work/ground.txt}}
YAML

ip netns exec "$g" "$dfg" run "$work/g.yaml" --host ground --duration 60 >"$work/ground.log" 2>&1 &
gpid=$!
ip netns exec "$d" "$dfg" run "$work/g.yaml" --host drone >"$work/drone.log" 2>&1 &
dpid=$!
# wait for the stream to flow, then cut the link for 3 s
for i in $(seq 100); do grep -q "value 40$" "$work/ground.log" 2>/dev/null && break; sleep 0.1; done
sleep 1
ip -n "$d" link set vd$tag down
echo "link down at $(date +%T.%N)"
sleep 3
ip -n "$d" link set vd$tag up
echo "link up at $(date +%T.%N)"
wait $dpid; drc=$?; dpid=
wait $gpid; grc=$?; gpid=
fail() { keep=1; echo "FAIL: $*"; echo "--- drone"; cat "$work/drone.log"; echo "--- ground"; tail -40 "$work/ground.log"; echo "(files in $work)"; exit 1; }
[ $drc -eq 0 ] || fail "drone exited with $drc"
[ $grc -eq 0 ] || fail "ground exited with $grc"
grep -q "sources finished" "$work/drone.log" || fail "the drone did not run to its end"
grep -q "the remote producers have gone" "$work/ground.log" || fail "the ground did not end after the drone"
n=$(wc -l <"$work/ground.txt")
first=$(head -1 "$work/ground.txt" | awk '{print $3}')
last=$(tail -1 "$work/ground.txt" | awk '{print $3}')
sorted=$(awk 'NR>1 && $3<=prev {bad=1} {prev=$3} END {print bad?0:1}' "$work/ground.txt")
echo "ground received $n of 400 values, $first .. $last"
[ "$first" = 0 ] || fail "the first value was $first, not 0"
[ "$last" = 399 ] || fail "the stream did not resume to the end (last value $last)"
[ "$sorted" = 1 ] || fail "values out of order"
# what was written while the link was down beyond the writer's history is lost, and counted
lost=$(grep -o "dds_lost/dfg/counter/out *[0-9]*" "$work/ground.log" | tail -1 | awk '{print $2}')
echo "lost on the link (counted by the ground host): ${lost:-0}"
[ $((n + ${lost:-0})) -eq 400 ] || fail "$n received + ${lost:-0} counted as lost != 400 sent"
[ "$n" -ge 200 ] || fail "only $n values arrived"

# 2. The split thesis pipeline across the namespaces, under the distributed deterministic clock:
#    the same recordings as the graph in one process (skipped when its nodes are not built).
graphs=$(cd "$2/../../graphs" && pwd)
if "$dfg" validate "$graphs/collision_avoidance_split.yaml" >/dev/null 2>&1 && "$dfg" bag --help >/dev/null 2>&1; then
  sed -e "s|^  drone: {}|  drone: {domain: 171, interface: vd$tag, peers: [10.231.7.2], wait_for_peers: 20}|" \
      -e "s|^  ground: {}|  ground: {domain: 171, interface: vg$tag, peers: [10.231.7.1], wait_for_peers: 20}|" \
      "$graphs/collision_avoidance_split.yaml" > "$work/split.yaml"
  grep -q "interface: vd$tag" "$work/split.yaml" || fail "could not set the hosts of the split graph"
  base="--set source.base_dir=$graphs"  # the copy lives in $work: its scene is relative to graphs/
  "$dfg" run "$work/split.yaml" $base --clock deterministic --duration 8 --record "$work/inproc.mcap" --quiet 2>"$work/inproc.log" ||
    fail "in-process run of the split pipeline"
  ip netns exec "$g" "$dfg" run "$work/split.yaml" $base --host ground --clock deterministic --duration 8 \
    --record "$work/ground.mcap" >"$work/pground.log" 2>&1 &
  gpid=$!
  ip netns exec "$d" "$dfg" run "$work/split.yaml" $base --host drone --clock deterministic --duration 8 \
    --record "$work/drone.mcap" >"$work/pdrone.log" 2>&1 &
  dpid=$!
  wait $dpid; drc=$?; dpid=
  wait $gpid; grc=$?; gpid=
  [ $drc -eq 0 ] && [ $grc -eq 0 ] || { tail -20 "$work/pdrone.log" "$work/pground.log"; fail "split pipeline across namespaces: exit $drc / $grc"; }
  for h in drone ground; do
    "$dfg" bag diff "$work/inproc.mcap" "$work/$h.mcap" > "$work/diff-$h.txt"
    grep -q "^0 of [1-9][0-9]* compared channels differ" "$work/diff-$h.txt" || { cat "$work/diff-$h.txt"; fail "split pipeline: host $h differs from the in-process run"; }
  done
  grep -Eq "^  bpa/mesh +same +[1-9]" "$work/diff-ground.txt" || fail "no mesh made across the namespaces"
  echo "split pipeline across the namespaces: $(grep -hE '^  (gate/key_image|map/map|controller/cmd) +same' "$work"/diff-*.txt | awk '{printf "%s %s msgs, ", $1, $3}')identical to one process"
else
  echo "note: the split pipeline part is skipped (its nodes or recording are not built)"
fi
echo PASS
