#!/usr/bin/env bash
# Runs every fuzzer of a DFG_FUZZ build for a bounded time on its seed corpus and fails on any
# crash, leak, timeout, out-of-memory or sanitizer report. Prints, per target, the executions,
# executions per second, coverage (libFuzzer's cov: edges and ft: features) and corpus size.
#
#   fuzz/run.sh [build dir (build-fuzz)] [seconds per target (60)] [targets...]
#
# Environment: JOBS (fuzzers run side by side, default: number of cores). New inputs go to
# <build dir>/fuzz/work/<target>/ (the seeds in fuzz/corpus/ are only read); a crashing input is
# written to <build dir>/fuzz/artifacts/ and named in the output (reproduce: <fuzzer> <file>).
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build-fuzz}
seconds=${2:-60}
shift $(( $# >= 2 ? 2 : $# ))
JOBS=${JOBS:-$(nproc)}
bin="$build/fuzz"
[ -d "$bin" ] || { echo "no $bin: build with -DDFG_FUZZ=ON and --target fuzz_all first" >&2; exit 2; }

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$bin"/fuzz_*; do
    t=$(basename "$f"); t=${t#fuzz_}
    [ "$t" = dds_seeds ] && continue
    [ -x "$f" ] && targets+=("$t")
  done
fi

mkdir -p "$bin/work" "$bin/artifacts" "$bin/logs"
run_one() {  # run_one <target>
  local t=$1 seeds="$here/corpus/$1" work="$bin/work/$1" opts=()
  mkdir -p "$work"
  [ -f "$here/$t.dict" ] && opts+=("-dict=$here/$t.dict")
  [ -f "$here/$t.options" ] && read -r -a extra < "$here/$t.options" && opts+=("${extra[@]}")
  # -timeout: one input running longer than this is a finding (a hang); -rss_limit_mb likewise.
  # detect_leaks: LeakSanitizer at exit of every input that allocated (libFuzzer's default).
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin/fuzz_$t" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2560 -print_final_stats=1 \
    -artifact_prefix="$bin/artifacts/$t-" "${opts[@]}" "$work" "$seeds" > "$bin/logs/$t.log" 2>&1
  echo $? > "$bin/logs/$t.rc"
}

echo "== fuzzing ${#targets[@]} targets for ${seconds} s each, $JOBS at a time (logs in $bin/logs/)"
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$JOBS" ]; then wait -n; running=$((running - 1)); fi
done
wait

status=0
printf '%-18s %12s %9s %7s %7s %7s %10s %s\n' target executions exec/s cov ft corpus seeds result
for t in "${targets[@]}"; do
  log="$bin/logs/$t.log"; rc=$(cat "$bin/logs/$t.rc" 2>/dev/null || echo 99)
  execs=$(awk '/stat::number_of_executed_units:/ {print $2}' "$log")
  rate=$(awk '/stat::average_exec_per_sec:/ {print $2}' "$log")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last"); ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\/[0-9]*[a-zA-Z]*\).*/\1/p' <<<"$last")
  nseeds=$(find "$here/corpus/$t" -type f 2>/dev/null | wc -l)
  result=ok
  if [ "$rc" != 0 ]; then
    result="FAILED (exit $rc)"; status=1
  fi
  printf '%-18s %12s %9s %7s %7s %7s %10s %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$nseeds" "$result"
done
if [ "$status" != 0 ]; then
  for t in "${targets[@]}"; do
    [ "$(cat "$bin/logs/$t.rc")" = 0 ] && continue
    echo "== $t: last lines of $bin/logs/$t.log"
    grep -E 'ERROR|SUMMARY|runtime error|Test unit written|==[0-9]+==' "$bin/logs/$t.log" | head -20
    tail -5 "$bin/logs/$t.log"
  done
fi
exit $status
