#!/usr/bin/env bash
# waked's dis:// source as a DIS exercise reaches it: Entity State PDUs broadcast on a LAN's
# broadcast address and sent to a multicast group, each from wake-bridge-sim --dis, tracked; a
# source bound to the broadcast address takes nothing sent to its host's own address. Runs in a
# network namespace of its own (unshare -n) with a veth pair for a broadcast-capable LAN and a
# multicast route on its loopback, so no traffic leaves this test.
# Usage: dis_netns_test.sh WAKED WAKE_BRIDGE_SIM WAKE_TAP SOURCE_DIR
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
ip link add dis0 type veth peer name dis1
ip addr add 10.31.0.1/24 brd 10.31.0.255 dev dis0
ip link set dis0 up
ip link set dis1 up

broadcast=10.31.0.255:3000
group=239.192.0.2:3001
printf '[origin]\nlat = 51.95\nlon = 4.05\n' > "$work/waked.toml"
: > "$work/waked.out"
"$waked" --config "$work/waked.toml" --source "dis://$broadcast?exercise=3" \
    --source "dis://$group" --stream tcp://127.0.0.1:0 --metrics "" \
    > "$work/waked.out" 2> "$work/waked.log" &
waked_pid=$!
pids+=("$waked_pid")
exec 3< <(exec tail -n +1 -f "$work/waked.out")
pids+=($!)
read -r -t 10 ready <&3 || { echo "no readiness line"; cat "$work/waked.log"; exit 1; }
echo "$ready"
case "$ready" in
    "waked ready "*"sources=dis://10.31.0.255:3000?exercise=3,dis://239.192.0.2:3001"*) ;;
    *) echo "bad line"; exit 1 ;;
esac
stream=$(sed -n 's/.* stream=\([^ ]*\).*/\1/p' <<< "$ready")

# Site 1 broadcast in exercise 3, site 2 to the group, site 3 to the host's own address (the
# broadcast source is bound to the broadcast address: it must not take it), site 4 broadcast in
# exercise 4 (another exercise: ignored). Each for 4 simulated seconds at once.
"$sim" --scenario "$src/config/scenarios/harbour.toml" --dis "$broadcast" --dis-exercise 3 \
    --dis-site 1 --seconds 4 2> "$work/sim1.log" &
pids+=($!)
"$sim" --scenario "$src/config/scenarios/harbour.toml" --dis "$group" --dis-site 2 \
    --seconds 4 2> "$work/sim2.log" &
pids+=($!)
"$sim" --scenario "$src/config/scenarios/harbour.toml" --dis 10.31.0.1:3000 --dis-exercise 3 \
    --dis-site 3 --seconds 4 2> "$work/sim3.log" &
pids+=($!)
"$sim" --scenario "$src/config/scenarios/harbour.toml" --dis "$broadcast" --dis-exercise 4 \
    --dis-site 4 --seconds 4 2> "$work/sim4.log" &
pids+=($!)
"$tap" "$stream" --json --frames 60 --timeout 10 > "$work/tap.jsonl"
last=$(tail -n 1 "$work/tap.jsonl")
for key in dis:1:1:1 dis:1:1:2 dis:1:1:3 dis:2:1:1 dis:2:1:2 dis:2:1:3; do
    grep -q "\"key\":\"$key\"" <<< "$last" || { echo "missing $key in: $last"; exit 1; }
done
for key in dis:3:1: dis:4:1:; do
    if grep -q "\"key\":\"$key" "$work/tap.jsonl"; then
        echo "tracked $key, which it must not"
        exit 1
    fi
done
kill -TERM "$waked_pid"
wait "$waked_pid"
echo "dis: 6 entities tracked from $broadcast (exercise 3) and $group; unicast and exercise 4 not"
