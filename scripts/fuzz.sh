#!/usr/bin/env bash
# Runs one libFuzzer target for SECONDS (default 600) from its committed seed corpus, with the
# limits every input must keep: 5 s an input, no single allocation over 84 MB (64 MB + 20 x the
# largest input of 1 MB), 2 GB resident at most. New inputs go to BUILD_DIR/fuzz-corpus/TARGET
# (kept between runs); a crash, leak, timeout or out-of-memory leaves its input there as
# crash-*, leak-*, timeout-* or oom-* and exits non-zero. The closing line reports execs/s and
# coverage. GRASPGA_FUZZ_SEED=N fixes libFuzzer's seed, so that a run mutates the same inputs in
# the same order each time (ctest's smokes do, so that CI is repeatable); unset, each run draws
# its own.
#
#   scripts/fuzz.sh TARGET [SECONDS] [BUILD_DIR]     e.g. scripts/fuzz.sh point_file_fuzzer 600
#
# BUILD_DIR (default build-fuzz) is a build made with `cmake --preset fuzz`.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${1:?usage: scripts/fuzz.sh TARGET [SECONDS] [BUILD_DIR]}"
seconds="${2:-600}"
build="${3:-build-fuzz}"
binary="$build/bin/$target"
seeds="fuzz/corpus/$target"
if [[ ! -x "$binary" ]]; then
  echo "fuzz.sh: no $binary; build it with: cmake --preset fuzz && cmake --build build-fuzz" >&2
  exit 2
fi
if [[ ! -d "$seeds" ]]; then
  echo "fuzz.sh: no seed corpus $seeds" >&2
  exit 2
fi
corpus="$build/fuzz-corpus/$target"
artifacts="$build/fuzz-artifacts/$target"
mkdir -p "$corpus" "$artifacts"
dictionary=()
if [[ -f "fuzz/$target.dict" ]]; then dictionary=(-dict="fuzz/$target.dict"); fi
seed=()
if [[ -n "${GRASPGA_FUZZ_SEED:-}" ]]; then seed=(-seed="$GRASPGA_FUZZ_SEED"); fi
log="$artifacts/last-run.log"
set +e
# LeakSanitizer on; ASan's allocator returns null instead of dying on a huge request only
# where libFuzzer's malloc limit has not caught it first.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=1:allocator_may_return_null=1" \
  LSAN_OPTIONS="suppressions=$PWD/fuzz/lsan.supp:print_suppressions=0" \
  "$binary" -max_total_time="$seconds" -timeout=5 -malloc_limit_mb=84 -rss_limit_mb=2048 \
  -max_len=1048576 -len_control=100 -print_final_stats=1 -artifact_prefix="$artifacts/" \
  "${dictionary[@]}" "${seed[@]}" "$corpus" "$seeds" > "$log" 2>&1
status=$?
set -e
grep -E "DONE|^stat::" "$log" | tail -n 8 || true
if ((status != 0)); then
  echo "fuzz.sh: $target failed (exit $status); the input and log are in $artifacts/" >&2
  tail -n 60 "$log" >&2
  exit 1
fi
echo "fuzz.sh: $target ran ${seconds} s with no crash, leak, timeout or out-of-memory"
