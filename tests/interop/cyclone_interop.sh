#!/usr/bin/env bash
# The Cyclone DDS client (graspga-cyclone-client) against a real graspga-server (Fast DDS):
# plan (20 runs, latency figures), rejected, cancel, large (10^6 points); then SIGTERM and a
# clean exit. Fails on any failed mode, on a run that stalls more than 2.5 s (a missed
# heartbeat: Fast DDS's default period is 3 s, graspga's writers use 100 ms), or on a server that
# dies or does not exit 0.
#
#   cyclone_interop.sh CLIENT SERVER PROFILE DOMAIN [RUNS]
set -euo pipefail

if (($# < 4)); then
  echo "usage: cyclone_interop.sh CLIENT SERVER PROFILE DOMAIN [RUNS]" >&2
  exit 2
fi
client=$1 server=$2 profile=$3 domain=$4 runs=${5:-20}
for f in "$client" "$server"; do
  [[ -x $f ]] || { echo "cyclone_interop: FAILED: $f is not an executable" >&2; exit 1; }
done
[[ -f $profile ]] || { echo "cyclone_interop: FAILED: no profile $profile" >&2; exit 1; }

# Cyclone cannot read Fast DDS shared memory: the server runs UDP-only (PROFILE). Cyclone gets
# room for MB-sized samples: a larger socket receive buffer (max: as much as net.core.rmem_max
# allows, 8 MB with Debian's 4 MB; min="8MB" would fail the participant on hosts with less),
# 64 KB datagrams (fewer fragments for the 48 MB goal), and multicast for discovery only (with
# multicast data, Fast DDS sent every data packet twice).
export CYCLONEDDS_URI="${CYCLONEDDS_URI:-<CycloneDDS><Domain><General><AllowMulticast>spdp</AllowMulticast><MaxMessageSize>65500B</MaxMessageSize><FragmentSize>62000B</FragmentSize></General><Internal><SocketReceiveBufferSize max=\"8MB\"/></Internal></Domain></CycloneDDS>}"

work=$(mktemp -d /tmp/graspga_cyclone_interop.XXXXXX)
log=$work/server.log
server_pid=""
cleanup() {
  if [[ -n $server_pid ]] && kill -0 "$server_pid" 2> /dev/null; then
    kill -KILL "$server_pid" 2> /dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

failed() {
  echo "cyclone_interop: FAILED: $*" >&2
  echo "--- server log ($log) ---" >&2
  tail -n 40 "$log" >&2 || true
  exit 1
}

"$server" --domain "$domain" --profile "$profile" --workers 1 > "$log" 2>&1 &
server_pid=$!

run_mode() {
  local mode=$1
  shift
  echo "=== $mode"
  local start=$SECONDS
  "$client" "$mode" --domain "$domain" "$@" || failed "graspga-cyclone-client $mode exited $?"
  echo "($mode took $((SECONDS - start)) s)"
  kill -0 "$server_pid" 2> /dev/null || failed "graspga-server died during $mode"
}

# --max-gap: the waits that only the wire makes long (not the 48 MB goal's transfer).
run_mode plan --runs "$runs" --max-gap 2.5
run_mode rejected --max-gap 2.5
run_mode cancel --max-gap 2.5
run_mode large --timeout 120

# SIGTERM: the server cancels what is left, waits for acknowledgements (at most 6 s), exits 0.
kill -TERM "$server_pid"
stop_start=$SECONDS
for _ in $(seq 200); do
  kill -0 "$server_pid" 2> /dev/null || break
  sleep 0.1
done
kill -0 "$server_pid" 2> /dev/null && failed "graspga-server still runs 20 s after SIGTERM"
rc=0
wait "$server_pid" || rc=$?
server_pid=""
((rc == 0)) || failed "graspga-server exited $rc after SIGTERM, not 0"
echo "graspga-server stopped $((SECONDS - stop_start)) s after SIGTERM, exit 0"
echo "cyclone_interop: ok"
