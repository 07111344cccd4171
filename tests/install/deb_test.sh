#!/usr/bin/env bash
# The Debian package as `tools/wake.sh package` makes it, from this build tree, into a temporary
# directory: its files (dpkg-deb -c), its control data (Depends from the shared libraries,
# conffiles, maintainer scripts that enable the unit the Debian way) and lintian's verdict
# (no errors).
#
#   deb_test.sh BUILD_DIR
set -euo pipefail
build=$1
work=$(mktemp -d "${TMPDIR:-/tmp}/wake-deb.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "deb_test: $*" >&2; exit 1; }

(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" >"$work/cpack.log" 2>&1) ||
    fail "cpack failed: $(tail -n 20 "$work/cpack.log")"
deb=$(ls "$work"/wake_*.deb 2>/dev/null | head -n 1)
[ -n "$deb" ] || fail "no package made: $(tail -n 20 "$work/cpack.log")"
echo "package: $(basename "$deb")"

dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|' >"$work/files"
for f in /usr/sbin/waked /usr/bin/wake-tap /usr/bin/wake-decode /usr/bin/wake-replay \
         /usr/bin/wake-bridge-sim /usr/bin/wake-snapshot \
         /etc/wake/waked.toml /etc/wake/vessel-classes.toml /etc/wake/modbus/default.toml \
         /lib/systemd/system/waked.service \
         /usr/share/wake/proto/wake/v1/stream.proto /usr/share/doc/wake/copyright \
         /usr/share/doc/wake/changelog.gz /usr/share/man/man8/waked.8.gz \
         /usr/share/man/man1/wake-tap.1.gz /usr/share/man/man1/wake-decode.1.gz \
         /usr/share/man/man1/wake-replay.1.gz /usr/share/man/man1/wake-bridge-sim.1.gz \
         /usr/share/man/man1/wake-snapshot.1.gz \
         /usr/include/wake/stream/wire.hpp /usr/lib/cmake/wake/wake-config.cmake; do
    grep -qx "$f" "$work/files" || fail "not in the package: $f"
done
# Nothing outside the places a package may use.
if grep -vE '^/(usr|etc|lib)/' "$work/files" | grep -v '/$' | grep -q .; then
    fail "files outside /usr, /etc, /lib: $(grep -vE '^/(usr|etc|lib)/' "$work/files" | grep -v '/$')"
fi

dpkg-deb -f "$deb" Package Version Architecture Depends >"$work/control"
grep -q '^Package: wake$' "$work/control" || fail "package name: $(cat "$work/control")"
# Depends computed from the executables' shared libraries, not written by hand.
for lib in libprotobuf libmodbus5 libc6 libstdc++6 libtomlplusplus3 init-system-helpers; do
    grep -q "^Depends:.*\b$lib" "$work/control" || fail "Depends lacks $lib: $(cat "$work/control")"
done
mkdir "$work/control.d"
dpkg-deb -e "$deb" "$work/control.d"
[ "$(sort "$work/control.d/conffiles")" = "$(printf '%s\n' /etc/wake/modbus/default.toml \
    /etc/wake/vessel-classes.toml /etc/wake/waked.toml)" ] ||
    fail "conffiles: $(cat "$work/control.d/conffiles")"
grep -q "deb-systemd-helper enable 'waked.service'" "$work/control.d/postinst" ||
    fail "postinst does not enable the unit"
grep -q "deb-systemd-invoke stop 'waked.service'" "$work/control.d/prerm" ||
    fail "prerm does not stop the unit"

# lintian (Debian's package checker): errors fail, warnings and notes are shown.
lintian --fail-on error --display-info "$deb" >"$work/lintian.log" 2>&1 ||
    fail "lintian found errors: $(cat "$work/lintian.log")"
echo "lintian: $(grep -c '^[EWIN]:' "$work/lintian.log" || true) tags, none an error"
sed 's/^/  /' "$work/lintian.log"
echo "deb_test: ok"
