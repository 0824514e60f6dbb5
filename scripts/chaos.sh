#!/usr/bin/env bash
# The fault-injection suite and the fleet simulation at length (docs/dds-contract.md,
# "Delivery"): every scenario of tests/chaos/chaos.py REPEAT times (default 20) against this
# build's real processes, then graspga-fleet-sim over SEEDS seeds (default 1,000,000). Prints
# each scenario's figures (time from fault to result, executions per goal) and the simulation's
# line; exits non-zero if anything failed. CI runs the short forms: each scenario once (ctest -L
# chaos) and 10,000 seeds (fleet_rules_tests).
#
#   scripts/chaos.sh [--repeat N] [--seeds N] [--scenario NAME]... [--json FILE] [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."

repeat=20
seeds=1000000
build=build
args=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --repeat) repeat="${2:?--repeat needs a number}"; shift 2 ;;
    --seeds) seeds="${2:?--seeds needs a number}"; shift 2 ;;
    --scenario|--json|--profile) args+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
    --keep) args+=("$1"); shift ;;
    -*) echo "chaos.sh: unknown option $1" >&2; exit 2 ;;
    *) build="$1"; shift ;;
  esac
done
for program in graspga-server graspga-request graspga-offline graspga-fleet-sim; do
  [[ -x "$build/bin/$program" ]] || {
    echo "chaos.sh: $build/bin/$program is missing: build first (README, \"Building by hand\")" >&2
    exit 2
  }
done

status=0
/usr/bin/python3 tests/chaos/chaos.py "$build" --repeat "$repeat" "${args[@]}" || status=1
echo
"$build/bin/graspga-fleet-sim" --seeds "$seeds" | tail -n 20 || status=1
exit $status
