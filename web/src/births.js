// Births mode on the page: decoding a BirthsFrame's VesselBirths (proto/wake/v1/stream.proto)
// into launch states, and the formula that places a particle at a tick.
//
// The same decoder as the C++ client library's (src/stream/client/births.cpp): the same
// checks in the same order, the same error names, and float32 values computed as it computes
// them (double arithmetic, then one rounding to float32), so that a particle lands where
// wake-view puts it. Pure: no DOM, no protobufjs; node's tests run it as the page does.

import { maxVarint64Bytes, readVarint, unzigzag, viewOf } from './varint.js';

/// The stream's emitter numbers (wake.v1.Emitter) and the names the page's state uses.
export const emitterCount = 3;
export const emitterKeys = ['ship_wave', 'bow', 'stern'];

/// BirthEncoding values.
export const birthEncodingQuantized = 0;
export const birthEncodingFloat32 = 1;

/// Why a VesselBirths could not be decoded: births_error_name() of births.cpp.
export const BirthsError = Object.freeze({
    unknownEncoding: 'unknown_encoding',
    badResolution: 'bad_resolution', // QUANTIZED with a resolution or a step <= 0 or not finite
    badRuns: 'bad_runs', // run lists of different lengths, an empty run, an unknown emitter, a
    // birth before tick 0, or more particles than the bytes could carry
    truncated: 'truncated', // the particles end inside a particle
    badValue: 'bad_value', // a life of 0 ticks, or a value that is not a finite float
    trailingBytes: 'trailing_bytes', // bytes left after the last run's particles
});

// Ticks are 64-bit on the wire; a life beyond 2^32 ticks (over two years at 60 Hz) is no
// particle of this server (births.cpp, max_life_ticks).
const maxLifeTicks = 2 ** 32;

/// The fewest bytes a particle takes in each encoding: a head varint and six one-byte varints
/// (QUANTIZED), a head and six floats (FLOAT32). A run count beyond bytes / this is refused
/// before anything is allocated.
export const minQuantizedBirthBytes = 7;
export const minFloat32BirthBytes = 25;

/**
 * The velocity quantum of a QUANTIZED particle living `lifeTicks`: resolution / T, T its age at
 * its last tick, max(life - 1, 1) × step, in double as both ends compute it.
 */
export function velocityQuantumMps(resolutionM, lifeTicks, stepS) {
    const last = lifeTicks > 1 ? lifeTicks - 1 : 1;
    return resolutionM / (last * stepS);
}

/**
 * Decoded particles, struct of arrays: launch state (float32, ENU metres, m/s, m/s²), birth and
 * death ticks (exact integers), emitter. Particles are in run order.
 */
export class ParticleBatch {
    constructor(count) {
        this.count = count;
        this.x0 = new Float32Array(count);
        this.y0 = new Float32Array(count);
        this.z0 = new Float32Array(count);
        this.vx = new Float32Array(count);
        this.vy = new Float32Array(count);
        this.vz = new Float32Array(count);
        this.az = new Float32Array(count);
        this.birth = new Float64Array(count);
        this.death = new Float64Array(count); // first tick it is gone
        this.emitter = new Uint8Array(count);
    }

    /// Particle `i` as a plain object.
    particle(i) {
        return {
            x0: this.x0[i], y0: this.y0[i], z0: this.z0[i],
            vx: this.vx[i], vy: this.vy[i], vz: this.vz[i],
            az: this.az[i],
            birthTick: this.birth[i], deathTick: this.death[i],
            emitter: this.emitter[i],
        };
    }
}

/**
 * Where particle `p` ({x0, y0, z0, vx, vy, vz, az, birthTick}) is at `tick` (>= its birth) with
 * the clock step `stepS`, never below the surface: p0 + v·t + ½·(0, 0, az)·t², t = (tick −
 * birth) × step, each operation rounded to float32 in the order of births.hpp's position_at
 * and of the sprite shader. Returns [x, y, z].
 */
export function positionAt(p, tick, stepS) {
    const f = Math.fround;
    const t = f(f(tick - p.birthTick) * f(stepS));
    const z = f(p.z0 + f(f(p.vz + f(f(0.5 * p.az) * t)) * t));
    return [f(p.x0 + f(p.vx * t)), f(p.y0 + f(p.vy * t)), z > 0 ? z : 0];
}

function finite(v) {
    return Number.isFinite(v);
}

// Adds a zigzagged delta to an axis's quanta with int64_t's wrapping, as births.cpp does:
// numbers while exact, BigInt past 2^53.
function addQuanta(q, z) {
    const d = unzigzag(z);
    if (typeof q === 'number' && typeof d === 'number') {
        const sum = q + d;
        if (Number.isSafeInteger(sum)) return sum;
    }
    return BigInt.asIntN(64, BigInt(q) + BigInt(d));
}

/**
 * Decodes `vb`, a VesselBirths as protobufjs decodes it (or a plain object of the same
 * lowerCamelCase fields; missing ones read as their defaults), of the BirthsFrame at
 * `frameTick` (a number) with clock step `stepS`. Returns {error: null, batch, runs} with the
 * runs as [{emitter, count, birthTick}], or {error: name} with nothing decoded.
 */
export function decodeBirths(vb, frameTick, stepS) {
    const encoding = vb.encoding ?? birthEncodingQuantized;
    const quantized = encoding === birthEncodingQuantized;
    if (!quantized && encoding !== birthEncodingFloat32) {
        return { error: BirthsError.unknownEncoding };
    }
    // A float32 field: protobufjs gives its exact value as a number, as static_cast<double>.
    const res = vb.resolutionM ?? 0;
    if (quantized && (!(res > 0) || !finite(res) || !(stepS > 0) || !finite(stepS))) {
        return { error: BirthsError.badResolution };
    }
    const emitters = vb.runEmitters ?? [];
    const counts = vb.runCounts ?? [];
    const ages = vb.runAges ?? [];
    const runCount = emitters.length;
    if (counts.length !== runCount || (ages.length !== 0 && ages.length !== runCount)) {
        return { error: BirthsError.badRuns };
    }
    const bytes = vb.particles ?? new Uint8Array(0);
    const least = quantized ? minQuantizedBirthBytes : minFloat32BirthBytes;
    let total = 0;
    for (let r = 0; r < runCount; ++r) {
        const e = emitters[r];
        const n = counts[r];
        const age = ages.length !== 0 ? ages[r] : 0;
        if (!(e >= 0 && e < emitterCount) || n === 0 || age > frameTick) {
            return { error: BirthsError.badRuns };
        }
        total += n;
        if (total * least > bytes.length) return { error: BirthsError.badRuns };
    }

    const batch = new ParticleBatch(total);
    const runs = [];
    const view = viewOf(bytes);
    const scratch = { value: 0 };
    let at = 0;
    let az = 0;
    const q = [0, 0, 0];
    const position = [batch.x0, batch.y0, batch.z0];
    const velocity = [batch.vx, batch.vy, batch.vz];
    const fields = [...position, ...velocity];
    // Reads the next varint into scratch.value; false when it runs past the end or 10 bytes.
    const varint = () => {
        const n = readVarint(bytes, at, scratch);
        if (n === 0 || n > maxVarint64Bytes) return false;
        at += n;
        return true;
    };
    let i = 0;
    for (let r = 0; r < runCount; ++r) {
        const birth = frameTick - (ages.length !== 0 ? ages[r] : 0);
        runs.push({ emitter: emitters[r], count: counts[r], birthTick: birth });
        for (let k = 0; k < counts[r]; ++k, ++i) {
            if (!varint()) return { error: BirthsError.truncated };
            const head = scratch.value;
            if (typeof head === 'bigint') return { error: BirthsError.badValue };
            const life = Math.floor(head / 2);
            if (life === 0 || life > maxLifeTicks) return { error: BirthsError.badValue };
            if (head % 2 === 1) {
                if (bytes.length - at < 4) return { error: BirthsError.truncated };
                az = view.getFloat32(at, true);
                at += 4;
                if (!finite(az)) return { error: BirthsError.badValue };
            }
            batch.az[i] = az;
            batch.birth[i] = birth;
            batch.death[i] = birth + life;
            batch.emitter[i] = emitters[r];
            if (quantized) {
                for (let a = 0; a < 3; ++a) {
                    if (!varint()) return { error: BirthsError.truncated };
                    q[a] = addQuanta(q[a], scratch.value);
                    position[a][i] = Number(q[a]) * res;
                }
                const qv = velocityQuantumMps(res, life, stepS);
                for (let a = 0; a < 3; ++a) {
                    if (!varint()) return { error: BirthsError.truncated };
                    velocity[a][i] = Number(unzigzag(scratch.value)) * qv;
                }
            } else {
                for (const field of fields) {
                    if (bytes.length - at < 4) return { error: BirthsError.truncated };
                    field[i] = view.getFloat32(at, true);
                    at += 4;
                }
            }
            // Storing into a Float32Array rounds to float32 as Math.fround does (as
            // static_cast<float> of the double): an overflow shows here as infinity.
            for (const field of fields) {
                if (!finite(field[i])) return { error: BirthsError.badValue };
            }
        }
    }
    if (at !== bytes.length) return { error: BirthsError.trailingBytes };
    return { error: null, batch, runs };
}
