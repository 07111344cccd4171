// Following a births subscription: which BirthsFrames build on what the page keeps, what goes
// into the keeper in what order, and what was refused and why.
//
// The rule of the C++ client library's client::BirthsSync (src/stream/client/births_sync.cpp),
// for both of the page's keepers: the GPU feed (feed.js) and the CPU live set the tests
// evaluate (live_set.js). A keeper has forgetAll() (a live-set snapshot only), advanceTo(tick)
// the frame's tick, then takeVessel(births) for each vessel in the frame's order, where births
// is {key, liveSet, inSnapshot, batch, runs}; nothing is called for a refused frame.

import { decodeBirths } from './births.js';
import { numberOf64 } from './varint.js';

/// What take() did with a frame.
export const Outcome = Object.freeze({
    applied: 'applied', // births of the tick after the last: the keeper is at the frame's tick
    resynced: 'resynced', // a live-set snapshot: the keeper starts again from it
    outOfStep: 'out_of_step', // births without the tick before them: refused until a snapshot
    badMessage: 'bad_message', // a vessel did not decode: out of step until a snapshot (the
    // vessels before it in the frame were handed over)
});

export class BirthsSync {
    constructor() {
        this.tick = 0;
        this.timeS = 0;
        this.stepS = 0;
        this.inStep = false;
        /// The first error of the last bad vessel: {key, error}, or null.
        this.lastError = null;
        this.stats = {
            births: 0, // particles born, outside any live set
            liveSetParticles: 0, // particles of live sets, snapshots' included
            resyncs: 0, // live-set snapshots taken
            vesselSets: 0, // single vessels' live sets outside snapshots
            snapshotVessels: 0, // vessels of the snapshots taken
            outOfStep: 0, // frames refused for a missing predecessor
            badMessages: 0,
        };
    }

    /// A new connection: nothing applies until its first snapshot. The counts stay.
    restart() {
        this.inStep = false;
    }

    /**
     * Applies `births` (a BirthsFrame as protobufjs decodes it) to `keeper` if it builds on
     * what the keeper holds: a live-set snapshot always, births only in step and of the tick
     * after the last frame taken (otherwise they would build on particles the keeper lacks).
     */
    take(births, keeper) {
        // Each tick's births build on the tick before; the server never sends births without
        // their predecessor, but drops a slow client's queue and then sends a live-set
        // snapshot. Anything else is a gap in what this page received.
        const tick = numberOf64(births.tick);
        const snapshot = births.liveSet === true;
        if (!snapshot && !(this.inStep && tick === this.tick + 1)) {
            this.inStep = false;
            ++this.stats.outOfStep;
            return Outcome.outOfStep;
        }
        if (snapshot) keeper.forgetAll();
        keeper.advanceTo(tick);
        this.tick = tick;
        this.timeS = births.timeS ?? 0;
        this.stepS = births.stepS ?? 0;
        for (const vb of births.vessels ?? []) {
            const decoded = decodeBirths(vb, tick, this.stepS);
            if (decoded.error !== null) {
                this.lastError = { key: vb.key ?? '', error: decoded.error };
                this.inStep = false;
                ++this.stats.badMessages;
                return Outcome.badMessage;
            }
            // A vessel's live set replaces what it had: the server sends one where its
            // particles changed otherwise than by births and deaths.
            const whole = vb.liveSet === true || snapshot;
            if (whole) {
                this.stats.liveSetParticles += decoded.batch.count;
                if (snapshot) ++this.stats.snapshotVessels;
                else ++this.stats.vesselSets;
            } else {
                this.stats.births += decoded.batch.count;
            }
            keeper.takeVessel({
                key: vb.key ?? '',
                liveSet: whole,
                inSnapshot: snapshot,
                batch: decoded.batch,
                runs: decoded.runs,
            });
        }
        if (snapshot) {
            ++this.stats.resyncs;
            this.inStep = true;
            return Outcome.resynced;
        }
        return Outcome.applied;
    }
}
