// The births subscription's one state machine; see births_sync.hpp.
#include "stream/client/births_sync.hpp"

#include "wake/v1/stream.pb.h"

namespace wake::client {

BirthsSync::Outcome BirthsSync::take(const v1::BirthsFrame& births, BirthsKeeper& keeper) {
    // Each tick's births build on the tick before; the server never sends births without
    // their predecessor, but drops a slow client's whole queue and then sends a live-set
    // snapshot (proto/README.md, "Live-set snapshots"). Anything else is a gap in what this
    // client received: refused until that snapshot.
    const bool snapshot = births.live_set();
    if (!snapshot && !(in_step_ && births.tick() == tick_ + 1)) {
        in_step_ = false;
        ++stats_.out_of_step;
        return Outcome::out_of_step;
    }
    if (snapshot) keeper.forget_all();
    keeper.advance_to(births.tick());
    tick_ = births.tick();
    time_s_ = births.time_s();
    step_s_ = births.step_s();
    for (const auto& vb : births.vessels()) {
        scratch_.clear();
        runs_.clear();
        const BirthsError e = decode_births(vb, births.tick(), births.step_s(), scratch_, runs_);
        if (e != BirthsError::none) {
            last_error_ = e;
            in_step_ = false;
            ++stats_.bad_messages;
            return Outcome::bad_message;
        }
        // A vessel's live set (proto/wake/v1/stream.proto, VesselBirths.live_set) replaces
        // what it had: the server sends one where its particles changed otherwise than by
        // births and deaths.
        const bool whole = vb.live_set() || snapshot;
        if (whole) {
            stats_.live_set_particles += scratch_.size();
            ++(snapshot ? stats_.snapshot_vessels : stats_.vessel_sets);
        } else {
            stats_.births += scratch_.size();
        }
        keeper.take_vessel({vb.key(), whole, snapshot, scratch_, runs_});
    }
    if (snapshot) {
        ++stats_.resyncs;
        in_step_ = true;
        return Outcome::resynced;
    }
    return Outcome::applied;
}

}  // namespace wake::client
