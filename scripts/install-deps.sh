#!/usr/bin/env bash
# Installs every Debian package graspga needs to build, test and run.
# Idempotent: used by the README commands, .ci/run and docker/Dockerfile alike,
# so the three never drift apart.
#
#   scripts/install-deps.sh            build + test dependencies (default)
#   scripts/install-deps.sh runtime    only what the built programs need at run time
set -euo pipefail

profile="${1:-dev}"

build_packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libqhull-dev libcgal-dev libassimp-dev assimp-testmodels
  nlohmann-json3-dev libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang-format
)
runtime_packages=(
  libqhull-r8.0 libassimp5 assimp-testmodels libfastrtps2.9 libfastcdr1
)

case "$profile" in
  dev) packages=("${build_packages[@]}") ;;
  runtime) packages=("${runtime_packages[@]}") ;;
  *) echo "install-deps.sh: unknown profile '$profile' (expected dev or runtime)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps.sh: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps.sh: installing ${missing[*]}"
$SUDO apt-get update
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
