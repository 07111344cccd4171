#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora (tests/fuzz/corpus/<target>/) from the unit tests'
own strings, so that a fuzzer starts from inputs that already reach past the parsers' first
checks. Run from anywhere; protoc (Debian's protobuf-compiler, which the build needs anyway)
encodes the protobuf seeds from text format. The files are committed; rerun this after
changing it, and commit what changes. Peer captures (../shared/corpora) are not copied here:
the codec target reads them where they lie (tests/fuzz/CMakeLists.txt, tools/wake.sh fuzz).
"""
import math
import pathlib
import shutil
import struct
import subprocess

root = pathlib.Path(__file__).resolve().parent
proto_dir = root.parent.parent / "proto"


def nmea(body, start="$"):
    x = 0
    for c in body.encode():
        x ^= c
    return f"{start}{body}*{x:02X}"


def tag(params):
    x = 0
    for c in params.encode():
        x ^= c
    return f"\\{params}*{x:02X}\\"


def varint(n):
    out = bytearray()
    while n >= 0x80:
        out.append((n & 0x7F) | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)


def encode(message, text):
    return subprocess.run(
        ["protoc", f"--proto_path={proto_dir}", f"--encode=wake.v1.{message}",
         "wake/v1/ship_state.proto", "wake/v1/stream.proto"],
        input=text.encode(), capture_output=True, check=True, cwd=proto_dir).stdout


def write(target, name, data):
    d = root / "corpus" / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data if isinstance(data, bytes) else data.encode("latin-1"))


for target in ["codec_decoder", "ship_state_datagram", "client_message", "server_message",
               "http_request", "daemon_config", "scenario"]:
    shutil.rmtree(root / "corpus" / target, ignore_errors=True)

# codec_decoder: 2 option bytes (bit 0 require_checksum, bit 1 fix checksums; max length / 2),
# then a datagram. From tests/unit/codec/*_test.cpp and the waked integration tests.
sentences = {
    "gga": nmea("GPGGA,120000.00,5157.0000,N,00403.0000,E,1,08,0.9,1.0,M,47.0,M,,"),
    "rmc": nmea("GPRMC,193221.00,A,5157.0000,N,00403.0000,E,12.5,090.0,161226,1.2,W,A"),
    "hdt": nmea("HEHDT,274.1,T"),
    "hdg": nmea("HCHDG,101.1,,,7.1,W"),
    "vhw": nmea("VDVHW,274.1,T,,M,12.0,N,22.2,K"),
    "vtg": nmea("GPVTG,090.0,T,,M,12.5,N,23.2,K,A"),
    "rot": nmea("TIROT,-3.5,A"),
    "ais1": "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A",
    "ais5": "!AIVDM,2,1,1,A,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,0*1C\r\n"
            "!AIVDM,2,2,1,A,88888888880,2*25",
    "ais18": "!AIVDM,1,1,,A,B52K>;h00Fc>jpUlNV@ikwpUoP06,0*4C",
    "ais19": "!AIVDM,1,1,,B,C5N3SRgPEnJGEBT>NhWAwwo862PaLELTBJ:V00000000S0D:R220,0*0B",
    "ais24": "!AIVDM,1,1,,A,H42O55i18tMET00000000000000,2*6D",
    "vdo": nmea("AIVDO,1,1,,,15RTgt0PAso;90TKcjM8h6g208CQ,0", "!"),
}
for name, s in sentences.items():
    write("codec_decoder", name, b"\x00\x00" + (s + "\r\n").encode())
    write("codec_decoder", name + "-checked", b"\x01\x00" + (s + "\r\n").encode())
tags = [
    tag("s:GP0001") + sentences["gga"],
    tag("s:2573135,c:1671620143") + "!AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0*5C",
    tag("s:HE0002,c:1474107266,n:5") + sentences["hdt"],
    tag("g:1-2-1234,s:GP0001,c:1474107266") + sentences["rmc"],
    tag("d:BRIDGE,s:HE0002,t:gyro") + sentences["hdt"],
    tag("r:1474107266,s:AI0003") + sentences["ais1"],
]
udpbc = b"UdPbC\x00"
for i, line in enumerate(tags):
    write("codec_decoder", f"tag-{i}", b"\x02\x00" + udpbc + (line + "\r\n").encode())
write("codec_decoder", "own-ship", b"\x00\x00" + "".join(
    sentences[k] + "\r\n" for k in ["gga", "hdt", "vhw", "rot"]).encode())
write("codec_decoder", "short-limit", b"\x00\x28" + (sentences["gga"] + "\r\n").encode())
write("codec_decoder", "split-lines", b"\x00\x00\r\n\r\n$A\r\n\n\r$B")

# ship_state_datagram: the datagram after "WKS1": records of a varint length and a ShipState.
states = [
    'key: "container" mmsi: 244123000 name: "NORTHERN CONCORD" lat_deg: 51.950539 '
    'lon_deg: 4.042421 heading_deg: 90 speed_kn: 18 length_m: 200 beam_m: 32',
    'key: "ferry" lat_deg: 51.946584 lon_deg: 4.048251 heading_deg: 0 speed_kn: 12 '
    'cog_deg: 1 sog_kn: 12.1 rate_of_turn_deg_min: -3 unix_time_s: 1765800000',
    'mmsi: 244456000',
]
records = [encode("ShipState", t) for t in states]
for i, r in enumerate(records):
    write("ship_state_datagram", f"one-{i}", varint(len(r)) + r)
write("ship_state_datagram", "three", b"".join(varint(len(r)) + r for r in records))

# client_message: a connection's bytes, delimited ClientMessages.
subscribes = [
    "subscribe { }",
    "subscribe { encoding: ENCODING_INT16 resolution_m: 0.05 include_particles: true }",
    'subscribe { vessel_keys: "container" vessel_keys: "ferry" max_rate_hz: 30 }',
    "subscribe { encoding: ENCODING_FLOAT32 include_particles: true max_rate_hz: 2 }",
]
msgs = [encode("ClientMessage", t) for t in subscribes]
for i, m in enumerate(msgs):
    write("client_message", f"subscribe-{i}", varint(len(m)) + m)
write("client_message", "resubscribe", b"".join(varint(len(m)) + m for m in msgs))
births_subscribe = encode("ClientMessage", "subscribe { mode: MODE_BIRTHS encoding: ENCODING_INT16 "
                          "resolution_m: 0.05 include_particles: true }")
write("client_message", "subscribe-births", varint(len(births_subscribe)) + births_subscribe)

# server_message: a server's bytes as the client receives them.
fleet = encode("ServerMessage", 'fleet { time_s: 1.5 tick: 90 origin_lat_deg: 51.95 '
               'origin_lon_deg: 4.05 vessels { key: "own" mmsi: 244000000 name: "OWN" '
               'east_m: 10 north_m: -5 heading_deg: 90 speed_kn: 12 length_m: 60 beam_m: 14 } }')
float32 = encode("ServerMessage", 'particles { tick: 90 time_s: 1.5 vessels { key: "own" '
                 'encoding: ENCODING_FLOAT32 runs { emitter: EMITTER_BOW count: 2 age_s: 0.5 } '
                 'positions: "\\000\\000\\200?\\000\\000\\000@\\000\\000@@'
                 '\\000\\000\\200@\\000\\000\\240@\\000\\000\\300@" } }')
int16 = encode("ServerMessage", 'particles { tick: 91 vessels { key: "own" encoding: '
               'ENCODING_INT16 resolution_m: 0.05 origin_east_m: 100 origin_north_m: -20 '
               'runs { emitter: EMITTER_SHIP_WAVE count: 2 age_s: 1 } '
               'positions: "\\002\\003\\004\\001\\001\\001" } }')
for name, m in [("fleet", fleet), ("float32", float32), ("int16", int16)]:
    write("server_message", name, varint(len(m)) + m)
write("server_message", "frame", b"".join(varint(len(m)) + m for m in [fleet, float32, int16]))


def zigzag(n):
    return (n << 1) ^ (n >> 63) if n >= 0 else ((-n) << 1) - 1


def text_bytes(data):
    return "".join(f"\\{b:03o}" for b in data)


# Births (BirthsFrame.VesselBirths.particles): a head varint (life × 2 + new az), az as f32,
# then zigzag position deltas and velocity quanta (QUANTIZED).
az = bytes([0xC3, 0xF5, 0x1C, 0xC1])  # -9.81 as a little-endian float32
quantized = (varint(10 * 2 + 1) + az + b"".join(varint(zigzag(v)) for v in [200, -40, 3, 5, -7, 9])
             + varint(12 * 2) + b"".join(varint(zigzag(v)) for v in [4, 1, -3, -2, 0, 11]))
live = encode("ServerMessage", 'births { tick: 90 time_s: 1.5 step_s: 0.016666666666666666 '
              'live_set: true vessels { key: "own" encoding: BIRTH_ENCODING_QUANTIZED '
              'resolution_m: 0.05 live_set: true run_emitters: EMITTER_BOW run_counts: 2 '
              f'run_ages: 3 particles: "{text_bytes(quantized)}" }} }}')
born = encode("ServerMessage", 'births { tick: 91 time_s: 1.51666 step_s: 0.016666666666666666 '
              'vessels { key: "own" encoding: BIRTH_ENCODING_QUANTIZED resolution_m: 0.05 '
              'run_emitters: EMITTER_SHIP_WAVE run_emitters: EMITTER_STERN run_counts: 1 '
              f'run_counts: 1 particles: "{text_bytes(quantized)}" }} }}')
for name, m in [("births-live-set", live), ("births", born)]:
    write("server_message", name, varint(len(m)) + m)
write("server_message", "births-stream",
      b"".join(varint(len(m)) + m for m in [fleet, live, fleet, born]))

# http_request: one limit byte (16 + 32 × value), then what a peer sends.
heads = {
    "prometheus": "GET /metrics HTTP/1.1\r\nHost: 127.0.0.1:9187\r\nUser-Agent: Prometheus/2.42.0"
                  "\r\nAccept: text/plain;version=0.0.4;q=1,*/*;q=0.1\r\n"
                  "X-Prometheus-Scrape-Timeout-Seconds: 10\r\n\r\n",
    "curl": "GET /metrics HTTP/1.1\r\nHost: localhost\r\nUser-Agent: curl/7.88.1\r\nAccept: */*"
            "\r\n\r\n",
    "http10": "GET /metrics?x=1 HTTP/1.0\r\n\r\n",
    "bare-lf": "GET /metrics HTTP/1.1\nHost: x\n\n",
    "post": "POST /metrics HTTP/1.1\r\nContent-Length: 0\r\n\r\n",
}
for name, h in heads.items():
    write("http_request", name, b"\xff" + h.encode())
write("http_request", "small-limit", b"\x02" + heads["curl"].encode())

# daemon_config and scenario: the shipped files are replayed where they lie
# (config/waked.toml, config/scenarios/); these are the loader tests' cases.
configs = {
    "minimal": "tick_hz = 60\n",
    "sources": 'stream = "tcp://127.0.0.1:0"\nmetrics = ""\nsources = ["udp://127.0.0.1:0"]\n'
               '[source."udp://127.0.0.1:0"]\npriority = 2\nown_key = "own"\n'
               "require_checksum = true\n",
    "origin": "log_interval_s = 0.5\n[origin]\nlat = 51.95\nlon = 4.05\n",
    "bad-range": "tick_hz = 60\nmax_vessels = -3\n",
    "class": "[class.tug]\ndefault_length_m = 30\n",
}
for name, c in configs.items():
    write("daemon_config", name, c)
scenarios = {
    "one-vessel": 'name = "t"\n[origin]\nlat = 51.95\nlon = 4.05\n[[vessel]]\nid = "a"\n'
                  'class = "ferry"\nlat = 51.95\nlon = 4.05\nheading_deg = 0\nspeed_kn = 12\n',
    "no-origin": 'name = "t"\n[[vessel]]\nid = "a"\nclass = "nope"\n',
}
for name, c in scenarios.items():
    write("scenario", name, c)

# dis_pdu: one datagram each. Entity State PDUs (IEEE 1278.1-2012 §7.2.2, 144 bytes and 16 per
# variable parameter record) of DIS 6 and 7, surface platforms and not, every dead-reckoning
# family; a Remove Entity (§7.5.3, 28 bytes); several PDUs bundled; truncated and lying ones.
# Positions by the closed-form WGS84 formulas, orientations from the body axes at the place.
shutil.rmtree(root / "corpus" / "dis_pdu", ignore_errors=True)


def dis_place(lat_deg, lon_deg, h_m=0.0):
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
    return ((n + h_m) * math.cos(lat) * math.cos(lon), (n + h_m) * math.cos(lat) * math.sin(lon),
            (n * (1 - e2) + h_m) * math.sin(lat))


def dis_axes(lat_deg, lon_deg):
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    north = (-math.sin(lat) * math.cos(lon), -math.sin(lat) * math.sin(lon), math.cos(lat))
    east = (-math.sin(lon), math.cos(lon), 0.0)
    down = (-math.cos(lat) * math.cos(lon), -math.cos(lat) * math.sin(lon), -math.sin(lat))
    return north, east, down


def dis_ship(lat_deg, lon_deg, heading_deg, speed_mps):
    """Euler angles (psi, theta, phi) and world velocity of a level ship on a heading."""
    north, east, down = dis_axes(lat_deg, lon_deg)
    h = math.radians(heading_deg)
    x = [math.cos(h) * n + math.sin(h) * e for n, e in zip(north, east)]
    y = [-math.sin(h) * n + math.cos(h) * e for n, e in zip(north, east)]
    z = list(down)
    angles = (math.atan2(x[1], x[0]), -math.asin(x[2]), math.atan2(y[2], z[2]))
    return angles, tuple(speed_mps * c for c in x)


def dis_entity_state(version=7, exercise=1, entity=(1, 1, 1), kind=(1, 3, 225, 4, 0, 0, 0),
                     place=(52.0, 4.0, 0.0), heading_deg=90.0, speed_mps=5.0, algorithm=2,
                     angular=(0.0, 0.0, 0.0), accel=(0.0, 0.0, 0.0), appearance=0,
                     marking=b"DDG 51", records=0, body=False, status=0):
    angles, velocity = dis_ship(place[0], place[1], heading_deg, speed_mps)
    if body:
        velocity = (speed_mps, 0.0, 0.0)
    length = 144 + 16 * records
    pdu = struct.pack(">BBBBIHBB", version, exercise, 1, 1, 0x10000001, length,
                      status if version >= 7 else 0, 0)
    pdu += struct.pack(">HHHBB", *entity, 2, records)
    pdu += struct.pack(">BBHBBBB", *kind) + struct.pack(">BBHBBBB", *kind)
    pdu += struct.pack(">3f", *velocity) + struct.pack(">3d", *dis_place(*place))
    pdu += struct.pack(">3f", *angles) + struct.pack(">I", appearance)
    pdu += struct.pack(">B15x3f3f", algorithm, *accel, *angular)
    pdu += struct.pack(">B11sI", 1, marking, 0)
    for i in range(records):
        pdu += struct.pack(">BBHIq", 0, 0, 0, 4096 + i, 0)  # an articulated part
    assert len(pdu) == length
    return pdu


def dis_remove_entity(receiving=(1, 1, 1)):
    return struct.pack(">BBBBIHBBHHHHHHI", 7, 1, 12, 5, 0x10000001, 28, 0, 0, 0xFFFF, 0xFFFF,
                       0xFFFF, *receiving, 7)


dis_seeds = {
    "es-v7-destroyer-rvw": dis_entity_state(algorithm=4, angular=(0.0, 0.0, 0.02),
                                            accel=(0.1, 0.0, 0.0), status=0x20),
    "es-v6-ferry-fpw": dis_entity_state(version=6, entity=(3, 7, 42), kind=(1, 3, 13, 80, 4, 0, 0),
                                        place=(-33.9, 151.2, 0.0), heading_deg=200.0,
                                        speed_mps=8.0, marking=b"MANLY"),
    "es-v7-sailboat-rvb": dis_entity_state(kind=(1, 3, 222, 85, 2, 0, 0), place=(40.6, -73.8, 0.0),
                                           heading_deg=45.0, speed_mps=3.0, algorithm=8,
                                           angular=(0.0, 0.0, -0.05), accel=(0.2, 0.0, 0.0),
                                           body=True, marking=b"SLOOP"),
    "es-v7-tug-fpb-antimeridian": dis_entity_state(kind=(1, 3, 0, 83, 3, 0, 0),
                                                   place=(10.0, 179.9999, 0.0), heading_deg=270.0,
                                                   speed_mps=4.0, algorithm=6, body=True,
                                                   marking=b"TUG"),
    "es-v7-aircraft": dis_entity_state(kind=(1, 2, 225, 1, 3, 0, 0), place=(52.1, 4.2, 9000.0),
                                       speed_mps=230.0, algorithm=5, marking=b"F16"),
    "es-v7-articulated": dis_entity_state(records=2, marking=b"CVN 68",
                                          kind=(1, 3, 225, 1, 1, 0, 0)),
    "es-v7-deactivated": dis_entity_state(appearance=1 << 23),
    "es-v7-equator-north": dis_entity_state(place=(0.0, 0.0, 0.0), heading_deg=0.0, algorithm=3,
                                            angular=(0.0, 0.0, 0.01)),
    "remove-entity": dis_remove_entity(),
}
dis_seeds["bundle"] = (dis_seeds["es-v7-destroyer-rvw"] + dis_seeds["remove-entity"] +
                       dis_seeds["es-v7-sailboat-rvb"])
dis_seeds["truncated-es"] = dis_seeds["es-v7-destroyer-rvw"][:100]
dis_seeds["truncated-header"] = dis_seeds["es-v7-destroyer-rvw"][:8]
dis_seeds["es-length-lies"] = (dis_seeds["es-v6-ferry-fpw"][:8] + struct.pack(">H", 400) +
                               dis_seeds["es-v6-ferry-fpw"][10:])
for name, pdu in dis_seeds.items():
    write("dis_pdu", name, pdu)
