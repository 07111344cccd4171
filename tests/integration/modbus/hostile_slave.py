#!/usr/bin/python3
"""A hostile Modbus slave: raw MBAP over TCP (or RTU frames on a pty), every answer wrong in one
chosen way, for modbus_test.cpp's HostileSlave tests.

It holds one vessel in the holding registers the map "hostile" of modbus_test.cpp reads (keep
the two in step): latitude and longitude as i32 in 1e-7 degrees at 0 and 2, true heading at 4
and speed over ground at 5 in tenths. Whatever the mode, the registers in an answer are those,
so that a master that believed a wrong answer would track the vessel; in mode "good" the
answers are right, the control that the map and the registers do track.

Modes (--mode), each answering every read request of function 1, 3 or 4:
  good              the right answer
  unit              the unit id (RTU: slave address) 6 above the one asked (unit 1: 7)
  transaction       the transaction id one above the request's
  function          function 4 to a request of 3 (and 3 to 4, 2 to 1), the data as asked
  protocol          MBAP protocol id 1
  length0           MBAP length 0, the rest as the right answer
  length65535       MBAP length 65535, the rest as the right answer
  short             a register fewer, the MBAP length and byte count agreeing with it
  truncated         the right MBAP header and half the PDU, then nothing more for that request
  trickle           the right answer, one byte every 0.4 s
  exception:CODE    an exception answer with CODE (0..255)

Prints "hostile-slave ready port=N" (TCP, on 127.0.0.1, port 0 unless given) or "hostile-slave
ready rtu=DEVICE" once it serves, and runs until killed. Written for these tests alone, from
Modbus Messaging on TCP/IP v1.0b §3.1.3 (MBAP) and Modbus over Serial Line v1.02 §2.5.1 (RTU).
"""
import argparse
import asyncio
import os
import struct
import sys
import termios
import time
import tty

LAT_DEG = 51.9612345
LON_DEG = 4.0612345
HEADING_DEG = 77.7
SOG_KN = 5.5
TRICKLE_S = 0.4


def holding_registers():
    regs = list(struct.unpack(">HHHH", struct.pack(">ii", round(LAT_DEG * 1e7),
                                                    round(LON_DEG * 1e7))))
    regs += [round(HEADING_DEG * 10), round(SOG_KN * 10)]
    return regs


REGISTERS = holding_registers()


def data_of(function, address, count):
    """The data bytes of the right answer (Modbus Application Protocol v1.1b3 §6.1, 6.3, 6.4):
    registers past the image read 0, coils all set (valid)."""
    if function == 1:
        return bytes([0xFF] * ((count + 7) // 8))
    regs = [REGISTERS[a] if a < len(REGISTERS) else 0 for a in range(address, address + count)]
    return b"".join(struct.pack(">H", r) for r in regs)


def answer_pdu(mode, function, address, count):
    """The PDU of the answer in `mode`; the function code and data as the mode says."""
    if mode.startswith("exception:"):
        return bytes([function | 0x80, int(mode.split(":")[1])])
    data = data_of(function, address, count)
    if mode == "short":
        data = data[:-2] if function != 1 else data[:-1]
    out_function = function
    if mode == "function":
        out_function = {1: 2, 3: 4, 4: 3}.get(function, function)
    return bytes([out_function, len(data)]) + data


def crc16(data):
    """CRC-16/MODBUS (Modbus over Serial Line v1.02 §6.2.2)."""
    crc = 0xFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    return crc


async def serve_tcp(mode, reader, writer):
    try:
        while True:
            header = await reader.readexactly(7)
            tid, _pid, length, unit = struct.unpack(">HHHB", header)
            pdu = await reader.readexactly(length - 1)
            function, address, count = struct.unpack(">BHH", pdu[:5])
            body = answer_pdu(mode, function, address, count)
            out_tid = (tid + 1) & 0xFFFF if mode == "transaction" else tid
            out_pid = 1 if mode == "protocol" else 0
            out_unit = (unit + 6) & 0xFF if mode == "unit" else unit
            out_len = {"length0": 0, "length65535": 65535}.get(mode, len(body) + 1)
            frame = struct.pack(">HHHB", out_tid, out_pid, out_len, out_unit) + body
            if mode == "truncated":
                writer.write(frame[:7 + len(body) // 2])
                await writer.drain()
            elif mode == "trickle":
                for b in frame:
                    writer.write(bytes([b]))
                    await writer.drain()
                    await asyncio.sleep(TRICKLE_S)
            else:
                writer.write(frame)
                await writer.drain()
    except (asyncio.IncompleteReadError, ConnectionError):
        pass
    finally:
        writer.close()


async def main_tcp(mode, port):
    server = await asyncio.start_server(lambda r, w: serve_tcp(mode, r, w), "127.0.0.1", port)
    print("hostile-slave ready port=%d" % server.sockets[0].getsockname()[1], flush=True)
    async with server:
        await server.serve_forever()


def main_rtu(mode, device):
    fd = os.open(device, os.O_RDWR | os.O_NOCTTY)
    tty.setraw(fd)
    termios.tcflush(fd, termios.TCIOFLUSH)
    print("hostile-slave ready rtu=%s" % device, flush=True)
    pending = b""
    while True:
        chunk = os.read(fd, 256)
        if not chunk:
            return
        pending += chunk
        # Requests are 8 bytes: slave, function, address, quantity, CRC.
        while len(pending) >= 8:
            request, pending = pending[:8], pending[8:]
            slave, function, address, count = struct.unpack(">BBHH", request[:6])
            body = answer_pdu(mode, function, address, count)
            out_slave = (slave + 6) & 0xFF if mode == "unit" else slave
            frame = bytes([out_slave]) + body
            frame += struct.pack("<H", crc16(frame))
            if mode == "trickle":
                for b in frame:
                    os.write(fd, bytes([b]))
                    time.sleep(TRICKLE_S)
            else:
                os.write(fd, frame)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mode", default="good")
    parser.add_argument("--port", type=int, default=0)
    parser.add_argument("--rtu", help="serve RTU on this serial device instead of TCP")
    args = parser.parse_args()
    if args.rtu:
        main_rtu(args.mode, args.rtu)
    else:
        asyncio.run(main_tcp(args.mode, args.port))


if __name__ == "__main__":
    sys.exit(main())
