#!/usr/bin/env bash
# waked's DDS output read from another network: two network namespaces of the test's own (A:
# this script, unshare -n; B: a holder process's, unshare -n again) joined by a veth pair,
# 10.77.0.1/24 in A and 10.77.0.2/24 in B. waked in A publishes on dds://D?interface=10.77.0.1,
# fed by wake-bridge-sim over A's loopback; two wake-taps in B read dds://D?interface=10.77.0.2
# at once, then a late one. Births must cross by multicast (239.255.0.1, RTPS's user multicast
# port of D): B's IpExt InMcastPkts (/proc/net/netstat) must grow by at least one datagram a
# tick while the taps read. An interface= address the namespace lacks is refused. No traffic
# leaves the namespaces.
# Usage: dds_netns_test.sh WAKED WAKE_BRIDGE_SIM WAKE_TAP SOURCE_DIR [MULTICAST]
# MULTICAST (e.g. off) is passed on as the readers' multicast= key: with off the test must fail.
set -euo pipefail
if [ "${WAKE_IN_NETNS:-}" != 1 ]; then
    exec env WAKE_IN_NETNS=1 unshare -n "$0" "$@"
fi
waked=$1 sim=$2 tap=$3 src=$4 multicast=${5:-}
work=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
fail() {
    echo "FAIL: $*"
    for f in "$work"/*.log "$work"/*.err; do [ -s "$f" ] && { echo "== $f"; tail -n 5 "$f"; }; done
    exit 1
}

# Namespace B: held by a process of its own (tail on nothing, never a sleep), which says its
# PID once it is in it; gone with the test.
exec 4< <(exec unshare -n bash -c 'echo "$$"; exec tail -f /dev/null')
read -r -t 10 b_pid <&4 || fail "namespace B not made"
pids+=("$b_pid")
in_b() { nsenter -t "$b_pid" -n "$@"; }

ip link set lo up
ip link add wake-a type veth peer name wake-b
ip link set wake-b netns "$b_pid"
ip addr add 10.77.0.1/24 dev wake-a
ip link set wake-a up
ip route add 224.0.0.0/4 dev wake-a
in_b ip link set lo up
in_b ip addr add 10.77.0.2/24 dev wake-b
in_b ip link set wake-b up
in_b ip route add 224.0.0.0/4 dev wake-b

domain=$((10 + $$ % 200))
partition="netns$$"
out="dds://$domain?interface=10.77.0.1&partition=$partition"
in="dds://$domain?interface=10.77.0.2&partition=$partition${multicast:+&multicast=$multicast}"
vessels=3 frames=120

# An interface that is not A's is refused at start-up: Fast DDS would open no socket at all and
# waked would report itself ready, deaf and mute.
if "$waked" --config /dev/null --source udp://127.0.0.1:0 --stream tcp://127.0.0.1:0 \
    --metrics "" --output "dds://$domain?interface=10.77.0.9" > /dev/null 2> "$work/refused.err"; then
    fail "waked started on an interface not in its namespace"
fi
grep -q "interface 10.77.0.9 is no IPv4 address of this host" "$work/refused.err" ||
    fail "no reason for the refused interface: $(cat "$work/refused.err")"

# In turn live sets only once an hour: a live set the late tap takes is the transient-local one
# the writer keeps, not one of the turn.
cat > "$work/waked.toml" <<EOF
outputs = ["$out"]
[origin]
lat = 51.95
lon = 4.05
[output."$out"]
live_set_period_s = 3600
EOF
: > "$work/waked.out"
"$waked" --config "$work/waked.toml" --source udp://127.0.0.1:0 --stream tcp://127.0.0.1:0 \
    --metrics "" > "$work/waked.out" 2> "$work/waked.log" &
waked_pid=$!
pids+=("$waked_pid")
exec 3< <(exec tail -n +1 -f "$work/waked.out")
pids+=($!)
read -r -t 10 ready <&3 || fail "no readiness line"
echo "$ready"
case "$ready" in "waked ready "*" outputs=$out"*) ;; *) fail "bad line: $ready" ;; esac
udp=$(sed -n 's/.* sources=\(udp:[^ ]*\).*/\1/p' <<< "$ready")
[ -n "$udp" ] || fail "no udp source in: $ready"
"$sim" --scenario "$src/config/scenarios/harbour.toml" --udp "${udp#udp://}" --seconds 600 \
    2> "$work/sim.log" &
pids+=($!)

mcast_in() { in_b awk '/^IpExt: [0-9]/ { print $4 }' /proc/net/netstat; }
mcast_before=$(mcast_in)
for r in 1 2; do
    in_b "$tap" "$in" --json --frames "$frames" --timeout 10 --dds-stats \
        > "$work/tap$r.jsonl" 2> "$work/tap$r.err" &
    eval "tap${r}_pid=$!"
    pids+=($!)
done
wait "$tap1_pid" || fail "first reader in B failed"
wait "$tap2_pid" || fail "second reader in B failed"
mcast_after=$(mcast_in)

# Every vessel in the last frame with particles; the feed took a births sample a vessel a
# tick, near enough (DDS's best-effort births may lose a few).
check_reader() {
    local name=$1 jsonl=$2 err=$3 frames_wanted=$4
    [ "$(wc -l < "$jsonl")" -eq "$frames_wanted" ] || fail "$name: $(wc -l < "$jsonl") frames"
    local last
    last=$(tail -n 1 "$jsonl")
    for key in own 244456000 244789000; do
        grep -Eq "\"key\":\"$key\"" <<< "$last" || fail "$name: no vessel $key in: $last"
    done
    # Each vessel's particle counts: none may be all zero.
    if grep -Eo '"particles":\{[^}]*\}' <<< "$last" | grep -q '"bow":0,"ship_wave":0,"stern":0'; then
        fail "$name: a vessel without particles in: $last"
    fi
    local stats births lost ticks
    stats=$(grep '^wake-tap: dds ' "$err") || fail "$name: no --dds-stats line"
    births=$(sed -n 's/.* births_samples=\([0-9]*\).*/\1/p' <<< "$stats")
    lost=$(sed -n 's/.* births_lost=\([0-9]*\).*/\1/p' <<< "$stats")
    ticks=$(sed -n 's/.* ticks=\([0-9]*\).*/\1/p' <<< "$stats")
    echo "$name: $stats"
    [ "$births" -ge $((ticks * vessels * 9 / 10)) ] ||
        fail "$name: $births births samples in $ticks ticks of $vessels vessels"
    [ "$lost" -le $((ticks * vessels / 3)) ] || fail "$name: $lost ticks of births lost"
}
check_reader "reader 1" "$work/tap1.jsonl" "$work/tap1.err" "$frames"
check_reader "reader 2" "$work/tap2.jsonl" "$work/tap2.err" "$frames"

# Births went by multicast: each tick's parts (one datagram each) reached B's group, not one a
# reader by unicast. Discovery's own multicast announcements are a few a second.
ticks=$(sed -n 's/.* ticks=\([0-9]*\).*/\1/p' "$work/tap1.err")
grown=$((mcast_after - mcast_before))
echo "multicast datagrams into B while the readers read: $grown ($ticks ticks)"
[ "$grown" -ge "$ticks" ] || fail "multicast into B grew by $grown in $ticks ticks"

# The late reader: waked has run for seconds by now. Its first frame lists the whole fleet
# (transient-local FleetState_), with particles; within its first frames it takes every
# vessel's transient-local LiveSet_ (the turn's come once an hour).
in_b "$tap" "$in" --json --frames 30 --timeout 10 --dds-stats > "$work/late.jsonl" \
    2> "$work/late.err" || fail "late reader in B failed"
first=$(head -n 1 "$work/late.jsonl")
for key in own 244456000 244789000; do
    grep -q "\"key\":\"$key\"" <<< "$first" || fail "late reader: no vessel $key in: $first"
done
grep -Eq '"(bow|ship_wave|stern)":[1-9]' <<< "$first" ||
    fail "late reader: no particles in its first frame: $first"
late_stats=$(grep '^wake-tap: dds ' "$work/late.err") || fail "late reader: no --dds-stats line"
echo "late reader: $late_stats"
live_sets=$(sed -n 's/.* live_sets=\([0-9]*\).*/\1/p' <<< "$late_stats")
[ "$live_sets" -ge "$vessels" ] || fail "late reader: $live_sets live sets for $vessels vessels"

kill -TERM "$waked_pid"
wait "$waked_pid" || fail "waked exited with $?"
echo "dds across namespaces: $vessels vessels to two readers and a late one, births by multicast"
