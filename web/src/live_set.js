// Births → the live set on the CPU: every live particle per vessel and emitter, as the C++
// client library's client::LiveSet keeps it (src/stream/client/live_set.cpp), and where each is
// at a tick.
//
// The page draws from the GPU feed (feed.js) and never walks the live set; this keeper is for
// checking the page's decoding and evaluation against the C++ side's without a GPU (the tests
// replay a recording through it) and for anything that needs positions in JS. Which frames
// apply is BirthsSync's, as for the feed.

import { BirthsSync } from './births_sync.js';
import { emitterCount, emitterKeys, positionAt } from './births.js';

export class LiveSet {
    constructor() {
        this.sync = new BirthsSync();
        /// Vessels in the last FleetState's order: {key, particles: [[...], [...], [...]]},
        /// live particles per emitter, oldest first.
        this.vessels = [];
        this.index = new Map(); // key → vessels
        this.vesselsDropped = 0;
    }

    get tick() {
        return this.sync.tick;
    }
    get stepS() {
        return this.sync.stepS;
    }
    get inStep() {
        return this.sync.inStep;
    }

    /// A FleetState: vessels it does not list are dropped, and the vessels are kept in its order.
    takeFleet(fleet) {
        const next = [];
        const index = new Map();
        for (const fv of fleet.vessels ?? []) {
            const key = fv.key ?? '';
            if (index.has(key)) continue; // a key listed twice (no server does so) is kept once
            index.set(key, next.length);
            next.push(this.index.has(key) ? this.vessels[this.index.get(key)] : newVessel(key));
        }
        for (const key of this.index.keys()) {
            if (!index.has(key)) ++this.vesselsDropped;
        }
        this.vessels = next;
        this.index = index;
    }

    /// A BirthsFrame; returns BirthsSync's outcome.
    takeBirths(births) {
        return this.sync.take(births, this);
    }

    /// Live particles, every vessel and emitter.
    live() {
        let n = 0;
        for (const v of this.vessels) for (const list of v.particles) n += list.length;
        return n;
    }

    /**
     * Every particle alive at `tick` (at or after the set's tick): its vessel's key, its
     * emitter and where it is, [x, y, z] in world ENU metres, evaluated in float32 as the sprite
     * shader evaluates it. Vessels in FleetState order, emitters in order, oldest first.
     */
    positionsAt(tick) {
        const out = [];
        for (const v of this.vessels) {
            for (let e = 0; e < emitterCount; ++e) {
                for (const p of v.particles[e]) {
                    if (!(tick >= p.birthTick && tick < p.deathTick)) continue;
                    out.push({
                        vessel: v.key,
                        emitter: e,
                        emitterName: emitterKeys[e],
                        position: positionAt(p, tick, this.sync.stepS),
                    });
                }
            }
        }
        return out;
    }

    // BirthsSync's keeper.
    forgetAll() {
        for (const v of this.vessels) v.particles = [[], [], []];
    }

    advanceTo(tick) {
        for (const v of this.vessels) {
            v.particles = v.particles.map((list) => list.filter((p) => p.deathTick > tick));
        }
    }

    takeVessel(births) {
        let v;
        if (this.index.has(births.key)) {
            v = this.vessels[this.index.get(births.key)];
        } else {
            // Births for a vessel the FleetState did not list (no server sends them): kept
            // until the next FleetState, as client::LiveSet keeps them.
            v = newVessel(births.key);
            this.index.set(births.key, this.vessels.length);
            this.vessels.push(v);
        }
        if (births.liveSet) v.particles = [[], [], []];
        let at = 0;
        for (const r of births.runs) {
            const list = v.particles[r.emitter];
            for (let k = 0; k < r.count; ++k) list.push(births.batch.particle(at + k));
            at += r.count;
        }
    }
}

function newVessel(key) {
    return { key, particles: [[], [], []] };
}
