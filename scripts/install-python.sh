#!/usr/bin/env bash
# Installs the graspga Python package (staged by the CMake build in build/python) into .venv,
# offline, on top of Debian's python3-* packages; the console script is .venv/bin/graspga.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${1:-build}"

if [[ ! -x .venv/bin/python ]]; then
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
.venv/bin/pip install --quiet --no-build-isolation --no-index --force-reinstall --no-deps "$build_dir/python"
echo "install-python.sh: installed graspga into .venv (console script .venv/bin/graspga)"
