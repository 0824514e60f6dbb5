#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs every test suite through ctest.
# This is the README's test command and what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
scripts/check-format.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)"
scripts/install-python.sh build
scripts/build-web.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)" "$@"
