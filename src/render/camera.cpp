// Camera modes and their matrices; see camera.hpp.
#include "render/camera.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace wake::render {

namespace {

constexpr double deg = 3.14159265358979323846 / 180.0;
constexpr float fov_y_rad = static_cast<float>(45.0 * deg);

const ViewVessel* followed(const CameraState& s, const std::vector<ViewVessel>& vessels) {
    for (const ViewVessel& v : vessels) {
        if (v.has_position && (s.follow_key.empty() || v.key == s.follow_key)) return &v;
    }
    return nullptr;
}

/// The centre of the vessels with a position and half the extent that shows them all.
std::pair<glm::dvec2, double> fleet_extent(const std::vector<ViewVessel>& vessels) {
    glm::dvec2 lo{1e300};
    glm::dvec2 hi{-1e300};
    for (const ViewVessel& v : vessels) {
        if (!v.has_position) continue;
        lo = glm::min(lo, glm::dvec2{v.east_m, v.north_m});
        hi = glm::max(hi, glm::dvec2{v.east_m, v.north_m});
    }
    if (lo.x > hi.x) return {glm::dvec2{0.0}, 300.0};
    const glm::dvec2 centre = (lo + hi) * 0.5;
    // Room for the wakes astern: a few hundred metres beyond the outermost vessels.
    return {centre, std::max(hi.x - lo.x, hi.y - lo.y) * 0.5 + 300.0};
}

}  // namespace

glm::dvec2 forward_of(double heading_deg) {
    return {std::sin(heading_deg * deg), std::cos(heading_deg * deg)};
}

std::optional<CameraState> parse_camera(const std::string& text) {
    CameraState s;
    if (text == "top") return s;
    if (text == "orbit") {
        s.mode = CameraMode::orbit;
        return s;
    }
    if (text == "follow" || text.starts_with("follow:")) {
        s.mode = CameraMode::follow;
        if (text.size() > 7) s.follow_key = text.substr(7);
        return s;
    }
    return std::nullopt;
}

CameraView camera_view(const CameraState& s, const std::vector<ViewVessel>& vessels, int width,
                       int height) {
    CameraView view;
    const float aspect =
        static_cast<float>(std::max(width, 1)) / static_cast<float>(std::max(height, 1));
    const auto [centre, half] = fleet_extent(vessels);
    glm::dvec3 eye{0.0};
    glm::dvec3 look{0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    glm::mat4 proj{1.0F};
    const ViewVessel* f = s.mode == CameraMode::follow ? followed(s, vessels) : nullptr;
    view.followed = f;
    if (s.mode == CameraMode::top) {
        const glm::dvec2 target = s.target.value_or(centre);
        const double h = s.top_half_height_m > 0.0 ? s.top_half_height_m : half;
        eye = {target.x, target.y, 2000.0};
        look = {target.x, target.y, 0.0};
        up = {0.0, 1.0, 0.0};  // north up
        const auto hf = static_cast<float>(h);
        proj = glm::ortho(-hf * aspect, hf * aspect, -hf, hf, 1.0F, 4000.0F);
        view.ortho_px_per_m = static_cast<float>(height) / (2.0F * hf);
    } else {
        glm::dvec3 target{s.target.value_or(centre), 0.0};
        double yaw = s.yaw_deg;
        double pitch = s.pitch_deg;
        double distance = s.distance_m;
        if (f != nullptr) {
            const glm::dvec2 fwd = forward_of(f->has_heading ? f->heading_deg : 0.0);
            const glm::dvec2 starboard{fwd.y, -fwd.x};
            const double length = std::max(f->length_m, 10.0);
            const double beam = std::max(f->beam_m, 3.0);
            const glm::dvec3 at{f->east_m, f->north_m, 0.0};
            if (s.follow_view == FollowView::chase) {
                eye = at - glm::dvec3{fwd, 0.0} * (1.5 * length + 40.0) +
                      glm::dvec3{0.0, 0.0, 0.4 * length + 15.0};
                look = at + glm::dvec3{fwd, 0.0} * (0.5 * length);
            } else {
                // On the starboard bridge wing, a little forward of amidships, looking aft
                // along the side at the wake.
                eye = at + glm::dvec3{fwd, 0.0} * (0.1 * length) +
                      glm::dvec3{starboard, 0.0} * (0.6 * beam) +
                      glm::dvec3{0.0, 0.0, std::max(0.08 * length, 6.0)};
                look = at - glm::dvec3{fwd, 0.0} * (1.5 * length) +
                       glm::dvec3{starboard, 0.0} * (0.8 * beam);
            }
        } else {
            if (s.mode == CameraMode::orbit && s.distance_m <= 0.0) distance = half * 2.0;
            const double cp = std::cos(pitch * deg);
            eye = target + distance * glm::dvec3{cp * std::sin(yaw * deg), cp * std::cos(yaw * deg),
                                                 std::sin(pitch * deg)};
            look = target;
        }
        proj = glm::perspective(fov_y_rad, aspect, 1.0F, 30000.0F);
        view.px_per_m_at_1m = static_cast<float>(height) / (2.0F * std::tan(fov_y_rad / 2.0F));
    }
    view.shift = glm::dvec3{look.x, look.y, 0.0};
    const glm::vec3 eye_f{eye - view.shift};
    const glm::vec3 look_f{look - view.shift};
    const glm::mat4 v = glm::lookAt(eye_f, look_f, glm::vec3{up});
    view.eye = eye_f;
    view.view_proj = proj * v;
    view.inverse_view_proj = glm::inverse(view.view_proj);
    return view;
}

std::optional<glm::vec2> project(const CameraView& view, glm::dvec3 p, int width, int height) {
    const glm::vec4 clip = view.view_proj * glm::vec4{glm::vec3{p - view.shift}, 1.0F};
    if (clip.w <= 0.0F) return std::nullopt;
    const glm::vec3 ndc = glm::vec3{clip} / clip.w;
    return glm::vec2{(ndc.x + 1.0F) * 0.5F * static_cast<float>(width),
                     (1.0F - ndc.y) * 0.5F * static_cast<float>(height)};
}

}  // namespace wake::render
