// wake-bench-view: the viewer's frame time against static points of the same number.
//
// For each particle count, a frame of the sprite pass (every particle evaluated in the vertex
// shader from its launch state, sized by distance and age, faded, coloured, soft and round)
// beside (1) the same sprites evaluated once and drawn as static points with the same fragment
// shader (the same picture without the evaluation: sprites / static is what evaluating costs)
// and (2) a bare glDrawArrays(GL_POINTS) of the launch positions at one size, one colour, flat,
// blended alike (what drawing soft sprites of varied size costs beside the least a point draw
// is), into the same offscreen target, taking turns frame by frame. The particles are a
// harbour's wakes spread over 1.5 km, seen from the orbit camera; their ages are spread over
// their lives. Run under tests/render/xvfb.sh where there is no display (Mesa's llvmpipe,
// software), or on a machine with a GPU. Prints the GL renderer it ran on.
#include <epoxy/gl.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "render/camera.hpp"
#include "render/particle_buffer.hpp"
#include "render/renderer.hpp"
#include "render/window.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

/// One frame of `draw`, finished (glFinish), in milliseconds.
template <class Draw>
double time_frame(Draw& draw) {
    const auto t0 = Clock::now();
    draw();
    glFinish();
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// The median frame time of each of `draws` over `frames` rounds, the draws taking turns within
/// each round (so that load from elsewhere falls on all alike), after rounds that are not timed
/// for at least `warm_ms` (a software renderer's first frames in a process are slower: threads
/// started, shader variants compiled, the framebuffer's pages touched).
template <class... Draw>
std::array<double, sizeof...(Draw)> frame_ms(int frames, double warm_ms, Draw... draws) {
    const auto warm_until = Clock::now() + std::chrono::duration<double, std::milli>(warm_ms);
    do {
        (time_frame(draws), ...);
    } while (Clock::now() < warm_until);
    std::array<std::vector<double>, sizeof...(Draw)> ms;
    for (int i = 0; i < frames; ++i) {
        std::size_t k = 0;
        ((ms[k++].push_back(time_frame(draws))), ...);
    }
    std::array<double, sizeof...(Draw)> out{};
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = median(ms[k]);
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Frame time of the viewer's sprites beside a bare point draw"};
    std::vector<std::size_t> counts = {54000, 200000, 1000000, 4000000};
    int width = 1280;
    int height = 720;
    int frames = 9;
    double warm_ms = 1000.0;
    app.add_option("--particles", counts, "particle counts")->capture_default_str();
    app.add_option("--width", width)->capture_default_str();
    app.add_option("--height", height)->capture_default_str();
    app.add_option("--frames", frames, "frames timed per figure (the median is printed)")
        ->capture_default_str();
    app.add_option("--warm-ms", warm_ms, "untimed rounds first, at least this long")
        ->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    const wake::common::SetupResult<GLFWwindow*> opened =
        wake::render::open_gl_window(64, 64, "wake-bench-view", false);
    if (!opened) {
        std::fprintf(stderr, "wake-bench-view: %s\n", opened.error().message.c_str());
        return 1;
    }
    GLFWwindow* window = *opened;
    std::printf("renderer: %s (%s), %dx%d, median of %d frames\n",
                reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                reinterpret_cast<const char*>(glGetString(GL_VERSION)), width, height, frames);
    std::printf("%10s %12s %14s %12s %14s %12s\n", "particles", "sprites ms", "static ms",
                "bare ms", "sprites/static", "sprites/bare");
    {
        wake::render::Renderer renderer;
        wake::render::OffscreenTarget target{width, height};
        if (const wake::common::SetupResult<> ready = renderer.ready(); !ready) {
            std::fprintf(stderr, "wake-bench-view: %s\n", ready.error().message.c_str());
            return 1;
        }
        wake::render::CameraState camera;
        camera.mode = wake::render::CameraMode::orbit;
        camera.distance_m = 1800.0;
        camera.pitch_deg = 35.0;
        camera.target = glm::dvec2{0.0, 0.0};
        const wake::render::CameraView view = camera_view(camera, {}, width, height);
        constexpr std::uint32_t tick = 10000;
        // llvmpipe draws the first buffers of a process 2-3x slower than later ones of the same
        // particles, however long they are warmed (74, 37, then 22 ms for the same 54,000
        // sprites in three buffers one after another): two untimed buffers go first.
        std::vector<std::pair<std::size_t, bool>> runs;
        if (!counts.empty()) runs = {{counts.front(), false}, {counts.front(), false}};
        for (const std::size_t n : counts) runs.emplace_back(n, true);
        for (const auto& [n, timed] : runs) {
            wake::render::ParticleBuffer buffer{n, n};
            const std::vector<std::uint32_t> generations = {0};
            buffer.set_generations(generations);
            std::mt19937 rng{static_cast<std::uint32_t>(n)};
            std::uniform_real_distribution<float> u{-750.0F, 750.0F};
            std::uniform_real_distribution<float> speed{-1.5F, 1.5F};
            std::vector<wake::render::GpuParticle> ps(n);
            for (std::size_t i = 0; i < n; ++i) {
                const auto life = static_cast<std::uint32_t>(60 + rng() % 1140);
                const auto age = static_cast<std::uint32_t>(rng() % life);
                ps[i] = {u(rng),
                         u(rng),
                         0.3F,
                         speed(rng),
                         speed(rng),
                         1.0F,
                         -9.81F,
                         tick - age,
                         tick - age + life,
                         wake::render::vessel_tag(0, 0),
                         static_cast<std::uint32_t>(i % 3)};
            }
            buffer.append(ps, tick, n);
            wake::render::DrawOptions o;
            o.tick = tick;
            target.bind();
            glViewport(0, 0, width, height);
            const auto clear = [] {
                glClearColor(0.1F, 0.2F, 0.3F, 1.0F);
                glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            };
            // The sprites' size at the camera's distance: what the bare points are drawn at.
            const float point_px =
                std::clamp(1.2F * 1.75F * view.px_per_m_at_1m / 1800.0F, 1.0F, 64.0F);
            const int f = !timed ? 1 : n >= 1000000 ? std::max(3, frames / 3) : frames;
            wake::render::Renderer::StaticSprites evaluated;
            renderer.capture_sprites(buffer, view, o, evaluated);
            const auto [sprites, still, bare] = frame_ms(
                f, warm_ms,
                [&] {
                    clear();
                    renderer.draw_sprites(buffer, view, o);
                },
                [&] {
                    clear();
                    renderer.draw_static_sprites(evaluated);
                },
                [&] {
                    clear();
                    renderer.draw_bare_points(buffer, view, point_px);
                });
            if (!timed) continue;
            std::printf("%10zu %12.2f %14.2f %12.2f %14.3f %12.3f\n", n, sprites, still, bare,
                        sprites / still, sprites / bare);
            std::fflush(stdout);
        }
    }
    wake::render::close_gl_window(window);
    return 0;
}
