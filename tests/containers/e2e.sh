#!/usr/bin/env bash
# Containerized end-to-end test: graspga-server and graspga clients in separate containers,
# talking DDS (UDPv4) over a private podman network; the viewer API reached from the host.
#
#   tests/containers/e2e.sh [BUILD_DIR]      (BUILD_DIR holds bin/graspga-offline for the check)
#
# No image registry is reachable here, so the base image debian:bookworm is made with
# debootstrap (cached in $GRASPGA_CACHE, default /var/cache/graspga) and the Dockerfile is built
# unchanged with --pull=never. Everything this script creates is removed on exit, also when a
# step fails; podman's layer cache is kept so the next run rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
build_dir=$(realpath "${1:-build}")
cache=${GRASPGA_CACHE:-/var/cache/graspga}
tag="e2e-$$"
net="graspga-e2e-$$"
volume="graspga-e2e-runs-$$"
domain=$((40 + $$ % 50))
work=$(mktemp -d)
step() { echo "e2e: $(date +%H:%M:%S) $*"; }

# podman as root on these machines: runc, cgroupfs, and explicit ulimits for every container.
cat > "$work/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=16384:16384", "nproc=4096:4096"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
CONF
export CONTAINERS_CONF="$work/containers.conf"

containers=()
cleanup() {
  local status=$?
  set +e
  for c in "${containers[@]}"; do podman rm -f "$c" > /dev/null 2>&1; done
  podman network rm -f "$net" > /dev/null 2>&1
  podman volume rm -f "$volume" > /dev/null 2>&1
  podman rmi -f "graspga-server:$tag" "graspga-client:$tag" > /dev/null 2>&1
  rm -rf "$work"
  if ((status != 0)); then echo "e2e: FAILED (exit $status)"; fi
  exit $status
}
trap cleanup EXIT

# 1. The base image.
if ! podman image exists docker.io/library/debian:bookworm; then
  rootfs="$cache/rootfs-bookworm"
  if [[ ! -f "$rootfs/.complete" ]]; then
    step "debootstrap bookworm into $rootfs"
    rm -rf "$rootfs"
    mkdir -p "$cache"
    debootstrap --variant=minbase bookworm "$rootfs" http://deb.debian.org/debian > "$work/debootstrap.log" 2>&1 \
      || { tail -20 "$work/debootstrap.log"; exit 1; }
    # As the official image: updates and security too.
    cat > "$rootfs/etc/apt/sources.list" <<SOURCES
deb http://deb.debian.org/debian bookworm main
deb http://deb.debian.org/debian bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
SOURCES
    rm -rf "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/var/lib/apt/lists/*
    touch "$rootfs/.complete"
  fi
  step "importing the base image as debian:bookworm"
  tar -C "$rootfs" --exclude=./.complete -c . | podman import - docker.io/library/debian:bookworm > /dev/null
fi

# 2. The images, from the Dockerfile as it is.
for target in server client; do
  step "building graspga-$target"
  podman build --pull=never --format docker --layers -f docker/Dockerfile --target "$target" \
    -t "graspga-$target:$tag" . > "$work/build-$target.log" 2>&1 || { tail -40 "$work/build-$target.log"; exit 1; }
done

# 3. Server and clients on a private network.
podman network create "$net" > /dev/null
podman volume create "$volume" > /dev/null
step "starting the server container (domain $domain)"
# (Without systemd podman cannot schedule health checks itself; they are run below by hand.)
podman run -d --name "graspga-server-$tag" --network "$net" -e ROS_DOMAIN_ID=$domain "graspga-server:$tag" \
  > /dev/null 2> "$work/run-server.err" || { cat "$work/run-server.err"; exit 1; }
containers+=("graspga-server-$tag")
healthy=0
for _ in $(seq 1 40); do
  if podman healthcheck run "graspga-server-$tag" > /dev/null 2>&1; then healthy=1; break; fi
  sleep 0.5
done
((healthy)) || { podman logs "graspga-server-$tag"; echo "e2e: the server never became healthy"; exit 1; }

client() {  # client NAME ARGS...: a client container on the network, the run database shared
  local name=$1; shift
  containers+=("$name")
  podman run --name "$name" --network "$net" -e ROS_DOMAIN_ID=$domain -v "$volume:/var/lib/graspga" \
    "graspga-client:$tag" "$@"
}

step "two clients plan concurrently"
plan_args=(plan duck --points 400 --population 20 --generations 8 --server-timeout 30 --quiet --json -)
client "graspga-c1-$tag" "${plan_args[@]}" --seed 3 > "$work/c1.out" 2> "$work/c1.err" & c1=$!
client "graspga-c2-$tag" "${plan_args[@]}" --seed 4 > "$work/c2.out" 2> "$work/c2.err" & c2=$!
wait $c1 || { cat "$work/c1.err"; echo "e2e: client 1 failed"; exit 1; }
wait $c2 || { cat "$work/c2.err"; echo "e2e: client 2 failed"; exit 1; }

for seed in 3 4; do
  n=$((seed - 2))
  "$build_dir/bin/graspga-offline" --object duck --points 400 --population 20 --generations 8 --seed $seed \
    --top-k 20 -q --json "$work/offline$seed.json" > /dev/null
  /usr/bin/python3 - "$work/c$n.out" "$work/offline$seed.json" <<'PY'
import json, sys
text = open(sys.argv[1]).read()
container = json.loads(text[text.index("{"):])
offline = json.load(open(sys.argv[2]))
assert container["grasps"], "no force-closure grasp from the container run"
got = [(g["indices"], g["epsilon"]) for g in container["grasps"]]
want = [(g["indices"], g["epsilon"]) for g in offline["grasps"]]
assert got == want, f"container grasps differ from the offline run: {got[:3]} vs {want[:3]}"
print(f"e2e: {len(got)} force-closure grasps match the offline run (best epsilon {got[0][1]:.6e})")
PY
done

step "both runs are recorded"
client "graspga-list-$tag" runs > "$work/runs.out"
cat "$work/runs.out"
[[ $(grep -c "succeeded" "$work/runs.out") -eq 2 ]] || { echo "e2e: expected 2 recorded runs"; exit 1; }

step "the viewer API answers on the host's loopback"
port=$((18000 + $$ % 1000))
containers+=("graspga-viewer-$tag")
podman run -d --name "graspga-viewer-$tag" --network "$net" -e ROS_DOMAIN_ID=$domain -p "127.0.0.1:$port:8000" \
  -v "$volume:/var/lib/graspga" "graspga-client:$tag" > /dev/null
ok=0
for _ in $(seq 1 40); do
  if curl -sf "http://127.0.0.1:$port/api/runs" -o "$work/api.json"; then ok=1; break; fi
  sleep 0.25
done
((ok)) || { podman logs "graspga-viewer-$tag"; echo "e2e: no answer from the viewer API"; exit 1; }
/usr/bin/python3 -c "import json,sys; runs=json.load(open(sys.argv[1])); assert len(runs)==2, runs; print('e2e: API lists', len(runs), 'runs')" "$work/api.json"
curl -sf "http://127.0.0.1:$port/" -o "$work/index.html" && grep -qi "<html" "$work/index.html" \
  || { echo "e2e: the viewer page is not served"; exit 1; }

step "SIGTERM to the server mid-goal: the client reports it clearly"
client "graspga-long-$tag" plan torus --points 300 --population 20 --generations 1000000 --server-timeout 30 \
  > "$work/long.out" 2> "$work/long.err" & long=$!
for _ in $(seq 1 100); do grep -q "accepted" "$work/long.err" 2> /dev/null && break; sleep 0.2; done
sleep 1
podman kill --signal TERM "graspga-server-$tag" > /dev/null
set +e
wait $long
code=$?
set -e
cat "$work/long.out"
[[ $code -eq 5 ]] || { cat "$work/long.err"; echo "e2e: expected exit 5 (canceled), got $code"; exit 1; }
grep -q "canceled: server shut down after" "$work/long.out" \
  || { echo "e2e: the client did not say the server shut down and canceled the goal"; exit 1; }
server_exit=$(podman wait "graspga-server-$tag")
[[ $server_exit -eq 0 ]] || { podman logs "graspga-server-$tag"; echo "e2e: the server exited $server_exit"; exit 1; }
step "passed"
echo "e2e: 1 passed, 0 failed"
