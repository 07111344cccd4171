#!/usr/bin/env node
// How many deltas a Signal K server's WebSocket stream puts out, counted for D seconds: with
// tests/bench/peers/nmea_pour.mjs pouring NMEA 0183 into signalk-server's UDP input
// (tests/interop/signalk/signalk_server.mjs), the most deltas/s that signalk-server itself makes
// on this machine, the input rate waked's signalk:// source must keep up with.
//
//   node tests/bench/peers/signalk_delta_rate.mjs --url ws://127.0.0.1:PORT [--seconds D]
//        [--token JWT] [--paths P,P,...] [--context C] [--policy instant|ideal|fixed]
//
// Connects to URL/signalk/v1/stream?subscribe=none (the URL may also be the stream's own), sends
// one subscribe message for context C (default vessels.*) and the paths (default
// navigation.position, navigation.courseOverGroundTrue, navigation.speedOverGround,
// navigation.headingTrue), waits for the first delta, then counts deltas (messages with
// updates) and the values in them for D seconds (default 10) and prints:
//
//   signalk deltas: N deltas (V values, C contexts) in S s: R deltas/s, RV values/s
//
// The WebSocket client is `ws`, the one signalk-server itself depends on, from the peers' npm
// prefix ($WAKE_NPM_PEERS, else build/npm-peers).
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const prefix = path.resolve(process.env.WAKE_NPM_PEERS || path.join(here, '../../../build/npm-peers'));
const WebSocket = createRequire(path.join(prefix, 'node_modules/signalk-server/package.json'))('ws');

function fail(problem) {
    process.stderr.write(`signalk_delta_rate.mjs: ${problem}\n`);
    process.exit(2);
}

const options = {
    url: null, seconds: 10, token: null, context: 'vessels.*', policy: 'instant',
    paths: ['navigation.position', 'navigation.courseOverGroundTrue', 'navigation.speedOverGround', 'navigation.headingTrue'],
};
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
    const value = () => (i + 1 < argv.length ? argv[++i] : fail(`${argv[i]} needs a value`));
    switch (argv[i]) {
    case '--url': options.url = value(); break;
    case '--seconds': options.seconds = Number(value()); break;
    case '--token': options.token = value(); break;
    case '--paths': options.paths = value().split(',').filter(Boolean); break;
    case '--context': options.context = value(); break;
    case '--policy': options.policy = value(); break;
    default: fail(`unknown argument ${argv[i]}`);
    }
}
if (!options.url) fail('--url ws://HOST:PORT is needed');
const url = new URL(options.url);
if (!url.pathname.startsWith('/signalk/v1/stream')) url.pathname = '/signalk/v1/stream';
url.searchParams.set('subscribe', 'none');

const ws = new WebSocket(url.toString(), options.token ? { headers: { authorization: `Bearer ${options.token}` } } : {});
let counting = false, started = 0n, deltas = 0, values = 0;
const contexts = new Set();
ws.on('unexpected-response', (_request, response) => fail(`${url}: HTTP ${response.statusCode}`));
ws.on('error', (e) => fail(`${url}: ${e.message}`));
ws.on('close', () => { if (counting) report(); else fail(`${url}: closed before the first delta`); });
ws.on('open', () => {
    ws.send(JSON.stringify({
        context: options.context,
        subscribe: options.paths.map((p) => ({ path: p, policy: options.policy })),
    }));
});
ws.on('message', (data) => {
    const message = JSON.parse(data);
    if (!Array.isArray(message.updates)) return;  // the hello
    if (!counting) {
        counting = true;
        started = process.hrtime.bigint();
        setTimeout(() => { report(); ws.terminate(); }, options.seconds * 1000);
    }
    ++deltas;
    contexts.add(message.context);
    for (const update of message.updates) values += (update.values ?? []).length;
});

let reported = false;
function report() {
    if (reported) return;
    reported = true;
    const s = Number(process.hrtime.bigint() - started) / 1e9;
    process.stdout.write(`signalk deltas: ${deltas} deltas (${values} values, ${contexts.size} contexts) in ${s.toFixed(3)} s: ` +
        `${Math.round(deltas / s)} deltas/s, ${Math.round(values / s)} values/s\n`);
    process.exit(0);
}
