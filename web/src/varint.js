// Protobuf's base-128 varints and zigzag (src/common/varint.hpp), read from bytes a peer chose,
// and little-endian float32: the byte primitives of the stream's framing and packed particles.
//
// A varint holds up to 64 bits, more than a JS number carries exactly. Values below 2^53 come
// back as numbers (every varint the server writes for a real particle); larger ones as BigInt,
// wrapped to 64 bits as C++'s uint64_t wraps them, so that a peer's odd bytes are judged as
// births.cpp judges them rather than rounded into something else.

/// A 64-bit varint takes at most 10 bytes.
export const maxVarint64Bytes = 10;

/**
 * Reads the varint of at most `maxBytes` bytes at `at` of `bytes`. Returns its byte count (0
 * when `bytes` ends before it does, maxBytes + 1 when it runs longer: garbage even where the
 * value would be small), and the value in `out.value` when the count is valid.
 */
export function readVarint(bytes, at, out, maxBytes = maxVarint64Bytes) {
    const size = bytes.length - at;
    const n = Math.min(size, maxBytes);
    let value = 0;
    let scale = 1;
    for (let i = 0; i < n; ++i) {
        const byte = bytes[at + i];
        if (i < 7) {
            // 7 bytes are 49 bits: exact as a number.
            value += (byte & 0x7f) * scale;
            scale *= 128;
            if ((byte & 0x80) === 0) {
                out.value = value;
                return i + 1;
            }
        } else if ((byte & 0x80) === 0) {
            out.value = bigVarint(bytes, at, i + 1);
            return i + 1;
        }
    }
    return size >= maxBytes ? maxBytes + 1 : 0;
}

// A varint of 8 to 10 bytes: as uint64_t, bits past 64 dropped; a number when it fits exactly.
function bigVarint(bytes, at, count) {
    let v = 0n;
    for (let i = count - 1; i >= 0; --i) v = (v << 7n) | BigInt(bytes[at + i] & 0x7f);
    v = BigInt.asUintN(64, v);
    return v <= BigInt(Number.MAX_SAFE_INTEGER) ? Number(v) : v;
}

/// Zigzag back to a signed value, as protobuf's sint64: a number, or a BigInt for a BigInt.
export function unzigzag(z) {
    if (typeof z === 'bigint') return BigInt.asIntN(64, (z >> 1n) ^ -(z & 1n));
    return z % 2 === 0 ? z / 2 : -(z + 1) / 2;
}

/// Zigzag, as protobuf's sint64, for values within ±2^52 (tests and encoders).
export function zigzag(v) {
    return v >= 0 ? v * 2 : -v * 2 - 1;
}

/// Appends `n` (a non-negative number below 2^53, or a BigInt) as a varint to `out`, an array.
export function putVarint(out, n) {
    let v = BigInt(n);
    while (v >= 0x80n) {
        out.push(Number(v & 0x7fn) | 0x80);
        v >>= 7n;
    }
    out.push(Number(v));
}

/// Appends `v` as a little-endian float32 to `out`, an array.
export function putF32(out, v) {
    const b = new Uint8Array(new Float32Array([v]).buffer);
    for (const x of b) out.push(x);
}

/// `bytes` (a Uint8Array, or a Buffer) as a DataView of the same memory.
export function viewOf(bytes) {
    return new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
}

/**
 * A uint64 field as protobufjs gives it (a Long, or a number where long.js is absent), or as
 * protobuf's JSON mapping writes it (a decimal string), as a number: exact below 2^53, which a
 * tick counter at 60 Hz reaches after 4.7 million years. Missing: 0.
 */
export function numberOf64(v) {
    if (v === undefined || v === null) return 0;
    if (typeof v === 'number') return v;
    if (typeof v === 'bigint' || typeof v === 'string') return Number(v);
    if (typeof v.toNumber === 'function') return v.toNumber();
    return Number(v);
}
