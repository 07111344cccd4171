// The stream's framing on the page: every ServerMessage preceded by its size as a protobuf
// varint (proto/wake/v1/stream.proto, "Framing"), as on the TCP stream and in a wake-tap
// recording. Each WebSocket message carries one or more whole messages; the reader takes bytes
// in any split all the same, as the C++ FrameReader (src/stream/wire.cpp) does, with its limits.
//
// Pure: bytes in, message bodies out; decoding a body is proto.js's.

import { readVarint } from './varint.js';

/// Largest ServerMessage accepted, as wake-tap and the client library accept
/// (src/stream/wire.hpp, max_server_message_bytes): 256 MiB.
export const maxServerMessageBytes = 256 * 1024 * 1024;
/// 5 bytes cover 32 bits, as protobuf's own delimited reader (ReadVarint32) allows; longer is
/// garbage even where the value would be small.
export const maxSizeVarintBytes = 5;

export const FrameStatus = Object.freeze({
    message: 'message',
    needMore: 'need_more',
    badVarint: 'bad_varint', // size varint longer than 5 bytes
    oversize: 'oversize', // announced size above the limit
});

export class FrameReader {
    constructor(maxBodyBytes = maxServerMessageBytes) {
        this.maxBody = maxBodyBytes;
        this.buf = new Uint8Array(0);
        this.begin = 0;
        this.error = null;
        this.scratch = { value: 0 };
    }

    /// Bytes received and not yet handed out as messages.
    get buffered() {
        return this.buf.length - this.begin;
    }

    /// Takes the next bytes received (a Uint8Array; kept, not copied, while it is whole).
    push(bytes) {
        if (this.begin === this.buf.length) {
            this.buf = bytes;
        } else {
            // The rest of a message split across chunks: joined with what follows.
            const joined = new Uint8Array(this.buffered + bytes.length);
            joined.set(this.buf.subarray(this.begin), 0);
            joined.set(bytes, this.buffered);
            this.buf = joined;
        }
        this.begin = 0;
    }

    /**
     * The next complete message body ({status: 'message', body}), or {status: 'need_more'},
     * or the error that ends the stream; after an error the reader stays in it.
     */
    next() {
        if (this.error !== null) return { status: this.error };
        const n = readVarint(this.buf, this.begin, this.scratch, maxSizeVarintBytes);
        if (n === 0) return { status: FrameStatus.needMore };
        if (n > maxSizeVarintBytes) {
            this.error = FrameStatus.badVarint;
            return { status: this.error };
        }
        const size = this.scratch.value;
        if (size > this.maxBody) {
            this.error = FrameStatus.oversize;
            return { status: this.error };
        }
        const start = this.begin + n;
        if (this.buf.length - start < size) return { status: FrameStatus.needMore };
        this.begin = start + size;
        return { status: FrameStatus.message, body: this.buf.subarray(start, start + size) };
    }
}
