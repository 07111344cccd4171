#!/usr/bin/env bash
# tests/vcan/run.sh COMMAND [ARG...]: runs a vcan test binary where it has vcan0 up and may make
# and break interfaces.
#
#   - inside tools/vcan-vm's VM (WAKE_VCAN_VM=1), or wherever vcan0 is already up and this
#     process may change links: as it is;
#   - where this kernel has CAN and a network namespace can be made: in a namespace of its own
#     (unshare -n), with lo, vcan0 and vcan1 made there, so the host's links are never touched;
#   - otherwise (no AF_CAN: `ip link add ... type vcan` fails): in tools/vcan-vm, which boots
#     Debian's kernel under qemu with them.
# Its exit status is the command's. It never skips: where none of these can be had, it fails
# and says why.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
[ $# -gt 0 ] || { echo "usage: $0 COMMAND [ARG...]" >&2; exit 2; }

if [ -n "${WAKE_VCAN_VM:-}" ] || [ -n "${WAKE_VCAN_NETNS:-}" ]; then
    exec "$@"
fi

# A namespace of its own, where the kernel has CAN.
if command -v unshare >/dev/null && unshare -n true 2>/dev/null &&
    unshare -n sh -c 'ip link add dev vcan0 type vcan' 2>/dev/null; then
    echo "run.sh: vcan0 in a network namespace of this host's kernel" >&2
    exec unshare -n env WAKE_VCAN_NETNS=1 bash -c '
        set -e
        ip link set lo up
        for i in vcan0 vcan1; do ip link add dev $i type vcan; ip link set $i up; done
        exec "$@"' run.sh "$@"
fi

echo "run.sh: this kernel has no CAN (ip link add type vcan fails): running in tools/vcan-vm" >&2
exec "$root/tools/vcan-vm" --timeout 840 -- "$@"
