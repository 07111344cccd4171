// Every particle the viewer draws, in GPU memory, appended once at its birth.
//
// Births go to the end of one vertex buffer, a frame's worth in one glBufferSubData; a particle
// is never touched again by the CPU. The sprite shader skips the dead and the replaced
// (shaders.hpp, drawn()). So that the buffer, and what each frame draws, stays near the live
// count, the buffer is compacted on the GPU when it holds well over what is alive, or is full:
// a transform-feedback pass copies the particles still drawn, in order, into a second buffer,
// which becomes the first. Only when compaction leaves no room for a frame's births does it
// grow, up to `max_particles`; births beyond that are refused and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "common/setup_error.hpp"
#include "render/births_feed.hpp"
#include "render/gl.hpp"

namespace wake::render {

class ParticleBuffer {
public:
    struct Stats {
        std::uint64_t uploaded = 0;  ///< particles appended
        std::uint64_t refused = 0;   ///< beyond max_particles after compaction
        std::uint64_t compactions = 0;
        std::uint64_t grown = 0;            ///< times the buffers were made larger
        std::size_t last_compacted_to = 0;  ///< particles kept by the last compaction
    };

    /// Needs a current GL 3.3 context. `max_particles` bounds the GPU memory (44 bytes each,
    /// twice: the second buffer is the compaction's target).
    explicit ParticleBuffer(std::size_t max_particles, std::size_t initial = 65536);

    /// Whether its shader built, or why not.
    [[nodiscard]] common::SetupResult<> ready() const;

    /// The generations of every vessel slot (BirthsFeed::generations()).
    void set_generations(std::span<const std::uint32_t> generations);
    /// Appends `births` for drawing from `tick` on; `live_estimate` (particles alive now,
    /// BirthsFeed::live()) decides when compacting pays. Compaction needs the generations set.
    void append(std::span<const GpuParticle> births, std::uint32_t tick, std::size_t live_estimate);
    /// Compacts now: keeps the particles drawn at `tick`.
    void compact(std::uint32_t tick);

    /// The vertex array to draw [0, size()) from, with the layout of GpuParticle at attributes
    /// 0-6, and the generations' buffer texture, bound to `unit` by bind_generations.
    [[nodiscard]] GLuint vertex_array() const noexcept { return current().vao.id(); }
    void bind_generations(GLenum unit) const;
    [[nodiscard]] std::size_t size() const noexcept { return size_; }
    [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
    [[nodiscard]] const Stats& stats() const noexcept { return stats_; }

    /// Reads back [0, size()) (tests).
    [[nodiscard]] std::vector<GpuParticle> read_back() const;

private:
    struct Side {
        gl::Buffer vbo;
        gl::VertexArray vao;
    };
    [[nodiscard]] const Side& current() const noexcept { return sides_[current_]; }
    void allocate(std::size_t capacity);

    std::size_t max_particles_;
    std::size_t capacity_ = 0;
    std::size_t size_ = 0;
    Side sides_[2];
    int current_ = 0;
    gl::Program compact_;
    GLint compact_tick_ = -1;
    GLint compact_generations_ = -1;
    gl::Query written_;
    gl::Buffer generations_buffer_;
    gl::Texture generations_texture_;
    std::optional<common::SetupError> error_;  // its shader did not build
    Stats stats_;
};

/// The vertex attributes of GpuParticle for the bound GL_ARRAY_BUFFER, on the bound vertex array.
void particle_attributes();

/// The particle shaders' common inputs spliced in where a source says %INPUTS%.
[[nodiscard]] std::string with_particle_inputs(const char* source);

}  // namespace wake::render
