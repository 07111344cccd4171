#!/usr/bin/env bash
# DIS and Signal K beside their peers, in one run (docs/performance.md, "DIS and Signal K"):
#
#   (a) one core: wake-bench-dis-signalk's DIS decode and open-dis 1.3.6's PduFactory
#       (tests/bench/peers/open_dis_decode_bench.mjs) on the very same PDUs (the program writes
#       them, length-prefixed), both under `taskset -c 0`, alternated round by round; once on
#       the bench's set of DIS 7 and 6 PDUs in turn, once on a DIS 7 set alone (open-dis then
#       loads one build the way the package means, its fastest). Then the Signal K codec's
#       figures, on the same core.
#   (b) Signal K end to end: signalk-server 2.23.0 (tests/interop/signalk/signalk_server.mjs)
#       fed NMEA 0183 and AIS by tests/bench/peers/nmea_pour.mjs at each --sk-rate, its own
#       output counted by tests/bench/peers/signalk_delta_rate.mjs while waked's signalk://
#       source reads the same server: waked's wake_datagrams_total (WebSocket messages) and
#       wake_lines_total before and after the window, its CPU seconds (/proc/PID/stat utime +
#       stime) over it, the server's CPU beside them, and what still arrives in the second after
#       the pour (a backlog would). The meter subscribes to waked's paths but "" (it drops empty
#       paths): signalk-server answers waked's "" with one delta {"mmsi"} for every VDM sentence
#       besides the others, which waked counts as a message and no line, so waked's lines/s is
#       what compares with the meter's deltas/s, and its messages/s is above both.
#   (c) DIS end to end: waked's dis:// source fed the same PDU set, one a datagram, by
#       `wake-bench-dis-signalk --send-dis` at each --dis-rate: PDUs taken (wake_lines_total),
#       the kernel's drops, waked's CPU per 1000 PDUs, beside open-dis's one-core decode rate
#       of (a).
#
# waked runs with config/waked.toml as shipped, ephemeral stream and metrics ports, and an
# [origin] at 0°N 0°E, so that the vessels of both feeds (54°N 10°E) are tracked and streamed
# but make no wakes: its CPU is then what taking the feed costs, not the particles (which cost
# the same whatever the input rate). --wakes leaves the origin out: the first position heard.
# Its idle CPU (connected, no input) is measured over a window of the same length first.
# Everything started here is stopped by PID at the end.
#
#   tests/bench/dis_signalk_peers.sh [--rounds 3] [--seconds 8] [--sk-rate 1500 --sk-rate 5000]
#       [--dis-rate 20000 --dis-rate 100000 --dis-rate 200000] [--part a|b|c ...] [--wakes] [--perf]
#
# --perf records `perf record -g` of waked during the last Signal K and DIS windows and prints
# its self time by shared object and by function for each. Needs a release build (build/release, or
# $WAKE_BUILD) of wake-bench-dis-signalk and waked, and the peers (build/npm-peers, or
# $WAKE_NPM_PEERS).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=${WAKE_BUILD:-$root/build/release}
bench=$build/tests/bench/wake-bench-dis-signalk
waked=$build/src/daemon/waked
export WAKE_NPM_PEERS=${WAKE_NPM_PEERS:-$root/build/npm-peers}

rounds=3 seconds=8 wakes=0 perf=0
sk_rates=() dis_rates=() parts=()
while (($#)); do
    case $1 in
    --rounds) rounds=$2; shift ;;
    --seconds) seconds=$2; shift ;;
    --sk-rate) sk_rates+=("$2"); shift ;;
    --dis-rate) dis_rates+=("$2"); shift ;;
    --part) parts+=("$2"); shift ;;
    --wakes) wakes=1 ;;
    --perf) perf=1 ;;
    *) echo "dis_signalk_peers.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
done
((${#sk_rates[@]})) || sk_rates=(1500 5000)
((${#dis_rates[@]})) || dis_rates=(20000 100000 200000)
((${#parts[@]})) || parts=(a b c)
wants() { [[ " ${parts[*]} " == *" $1 "* ]]; }
for f in "$bench" "$waked"; do
    [[ -x $f ]] || { echo "dis_signalk_peers.sh: no $f (build it first)" >&2; exit 2; }
done

scratch=$(mktemp -d)
started=()
stop_all() {
    local p
    for p in "${started[@]}"; do kill "$p" 2>/dev/null || true; done
    for p in "${started[@]}"; do
        for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$p" 2>/dev/null || true
    done
    started=()
}
trap 'stop_all; rm -rf "$scratch"' EXIT

# --- helpers --------------------------------------------------------------------------------

# The number after the first " s: " of a figure line ("NAME: N PDUs in S s: R PDUs/s ..."): R,
# the wall-time rate (the bench prints its CPU-time rate after it).
rate_of() { awk '{i = index($0, " s: "); if (i) {split(substr($0, i + 4), w, " "); print w[1]; exit}}' <<<"$1"; }
median() { tr ' ' '\n' | grep . | sort -g | awk '{v[NR]=$1} END {if (NR%2) print v[(NR+1)/2]; else printf "%.6g\n", (v[NR/2]+v[NR/2+1])/2}'; }
range() { tr ' ' '\n' | grep . | sort -g | awk 'NR==1{lo=$1} {hi=$1} END {printf "%s-%s", lo, hi}'; }
calc() { awk "BEGIN {printf \"$1\", $2}"; }
cpu_s() {  # utime + stime of PID in seconds (proc(5): fields 14 and 15, after the ")")
    local stat
    stat=$(cat "/proc/$1/stat") || { echo nan; return; }
    awk -v t="$(getconf CLK_TCK)" '{print ($12 + $13) / t}' <<<"${stat##*) }"
}
now_s() { date +%s.%N; }
# One sample of METRIC{source="URI"} from waked's /metrics.
metric() { curl -s "$metrics/metrics" | awk -v k="$1{source=\"$2\"}" '$1 == k {print $2}'; }
# Waits for a line matching REGEX in FILE (up to S seconds), prints it.
await_line() {
    local file=$1 regex=$2 s=$3
    for _ in $(seq $((s * 10))); do
        if grep -Eq "$regex" "$file" 2>/dev/null; then grep -Em1 "$regex" "$file"; return 0; fi
        sleep 0.1
    done
    echo "dis_signalk_peers.sh: no line /$regex/ in $file after $s s" >&2
    cat "$file" >&2
    return 1
}
field() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<"$2"; }

config=$scratch/waked.toml
cp "$root/config/waked.toml" "$config"
((wakes)) || printf '\n[origin]\nlat = 0\nlon = 0\n' >>"$config"

# Starts waked with SOURCE; sets waked_pid, metrics, source_uri (the bound URI of the line).
start_waked() {
    "$waked" -c "$config" --source "$1" --metrics http://127.0.0.1:0 --stream tcp://127.0.0.1:0 \
        >"$scratch/waked.out" 2>"$scratch/waked.err" &
    waked_pid=$!
    started+=("$waked_pid")
    local line
    line=$(await_line "$scratch/waked.out" '^waked ready ' 30)
    metrics=$(field metrics "$line")
    source_uri=$(field sources "$line")
    echo "  $line (pid $waked_pid)"
}

# Records waked's profile for --seconds (run in the background); perf_print prints where its
# time went, by shared object and by function (self time).
perf_record() {
    perf record -g -o "$scratch/$1.data" -p "$waked_pid" -- sleep "$seconds" >/dev/null 2>&1 || true
}
perf_print() {
    [[ -s $scratch/$1.data ]] || return 0
    echo "    perf of waked, by shared object:"
    perf report -i "$scratch/$1.data" --no-children --sort dso --stdio 2>/dev/null \
        | grep -E '^ +[0-9.]+%' | head -8 | sed 's/^/      /'
    echo "    perf of waked, by function (self):"
    perf report -i "$scratch/$1.data" --no-children --sort sym --percent-limit 1.5 --stdio 2>/dev/null \
        | grep -E '^ +[0-9.]+%' | head -20 | cut -c1-140 | sed 's/^/      /'
}

echo "dis_signalk_peers.sh: $(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
open_dis_rates_mixed=() open_dis_rates_7=()

# --- (a) one core ---------------------------------------------------------------------------
if wants a; then
    "$bench" --write-pdus "$scratch/pdus.bin"
    "$bench" --write-pdus "$scratch/pdus7.bin" --dis-version 7
    for set in mixed 7; do
        file=$scratch/pdus.bin version=0
        [[ $set == 7 ]] && file=$scratch/pdus7.bin version=7
        ours=() theirs=() ratios=()
        echo "(a) DIS decode on one core (taskset -c 0), set: $([[ $set == 7 ]] && echo 'DIS 7 alone' || echo 'DIS 7 and 6 in turn'), $rounds rounds"
        for r in $(seq "$rounds"); do
            o=$(taskset -c 0 "$bench" --part dis-decode --repetitions 1 --seconds 2 --dis-version "$version")
            t=$(taskset -c 0 node "$root/tests/bench/peers/open_dis_decode_bench.mjs" "$file" --seconds 2)
            echo "  $o"
            echo "  $t"
            ours+=("$(rate_of "$o")") theirs+=("$(rate_of "$t")")
            ratios+=("$(calc %.2f "${ours[-1]} / ${theirs[-1]}")")
        done
        echo "  => wake ${ours[*]} PDUs/s (median $(median <<<"${ours[*]}")); open-dis ${theirs[*]} (median $(median <<<"${theirs[*]}")); wake / open-dis ${ratios[*]} (median $(median <<<"${ratios[*]}"))"
        if [[ $set == 7 ]]; then open_dis_rates_7=("${theirs[@]}"); else open_dis_rates_mixed=("${theirs[@]}"); fi
    done
    echo "(a) the other codec figures, one core"
    taskset -c 0 "$bench" --repetitions 1 --seconds 2 --part dis-observe --part dis-extrapolate \
        --part signalk-delta --part signalk-model | sed 's/^/  /'
fi

# --- (b) Signal K end to end ----------------------------------------------------------------
if wants b; then
    echo "(b) Signal K end to end, windows of $seconds s"
    node "$root/tests/interop/signalk/signalk_server.mjs" --mmsi 230000001 \
        >"$scratch/signalk.out" 2>"$scratch/signalk.err" &
    started+=("$!")
    line=$(await_line "$scratch/signalk.out" '^signalk ready ' 90)
    echo "  $line"
    http=$(field http "$line") udp=$(field udp "$line") server_pid=$(field server_pid "$line")
    start_waked "signalk://$http"
    uri=signalk://$http
    for _ in $(seq 100); do
        [[ $(metric wake_source_up "$uri") == 1 ]] && break
        sleep 0.1
    done
    [[ $(metric wake_source_up "$uri") == 1 ]] || { echo "waked's $uri never came up" >&2; exit 1; }
    paths=navigation.position,navigation.headingTrue,navigation.headingMagnetic,navigation.magneticVariation
    paths+=,navigation.courseOverGroundTrue,navigation.speedOverGround,navigation.speedThroughWater
    paths+=,navigation.rateOfTurn,design.length,design.beam,design.draft,design.aisShipType
    paths+=,sensors.ais.fromBow,sensors.ais.fromCenter,sensors.gps.fromBow,sensors.gps.fromCenter
    paths+=,communication.callsignVhf
    c0=$(cpu_s "$waked_pid") t0=$(now_s)
    sleep "$seconds"
    idle=$(calc %.4f "($(cpu_s "$waked_pid") - $c0) / ($(now_s) - $t0)")
    echo "  waked idle (connected, no input): $idle CPU s/s"
    last=${sk_rates[-1]}
    for rate in "${sk_rates[@]}"; do
        for r in $(seq "$rounds"); do
            node "$root/tests/bench/peers/nmea_pour.mjs" --to "127.0.0.1:$udp" --rate "$rate" \
                --seconds $((seconds + 5)) >"$scratch/pour.out" &
            pour=$!
            started+=("$pour")
            sleep 2
            d0=$(metric wake_datagrams_total "$uri") l0=$(metric wake_lines_total "$uri")
            c0=$(cpu_s "$waked_pid") s0=$(cpu_s "$server_pid") t0=$(now_s)
            profiling=
            if ((perf)) && [[ $rate == "$last" && $r == "$rounds" ]]; then
                perf_record signalk &
                profiling=$!
            fi
            meter=$(node "$root/tests/bench/peers/signalk_delta_rate.mjs" --url "ws://$http" \
                --seconds "$seconds" --paths "$paths")
            t1=$(now_s) c1=$(cpu_s "$waked_pid") s1=$(cpu_s "$server_pid")
            d1=$(metric wake_datagrams_total "$uri") l1=$(metric wake_lines_total "$uri")
            wait "$pour" || true
            [[ -z $profiling ]] || wait "$profiling"
            # A backlog would go on arriving after the pour: what came in the second after it.
            d2=$(metric wake_datagrams_total "$uri")
            sleep 1
            d3=$(metric wake_datagrams_total "$uri")
            server=$(rate_of "$meter")
            taken=$(calc %.0f "($d1 - $d0) / ($t1 - $t0)")
            lines=$(calc %.0f "($l1 - $l0) / ($t1 - $t0)")
            echo "  pour $rate datagrams/s, round $r: $(cat "$scratch/pour.out")"
            echo "    signalk-server: $meter; its CPU $(calc %.3f "($s1 - $s0) / ($t1 - $t0)") s/s"
            echo "    waked: $taken messages/s, $lines lines/s (= $(calc %.3f "$lines / $server") of the server's deltas/s) over $(calc %.2f "$t1 - $t0") s; CPU $(calc %.3f "($c1 - $c0) / ($t1 - $t0)") s/s, $(calc %.2f "1e6 * ($c1 - $c0) / ($d1 - $d0)") ms per 1000 messages ($(calc %.2f "1e6 * ($c1 - $c0 - $idle * ($t1 - $t0)) / ($d1 - $d0)") less idle); $(calc %.0f "$d3 - $d2") messages in the second after the pour"
            [[ -z $profiling ]] || perf_print signalk
        done
    done
    echo "  waked's source at the end: state $(curl -s "$metrics/metrics" | awk -v u="$uri" 'index($0, "wake_source_state{source=\"" u "\"") == 1 && $2 == 1 {print $1}' | sed 's/.*state="\([a-z]*\)".*/\1/'), reconnects $(metric wake_source_reconnects_total "$uri")"
    stop_all
fi

# --- (c) DIS end to end ---------------------------------------------------------------------
if wants c; then
    echo "(c) DIS end to end, windows of $seconds s"
    start_waked dis://127.0.0.1:0
    uri=$source_uri
    to=${uri#dis://}
    c0=$(cpu_s "$waked_pid") t0=$(now_s)
    sleep "$seconds"
    idle=$(calc %.4f "($(cpu_s "$waked_pid") - $c0) / ($(now_s) - $t0)")
    echo "  waked idle (no input): $idle CPU s/s"
    last=${dis_rates[-1]}
    for rate in "${dis_rates[@]}"; do
        for r in $(seq "$rounds"); do
            l0=$(metric wake_lines_total "$uri") k0=$(metric wake_source_kernel_drops_total "$uri")
            c0=$(cpu_s "$waked_pid") t0=$(now_s)
            profiling=
            if ((perf)) && [[ $rate == "$last" && $r == "$rounds" ]]; then
                perf_record dis &
                profiling=$!
            fi
            sent=$("$bench" --send-dis "$to" --rate "$rate" --seconds "$seconds")
            sleep 0.2  # what is queued in the socket
            t1=$(now_s) c1=$(cpu_s "$waked_pid")
            l1=$(metric wake_lines_total "$uri") k1=$(metric wake_source_kernel_drops_total "$uri")
            [[ -z $profiling ]] || wait "$profiling"
            n_sent=$(awk '{print $3}' <<<"$sent") s_sent=$(awk '{print $6}' <<<"$sent")
            echo "  $sent"
            echo "    waked: took $(calc %.0f "$l1 - $l0") PDUs ($(calc %.4f "($l1 - $l0) / $n_sent") of those sent), $(calc %.0f "($l1 - $l0) / $s_sent") PDUs/s over the pour's $s_sent s, kernel drops $(calc %.0f "$k1 - $k0"); CPU $(calc %.3f "($c1 - $c0) / ($t1 - $t0)") s/s, $(calc %.3f "1e6 * ($c1 - $c0) / ($l1 - $l0)") ms per 1000 PDUs ($(calc %.3f "1e6 * ($c1 - $c0 - $idle * ($t1 - $t0)) / ($l1 - $l0)") less idle), i.e. $(calc %.0f "($l1 - $l0) / ($c1 - $c0)") PDUs per CPU second"
            [[ -z $profiling ]] || perf_print dis
        done
    done
    if ((${#open_dis_rates_mixed[@]})); then
        echo "  open-dis decode on one core in (a), the same PDUs: ${open_dis_rates_mixed[*]} PDUs/s (DIS 7 alone: ${open_dis_rates_7[*]})"
    fi
    stop_all
fi
