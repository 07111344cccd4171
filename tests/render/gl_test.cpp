// The renderer on a real GL 3.3 core context (Mesa's llvmpipe under tests/render/xvfb.sh): the
// particle buffer keeps what it is given, compaction keeps exactly the particles still drawn,
// in order, and the sprite shader's evaluation of each particle is the CPU evaluator's
// (client::position_at), read back with transform feedback; then pictures of a synthetic
// scene: the wake lies behind the hull, and the sea and sky are drawn.
#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "births_messages.hpp"
#include "gl_context.hpp"
#include "raster/image.hpp"
#include "render/births_feed.hpp"
#include "render/camera.hpp"
#include "render/particle_buffer.hpp"
#include "render/renderer.hpp"
#include "stream/client/births.hpp"

namespace wake::render {
namespace {

GpuParticle particle(float x, std::uint32_t birth, std::uint32_t death, std::uint32_t tag,
                     std::uint32_t emitter = 0) {
    return {x, 2.0F * x, 0.4F, 3.0F, -1.5F, 2.5F, -9.81F, birth, death, tag, emitter};
}

client::Particle cpu(const GpuParticle& p) {
    return {p.x0, p.y0, p.z0, p.vx, p.vy, p.vz, p.az, p.birth_tick, p.death_tick};
}

bool same(const GpuParticle& a, const GpuParticle& b) {
    return a.x0 == b.x0 && a.y0 == b.y0 && a.z0 == b.z0 && a.vx == b.vx && a.vy == b.vy &&
           a.vz == b.vz && a.az == b.az && a.birth_tick == b.birth_tick &&
           a.death_tick == b.death_tick && a.vessel == b.vessel && a.emitter == b.emitter;
}

TEST(RenderParticleBuffer, CompactionKeepsExactlyTheParticlesStillDrawnInOrder) {
    ParticleBuffer buffer{1 << 20, 1024};
    const auto ready = buffer.ready();
    ASSERT_TRUE(ready) << ready.error().message;
    // Two vessel slots at generations 3 and 7.
    std::vector<std::uint32_t> generations = {3, 7};
    buffer.set_generations(generations);
    std::vector<GpuParticle> all;
    std::mt19937 rng{7};
    for (int i = 0; i < 5000; ++i) {
        const auto birth = static_cast<std::uint32_t>(100 + i / 50);
        const auto life = static_cast<std::uint32_t>(1 + rng() % 300);
        const std::uint32_t slot = i % 2;
        // A tenth carry a generation before their slot's: a vessel's replaced particles.
        const std::uint32_t generation = generations[slot] - (i % 10 == 0 ? 1 : 0);
        all.push_back(particle(static_cast<float>(i), birth, birth + life,
                               vessel_tag(slot, generation), static_cast<std::uint32_t>(i % 3)));
    }
    buffer.append(all, 200, all.size());
    ASSERT_EQ(buffer.size(), all.size()) << "grown from 1,024 to hold them";
    EXPECT_GE(buffer.capacity(), all.size());
    EXPECT_EQ(buffer.stats().refused, 0U);
    const std::vector<GpuParticle> back = buffer.read_back();
    ASSERT_EQ(back.size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i) ASSERT_TRUE(same(back[i], all[i])) << i;

    constexpr std::uint32_t tick = 230;
    buffer.compact(tick);
    std::vector<GpuParticle> want;
    for (const GpuParticle& p : all) {
        const bool alive = p.birth_tick <= tick && p.death_tick > tick;
        const bool current = (p.vessel & 0xFFFFU) == generations[p.vessel >> 16U];
        if (alive && current) want.push_back(p);
    }
    ASSERT_GT(want.size(), 1000U);
    ASSERT_LT(want.size(), all.size() - 1000U);
    const std::vector<GpuParticle> kept = buffer.read_back();
    ASSERT_EQ(kept.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) ASSERT_TRUE(same(kept[i], want[i])) << i;
    EXPECT_EQ(buffer.stats().compactions, 1U);
    EXPECT_EQ(buffer.stats().last_compacted_to, want.size());
}

TEST(RenderParticleBuffer, ItCompactsWhenMostlyDeadAndRefusesPastItsBound) {
    ParticleBuffer buffer{200000, 1024};
    const std::vector<std::uint32_t> generations = {0};
    buffer.set_generations(generations);
    // 150,000 born at tick 0 dying at 10, then births at tick 20 with few alive: a compaction.
    std::vector<GpuParticle> early(150000, particle(1.0F, 0, 10, vessel_tag(0, 0)));
    buffer.append(early, 0, early.size());
    EXPECT_EQ(buffer.size(), 150000U);
    const std::vector<GpuParticle> more(10, particle(2.0F, 20, 90, vessel_tag(0, 0)));
    buffer.append(more, 20, more.size());
    EXPECT_EQ(buffer.stats().compactions, 1U);
    EXPECT_EQ(buffer.size(), 10U) << "the dead went before the births were added";
    // Past the bound: what does not fit is refused and counted.
    const std::vector<GpuParticle> flood(250000, particle(3.0F, 21, 900, vessel_tag(0, 0)));
    buffer.append(flood, 21, 250010);
    EXPECT_EQ(buffer.size(), 200000U);
    EXPECT_EQ(buffer.stats().refused, 250000U + 10U - 200000U);
}

TEST(RenderShaders, TheSpriteShadersPositionsAreTheCpuEvaluators) {
    ParticleBuffer buffer{1 << 16};
    Renderer renderer;
    const auto ready = renderer.ready();
    ASSERT_TRUE(ready) << ready.error().message;
    const std::vector<std::uint32_t> generations = {1, 4};
    buffer.set_generations(generations);
    std::vector<GpuParticle> all;
    std::mt19937 rng{11};
    std::uniform_real_distribution<float> u{-1.0F, 1.0F};
    for (int i = 0; i < 3000; ++i) {
        const auto birth = static_cast<std::uint32_t>(1000 + rng() % 200);
        GpuParticle p{2000.0F * u(rng),
                      2000.0F * u(rng),
                      1.5F * (u(rng) + 1.0F),
                      8.0F * u(rng),
                      8.0F * u(rng),
                      4.0F * (u(rng) + 1.0F),
                      -9.81F,
                      birth,
                      birth + 1 + static_cast<std::uint32_t>(rng() % 400),
                      vessel_tag(i % 2, generations[i % 2] - (i % 7 == 0 ? 1 : 0)),
                      1};
        all.push_back(p);
    }
    buffer.append(all, 1100, all.size());
    constexpr float step = 1.0F / 60.0F;
    for (const std::uint32_t tick : {1100U, 1199U, 1350U}) {
        SCOPED_TRACE(tick);
        DrawOptions o;
        o.tick = tick;
        o.step_s = step;
        const std::vector<Renderer::Probe> got = renderer.probe(buffer, o);
        ASSERT_EQ(got.size(), all.size());
        std::size_t drawn = 0;
        for (std::size_t i = 0; i < all.size(); ++i) {
            const GpuParticle& p = all[i];
            const bool want_drawn = p.birth_tick <= tick && p.death_tick > tick &&
                                    (p.vessel & 0xFFFFU) == generations[p.vessel >> 16U];
            ASSERT_EQ(got[i].drawn != 0U, want_drawn) << i;
            if (!want_drawn) continue;
            ++drawn;
            const client::Position want = client::position_at(cpu(p), tick, step);
            // The same float32 formula; the GPU may fuse a multiply-add: a few ulps at most.
            const float tol = 1e-6F * (2000.0F + 8.0F * 7.0F) * 4.0F;
            ASSERT_NEAR(got[i].x, want.x, tol) << i;
            ASSERT_NEAR(got[i].y, want.y, tol) << i;
            ASSERT_NEAR(got[i].z, want.z, 1e-4F) << i;
        }
        EXPECT_GT(drawn, 100U);
    }
}

// The benchmark's baseline (wake-bench-view) draws the sprites once evaluated, as static points:
// the same picture as the sprite pass, or the ratio would compare unequal drawing.
TEST(RenderShaders, StaticSpritesDrawTheSpritesPicture) {
    constexpr int width = 320;
    constexpr int height = 240;
    OffscreenTarget target{width, height};
    Renderer renderer;
    ASSERT_TRUE(renderer.ready());
    ParticleBuffer buffer{1 << 14};
    const std::vector<std::uint32_t> generations = {1, 0};
    buffer.set_generations(generations);
    std::vector<GpuParticle> ps;
    std::mt19937 rng{11};
    std::uniform_real_distribution<float> u{-150.0F, 150.0F};
    std::uniform_real_distribution<float> speed{-2.0F, 2.0F};
    constexpr std::uint32_t tick = 500;
    for (std::uint32_t i = 0; i < 6000; ++i) {
        const auto birth = static_cast<std::uint32_t>(tick - rng() % 400);
        const auto death = static_cast<std::uint32_t>(birth + 20 + rng() % 500);
        // Some dead, and slot 0's every seventh of its older generation: neither drawn.
        const std::uint32_t slot = i % 2;
        const std::uint32_t generation = slot == 0 && i % 7 != 0 ? 1 : 0;
        ps.push_back({u(rng), u(rng), 0.3F, speed(rng), speed(rng), 1.5F, -9.81F, birth, death,
                      vessel_tag(slot, generation), i % 3});
    }
    buffer.append(ps, tick, ps.size());
    CameraState camera;
    camera.mode = CameraMode::orbit;
    camera.distance_m = 260.0;
    camera.pitch_deg = 30.0;
    camera.target = glm::dvec2{0.0, 0.0};
    const CameraView view = camera_view(camera, {}, width, height);
    DrawOptions o;
    o.tick = tick;
    o.frac = 0.25F;
    const auto picture = [&](auto draw) {
        target.bind();
        glViewport(0, 0, width, height);
        glClearColor(0.1F, 0.2F, 0.3F, 1.0F);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        draw();
        return target.read_rgb();
    };
    const std::vector<std::uint8_t> sprites =
        picture([&] { renderer.draw_sprites(buffer, view, o); });
    Renderer::StaticSprites evaluated;
    renderer.capture_sprites(buffer, view, o, evaluated);
    EXPECT_EQ(evaluated.size(), ps.size());
    const std::vector<std::uint8_t> still =
        picture([&] { renderer.draw_static_sprites(evaluated); });
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    ASSERT_EQ(sprites.size(), still.size());
    int lit = 0;
    int max_diff = 0;
    for (std::size_t i = 0; i < sprites.size(); ++i) {
        if (i % 3 == 0 && sprites[i] > 60) ++lit;  // red: the clear colour has 26
        max_diff = std::max(max_diff, std::abs(int{sprites[i]} - int{still[i]}));
    }
    EXPECT_GT(lit, 1000);
    EXPECT_LE(max_diff, 1);
}

// A synthetic vessel heading east, its particles spread astern (west) in a V: in a top view
// the wake's pixels lie west of the hull and none east of the bow.
TEST(RenderPicture, TheWakeIsDrawnBehindTheHullAndTheSeaAroundIt) {
    constexpr int width = 320;
    constexpr int height = 240;
    OffscreenTarget target{width, height};
    Renderer renderer;
    ParticleBuffer buffer{1 << 16};
    const std::vector<std::uint32_t> generations = {0};
    buffer.set_generations(generations);
    std::vector<GpuParticle> wake;
    std::mt19937 rng{3};
    std::uniform_real_distribution<float> jitter{-4.0F, 4.0F};
    for (int i = 0; i < 4000; ++i) {
        const float back = static_cast<float>(i % 200) * 0.5F;  // metres astern
        const float side = (i % 2 == 0 ? 1.0F : -1.0F) * back * 0.35F + jitter(rng);
        wake.push_back({-60.0F - back, side, 0.2F, 0.0F, 0.0F, 0.0F, 0.0F, 0, 600, vessel_tag(0, 0),
                        static_cast<std::uint32_t>(i % 3)});
    }
    buffer.append(wake, 1, wake.size());
    ViewVessel ship;
    ship.key = "a";
    ship.has_position = true;
    ship.east_m = 0.0;
    ship.north_m = 0.0;
    ship.has_heading = true;
    ship.heading_deg = 90.0;
    ship.length_m = 120.0;
    ship.beam_m = 20.0;
    ship.emitting = true;
    CameraState camera;
    camera.top_half_height_m = 120.0;
    camera.target = glm::dvec2{-60.0, 0.0};
    const std::vector<ViewVessel> vessels{ship};
    const CameraView view = camera_view(camera, vessels, width, height);
    target.bind();
    DrawOptions o;
    o.tick = 100;
    renderer.draw(vessels, buffer, view, width, height, o);
    const std::vector<std::uint8_t> rgb = target.read_rgb();
    ASSERT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    // Pixels of the sea are dark blue; the wake's are bright; the hull's red.
    int bright_astern = 0;
    int bright_ahead = 0;
    int hull = 0;
    int sea = 0;
    const auto bow_x = project(view, {60.0, 0.0, 0.0}, width, height)->x;
    const auto stern_x = project(view, {-60.0, 0.0, 0.0}, width, height)->x;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
            const int r = rgb[i];
            const int g = rgb[i + 1];
            const int b = rgb[i + 2];
            if (r + g + b > 3 * 150 && std::abs(r - b) < 60) {
                if (static_cast<float>(x) < stern_x) ++bright_astern;
                if (static_cast<float>(x) > bow_x + 2.0F) ++bright_ahead;
            } else if (r > 110 && r > 2 * g) {
                ++hull;
            } else if (b > r + 20) {
                ++sea;
            }
        }
    }
    EXPECT_GT(bright_astern, 500);
    EXPECT_EQ(bright_ahead, 0);
    EXPECT_GT(hull, 200);
    EXPECT_GT(sea, width * height / 2);
    if (const char* keep = std::getenv("WAKE_KEEP_TEST_FILES")) {
        (void)raster::write_rgb_png(std::string{keep} + "/render-synthetic-top.png", rgb, width,
                                    height);
    }
}

// A stale vessel is drawn as stale: its hull grey, where a vessel under way is red and one not
// making a wake slate.
TEST(RenderPicture, AStaleVesselsHullIsGrey) {
    constexpr int width = 160;
    constexpr int height = 120;
    const OffscreenTarget target{width, height};
    Renderer renderer;
    const ParticleBuffer none{1024};
    ViewVessel v;
    v.key = "a";
    v.has_position = v.has_heading = true;
    v.heading_deg = 90.0;
    v.length_m = 100.0;
    v.beam_m = 20.0;
    CameraState camera;
    camera.top_half_height_m = 60.0;
    camera.target = glm::dvec2{0.0, 0.0};
    const auto centre = [&](bool stale, bool emitting) {
        v.stale = stale;
        v.emitting = emitting;
        const std::vector<ViewVessel> vessels{v};
        const CameraView view = camera_view(camera, vessels, width, height);
        target.bind();
        renderer.draw(vessels, none, view, width, height, DrawOptions{});
        const std::vector<std::uint8_t> rgb = target.read_rgb();
        const std::size_t i = (static_cast<std::size_t>(height / 2) * width + width / 2) * 3;
        return std::array<int, 3>{rgb[i], rgb[i + 1], rgb[i + 2]};
    };
    const auto under_way = centre(false, true);
    const auto idle = centre(false, false);
    const auto stale = centre(true, false);
    EXPECT_GT(under_way[0], 2 * under_way[1]) << "red";
    EXPECT_GT(idle[2], idle[0]) << "slate";
    EXPECT_LT(std::abs(stale[0] - stale[1]), 8) << "grey";
    EXPECT_LT(std::abs(stale[1] - stale[2]), 8) << "grey";
    EXPECT_GT(stale[0], 60);
}

}  // namespace
}  // namespace wake::render
