#!/usr/bin/env bash
# Set up a fresh Debian 12 machine, build dfg, and run it.
#
#   tools/bootstrap.sh demo      install packages, build, run the main graph (a simulated flight)
#   tools/bootstrap.sh test      install packages, build, run every test (what CI runs)
#   tools/bootstrap.sh sanitize  build under AddressSanitizer + UBSan and run the unit tests
#   tools/bootstrap.sh fuzz      build the libFuzzer targets (clang) and run each for a bounded time
#   tools/bootstrap.sh tsan      build under ThreadSanitizer and run the executor, DDS and view tests
#                                and the renderer's and the depth filter's thread tests
#   tools/bootstrap.sh build     install packages and build only
#
# Environment: BUILD_DIR (default build), JOBS (default: number of cores), DFG_DATA (real data,
# default ../shared/data; tests that need it skip when it is absent), FUZZ_SECONDS (per fuzz
# target, default 60).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-demo}
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format
  libopencv-dev libeigen3-dev liboctomap-dev libcgal-dev libgmp-dev libmpfr-dev
  cyclonedds-dev cyclonedds-tools libddsc0debian openssl
  libyaml-cpp-dev libvalijson-dev libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev libzstd-dev libwebsocketpp-dev libasio-dev
  libavcodec-dev libavutil-dev libswscale-dev ffmpeg
  python3 python3-matplotlib python3-numpy python3-zstandard python3-pytest iproute2
)
# Only for `fuzz`: clang with libFuzzer and the sanitizer runtimes; llvm-symbolizer (llvm-14)
# for readable stack traces.
FUZZ_PACKAGES=(clang libclang-rt-14-dev llvm-14)

install_packages() {  # install_packages [extra packages...]
  local missing=()
  for p in "${PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  echo "== installing ${#missing[@]} Debian packages: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The sanitizer and fuzz builds are CI's, not a user's: line tables only (-g1) keep the stack
# traces' function names and lines and halve their compile time (an ASan compile of the ball
# pivoting mesher: 81 s with -g, 42 s with -g1, on the project's 2-core VM), and -O1, the level
# the sanitizers' documentation asks for at least, compiles in 0.6x the time of -O2 (the ASan
# build: 14:07 against 22:37 on 2 cores; its tests 657 s against 587 s, 2026-12-25).
SANITIZER_FLAGS=(-DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG")

build() {  # build <dir> [cmake args...]
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
  cmake --build "$dir" -j "$JOBS"
}

case "$mode" in
  build)
    install_packages
    build "$BUILD_DIR"
    ;;
  demo)
    install_packages
    build "$BUILD_DIR"
    main_graph=graphs/collision_avoidance.yaml
    [ -f "$main_graph" ] || main_graph=graphs/examples/demo.yaml
    echo "== running $main_graph"
    "$BUILD_DIR/bin/dfg" run "$main_graph"
    ;;
  test)
    install_packages
    build "$BUILD_DIR"
    echo "== running the tests (ctest; slow evaluations are in the 'slow' label and benchmarks)"
    (cd "$BUILD_DIR" && ctest --output-on-failure -j "$JOBS" -LE "slow|netns")
    # Debian's interpreter: the python3-* packages above are installed for it (python3 on PATH
    # may be another, e.g. pyenv's). Exit code 5 is pytest's "no tests collected": a fail here.
    echo "== running the evaluation tools' tests (pytest)"
    rc=0
    DFG_BIN="$(realpath "$BUILD_DIR")/bin/dfg" /usr/bin/python3 -m pytest -q -p no:cacheprovider tools/eval/tests || rc=$?
    if [ "$rc" -eq 5 ]; then
      echo "error: pytest collected no tests in tools/eval/tests" >&2
      exit 1
    fi
    [ "$rc" -eq 0 ] || exit "$rc"
    ;;
  sanitize)
    install_packages
    # Benchmarks are not needed under the sanitizers; plugins and tests are built with them.
    # Optimized (-O1, SANITIZER_FLAGS) so the vision tests on real images stay fast enough.
    build "${BUILD_DIR}-asan" -DDFG_SANITIZE=ON -DDFG_BUILD_BENCHMARKS=OFF "${SANITIZER_FLAGS[@]}"
    echo "== running the unit and framework tests under AddressSanitizer + UBSan"
    # LeakSanitizer's own tracer (the helper that stops the world at exit to scan for leaks)
    # crashes now and then ("Tracer caught signal 11 ... LeakSanitizer has encountered a fatal
    # error"; google/sanitizers#1353, open), which fails a test that did nothing wrong: seen once
    # in a dfg process's exit during the multi-process DDS tests. Only then, and only for the
    # failed tests, one rerun; a leak report, an ASan or UBSan error, or any other failure fails
    # the stage at once.
    (cd "${BUILD_DIR}-asan" && export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 &&
       log=$(mktemp) &&
       if ctest --output-on-failure -j "$JOBS" -LE "slow|netns|install" --timeout 900 2>&1 | tee "$log"; [ "${PIPESTATUS[0]}" = 0 ]; then
         rm -f "$log"
       elif grep -q "LeakSanitizer has encountered a fatal error" "$log" &&
            ! grep -Eq "ERROR: (AddressSanitizer|LeakSanitizer): |runtime error: " "$log"; then
         rm -f "$log"
         echo "== LeakSanitizer's tracer crashed (no sanitizer report): rerunning the failed tests once"
         ctest --output-on-failure --rerun-failed --timeout 900
       else
         rm -f "$log"
         exit 1
       fi)
    ;;
  fuzz)
    install_packages "${FUZZ_PACKAGES[@]}"
    # Only what the fuzzers reach: the framework, DDS codecs, record, and the nodes they feed.
    cmake -S . -B "${BUILD_DIR}-fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DDFG_FUZZ=ON "${SANITIZER_FLAGS[@]}" \
      -DDFG_BUILD_TESTS=OFF -DDFG_BUILD_BENCHMARKS=OFF \
      -DDFG_NODES="demo;drone_source;pose_integrator;key_image_gate;sift"
    cmake --build "${BUILD_DIR}-fuzz" -j "$JOBS" --target fuzz_all
    echo "== fuzzing (any crash, leak, hang or sanitizer report fails; fuzz/README.md)"
    JOBS=$JOBS fuzz/run.sh "${BUILD_DIR}-fuzz" "${FUZZ_SECONDS:-60}"
    ;;
  tsan)
    install_packages
    # The framework (executor), the DDS transport, the demo nodes and their tests, and the two
    # pieces of drone code that run threads of their own (the renderer, the depth filter).
    cmake -S . -B "${BUILD_DIR}-tsan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDFG_TSAN=ON \
      -DDFG_BUILD_BENCHMARKS=OFF "-DDFG_NODES=demo;depth_filter" "${SANITIZER_FLAGS[@]}"
    cmake --build "${BUILD_DIR}-tsan" -j "$JOBS" --target test_framework test_dds_codec \
      test_dds_transport test_lib_view dfg_cli dfg_ddstest dfg_demo dfg_bad_abi dfg_not_a_plugin \
      test_lib_sim test_depth_filter
    # One test at a time: the multi-process DDS tests have timing expectations that the 5-15x
    # slowdown of ThreadSanitizer plus a second test process can break (seen on a loaded VM).
    # Left out here (it runs in `test` and `sanitize`): the server-killed test, whose bounds on
    # when 22 timeouts of 200 ms happen relative to the kill did not hold under TSan's slowdown
    # (failed 2 of 3 runs here with no TSan report). test_dds_security (certificates made by
    # openssl, secured handshakes) is not built here and has not been run under TSan yet; it runs
    # in `test` and `sanitize`. The split-pipeline tests skip here (their nodes are not built).
    echo "== running the executor, DDS transport and live view tests under ThreadSanitizer"
    supp="$(pwd)/tools/tsan.supp"
    (cd "${BUILD_DIR}-tsan" && \
       GTEST_FILTER="-Transport.AClientTimesOutCleanlyWhenTheServerProcessIsGone" \
       TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp" \
       ctest --output-on-failure -L "framework|dds|view" -LE "slow|netns" -E "test_dds_security" --timeout 900)
    echo "== the renderer's and the depth filter's threads under ThreadSanitizer"
    (cd "${BUILD_DIR}-tsan" && \
       export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$supp" && \
       libs/sim/test_lib_sim --gtest_filter='Renderer.AnyNumberOfThreads*' && \
       nodes/depth_filter/test_depth_filter --gtest_filter='DepthFilter.AnyNumberOfThreads*')
    ;;
  *)
    echo "usage: $0 demo|test|sanitize|fuzz|tsan|build" >&2
    exit 2
    ;;
esac
