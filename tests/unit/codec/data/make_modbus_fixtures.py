#!/usr/bin/env python3
"""Writes modbus_registers.txt: values of every register type in every word order, as Python's
struct module lays their bytes out, independently of the codec (tests/unit/codec/modbus_test.cpp
reads them back). Run from this folder: python3 make_modbus_fixtures.py > modbus_registers.txt

Each line: TYPE ORDER VALUE REG... with VALUE as Python's repr of the value the registers hold
(a float32 after rounding to float32) and each register as 4 hex digits, in the order a poll
reads them (the first register the lowest address).

Orders, by where the big-endian bytes A B C D ... of the value land: ABCD as they are; CDAB the
16-bit words in reverse order; BADC the two bytes of each word swapped; DCBA the bytes reversed
(struct's little-endian layout)."""
import struct

FORMATS = {"u16": "H", "i16": "h", "u32": "I", "i32": "i", "f32": "f", "f64": "d"}
VALUES = {
    "u16": [0, 1, 359, 0x1234, 0x7FFF, 0xFFFE, 0xFFFF],
    "i16": [0, 1, -1, -12345, 32767, -32768],
    "u32": [0, 1, 0x12345678, 244123000, 0xFFFFFFFE, 0xFFFFFFFF],
    "i32": [0, -1, 519500000, -14172000, 2147483647, -2147483648],
    "f32": [0.0, -0.0, 1.5, 359.9, -71.5836636, 12.3456, 3.4e38, 1e-38],
    "f64": [0.0, 1.0, 51.9500013, -71.58366361234, 180.0, 1e-300, -2.5e300],
}


def words(data):
    return [data[i] << 8 | data[i + 1] for i in range(0, len(data), 2)]


def layouts(fmt, value):
    big = struct.pack(">" + fmt, value)
    return {
        "ABCD": words(big),
        "CDAB": list(reversed(words(big))),
        "BADC": words(bytes(b for i in range(0, len(big), 2) for b in (big[i + 1], big[i]))),
        "DCBA": words(struct.pack("<" + fmt, value)),
    }


for name, fmt in FORMATS.items():
    for value in VALUES[name]:
        if fmt == "f":
            value = struct.unpack(">f", struct.pack(">f", value))[0]
        for order, regs in layouts(fmt, value).items():
            print(name, order, repr(value), " ".join("%04X" % r for r in regs))
