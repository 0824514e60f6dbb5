#!/usr/bin/env bash
# The README's main job: installs the dependencies, builds, then `graspga demo`: starts a local
# graspga-server, runs the paper's GA, random search, explore and climb on the bundled duck (each
# recorded in the run database), and serves the viewer on http://127.0.0.1:8000 until Ctrl-C.
# Arguments go to `graspga demo` (e.g. --port 8080 --db runs.sqlite --no-serve).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)"
scripts/install-python.sh build
if [[ -f web/package.json ]]; then scripts/build-web.sh; fi
exec .venv/bin/graspga demo "$@"
