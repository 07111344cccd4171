#!/usr/bin/env bash
# Runs a command on an X server of its own: Xvfb on the first free display, with Mesa's GL
# (llvmpipe), so that the render tests run the same with or without a desktop and never draw
# on a user's screen. Xvfb says its display number on a pipe once it is ready (-displayfd), so
# nothing sleeps; it is stopped by its PID when the command ends, and the command's status is
# this script's.
set -euo pipefail
if ! command -v Xvfb > /dev/null; then
    echo "xvfb.sh: Xvfb is not installed (Debian: xvfb; tools/wake.sh installs it)" >&2
    exit 2
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mkfifo "$dir/display"
Xvfb -displayfd 3 -screen 0 1920x1080x24 -nolisten tcp -noreset 3> "$dir/display" \
    2> "$dir/xvfb.log" &
xvfb=$!
stop() { kill "$xvfb" 2> /dev/null || true; wait "$xvfb" 2> /dev/null || true; }
trap 'stop; rm -rf "$dir"' EXIT
display=""
if ! read -r -t 30 display < "$dir/display" || [ -z "$display" ]; then
    echo "xvfb.sh: Xvfb did not start:" >&2
    cat "$dir/xvfb.log" >&2
    exit 2
fi
# Software rendering whatever the host has, so pictures are the same everywhere.
export DISPLAY=":$display" LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe
set +e
"$@"
status=$?
set -e
exit "$status"
