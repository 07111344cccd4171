// The page's births decoding and evaluation under node, no browser: the VesselBirths decoder
// against hand-built bytes (births.cpp's layout and error names), BirthsSync's rules, and the
// recorded harbour stream (tests/render/golden/harbour-births.wake) replayed through the
// page's own modules, compared with the C++ side's positions of the same recording.
//
// The comparison needs the C++ reference tool's JSON, named by WAKE_REFERENCE_POSITIONS:
// {"tick": N, "step_s": S, "particles": [{"vessel", "emitter", "x", "y", "z"}, ...]}, every
// live particle at the recording's last tick. Without it that test fails, saying so: a check
// that quietly does not run would read as one that passed.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

import {
    BirthsError, decodeBirths, positionAt, velocityQuantumMps,
} from '../src/births.js';
import { BirthsSync, Outcome } from '../src/births_sync.js';
import { putF32, putVarint, zigzag } from '../src/varint.js';
import { FrameReader, FrameStatus } from '../src/framing.js';
import { ServerMessage, decodeServerMessage } from '../src/proto.js';
import { LiveSet } from '../src/live_set.js';
import { BirthsFeed } from '../src/feed.js';
import { compactRecords } from '../src/particle_buffer.js';

const here = dirname(fileURLToPath(import.meta.url));
const recording = join(here, '..', '..', 'tests', 'render', 'golden', 'harbour-births.wake');
const toleranceM = 1e-3;
const f32 = Math.fround;

// --- hand-built VesselBirths ------------------------------------------------------------

const QUANTIZED = 0;
const FLOAT32 = 1;

/// Bytes of one particle: head (life × 2 + a), [f32 az], then the QUANTIZED deltas and
/// velocity quanta or the FLOAT32 values.
function particleBytes(out, { life, az = null, q = null, f = null }) {
    putVarint(out, life * 2 + (az === null ? 0 : 1));
    if (az !== null) putF32(out, az);
    if (q) for (const v of q) putVarint(out, zigzag(v));
    if (f) for (const v of f) putF32(out, v);
    return out;
}

function vesselBirths(fields, particles = []) {
    const bytes = [];
    for (const p of particles) particleBytes(bytes, p);
    return {
        key: 'v',
        encoding: QUANTIZED,
        resolutionM: f32(0.05),
        liveSet: false,
        runEmitters: [],
        runCounts: [],
        runAges: [],
        particles: new Uint8Array(bytes),
        ...fields,
    };
}

const step = 1 / 60;
const res = f32(0.05);

test('QUANTIZED: deltas across particles and runs, velocity quanta by life, az kept', () => {
    const vb = vesselBirths({ runEmitters: [0, 2], runCounts: [2, 1], runAges: [3, 0] }, [
        { life: 120, az: -9.81, q: [100, -40, 6, 30, -12, 200] },
        { life: 120, q: [-2, 1, 0, 0, 0, -1] }, // same az: no float follows
        { life: 1, q: [5, 5, -6, 7, 0, 0] }, // life 1: T = 1 × step, not 0
    ]);
    const d = decodeBirths(vb, 100, step);
    assert.equal(d.error, null);
    assert.deepEqual(d.runs, [
        { emitter: 0, count: 2, birthTick: 97 },
        { emitter: 2, count: 1, birthTick: 100 },
    ]);
    const b = d.batch;
    assert.equal(b.count, 3);
    const qv120 = velocityQuantumMps(res, 120, step);
    const qv1 = velocityQuantumMps(res, 1, step);
    assert.equal(qv1, res / step);
    assert.equal(qv120, res / (119 * step));
    const expect = [
        { x0: 100, y0: -40, z0: 6, v: [30, -12, 200], qv: qv120, az: f32(-9.81), birth: 97, death: 217, e: 0 },
        { x0: 98, y0: -39, z0: 6, v: [0, 0, -1], qv: qv120, az: f32(-9.81), birth: 97, death: 217, e: 0 },
        { x0: 103, y0: -34, z0: 0, v: [7, 0, 0], qv: qv1, az: f32(-9.81), birth: 100, death: 101, e: 2 },
    ];
    expect.forEach((x, i) => {
        const p = b.particle(i);
        assert.equal(p.x0, f32(x.x0 * res), `x0 of ${i}`);
        assert.equal(p.y0, f32(x.y0 * res), `y0 of ${i}`);
        assert.equal(p.z0, f32(x.z0 * res), `z0 of ${i}`);
        assert.equal(p.vx, f32(x.v[0] * x.qv), `vx of ${i}`);
        assert.equal(p.vy, f32(x.v[1] * x.qv), `vy of ${i}`);
        assert.equal(p.vz, f32(x.v[2] * x.qv), `vz of ${i}`);
        assert.equal(p.az, x.az, `az of ${i}`);
        assert.equal(p.birthTick, x.birth);
        assert.equal(p.deathTick, x.death);
        assert.equal(p.emitter, x.e);
    });
});

test('QUANTIZED: an az change mid-run, and back to the previous value', () => {
    const vb = vesselBirths({ runEmitters: [1], runCounts: [3] }, [
        { life: 10, q: [0, 0, 0, 0, 0, 0] }, // the first's az is compared with 0.0
        { life: 10, az: 2.5, q: [0, 0, 0, 0, 0, 0] },
        { life: 10, az: 0, q: [0, 0, 0, 0, 0, 0] },
    ]);
    const d = decodeBirths(vb, 7, step);
    assert.equal(d.error, null);
    assert.deepEqual([...d.batch.az], [0, 2.5, 0]);
    assert.deepEqual([...d.batch.birth], [7, 7, 7]); // no run ages: born at the frame's tick
});

test('FLOAT32: the launch state as sent, exact', () => {
    const values = [412.125, -73.5, 0.25, 3.3, -1.7, 6.02];
    const vb = vesselBirths({ encoding: FLOAT32, resolutionM: 0, runEmitters: [1], runCounts: [2] }, [
        { life: 90, az: -9.81, f: values },
        { life: 45, f: values.map((v) => -v) },
    ]);
    const d = decodeBirths(vb, 10, step);
    assert.equal(d.error, null);
    const [a, b] = [d.batch.particle(0), d.batch.particle(1)];
    assert.deepEqual([a.x0, a.y0, a.z0, a.vx, a.vy, a.vz], values.map(f32));
    assert.deepEqual([b.x0, b.y0, b.z0, b.vx, b.vy, b.vz], values.map((v) => f32(-v)));
    assert.equal(a.az, f32(-9.81));
    assert.equal(b.az, f32(-9.81));
    assert.equal(a.deathTick, 100);
    assert.equal(b.deathTick, 55);
});

test('positionAt: the float32 ballistic formula, clamped to the surface', () => {
    const p = { x0: f32(10), y0: f32(-5), z0: f32(0.5), vx: f32(2), vy: f32(1), vz: f32(3), az: f32(-9.81), birthTick: 40 };
    const [x, y, z] = positionAt(p, 70, step);
    const t = f32(f32(30) * f32(step));
    assert.equal(x, f32(p.x0 + f32(p.vx * t)));
    assert.equal(y, f32(p.y0 + f32(p.vy * t)));
    assert.equal(z, f32(p.z0 + f32(f32(p.vz + f32(f32(0.5 * p.az) * t)) * t)));
    assert.ok(Math.abs(z - (0.5 + 3 * 0.5 - 0.5 * 9.81 * 0.25)) < 1e-5);
    assert.equal(positionAt(p, 200, step)[2], 0); // fallen back: on the surface, not below
    assert.deepEqual(positionAt(p, 40, step), [p.x0, p.y0, p.z0]);
});

// Each case: a legend, the VesselBirths and what births.cpp answers.
const rejects = [
    ['an encoding no schema has', vesselBirths({ encoding: 2 }), BirthsError.unknownEncoding],
    ['QUANTIZED at resolution 0', vesselBirths({ resolutionM: 0 }), BirthsError.badResolution],
    ['QUANTIZED at a resolution not finite', vesselBirths({ resolutionM: Infinity }), BirthsError.badResolution],
    ['QUANTIZED with a step of 0', vesselBirths({}), BirthsError.badResolution, 0],
    ['run counts shorter than emitters', vesselBirths({ runEmitters: [0, 1], runCounts: [1] },
        [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badRuns],
    ['run ages of another length', vesselBirths({ runEmitters: [0, 1], runCounts: [1, 1], runAges: [0] },
        [{ life: 5, q: [0, 0, 0, 0, 0, 0] }, { life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badRuns],
    ['an empty run', vesselBirths({ runEmitters: [0], runCounts: [0] }), BirthsError.badRuns],
    ['an unknown emitter', vesselBirths({ runEmitters: [3], runCounts: [1] },
        [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badRuns],
    ['a birth before tick 0', vesselBirths({ runEmitters: [0], runCounts: [1], runAges: [11] },
        [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badRuns],
    ['more particles than the bytes can carry', vesselBirths({ runEmitters: [0], runCounts: [2] },
        [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badRuns],
    ['a huge run count', vesselBirths({ runEmitters: [0], runCounts: [4294967295] },
        [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badRuns],
    ['a life of 0 ticks', vesselBirths({ runEmitters: [0], runCounts: [1] },
        [{ life: 0, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badValue],
    ['a life past 2^32 ticks', vesselBirths({ runEmitters: [0], runCounts: [1] },
        [{ life: 2 ** 32 + 1, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badValue],
    ['az not a number', vesselBirths({ runEmitters: [0], runCounts: [1] },
        [{ life: 5, az: NaN, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.badValue],
    ['FLOAT32 with an infinite velocity', vesselBirths({ encoding: FLOAT32, runEmitters: [0], runCounts: [1] },
        [{ life: 5, f: [0, 0, 0, Infinity, 0, 0] }]), BirthsError.badValue],
    ['QUANTIZED, a position past float32\'s range', vesselBirths({ resolutionM: 1e38, runEmitters: [0], runCounts: [1] },
        [{ life: 5, q: [1e9, 0, 0, 0, 0, 0] }]), BirthsError.badValue],
    ['the bytes end inside a particle', (() => {
        // Head and az (5 bytes) and two varints: 7 bytes, the least a particle takes, so the
        // count passes and the third position varint is missing.
        const bytes = particleBytes([], { life: 5, az: 1 });
        bytes.push(0, 0);
        return vesselBirths({ runEmitters: [0], runCounts: [1], particles: new Uint8Array(bytes) });
    })(), BirthsError.truncated],
    ['FLOAT32 ending inside the floats', (() => {
        const bytes = particleBytes([], { life: 5, az: 1, f: [1, 2, 3, 4, 5] });
        return vesselBirths({ encoding: FLOAT32, runEmitters: [0], runCounts: [1], particles: new Uint8Array(bytes) });
    })(), BirthsError.truncated],
    ['a varint longer than 10 bytes', vesselBirths({ runEmitters: [0], runCounts: [1],
        particles: new Uint8Array([10, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 0x80, 1, 0, 0, 0, 0, 0]) }),
    BirthsError.truncated],
    ['a byte after the last particle', (() => {
        const bytes = particleBytes([], { life: 5, q: [0, 0, 0, 0, 0, 0] });
        bytes.push(0);
        return vesselBirths({ runEmitters: [0], runCounts: [1], particles: new Uint8Array(bytes) });
    })(), BirthsError.trailingBytes],
    ['particles and no runs', vesselBirths({}, [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]), BirthsError.trailingBytes],
];

test('malformed VesselBirths are refused with births.cpp\'s error names', () => {
    for (const [legend, vb, expected, stepS = step] of rejects) {
        const d = decodeBirths(vb, 10, stepS);
        assert.equal(d.error, expected, legend);
        assert.equal(d.batch, undefined, `${legend}: nothing decoded`);
    }
});

test('quanta sums past 2^53 wrap as int64 and are checked as floats, as in C++', () => {
    // 2^62 quanta twice: 2^63 wraps to −2^63; × 0.05 is a finite float32 (about −4.6e17 m).
    const bytes = [];
    putVarint(bytes, 5 * 2);
    putVarint(bytes, 1n << 63n); // zigzag(2^62)
    putVarint(bytes, 0);
    putVarint(bytes, 0);
    for (let i = 0; i < 3; ++i) putVarint(bytes, 0);
    putVarint(bytes, 5 * 2);
    putVarint(bytes, 1n << 63n);
    for (let i = 0; i < 5; ++i) putVarint(bytes, 0);
    const vb = vesselBirths({ runEmitters: [0], runCounts: [2], particles: new Uint8Array(bytes) });
    const d = decodeBirths(vb, 10, step);
    assert.equal(d.error, null);
    assert.equal(d.batch.x0[0], f32(2 ** 62 * res));
    assert.equal(d.batch.x0[1], f32(-(2 ** 63) * res));
});

test('a VesselBirths through protobufjs decodes as the hand-built one', () => {
    const vb = vesselBirths({ runEmitters: [0, 1], runCounts: [1, 1], runAges: [2, 0] }, [
        { life: 30, az: -9.81, q: [1, 2, 3, 4, 5, 6] },
        { life: 20, q: [-1, -2, -3, -4, -5, -6] },
    ]);
    const wire = ServerMessage.encodeDelimited({
        births: { tick: 50, timeS: 50 / 60, stepS: step, liveSet: true, vessels: [vb] },
    }).finish();
    const reader = new FrameReader();
    reader.push(wire);
    const next = reader.next();
    assert.equal(next.status, FrameStatus.message);
    const m = decodeServerMessage(next.body);
    assert.equal(m.kind, 'births');
    const a = decodeBirths(m.message.vessels[0], 50, step);
    const b = decodeBirths(vb, 50, step);
    assert.equal(a.error, null);
    assert.deepEqual(a, b);
});

// --- BirthsSync ---------------------------------------------------------------------------

class Keeper {
    constructor() {
        this.calls = [];
    }
    forgetAll() {
        this.calls.push('forget');
    }
    advanceTo(tick) {
        this.calls.push(`advance ${tick}`);
    }
    takeVessel(b) {
        this.calls.push(`vessel ${b.key} ${b.liveSet ? 'whole' : 'births'} ${b.batch.count}`);
    }
}

function frame(tick, liveSet, vessels) {
    return { tick, timeS: tick * step, stepS: step, liveSet, vessels };
}
const one = () => vesselBirths({ key: 'a', runEmitters: [0], runCounts: [1] },
    [{ life: 5, q: [0, 0, 0, 0, 0, 0] }]);

test('BirthsSync: births wait for a live set, then go tick by tick; a gap or a bad vessel waits again', () => {
    const sync = new BirthsSync();
    const k = new Keeper();
    assert.equal(sync.take(frame(5, false, [one()]), k), Outcome.outOfStep, 'births before any live set');
    assert.equal(sync.take(frame(6, true, [one()]), k), Outcome.resynced);
    assert.equal(sync.take(frame(7, false, [one()]), k), Outcome.applied);
    assert.equal(sync.take(frame(7, false, [one()]), k), Outcome.outOfStep, 'a tick seen twice');
    assert.equal(sync.take(frame(8, false, [one()]), k), Outcome.outOfStep, 'still waiting');
    assert.equal(sync.take(frame(9, true, []), k), Outcome.resynced);
    const bad = { ...one(), key: 'b', resolutionM: 0 };
    assert.equal(sync.take(frame(10, false, [one(), bad, one()]), k), Outcome.badMessage);
    assert.deepEqual(sync.lastError, { key: 'b', error: BirthsError.badResolution });
    assert.equal(sync.take(frame(11, false, [one()]), k), Outcome.outOfStep);
    assert.deepEqual(k.calls, [
        'forget', 'advance 6', 'vessel a whole 1',
        'advance 7', 'vessel a births 1',
        'forget', 'advance 9',
        'advance 10', 'vessel a births 1', // the vessels before the bad one were handed over
    ]);
    assert.equal(sync.stats.outOfStep, 4);
    assert.equal(sync.stats.badMessages, 1);
    assert.equal(sync.stats.resyncs, 2);
});

test('FrameReader: messages in any split; an overlong size varint or an oversize message ends it', () => {
    const wire = Uint8Array.from([3, 1, 2, 3, 0, 2, 9, 9]);
    for (let cut = 0; cut <= wire.length; ++cut) {
        const r = new FrameReader();
        const bodies = [];
        for (const part of [wire.subarray(0, cut), wire.subarray(cut)]) {
            r.push(part);
            for (let n = r.next(); n.status === FrameStatus.message; n = r.next()) bodies.push([...n.body]);
        }
        assert.deepEqual(bodies, [[1, 2, 3], [], [9, 9]], `cut at ${cut}`);
    }
    const long = new FrameReader();
    long.push(Uint8Array.from([0x80, 0x80, 0x80, 0x80, 0x80, 0x00]));
    assert.equal(long.next().status, FrameStatus.badVarint);
    const big = new FrameReader(10);
    big.push(Uint8Array.from([11]));
    assert.equal(big.next().status, FrameStatus.oversize);
    assert.equal(big.next().status, FrameStatus.oversize, 'the reader stays in its error');
    assert.equal(decodeServerMessage(Uint8Array.from([0xff])).error, 'unparseable');
    assert.equal(decodeServerMessage(new Uint8Array(0)).error, 'unknown_message');
});

// --- the recorded stream ----------------------------------------------------------------

/// The recording replayed through the page's modules: the CPU live set and the GPU feed.
function replay() {
    const bytes = readFileSync(recording);
    const reader = new FrameReader();
    reader.push(new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength));
    const live = new LiveSet();
    const feed = new BirthsFeed();
    const records = { list: null };
    const outcomes = [];
    for (;;) {
        const next = reader.next();
        if (next.status === FrameStatus.needMore) break;
        assert.equal(next.status, FrameStatus.message);
        const m = decodeServerMessage(next.body);
        assert.equal(m.error, undefined);
        if (m.kind === 'fleet') {
            live.takeFleet(m.message);
            feed.takeFleet(m.message);
        } else {
            assert.equal(m.kind, 'births');
            outcomes.push(live.takeBirths(m.message));
            assert.equal(feed.takeBirths(m.message), outcomes[outcomes.length - 1]);
        }
    }
    assert.equal(reader.buffered, 0, 'the recording ends between messages');
    records.list = feed.pending;
    return { live, feed, outcomes, records };
}

/// Every live particle at the recording's last tick, as the page evaluates it.
function positionsAt(live, tick) {
    return live.positionsAt(tick).map((p) => ({
        vessel: p.vessel, emitter: p.emitter, x: p.position[0], y: p.position[1], z: p.position[2],
    }));
}

test('the recorded stream: a live set, then births tick after tick, both vessels emitting', () => {
    const { live, feed, outcomes, records } = replay();
    assert.equal(outcomes[0], Outcome.resynced, 'the first BirthsFrame is a live set');
    assert.ok(outcomes.length >= 2);
    assert.ok(outcomes.slice(1).every((o) => o === Outcome.applied));
    const particles = positionsAt(live, live.tick);
    assert.equal(particles.length, live.live());
    const vessels = ['244789000', '244456000'];
    assert.deepEqual([...new Set(particles.map((p) => p.vessel))].sort(), [...vessels].sort());
    for (const key of vessels) {
        for (let e = 0; e < 3; ++e) {
            const n = particles.filter((p) => p.vessel === key && p.emitter === e).length;
            assert.ok(n > 0, `vessel ${key} has particles of emitter ${e}`);
        }
    }
    for (const p of particles) {
        assert.ok([p.x, p.y, p.z].every(Number.isFinite), 'finite');
        assert.ok(p.z >= 0, 'never below the surface');
    }
    // The GPU feed counts what the CPU set holds, and of its records exactly those are drawn.
    const counts = feed.live();
    assert.equal(counts[0] + counts[1] + counts[2], live.live());
    const list = records.list;
    const kept = compactRecords(list, list.size, feed.tick, feed.generations);
    assert.equal(kept, live.live());
});

/// The reference's particles matched to ours: both sorted by vessel, emitter, x, y, z, and each
/// reference particle paired with an unused one of ours within the tolerance on every axis
/// (a window over x in the sorted order, so that near-ties sorted apart still pair up).
function unmatched(ours, reference) {
    const order = (a, b) => (a.vessel < b.vessel ? -1 : a.vessel > b.vessel ? 1 : 0) ||
        a.emitter - b.emitter || a.x - b.x || a.y - b.y || a.z - b.z;
    ours.sort(order);
    reference.sort(order);
    const used = new Uint8Array(ours.length);
    const missing = [];
    let lo = 0;
    for (const r of reference) {
        while (lo < ours.length && order(ours[lo], { ...r, x: r.x - toleranceM, y: -Infinity, z: -Infinity }) < 0) ++lo;
        let found = -1;
        for (let i = lo; i < ours.length; ++i) {
            const o = ours[i];
            if (o.vessel !== r.vessel || o.emitter !== r.emitter || o.x > r.x + toleranceM) break;
            if (!used[i] && Math.abs(o.y - r.y) <= toleranceM && Math.abs(o.z - r.z) <= toleranceM) {
                found = i;
                break;
            }
        }
        if (found < 0) missing.push(r);
        else used[found] = 1;
    }
    return { missing, extra: ours.filter((_, i) => !used[i]) };
}

test('the recorded stream matches the C++ reference positions at its last tick', () => {
    const path = process.env.WAKE_REFERENCE_POSITIONS;
    assert.ok(path, 'WAKE_REFERENCE_POSITIONS is not set: it must name the JSON of every live ' +
        'particle at the last tick of tests/render/golden/harbour-births.wake, written by the ' +
        'C++ reference tool ({"tick", "step_s", "particles": [{"vessel", "emitter", "x", "y", "z"}]})');
    const reference = JSON.parse(readFileSync(path, 'utf8'));
    const { live } = replay();
    assert.equal(Number(reference.tick), live.tick, 'the reference is of the recording\'s last tick');
    assert.ok(Math.abs(Number(reference.step_s) - live.stepS) < 1e-12, 'the same step');
    const theirs = reference.particles.map((p) => ({
        vessel: String(p.vessel), emitter: Number(p.emitter), x: p.x, y: p.y, z: p.z,
    }));
    const ours = positionsAt(live, live.tick);
    assert.equal(ours.length, theirs.length, 'as many particles');
    const { missing, extra } = unmatched(ours, theirs);
    assert.deepEqual(missing.slice(0, 5), [], `${missing.length} reference particles have no match within ${toleranceM} m`);
    assert.deepEqual(extra.slice(0, 5), [], `${extra.length} of the page's particles are not in the reference`);
});
