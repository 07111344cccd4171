// What a picture shows: vessels and particles in the world frame (ENU metres). Filled from the
// model by wake-snapshot and from the particle stream by wake-tap, so both draw alike.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wake::raster {

enum class ParticleKind : std::uint8_t { ship_wave = 0, bow = 1, stern = 2 };

struct SceneVessel {
    std::string key;
    double east_m = 0.0;
    double north_m = 0.0;
    double heading_rad = 0.0;  ///< true, clockwise from north
    double length_m = 0.0;
    double beam_m = 0.0;
    /// False: the heading is unknown, so the hull is drawn as a circle, without heading line.
    bool has_heading = true;
};

struct SceneParticle {
    float east_m = 0.0F;
    float north_m = 0.0F;
    float up_m = 0.0F;
    ParticleKind kind = ParticleKind::ship_wave;
};

struct Scene {
    std::vector<SceneVessel> vessels;
    std::vector<SceneParticle> particles;
};

/// A world rectangle to draw; min < max on both axes.
struct ViewBox {
    double min_east_m = 0.0, min_north_m = 0.0, max_east_m = 0.0, max_north_m = 0.0;
};

}  // namespace wake::raster
