#!/usr/bin/env bash
# Containerized end-to-end test: graspga-server and graspga clients in separate containers,
# talking DDS (UDPv4) over a private podman network; the viewer API reached from the host. Then a
# fleet: three servers and a client that discover each other only through a Fast DDS Discovery
# Server on a network where multicast is dropped, one server SIGKILLed in the middle of a burst.
# Last, the Debian package (cpack) installed with apt in the bare base image plans a grasp there.
#
#   tests/containers/e2e.sh [BUILD_DIR]      (BUILD_DIR: bin/graspga-offline for the checks, and
#                                             CPackConfig.cmake for the .deb)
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
fleet_net="graspga-e2e-fleet-$$"
mc_rule=()  # the ebtables rule that drops the fleet network's multicast, once added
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
  ((${#mc_rule[@]} == 0)) || ebtables -D FORWARD "${mc_rule[@]}" > /dev/null 2>&1
  podman network rm -f "$net" "$fleet_net" > /dev/null 2>&1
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

step "a mesh uploaded to the viewer is planned on by the server in the other container"
mesh=/usr/share/assimp/models/OBJ/WusonOBJ.obj
api="http://127.0.0.1:$port/api"
curl -sS -X POST --data-binary "@$mesh" -H "Content-Type: application/octet-stream" \
  "$api/objects?name=WusonOBJ.obj" -o "$work/upload.json"
object=$(/usr/bin/python3 -c "import json,sys; e=json.load(open(sys.argv[1])); assert e['kind']=='mesh' and e['faces']>1000, e; print(e['object'])" "$work/upload.json")
curl -sS -X POST -H "Content-Type: application/json" \
  -d "{\"object\": \"$object\", \"points\": 400, \"generations\": 20, \"seed\": 4}" "$api/runs" -o "$work/start.json"
goal=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['goal_id'])" "$work/start.json")
for _ in $(seq 1 120); do
  curl -sf "$api/goals/$goal" -o "$work/goal.json"
  /usr/bin/python3 -c "import json,sys; g=json.load(open(sys.argv[1])); sys.exit(0 if not g['running'] and g['run_id'] else 1)" "$work/goal.json" && break
  sleep 0.5
done
run_id=$(/usr/bin/python3 -c "import json,sys; g=json.load(open(sys.argv[1])); assert g['returncode']==0, g; print(g['run_id'])" "$work/goal.json")
curl -sf "$api/runs/$run_id" -o "$work/uploaded-run.json"
curl -sf "$api/runs/$run_id/surface" -o "$work/surface.json"
/usr/bin/python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
run = json.load(open(f"{work}/uploaded-run.json"))
surface = json.load(open(f"{work}/surface.json"))
assert run["status"] == "succeeded" and run["grasps"], run.get("message")
assert run["object"]["source"].startswith("mesh:/var/lib/graspga/runs.objects/"), run["object"]
assert surface["kind"] == "mesh" and surface["face_count"] > 1000, surface["kind"]
print(f"e2e: run {run['id']} on the uploaded {run['object']['name']}: {len(run['grasps'])} grasps, "
      f"best epsilon {run['grasps'][0]['epsilon']:.6e}; its surface has {surface['face_count']} faces")
PY
# The planning server, seen from the viewer's container by its own `graspga monitor --json`.
for _ in $(seq 1 60); do
  curl -sf "$api/domain" -o "$work/domain.json"
  /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d['servers'] else 1)" "$work/domain.json" && break
  sleep 0.5
done
/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['watching'] and len(d['servers'])==1, d; print('e2e: the viewer sees', len(d['servers']), 'server on domain', d['domain'])" "$work/domain.json"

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
grep -q "canceled: server shut down with no other server to hand it over to after" "$work/long.out" \
  || { echo "e2e: the client did not say the server shut down and canceled the goal"; exit 1; }
server_exit=$(podman wait "graspga-server-$tag")
[[ $server_exit -eq 0 ]] || { podman logs "graspga-server-$tag"; echo "e2e: the server exited $server_exit"; exit 1; }

# 4. A fleet without multicast: a Discovery Server (fastdds-tools), three servers and the clients
# all on ROS_DISCOVERY_SERVER, on a network whose multicast the host's bridge drops (ebtables,
# when the host has it). One server is SIGKILLed while it runs a goal of a burst of 9: every goal
# must succeed, exactly once, with the offline run's grasps.
podman network create "$fleet_net" > /dev/null
subnet=$(podman network inspect "$fleet_net" --format '{{range .Subnets}}{{.Subnet}}{{end}}')
if command -v ebtables > /dev/null \
  && ebtables -A FORWARD -p IPv4 --ip-src "$subnet" --ip-dst 224.0.0.0/4 -j DROP 2> /dev/null; then
  mc_rule=(-p IPv4 --ip-src "$subnet" --ip-dst 224.0.0.0/4 -j DROP)
  step "fleet network $subnet: the bridge drops its IPv4 multicast"
else
  step "fleet network $subnet: no ebtables here, multicast is not dropped (discovery is still checked)"
fi
fleet_domain=$((domain + 50))
step "starting a Discovery Server and three servers (domain $fleet_domain)"
ds="graspga-discovery-$tag"
containers+=("$ds")
podman run -d --name "$ds" --network "$fleet_net" --no-healthcheck --entrypoint fast-discovery-server \
  "graspga-server:$tag" -i 0 -l 0.0.0.0 -p 11811 > /dev/null 2> "$work/run-ds.err" || { cat "$work/run-ds.err"; exit 1; }
ds_ip=$(podman inspect "$ds" --format "{{(index .NetworkSettings.Networks \"$fleet_net\").IPAddress}}")
[[ -n $ds_ip ]] || { echo "e2e: no address for the Discovery Server"; exit 1; }
# No DNS on these podman networks: give the containers the compose file's name for the server.
fleet_env=(--add-host "discovery:$ds_ip" -e "ROS_DOMAIN_ID=$fleet_domain" -e ROS_DISCOVERY_SERVER=discovery:11811)
fleet=()
for i in 1 2 3; do
  name="graspga-fleet$i-$tag"
  containers+=("$name")
  fleet+=("$name")
  podman run -d --name "$name" --network "$fleet_net" "${fleet_env[@]}" "graspga-server:$tag" --workers 1 \
    > /dev/null 2> "$work/run-fleet.err" || { cat "$work/run-fleet.err"; exit 1; }
done
joined=0
for _ in $(seq 1 60); do
  joined=0
  for name in "${fleet[@]}"; do
    [[ $(podman logs "$name" 2>&1) == *"joined (3 servers)"* ]] && joined=$((joined + 1))
  done
  ((joined == 3)) && break
  sleep 0.5
done
if ((joined < 3)); then
  for name in "$ds" "${fleet[@]}"; do podman logs "$name"; done
  echo "e2e: the servers did not see each other"
  exit 1
fi
[[ $(podman logs "$ds" 2>&1) == *"Server is running"* ]] || { podman logs "$ds"; echo "e2e: no Discovery Server"; exit 1; }

fleet_client() {  # fleet_client NAME ARGS...: a client container of the Discovery Server
  local name=$1; shift
  containers+=("$name")
  podman run --name "$name" --network "$fleet_net" "${fleet_env[@]}" "graspga-client:$tag" "$@"
}
fleet_client "graspga-ping-$tag" ping --json --server-timeout 10 > "$work/ping.json" \
  || { cat "$work/ping.json"; echo "e2e: a client on the Discovery Server found no server"; exit 1; }
/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['servers']; assert len(s)==3, s
print('e2e: a client of the Discovery Server sees', len(s), 'servers')" "$work/ping.json"

step "without ROS_DISCOVERY_SERVER a client finds no server"
# With multicast dropped, a plain (multicast-discovering) server beside the fleet must be unseen too.
if ((${#mc_rule[@]})); then
  containers+=("graspga-plain-$tag")
  podman run -d --name "graspga-plain-$tag" --network "$fleet_net" -e ROS_DOMAIN_ID=$fleet_domain \
    "graspga-server:$tag" > /dev/null 2> "$work/run-plain.err" || { cat "$work/run-plain.err"; exit 1; }
  for _ in $(seq 1 40); do podman healthcheck run "graspga-plain-$tag" > /dev/null 2>&1 && break; sleep 0.5; done
fi
containers+=("graspga-nods-$tag")
set +e
podman run --name "graspga-nods-$tag" --network "$fleet_net" -e ROS_DOMAIN_ID=$fleet_domain "graspga-client:$tag" \
  ping --server-timeout 5 > "$work/nods.out" 2>&1
code=$?
set -e
if [[ $code -ne 3 ]]; then
  cat "$work/nods.out"
  echo "e2e: a client without the Discovery Server got exit $code, expected 3 (no server; is multicast dropped?)"
  exit 1
fi
if ((${#mc_rule[@]})); then
  podman rm -f "graspga-plain-$tag" > /dev/null 2>&1
  echo "e2e: no server seen without the Discovery Server, not even a plain one: multicast is dropped"
else
  echo "e2e: no server seen without the Discovery Server"
fi

step "a burst of 9 goals; one server SIGKILLed while it runs one"
goals=9
# ~4 s of work alone: a goal found running must still run at the kill, a moment later, on a
# loaded machine (with 1.3 s goals the victim once had finished its goal by then).
burst_args=(--points 400 --population 100 --generations 30000)
mkdir -m 777 "$work/fleet"
mapfile -t goal_ids < <(/usr/bin/python3 -c "import uuid; [print(uuid.uuid4()) for _ in range($goals)]")
containers+=("graspga-burst-$tag")
# One client container, one `graspga plan` process (DDS participant) per goal.
podman run --name "graspga-burst-$tag" --network "$fleet_net" "${fleet_env[@]}" -v "$work/fleet:/out" \
  --entrypoint /bin/sh "graspga-client:$tag" -c '
    i=0; pids=""
    for id in "$@"; do
      i=$((i + 1))
      graspga plan torus '"${burst_args[*]}"' --feedback-every 50 --seed $i --goal-id $id --server-timeout 30 -q \
        --db /tmp/runs-$i.sqlite --json /out/goal$i.json > /out/goal$i.log 2>&1 & pids="$pids $!"
    done
    i=0
    for p in $pids; do i=$((i + 1)); wait $p; echo "goal $i exit $?"; done' burst "${goal_ids[@]}" \
  > "$work/burst.out" 2>&1 & burst=$!
start=$(date +%s%3N)
# The victim: once every goal is accepted somewhere (or after ~30 s), the server running a goal
# with the most goals unfinished.
victim=""
for _ in $(seq 1 100); do
  total=0 most=0 victim=""
  for name in "${fleet[@]}"; do
    log=$(podman logs "$name" 2>&1)
    accepted=$(grep -c " accepted: " <<< "$log" || true)
    started=$(grep -c " executing$" <<< "$log" || true)
    ended=$(grep -c -E " (succeeded|canceled|aborted)" <<< "$log" || true)
    total=$((total + accepted))
    if ((started > ended && accepted - ended > most)); then most=$((accepted - ended)) victim=$name; fi
  done
  if [[ -n $victim ]] && ((total >= goals)); then
    # Read the victim's log once more right before the kill: still running one, or look again.
    log=$(podman logs "$victim" 2>&1)
    started=$(grep -c " executing$" <<< "$log" || true)
    ended=$(grep -c -E " (succeeded|canceled|aborted)" <<< "$log" || true)
    ((started > ended)) && break
  fi
  sleep 0.2
done
[[ -n $victim ]] || { cat "$work/burst.out"; echo "e2e: no server was running a goal"; exit 1; }
killed=$(date -u +%Y-%m-%dT%H:%M:%S.%3NZ)
podman kill -s KILL "$victim" > /dev/null 2>&1 || { echo "e2e: podman kill failed"; exit 1; }
echo "e2e: SIGKILLed $victim $(($(date +%s%3N) - start)) ms into the burst"
for _ in $(seq 1 2400); do kill -0 $burst 2> /dev/null || break; sleep 0.1; done
kill -0 $burst 2> /dev/null && { echo "e2e: the burst is still running after 4 min"; podman kill "graspga-burst-$tag" > /dev/null; }
set +e
wait $burst
code=$?
set -e
cat "$work/burst.out"
((code == 0)) || { tail -5 "$work"/fleet/goal*.log; echo "e2e: the burst's client container exited $code"; exit 1; }
for i in $(seq 1 $goals); do
  "$build_dir/bin/graspga-offline" --object torus "${burst_args[@]}" --seed "$i" --top-k 20 -q \
    --json "$work/fleet/offline$i.json" > "$work/offline.out" 2>&1 || { cat "$work/offline.out"; exit 1; }
done
for name in "${fleet[@]}"; do podman logs "$name" > "$work/fleet/$name.log" 2>&1; done
/usr/bin/python3 - "$work" "$killed" "$victim" "${fleet[@]}" -- "${goal_ids[@]}" <<'PY'
import datetime, json, re, sys

work, killed, victim = sys.argv[1:4]
split = sys.argv.index("--")
servers, goal_ids = sys.argv[4:split], sys.argv[split + 1 :]
stamp = lambda text: datetime.datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ")
line = re.compile(r"^(\S+Z) graspga-server: (?:goal (\S+) (accepted|executing|succeeded|canceled|aborted)|server \S+ .* is gone)")
events = []  # (time, server, goal or None, what)
for server in servers:
    for text in open(f"{work}/fleet/{server}.log"):
        m = line.match(text)
        if m:
            events.append((stamp(m[1]), server, m[2], m[3] or "gone"))
kill = stamp(killed)
short = {s: f"server {i + 1}" + (" (killed)" if s == victim else "") for i, s in enumerate(servers)}

exits = dict(re.findall(r"goal (\d+) exit (\d+)", open(f"{work}/burst.out").read()))
assert len(exits) == len(goal_ids) and set(exits.values()) == {"0"}, f"not every goal succeeded: {exits}"
where, lost, running = {}, [], []
for n, goal in enumerate(goal_ids, 1):
    mine = [e for e in events if e[2] == goal]
    # A server logs a goal's end before it sends the result, so the server that answered has
    # the line. The killed one may also have logged an end whose result never left it: then a
    # survivor ran the goal again, and its line is the one that counts.
    survived = [e for e in mine if e[3] == "succeeded" and e[1] != victim]
    on_victim = [e for e in mine if e[3] == "succeeded" and e[1] == victim]
    assert len(survived) <= 1 and len(on_victim) <= 1 and (survived or on_victim), (
        f"goal {n} ({goal}): {len(survived) + len(on_victim)} succeeded lines: {mine}"
    )
    assert not [e for e in mine if e[3] in ("canceled", "aborted")], f"goal {n} ({goal}) ended otherwise too: {mine}"
    done = survived or on_victim
    at = where[goal] = done[0][1]
    ran = [e for e in mine if e[3] == "executing" and e[1] != victim]
    assert len(ran) == (at != victim), f"goal {n} ({goal}) did not start exactly once on the survivors: {mine}"
    if at != victim and any(e[1] == victim for e in mine):
        again = min(e[0] for e in mine if e[3] == "accepted" and e[1] != victim)
        lost.append((n, again, done[0][0]))
        if any(e[3] == "executing" and e[1] == victim for e in mine):
            running.append(n)
    record = json.load(open(f"{work}/fleet/goal{n}.json"))
    offline = json.load(open(f"{work}/fleet/offline{n}.json"))
    got = [(g["indices"], g["epsilon"]) for g in record["grasps"]]
    want = [(g["indices"], g["epsilon"]) for g in offline["grasps"]]
    assert got and got == want, f"goal {n} ({goal}): grasps differ from the offline run"
assert running, f"no goal was running on {victim} when it was killed: {[e for e in events if e[1] == victim]}"
for server in servers:
    assert server == victim or server in where.values(), f"{server} completed no goal"
print(f"e2e: {len(goal_ids)} goals, each succeeded exactly once, with the offline run's grasps")
for server in servers:
    count = lambda what: sum(1 for e in events if e[1] == server and e[3] == what)
    ok = sum(1 for s in where.values() if s == server)
    print(f"e2e:   {short[server]}: {count('accepted')} accepted, {count('executing')} started, {ok} succeeded")
after = lambda t: (t - kill).total_seconds()
gone = [after(e[0]) for e in events if e[3] == "gone" and e[0] >= kill]
print(f"e2e: at the SIGKILL the killed server had {len(running)} goal(s) running (goal {', '.join(map(str, running))}) "
      f"and {len(lost) - len(running)} queued; the survivors saw it gone after "
      + (f"{min(gone):.1f} s" if gone else "? s"))
print(f"e2e: failover: its {len(lost)} goals accepted again by the survivors {min(after(a) for _, a, _ in lost):.1f}"
      f"-{max(after(a) for _, a, _ in lost):.1f} s after the SIGKILL, all succeeded by {max(after(d) for _, _, d in lost):.1f} s")
PY
failovers=$(cat "$work"/fleet/goal*.log | grep -c "failover" || true)
echo "e2e: the clients reported $failovers failovers"

# 5. The Debian package: cpack makes it from BUILD_DIR; in a container of the bare base image,
# apt installs it with its Depends from Debian's mirror (the podman network reaches it; the
# downloaded .debs are cached in $cache/apt-archives), then the installed graspga-server and
# `graspga plan` plan a grasp there, to the offline run's grasps.
version=$(sed -n 's/^set(CPACK_PACKAGE_VERSION "\(.*\)")$/\1/p' "$build_dir/CPackConfig.cmake")
deb=graspga_${version}_amd64.deb
step "cpack: $deb"
cpack --config "$build_dir/CPackConfig.cmake" -B "$work/deb" > "$work/cpack.log" 2>&1 \
  || { cat "$work/cpack.log"; echo "e2e: cpack failed"; exit 1; }
[[ -f $work/deb/$deb ]] || { ls "$work/deb"; echo "e2e: cpack made no $deb"; exit 1; }
echo "e2e: $deb: $(stat -c %s "$work/deb/$deb") bytes, Depends: $(dpkg-deb -f "$work/deb/$deb" Depends)"
step "apt-get install ./$deb in the bare base image; graspga-server and graspga plan there"
mkdir -p "$cache/apt-archives/partial" "$work/deb/out"
cat > "$work/deb/check.sh" <<'CHECK'
set -e
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq > /tmp/apt.log 2>&1 || { cat /tmp/apt.log; exit 10; }
apt-get install -y -qq --no-install-recommends "./$1" >> /tmp/apt.log 2>&1 || { cat /tmp/apt.log; exit 11; }
echo "installed: $(command -v graspga-server) $(command -v graspga) $(ls /usr/share/graspga/profiles | tr "\n" " ")"
graspga-server --domain "$2" > /tmp/server.log 2>&1 &
server=$!
graspga plan duck --domain "$2" --points 300 --population 20 --generations 5 --seed 2 --server-timeout 30 \
  --quiet --db /tmp/runs.sqlite --json /out/run.json || { cat /tmp/server.log; exit 12; }
kill -TERM $server
wait $server || { code=$?; cat /tmp/server.log; echo "graspga-server exited $code on SIGTERM"; exit 13; }
CHECK
containers+=("graspga-deb-$tag")
podman run --name "graspga-deb-$tag" --network "$net" -w /tmp/deb -v "$work/deb:/tmp/deb:ro" \
  -v "$work/deb/out:/out" -v "$cache/apt-archives:/var/cache/apt/archives" docker.io/library/debian:bookworm \
  /bin/sh /tmp/deb/check.sh "$deb" $((domain + 100)) > "$work/deb.out" 2>&1 \
  || { cat "$work/deb.out"; echo "e2e: the .deb did not install or plan in the base image"; exit 1; }
cat "$work/deb.out"
"$build_dir/bin/graspga-offline" --object duck --points 300 --population 20 --generations 5 --seed 2 \
  --top-k 20 -q --json "$work/deb/offline.json" > "$work/offline.out" 2>&1 || { cat "$work/offline.out"; exit 1; }
/usr/bin/python3 - "$work/deb/out/run.json" "$work/deb/offline.json" <<'PY'
import json, sys
installed, offline = (json.load(open(path)) for path in sys.argv[1:3])
got = [(g["indices"], g["epsilon"]) for g in installed["grasps"]]
assert got, "no force-closure grasp from the installed package"
assert got == [(g["indices"], g["epsilon"]) for g in offline["grasps"]], "the installed package's grasps differ"
print(f"e2e: the installed .deb planned {len(got)} grasps, as the offline run (best epsilon {got[0][1]:.6e})")
PY
step "passed"
echo "e2e: 1 passed, 0 failed"
