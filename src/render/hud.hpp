// What the viewer writes over the picture, with Dear ImGui: each vessel's label (name or MMSI,
// speed and heading), the vessel list, particles per emitter, frame and stream figures, the
// connection's state and the keys.
//
// Called between ImGui::NewFrame() and ImGui::Render() (the caller owns ImGui's platform and
// renderer backends: a window's or an offscreen picture's).
#pragma once

#include <cstdint>
#include <string>

#include "render/births_feed.hpp"
#include "render/camera.hpp"
#include "render/particle_buffer.hpp"

namespace wake::render {

/// The keys, one per line, as --help and the HUD list them.
extern const char* const key_help;

struct HudFigures {
    std::string source;      ///< the stream's URI, or "in-process"
    std::string connection;  ///< "connecting…", "connected", …
    bool connected = false;
    double fps = 0.0;
    double frame_ms = 0.0;
    double bytes_per_s = 0.0;
    double latency_ms = 0.0;    ///< from the newest tick's arrival to its drawing
    std::uint64_t frames = 0;   ///< births frames taken
    std::uint64_t dropped = 0;  ///< births frames dropped (out of step, overflow)
};

struct HudOptions {
    bool panels = true;  ///< the vessel list and figures (labels are always drawn)
    bool keys = false;   ///< the key list
};

/// "top", "orbit", "follow, chase: NAME", "follow, bridge wing: NAME", as the HUD says it; the
/// orbit's yaw, pitch and distance, and the top view's scale once zoomed, after a comma.
[[nodiscard]] std::string camera_description(const CameraState& camera, const CameraView& view);

void draw_hud(const BirthsFeed& feed, const ParticleBuffer& particles, const CameraState& camera,
              const CameraView& view, int width, int height, const HudFigures& figures,
              const HudOptions& options);

}  // namespace wake::render
