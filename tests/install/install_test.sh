#!/usr/bin/env bash
# Installed as a user installs it: `cmake --install` of this build tree into a temporary prefix
# (DESTDIR), then the installed waked run with the installed configuration until its readiness
# line, the installed tools' --help, and a render host's program built against the installed
# client library with find_package(wake).
#
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/wake-install.XXXXXX")
waked_pid=
cleanup() {
    [ -n "$waked_pid" ] && kill "$waked_pid" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

prefix=/opt/wake-test
root=$work/root
DESTDIR=$root cmake --install "$build" --prefix "$prefix" >"$work/install.log"
p=$root$prefix

for f in sbin/waked bin/wake-tap bin/wake-decode bin/wake-replay bin/wake-bridge-sim \
         bin/wake-snapshot etc/wake/waked.toml etc/wake/vessel-classes.toml \
         etc/wake/modbus/default.toml lib/systemd/system/waked.service \
         share/wake/proto/wake/v1/stream.proto share/wake/proto/wake/v1/ship_state.proto \
         share/wake/scenarios/harbour.toml share/doc/wake/README.md \
         include/wake/stream/wire.hpp include/wake/wake/v1/stream.pb.h \
         lib/cmake/wake/wake-config.cmake lib/cmake/wake/wake-config-version.cmake; do
    [ -e "$p/$f" ] || fail "not installed: $prefix/$f"
done
# The installed configuration is the one in the source tree, byte for byte.
cmp "$p/etc/wake/waked.toml" "$source/config/waked.toml" || fail "waked.toml differs"
cmp "$p/etc/wake/modbus/default.toml" "$source/config/modbus/default.toml" || fail "default.toml differs"
cmp "$p/lib/systemd/system/waked.service" "$source/packaging/systemd/waked.service" || fail "the unit differs"

# The installed daemon with the installed configuration, on ephemeral loopback ports, until
# its readiness line (read from a pipe, with a deadline; no sleeps), then stopped by PID.
mkfifo "$work/out"
"$p/sbin/waked" --config "$p/etc/wake/waked.toml" --source udp://127.0.0.1:0 \
    --stream tcp://127.0.0.1:0 --metrics http://127.0.0.1:0 >"$work/out" 2>"$work/waked.log" &
waked_pid=$!
exec 3<"$work/out"
line=
read -r -t 30 line <&3 || fail "no readiness line from the installed waked: $(cat "$work/waked.log")"
[[ $line =~ ^waked\ ready\ stream=tcp://127\.0\.0\.1:[0-9]+\ sources=udp://127\.0\.0\.1:[0-9]+\ metrics=http://127\.0\.0\.1:[0-9]+$ ]] ||
    fail "unexpected readiness line: $line"
echo "installed waked: $line"
kill -TERM "$waked_pid"
wait "$waked_pid" || fail "the installed waked did not exit 0 on SIGTERM"
waked_pid=

for t in wake-tap wake-decode wake-replay wake-bridge-sim wake-snapshot; do
    "$p/bin/$t" --help >/dev/null || fail "$t --help failed"
done
# A tool with the installed data: the harbour scenario's summary.
"$p/bin/wake-snapshot" --scenario "$p/share/wake/scenarios/harbour.toml" --seconds 2 \
    >"$work/snapshot.json" || fail "wake-snapshot on the installed scenario failed"
grep -q '"vessels"' "$work/snapshot.json" || fail "wake-snapshot printed no vessels"

# A render host's build: find_package(wake) from the installed prefix, wake::client alone.
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja \
    -DCMAKE_PREFIX_PATH="$p" -DCMAKE_BUILD_TYPE=Release >"$work/consumer.log" 2>&1 ||
    fail "find_package(wake) failed: $(cat "$work/consumer.log")"
cmake --build "$work/consumer" >>"$work/consumer.log" 2>&1 ||
    fail "the consumer did not build: $(tail -n 30 "$work/consumer.log")"
out=$("$work/consumer/consumer") || fail "the consumer failed: $out"
[ "$out" = "consumer ok" ] || fail "the consumer said: $out"
grep -q "wake_DIR:PATH=$p/lib/cmake/wake" "$work/consumer/CMakeCache.txt" ||
    fail "the consumer found another wake: $(grep wake_DIR "$work/consumer/CMakeCache.txt")"
echo "install_test: ok"
