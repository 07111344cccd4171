// Pairs each tick's particles with the FleetState sent before them, in either mode: a
// ParticleFrame as it came (frames mode), or the frame evaluated from the births received so
// far (births mode, through a LiveSet).
//
// The server sends FleetState then ParticleFrame or BirthsFrame for every tick it lets
// through; a frame is the pair. Pairing by "latest FleetState" rather than by tick also copes
// with a server that sends FleetState alone (a subscription without particles) between frames.
// Births that do not build on what the set holds (ticks were lost) make no frame until the
// live-set snapshot that follows them.
#pragma once

#include <cstdint>

#include "stream/client/live_set.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::client {

class FramePairer {
public:
    /// Takes one message; true when it completed a frame (a ParticleFrame, or births that
    /// leave the live set in step), which now pairs with the latest FleetState.
    bool take(const v1::ServerMessage& msg);

    [[nodiscard]] const v1::FleetState& fleet() const noexcept { return fleet_; }
    /// The frame's particles: as received, or evaluated from the live set (FLOAT32).
    [[nodiscard]] const v1::ParticleFrame& particles() const noexcept { return particles_; }
    [[nodiscard]] bool has_fleet() const noexcept { return has_fleet_; }
    [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }
    /// Births mode: the reconstruction, and what the last BirthsFrame did to it.
    [[nodiscard]] const LiveSet& live_set() const noexcept { return live_set_; }
    [[nodiscard]] LiveSet::Outcome last_births() const noexcept { return last_births_; }

private:
    v1::FleetState fleet_;
    v1::ParticleFrame particles_;
    LiveSet live_set_;
    LiveSet::Outcome last_births_ = LiveSet::Outcome::out_of_step;
    bool has_fleet_ = false;
    std::uint64_t frames_ = 0;
};

}  // namespace wake::client
