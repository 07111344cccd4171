#!/bin/sh
# The page's own modules under node (web/test): its births decoder, stream parsing, live set,
# cameras, view address and build, and its positions at the recorded stream's last tick against
# the C++ client library's (wake-births-positions). Needs web/node_modules (tools/wake.sh
# installs it with `npm ci` from web/package-lock.json).
# usage: node_tests.sh SOURCE_DIR WAKE_BIRTHS_POSITIONS
set -eu
src=$1
positions=$2
if [ ! -d "$src/web/node_modules" ]; then
    echo "node_tests.sh: $src/web/node_modules is missing: run tools/wake.sh build (npm ci in web/)" >&2
    exit 1
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$positions" "$src/tests/render/golden/harbour-births.wake" "$dir/reference.json"
cd "$src"
WAKE_REFERENCE_POSITIONS="$dir/reference.json" node --test web/test/
