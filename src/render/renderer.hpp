// One picture of the fleet: sky, sea, hulls and the wakes' point sprites, into whatever
// framebuffer is bound (a window's, or an offscreen one for a screenshot).
//
// The scene is what a BirthsFeed holds (vessels) and a ParticleBuffer holds (every particle,
// evaluated on the GPU at the tick drawn). Shared by wake-view and the daemon's own view.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/setup_error.hpp"
#include "render/births_feed.hpp"
#include "render/camera.hpp"
#include "render/gl.hpp"
#include "render/particle_buffer.hpp"

namespace wake::render {

struct DrawOptions {
    std::uint32_t tick = 0;  ///< the tick drawn …
    float frac = 0.0F;       ///< … and how far past it, in ticks [0, 1)
    float step_s = 1.0F / 60.0F;
    bool plain_spray = false;  ///< every particle white
};

class Renderer {
public:
    /// Needs a current GL 3.3 core context.
    Renderer();
    /// Whether every shader built, or why not.
    [[nodiscard]] common::SetupResult<> ready() const;

    /// Clears and draws the whole picture at `width` × `height` into the bound framebuffer.
    void draw(const std::vector<ViewVessel>& vessels, const ParticleBuffer& particles,
              const CameraView& view, int width, int height, const DrawOptions& options);

    /// The particles alone, over whatever the framebuffer holds (draw() calls it last).
    void draw_sprites(const ParticleBuffer& particles, const CameraView& view,
                      const DrawOptions& options);
    /// The same points as a bare glDrawArrays(GL_POINTS): their launch positions, static, one
    /// size, one colour, blended alike: the baseline the sprite pass is measured against.
    void draw_bare_points(const ParticleBuffer& particles, const CameraView& view, float point_px);

    /// The sprites draw_sprites would draw at `options`, evaluated once and kept as static
    /// points (clip position, colour, size; transform feedback) …
    class StaticSprites {
    public:
        [[nodiscard]] std::size_t size() const noexcept { return count_; }

    private:
        friend class Renderer;
        gl::Buffer buffer_;
        gl::VertexArray vertex_array_;
        std::size_t count_ = 0;
    };
    void capture_sprites(const ParticleBuffer& particles, const CameraView& view,
                         const DrawOptions& options, StaticSprites& out);
    /// … and drawn from there with the sprites' own fragment shader and blending: the same
    /// picture without the evaluation, what the benchmark measures the sprite pass against.
    void draw_static_sprites(const StaticSprites& sprites);

    /// Positions of particles [0, particles.size()) at options.tick + frac as the sprite shader
    /// evaluates them, with whether each is drawn (transform feedback: tests compare them with
    /// the CPU evaluator).
    struct Probe {
        float x, y, z;
        std::uint32_t drawn;
    };
    [[nodiscard]] std::vector<Probe> probe(const ParticleBuffer& particles,
                                           const DrawOptions& options);

private:
    void draw_hulls(const std::vector<ViewVessel>& vessels, const CameraView& view);
    void set_sprite_uniforms(const gl::Program& program, const ParticleBuffer& particles,
                             const CameraView& view, const DrawOptions& options);

    gl::Program sky_, sea_, hull_, sprites_, probe_, bare_, sprite_capture_, static_sprites_;
    gl::VertexArray empty_vao_;
    gl::Buffer sea_vbo_;
    gl::VertexArray sea_vao_;
    gl::Buffer hull_vbo_;
    gl::VertexArray hull_vao_;
    GLsizei hull_vertices_ = 0;
    gl::Buffer probe_buffer_;
    std::optional<common::SetupError> error_;  // the first shader that did not build
};

/// An offscreen colour and depth target, read back as RGB rows from the top.
class OffscreenTarget {
public:
    OffscreenTarget(int width, int height);
    void bind() const;
    /// RGB, width × height × 3 bytes, top row first.
    [[nodiscard]] std::vector<std::uint8_t> read_rgb() const;
    [[nodiscard]] int width() const noexcept { return width_; }
    [[nodiscard]] int height() const noexcept { return height_; }

private:
    int width_;
    int height_;
    gl::Framebuffer fbo_;
    gl::Renderbuffer color_;
    gl::Renderbuffer depth_;
};

}  // namespace wake::render
