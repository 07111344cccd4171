// Births → live set: what a births-mode client keeps per vessel, and the frame it evaluates
// from it.
//
// The server sends a particle once, at its birth (proto/wake/v1/stream.proto, BirthsFrame);
// the set holds every live particle per vessel and emitter in birth order, as BirthsSync hands
// them over (which frames apply, and when it starts afresh, are BirthsSync's), retires them at
// their death tick and drops vessels the FleetState no longer lists. The frame evaluated from
// it has the layout of the server's ParticleFrame (vessels in FleetState order, emitters in
// order, birth order, a run per birth tick), so a reconstructed frame and a full frame of the
// same tick compare particle by particle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "stream/client/births.hpp"
#include "stream/client/births_sync.hpp"

namespace wake::v1 {
class BirthsFrame;
class FleetState;
class ParticleFrame;
}  // namespace wake::v1

namespace wake::client {

class LiveSet : private BirthsKeeper {
public:
    struct Vessel {
        std::string key;
        /// Live particles per emitter, oldest first.
        std::array<std::vector<Particle>, emitter_count> particles;
        [[nodiscard]] std::size_t live() const noexcept;
    };

    /// What take(BirthsFrame) did.
    using Outcome = BirthsSync::Outcome;

    struct Stats {
        std::uint64_t births = 0;       ///< particles added by births
        std::uint64_t resyncs = 0;      ///< live-set snapshots taken
        std::uint64_t vessel_sets = 0;  ///< vessels' live sets taken, snapshots' included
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
    [[nodiscard]] bool in_step() const noexcept { return sync_.in_step(); }
    /// The tick the set is at, and its time and step as the server sent them.
    [[nodiscard]] std::uint64_t tick() const noexcept { return sync_.tick(); }
    [[nodiscard]] double time_s() const noexcept { return sync_.time_s(); }
    [[nodiscard]] double step_s() const noexcept { return sync_.step_s(); }
    [[nodiscard]] const std::vector<Vessel>& vessels() const noexcept { return vessels_; }
    [[nodiscard]] const Vessel* find(std::string_view key) const noexcept;
    [[nodiscard]] std::size_t live() const noexcept;
    [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
    [[nodiscard]] BirthsError last_error() const noexcept { return sync_.last_error(); }

    /// Every particle of `v` at `tick` (≥ the set's tick, before any of their deaths for the
    /// positions to be alive ones) as 3 floats each, emitters in order, oldest first; replaces
    /// `xyz`'s content.
    void positions(const Vessel& v, std::uint64_t tick, std::vector<float>& xyz) const;
    /// The set at its tick as the server's full frame of that tick lays it out, positions in
    /// FLOAT32; replaces `out`'s content.
    void frame(v1::ParticleFrame& out) const;

private:
    void forget_all() override;
    /// Retires the particles dead at `tick`.
    void advance_to(std::uint64_t tick) override;
    void take_vessel(const VesselBirths& births) override;
    Vessel& vessel(std::string_view key);

    BirthsSync sync_;
    std::vector<Vessel> vessels_;
    // Key → index in vessels_, so that a fleet of a thousand costs a look-up a vessel, not a
    // walk of the list.
    std::unordered_map<std::string, std::size_t> index_;
    Stats stats_;
};

}  // namespace wake::client
