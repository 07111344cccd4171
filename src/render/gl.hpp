// OpenGL objects that delete themselves, and shader programs that say why they did not build.
//
// OpenGL 3.3 core through libepoxy, which resolves the entry points of whatever context is
// current (Mesa's llvmpipe under Xvfb, or a GPU's driver). Every object here needs that context
// current on the calling thread, from construction to destruction.
#pragma once

#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "common/setup_error.hpp"

namespace wake::render::gl {

/// One GL name and the function that deletes it.
template <void (*Delete)(GLuint)>
class Handle {
public:
    Handle() = default;
    explicit Handle(GLuint id) noexcept : id_(id) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = std::exchange(o.id_, 0);
        }
        return *this;
    }
    ~Handle() { reset(); }
    void reset() noexcept {
        if (id_ != 0) Delete(id_);
        id_ = 0;
    }
    [[nodiscard]] GLuint id() const noexcept { return id_; }
    [[nodiscard]] explicit operator bool() const noexcept { return id_ != 0; }

private:
    GLuint id_ = 0;
};

void delete_buffer(GLuint id);
void delete_vertex_array(GLuint id);
void delete_texture(GLuint id);
void delete_framebuffer(GLuint id);
void delete_renderbuffer(GLuint id);
void delete_program(GLuint id);
void delete_query(GLuint id);

using Buffer = Handle<delete_buffer>;
using VertexArray = Handle<delete_vertex_array>;
using Texture = Handle<delete_texture>;
using Framebuffer = Handle<delete_framebuffer>;
using Renderbuffer = Handle<delete_renderbuffer>;
using Program = Handle<delete_program>;
using Query = Handle<delete_query>;

[[nodiscard]] Buffer make_buffer();
[[nodiscard]] VertexArray make_vertex_array();
[[nodiscard]] Texture make_texture();
[[nodiscard]] Query make_query();

struct ShaderSources {
    const char* vertex = nullptr;
    const char* geometry = nullptr;  ///< optional
    const char* fragment = nullptr;  ///< optional (transform feedback only)
    /// Varyings captured by transform feedback, interleaved; none: no capture.
    const char* const* feedback = nullptr;
    int feedback_count = 0;
};

/// Compiles and links; on failure the compiler's or linker's log ("vertex shader: …", "link: …").
[[nodiscard]] common::SetupResult<Program> build_program(const ShaderSources& sources);

/// The uniform's location in `program` (-1 if the linker dropped it: setting it is then a no-op).
[[nodiscard]] GLint uniform(const Program& program, const char* name);

}  // namespace wake::render::gl
