// Where the viewer looks from: a top view (the paper's Fig. 7), an orbit about a point, and a
// camera that follows a vessel from astern (chase) or from its starboard bridge wing.
//
// The world is the stream's ENU frame in metres, z up. Matrices are made relative to a shift
// near the camera's target, so that positions kilometres from the origin keep their precision
// in float32 on the GPU; every position the renderer hands the GPU has the shift taken off.
#pragma once

#include <glm/glm.hpp>

#include <optional>
#include <string>

#include "render/births_feed.hpp"

namespace wake::render {

enum class CameraMode : std::uint8_t { top, orbit, follow };
enum class FollowView : std::uint8_t { chase, wing };

struct CameraState {
    CameraMode mode = CameraMode::top;
    FollowView follow_view = FollowView::chase;
    std::string follow_key;  ///< follow: the vessel's key (else the first with a position)
    double yaw_deg = 200.0;  ///< orbit: azimuth of the eye from the target, clockwise from north
    double pitch_deg = 30.0;
    double distance_m = 600.0;
    double top_half_height_m = 0.0;  ///< top: half the view's height; 0: fit the fleet
    /// Orbit and top: a point to look at instead of the fleet's centre.
    std::optional<glm::dvec2> target;
};

/// "top", "orbit", "follow" or "follow:KEY" (the --camera option), or nullopt.
[[nodiscard]] std::optional<CameraState> parse_camera(const std::string& text);

struct CameraView {
    glm::mat4 view_proj{1.0F};
    glm::mat4 inverse_view_proj{1.0F};
    glm::vec3 eye{0.0F};          ///< shifted
    glm::dvec3 shift{0.0};        ///< subtracted from every world position
    float px_per_m_at_1m = 0.0F;  ///< perspective: a metre's pixels one metre away
    float ortho_px_per_m = 0.0F;  ///< orthographic: pixels per metre (0 for perspective)
    const ViewVessel* followed = nullptr;
};

/// The view of `state` over `vessels` for a `width` × `height` picture.
[[nodiscard]] CameraView camera_view(const CameraState& state,
                                     const std::vector<ViewVessel>& vessels, int width, int height);

/// Where world position `p` lands in the picture, pixels from its top left; nullopt behind the
/// camera.
[[nodiscard]] std::optional<glm::vec2> project(const CameraView& view, glm::dvec3 p, int width,
                                               int height);

/// A vessel's bow direction in the ENU frame from its true heading.
[[nodiscard]] glm::dvec2 forward_of(double heading_deg);

}  // namespace wake::render
