#!/usr/bin/env node
// A hostile Signal K server: what a broken or malicious peer could send to waked's signalk://
// source, so that a test can check that each thing is counted, that the daemon keeps running
// with its memory bounded, and that what it had accepted stays. It speaks the same three things
// as signalk-server 2.23.0 (README.md beside this file shows what that one sends): the endpoints
// document at GET /signalk, the full model at GET /signalk/v1/api/, and the WebSocket stream at
// /signalk/v1/stream with its hello, then a script of messages instead of the server's deltas.
// Only node's built-ins and the `ws` package (signalk-server's own WebSocket library, from the
// peers' npm prefix) are used. It listens on 127.0.0.1 only, on an ephemeral port, and prints
// one line on stdout once it does:
//
//   signalk-hostile ready http=127.0.0.1:PORT pid=PID
//
// then runs until SIGTERM or SIGINT. A line per HTTP request and per WebSocket connection goes to
// stderr.
//
//   node tests/interop/signalk/hostile_server.mjs [--script NAME] [--hold] [--prefix DIR]
//
//   --script NAME   what to do (default `all`):
//       deltas         every stream connection: the bad sequence below, then a good delta, then
//                      nothing more (the connection stays open)
//       huge           the first stream connection: one 100 MiB text message (a JSON delta whose
//                      name is 100 MiB of spaces); every later one: good deltas every 200 ms,
//                      the vessel moving north from 51.97 N
//       huge-fragments the same 100 MiB message as huge, as 100 frames of 1 MiB (one text frame
//                      and 99 continuations)
//       utf8-text      the first stream connection: a delta whose name has the bytes FF FE, in a
//                      text frame (which RFC 6455 §8.1 makes a protocol error); every later one:
//                      good deltas as in huge
//       bad-endpoints  GET /signalk answers, in turn, text that is not JSON and a JSON object
//                      without endpoints.v1
//       http-500       GET /signalk is right; the full model answers HTTP 500
//       huge-model     GET /signalk is right; the full model is a 50 MiB JSON document (a name
//                      of 50 MiB of spaces), written as the client takes it
//       all            each attempt (a GET /signalk) the next of deltas, huge, good deltas,
//                      bad-endpoints, http-500, huge-model, round again; a stream connection
//                      ends after its script so that the client moves on
//   --hold          answer no HTTP request until GET /hostile/go, and send nothing on a stream
//                   after its hello until GET /hostile/play: a test measures the client before
//   --prefix DIR    the npm prefix holding signalk-server and ws (default $WAKE_NPM_PEERS, else
//                   build/npm-peers)
//
// GET /hostile/stats answers what has happened so far: {"script", "signalk_requests": [ms...]
// (when each GET /signalk came, in ms since start), "model_requests", "model_bytes_sent",
// "connections": [{"n", "play", "query", "subscription", "sent", "done", "closed"}]}.
//
// The bad sequence of `deltas`, each one WebSocket message, about the vessel of the full model
// (vessels.urn:mrn:imo:mmsi:244000001, "GOOD") unless said otherwise:
//   good-first        navigation.position 51.955 N 4.055 E
//   position-string   navigation.position as a string
//   heading-object    navigation.headingTrue as an object
//   latitude-200      navigation.position with latitude 200
//   speed-negative    navigation.speedOverGround -5
//   missing-value     a value with a path and no "value"
//   updates-object    "updates" an object, not an array
//   values-100000     one update with 100,000 values, each {} (300 KB)
//   updates-10000     10,000 updates, each navigation.speedOverGround 3 m/s (630 KB)
//   nesting-100000    [[[[... 100,000 deep, and closed (200 KB)
//   not-json          an NMEA 0183 sentence
//   utf8-binary       a delta whose name has the bytes FF FE, in a binary frame
//   aircraft-context  a delta with context aircraft.x
//   good-final        navigation.position 51.96 N 4.06 E
import http from 'node:http';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../../..');

function usage(problem) {
    process.stderr.write(`hostile_server.mjs: ${problem}\n`);
    process.exit(2);
}

const scripts = ['deltas', 'huge', 'huge-fragments', 'utf8-text', 'bad-endpoints', 'http-500', 'huge-model', 'all'];
const options = {
    script: 'all', hold: false,
    prefix: path.resolve(process.env.WAKE_NPM_PEERS || path.join(root, 'build/npm-peers')),
};
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
    const value = () => {
        if (i + 1 >= argv.length) usage(`${argv[i]} needs a value`);
        return argv[++i];
    };
    switch (argv[i]) {
    case '--script':
        options.script = value();
        if (!scripts.includes(options.script)) usage(`--script: one of ${scripts.join(', ')}`);
        break;
    case '--hold': options.hold = true; break;
    case '--prefix': options.prefix = path.resolve(value()); break;
    case '-h': case '--help':
        process.stdout.write(fs.readFileSync(fileURLToPath(import.meta.url), 'utf8').split('\nimport ')[0] + '\n');
        process.exit(0);
    default: usage(`unknown argument ${argv[i]}`);
    }
}

// ws as signalk-server resolves it (its package.json: "ws": "^8.17.0").
const server_package = path.join(options.prefix, 'node_modules/signalk-server/package.json');
if (!fs.existsSync(server_package)) usage(`no signalk-server in ${options.prefix} (tools/wake.sh build installs it)`);
const { WebSocketServer } = createRequire(server_package)('ws');

const log = (text) => process.stderr.write(`hostile: ${text}\n`);
const started = performance.now();
const since_start_ms = () => Math.round((performance.now() - started) * 10) / 10;

// A gate that opens once: --hold keeps each closed until its GET.
function gate(open) {
    let release;
    const g = { open, wait: open ? Promise.resolve() : new Promise((r) => { release = r; }) };
    g.release = () => { g.open = true; if (release) release(); };
    return g;
}
const http_gate = gate(!options.hold);
const play_gate = gate(!options.hold);

const target_id = 'urn:mrn:imo:mmsi:244000001';
const target = `vessels.${target_id}`;
const self_context = 'vessels.urn:mrn:imo:mmsi:244999999';
const MiB = 1024 * 1024;

const stats = {
    script: options.script, signalk_requests: [], model_requests: 0, model_bytes_sent: 0,
    connections: [],
};

// ---------------------------------------------------------------------------------------------
// What each attempt does: in `all`, attempt k (its GET /signalk the k-th) plays the k-th of
// these; a stream connection plays its attempt's.
const all_order = ['deltas', 'huge', 'good', 'bad-endpoints', 'http-500', 'huge-model'];
const script_now = () => (options.script === 'all'
    ? all_order[Math.max(0, stats.signalk_requests.length - 1) % all_order.length]
    : options.script);
let endpoints_answers = 0;

function endpoints_doc(port) {
    return JSON.stringify({
        endpoints: {
            v1: {
                version: '2.23.0',
                'signalk-http': `http://127.0.0.1:${port}/signalk/v1/api/`,
                'signalk-ws': `ws://127.0.0.1:${port}/signalk/v1/stream`,
            },
        },
        server: { id: 'signalk-hostile', version: '2.23.0' },
    });
}

function leaf(value) {
    return { value, $source: 'hostile.GP', timestamp: new Date().toISOString() };
}

function full_model() {
    return JSON.stringify({
        vessels: {
            [target_id]: {
                name: 'GOOD',
                mmsi: '244000001',
                navigation: {
                    position: leaf({ latitude: 51.95, longitude: 4.05 }),
                    headingTrue: leaf(Math.PI / 2),
                    speedOverGround: leaf(2.5),
                },
            },
        },
        self: self_context,
        version: '2.23.0',
        sources: { hostile: { label: 'hostile', type: 'NMEA0183' } },
    });
}

// 50 MiB of valid JSON, one 1 MiB buffer written again and again as the socket takes it, so
// that this process holds 1 MiB, not 50.
function send_huge_model(res) {
    const head = Buffer.from(`{"vessels":{"${target_id}":{"name":"`);
    const tail = Buffer.from(`"}},"self":"${self_context}","version":"2.23.0"}`);
    const spaces = Buffer.alloc(MiB, 0x20);
    const total = 50 * MiB;
    const body_spaces = total - head.length - tail.length;
    res.writeHead(200, { 'content-type': 'application/json', 'content-length': total });
    let left = body_spaces;
    let closed = false;
    res.on('close', () => {
        closed = true;
        log(`huge model: the client went away after ${stats.model_bytes_sent} bytes`);
    });
    const count = (n) => { stats.model_bytes_sent += n; };
    res.write(head); count(head.length);
    const more = () => {
        while (!closed && left > 0) {
            const n = Math.min(left, spaces.length);
            left -= n;
            count(n);
            if (!res.write(n === spaces.length ? spaces : spaces.subarray(0, n))) {
                res.once('drain', more);
                return;
            }
        }
        if (!closed && left === 0) {
            res.end(tail);
            count(tail.length);
            left = -1;
        }
    };
    more();
}

// ---------------------------------------------------------------------------------------------
// Deltas.

function delta(values, context = target) {
    return JSON.stringify({
        context,
        updates: [{
            source: { label: 'hostile', type: 'NMEA0183', talker: 'GP', sentence: 'RMC' },
            $source: 'hostile.GP',
            timestamp: new Date().toISOString(),
            values,
        }],
    });
}
const position = (latitude, longitude) => ({ path: 'navigation.position', value: { latitude, longitude } });

function bad_sequence() {
    const update_10000 = '{"values":[{"path":"navigation.speedOverGround","value":3}]}';
    return [
        ['good-first', delta([position(51.955, 4.055)])],
        ['position-string', delta([{ path: 'navigation.position', value: '51.955N,4.055E' }])],
        ['heading-object', delta([{ path: 'navigation.headingTrue', value: { radians: 1.0 } }])],
        ['latitude-200', delta([position(200, 4.055)])],
        ['speed-negative', delta([{ path: 'navigation.speedOverGround', value: -5 }])],
        ['missing-value', delta([{ path: 'navigation.position' }])],
        ['updates-object', JSON.stringify({ context: target, updates: { values: [position(10, 10)] } })],
        ['values-100000', `{"context":"${target}","updates":[{"values":[${Array(100000).fill('{}').join(',')}]}]}`],
        ['updates-10000', `{"context":"${target}","updates":[${Array(10000).fill(update_10000).join(',')}]}`],
        ['nesting-100000', '['.repeat(100000) + ']'.repeat(100000)],
        ['not-json', '$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A'],
        ['utf8-binary', Buffer.concat([
            Buffer.from(`{"context":"${target}","updates":[{"values":[{"path":"","value":{"name":"`),
            Buffer.from([0xff, 0xfe]),
            Buffer.from('BAD"}}]}]}'),
        ]), true],
        ['aircraft-context', delta([position(51.0, 4.0)], 'aircraft.x')],
        ['good-final', delta([position(51.96, 4.06)])],
    ];
}

function send(ws, conn, label, data, binary = false) {
    return new Promise((resolve) => {
        if (ws.readyState !== ws.OPEN) return resolve(false);
        ws.send(data, { binary }, (err) => {
            if (err) log(`connection ${conn.n}: ${label}: ${err.message}`);
            else conn.sent.push(label);
            resolve(!err);
        });
    });
}

async function play_deltas(ws, conn) {
    for (const [label, data, binary] of bad_sequence()) {
        if (!await send(ws, conn, label, data, binary === true)) return;
    }
    conn.done = true;
    log(`connection ${conn.n}: the bad sequence sent`);
}

// A text frame of 100 MiB from one Buffer: ws writes a Buffer as it is (a server does not mask),
// so no string of that size is ever made.
async function play_huge(ws, conn, fragments = 1) {
    const head = Buffer.from(`{"context":"${target}","updates":[{"values":[{"path":"","value":{"name":"`);
    const tail = Buffer.from('"}}]}]}');
    const message = Buffer.alloc(100 * MiB, 0x20);
    head.copy(message, 0);
    tail.copy(message, message.length - tail.length);
    log(`connection ${conn.n}: sending ${message.length} bytes in one text message of ${fragments} frames`);
    const size = message.length / fragments;
    for (let k = 0; k < fragments; ++k) {
        const ok = await new Promise((resolve) => {
            if (ws.readyState !== ws.OPEN) return resolve(false);
            ws.send(message.subarray(k * size, (k + 1) * size), { binary: false, fin: k + 1 === fragments },
                (err) => resolve(!err));
        });
        if (!ok) {
            log(`connection ${conn.n}: stopped after ${k} of ${fragments} frames`);
            return;
        }
    }
    conn.sent.push('huge-100MiB');
    conn.done = true;
}

async function play_utf8_text(ws, conn) {
    const message = Buffer.concat([
        Buffer.from(`{"context":"${target}","updates":[{"values":[{"path":"","value":{"name":"`),
        Buffer.from([0xff, 0xfe]),
        Buffer.from('BAD"}}]}]}'),
    ]);
    await send(ws, conn, 'utf8-text', message, false);
    conn.done = true;
}

async function play_good(ws, conn, forever) {
    for (let k = 0; forever || k < 10; ++k) {
        if (!await send(ws, conn, `good-${k}`, delta([position(51.97 + k * 1e-4, 4.05)]))) return;
        await new Promise((r) => setTimeout(r, 200));
    }
    conn.done = true;
}

// ---------------------------------------------------------------------------------------------

const server = http.createServer(async (req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    const port = server.address().port;
    if (url.pathname === '/hostile/stats') {
        res.writeHead(200, { 'content-type': 'application/json' });
        return res.end(JSON.stringify(stats));
    }
    if (url.pathname === '/hostile/go' || url.pathname === '/hostile/play') {
        (url.pathname === '/hostile/go' ? http_gate : play_gate).release();
        log(`${url.pathname}`);
        res.writeHead(200, { 'content-type': 'text/plain' });
        return res.end('ok\n');
    }
    if (url.pathname === '/signalk' || url.pathname === '/signalk/') stats.signalk_requests.push(since_start_ms());
    if (url.pathname === '/signalk/v1/api/' || url.pathname === '/signalk/v1/api') ++stats.model_requests;
    await http_gate.wait;
    const script = script_now();
    log(`GET ${req.url} (${script})`);
    if (url.pathname === '/signalk' || url.pathname === '/signalk/') {
        if (script === 'bad-endpoints') {
            const odd = endpoints_answers++ % 2 === 0;
            res.writeHead(200, { 'content-type': 'application/json' });
            return res.end(odd ? 'this is <b>not</b> JSON {"endpoints":'
                : JSON.stringify({
                    endpoints: { v2: { 'signalk-http': 'nowhere' } }, server: { id: 'signalk-hostile' },
                }));
        }
        res.writeHead(200, { 'content-type': 'application/json' });
        return res.end(endpoints_doc(port));
    }
    if (url.pathname === '/signalk/v1/api/' || url.pathname === '/signalk/v1/api') {
        if (script === 'http-500') {
            res.writeHead(500, { 'content-type': 'text/plain' });
            return res.end('Internal Server Error\n');
        }
        if (script === 'huge-model') return send_huge_model(res);
        res.writeHead(200, { 'content-type': 'application/json' });
        return res.end(full_model());
    }
    res.writeHead(404, { 'content-type': 'text/plain' });
    res.end('Not found\n');
});

const wss = new WebSocketServer({ noServer: true });
server.on('upgrade', (req, socket, head) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    if (url.pathname !== '/signalk/v1/stream') {
        socket.end('HTTP/1.1 404 Not Found\r\nConnection: close\r\n\r\n');
        return;
    }
    wss.handleUpgrade(req, socket, head, (ws) => wss.emit('connection', ws, req, url));
});

wss.on('connection', (ws, req, url) => {
    const script = script_now();
    const conn = {
        n: stats.connections.length + 1, script, play: '', query: url.search, subscription: null,
        sent: [], done: false, closed: null,
    };
    stats.connections.push(conn);
    const nth_of_script = stats.connections.filter((c) => c.script === script).length;
    conn.play = script === 'deltas' ? 'deltas'
        : ['huge', 'huge-fragments', 'utf8-text'].includes(script) &&
            (nth_of_script === 1 || options.script === 'all') ? script : 'good';
    log(`connection ${conn.n} from port ${req.socket.remotePort} ${url.pathname}${url.search} ` +
        `script=${script} play=${conn.play}`);
    ws.on('error', (err) => log(`connection ${conn.n}: ${err.message}`));
    ws.on('close', (code, reason) => {
        conn.closed = code;
        log(`connection ${conn.n} closed: ${code} ${reason.toString()}`);
    });
    let subscribed;
    const subscription = new Promise((r) => { subscribed = r; });
    ws.once('message', (data) => {
        conn.subscription = data.toString().slice(0, 2000);
        subscribed();
    });
    // The hello, as signalk-server's getHello writes it.
    ws.send(JSON.stringify({
        name: 'signalk-hostile', version: '2.23.0', self: self_context, roles: ['master', 'main'],
        timestamp: new Date().toISOString(),
    }));
    (async () => {
        // What signalk-server does with ?subscribe=none: nothing until the client asks.
        await Promise.race([subscription, new Promise((r) => setTimeout(r, 2000))]);
        await play_gate.wait;
        if (conn.play === 'deltas') await play_deltas(ws, conn);
        else if (conn.play === 'huge') await play_huge(ws, conn);
        else if (conn.play === 'huge-fragments') await play_huge(ws, conn, 100);
        else if (conn.play === 'utf8-text') await play_utf8_text(ws, conn);
        else await play_good(ws, conn, options.script !== 'all');
        // In `all` the client moves on to the next script.
        if (options.script === 'all' && ws.readyState === ws.OPEN) setTimeout(() => ws.close(1000, 'next'), 1000);
    })();
});

server.listen(0, '127.0.0.1', () => {
    process.stdout.write(`signalk-hostile ready http=127.0.0.1:${server.address().port} pid=${process.pid}\n`);
});

function stop() {
    for (const ws of wss.clients) ws.terminate();
    server.close(() => process.exit(0));
    server.closeAllConnections();
    setTimeout(() => process.exit(0), 2000).unref();
}
for (const signal of ['SIGTERM', 'SIGINT']) process.on(signal, stop);
