#!/bin/bash
# make sanitize: the package's gtests and rostests built and run with AddressSanitizer and
# UndefinedBehaviorSanitizer in their own build folder (catkin_ws/build_sanitize, devel_sanitize), so the
# normal build is untouched. Ends with 'N passed, N failed' like make test; exits non-zero on any failed test
# or any sanitizer report (ours or from a nodelet manager child process).
# Usage: tools/sanitize.sh [--no-build]   (JOBS=2 by default; VCL_SANITIZE_ROSTESTS=0 runs the gtests only)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="$ROOT/catkin_ws"
PKG=visual_collision_learning
BUILD="$WS/build_sanitize"
DEVEL="$WS/devel_sanitize"
REPORTS="$BUILD/sanitizer_reports"
JOBS="${JOBS:-2}"
if [ "$JOBS" -gt 2 ]; then JOBS=2; fi
# Sanitized code runs 2-3x slower: the rostests' time limits and the Python tests' own waits scale by this.
export VCL_TIME_SCALE="${VCL_TIME_SCALE:-3}"

export PATH=/usr/bin:$PATH
set +u  # ROS's setup scripts read unset variables
if [ -f /opt/ros/noetic/setup.bash ]; then source /opt/ros/noetic/setup.bash; fi
set -u

say() { echo "sanitize: $*"; }
fail() { echo "sanitize: $*" >&2; echo "0 passed, 1 failed"; exit 1; }

SAN_FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
CMAKE_ARGS=(
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
  # -O1 -g without -DNDEBUG: readable stacks, and the asserts (ours and Eigen's) stay on.
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g"
  "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g"
  "-DCMAKE_CXX_FLAGS=$SAN_FLAGS"
  "-DCMAKE_C_FLAGS=$SAN_FLAGS"
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined"
  "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined"
  -DCATKIN_ENABLE_TESTING=ON
  "-DCATKIN_DEVEL_PREFIX=$DEVEL"
)
if command -v ccache > /dev/null; then
  CMAKE_ARGS+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

ASAN_RUNTIME="$(gcc -print-file-name=libasan.so)"
[ -f "$ASAN_RUNTIME" ] || fail "gcc has no AddressSanitizer runtime ($ASAN_RUNTIME): install g++ (tools/install_deps.sh)"

if [ "${1:-}" != "--no-build" ]; then
  mkdir -p "$BUILD"
  say "building with $SAN_FLAGS in $BUILD (log: $BUILD/build.log)"
  start=$(date +%s)
  (cd "$WS" && catkin_make --build "$BUILD" "${CMAKE_ARGS[@]}" -j"$JOBS") > "$BUILD/build.log" 2>&1 || {
    tail -40 "$BUILD/build.log"; fail "the sanitized build failed (see $BUILD/build.log)"; }
  # Again with the devel space sourced, as make test does: the first configure cached an empty
  # PYTHONPATH for the test runner on a fresh clone.
  set +u; source "$DEVEL/setup.bash"; set -u
  (cd "$WS" && catkin_make --build "$BUILD" --force-cmake "${CMAKE_ARGS[@]}" -j"$JOBS" tests) \
    > "$BUILD/tests_build.log" 2>&1 || {
    tail -40 "$BUILD/tests_build.log"; fail "the sanitized test build failed (see $BUILD/tests_build.log)"; }
  say "built in $(( $(date +%s) - start )) s"
fi
[ -f "$DEVEL/setup.bash" ] || fail "no sanitized build in $DEVEL: run without --no-build first"
set +u; source "$DEVEL/setup.bash"; set -u

rm -rf "$BUILD/test_results" "$REPORTS" "$BUILD/ros_log"
mkdir -p "$REPORTS"
# ASan's reports go to files (one per process: asan.PID), so one from a nodelet manager's child process, whose
# stderr a test may never show, still fails the run. UBSan (with ASan) ignores log_path and writes to stderr:
# the run's logs and every node's log (ROS_LOG_DIR) are searched for its reports below.
COMMON_OPTS="halt_on_error=1:print_stacktrace=1"
SUPP="$ROOT/tools/sanitize.supp"
export UBSAN_OPTIONS="$COMMON_OPTS"
export ROS_LOG_DIR="$BUILD/ros_log"

say "gtests (leak detection on)"
ASAN_OPTIONS="$COMMON_OPTS:detect_leaks=1:log_path=$REPORTS/asan" LSAN_OPTIONS="suppressions=$SUPP:print_suppressions=0" \
  make -C "$BUILD" -j1 run_tests_${PKG}_gtest 2>&1 | tee "$BUILD/run_gtests.log" | \
  grep -E '^\[ *(FAILED|PASSED) |^\[ *RUN|^\[ *OK' || true

if [ "${VCL_SANITIZE_ROSTESTS:-1}" != 0 ]; then
  # /usr/bin/nodelet and python are not instrumented but load the package's (instrumented) libraries: the
  # ASan runtime must come first. Leaks are not checked here: python's and ROS's own exit-time leaks would
  # drown ours, which the gtests check.
  say "rostests (LD_PRELOAD=$ASAN_RUNTIME, time limits x$VCL_TIME_SCALE)"
  LD_PRELOAD="$ASAN_RUNTIME" ASAN_OPTIONS="$COMMON_OPTS:detect_leaks=0:log_path=$REPORTS/asan" \
    make -C "$BUILD" -j1 run_tests_${PKG}_rostest 2>&1 | tee "$BUILD/run_rostests.log" | \
    grep -E '^\[ROSTEST\]|^(SUMMARY|RESULT|FAILURE|ERROR)|^ \* ' || true
fi

reports_rc=0
shopt -s nullglob
reports=("$REPORTS"/*)
for r in "${reports[@]}"; do
  echo "==== sanitizer report $r"
  head -60 "$r"
done
# UBSan's 'file:line:col: runtime error: ...' and any ASan report that reached a stderr after all.
PATTERN='runtime error: |ERROR: (AddressSanitizer|LeakSanitizer)'
mapfile -t logged < <(grep -rlE "$PATTERN" "$BUILD"/run_*.log "$BUILD/ros_log" "$BUILD/test_results" 2>/dev/null || true)
for f in "${logged[@]}"; do
  echo "==== sanitizer report in $f"
  grep -E -A12 "$PATTERN" "$f" | head -60
done
if [ $(( ${#reports[@]} + ${#logged[@]} )) -gt 0 ]; then
  reports_rc=1
  say "sanitizer reports: ${#reports[@]} file(s) in $REPORTS, ${#logged[@]} log(s) with one"
fi
/usr/bin/python3 "$ROOT/tools/count_test_results.py" "$BUILD/test_results" --check sanitizer_reports=$reports_rc
