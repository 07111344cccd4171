#!/usr/bin/env node
// How fast open-dis 1.3.6 (npm), the DIS peer of waked's dis:// source, decodes PDUs on this
// machine: a figure to set beside waked's own DIS decoder in docs/performance.md.
//
//   node tests/bench/peers/open_dis_decode_bench.mjs FILE [--seconds S]
//   node tests/bench/peers/open_dis_decode_bench.mjs --generate N [--seconds S]
//
// FILE holds PDUs, each prefixed by its length (2 bytes, big-endian), as
// `tests/interop/dis/open_dis.mjs encode` writes them; --generate N makes N DIS 7 Entity State
// PDUs of N entities instead. The PDUs are cut into ArrayBuffers first (open-dis's PduFactory
// takes nothing else); then each is decoded with the PduFactory of its protocol version
// (DIS 7 for version 7, DIS 6 for any other; the PduFactory itself only looks at the PDU type), round after round for about S seconds (default 2).
// Prints one line:
//
//   open-dis decode: N PDUs in S s: R PDUs/s
//
// open-dis is found in $WAKE_NPM_PEERS, else build/npm-peers (tools/wake.sh build).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { load_open_dis, encode_pdu } from '../../interop/dis/open_dis.mjs';

function fail(problem) {
    process.stderr.write(`open_dis_decode_bench.mjs: ${problem}\n`);
    process.exit(2);
}

let file = null, generate = 0, seconds = 2;
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
    if (argv[i] === '--seconds') seconds = Number(argv[++i]);
    else if (argv[i] === '--generate') generate = Number(argv[++i]);
    else if (!argv[i].startsWith('--') && file === null) file = argv[i];
    else fail(`unknown argument ${argv[i]}`);
}
if ((file === null) === (generate === 0)) fail('give FILE or --generate N');
if (!(seconds > 0)) fail('--seconds must be positive');

const lib = load_open_dis();
let pdus = [];
if (file !== null) {
    const data = fs.readFileSync(file);
    for (let at = 0; at < data.length;) {
        if (at + 2 > data.length) fail(`${file}: a length cut short at byte ${at}`);
        const length = data.readUInt16BE(at);
        if (at + 2 + length > data.length) fail(`${file}: the PDU at byte ${at} runs past the end`);
        pdus.push(data.subarray(at + 2, at + 2 + length));
        at += 2 + length;
    }
} else {
    for (let i = 0; i < generate; ++i) {
        pdus.push(encode_pdu(lib, {
            entity_id: { site: 1, application: 1, entity: i + 1 },
            entity_type: { kind: 1, domain: 3, country: 225, category: 61 },
            location: { x: 3980000 + i, y: 10000 - i, z: 4970000 },
            velocity: { x: 2, y: 1, z: 0 }, orientation: { psi: 0.5, theta: 0, phi: 0 },
            dead_reckoning: { algorithm: 2 }, marking: { text: `V${i}` },
        }));
    }
}
if (pdus.length === 0) fail('no PDUs');
// A file of one DIS version is decoded with that build loaded as the package means it (require,
// one global `dis`), which decodes about 1.5 times faster here than the builds that
// open_dis.mjs loads side by side with a `dis` each; a file of both versions needs those.
const versions = new Set(pdus.map((p) => (p[0] === 7 ? 7 : 6)));
let factory6 = lib.factory6, factory7 = lib.factory7, loaded = 'both builds side by side';
if (versions.size === 1) {
    const seven = versions.has(7);
    const require = createRequire(path.join(lib.dir, 'package.json'));
    const build = require(seven ? './dist/dis7.min.js' : './dist/dis6.min.js');
    factory6 = factory7 = new build.PduFactory();
    loaded = `dist/dis${seven ? 7 : 6}.min.js alone`;
}
const jobs = pdus.map((p) => ({
    factory: p[0] === 7 ? factory7 : factory6,
    bytes: p.buffer.slice(p.byteOffset, p.byteOffset + p.length),
}));

let decoded = 0, failed = 0, sink = 0;
const round = () => {
    for (const job of jobs) {
        try {
            sink += job.factory.createPdu(job.bytes).pduType;
            ++decoded;
        } catch {
            ++failed;
        }
    }
};
for (let i = 0; i < 3; ++i) round();  // warm-up: let V8 compile the decoders
decoded = 0; failed = 0;
const start = process.hrtime.bigint();
const budget_ns = BigInt(Math.round(seconds * 1e9));
let elapsed_ns = 0n;
do {
    round();
    elapsed_ns = process.hrtime.bigint() - start;
} while (elapsed_ns < budget_ns);
const s = Number(elapsed_ns) / 1e9;
if (failed > 0) process.stderr.write(`open_dis_decode_bench.mjs: ${failed} decodes failed (not counted)\n`);
process.stdout.write(`open-dis decode: ${decoded} PDUs in ${s.toFixed(3)} s: ${Math.round(decoded / s)} PDUs/s` +
    ` (${pdus.length} distinct, open-dis ${lib.version} ${loaded}, node ${process.version})\n`);
if (sink < 0) process.stdout.write('');  // keep the results alive
