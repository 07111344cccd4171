// wake-tap's work apart from its command line: pairing each ParticleFrame with the FleetState
// sent before it, and describing a pair as one JSON line or as a top-view scene.
//
// The server sends FleetState then ParticleFrame for every tick it lets through; a frame is
// the pair. Pairing by "latest FleetState" rather than by tick also copes with a server that
// sends FleetState alone (a subscription without particles) between frames.
#pragma once

#include <cstdint>
#include <string>

#include "raster/scene.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::tap {

class FramePairer {
public:
    /// Takes one message; true when it was a ParticleFrame, which now forms a frame with the
    /// latest FleetState.
    bool take(const v1::ServerMessage& msg);

    [[nodiscard]] const v1::FleetState& fleet() const noexcept { return fleet_; }
    [[nodiscard]] const v1::ParticleFrame& particles() const noexcept { return particles_; }
    [[nodiscard]] bool has_fleet() const noexcept { return has_fleet_; }
    [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }

private:
    v1::FleetState fleet_;
    v1::ParticleFrame particles_;
    bool has_fleet_ = false;
    std::uint64_t frames_ = 0;
};

/// One JSON object, no newline: tick, time_s and per vessel of `fleet` its key, mmsi, name,
/// has_position, lat, lon, heading_deg, speed_kn (null while unknown), length_m, beam_m, stale,
/// emitting and particle counts per emitter;
/// with `positions`, also the positions per emitter as [[east, north, up], …] in ENU metres
/// rounded to the millimetre. A vessel whose positions do not decode gets "particles_error".
[[nodiscard]] std::string json_line(const v1::FleetState& fleet, const v1::ParticleFrame& particles,
                                    bool positions);

/// The frame as a scene for wake::raster: vessels of `fleet` that have a position, particles
/// decoded from `particles` with their emitter as kind.
[[nodiscard]] raster::Scene scene_of(const v1::FleetState& fleet,
                                     const v1::ParticleFrame& particles);

}  // namespace wake::tap
