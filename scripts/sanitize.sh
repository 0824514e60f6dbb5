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
# sanitizer is built with -fno-sanitize-recover=all, and halt_on_error is set for TSan.
set -euo pipefail
cd "$(dirname "$0")/.."
suite="${1:?usage: scripts/sanitize.sh smoke|asan|tsan [ctest arguments]}"
shift
jobs="$(nproc)"
# Fast DDS 2.9 (Debian's, not ours) deletes an 88-byte object through a 56-byte type in
# RTPSWriter::~RTPSWriter; ASan's check for that is off, every other check on.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}new_delete_type_mismatch=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
case "$suite" in
  smoke)
    cmake --preset fuzz
    cmake --build build-fuzz --target graspga_fuzz_smoke --parallel "$jobs"
    ctest --test-dir build-fuzz --output-on-failure --parallel "$jobs" -L "unit|fuzz" "$@"
    ;;
  asan)
    cmake --preset asan
    cmake --build build-asan --parallel "$jobs"
    ctest --test-dir build-asan --output-on-failure --parallel "$jobs" -E '^containers_e2e$' "$@"
    ;;
  tsan)
    cmake --preset tsan
    cmake --build build-tsan --target dds_tests graspga-server graspga-request \
      graspga-cyclone-client --parallel "$jobs"
    TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp" \
      ctest --test-dir build-tsan --output-on-failure --parallel "$jobs" -L dds "$@"
    ;;
  *)
    echo "sanitize.sh: unknown suite '$suite' (expected smoke, asan or tsan)" >&2
    exit 2
    ;;
esac
