#!/usr/bin/env node
// Pours NMEA 0183 datagrams into a UDP input as fast as this process can send them (or at a
// given rate), for a given time: the load for tests/bench/peers/signalk_delta_rate.mjs, which
// measures how many deltas signalk-server makes of it.
//
//   node tests/bench/peers/nmea_pour.mjs --to 127.0.0.1:PORT [--seconds D] [--rate N]
//        [--vessels V] [--per-datagram K]
//
// Each round is one RMC and one HDT of the receiver's own ship (moving, so that every value
// changes) and one AIS position report (!AIVDM type 1, encoded here) for each of V other
// vessels (default 20, MMSIs 244000001...), K sentences to a datagram (default 1). --rate N
// sends at most N datagrams/s (default 0: as fast as the socket takes them); --seconds D
// (default 10). At the end prints:
//
//   nmea_pour: N datagrams (M sentences) in S s: R datagrams/s
import dgram from 'node:dgram';

function fail(problem) {
    process.stderr.write(`nmea_pour.mjs: ${problem}\n`);
    process.exit(2);
}

const options = { to: null, seconds: 10, rate: 0, vessels: 20, per_datagram: 1 };
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
    const value = () => (i + 1 < argv.length ? argv[++i] : fail(`${argv[i]} needs a value`));
    switch (argv[i]) {
    case '--to': options.to = value(); break;
    case '--seconds': options.seconds = Number(value()); break;
    case '--rate': options.rate = Number(value()); break;
    case '--vessels': options.vessels = Number(value()); break;
    case '--per-datagram': options.per_datagram = Number(value()); break;
    default: fail(`unknown argument ${argv[i]}`);
    }
}
const m = /^(.*):(\d+)$/.exec(options.to ?? '');
if (!m) fail('--to HOST:PORT is needed');
const host = m[1], port = Number(m[2]);

const checksum = (body) => {
    let x = 0;
    for (let i = 0; i < body.length; ++i) x ^= body.charCodeAt(i);
    return x.toString(16).toUpperCase().padStart(2, '0');
};
const sentence = (start, body) => `${start}${body}*${checksum(body)}\r\n`;

const two = (n) => String(n).padStart(2, '0');
function ddmm(deg, width) {
    const a = Math.abs(deg), d = Math.floor(a), minutes = (a - d) * 60;
    return `${String(d).padStart(width, '0')}${minutes.toFixed(4).padStart(7, '0')}`;
}
function rmc(t, lat, lon, sog_kn, cog_deg) {
    const hms = `${two(t.getUTCHours())}${two(t.getUTCMinutes())}${two(t.getUTCSeconds())}.${String(t.getUTCMilliseconds()).padStart(3, '0').slice(0, 2)}`;
    const date = `${two(t.getUTCDate())}${two(t.getUTCMonth() + 1)}${two(t.getUTCFullYear() % 100)}`;
    return sentence('$', `GPRMC,${hms},A,${ddmm(lat, 2)},${lat < 0 ? 'S' : 'N'},${ddmm(lon, 3)},${lon < 0 ? 'W' : 'E'},` +
        `${sog_kn.toFixed(1)},${cog_deg.toFixed(1)},${date},,,A`);
}
const hdt = (heading_deg) => sentence('$', `HEHDT,${heading_deg.toFixed(1)},T`);

// AIS message 1 (ITU-R M.1371-5, 168 bits), armoured in 6-bit ASCII (IEC 61162-1).
function vdm_type1(mmsi, lat, lon, sog_kn, cog_deg, heading_deg) {
    const fields = [
        [1, 6], [0, 2], [mmsi, 30], [0, 4], [128, 8], [Math.round(sog_kn * 10), 10], [0, 1],
        [Math.round(lon * 600000), 28], [Math.round(lat * 600000), 27], [Math.round(cog_deg * 10), 12],
        [Math.round(heading_deg) % 360, 9], [60, 6], [0, 2], [0, 3], [0, 1], [0, 19],
    ];
    let bits = '';
    for (const [value, width] of fields) bits += (BigInt.asUintN(width, BigInt(value))).toString(2).padStart(width, '0');
    let payload = '';
    for (let i = 0; i < bits.length; i += 6) {
        const v = parseInt(bits.slice(i, i + 6), 2);
        payload += String.fromCharCode(v < 40 ? v + 48 : v + 56);
    }
    return sentence('!', `AIVDM,1,1,,A,${payload},0`);
}

const socket = dgram.createSocket('udp4');
let datagrams = 0, sentences = 0, round = 0, pending = [];
const started = process.hrtime.bigint();
const end_ns = BigInt(Math.round(options.seconds * 1e9));
const elapsed_s = () => Number(process.hrtime.bigint() - started) / 1e9;

function next_sentences() {
    const t = new Date();
    const k = round++ * 0.001;
    const out = [rmc(t, 54.3 + k * 1e-3, 10.1 + k * 1e-3, 5 + (round % 50) / 10, (round * 0.7) % 360),
                 hdt((round * 0.7) % 360)];
    for (let v = 0; v < options.vessels; ++v) {
        out.push(vdm_type1(244000001 + v, 54.2 + v * 1e-3 + k * 1e-4, 10.0 + k * 1e-4, 8 + (round % 20) / 10,
                           (round + v) % 360, (round + v) % 360));
    }
    return out;
}

function send_one(done) {
    if (pending.length < options.per_datagram) pending = pending.concat(next_sentences());
    const lines = pending.splice(0, options.per_datagram);
    socket.send(lines.join(''), port, host, (e) => {
        if (e) fail(e.message);
        ++datagrams;
        sentences += lines.length;
        done();
    });
}

let finished = false;
function finish() {
    if (finished) return;
    finished = true;
    const s = elapsed_s();
    socket.close();
    process.stdout.write(`nmea_pour: ${datagrams} datagrams (${sentences} sentences) in ${s.toFixed(3)} s: ` +
        `${Math.round(datagrams / s)} datagrams/s\n`);
}

// Keeps a few sends in flight at once; paces them when --rate is given.
const in_flight_max = 16;
let in_flight = 0;
function pump() {
    if (process.hrtime.bigint() - started >= end_ns) {
        if (in_flight === 0) finish();
        return;
    }
    while (in_flight < in_flight_max) {
        if (options.rate > 0 && datagrams + in_flight >= options.rate * elapsed_s()) {
            setTimeout(pump, 1);
            return;
        }
        ++in_flight;
        send_one(() => {
            --in_flight;
            if (in_flight === in_flight_max - 1 || in_flight === 0) setImmediate(pump);
        });
    }
}
socket.on('error', (e) => fail(e.message));
pump();
