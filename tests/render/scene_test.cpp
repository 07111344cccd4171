// The model's own wakes drawn by the renderer (label render, under tests/render/xvfb.sh): a
// deterministic scene (fixed seed, fixed camera) whose live particles go to the GPU as a
// viewer's births would, then checks of the picture that need no golden (the ship-wave V opens
// at the Kelvin half-angle, 19.47° ± 2°; a turning ship's wake curves; a straight one's does
// not) and a comparison with a checked-in golden image under max and mean tolerances.
// WAKE_REGOLD=1 rewrites the golden instead (the regold-render target).
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <vector>

#include "gl_context.hpp"
#include "golden.hpp"
#include "model/fleet.hpp"
#include "model/vessel_class.hpp"
#include "render/camera.hpp"
#include "render/particle_buffer.hpp"
#include "render/renderer.hpp"

namespace wake::render {
namespace {

constexpr int width = 640;
constexpr int height = 480;

struct Scene {
    std::vector<ViewVessel> vessels;
    std::vector<GpuParticle> particles;
    std::uint32_t tick = 0;
    float step_s = 0.0F;
};

/// A 150 m ship from the origin heading east at 12 kn (Froude number 0.16: the Kelvin angle
/// holds), turning at `turn_deg_s`, after `seconds`; seed 7.
Scene run(double turn_deg_s, double seconds) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 7};
    model::VesselObservation o;
    o.time_s = 0.0;
    o.east_m = 0.0;
    o.north_m = 0.0;
    o.heading_rad = 90.0 * model::deg_to_rad;
    o.speed_mps = 12.0 * model::knot_mps;
    o.rate_of_turn_radps = turn_deg_s * model::deg_to_rad;
    o.length_m = 150.0;
    o.beam_m = 24.0;
    fleet.vessel("ship", "default").vessel().observe(o);
    while (fleet.time_s() < seconds) {
        model::VesselObservation alive;
        alive.time_s = fleet.time_s();
        fleet.observe("ship", alive);
        fleet.tick();
    }
    Scene s;
    s.tick = fleet.tick_count();
    s.step_s = static_cast<float>(fleet.clock().dt_s());
    const model::WakeVessel& wv = *fleet.vessels().front();
    const model::Pose& pose = wv.vessel().pose();
    ViewVessel v;
    v.key = "ship";
    v.has_position = v.has_heading = v.has_speed = v.emitting = true;
    v.east_m = pose.east_m;
    v.north_m = pose.north_m;
    // Both the model's and the stream's headings run clockwise from north.
    v.heading_deg = std::fmod(pose.heading_rad * 180.0 / std::numbers::pi + 360.0, 360.0);
    v.length_m = wv.vessel().hull().length_m;
    v.beam_m = wv.vessel().hull().beam_m;
    s.vessels.push_back(v);
    for (int e = 0; e < model::emitter_count; ++e) {
        wv.store(static_cast<model::Emitter>(e))
            .for_each_live(s.tick, [&](const model::Particle& p) {
                s.particles.push_back({p.x0, p.y0, p.z0, p.vx, p.vy, p.vz, p.az, p.birth_tick,
                                       p.death_tick, vessel_tag(0, 0),
                                       static_cast<std::uint32_t>(e)});
            });
    }
    return s;
}

/// The scene's top view, `half_m` metres from the middle to the top edge, centred on `centre`.
std::vector<std::uint8_t> top_view(const Scene& s, glm::dvec2 centre, double half_m,
                                   CameraView& view) {
    Renderer renderer;
    const OffscreenTarget target{width, height};
    ParticleBuffer buffer{1 << 22, s.particles.size() + 1};
    const std::vector<std::uint32_t> generations = {0};
    buffer.set_generations(generations);
    buffer.append(s.particles, s.tick, s.particles.size());
    CameraState camera;
    camera.top_half_height_m = half_m;
    camera.target = centre;
    view = camera_view(camera, s.vessels, width, height);
    target.bind();
    DrawOptions o;
    o.tick = s.tick;
    o.step_s = s.step_s;
    renderer.draw(s.vessels, buffer, view, width, height, o);
    return target.read_rgb();
}

/// Pixels clearly brighter than the sea: the wake's.
bool wake_pixel(const std::vector<std::uint8_t>& rgb, int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return rgb[i] + rgb[i + 1] + rgb[i + 2] > 3 * 90 && rgb[i] < rgb[i + 2] + 60 &&
           std::abs(rgb[i] - rgb[i + 1]) < 60;
}

TEST(RenderScene, TheShipWaveVOpensAtTheKelvinHalfAngle) {
    const Scene s = run(0.0, 40.0);
    const double bow_east = s.vessels[0].east_m + 75.0;
    CameraView view;
    const std::vector<std::uint8_t> rgb =
        top_view(s, {bow_east - 250.0, s.vessels[0].north_m}, 200.0, view);
    // Per column astern of the bow, the outermost wake pixels either side; their spread against
    // the distance from the bow, fitted through the bow: tan of the half-angle.
    const float px_per_m = view.ortho_px_per_m;
    const auto bow = project(view, {bow_east, s.vessels[0].north_m, 0.0}, width, height);
    ASSERT_TRUE(bow.has_value());
    double sxy = 0.0;
    double sxx = 0.0;
    int columns = 0;
    for (int x = 0; x < width; ++x) {
        const double behind_m = (bow->x - static_cast<float>(x)) / px_per_m;
        if (behind_m < 120.0 || behind_m > 420.0) continue;
        int top = -1;
        int bottom = -1;
        for (int y = 0; y < height; ++y) {
            if (!wake_pixel(rgb, x, y)) continue;
            if (top < 0) top = y;
            bottom = y;
        }
        if (top < 0) continue;
        const double half_m = 0.5 * (bottom - top) / px_per_m;
        sxy += behind_m * half_m;
        sxx += behind_m * behind_m;
        ++columns;
    }
    ASSERT_GT(columns, 200);
    const double angle_deg = std::atan(sxy / sxx) * 180.0 / std::numbers::pi;
    EXPECT_NEAR(angle_deg, 19.47, 2.0);
}

/// The wake pixels' mean offset across the ship's heading line, metres, in a band astern.
double wake_offset_m(const Scene& s, double from_m, double to_m) {
    const ViewVessel& v = s.vessels[0];
    const glm::dvec2 fwd = forward_of(v.heading_deg);
    const glm::dvec2 centre = glm::dvec2{v.east_m, v.north_m} - fwd * 200.0;
    CameraView view;
    const std::vector<std::uint8_t> rgb = top_view(s, centre, 240.0, view);
    const glm::mat4 inv = view.inverse_view_proj;
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!wake_pixel(rgb, x, y)) continue;
            // The pixel back in the world (top view: z = 0).
            const glm::vec4 ndc{(static_cast<float>(x) + 0.5F) / width * 2.0F - 1.0F,
                                1.0F - (static_cast<float>(y) + 0.5F) / height * 2.0F, 0.0F, 1.0F};
            const glm::vec4 w = inv * ndc;
            const glm::dvec2 p = glm::dvec2{w.x / w.w, w.y / w.w} + glm::dvec2{view.shift};
            const glm::dvec2 d = p - glm::dvec2{v.east_m, v.north_m};
            const double behind = -glm::dot(d, fwd);
            if (behind < from_m || behind > to_m) continue;
            sum += d.x * fwd.y - d.y * fwd.x;  // across the heading, to starboard positive
            ++n;
        }
    }
    return n > 0 ? sum / n : std::nan("");
}

TEST(RenderScene, ATurningShipsWakeCurvesAStraightOnesDoesNot) {
    const double straight = wake_offset_m(run(0.0, 30.0), 150.0, 350.0);
    const double turning = wake_offset_m(run(-0.6, 30.0), 150.0, 350.0);  // to port
    ASSERT_FALSE(std::isnan(straight));
    ASSERT_FALSE(std::isnan(turning));
    EXPECT_LT(std::abs(straight), 6.0) << "a straight run's wake on its track";
    // Turning to port, the track astern curves to port of the heading line, inside the turn.
    EXPECT_LT(turning, -25.0);
    std::printf(
        "wake offset across the heading 150-350 m astern: straight %.1f m, turning "
        "%.1f m\n",
        straight, turning);
}

TEST(RenderScene, TheStraightRunMatchesItsGoldenImage) {
    const Scene s = run(0.0, 40.0);
    CameraView view;
    const std::vector<std::uint8_t> rgb =
        top_view(s, {s.vessels[0].east_m - 180.0, s.vessels[0].north_m}, 200.0, view);
    EXPECT_TRUE(testing::matches_golden(rgb, width, height, "straight-top.png"));
}

}  // namespace
}  // namespace wake::render
