#!/usr/bin/env bash
# The installed C++ package, as a consumer outside the tree sees it: installs BUILD_DIR into a
# temporary prefix (cmake --install), checks what is there, builds tests/install/consumer with
# find_package(graspga) against that prefix only, and plans a grasp with it on the prefix's
# own graspga-server (DDS domain 190).
#
#   tests/install/consumer_test.sh BUILD_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build_dir=$(realpath "$1")
domain=190
work=$(mktemp -d)
server=""
cleanup() {
  local status=$?
  set +e
  if [[ -n $server ]]; then kill -TERM "$server" 2> /dev/null; wait "$server" 2> /dev/null; fi
  rm -rf "$work"
  exit $status
}
trap cleanup EXIT
fail() { echo "consumer_test: $*" >&2; exit 1; }

prefix=$work/prefix
cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install failed"; }
for file in bin/graspga-server bin/graspga-offline bin/graspga-optimum bin/graspga-request bin/graspga \
  share/graspga/profiles/udp_only.xml share/graspga/profiles/large_samples.xml \
  include/graspga/graspga_client.h lib/cmake/graspga/graspgaConfig.cmake \
  lib/cmake/graspga/graspgaConfigVersion.cmake lib/cmake/graspga/graspgaTargets.cmake; do
  [[ -e $prefix/$file ]] || fail "not installed: $file"
done
ls "$prefix"/lib/python3/dist-packages/graspga/_native*.so > /dev/null || fail "not installed: the Python extension"
echo "consumer_test: installed $(find "$prefix" -type f | wc -l) files into the prefix"

# Only the temporary prefix: no package registry, no system-wide graspga.
cmake -S "$here/consumer" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF > "$work/configure.log" 2>&1 \
  || { cat "$work/configure.log"; fail "the consumer does not configure"; }
found=$(sed -n 's/^graspga_DIR:PATH=//p' "$work/build/CMakeCache.txt")
[[ $found == "$prefix/lib/cmake/graspga" ]] || fail "find_package(graspga) found '$found', not the prefix's"
cmake --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; fail "the consumer does not build"; }
echo "consumer_test: built the consumer against $found"

"$prefix/bin/graspga-server" --domain $domain --profile "$prefix/share/graspga/profiles/udp_only.xml" \
  --workers 1 > "$work/server.log" 2>&1 &
server=$!
if ! "$work/build/graspga-consumer" $domain; then
  cat "$work/server.log"
  fail "the consumer did not plan a grasp"
fi
kill -TERM "$server"
wait "$server" || { cat "$work/server.log"; fail "the server exited $? on SIGTERM"; }
server=""
echo "consumer_test: passed"
