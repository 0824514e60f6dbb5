#!/usr/bin/env bash
# The README's main job: installs the dependencies, builds, and plans grasps on the bundled
# duck with the paper's genetic algorithm, printing each generation and the best grasps.
# The run is recorded as graspga.run/1 JSON in runs/ (and the sampled points as PLY).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)" --target graspga-offline
mkdir -p runs
build/bin/graspga-offline --object duck --points 1200 --seed 1 \
  --json runs/duck-ga.json --points-out runs/duck-points.ply "$@"
echo "recorded runs/duck-ga.json and runs/duck-points.ply"
