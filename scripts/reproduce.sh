#!/usr/bin/env bash
# Reproduces the paper's experiment (docs/reproduction.md): installs the dependencies, builds,
# runs graspga-reproduce (all 18 cells x 100 repetitions, the explore method and the sensitivity
# variants; about 4 minutes on 2 cores), then bench/reproduce_report.py makes report.md,
# summary.json and the PNG figures in the output directory.
#   scripts/reproduce.sh [--quick] [--out DIR] [other graspga-reproduce options]
# Default DIR: build/reproduce (build/reproduce-quick with --quick).
set -euo pipefail
cd "$(dirname "$0")/.."

out=""
quick=0
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out)
      [[ $# -ge 2 ]] || { echo "reproduce.sh: --out needs a directory" >&2; exit 2; }
      out="$2"; shift 2 ;;
    --quick) quick=1; args+=("$1"); shift ;;
    *) args+=("$1"); shift ;;
  esac
done
if [[ -z "$out" ]]; then
  out=build/reproduce
  [[ $quick == 1 ]] && out=build/reproduce-quick
fi

scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)" --target graspga-reproduce
build/bin/graspga-reproduce --out "$out" "${args[@]}"
/usr/bin/python3 bench/reproduce_report.py "$out"
