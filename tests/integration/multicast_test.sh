#!/usr/bin/env bash
# waked joins a multicast group (IEC 61162-450 networks are multicast) and tracks what
# wake-bridge-sim sends to it. Runs in a network namespace of its own (unshare -n), with a
# multicast route on its loopback, so no traffic leaves this test.
# Usage: multicast_test.sh WAKED WAKE_BRIDGE_SIM WAKE_TAP SOURCE_DIR
set -euo pipefail
if [ "${WAKE_IN_NETNS:-}" != 1 ]; then
    exec env WAKE_IN_NETNS=1 unshare -n "$0" "$@"
fi
waked=$1 sim=$2 tap=$3 src=$4
work=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT

ip link set lo up
ip route add 224.0.0.0/4 dev lo

group=239.192.0.1:60001
printf '[origin]\nlat = 51.95\nlon = 4.05\n' > "$work/waked.toml"
# Made here, not by the redirection below: that happens in the background job, which may not
# have run yet when tail opens the file.
: > "$work/waked.out"
"$waked" --config "$work/waked.toml" --source "udp://$group" --stream tcp://127.0.0.1:0 \
    --metrics "" > "$work/waked.out" 2> "$work/waked.log" &
waked_pid=$!
pids+=("$waked_pid")
# The readiness line, read as it comes (no fixed sleep).
exec 3< <(exec tail -n +1 -f "$work/waked.out")
pids+=($!)
read -r -t 10 ready <&3 || { echo "no readiness line"; cat "$work/waked.log"; exit 1; }
echo "$ready"
case "$ready" in "waked ready "*"sources=udp://239.192.0.1:60001"*) ;; *) echo "bad line"; exit 1 ;; esac
stream=$(sed -n 's/.* stream=\([^ ]*\).*/\1/p' <<< "$ready")

"$sim" --scenario "$src/config/scenarios/harbour.toml" --udp "$group" --seconds 3 --speedup 0 \
    2> "$work/sim.log"
"$tap" "$stream" --json --frames 3 --timeout 5 > "$work/tap.jsonl"
last=$(tail -n 1 "$work/tap.jsonl")
for key in '"key":"own"' '"key":"244456000"' '"key":"244789000"'; do
    grep -q "$key" <<< "$last" || { echo "missing $key in: $last"; exit 1; }
done
kill -TERM "$waked_pid"
wait "$waked_pid"
echo "multicast: 3 vessels tracked from $group"
