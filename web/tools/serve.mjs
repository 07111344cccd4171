// A stand-in for waked's HTTP side, to try the page without the daemon: serves web/dist/ on
// loopback, answers /api/sources and /api/fleet, and plays a births recording (wake-tap
// --record; tests/render/golden/harbour-births.wake by default) to each WebSocket on /stream,
// one tick a message (its FleetState and BirthsFrame together) at the recording's pace, then
// holds the last tick. For looking at the page and for browser checks, not for production.
//
//   node tools/serve.mjs [--port N] [--recording FILE] [--no-stream] [--no-api] [--close-after S]
//                        [--upstream HOST:PORT]
//
// Prints "serving http://127.0.0.1:PORT/" once listening; each Subscribe it receives is
// printed as JSON on one line, so that a check can see what the page asked for. --no-stream
// refuses the WebSocket (the page retries); --close-after closes each socket S seconds after
// the recording ends (the page reconnects and starts again from the live set). --upstream
// passes /api/* and the /stream WebSocket through to a running waked's web port instead, so
// that the page as built here meets the real daemon without rebuilding it.

import { createServer, request as httpRequest } from 'node:http';
import { connect } from 'node:net';
import { createHash } from 'node:crypto';
import { readFileSync, existsSync } from 'node:fs';
import { dirname, extname, join, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';
import { FrameReader, FrameStatus } from '../src/framing.js';
import { ClientMessage, FleetState, decodeServerMessage } from '../src/proto.js';
import { numberOf64 } from '../src/varint.js';

const web = join(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const option = (name, fallback) => {
    const i = args.indexOf(name);
    return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const port = Number(option('--port', '0'));
const recordingPath = option('--recording',
    join(web, '..', 'tests', 'render', 'golden', 'harbour-births.wake'));
const stream = !args.includes('--no-stream');
const api = !args.includes('--no-api');
const closeAfterS = Number(option('--close-after', 'NaN'));
const upstream = option('--upstream', null); // HOST:PORT
const [upstreamHost, upstreamPort] = upstream ? [upstream.replace(/:\d+$/, ''),
    Number(upstream.split(':').pop())] : [null, 0];

// The recording as ticks: each the framed bytes of a FleetState and the BirthsFrame after it.
const ticks = [];
let lastFleet = null;
{
    const bytes = readFileSync(recordingPath);
    const reader = new FrameReader();
    reader.push(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
    let start = 0;
    let consumed = 0;
    for (let next = reader.next(); next.status === FrameStatus.message; next = reader.next()) {
        const m = decodeServerMessage(next.body);
        consumed = next.body.byteOffset - bytes.byteOffset + next.body.length;
        if (m.kind === 'fleet') lastFleet = m.message;
        if (m.kind === 'births') {
            ticks.push({ bytes: bytes.subarray(start, consumed), stepS: m.message.stepS || 1 / 60 });
            start = consumed;
        }
    }
}

// The headers waked's web port sends with every response (src/web/web_output.cpp), so that
// the page is tried under the same policy: no eval, nothing but this origin.
const common = {
    'cache-control': 'no-cache',
    'x-content-type-options': 'nosniff',
    'referrer-policy': 'no-referrer',
    'content-security-policy': "default-src 'self'; connect-src 'self'; img-src 'self' data:; " +
        "frame-ancestors 'none'",
};

const types = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8',
    '.css': 'text/css; charset=utf-8' };

function json(response, value) {
    response.writeHead(200, { ...common, 'content-type': 'application/json' });
    response.end(JSON.stringify(value));
}

const server = createServer((request, response) => {
    const path = new URL(request.url, 'http://x').pathname;
    if (upstream && path.startsWith('/api/')) {
        const forward = httpRequest({ host: upstreamHost, port: upstreamPort, path: request.url,
            method: request.method, headers: { ...request.headers, host: upstream } }, (answer) => {
            response.writeHead(answer.statusCode, answer.headers);
            answer.pipe(response);
        });
        forward.on('error', () => {
            response.writeHead(502, { ...common, 'content-type': 'text/plain' });
            response.end('upstream unreachable\n');
        });
        request.pipe(forward);
        return;
    }
    if (api && path === '/api/sources') {
        json(response, { sources: [
            { uri: 'udp://127.0.0.1:10110', up: true, state: 'live',
                metrics: { wake_source_datagrams_total: 123, wake_source_rejected_total: 0 } },
            { uri: 'tcp://127.0.0.1:10111', up: false },
        ] });
        return;
    }
    if (api && path === '/api/fleet') {
        const fleet = lastFleet ? FleetState.toObject(lastFleet, { longs: String, enums: String }) : {};
        json(response, { fleet });
        return;
    }
    const file = normalize(join(web, 'dist', path === '/' ? 'index.html' : path));
    if (!file.startsWith(join(web, 'dist')) || !existsSync(file) || !extname(file)) {
        response.writeHead(404, { ...common, 'content-type': 'text/plain' });
        response.end('not found\n');
        return;
    }
    response.writeHead(200, { ...common, 'content-type': types[extname(file)] ?? 'application/octet-stream' });
    response.end(readFileSync(file));
});

// RFC 6455: one unmasked frame from the server.
function frame(opcode, payload) {
    const n = payload.length;
    const head = n < 126 ? Buffer.from([0x80 | opcode, n])
        : n < 65536 ? Buffer.from([0x80 | opcode, 126, n >> 8, n & 0xff])
        : Buffer.concat([Buffer.from([0x80 | opcode, 127]),
            (() => { const b = Buffer.alloc(8); b.writeBigUInt64BE(BigInt(n)); return b; })()]);
    return Buffer.concat([head, payload]);
}

server.on('upgrade', (request, socket, head) => {
    if (upstream) {
        // The handshake as the page sent it, its Host and Origin made the daemon's own (waked
        // refuses other origins), then bytes both ways.
        const peer = connect(upstreamPort, upstreamHost, () => {
            const headers = { ...request.headers, host: upstream, origin: `http://${upstream}` };
            peer.write(`GET ${request.url} HTTP/1.1\r\n` +
                Object.entries(headers).map(([k, v]) => `${k}: ${v}\r\n`).join('') + '\r\n');
            peer.write(head);
            peer.pipe(socket);
            socket.pipe(peer);
        });
        peer.on('error', () => socket.destroy());
        socket.on('error', () => peer.destroy());
        return;
    }
    const key = request.headers['sec-websocket-key'];
    if (!stream || new URL(request.url, 'http://x').pathname !== '/stream' || !key) {
        socket.end('HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\n\r\n');
        return;
    }
    const accept = createHash('sha1').update(`${key}258EAFA5-E914-47DA-95CA-C5AB0DC85B11`).digest('base64');
    socket.write('HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n' +
        `Sec-WebSocket-Accept: ${accept}\r\n\r\n`);
    let timer = null;
    const stop = () => {
        if (timer) clearTimeout(timer);
        timer = null;
    };
    const play = (i) => {
        if (i >= ticks.length) {
            if (Number.isFinite(closeAfterS)) {
                timer = setTimeout(() => socket.end(frame(8, Buffer.alloc(0))), closeAfterS * 1000);
            }
            return;
        }
        socket.write(frame(2, ticks[i].bytes));
        timer = setTimeout(() => play(i + 1), ticks[i].stepS * 1000);
    };
    let pending = Buffer.alloc(0);
    socket.on('data', (chunk) => {
        pending = Buffer.concat([pending, chunk]);
        while (pending.length >= 2) {
            const opcode = pending[0] & 0x0f;
            let n = pending[1] & 0x7f;
            let at = 2;
            if (n === 126) { n = pending.readUInt16BE(2); at = 4; }
            if (n === 127) { n = Number(pending.readBigUInt64BE(2)); at = 10; }
            const masked = (pending[1] & 0x80) !== 0;
            if (pending.length < at + (masked ? 4 : 0) + n) return;
            const mask = masked ? pending.subarray(at, at + 4) : null;
            at += masked ? 4 : 0;
            const payload = Buffer.from(pending.subarray(at, at + n));
            if (mask) for (let i = 0; i < n; ++i) payload[i] ^= mask[i & 3];
            pending = pending.subarray(at + n);
            if (opcode === 2) {
                const r = new FrameReader();
                r.push(payload);
                const next = r.next();
                const m = next.status === FrameStatus.message ? ClientMessage.decode(next.body) : null;
                console.log(`subscribe ${JSON.stringify(m ? ClientMessage.toObject(m, { enums: String }) : null)}`);
                stop();
                play(0);
            } else if (opcode === 8) {
                stop();
                socket.end(frame(8, Buffer.alloc(0)));
            } else if (opcode === 9) {
                socket.write(frame(10, payload));
            }
        }
    });
    socket.on('close', stop);
    socket.on('error', stop);
});

server.listen(port, '127.0.0.1', () => {
    const lastTick = numberOf64(lastFleet?.tick);
    console.log(`serving http://127.0.0.1:${server.address().port}/ (${ticks.length} ticks to tick ${lastTick})`);
});
