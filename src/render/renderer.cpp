// The picture: sky, sea, hulls, sprites; see renderer.hpp.
#include "render/renderer.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "render/shaders.hpp"

namespace wake::render {

namespace {

const glm::vec3 sun = glm::normalize(glm::vec3{0.4F, -0.3F, 0.85F});
const glm::vec3 fog{0.66F, 0.75F, 0.82F};
constexpr float fog_per_m = 1.0F / 7000.0F;
constexpr float sea_half_m = 30000.0F;

/// Fog towards the horizon; none looking straight down (the top view's eye is high above).
float fog_density(const CameraView& view) {
    return view.ortho_px_per_m > 0.0F ? 0.0F : fog_per_m;
}

struct MeshVertex {
    glm::vec3 position;
    glm::vec3 normal;
};

void add_quad(std::vector<MeshVertex>& out, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (const glm::vec3& p : {a, b, c, a, c, d}) out.push_back({p, n});
}

/// A hull one unit long and one wide (x forward, y to port, z up; the waterline at 0): a
/// straight-sided hull with a pointed bow and a transom, its deck at 1, a deckhouse aft.
std::vector<MeshVertex> hull_mesh() {
    const std::array<glm::vec2, 9> outline = {{{-0.50F, -0.44F},
                                               {-0.46F, -0.50F},
                                               {0.22F, -0.50F},
                                               {0.40F, -0.30F},
                                               {0.50F, 0.00F},
                                               {0.40F, 0.30F},
                                               {0.22F, 0.50F},
                                               {-0.46F, 0.50F},
                                               {-0.50F, 0.44F}}};
    constexpr float keel = -0.5F;
    constexpr float deck = 1.0F;
    std::vector<MeshVertex> out;
    for (std::size_t i = 0; i < outline.size(); ++i) {
        const glm::vec2 a = outline[i];
        const glm::vec2 b = outline[(i + 1) % outline.size()];
        add_quad(out, {a, keel}, {b, keel}, {b, deck}, {a, deck});
    }
    for (std::size_t i = 1; i + 1 < outline.size(); ++i) {
        for (const glm::vec2& p : {outline[0], outline[i], outline[i + 1]}) {
            out.push_back({{p, deck}, {0.0F, 0.0F, 1.0F}});
        }
    }
    // The deckhouse: a box over the after third.
    const glm::vec3 lo{-0.40F, -0.32F, deck};
    const glm::vec3 hi{-0.18F, 0.32F, deck + 2.2F};
    add_quad(out, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z});
    add_quad(out, {lo.x, hi.y, lo.z}, {lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z});
    add_quad(out, {lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z}, {lo.x, lo.y, hi.z});
    add_quad(out, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z});
    add_quad(out, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});
    return out;
}

void set_mat4(const gl::Program& p, const char* name, const glm::mat4& m) {
    glUniformMatrix4fv(gl::uniform(p, name), 1, GL_FALSE, glm::value_ptr(m));
}
void set_vec3(const gl::Program& p, const char* name, const glm::vec3& v) {
    glUniform3fv(gl::uniform(p, name), 1, glm::value_ptr(v));
}
void set_float(const gl::Program& p, const char* name, float v) {
    glUniform1f(gl::uniform(p, name), v);
}

/// The state both point passes draw in: blended over what is there, depth-tested against the
/// hulls without writing depth, sizes from the vertex shader.
void begin_points(const gl::Program& program) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glEnable(GL_PROGRAM_POINT_SIZE);
    glUseProgram(program.id());
}

void draw_points(GLuint vertex_array, std::size_t count) {
    glBindVertexArray(vertex_array);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(count));
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glBindVertexArray(0);
    glUseProgram(0);
}

}  // namespace

Renderer::Renderer() {
    const auto build = [&](gl::Program& p, const gl::ShaderSources& s) {
        if (error_) return;
        common::SetupResult<gl::Program> built = gl::build_program(s);
        if (built) {
            p = std::move(built).value();
        } else {
            error_ = std::move(built).error();
        }
    };
    build(sky_, {shaders::sky_vertex, nullptr, shaders::sky_fragment});
    build(sea_, {shaders::sea_vertex, nullptr, shaders::sea_fragment});
    build(hull_, {shaders::hull_vertex, nullptr, shaders::hull_fragment});
    const std::string sprite = with_particle_inputs(shaders::sprite_vertex);
    build(sprites_, {sprite.c_str(), nullptr, shaders::sprite_fragment});
    const std::string probe = with_particle_inputs(shaders::probe_vertex);
    static const char* const probe_varyings[] = {"o_position", "o_drawn"};
    build(probe_, {probe.c_str(), nullptr, nullptr, probe_varyings, 2});
    build(bare_, {shaders::bare_vertex, nullptr, shaders::bare_fragment});
    static const char* const sprite_varyings[] = {"gl_Position", "v_color", "v_point_px"};
    build(sprite_capture_, {sprite.c_str(), nullptr, nullptr, sprite_varyings, 3});
    build(static_sprites_, {shaders::static_sprite_vertex, nullptr, shaders::sprite_fragment});

    empty_vao_ = gl::make_vertex_array();
    const float quad[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    sea_vbo_ = gl::make_buffer();
    sea_vao_ = gl::make_vertex_array();
    glBindVertexArray(sea_vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, sea_vbo_.id());
    glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);

    const std::vector<MeshVertex> mesh = hull_mesh();
    hull_vertices_ = static_cast<GLsizei>(mesh.size());
    hull_vbo_ = gl::make_buffer();
    hull_vao_ = gl::make_vertex_array();
    glBindVertexArray(hull_vao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, hull_vbo_.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.size() * sizeof(MeshVertex)),
                 mesh.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(MeshVertex),
                          reinterpret_cast<const void*>(offsetof(MeshVertex, normal)));  // NOLINT
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    probe_buffer_ = gl::make_buffer();
}

common::SetupResult<> Renderer::ready() const {
    if (error_) return *error_;
    return {};
}

void Renderer::draw_hulls(const std::vector<ViewVessel>& vessels, const CameraView& view) {
    glUseProgram(hull_.id());
    set_mat4(hull_, "u_view_proj", view.view_proj);
    set_vec3(hull_, "u_sun", sun);
    set_vec3(hull_, "u_eye", view.eye);
    set_vec3(hull_, "u_fog", fog);
    set_float(hull_, "u_fog_per_m", fog_density(view));
    glBindVertexArray(hull_vao_.id());
    for (const ViewVessel& v : vessels) {
        if (!v.has_position) continue;
        const glm::dvec2 fwd = forward_of(v.has_heading ? v.heading_deg : 0.0);
        const glm::dvec2 port{-fwd.y, fwd.x};
        const double length = v.length_m > 0.0 ? v.length_m : 20.0;
        const double beam = v.beam_m > 0.0 ? v.beam_m : length / 5.0;
        const double freeboard = std::clamp(0.05 * length, 0.8, 12.0);
        glm::mat4 model{1.0F};
        model[0] = glm::vec4{glm::vec2{fwd * length}, 0.0F, 0.0F};
        model[1] = glm::vec4{glm::vec2{port * beam}, 0.0F, 0.0F};
        model[2] = glm::vec4{0.0F, 0.0F, static_cast<float>(freeboard), 0.0F};
        model[3] = glm::vec4{static_cast<float>(v.east_m - view.shift.x),
                             static_cast<float>(v.north_m - view.shift.y), 0.0F, 1.0F};
        const glm::mat3 normal = glm::transpose(glm::inverse(glm::mat3{model}));
        set_mat4(hull_, "u_model", model);
        glUniformMatrix3fv(gl::uniform(hull_, "u_normal_matrix"), 1, GL_FALSE,
                           glm::value_ptr(normal));
        const glm::vec3 color = v.stale      ? glm::vec3{0.50F, 0.50F, 0.50F}
                                : v.emitting ? glm::vec3{0.62F, 0.16F, 0.12F}
                                             : glm::vec3{0.28F, 0.30F, 0.36F};
        set_vec3(hull_, "u_color", color);
        glDrawArrays(GL_TRIANGLES, 0, hull_vertices_);
    }
    glBindVertexArray(0);
}

void Renderer::draw(const std::vector<ViewVessel>& vessels, const ParticleBuffer& particles,
                    const CameraView& view, int width, int height, const DrawOptions& o) {
    glViewport(0, 0, width, height);
    glClearColor(fog.r, fog.g, fog.b, 1.0F);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_BLEND);

    // Sky, behind everything.
    glDisable(GL_DEPTH_TEST);
    glDepthMask(GL_FALSE);
    glUseProgram(sky_.id());
    set_mat4(sky_, "u_inverse_view_proj", view.inverse_view_proj);
    set_vec3(sky_, "u_fog", fog);
    glBindVertexArray(empty_vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);

    // Sea, then hulls, writing depth.
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_TRUE);
    glUseProgram(sea_.id());
    set_mat4(sea_, "u_view_proj", view.view_proj);
    set_vec3(sea_, "u_center", glm::vec3{0.0F});
    set_float(sea_, "u_half_m", sea_half_m);
    set_vec3(sea_, "u_eye", view.eye);
    set_vec3(sea_, "u_sun", sun);
    set_vec3(sea_, "u_fog", fog);
    set_float(sea_, "u_fog_per_m", fog_density(view));
    // The ripple stays put in the world as the shift moves (modulo its longest period).
    const glm::vec2 ripple{static_cast<float>(std::fmod(view.shift.x, 4096.0)),
                           static_cast<float>(std::fmod(view.shift.y, 4096.0))};
    glUniform2fv(gl::uniform(sea_, "u_ripple_origin"), 1, glm::value_ptr(ripple));
    glBindVertexArray(sea_vao_.id());
    glDrawArrays(GL_TRIANGLES, 0, 6);
    draw_hulls(vessels, view);

    draw_sprites(particles, view, o);
    glBindVertexArray(0);
    glUseProgram(0);
}

void Renderer::draw_sprites(const ParticleBuffer& particles, const CameraView& view,
                            const DrawOptions& o) {
    if (particles.size() == 0) return;
    begin_points(sprites_);
    set_sprite_uniforms(sprites_, particles, view, o);
    draw_points(particles.vertex_array(), particles.size());
}

void Renderer::set_sprite_uniforms(const gl::Program& p, const ParticleBuffer& particles,
                                   const CameraView& view, const DrawOptions& o) {
    glUniform1ui(gl::uniform(p, "u_tick"), o.tick);
    set_float(p, "u_frac", o.frac);
    set_float(p, "u_step_s", o.step_s);
    set_mat4(p, "u_view_proj", view.view_proj);
    set_vec3(p, "u_eye", view.eye);
    set_vec3(p, "u_shift", glm::vec3{view.shift});
    set_float(p, "u_px_per_m_at_1m", view.px_per_m_at_1m);
    set_float(p, "u_ortho_px_per_m", view.ortho_px_per_m);
    glUniform1i(gl::uniform(p, "u_plain"), o.plain_spray ? 1 : 0);
    particles.bind_generations(GL_TEXTURE0);
    glUniform1i(gl::uniform(p, "u_generations"), 0);
}

void Renderer::capture_sprites(const ParticleBuffer& particles, const CameraView& view,
                               const DrawOptions& o, StaticSprites& out) {
    // gl_Position, v_color, v_point_px, interleaved.
    constexpr GLsizei stride = 9 * sizeof(float);
    out.count_ = particles.size();
    if (out.buffer_.id() == 0) {
        out.buffer_ = gl::make_buffer();
        out.vertex_array_ = gl::make_vertex_array();
        glBindVertexArray(out.vertex_array_.id());
        glBindBuffer(GL_ARRAY_BUFFER, out.buffer_.id());
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, stride, nullptr);
        glEnableVertexAttribArray(1);
        glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(4 * sizeof(float)));  // NOLINT
        glEnableVertexAttribArray(2);
        glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(8 * sizeof(float)));  // NOLINT
        glBindVertexArray(0);
    }
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, out.buffer_.id());
    glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER,
                 static_cast<GLsizeiptr>(std::max<std::size_t>(out.count_, 1) * stride), nullptr,
                 GL_STATIC_DRAW);
    if (out.count_ == 0) return;
    glUseProgram(sprite_capture_.id());
    set_sprite_uniforms(sprite_capture_, particles, view, o);
    glBindVertexArray(particles.vertex_array());
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, out.buffer_.id());
    glEnable(GL_RASTERIZER_DISCARD);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(out.count_));
    glEndTransformFeedback();
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    glBindVertexArray(0);
    glUseProgram(0);
}

void Renderer::draw_static_sprites(const StaticSprites& sprites) {
    if (sprites.count_ == 0) return;
    begin_points(static_sprites_);
    draw_points(sprites.vertex_array_.id(), sprites.count_);
}

void Renderer::draw_bare_points(const ParticleBuffer& particles, const CameraView& view,
                                float point_px) {
    if (particles.size() == 0) return;
    begin_points(bare_);
    set_mat4(bare_, "u_view_proj", view.view_proj);
    set_float(bare_, "u_point_px", point_px);
    draw_points(particles.vertex_array(), particles.size());
}

std::vector<Renderer::Probe> Renderer::probe(const ParticleBuffer& particles,
                                             const DrawOptions& o) {
    std::vector<Probe> out(particles.size());
    if (out.empty()) return out;
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, probe_buffer_.id());
    glBufferData(GL_TRANSFORM_FEEDBACK_BUFFER, static_cast<GLsizeiptr>(out.size() * sizeof(Probe)),
                 nullptr, GL_STREAM_READ);
    glUseProgram(probe_.id());
    glUniform1ui(gl::uniform(probe_, "u_tick"), o.tick);
    set_float(probe_, "u_frac", o.frac);
    set_float(probe_, "u_step_s", o.step_s);
    particles.bind_generations(GL_TEXTURE0);
    glUniform1i(gl::uniform(probe_, "u_generations"), 0);
    glBindVertexArray(particles.vertex_array());
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, probe_buffer_.id());
    glEnable(GL_RASTERIZER_DISCARD);
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(out.size()));
    glEndTransformFeedback();
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, probe_buffer_.id());
    glGetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                       static_cast<GLsizeiptr>(out.size() * sizeof(Probe)), out.data());
    glBindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, 0);
    glBindVertexArray(0);
    glUseProgram(0);
    return out;
}

OffscreenTarget::OffscreenTarget(int width, int height) : width_(width), height_(height) {
    GLuint ids[2] = {0, 0};
    glGenRenderbuffers(2, ids);
    color_ = gl::Renderbuffer{ids[0]};
    depth_ = gl::Renderbuffer{ids[1]};
    glBindRenderbuffer(GL_RENDERBUFFER, color_.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    fbo_ = gl::Framebuffer{fbo};
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void OffscreenTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
}

std::vector<std::uint8_t> OffscreenTarget::read_rgb() const {
    std::vector<std::uint8_t> rows(static_cast<std::size_t>(width_) * height_ * 3);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width_, height_, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    // GL's rows run from the bottom.
    const std::size_t row = static_cast<std::size_t>(width_) * 3;
    for (int y = 0; y < height_ / 2; ++y) {
        std::swap_ranges(rows.begin() + static_cast<std::ptrdiff_t>(y * row),
                         rows.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                         rows.begin() + static_cast<std::ptrdiff_t>((height_ - 1 - y) * row));
    }
    return rows;
}

}  // namespace wake::render
