// Loaded into signalk-server with `node --require` by signalk_server.mjs: keeps every socket the
// server opens on 127.0.0.1 and says which ports it got.
//
// signalk-server 2.23.0 has no setting for the address it listens on: its HTTP/WebSocket server
// calls server.listen(port) (dist/index.js), its UDP input binds socket.bind(port)
// (@signalk/streams/dist/udp.js), and both take every interface. Its HTTP port cannot be 0
// either: dist/ports.js reads `Number(PORT) || settings.port || 3000`. So this preload, before
// the server's own code runs:
//   - gives a TCP listen or a UDP bind that names no address the address 127.0.0.1;
//   - turns the server's systemd socket-activation path (LISTEN_FDS=1 makes it listen on fd 3)
//     into a listen on 127.0.0.1:WAKE_LOOPBACK_HTTP_PORT, where 0 means an ephemeral port;
//   - appends one JSON line per socket once it listens, {"kind":"tcp"|"udp","port":N,...}, to
//     the file WAKE_LOOPBACK_REPORT, which the launcher reads.
'use strict';

const fs = require('node:fs');
const net = require('node:net');
const dgram = require('node:dgram');

const loopback = '127.0.0.1';
const report_file = process.env.WAKE_LOOPBACK_REPORT;
const http_port = Number(process.env.WAKE_LOOPBACK_HTTP_PORT || 0);

function report(kind, address, what) {
    if (!report_file) return;
    fs.appendFileSync(report_file, JSON.stringify({ kind, address: address.address, port: address.port, what }) + '\n');
}

const listen = net.Server.prototype.listen;
net.Server.prototype.listen = function (...args) {
    const first = args[0];
    let what = 'listen';
    if (first !== null && typeof first === 'object' && !Array.isArray(first)) {
        if (first.fd === 3 && process.env.LISTEN_FDS === '1') {
            args[0] = { port: http_port, host: loopback };
            what = 'http';
        } else if (first.path === undefined && first.fd === undefined && first.handle === undefined &&
                   first._handle === undefined && first.host === undefined) {
            args[0] = { ...first, host: loopback };
        }
    } else if (typeof first === 'number' || (typeof first === 'string' && /^\d+$/.test(first))) {
        if (typeof args[1] !== 'string') args.splice(1, 0, loopback);
    } else if (first === undefined || typeof first === 'function') {
        args.unshift(0, loopback);
    }
    this.once('listening', () => {
        const address = this.address();
        if (address && typeof address === 'object') report('tcp', address, what);
    });
    return listen.apply(this, args);
};

const bind = dgram.Socket.prototype.bind;
dgram.Socket.prototype.bind = function (...args) {
    const first = args[0];
    if (first !== null && typeof first === 'object') {
        if (first.fd === undefined && first.address === undefined) args[0] = { ...first, address: loopback };
    } else if (typeof first === 'function' || first === undefined) {
        args.unshift(0, loopback);
    } else if (typeof args[1] !== 'string') {
        args.splice(1, 0, loopback);
    }
    this.once('listening', () => report('udp', this.address(), 'bind'));
    return bind.apply(this, args);
};
