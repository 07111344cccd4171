// The GPU's particles: appended at birth, compacted by transform feedback; see
// particle_buffer.hpp.
#include "render/particle_buffer.hpp"

#include <algorithm>
#include <cstddef>

#include "render/shaders.hpp"

namespace wake::render {

namespace {

constexpr auto stride = static_cast<GLsizei>(sizeof(GpuParticle));

const void* at(std::size_t offset) {
    return reinterpret_cast<const void*>(offset);  // NOLINT: GL's buffer offsets
}

}  // namespace

void particle_attributes() {
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(GpuParticle, x0)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, at(offsetof(GpuParticle, vx)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, stride, at(offsetof(GpuParticle, az)));
    glEnableVertexAttribArray(3);
    glVertexAttribIPointer(3, 1, GL_UNSIGNED_INT, stride, at(offsetof(GpuParticle, birth_tick)));
    glEnableVertexAttribArray(4);
    glVertexAttribIPointer(4, 1, GL_UNSIGNED_INT, stride, at(offsetof(GpuParticle, death_tick)));
    glEnableVertexAttribArray(5);
    glVertexAttribIPointer(5, 1, GL_UNSIGNED_INT, stride, at(offsetof(GpuParticle, vessel)));
    glEnableVertexAttribArray(6);
    glVertexAttribIPointer(6, 1, GL_UNSIGNED_INT, stride, at(offsetof(GpuParticle, emitter)));
}

std::string with_particle_inputs(const char* source) {
    std::string s{source};
    const std::string mark = "%INPUTS%";
    if (const auto at = s.find(mark); at != std::string::npos) {
        s.replace(at, mark.size(), shaders::particle_inputs);
    }
    return s;
}

ParticleBuffer::ParticleBuffer(std::size_t max_particles, std::size_t initial)
    : max_particles_(std::max<std::size_t>(max_particles, 1)) {
    const std::string vertex = with_particle_inputs(shaders::compact_vertex);
    static const char* const varyings[] = {"o_p0",    "o_v",      "o_az",     "o_birth",
                                           "o_death", "o_vessel", "o_emitter"};
    common::SetupResult<gl::Program> built =
        gl::build_program({vertex.c_str(), shaders::compact_geometry, nullptr, varyings, 7});
    if (built) {
        compact_ = std::move(built).value();
    } else {
        error_ = std::move(built).error();
    }
    compact_tick_ = gl::uniform(compact_, "u_tick");
    compact_generations_ = gl::uniform(compact_, "u_generations");
    written_ = gl::make_query();
    generations_buffer_ = gl::make_buffer();
    generations_texture_ = gl::make_texture();
    const std::uint32_t none = 0;
    set_generations({&none, 1});
    allocate(std::min(std::max<std::size_t>(initial, 1024), max_particles_));
}

common::SetupResult<> ParticleBuffer::ready() const {
    if (error_) return *error_;
    return {};
}

void ParticleBuffer::allocate(std::size_t capacity) {
    Side fresh[2];
    for (Side& s : fresh) {
        s.vbo = gl::make_buffer();
        s.vao = gl::make_vertex_array();
        glBindVertexArray(s.vao.id());
        glBindBuffer(GL_ARRAY_BUFFER, s.vbo.id());
        glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity * sizeof(GpuParticle)),
                     nullptr, GL_DYNAMIC_DRAW);
        particle_attributes();
    }
    glBindVertexArray(0);
    if (size_ > 0) {
        // What is there goes over as it is, on the GPU.
        glBindBuffer(GL_COPY_READ_BUFFER, current().vbo.id());
        glBindBuffer(GL_COPY_WRITE_BUFFER, fresh[0].vbo.id());
        glCopyBufferSubData(GL_COPY_READ_BUFFER, GL_COPY_WRITE_BUFFER, 0, 0,
                            static_cast<GLsizeiptr>(size_ * sizeof(GpuParticle)));
        ++stats_.grown;
    }
    sides_[0] = std::move(fresh[0]);
    sides_[1] = std::move(fresh[1]);
    current_ = 0;
    capacity_ = capacity;
}

void ParticleBuffer::set_generations(std::span<const std::uint32_t> generations) {
    glBindBuffer(GL_TEXTURE_BUFFER, generations_buffer_.id());
    glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(generations.size_bytes()),
                 generations.data(), GL_DYNAMIC_DRAW);
    glBindTexture(GL_TEXTURE_BUFFER, generations_texture_.id());
    glTexBuffer(GL_TEXTURE_BUFFER, GL_R32UI, generations_buffer_.id());
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
}

void ParticleBuffer::bind_generations(GLenum unit) const {
    glActiveTexture(unit);
    glBindTexture(GL_TEXTURE_BUFFER, generations_texture_.id());
}

void ParticleBuffer::compact(std::uint32_t tick) {
    if (!compact_ || size_ == 0) return;
    glUseProgram(compact_.id());
    glUniform1ui(compact_tick_, tick);
    bind_generations(GL_TEXTURE0);
    glUniform1i(compact_generations_, 0);
    const Side& from = current();
    const Side& to = sides_[1 - current_];
    glBindVertexArray(from.vao.id());
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, to.vbo.id());
    glEnable(GL_RASTERIZER_DISCARD);
    glBeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, written_.id());
    glBeginTransformFeedback(GL_POINTS);
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(size_));
    glEndTransformFeedback();
    glEndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
    glDisable(GL_RASTERIZER_DISCARD);
    glBindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, 0);
    glBindVertexArray(0);
    GLuint kept = 0;
    glGetQueryObjectuiv(written_.id(), GL_QUERY_RESULT, &kept);
    size_ = std::min<std::size_t>(kept, capacity_);
    current_ = 1 - current_;
    ++stats_.compactions;
    stats_.last_compacted_to = size_;
}

void ParticleBuffer::append(std::span<const GpuParticle> births, std::uint32_t tick,
                            std::size_t live_estimate) {
    std::size_t n = births.size();
    // Compacting costs a pass over what the buffer holds, so it waits until half as much again
    // as is alive is dead (and for a floor, below which the pass is cheaper than its sync).
    const bool mostly_dead = size_ > live_estimate + live_estimate / 2 + 65536;
    if (size_ + n > capacity_ || mostly_dead) compact(tick);
    if (size_ + n > capacity_ && capacity_ < max_particles_) {
        allocate(std::min(max_particles_, std::max(capacity_ * 2, size_ + n)));
    }
    if (size_ + n > capacity_) {
        stats_.refused += size_ + n - capacity_;
        n = capacity_ - size_;
    }
    if (n == 0) return;
    glBindBuffer(GL_ARRAY_BUFFER, current().vbo.id());
    glBufferSubData(GL_ARRAY_BUFFER, static_cast<GLintptr>(size_ * sizeof(GpuParticle)),
                    static_cast<GLsizeiptr>(n * sizeof(GpuParticle)), births.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    size_ += n;
    stats_.uploaded += n;
}

std::vector<GpuParticle> ParticleBuffer::read_back() const {
    std::vector<GpuParticle> out(size_);
    if (size_ == 0) return out;
    glBindBuffer(GL_ARRAY_BUFFER, current().vbo.id());
    glGetBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(size_ * sizeof(GpuParticle)),
                       out.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    return out;
}

}  // namespace wake::render
