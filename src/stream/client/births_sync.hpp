// Following a births subscription: which BirthsFrames build on what a client keeps, what goes
// into the keeper in what order, and what was refused and why. One rule for every births
// client: the CPU live set (LiveSet, wake-tap's and the tests') and the viewer's GPU records
// (render::BirthsFeed) both keep what this hands them and decide nothing of it themselves.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "stream/client/births.hpp"

namespace wake::v1 {
class BirthsFrame;
}  // namespace wake::v1

namespace wake::client {

/// Where BirthsSync puts an accepted BirthsFrame, in this order: forget_all() (a live-set
/// snapshot only), advance_to() the frame's tick, then take_vessel() for each of its vessels
/// in the frame's order. Nothing is called for a refused frame.
class BirthsKeeper {
public:
    /// One vessel's particles in a frame, in run order (emitters in order, oldest first).
    struct VesselBirths {
        const std::string& key;
        /// They are the vessel's whole live set: whatever it kept before goes. Every vessel of
        /// a snapshot's is, and forget_all() came first.
        bool live_set = false;
        bool in_snapshot = false;
        std::span<const Particle> particles;
        std::span<const BirthRun> runs;
    };

    virtual ~BirthsKeeper() = default;
    /// A live-set snapshot: every particle kept so far is gone.
    virtual void forget_all() = 0;
    /// The frame's tick, before its particles: whatever died by then may go.
    virtual void advance_to(std::uint64_t tick) = 0;
    virtual void take_vessel(const VesselBirths& births) = 0;
};

class BirthsSync {
public:
    /// What take() did with a frame.
    enum class Outcome : std::uint8_t {
        applied,      ///< births of the tick after the last: the keeper is at the frame's tick
        resynced,     ///< a live-set snapshot: the keeper starts again from it
        out_of_step,  ///< births without the tick before them: refused, waiting for a snapshot
        bad_message,  ///< a vessel did not decode: out of step until a snapshot (the vessels
                      ///< before it in the frame were handed over)
    };

    struct Stats {
        std::uint64_t births = 0;              ///< particles born, outside any live set
        std::uint64_t live_set_particles = 0;  ///< particles of live sets, snapshots' included
        std::uint64_t resyncs = 0;             ///< live-set snapshots taken
        std::uint64_t vessel_sets = 0;         ///< single vessels' live sets outside snapshots
        std::uint64_t snapshot_vessels = 0;    ///< vessels of the snapshots taken
        std::uint64_t out_of_step = 0;         ///< frames refused for a missing predecessor
        std::uint64_t bad_messages = 0;
    };

    /// Applies `births` to `keeper` if it builds on what the keeper holds: a live-set
    /// snapshot always, births only in step and of the tick after the last frame taken
    /// (otherwise they would build on particles the keeper lacks). The first error of a bad
    /// vessel is in last_error().
    Outcome take(const v1::BirthsFrame& births, BirthsKeeper& keeper);
    /// A new connection: nothing applies until its first snapshot. The counts stay.
    void restart() noexcept { in_step_ = false; }

    /// Every tick since a live-set snapshot has been applied: the keeper holds the server's set.
    [[nodiscard]] bool in_step() const noexcept { return in_step_; }
    /// The tick of the last frame taken, and its time and step as the server sent them.
    [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
    [[nodiscard]] double time_s() const noexcept { return time_s_; }
    [[nodiscard]] double step_s() const noexcept { return step_s_; }
    [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
    [[nodiscard]] BirthsError last_error() const noexcept { return last_error_; }

private:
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
