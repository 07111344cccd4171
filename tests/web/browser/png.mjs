// Reads the PNGs these tests compare, Chromium's screenshots and wake-view's pictures, into RGB
// bytes with node's zlib: 8-bit RGB or RGBA, not interlaced, which is all either writes. Any
// other kind is refused with a reason rather than misread.

import { inflateSync } from 'node:zlib';

const signature = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);

/// {width, height, rgb: Uint8Array of width × height × 3} from the bytes of a PNG file.
export function decodePng(bytes) {
    if (bytes.length < 8 || !bytes.subarray(0, 8).equals(signature)) throw new Error('not a PNG');
    let width = 0;
    let height = 0;
    let channels = 0;
    const idat = [];
    for (let at = 8; at + 12 <= bytes.length;) {
        const length = bytes.readUInt32BE(at);
        const type = bytes.toString('latin1', at + 4, at + 8);
        const body = bytes.subarray(at + 8, at + 8 + length);
        if (type === 'IHDR') {
            width = body.readUInt32BE(0);
            height = body.readUInt32BE(4);
            const [depth, colour, , , interlace] = body.subarray(8, 13);
            if (depth !== 8 || (colour !== 2 && colour !== 6) || interlace !== 0) {
                throw new Error(`PNG of bit depth ${depth}, colour type ${colour}, interlace ` +
                    `${interlace}: only 8-bit RGB or RGBA without interlace is read`);
            }
            channels = colour === 2 ? 3 : 4;
        } else if (type === 'IDAT') {
            idat.push(body);
        } else if (type === 'IEND') {
            break;
        }
        at += 12 + length;
    }
    if (channels === 0) throw new Error('PNG without IHDR');
    const raw = inflateSync(Buffer.concat(idat));
    const stride = width * channels;
    if (raw.length < height * (stride + 1)) throw new Error('PNG image data too short');
    const rows = new Uint8Array(height * stride);
    // Each row is a filter byte and the filtered bytes (PNG spec, section 9): undo them with
    // the row above, which is zero above the first row.
    for (let y = 0; y < height; ++y) {
        const filter = raw[y * (stride + 1)];
        const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
        const out = rows.subarray(y * stride, (y + 1) * stride);
        const up = y > 0 ? rows.subarray((y - 1) * stride, y * stride) : new Uint8Array(stride);
        for (let i = 0; i < stride; ++i) {
            const a = i >= channels ? out[i - channels] : 0;
            const b = up[i];
            const c = i >= channels ? up[i - channels] : 0;
            let p;
            switch (filter) {
                case 0: p = 0; break;
                case 1: p = a; break;
                case 2: p = b; break;
                case 3: p = (a + b) >> 1; break;
                case 4: {
                    const pa = Math.abs(b - c);
                    const pb = Math.abs(a - c);
                    const pc = Math.abs(a + b - 2 * c);
                    p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
                    break;
                }
                default: throw new Error(`PNG row ${y}: filter type ${filter}`);
            }
            out[i] = (src[i] + p) & 0xff;
        }
    }
    if (channels === 3) return { width, height, rgb: rows };
    const rgb = new Uint8Array(width * height * 3);
    for (let i = 0, j = 0; i < rows.length; i += 4, j += 3) {
        rgb[j] = rows[i];
        rgb[j + 1] = rows[i + 1];
        rgb[j + 2] = rows[i + 2];
    }
    return { width, height, rgb };
}
