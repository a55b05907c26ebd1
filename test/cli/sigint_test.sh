#!/usr/bin/env bash
# `dfg run` on a graph that never ends: SIGINT must drain, call every node's stop(), print the
# metrics table and exit 0.
set -u
dfg=$1; src=$2
out=$(mktemp)
"$dfg" run "$src/graphs/examples/demo.yaml" --set counter.count=0 >"$out" 2>&1 &
pid=$!
# SIGINT once the graph runs (its first printed value): on a loaded machine the start-up
# itself may take longer than a fixed sleep, and a signal before dfg blocks it kills it.
for i in $(seq 1 200); do grep -q "\[print\] stamp" "$out" && break; sleep 0.1; done
sleep 0.5
kill -INT $pid
wait $pid; rc=$?
cat "$out"
[ $rc -eq 0 ] || { echo "FAIL: exit status $rc"; exit 1; }
grep -q "SIGINT" "$out" || { echo "FAIL: no stop reason"; exit 1; }
grep -q "\[print\] received" "$out" || { echo "FAIL: printer.stop() was not called"; exit 1; }
grep -qE "^counter +counter" "$out" || { echo "FAIL: no metrics table"; exit 1; }
echo PASS
