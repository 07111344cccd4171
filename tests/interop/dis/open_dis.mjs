#!/usr/bin/env node
// open-dis 1.3.6 (npm) as a DIS peer for waked's dis:// source: decodes the Entity State PDUs
// that wake-bridge-sim --dis sends, and encodes PDUs that waked must read.
//
//   node tests/interop/dis/open_dis.mjs decode --listen PORT [--count N] [--prefix DIR]
//       binds 127.0.0.1:PORT (0: an ephemeral port), prints `open-dis ready port=N`, then one
//       JSON line per datagram (the shape below), or {"error": "...", "datagram_length": N} for
//       one open-dis cannot decode; with --count, exits after N datagrams
//   node tests/interop/dis/open_dis.mjs send --to HOST:PORT --json FILE|- [--interval-ms MS]
//       reads JSON lines (the same shape; "pdu": "entity_state" or "remove"), encodes each with
//       open-dis, sends each as one UDP datagram, prints `sent N`
//   node tests/interop/dis/open_dis.mjs encode --json FILE|- --out FILE
//       the same PDUs into a file, each prefixed by its length (2 bytes, big-endian): the input
//       of tests/bench/peers/open_dis_decode_bench.mjs
//
// open-dis is found in --prefix DIR (default $WAKE_NPM_PEERS, else build/npm-peers; tools/wake.sh
// build installs it there). The JSON shape, one object per PDU (send takes any field as
// optional, defaulting to 0 or empty; decode prints them all):
//
//   {"pdu":"entity_state","protocol_version":7,"exercise":1,"pdu_type":1,"protocol_family":1,
//    "timestamp":0,"pdu_length":144,"pdu_status":0,"datagram_length":144,
//    "entity_id":{"site":1,"application":2,"entity":3},"force_id":1,
//    "entity_type":{"kind":1,"domain":3,"country":225,"category":61,"subcategory":2,"specific":0,"extra":0},
//    "alternative_entity_type":{...the same 7 fields...},
//    "velocity":{"x":0,"y":0,"z":0},"location":{"x":0,"y":0,"z":0},
//    "orientation":{"psi":0,"theta":0,"phi":0},"appearance":0,
//    "dead_reckoning":{"algorithm":2,"linear_acceleration":{"x":0,"y":0,"z":0},
//                      "angular_velocity":{"x":0,"y":0,"z":0}},
//    "marking":{"character_set":1,"text":"WAKE"},"capabilities":0}
//   {"pdu":"remove","protocol_version":7,"exercise":1,"pdu_type":12,"protocol_family":5,
//    "timestamp":0,"pdu_length":28,"pdu_status":0,"datagram_length":28,
//    "originating_id":{"site":1,"application":2,"entity":0},
//    "receiving_id":{"site":1,"application":2,"entity":3},"request_id":0}
//
// Any other PDU type decodes to its header alone with "pdu":"other". pdu_status exists in DIS 7
// only (DIS 6 has 2 bytes of padding there). Location is geocentric (DIS world coordinates, m),
// velocity m/s in the same frame, orientation rad.
//
// What open-dis 1.3.6 does that a peer must work around:
//   - dist/dis6.min.js (the package's main) and dist/dis7.min.js both build their classes on
//     one global `dis` object, and the classes look their parts up there when constructed: load
//     both as the package means and a DIS 6 PDU gets DIS 7's parts (a DIS 6 Entity State PDU's
//     entityID then has DIS 7's field names). Each is loaded here with a `dis` of its own.
//   - The encoders write the length field and the articulation/variable parameter count as
//     they find them (0 by default): send sets pdu_length to the encoded size unless the JSON
//     gives one (so a test can send a wrong length on purpose). open-dis's decoder ignores the
//     length field; decode prints it beside the datagram's length.
//   - PduFactory.createPdu wants an ArrayBuffer (a Node Buffer throws), picks the class by the
//     PDU type byte alone without looking at the protocol version, throws a string for unknown
//     types, and reads past a short datagram's end with a RangeError: decode picks DIS 7 for
//     protocol version 7 and DIS 6 for any other, and reports each of these as an error.
//   - Markings: DIS 6 reads the 11 characters as signed bytes, DIS 7 as well (readByte), and
//     getMarking() keeps the NUL padding; decode takes the bytes up to the first NUL as Latin-1.
//   - DIS 6 reads appearance and capabilities as signed 32-bit, DIS 7 as unsigned; decode prints
//     both unsigned.
import dgram from 'node:dgram';
import fs from 'node:fs';
import path from 'node:path';
import vm from 'node:vm';
import readline from 'node:readline';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../../..');

// open-dis's two builds, each in a context of its own (see above).
export function load_open_dis(prefix = path.resolve(process.env.WAKE_NPM_PEERS || path.join(root, 'build/npm-peers'))) {
    const dir = path.join(prefix, 'node_modules/open-dis');
    // Each build runs as the body of a function that declares `dis`, so its classes land on that
    // local rather than on the global object. (A vm context of its own per build isolates them
    // as well, but decodes 7 times slower: every `dis.` lookup then crosses the context's global.
    // This way costs about a third against one build loaded alone with the global `dis`.)
    const load = (file) => {
        const filename = path.join(dir, 'dist', file);
        const body = `var dis = {};\n${fs.readFileSync(filename, 'utf8')}\n;return dis;`;
        return vm.compileFunction(body, ['exports', 'require'], { filename })({}, createRequire(filename));
    };
    if (!fs.existsSync(path.join(dir, 'package.json'))) {
        throw new Error(`no open-dis in ${prefix} (tools/wake.sh build installs it)`);
    }
    const version = JSON.parse(fs.readFileSync(path.join(dir, 'package.json'), 'utf8')).version;
    const dis6 = load('dis6.min.js');
    const dis7 = load('dis7.min.js');
    return { dir, version, dis6, dis7, factory6: new dis6.PduFactory(), factory7: new dis7.PduFactory() };
}

const u32 = (n) => n >>> 0;
const vector = (v) => ({ x: v.x, y: v.y, z: v.z });

function marking_text(characters) {
    let text = '';
    for (const c of characters) {
        const byte = (c ?? 0) & 0xff;
        if (byte === 0) break;
        text += String.fromCharCode(byte);
    }
    return text;
}

function header(pdu, seven, datagram_length) {
    const out = {
        protocol_version: pdu.protocolVersion, exercise: pdu.exerciseID, pdu_type: pdu.pduType,
        protocol_family: pdu.protocolFamily, timestamp: u32(pdu.timestamp),
        pdu_length: seven ? pdu.length : pdu.pduLength,
    };
    if (seven) out.pdu_status = pdu.pduStatus;
    out.datagram_length = datagram_length;
    return out;
}

function entity_id(id, seven) {
    return seven ? { site: id.siteID, application: id.applicationID, entity: id.entityID }
                 : { site: id.site, application: id.application, entity: id.entity };
}

function entity_type(t, seven) {
    return { kind: t.entityKind, domain: t.domain, country: t.country, category: t.category,
             subcategory: t.subcategory, specific: seven ? t.specific : t.spec, extra: t.extra };
}

// One datagram (a Buffer) to the JSON shape above, or {error}.
export function decode_datagram(lib, datagram) {
    if (datagram.length < 12) return { error: `shorter than a PDU header: ${datagram.length} bytes`, datagram_length: datagram.length };
    const seven = datagram[0] === 7;
    const bytes = datagram.buffer.slice(datagram.byteOffset, datagram.byteOffset + datagram.length);
    let pdu;
    try {
        pdu = (seven ? lib.factory7 : lib.factory6).createPdu(bytes);
    } catch (e) {
        return { error: String(e && e.message ? e.message : e), protocol_version: datagram[0], pdu_type: datagram[2],
                 datagram_length: datagram.length };
    }
    if (pdu.pduType === 1) {
        const dr = pdu.deadReckoningParameters;
        return {
            pdu: 'entity_state', ...header(pdu, seven, datagram.length),
            entity_id: entity_id(pdu.entityID, seven), force_id: pdu.forceId,
            entity_type: entity_type(pdu.entityType, seven),
            alternative_entity_type: entity_type(pdu.alternativeEntityType, seven),
            velocity: vector(pdu.entityLinearVelocity), location: vector(pdu.entityLocation),
            orientation: { psi: pdu.entityOrientation.psi, theta: pdu.entityOrientation.theta, phi: pdu.entityOrientation.phi },
            appearance: u32(pdu.entityAppearance),
            dead_reckoning: {
                algorithm: dr.deadReckoningAlgorithm,
                linear_acceleration: vector(dr.entityLinearAcceleration),
                angular_velocity: vector(dr.entityAngularVelocity),
            },
            marking: { character_set: pdu.marking.characterSet, text: marking_text(pdu.marking.characters) },
            capabilities: u32(pdu.capabilities),
            articulation_parameters: seven ? pdu.numberOfVariableParameters : pdu.numberOfArticulationParameters,
        };
    }
    if (pdu.pduType === 12) {
        return {
            pdu: 'remove', ...header(pdu, seven, datagram.length),
            originating_id: entity_id(pdu.originatingEntityID, seven),
            receiving_id: entity_id(pdu.receivingEntityID, seven), request_id: u32(pdu.requestID),
        };
    }
    return { pdu: 'other', ...header(pdu, seven, datagram.length) };
}

function set_id(target, from = {}, seven) {
    if (seven) {
        target.siteID = from.site ?? 0; target.applicationID = from.application ?? 0; target.entityID = from.entity ?? 0;
    } else {
        target.site = from.site ?? 0; target.application = from.application ?? 0; target.entity = from.entity ?? 0;
    }
}

function set_type(target, from = {}, seven) {
    target.entityKind = from.kind ?? 0; target.domain = from.domain ?? 0; target.country = from.country ?? 0;
    target.category = from.category ?? 0; target.subcategory = from.subcategory ?? 0; target.extra = from.extra ?? 0;
    if (seven) target.specific = from.specific ?? 0; else target.spec = from.specific ?? 0;
}

function set_vector(target, from = {}) {
    target.x = from.x ?? 0; target.y = from.y ?? 0; target.z = from.z ?? 0;
}

// One description in the JSON shape to the PDU's bytes (a Buffer).
export function encode_pdu(lib, description) {
    const seven = (description.protocol_version ?? 7) === 7;
    const dis = seven ? lib.dis7 : lib.dis6;
    let pdu;
    const kind = description.pdu ?? 'entity_state';
    if (kind === 'entity_state') {
        pdu = new dis.EntityStatePdu();
        set_id(pdu.entityID, description.entity_id, seven);
        pdu.forceId = description.force_id ?? 0;
        set_type(pdu.entityType, description.entity_type, seven);
        set_type(pdu.alternativeEntityType, description.alternative_entity_type, seven);
        set_vector(pdu.entityLinearVelocity, description.velocity);
        set_vector(pdu.entityLocation, description.location);
        const o = description.orientation ?? {};
        pdu.entityOrientation.psi = o.psi ?? 0; pdu.entityOrientation.theta = o.theta ?? 0; pdu.entityOrientation.phi = o.phi ?? 0;
        // DIS 6 writes appearance and capabilities with setInt32, DIS 7 with setUint32.
        const word = (n) => (seven ? u32(n ?? 0) : (n ?? 0) | 0);
        pdu.entityAppearance = word(description.appearance);
        pdu.capabilities = word(description.capabilities);
        const dr = description.dead_reckoning ?? {};
        pdu.deadReckoningParameters.deadReckoningAlgorithm = dr.algorithm ?? 0;
        set_vector(pdu.deadReckoningParameters.entityLinearAcceleration, dr.linear_acceleration);
        set_vector(pdu.deadReckoningParameters.entityAngularVelocity, dr.angular_velocity);
        const m = description.marking ?? {};
        pdu.marking.characterSet = m.character_set ?? 1;
        pdu.marking.setMarking(m.text ?? '');
    } else if (kind === 'remove') {
        pdu = new dis.RemoveEntityPdu();
        set_id(pdu.originatingEntityID, description.originating_id, seven);
        set_id(pdu.receivingEntityID, description.receiving_id, seven);
        pdu.requestID = u32(description.request_id ?? 0);
    } else {
        throw new Error(`unknown pdu "${kind}" (entity_state or remove)`);
    }
    pdu.protocolVersion = description.protocol_version ?? 7;
    pdu.exerciseID = description.exercise ?? 1;
    if (description.pdu_type !== undefined) pdu.pduType = description.pdu_type;
    if (description.protocol_family !== undefined) pdu.protocolFamily = description.protocol_family;
    pdu.timestamp = u32(description.timestamp ?? 0);
    if (seven) pdu.pduStatus = description.pdu_status ?? 0;

    const encode = () => {
        const out = new dis.OutputStream(new ArrayBuffer(1500));
        pdu.encodeToBinary(out);
        return Buffer.from(out.toByteArray());
    };
    let bytes = encode();
    const length = description.pdu_length ?? bytes.length;  // open-dis leaves the length to us
    if (seven) pdu.length = length; else pdu.pduLength = length;
    bytes = encode();
    return bytes;
}

async function* json_lines(file) {
    const input = file === '-' ? process.stdin : fs.createReadStream(file);
    let n = 0;
    for await (const line of readline.createInterface({ input, crlfDelay: Infinity })) {
        ++n;
        if (!line.trim() || line.trimStart().startsWith('#')) continue;
        try {
            yield JSON.parse(line);
        } catch (e) {
            throw new Error(`${file}:${n}: ${e.message}`);
        }
    }
}

function fail(problem) {
    process.stderr.write(`open_dis.mjs: ${problem}\n`);
    process.exit(2);
}

function parse_args(argv, known) {
    const options = {};
    for (let i = 0; i < argv.length; ++i) {
        const name = argv[i].replace(/^--/, '');
        if (!argv[i].startsWith('--') || !known.includes(name)) fail(`unknown argument ${argv[i]}`);
        if (i + 1 >= argv.length) fail(`${argv[i]} needs a value`);
        options[name] = argv[++i];
    }
    return options;
}

async function decode_command(argv) {
    const options = parse_args(argv, ['listen', 'count', 'prefix']);
    if (options.listen === undefined) fail('decode needs --listen PORT');
    const lib = load_open_dis(options.prefix && path.resolve(options.prefix));
    const limit = options.count === undefined ? Infinity : Number(options.count);
    let seen = 0;
    const socket = dgram.createSocket('udp4');
    socket.on('message', (datagram) => {
        process.stdout.write(JSON.stringify(decode_datagram(lib, datagram)) + '\n');
        if (++seen >= limit) socket.close();
    });
    socket.on('error', (e) => fail(e.message));
    socket.bind(Number(options.listen), '127.0.0.1', () => {
        process.stdout.write(`open-dis ready port=${socket.address().port}\n`);
    });
    for (const signal of ['SIGTERM', 'SIGINT']) process.on(signal, () => socket.close());
}

function host_port(text) {
    const m = /^(.*):(\d+)$/.exec(text ?? '');
    if (!m) fail(`not HOST:PORT: ${text}`);
    return { host: m[1].replace(/^\[|\]$/g, ''), port: Number(m[2]) };
}

async function send_command(argv) {
    const options = parse_args(argv, ['to', 'json', 'interval-ms', 'prefix']);
    if (options.to === undefined || options.json === undefined) fail('send needs --to HOST:PORT and --json FILE|-');
    const { host, port } = host_port(options.to);
    const interval_ms = Number(options['interval-ms'] ?? 0);
    const lib = load_open_dis(options.prefix && path.resolve(options.prefix));
    const socket = dgram.createSocket('udp4');
    let sent = 0;
    for await (const description of json_lines(options.json)) {
        const bytes = encode_pdu(lib, description);
        await new Promise((resolve, reject) => socket.send(bytes, port, host, (e) => (e ? reject(e) : resolve())));
        ++sent;
        if (interval_ms > 0) await new Promise((resolve) => setTimeout(resolve, interval_ms));
    }
    socket.close();
    process.stdout.write(`sent ${sent}\n`);
}

async function encode_command(argv) {
    const options = parse_args(argv, ['json', 'out', 'prefix']);
    if (options.json === undefined || options.out === undefined) fail('encode needs --json FILE|- and --out FILE');
    const lib = load_open_dis(options.prefix && path.resolve(options.prefix));
    const parts = [];
    for await (const description of json_lines(options.json)) {
        const bytes = encode_pdu(lib, description);
        const length = Buffer.alloc(2);
        length.writeUInt16BE(bytes.length);
        parts.push(length, bytes);
    }
    fs.writeFileSync(options.out, Buffer.concat(parts));
    process.stdout.write(`encoded ${parts.length / 2}\n`);
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
    const [command, ...rest] = process.argv.slice(2);
    const commands = { decode: decode_command, send: send_command, encode: encode_command };
    if (!commands[command]) fail('usage: open_dis.mjs decode|send|encode ... (see the header comment)');
    commands[command](rest).catch((e) => fail(e.message));
}
