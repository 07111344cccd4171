// Births → live set: what a births-mode client keeps per vessel, and the frame it evaluates
// from it.
//
// The server sends a particle once, at its birth (proto/wake/v1/stream.proto, BirthsFrame);
// the client holds every live particle per vessel and emitter in birth order, adds each tick's
// births, retires particles at their death tick, drops vessels the FleetState no longer lists
// and starts afresh from a live-set snapshot. Births that do not build on the tick before
// (ticks were lost) are never applied: the set waits, out of step, for the next snapshot, which
// the server sends after it drops ticks. The frame evaluated from the set has the layout of the
// server's ParticleFrame (vessels in FleetState order, emitters in order, birth order, a run
// per birth tick), so a reconstructed frame and a full frame of the same tick compare particle
// by particle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "stream/client/births.hpp"

namespace wake::v1 {
class BirthsFrame;
class FleetState;
class ParticleFrame;
}  // namespace wake::v1

namespace wake::client {

class LiveSet {
public:
    struct Vessel {
        std::string key;
        /// Live particles per emitter, oldest first.
        std::array<std::vector<Particle>, emitter_count> particles;
        [[nodiscard]] std::size_t live() const noexcept;
    };

    /// What take(BirthsFrame) did.
    enum class Outcome : std::uint8_t {
        applied,      ///< births of the tick after the last: the set is at the frame's tick
        resynced,     ///< a live-set snapshot: the set starts again from it
        out_of_step,  ///< births without the tick before them: ignored, waiting for a snapshot
        bad_message,  ///< a vessel did not decode: the set is out of step until a snapshot
    };

    struct Stats {
        std::uint64_t births = 0;       ///< particles added by births
        std::uint64_t resyncs = 0;      ///< live-set snapshots taken
        std::uint64_t vessel_sets = 0;  ///< single vessels' live sets taken
        std::uint64_t out_of_step = 0;  ///< births frames ignored for a missing predecessor
        std::uint64_t bad_messages = 0;
        std::uint64_t vessels_dropped = 0;  ///< gone from the FleetState
    };

    /// A FleetState (sent before the BirthsFrame of its tick): vessels it does not list are
    /// dropped, and the vessels are kept in its order.
    void take(const v1::FleetState& fleet);
    /// One BirthsFrame. The first error of a bad vessel is in last_error().
    Outcome take(const v1::BirthsFrame& births);

    /// Every tick since a live-set snapshot has been applied: the set is the server's.
    [[nodiscard]] bool in_step() const noexcept { return in_step_; }
    /// The tick the set is at, and its time and step as the server sent them.
    [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
    [[nodiscard]] double time_s() const noexcept { return time_s_; }
    [[nodiscard]] double step_s() const noexcept { return step_s_; }
    [[nodiscard]] const std::vector<Vessel>& vessels() const noexcept { return vessels_; }
    [[nodiscard]] const Vessel* find(std::string_view key) const noexcept;
    [[nodiscard]] std::size_t live() const noexcept;
    [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
    [[nodiscard]] BirthsError last_error() const noexcept { return last_error_; }

    /// Every particle of `v` at `tick` (≥ the set's tick, before any of their deaths for the
    /// positions to be alive ones) as 3 floats each, emitters in order, oldest first; replaces
    /// `xyz`'s content.
    void positions(const Vessel& v, std::uint64_t tick, std::vector<float>& xyz) const;
    /// The set at its tick as the server's full frame of that tick lays it out, positions in
    /// FLOAT32; replaces `out`'s content.
    void frame(v1::ParticleFrame& out) const;

private:
    Vessel& vessel(std::string_view key);
    void retire(std::uint64_t tick);

    std::vector<Vessel> vessels_;
    // Key → index in vessels_, so that a fleet of a thousand costs a look-up a vessel, not a
    // walk of the list.
    std::unordered_map<std::string, std::size_t> index_;
    std::uint64_t tick_ = 0;
    double time_s_ = 0.0;
    double step_s_ = 0.0;
    bool in_step_ = false;
    Stats stats_;
    BirthsError last_error_ = BirthsError::none;
    std::vector<Particle> scratch_;
    std::vector<BirthRun> runs_;
};

}  // namespace wake::client
