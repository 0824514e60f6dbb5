#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs every test suite through ctest, then
# the sanitizer smoke: the unit tests and a 30 s run of each fuzz target under clang's
# AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh smoke).
# This is the README's test command and what CI runs. Arguments go to the first ctest.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
scripts/check-format.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)"
scripts/install-python.sh build
scripts/build-web.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" "$@"
scripts/sanitize.sh smoke
