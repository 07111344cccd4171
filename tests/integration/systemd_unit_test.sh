#!/usr/bin/env bash
# packaging/systemd/waked.service as systemd reads it, checked offline: no systemd needs to run
# here (a container has none as PID 1).
#   verify:   `systemd-analyze verify` loads the unit as it is installed (/etc/systemd/system)
#             in a root of its own, where /usr/sbin/waked is the waked just built, and it must
#             say nothing: a key it does not know or a value it cannot parse is only a warning
#             to it ("…, ignoring") with exit status 0, and would be a protection lost.
#   security: `systemd-analyze security --offline=true` gives the unit an exposure of at most
#             2.0 (docs/daemon.md, "Deployment", has the table).
#   syscalls: every system call waked makes under strace, doing what it does under the unit
#             (a UDP source fed, full-frame and births clients, a scrape, SIGHUP, SIGTERM, and
#             realtime_priority asked for), is one the unit's SystemCallFilter= lets through:
#             the filter is applied by systemd alone, so this is where a call it refuses shows.
# Without systemd-analyze (Debian's systemd package) it says so and exits 77, which CTest counts
# as skipped; anything else it finds wrong fails it (strace missing too).
# Usage: systemd_unit_test.sh verify|security UNIT WAKED | syscalls UNIT WAKED WAKE_TAP
set -euo pipefail
mode=$1 unit=$2 waked=$3
if ! command -v systemd-analyze > /dev/null; then
    echo "skipped: no systemd-analyze here (Debian's systemd package ships it)"
    exit 77
fi
work=$(mktemp -d)
pids=()  # what the syscalls mode starts, stopped by PID at the end
cleanup() {
    [ ${#pids[@]} -eq 0 ] || kill "${pids[@]}" 2> /dev/null || true
    wait 2> /dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT

# The system calls of a filter's groups and names, one a line (`systemd-analyze syscall-filter`
# lists a group's members, groups among them, four spaces in).
expand_filter() {
    local item
    for item in "$@"; do
        case "$item" in
        @*) systemd-analyze syscall-filter "$item" | sed -n 's/^    \([@a-z0-9_-]*\)$/\1/p' |
                while read -r member; do expand_filter "$member"; done ;;
        *) echo "$item" ;;
        esac
    done
}

# NMEA 0183 `$body*hh` with its checksum (XOR of the characters between $ and *) and CRLF.
nmea() {
    local body=$1 sum=0 i
    for ((i = 0; i < ${#body}; i++)); do
        sum=$((sum ^ $(printf '%d' "'${body:i:1}")))
    done
    printf '$%s*%02X\r\n' "$body" "$sum"
}

case "$mode" in
verify)
    # The unit's dependencies (sysinit.target, network-online.target, …) are this system's;
    # ExecStart's and ExecReload's programs are looked up in the root, as on the installed
    # system: waked from this build, kill from the host (procps).
    root=$work/root
    mkdir -p "$root/usr/bin" "$root/usr/sbin" "$root/usr/lib/systemd" "$root/etc/systemd/system"
    ln -s usr/bin "$root/bin"
    ln -s usr/sbin "$root/sbin"
    ln -s usr/lib "$root/lib"
    cp -r /usr/lib/systemd/system "$root/usr/lib/systemd/"
    cp "$waked" "$root/usr/sbin/waked"
    cp /bin/kill "$root/usr/bin/kill"
    cp "$unit" "$root/etc/systemd/system/waked.service"
    # --man=no: Documentation='s man pages are installed with the package, not here.
    set +e
    out=$(systemd-analyze verify --man=no --generators=no --root="$root" waked.service 2>&1)
    status=$?
    set -e
    echo "systemd-analyze verify: exit status $status"
    if [ "$status" -ne 0 ] || [ -n "$out" ]; then
        echo "$out"
        echo "FAIL: systemd-analyze verify had something to say about $unit"
        exit 1
    fi
    echo "ok: $unit verifies with nothing said"
    ;;
security)
    set +e
    out=$(systemd-analyze security --offline=true --no-pager "$unit" 2>&1)
    status=$?
    set -e
    echo "$out"
    # "→ Overall exposure level for waked.service: 1.8 OK 🙂"
    score=$(sed -n 's/.*Overall exposure level for [^:]*: \([0-9][0-9.]*\) .*/\1/p' <<< "$out")
    if [ "$status" -ne 0 ] || [ -z "$score" ]; then
        echo "FAIL: no exposure level (exit status $status)"
        exit 1
    fi
    if ! awk -v s="$score" 'BEGIN { exit !(s + 0 <= 2.0) }'; then
        echo "FAIL: exposure $score, more than 2.0"
        exit 1
    fi
    echo "ok: exposure $score (at most 2.0)"
    ;;
syscalls)
    tap=$4
    command -v strace > /dev/null || { echo "FAIL: no strace here (tools/wake.sh installs it)"; exit 1; }
    # The unit's filter: allowed lines first, then those with ~ taken out, as systemd reads
    # them when the first one allows.
    allow=() deny=()
    while IFS= read -r value; do
        case "$value" in
        "~"*) read -r -a items <<< "${value#\~}"; deny+=("${items[@]}") ;;
        *) read -r -a items <<< "$value"; allow+=("${items[@]}") ;;
        esac
    done < <(sed -n 's/^SystemCallFilter=//p' "$unit")
    [ ${#allow[@]} -gt 0 ] || { echo "FAIL: $unit has no SystemCallFilter= allow list"; exit 1; }
    expand_filter "${allow[@]}" | sort -u > "$work/allowed"
    expand_filter "${deny[@]}" | sort -u > "$work/denied"
    comm -23 "$work/allowed" "$work/denied" > "$work/permitted"
    echo "SystemCallFilter=${allow[*]} ~${deny[*]}: $(wc -l < "$work/permitted") calls"

    printf 'log_interval_s = 0.2\nrealtime_priority = 1\n[origin]\nlat = 51.95\nlon = 4.05\n' \
        > "$work/waked.toml"
    : > "$work/waked.out"
    : > "$work/waked.log"
    # NOTIFY_SOCKET and JOURNAL_STREAM as systemd sets them, so that sd_notify's calls and the
    # journal's check are made too (nobody listens at the path: sending fails, which is fine).
    JOURNAL_STREAM=$(stat -c '%d:%i' "$work/waked.log") NOTIFY_SOCKET=$work/notify \
        strace -f -qq -c -o "$work/strace.txt" "$waked" --config "$work/waked.toml" \
        --source udp://127.0.0.1:0 --stream tcp://127.0.0.1:0 --metrics http://127.0.0.1:0 \
        > "$work/waked.out" 2> "$work/waked.log" &
    strace_pid=$!
    pids+=("$strace_pid")
    exec 3< <(exec tail -n +1 -f "$work/waked.out")
    pids+=($!)
    read -r -t 30 ready <&3 || { echo "FAIL: no readiness line"; cat "$work/waked.log"; exit 1; }
    echo "$ready"
    # strace's child, by its parent's PID.
    waked_pid=$(ps -o pid= --ppid "$strace_pid" | tr -d ' ')
    stream=$(sed -n 's/.* stream=\([^ ]*\).*/\1/p' <<< "$ready")
    source_port=$(sed -n 's/.* sources=udp:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' <<< "$ready")
    metrics_port=$(sed -n 's/.* metrics=http:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' <<< "$ready")

    # An own ship under way (position, heading, speed, rate of turn), so that it has a wake.
    ship=$(nmea 'GPGGA,120000.00,5157.0000,N,00403.0000,E,1,08,0.9,1.0,M,47.0,M,,')
    ship+=$(nmea 'HEHDT,90.0,T')$(nmea 'VDVHW,90.0,T,,M,12.0,N,22.2,K')$(nmea 'TIROT,0.0,A')
    for _ in 1 2 3; do printf '%s' "$ship" > "/dev/udp/127.0.0.1/$source_port"; done
    "$tap" "$stream" --json --frames 5 --timeout 10 > "$work/frames.jsonl"
    "$tap" "$stream" --births --json --frames 5 --timeout 10 > "$work/births.jsonl"
    exec 4<> "/dev/tcp/127.0.0.1/$metrics_port"
    printf 'GET /metrics HTTP/1.0\r\n\r\n' >&4
    scrape=$(cat <&4)
    exec 4<&-
    grep -q '^wake_tick_overruns_total ' <<< "$scrape" || { echo "FAIL: no metrics"; exit 1; }
    kill -HUP "$waked_pid"
    timeout 10 grep -q -m 1 'SIGHUP: reloaded' <(tail -n +1 -f "$work/waked.log") ||
        { echo "FAIL: no reload"; cat "$work/waked.log"; exit 1; }
    kill -TERM "$waked_pid"
    wait "$strace_pid" || { echo "FAIL: waked exited with $?"; cat "$work/waked.log"; exit 1; }
    grep -q '"own"' "$work/frames.jsonl" || { echo "FAIL: no own ship in the frames"; exit 1; }

    # strace -c: a table whose last column names each call, then a "total" row.
    awk '/^-----/ { table = !table; next } table && $NF != "total" { print $NF }' \
        "$work/strace.txt" | sort -u > "$work/used"
    echo "waked made $(wc -l < "$work/used") distinct system calls:" $(cat "$work/used")
    refused=$(comm -23 "$work/used" "$work/permitted")
    if [ -n "$refused" ]; then
        echo "FAIL: outside the unit's SystemCallFilter=:" $refused
        exit 1
    fi
    echo "ok: every one of them is within the unit's SystemCallFilter="
    ;;
*)
    echo "usage: $0 verify|security UNIT WAKED | syscalls UNIT WAKED WAKE_TAP" >&2
    exit 2
    ;;
esac
