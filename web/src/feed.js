// The births stream → what the page draws: the fleet of the last FleetState and, for the GPU,
// every particle once, as the launch state it was born with (src/render/births_feed.cpp).
//
// The page never holds or walks the live set: each tick's births are appended to `pending`
// as 44-byte GPU records, which the particle buffer uploads, and the vertex shader evaluates
// them. Per vessel the page keeps a slot and a generation; a particle carries its vessel's slot
// and the generation it was born in. When a vessel's particles are replaced (a live set for it,
// a live-set snapshot of the whole fleet) or it leaves the FleetState, its generation moves on
// and the shader stops drawing the older ones at once, long before their death ticks. Which
// frames apply is BirthsSync's. Pure: no DOM, no GL.

import { BirthsSync, Outcome } from './births_sync.js';
import { emitterCount } from './births.js';
import { numberOf64 } from './varint.js';

/// One GPU record: x0 y0 z0 vx vy vz az (float32), birth death vessel emitter (uint32). Ticks
/// are the stream's modulo 2^32: the shaders subtract them as unsigned, right for any life
/// under 2^31 ticks.
export const recordWords = 11;
export const recordBytes = recordWords * 4;

/// Vessel slots (16 bits of a record's vessel word): vessels beyond them are listed, without
/// particles.
export const maxSlots = 65535;

export function vesselTag(slot, generation) {
    return ((slot << 16) | (generation & 0xffff)) >>> 0;
}

/// What a vessel shows as: its name, else its MMSI, else its key (ViewVessel::label).
export function vesselLabel(v) {
    if (v.name) return v.name;
    if (v.mmsi) return String(v.mmsi);
    return v.key;
}

/// A growable array of GPU records.
export class RecordList {
    constructor(capacity = 4096) {
        this.size = 0;
        this.allocate(capacity);
    }

    allocate(capacity) {
        const bytes = new ArrayBuffer(capacity * recordBytes);
        const f32 = new Float32Array(bytes);
        const u32 = new Uint32Array(bytes);
        if (this.u32) u32.set(this.u32.subarray(0, this.size * recordWords));
        this.bytes = bytes;
        this.f32 = f32;
        this.u32 = u32;
        this.capacity = capacity;
    }

    /// Room for `n` more records.
    reserve(n) {
        if (this.size + n > this.capacity) {
            this.allocate(Math.max(this.capacity * 2, this.size + n));
        }
    }

    clear() {
        this.size = 0;
    }
}

// Deaths per tick modulo the wheel, per emitter, for live(); lives past it count as its length
// (the server's are at most 20 s, 1,200 ticks).
const wheelTicks = 8192;

export class BirthsFeed {
    constructor() {
        this.sync = new BirthsSync();
        /// The fleet of the last FleetState, in its order: {key, mmsi, name, hasPosition,
        /// eastM, northM, hasHeading, headingDeg, hasSpeed, speedKn, lengthM, beamM, stale,
        /// emitting, sources, slot}.
        this.vessels = [];
        this.index = new Map(); // key → vessels
        this.slots = new Map(); // key → slot
        this.freeSlots = [];
        /// Each slot's current generation: the low 16 bits a record's tag must carry to be drawn.
        this.generations = [];
        this.generationsChanged = true;
        /// Records appended since the caller last cleared it, in arrival order.
        this.pending = new RecordList();
        this.wheel = new Uint32Array(wheelTicks * emitterCount);
        this.liveCounts = [0, 0, 0];
        // The drawing clock: FleetStates move it on as well as births.
        this.tick = 0;
        this.haveTick = false;
        this.timeS = 0;
        this.stepS = 1 / 60;
        this.birthsByEmitter = [0, 0, 0];
        this.vesselsWithoutSlot = 0;
    }

    get inStep() {
        return this.sync.inStep;
    }

    /// Particles alive at tick, per emitter, counted from their death ticks: exact but for
    /// those of a vessel whose particles were replaced, which count until their death.
    live() {
        return this.liveCounts.slice();
    }

    find(key) {
        const i = this.index.get(key);
        return i === undefined ? null : this.vessels[i];
    }

    /// Forgets everything (a new connection): every slot's generation moves on, and births
    /// wait for the new connection's first live set.
    reset() {
        for (const slot of this.slots.values()) this.invalidate(slot);
        this.slots.clear();
        this.freeSlots = [];
        this.vessels = [];
        this.index.clear();
        this.pending.clear();
        this.forgetLive();
        this.haveTick = false;
        this.sync.restart();
    }

    slotFor(key) {
        const known = this.slots.get(key);
        if (known !== undefined) return known;
        let slot;
        if (this.freeSlots.length > 0) {
            slot = this.freeSlots.pop();
        } else if (this.generations.length < maxSlots) {
            slot = this.generations.length;
            this.generations.push(0);
            this.generationsChanged = true;
        } else {
            ++this.vesselsWithoutSlot;
            return maxSlots;
        }
        this.slots.set(key, slot);
        return slot;
    }

    invalidate(slot) {
        if (slot >= this.generations.length) return;
        this.generations[slot] = (this.generations[slot] + 1) & 0xffff;
        this.generationsChanged = true;
    }

    /**
     * A FleetState (decoded from the stream, or from /api/fleet): the fleet is now its
     * vessels, in its order; vessels gone from it lose their particles (their generation moves
     * on and their slot is free again). Optional fields are present where not null.
     */
    takeFleet(fleet) {
        const next = [];
        const index = new Map();
        for (const fv of fleet.vessels ?? []) {
            const key = fv.key ?? '';
            if (index.has(key)) continue; // listed twice
            index.set(key, next.length);
            const has = (x) => x !== null && x !== undefined;
            next.push({
                key,
                mmsi: fv.mmsi ?? 0,
                name: fv.name ?? '',
                hasPosition: has(fv.eastM) && has(fv.northM),
                eastM: fv.eastM ?? 0,
                northM: fv.northM ?? 0,
                hasHeading: has(fv.headingDeg),
                headingDeg: fv.headingDeg ?? 0,
                hasSpeed: has(fv.speedKn),
                speedKn: fv.speedKn ?? 0,
                lengthM: fv.lengthM ?? 0,
                beamM: fv.beamM ?? 0,
                ageS: fv.ageS ?? 0,
                stale: fv.stale === true,
                emitting: fv.emitting === true,
                sources: fv.sources ?? [],
                slot: this.slotFor(key),
            });
        }
        for (const [key, slot] of this.slots) {
            if (index.has(key)) continue;
            this.invalidate(slot);
            this.freeSlots.push(slot);
            this.slots.delete(key);
        }
        this.vessels = next;
        this.index = index;
        this.advanceTo(numberOf64(fleet.tick));
        this.timeS = fleet.timeS ?? 0;
    }

    /// A BirthsFrame; returns BirthsSync's outcome. The first error of a bad vessel is in
    /// sync.lastError.
    takeBirths(births) {
        const outcome = this.sync.take(births, this);
        if (outcome !== Outcome.outOfStep) {
            this.timeS = births.timeS ?? 0;
            if (births.stepS > 0) this.stepS = births.stepS;
        }
        return outcome;
    }

    forgetLive() {
        this.wheel.fill(0);
        this.liveCounts = [0, 0, 0];
    }

    // BirthsSync's keeper.

    /// Everything drawn before goes: every slot's generation moves on.
    forgetAll() {
        for (const slot of this.slots.values()) this.invalidate(slot);
        this.forgetLive();
        this.pending.clear();
    }

    /// Takes the deaths due by `tick` off live().
    advanceTo(tick) {
        if (this.haveTick && tick > this.tick && tick - this.tick < wheelTicks) {
            for (let t = this.tick + 1; t <= tick; ++t) {
                const at = (t % wheelTicks) * emitterCount;
                for (let e = 0; e < emitterCount; ++e) {
                    this.liveCounts[e] -= Math.min(this.liveCounts[e], this.wheel[at + e]);
                    this.wheel[at + e] = 0;
                }
            }
        } else if (this.haveTick && tick !== this.tick) {
            // Back in time, or a jump past the wheel: whatever it counted has died by now.
            this.forgetLive();
        }
        this.tick = tick;
        this.haveTick = true;
    }

    takeVessel(births) {
        const slot = this.slotFor(births.key);
        // A snapshot's vessels were all invalidated by forgetAll(); once is enough.
        if (births.liveSet && !births.inSnapshot) this.invalidate(slot);
        const b = births.batch;
        const list = this.pending;
        list.reserve(b.count);
        const hasSlot = slot < this.generations.length;
        const tag = hasSlot ? vesselTag(slot, this.generations[slot]) : 0;
        for (let i = 0; i < b.count; ++i) {
            const e = b.emitter[i];
            ++this.birthsByEmitter[e];
            const death = b.death[i];
            if (death <= this.tick) continue; // dead already: nothing to draw
            const left = Math.min(death - this.tick, wheelTicks - 1);
            ++this.wheel[((this.tick + left) % wheelTicks) * emitterCount + e];
            ++this.liveCounts[e];
            if (!hasSlot) continue;
            const w = list.size * recordWords;
            list.f32[w] = b.x0[i];
            list.f32[w + 1] = b.y0[i];
            list.f32[w + 2] = b.z0[i];
            list.f32[w + 3] = b.vx[i];
            list.f32[w + 4] = b.vy[i];
            list.f32[w + 5] = b.vz[i];
            list.f32[w + 6] = b.az[i];
            list.u32[w + 7] = b.birth[i] % 4294967296;
            list.u32[w + 8] = death % 4294967296;
            list.u32[w + 9] = tag;
            list.u32[w + 10] = e;
            ++list.size;
        }
    }
}
