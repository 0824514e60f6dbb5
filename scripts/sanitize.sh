#!/usr/bin/env bash
# The sanitizer suites: builds a sanitized tree with its CMake preset and runs ctest in it.
#
#   scripts/sanitize.sh smoke   clang ASan + UBSan (preset fuzz, build-fuzz/): the unit tests
#                               and a 30 s smoke of every fuzz target; CI runs this
#   scripts/sanitize.sh asan    gcc ASan + UBSan (preset asan, build-asan/): every ctest but
#                               containers_e2e (which builds its own release images)
#   scripts/sanitize.sh tsan    gcc ThreadSanitizer (preset tsan, build-tsan/): the DDS server
#                               and client tests (label dds) and the Cyclone interop test
#
# Extra arguments go to ctest (e.g. -R fleet). Any sanitizer report fails its test: every
# sanitizer is built with -fno-sanitize-recover=all, and halt_on_error is set for TSan. In the
# asan and tsan suites every process writes its reports to BUILD/sanitizer-reports/ instead of
# stderr, and any report there fails the suite: a server that a test starts (its stderr is a
# log file) and that dies of a report would otherwise fail only the tests that notice.
set -euo pipefail
cd "$(dirname "$0")/.."
suite="${1:?usage: scripts/sanitize.sh smoke|asan|tsan [ctest arguments]}"
shift
jobs="$(nproc)"
# Fast DDS 2.9 (Debian's, not ours) deletes an 88-byte object through a 56-byte type in
# RTPSWriter::~RTPSWriter; ASan's check for that is off, every other check on.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
reports=""
# Starts an empty report directory for `build` and adds it to the sanitizers' options.
collect_reports() {
  reports="$PWD/$1/sanitizer-reports"
  rm -rf "$reports"
  mkdir -p "$reports"
  ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$reports/asan"
  UBSAN_OPTIONS="${UBSAN_OPTIONS:+$UBSAN_OPTIONS:}print_stacktrace=1:log_path=$reports/ubsan"
  TSAN_OPTIONS="${TSAN_OPTIONS:+$TSAN_OPTIONS }log_path=$reports/tsan"
  export ASAN_OPTIONS UBSAN_OPTIONS TSAN_OPTIONS
}
# Prints every report collected and fails if there is one; else passes ctest's status on.
check_reports() {
  local status="$1"
  if compgen -G "$reports/*" > /dev/null; then
    for report in "$reports"/*; do
      echo "sanitize.sh: $report" >&2
      cat "$report" >&2
    done
    echo "sanitize.sh: $(ls "$reports" | wc -l) sanitizer reports (above)" >&2
    exit 1
  fi
  exit "$status"
}
case "$suite" in
  smoke)
    cmake --preset fuzz
    cmake --build build-fuzz --target graspga_fuzz_smoke --parallel "$jobs"
    ctest --test-dir build-fuzz --output-on-failure --parallel "$jobs" -L "unit|fuzz" "$@"
    ;;
  asan)
    cmake --preset asan
    cmake --build build-asan --parallel "$jobs"
    collect_reports build-asan
    status=0
    ctest --test-dir build-asan --output-on-failure --parallel "$jobs" -E '^containers_e2e$' "$@" ||
      status=$?
    check_reports "$status"
    ;;
  tsan)
    cmake --preset tsan
    cmake --build build-tsan --target server_tests graspga-server graspga-request \
      graspga-cyclone-client graspga-topic-capture graspga_tsan_clocklock --parallel "$jobs"
    # Every process (the tests, the servers they start) gets the clocklock shim: without it
    # ThreadSanitizer misses Fast DDS's timed-mutex locks (tests/sanitizers/tsan_clocklock.cc).
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"
    collect_reports build-tsan
    status=0
    LD_PRELOAD="$PWD/build-tsan/lib/libgraspga_tsan_clocklock.so" \
      ctest --test-dir build-tsan --output-on-failure --parallel "$jobs" -L dds "$@" || status=$?
    check_reports "$status"
    ;;
  *)
    echo "sanitize.sh: unknown suite '$suite' (expected smoke, asan or tsan)" >&2
    exit 2
    ;;
esac
