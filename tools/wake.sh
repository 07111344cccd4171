#!/usr/bin/env bash
# tools/wake.sh: the project's two-command set-up.
#
#   tools/wake.sh demo    install what is missing, build, start waked, feed it the harbour
#                         scenario from wake-bridge-sim, and write wake-tap's top view after
#                         30 simulated seconds (and wake-snapshot's, from the model alone)
#   tools/wake.sh test    install what is missing, build, run the whole CTest suite (which
#                         replays every fuzz target's corpus and regressions: label `fuzz`;
#                         the CAN tests, label `vcan`, in tools/vcan-vm where this kernel has
#                         no CAN)
#   tools/wake.sh fuzz [SECONDS]
#                         install clang if missing, build the `fuzz` preset into build/fuzz and
#                         run each libFuzzer target for SECONDS (default 60); new corpus
#                         entries and crashes go to out/fuzz/ (docs/reliability.md)
#   tools/wake.sh bench   build and run the benchmarks (docs/performance.md)
#   tools/wake.sh pictures
#                         build wake-snapshot only and redraw the pictures in docs/images/ (the
#                         harbour scene for README.md; the turn scenario before and during its
#                         turn in both crest modes for docs/model.md)
#   tools/wake.sh build   install what is missing and build only
#   tools/wake.sh package install what is missing, build, and make the Debian package
#                         (build/release/wake_VERSION_ARCH.deb: `apt install ./wake_*.deb`,
#                         then `systemctl enable --now waked`; docs/daemon.md, "Deployment"),
#                         checked by lintian
#
# On Debian 12 each command installs the Debian packages it needs that are missing (one
# `apt-get update` first, only when something is missing), then configures and builds with
# CMake's release preset into build/release.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

# Everything the build and the tests need, by Debian package name.
packages=(
    cmake ninja-build g++ pkg-config
    libgtest-dev libgmock-dev libbenchmark-dev
    libstb-dev libgeographiclib-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
    libasio-dev libprotobuf-dev protobuf-compiler libspdlog-dev
    gpsd-clients  # gpsdecode: the conformance oracle for the AIS decoder
    iproute2 util-linux  # ip and unshare: the multicast test's own network namespace
    # wake-view and its render tests: GLFW, libepoxy, GLM, Dear ImGui; Xvfb and Mesa's
    # software GL (llvmpipe) for pictures without a display
    libglfw3-dev libepoxy-dev libglm-dev libimgui-dev xvfb xauth libgl1-mesa-dri
    xdotool  # keys pressed as a user would, in wake-view's test
    # The Debian package (tools/wake.sh package and its test): dpkg-shlibdeps (dpkg-dev) for
    # its Depends, lintian to check it
    dpkg-dev lintian
    # The CAN tests (label vcan): can-utils (candump, canplayer) as the peer tools; where this
    # kernel has no CAN, tools/vcan-vm boots Debian's kernel under qemu with a busybox initramfs
    qemu-system-x86 busybox-static can-utils
    # The Modbus feed: libmodbus; its peers in the tests: pymodbus's server, mbpoll, and socat
    # for the pseudo-terminal pair an RTU line runs over
    libmodbus-dev python3-pymodbus python3-serial-asyncio mbpoll socat
    # The man pages: help2man makes each from its executable's --help and --version (docs/man);
    # man-db's man -l and groff check them in the tests
    help2man man-db groff-base
    # waked under systemd: sd_notify and the journal's priorities (libsystemd); the unit's
    # tests: systemd-analyze verify and security, strace for the system calls it makes
    libsystemd-dev systemd strace
    # DDS (the dds:// output, source and clients): Fast DDS and its IDL compiler, which runs on
    # Java; Cyclone DDS, a second vendor, reads and writes the same topics in the interop tests
    libfastrtps-dev fastddsgen default-jre-headless cyclonedds-dev cyclonedds-tools
    # The web port (http://): websocketpp for HTTP and WebSocket; the page's tests drive
    # Debian's chromium headless (puppeteer-core, from web/package-lock.json; node as for canboatjs)
    libwebsocketpp-dev chromium
    # The Signal K source (signalk://, signalks://): libcurl for its HTTP, OpenSSL for TLS
    libcurl4-openssl-dev libssl-dev
)

# What `fuzz` needs besides: clang and its libFuzzer/sanitizer runtimes.
fuzz_packages=(clang-14 libclang-rt-14-dev)
fuzz_targets=(codec_decoder can_decoder ship_state_datagram client_message server_message http_request web_request
              daemon_config scenario modbus_answer signalk_delta dis_pdu)

log() { printf 'wake.sh: %s\n' "$*" >&2; }

# ensure_packages [PACKAGE...]: installs those missing (default: the build's own list).
ensure_packages() {
    local missing=() p
    [ $# -gt 0 ] || set -- "${packages[@]}"
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    local sudo=()
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || { log "need root (or sudo) to install: ${missing[*]}"; exit 1; }
        sudo=(sudo)
    fi
    log "installing: ${missing[*]}"
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# The NMEA 2000 conformance oracle: canboat's own decoder, @canboat/canboatjs (its analyzerjs
# reads candump logs), from the npm registry into build/npm, where the conformance test looks.
canboatjs_version=3.20.0
ensure_canboatjs() {
    local dir="$root/build/npm"
    [ -x "$dir/node_modules/.bin/analyzerjs" ] && return 0
    command -v npm >/dev/null || ensure_packages nodejs npm
    log "installing @canboat/canboatjs@$canboatjs_version into $dir"
    mkdir -p "$dir"
    npm install --prefix "$dir" --no-audit --no-fund --no-save --loglevel=error \
        "@canboat/canboatjs@$canboatjs_version"
}

# The peers of the Signal K and DIS sources' tests and benchmarks: signalk-server, the reference
# Signal K server (tests/interop/signalk/signalk_server.mjs starts it), and open-dis, a DIS 6/7
# codec (tests/interop/dis/open_dis.mjs), from the npm registry into build/npm-peers, a prefix of
# their own: an `npm install --no-save` into build/npm would prune canboatjs. The tests need
# them, so a failed install stops here as canboatjs's does.
signalk_server_version=2.23.0
open_dis_version=1.3.6
ensure_peers() {
    local dir="$root/build/npm-peers"
    grep -qs "\"version\": \"$signalk_server_version\"" "$dir/node_modules/signalk-server/package.json" &&
        grep -qs "\"version\": \"$open_dis_version\"" "$dir/node_modules/open-dis/package.json" && return 0
    command -v npm >/dev/null || ensure_packages nodejs npm
    log "installing signalk-server@$signalk_server_version and open-dis@$open_dis_version into $dir"
    mkdir -p "$dir"
    npm install --prefix "$dir" --no-audit --no-fund --no-save --loglevel=error \
        "signalk-server@$signalk_server_version" "open-dis@$open_dis_version"
}

# The browser page (web/): its pinned packages from web/package-lock.json, then the page built
# into web/dist, which waked embeds. The build is deterministic and web/dist is committed, so
# rebuilding leaves the tree as it is, and a machine without npm builds from web/dist as it is.
ensure_web() {
    if ! command -v npm >/dev/null; then
        log "no npm: waked embeds web/dist as committed"
        return 0
    fi
    if [ ! -d "$root/web/node_modules" ] ||
        [ "$root/web/package-lock.json" -nt "$root/web/node_modules/.package-lock.json" ]; then
        log "installing the page's packages (npm ci in web/)"
        npm ci --prefix "$root/web" --no-audit --no-fund --loglevel=error
    fi
    node "$root/web/build.mjs"
}

build() {
    ensure_packages
    ensure_canboatjs
    ensure_peers
    ensure_web
    cmake --preset release >/dev/null
    cmake --build --preset release
}

# The demo's web port: the page at http://127.0.0.1:8080/.
demo_web=http://127.0.0.1:8080

demo() {
    build
    local out="$root/out/demo" bin="$root/build/release"
    mkdir -p "$out"
    rm -f "$out/waked.out"

    # The model alone first: the harbour scenario straight through wake-snapshot.
    "$bin/tools/wake-snapshot/wake-snapshot" --scenario config/scenarios/harbour.toml \
        --seconds 30 --png "$out/harbour-model.png" --side-png "$out/harbour-model-side.png" \
        > "$out/model-summary.json"

    # Then the whole chain: waked, the bridge simulator feeding it, wake-tap watching.
    local pids=()
    trap 'kill "${pids[@]}" 2>/dev/null; wait 2>/dev/null' EXIT
    "$bin/src/daemon/waked" --config config/demo.toml --web "$demo_web" > "$out/waked.out" \
        2> "$out/waked.log" &
    local waked_pid=$!
    pids+=("$waked_pid")
    local tries=0
    until grep -q '^waked ready' "$out/waked.out" 2>/dev/null; do
        kill -0 "$waked_pid" 2>/dev/null || { cat "$out/waked.log" >&2; log "waked did not start"; exit 1; }
        tries=$((tries + 1))
        [ "$tries" -lt 200 ] || { log "waked printed no readiness line"; exit 1; }
        sleep 0.05
    done
    local ready stream source
    ready=$(head -n 1 "$out/waked.out")
    stream=$(sed -n 's/.* stream=\([^ ]*\).*/\1/p' <<< "$ready")
    source=$(sed -n 's/.* sources=udp:\/\/\([^ ,]*\).*/\1/p' <<< "$ready")
    echo "$ready"
    "$bin/tools/wake-bridge-sim/wake-bridge-sim" --scenario config/scenarios/harbour.toml \
        --udp "$source" --seconds 90 2> "$out/bridge-sim.log" &
    pids+=($!)
    # Two frames per simulated second for 30 s, then the picture.
    "$bin/tools/wake-tap/wake-tap" "$stream" --json --rate 2 --frames 60 --encoding int16-delta \
        --png "$out/harbour.png" > "$out/tap.jsonl"
    # The render client: live where there is a display (close its window to go on), otherwise
    # headless under an X server of its own, a top view and a view from astern of the own ship.
    local view="$bin/tools/wake-view/wake-view"
    if [ -x "$view" ]; then
        if [ -n "${DISPLAY:-}" ] && [ -z "${WAKE_DEMO_HEADLESS:-}" ]; then
            log "wake-view: the live viewer (keys: wake-view --help; Q quits)"
            "$view" "$stream" || true
        else
            tests/render/xvfb.sh "$view" "$stream" --screenshot "$out/view-top.png" \
                --camera top --after-frames 10 > "$out/view.log"
            tests/render/xvfb.sh "$view" "$stream" --screenshot "$out/view-follow.png" \
                --camera follow:own --after-frames 10 >> "$out/view.log"
        fi
    fi
    # The page (docs/viewer.md, "In a browser"): opened where there is a display, otherwise a
    # screenshot of it in headless Chromium (web/tools/smoke.mjs), a top view and one following
    # the own ship.
    if [ -n "${DISPLAY:-}" ] && [ -z "${WAKE_DEMO_HEADLESS:-}" ]; then
        log "the page: $demo_web/ (close the browser to finish)"
        chromium "$demo_web/?camera=follow:own" 2> /dev/null || xdg-open "$demo_web/" || true
    elif [ -d web/node_modules ] && command -v chromium > /dev/null; then
        node web/tools/smoke.mjs "$demo_web/?camera=top&half=300" --wait-state streaming \
            --screenshot "$out/page-top.png" > "$out/page.log" 2>&1 ||
            log "the page's screenshot failed: $out/page.log"
        node web/tools/smoke.mjs "$demo_web/?camera=follow:own" --wait-state streaming \
            --screenshot "$out/page-follow.png" >> "$out/page.log" 2>&1 ||
            log "the page's screenshot failed: $out/page.log"
    fi
    kill -TERM "${pids[@]}" 2>/dev/null
    wait 2>/dev/null
    trap - EXIT

    echo
    echo "harbour scenario, 30 s through waked at 60 Hz:"
    echo "  top view (waked, as wake-tap received it): $out/harbour.png"
    echo "  top view (model alone, wake-snapshot):     $out/harbour-model.png"
    if [ -f "$out/view-top.png" ]; then
        echo "  wake-view, top view:                       $out/view-top.png"
        echo "  wake-view, following the own ship:         $out/view-follow.png"
    fi
    if [ -f "$out/page-top.png" ]; then
        echo "  the page ($demo_web/), top view:           $out/page-top.png"
        echo "  the page, following the own ship:          $out/page-follow.png"
    fi
    echo "  last frame: $(tail -n 1 "$out/tap.jsonl" | cut -c1-600)"
    echo "  logs: $out/waked.log, $out/bridge-sim.log"
}

run_tests() {
    build
    # The CAN tests need vcan0: in a network namespace of their own where this kernel has CAN,
    # otherwise in tools/vcan-vm's VM, whose kernel is fetched once here rather than inside a
    # test's time (tests/vcan/run.sh chooses).
    if ! { unshare -n true && unshare -n sh -c 'ip link add dev vcan0 type vcan'; } 2>/dev/null; then
        log "no CAN in this kernel: the vcan tests run in tools/vcan-vm"
        tools/vcan-vm --prepare
    fi
    ctest --preset release -j "$(nproc)" --timeout 600
}

fuzz() {
    local seconds=${1:-60}
    ensure_packages "${packages[@]}" "${fuzz_packages[@]}"
    cmake --preset fuzz >/dev/null
    cmake --build --preset fuzz
    local out="$root/out/fuzz" t d
    for t in "${fuzz_targets[@]}"; do
        mkdir -p "$out/corpus/$t" "$out/crashes/$t"
        # The first directory is where libFuzzer writes what it finds; the rest it only reads.
        local dirs=("$out/corpus/$t") opts=()
        for d in "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t"; do
            [ -d "$d" ] && dirs+=("$d")
        done
        if [ "$t" = codec_decoder ]; then
            # Real captures, read where they lie (never copied into the tree).
            for d in ../shared/corpora/gpsd ../shared/corpora/gpsd-daemon; do
                [ -d "$d" ] && dirs+=("$d")
            done
            opts+=(-dict=tests/fuzz/nmea.dict -max_len=4096)
        elif [ "$t" = can_decoder ]; then
            [ -d ../shared/corpora/canboat ] && dirs+=(../shared/corpora/canboat)
            opts+=(-max_len=4096)
        fi
        log "fuzzing $t for ${seconds} s"
        build/fuzz/tests/fuzz/fuzz_"$t" -max_total_time="$seconds" -print_final_stats=1 \
            -artifact_prefix="$out/crashes/$t/" "${opts[@]}" "${dirs[@]}" \
            > "$out/$t.log" 2>&1 || log "$t: a finding, see $out/$t.log and $out/crashes/$t/"
        grep -E '^#[0-9]+[[:space:]]+DONE|^stat::number_of_executed_units|^stat::average_exec_per_sec' \
            "$out/$t.log" | sed "s/^/  $t: /" >&2 || true
    done
    log "each crash found is a file in $out/crashes/<target>/: keep it in" \
        "tests/fuzz/regressions/<target>/ with the fix"
}

bench() {
    build
    build/release/tests/bench/wake-bench-model "$@"
}

# The pictures the README and docs/model.md show, redrawn from the scenarios: the same scenario,
# seed and binary give the same bytes, so a changed picture is a changed model.
pictures() {
    ensure_packages
    cmake --preset release >/dev/null
    cmake --build --preset release --target wake-snapshot
    local snap="$root/build/release/tools/wake-snapshot/wake-snapshot" out="$root/docs/images"
    mkdir -p "$out"

    # wake-snapshot draws the side view at the top view's width and half its height, framed
    # like the top view: the harbour's 1200x300 side view takes a run of its own at 1200x600.
    "$snap" --scenario config/scenarios/harbour.toml --seconds 30 --size 1200x750 \
        --png "$out/harbour.png" > /dev/null
    "$snap" --scenario config/scenarios/harbour.toml --seconds 30 --size 1200x600 \
        --side-png "$out/harbour-side.png" > /dev/null

    # The turn scenario holds east until 40 s: at 35 s it is a straight run, at 70 s it has
    # turned 90° to port. physical is the default; config/paper-mode.toml selects the paper's.
    local mode run name seconds
    local -a classes
    for mode in physical paper; do
        classes=()
        [ "$mode" = paper ] && classes=(--classes config/paper-mode.toml)
        for run in straight:35 turn:70; do
            name=${run%%:*}
            seconds=${run#*:}
            "$snap" --scenario config/scenarios/turn.toml --seconds "$seconds" --size 800x500 \
                "${classes[@]}" --png "$out/$name-$mode.png" \
                --side-png "$out/$name-$mode-side.png" > /dev/null
        done
    done
    log "pictures written to $out"
}

package() {
    build
    (cd build/release && cpack -G DEB)
    local deb
    deb=$(ls -t build/release/wake_*.deb | head -n 1)
    lintian --fail-on error "$deb"
    log "package: $deb (install: apt install ./$deb)"
}

case "${1:-}" in
    demo) demo ;;
    package) package ;;
    test) run_tests ;;
    fuzz) shift; fuzz "$@" ;;
    bench) shift; bench "$@" ;;
    build) build ;;
    pictures) pictures ;;
    *) echo "usage: tools/wake.sh demo|test|bench|build|package|pictures|fuzz [SECONDS]" >&2; exit 2 ;;
esac
