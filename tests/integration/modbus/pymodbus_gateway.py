#!/usr/bin/python3
"""A bridge gateway nobody here wrote: pymodbus's TCP server holding one vessel's state.

The registers are laid out by this script alone, with Python's struct, in the map "bridge" that
modbus_interop_test.cpp gives waked (keep the two in step): input registers numbered from 1 as
a gateway's manual would (address_base = 1), every multi-register value in a word order other
than ABCD, angles in radians and speeds in m/s, a name with the bytes of each register
swapped, a coil for the vessel's validity and a holding register for one field's.

pymodbus (3.0) keeps its data blocks one address off the wire's unless zero_mode is set: a
request for register 0 reads the block's value 1. The server here leaves zero_mode at its
default, so every value is put one place up, as a user of pymodbus's defaults would have to.

Prints "pymodbus-gateway ready port=N" once it listens (on 127.0.0.1, port 0 unless given), and
runs until killed. --silent-after N: stops answering (keeps the connection, says nothing)
after N requests, a hung slave.
"""
import argparse
import asyncio
import math
import struct
import sys

from pymodbus.datastore import (ModbusSequentialDataBlock, ModbusServerContext,
                                ModbusSlaveContext)
from pymodbus.server import StartAsyncTcpServer
from pymodbus.server.async_io import ModbusBaseRequestHandler

# The vessel, in the units a person would write.
LAT_DEG = 51.9512345
LON_DEG = 4.0498765
HEADING_DEG = 123.4
SOG_KN = 12.3
COG_DEG = 124.0
ROT_DEG_PER_MIN = 6.0
LENGTH_M = 85.0
BEAM_M = 14.2
MMSI = 244123456
NAME = "PYMODBUS"


def words(fmt, value, order):
    """The registers of `value` packed big-endian by `fmt`, then put in `order` (the letters of
    ABCD name the value's bytes, most significant first)."""
    raw = struct.pack(">" + fmt, value)
    regs = [raw[i:i + 2] for i in range(0, len(raw), 2)]
    if order in ("CDAB", "DCBA"):
        regs.reverse()
    if order in ("BADC", "DCBA"):
        regs = [r[::-1] for r in regs]
    return [struct.unpack(">H", r)[0] for r in regs]


def text_registers(text, count):
    """ASCII two characters a register, space padded, the two bytes of each swapped."""
    data = text.ljust(2 * count).encode("ascii")
    return [data[i + 1] << 8 | data[i] for i in range(0, 2 * count, 2)]


def registers():
    """Input registers by PDU address (0-based, as sent) and the holding registers."""
    inputs = {}

    def put(address, regs):
        for i, r in enumerate(regs):
            inputs[address + i] = r

    put(0, words("d", LAT_DEG, "DCBA"))
    put(4, words("d", LON_DEG, "DCBA"))
    put(10, words("f", math.radians(HEADING_DEG), "CDAB"))
    put(12, words("f", SOG_KN * 1852.0 / 3600.0, "BADC"))
    put(14, words("h", round(math.radians(ROT_DEG_PER_MIN) / 60.0 / 0.0001), "ABCD"))
    put(15, words("I", round(COG_DEG / 0.0001), "CDAB"))
    put(17, words("H", round(LENGTH_M / 0.1), "ABCD"))
    put(18, words("H", round(BEAM_M / 0.1), "ABCD"))
    put(19, words("I", MMSI, "CDAB"))
    put(21, text_registers(NAME, 6))
    put(27, words("H", 0xFFFF, "ABCD"))  # heading_magnetic: not available
    put(28, words("H", 1234, "ABCD"))  # stw 12.34 kn, but its validity register is 0
    holding = {0: 0}  # stw's validity: clear
    return inputs, holding


def block(values, size):
    """A pymodbus block with the value of PDU address a at a + 1 (see above)."""
    data = [0] * (size + 1)
    for address, v in values.items():
        data[address + 1] = v
    return ModbusSequentialDataBlock(0, data)


def hang_after(after):
    """Makes the server read every request but answer only the first `after`: a slave that
    has hung with its connection open."""
    original = ModbusBaseRequestHandler.execute
    count = [0]

    def execute(self, request, *addr):
        count[0] += 1
        if count[0] <= after:
            original(self, request, *addr)

    ModbusBaseRequestHandler.execute = execute


async def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--port", type=int, default=0)
    parser.add_argument("--silent-after", type=int, default=-1)
    args = parser.parse_args()
    inputs, holding = registers()
    slave = ModbusSlaveContext(
        di=block({}, 8), co=block({0: 1}, 8), hr=block(holding, 8), ir=block(inputs, 64))
    context = ModbusServerContext(slaves=slave, single=True)
    server = await StartAsyncTcpServer(
        context=context, address=("127.0.0.1", args.port), defer_start=True)
    if args.silent_after >= 0:
        hang_after(args.silent_after)
    task = asyncio.create_task(server.serve_forever())
    await server.serving
    port = server.server.sockets[0].getsockname()[1]
    print(f"pymodbus-gateway ready port={port}", flush=True)
    await task


if __name__ == "__main__":
    try:
        asyncio.run(main())
    except KeyboardInterrupt:
        sys.exit(0)
