# Sourced by the DDS command-line tests: `test_work NAME` makes $work (removed at exit unless a
# test failed), `pids+=(PID)` are killed at exit, `fail MESSAGE` ends the test keeping $work,
# `wait_for FILE PATTERN` waits up to 15 s for a line in a log.
pids=()
test_work() {
  work=$(mktemp -d "/tmp/$1_XXXXXX")
  trap 'for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; [ "${keep:-0}" = 1 ] || rm -rf "$work"' EXIT
}
fail() { keep=1; echo "FAIL: $*"; echo "(files in $work)"; exit 1; }
wait_for() {
  for i in $(seq 150); do grep -q "$2" "$1" && return 0; sleep 0.1; done
  cat "$1"; fail "no '$2' in $1"
}
