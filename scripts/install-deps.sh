#!/usr/bin/env bash
# Installs every Debian package graspga needs. Idempotent: used by the README commands,
# .ci/run and docker/Dockerfile alike, so the three never drift apart.
#
#   scripts/install-deps.sh            dev: build + tests (browser, containers) + formatting
#   scripts/install-deps.sh build      what compiling everything needs (the Dockerfile's build stage)
#   scripts/install-deps.sh runtime    what the built programs need at run time (the images)
set -euo pipefail

profile="${1:-dev}"

build_packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libqhull-dev libcgal-dev libassimp-dev assimp-testmodels
  nlohmann-json3-dev libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  liburdfdom-dev liborocos-kdl-dev libfcl-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  python3-dev python3-venv python3-pip python3-setuptools python3-wheel
  python3-pybind11 pybind11-dev python3-numpy python3-tqdm python3-yaml
  nodejs
)
dev_packages=(
  "${build_packages[@]}"
  python3-pytest python3-matplotlib python3-scipy
  openssl
  clang-format black flake8
  clang libclang-rt-14-dev python3-hypothesis
  cyclonedds-dev cyclonedds-tools
  chromium
  podman debootstrap runc uidmap slirp4netns fuse-overlayfs containernetworking-plugins iptables curl
  time  # bench/big_objects.py: a child's peak memory (GNU time), apart from its parent's
  dpkg-dev file  # cpack's .deb: dpkg-shlibdeps for its Depends, file to find the ELF files
)
runtime_packages=(
  libqhull-r8.0 libassimp5 assimp-testmodels libfastrtps2.9 libfastcdr1 libgmp10 libmpfr6
  liburdfdom-model3.0 liborocos-kdl1.5 libfcl0.7 libyaml-cpp0.7
  python3 python3-venv python3-numpy python3-tqdm python3-yaml ca-certificates
  fastdds-tools
)

case "$profile" in
  dev) packages=("${dev_packages[@]}") ;;
  build) packages=("${build_packages[@]}") ;;
  runtime) packages=("${runtime_packages[@]}") ;;
  *) echo "install-deps.sh: unknown profile '$profile' (expected dev, build or runtime)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
updated=0
if ((${#missing[@]} > 0)); then
  echo "install-deps.sh: installing ${missing[*]}"
  $SUDO apt-get update
  updated=1
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
# Debian's nodejs comes without npm (a nodejs from elsewhere may bundle it).
if [[ "$profile" != runtime ]] && ! command -v npm > /dev/null; then
  ((updated)) || $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends npm
fi
echo "install-deps.sh: the $profile packages are present"
