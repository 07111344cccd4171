// The stream's WebSocket (same host and port as the page, path /stream): opens it, subscribes
// once, hands each framed message on, and when the socket closes tries again by itself with
// backoff, 1 s doubling to 5 s (a daemon restarting is back within seconds; a longer wait
// would only leave the page blank longer, a shorter one would knock at a daemon that is
// down several times a second).
//
// Every connection starts afresh: the caller is told (onConnect) before the first message, and
// the server's first births frame is a live set. A peer's bad framing ends the connection as
// the C++ client ends it; nothing is written to the console (a failed connect may still show
// in the browser's own console, which no page can prevent).

import { FrameReader, FrameStatus } from './framing.js';
import { decodeServerMessage, subscribeBytes } from './proto.js';

export const firstRetryS = 1;
export const lastRetryS = 5;

/// ws://HOST/stream, or wss:// for a page served over https.
export function streamUrl(location) {
    return `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/stream`;
}

export class StreamConnection {
    /**
     * `handlers`: onConnect(), onMessage(kind, message), onError(text) for a peer's bad
     * bytes, onState() when connected or state changes.
     */
    constructor(url, handlers, resolutionM = 0.05) {
        this.url = url;
        this.handlers = handlers;
        this.resolutionM = resolutionM;
        this.socket = null;
        this.connected = false;
        this.state = 'connecting…';
        this.retryS = firstRetryS;
        this.timer = null;
        this.bytes = 0; // received, all connections together
        this.connections = 0;
    }

    start() {
        this.open();
    }

    setState(connected, state) {
        this.connected = connected;
        this.state = state;
        this.handlers.onState?.();
    }

    open() {
        this.timer = null;
        this.setState(false, 'connecting…');
        let socket;
        try {
            socket = new WebSocket(this.url);
        } catch (e) {
            this.handlers.onError?.(`cannot open ${this.url}: ${e.message}`);
            this.retry();
            return;
        }
        socket.binaryType = 'arraybuffer';
        this.socket = socket;
        const reader = new FrameReader();
        let counted = false;
        let closing = false; // closed by this page: what still arrives is not taken
        const close = (why) => {
            this.handlers.onError?.(`stream: ${why}; closing`);
            closing = true;
            socket.close();
        };
        socket.onopen = () => {
            ++this.connections;
            this.retryS = firstRetryS;
            this.handlers.onConnect?.();
            socket.send(subscribeBytes(this.resolutionM));
            this.setState(true, 'connected');
        };
        socket.onmessage = (event) => {
            if (closing) return;
            if (!(event.data instanceof ArrayBuffer)) {
                // The stream is binary; a text message is no part of it.
                if (!counted) this.handlers.onError?.('stream: a text message (ignored)');
                counted = true;
                return;
            }
            this.bytes += event.data.byteLength;
            reader.push(new Uint8Array(event.data));
            try {
                this.take(reader, close);
            } catch (e) {
                // A fault of this page's, not the peer's: said once, and the stream starts
                // again from a live set rather than building on what the fault left.
                close(e.message);
            }
        };
        socket.onerror = () => {
            // onclose follows and says what happens next.
        };
        socket.onclose = () => {
            if (this.socket !== socket) return;
            this.socket = null;
            this.retry();
        };
    }

    /// Hands on every whole message `reader` holds; a peer's bad bytes `close` the socket.
    take(reader, close) {
        for (;;) {
            const next = reader.next();
            if (next.status === FrameStatus.needMore) return;
            if (next.status !== FrameStatus.message) {
                close(next.status);
                return;
            }
            const decoded = decodeServerMessage(next.body);
            if (decoded.error) {
                // As the C++ client: a message that does not parse ends the stream.
                close(decoded.error);
                return;
            }
            this.handlers.onMessage(decoded.kind, decoded.message);
        }
    }

    retry() {
        const wait = this.retryS;
        this.retryS = Math.min(this.retryS * 2, lastRetryS);
        this.setState(false, `connecting… (again in ${wait} s)`);
        this.timer = setTimeout(() => this.open(), wait * 1000);
    }
}
