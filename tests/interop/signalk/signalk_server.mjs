#!/usr/bin/env node
// A signalk-server 2.23.0 for one test: the peer that waked's signalk:// (and, with --tls,
// signalks://) source reads.
//
// It writes a fresh configuration directory (mktemp) whose settings.json has one input, NMEA 0183
// over UDP, so that NMEA 0183 and AIS sentences sent to 127.0.0.1:UDP become Signal K deltas;
// starts the server from the peers' npm prefix (tools/wake.sh build installs it into
// build/npm-peers) with every socket on 127.0.0.1 (loopback.cjs says why that needs a preload);
// waits until GET /signalk answers, then prints one line on stdout and keeps running:
//
//   signalk ready http=127.0.0.1:HTTP udp=UDP pid=PID server_pid=SPID self=CONTEXT [token=JWT]
//   signalk ready https=127.0.0.1:HTTPS ca=PATH udp=UDP pid=PID server_pid=SPID self=CONTEXT [token=JWT]
//
// (the second with --tls: then the server's one listener speaks TLS, and PATH is a copy of its
// self-signed certificate, the trust anchor for a client; there is no plain HTTP port).
//
// pid is this launcher's: SIGTERM (or SIGINT) to it stops the server and removes the
// configuration directory. self is the server's own vessel context (vessels.urn:mrn:...). The
// server's own output goes to stderr.
//
//   node tests/interop/signalk/signalk_server.mjs [--udp-port P] [--http-port P] [--mmsi N]
//        [--token-required] [--tls] [--tls-names SAN] [--prefix DIR] [--ready-timeout SECONDS]
//
//   --udp-port P        the NMEA 0183 UDP input's port (default 0: an ephemeral one)
//   --http-port P       the HTTP/WebSocket port (default 0: an ephemeral one)
//   --mmsi N            the server's own vessel's MMSI, so that self is vessels.urn:mrn:imo:mmsi:N
//                       (default: none, and the server makes up vessels.urn:mrn:signalk:uuid:...)
//   --token-required    security on (the server's token security, no read-only access without a
//                       token): the line ends with token=JWT, a token for the user `wake` (read-
//                       only) to send as `Authorization: Bearer JWT` or ?token=JWT
//   --tls               HTTPS and WSS only, on the --http-port (default 0: an ephemeral one), with
//                       a certificate made for this run: `openssl req -x509 -newkey rsa:2048
//                       -nodes -days 2 -subj /CN=wake-test -addext subjectAltName=SAN`, written
//                       as ssl-cert.pem and ssl-key.pem (mode 600, else the server refuses them)
//                       into the configuration directory, where signalk-server reads them with
//                       settings.json's "ssl": true. The endpoints document then names https://
//                       and wss:// URLs on the request's Host.
//   --tls-names SAN     the certificate's subjectAltName (default IP:127.0.0.1,DNS:localhost): a
//                       name that is not the one a client connects to makes a certificate that
//                       fails its host-name check
//   --prefix DIR        the npm prefix holding signalk-server (default $WAKE_NPM_PEERS, else
//                       build/npm-peers)
//   --ready-timeout S   how long to wait for the server (default 60 s); then exit 1
//
// mDNS, the server's update check, plugins, the app store, its TCP (8375) and NMEA 0183 TCP
// (10110) servers and its MFD announcements are all off: the server reaches nothing beyond this
// machine's loopback.
import { spawn, spawnSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import http from 'node:http';
import https from 'node:https';
import os from 'node:os';
import path from 'node:path';
import crypto from 'node:crypto';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../../..');

function usage(problem) {
    process.stderr.write(`signalk_server.mjs: ${problem}\n`);
    process.exit(2);
}

const options = {
    udp_port: 0, http_port: 0, mmsi: null, token_required: false, tls: false,
    tls_names: 'IP:127.0.0.1,DNS:localhost',
    prefix: path.resolve(process.env.WAKE_NPM_PEERS || path.join(root, 'build/npm-peers')), ready_timeout_s: 60,
};
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
    const value = () => {
        if (i + 1 >= argv.length) usage(`${argv[i]} needs a value`);
        return argv[++i];
    };
    const port = (text, name) => {
        const n = Number(text);
        if (!Number.isInteger(n) || n < 0 || n > 65535) usage(`${name}: not a port: ${text}`);
        return n;
    };
    switch (argv[i]) {
    case '--udp-port': options.udp_port = port(value(), '--udp-port'); break;
    case '--http-port': options.http_port = port(value(), '--http-port'); break;
    case '--mmsi': options.mmsi = value(); if (!/^\d{9}$/.test(options.mmsi)) usage('--mmsi: not 9 digits'); break;
    case '--token-required': options.token_required = true; break;
    case '--tls': options.tls = true; break;
    case '--tls-names': options.tls_names = value(); break;
    case '--prefix': options.prefix = path.resolve(value()); break;
    case '--ready-timeout': options.ready_timeout_s = Number(value()); break;
    case '-h': case '--help':
        process.stdout.write(fs.readFileSync(fileURLToPath(import.meta.url), 'utf8').split('\nimport ')[0] + '\n');
        process.exit(0);
    default: usage(`unknown argument ${argv[i]}`);
    }
}

const server_dir = path.join(options.prefix, 'node_modules/signalk-server');
const server_bin = path.join(server_dir, 'bin/signalk-server');
if (!fs.existsSync(server_bin)) usage(`no signalk-server in ${options.prefix} (tools/wake.sh build installs it)`);
const server_require = createRequire(path.join(server_dir, 'package.json'));

const config_dir = fs.mkdtempSync(path.join(os.tmpdir(), 'wake-signalk-'));
const report_file = path.join(config_dir, 'bound.jsonl');
const write_json = (name, value) => fs.writeFileSync(path.join(config_dir, name), JSON.stringify(value, null, 2) + '\n');

// The schema is the server's own (settings/volare-udp-settings.json in its package; the
// "NMEA0183"/"udp" pair is what its admin UI writes, @signalk/streams/dist/simple.js):
// providers/simple builds udp -> splitting liner -> nmea0183-signalk.
const settings = {
    interfaces: {
        appstore: false, plugins: false, tcp: false, 'nmea-tcp': false, mfd_webapp: false, wasm: false,
    },
    mdns: false,
    ssl: options.tls,
    wsCompression: false,
    pipedProviders: [{
        id: 'udp0183',
        enabled: true,
        pipeElements: [{
            type: 'providers/simple',
            options: {
                logging: false,
                type: 'NMEA0183',
                subOptions: { type: 'udp', port: options.udp_port, validateChecksum: true },
            },
        }],
    }],
};
let token = null;
if (options.token_required) {
    settings.security = { strategy: './tokensecurity' };
    const secret = crypto.randomBytes(32).toString('hex');
    const bcrypt = server_require('bcryptjs');
    write_json('security.json', {
        secretKey: secret,
        allow_readonly: false,
        allowDeviceAccessRequests: false,
        allowNewUserRegistration: false,
        expiration: '1d',
        users: [{ username: 'wake', type: 'readonly', password: bcrypt.hashSync('wake', 4) }],
        devices: [],
        acls: [],
    });
    // What the server's own bin/signalk-generate-token does: a JWT whose id is a user's name,
    // signed with security.json's secretKey.
    token = server_require('jsonwebtoken').sign({ id: 'wake' }, secret, { expiresIn: '1d' });
} else {
    write_json('security.json', {});  // else the server complains at start that there is none
}
write_json('settings.json', settings);

// With --tls: the certificate and key where signalk-server 2.23.0 looks for them
// (dist/security.js getCertificateOptions: ssl-cert.pem and ssl-key.pem in the configuration
// directory, each readable by its owner only; without them it would make its own), and a copy of
// the certificate for clients to trust. Its ports (dist/ports.js): with LISTEN_FDS=1 the one
// listener is fd 3, which loopback.cjs makes 127.0.0.1:--http-port, and with "ssl" it is the HTTPS
// server; the plain HTTP redirect to it comes only with LISTEN_FDS=2, and sslport (3443) is unused.
let ca_file = null;
if (options.tls) {
    const cert = path.join(config_dir, 'ssl-cert.pem');
    const key = path.join(config_dir, 'ssl-key.pem');
    const made = spawnSync('openssl', ['req', '-x509', '-newkey', 'rsa:2048', '-nodes', '-days', '2',
        '-subj', '/CN=wake-test', '-addext', `subjectAltName=${options.tls_names}`,
        '-keyout', key, '-out', cert], { stdio: ['ignore', 'ignore', 'pipe'], encoding: 'utf8' });
    if (made.status !== 0) {
        fs.rmSync(config_dir, { recursive: true, force: true });
        usage(`openssl req failed: ${made.error ? made.error.message : made.stderr.trim()}`);
    }
    fs.chmodSync(cert, 0o600);
    fs.chmodSync(key, 0o600);
    ca_file = path.join(config_dir, 'ca.pem');
    fs.copyFileSync(cert, ca_file);
    fs.chmodSync(ca_file, 0o644);
}
if (options.mmsi) write_json('defaults.json', { vessels: { self: { mmsi: options.mmsi, name: 'wake-test' } } });

let stopping = false;
let ready = false;
const child = spawn(process.execPath, ['--require', path.join(here, 'loopback.cjs'), server_bin], {
    cwd: config_dir,
    stdio: ['ignore', 'pipe', 'inherit'],
    env: {
        // Not the server's own port variables (dist/ports.js; SSLPORT alone would turn TLS on).
        ...Object.fromEntries(Object.entries(process.env)
            .filter(([name]) => !['PORT', 'SSLPORT', 'EXTERNALPORT'].includes(name))),
        SIGNALK_NODE_CONFIG_DIR: config_dir,
        SIGNALK_DISABLE_SERVER_UPDATES: 'true',
        LISTEN_FDS: '1',
        WAKE_LOOPBACK_HTTP_PORT: String(options.http_port),
        WAKE_LOOPBACK_REPORT: report_file,
    },
});
child.stdout.pipe(process.stderr);

function remove_config() {
    fs.rmSync(config_dir, { recursive: true, force: true });
}
function stop() {
    if (stopping) return;
    stopping = true;
    child.kill('SIGTERM');
    setTimeout(() => child.kill('SIGKILL'), 5000).unref();
}
for (const signal of ['SIGTERM', 'SIGINT', 'SIGHUP']) process.on(signal, stop);
child.on('exit', (code, signal) => {
    remove_config();
    if (!stopping) process.stderr.write(`signalk_server.mjs: signalk-server exited (${signal || code})\n`);
    process.exit(stopping ? 0 : 1);
});

function bound() {
    let lines = [];
    try { lines = fs.readFileSync(report_file, 'utf8').split('\n').filter(Boolean).map(JSON.parse); } catch { }
    return {
        http: lines.find((l) => l.kind === 'tcp' && l.what === 'http'),
        udp: lines.find((l) => l.kind === 'udp' && (options.udp_port === 0 || l.port === options.udp_port)),
        stray: lines.filter((l) => l.kind === 'tcp' && l.what !== 'http'),
    };
}

// One GET, trusting only the certificate made above where there is one; {status, body}.
function get(url, headers) {
    return new Promise((resolve, reject) => {
        const client = url.startsWith('https:') ? https : http;
        const request = client.get(url, {
            headers, timeout: 5000,
            // The certificate is trusted; its names are the client's to check (--tls-names).
            ...(ca_file ? { ca: fs.readFileSync(ca_file), checkServerIdentity: () => undefined } : {}),
        },
            (response) => {
                const chunks = [];
                response.on('data', (c) => chunks.push(c));
                response.on('end', () => resolve({ status: response.statusCode, body: Buffer.concat(chunks).toString('utf8') }));
                response.on('error', reject);
            });
        request.on('timeout', () => request.destroy(new Error('timed out')));
        request.on('error', reject);
    });
}

const started = Date.now();
const deadline = started + options.ready_timeout_s * 1000;
const headers = token ? { authorization: `Bearer ${token}` } : {};
while (!stopping && !ready) {
    if (Date.now() > deadline) {
        process.stderr.write(`signalk_server.mjs: no answer from signalk-server in ${options.ready_timeout_s} s\n`);
        stop();
        break;
    }
    const { http: listener, udp, stray } = bound();
    if (listener && udp) {
        try {
            const base = `${options.tls ? 'https' : 'http'}://127.0.0.1:${listener.port}`;
            const discovery = await get(`${base}/signalk`, headers);
            if (discovery.status === 200) {
                const self = await get(`${base}/signalk/v1/api/self`, headers);
                const context = self.status === 200 ? JSON.parse(self.body) : '';
                for (const s of stray) process.stderr.write(`signalk_server.mjs: also listening on ${s.address}:${s.port}\n`);
                process.stderr.write(`signalk_server.mjs: ready after ${Date.now() - started} ms, config in ${config_dir}\n`);
                const where = options.tls ? `https=127.0.0.1:${listener.port} ca=${ca_file}` : `http=127.0.0.1:${listener.port}`;
                process.stdout.write(`signalk ready ${where} udp=${udp.port} pid=${process.pid} ` +
                    `server_pid=${child.pid} self=${context}${token ? ` token=${token}` : ''}\n`);
                ready = true;
                break;
            }
        } catch { }
    }
    await new Promise((resolve) => setTimeout(resolve, 50));  // the poll's interval, not a wait for readiness
}
