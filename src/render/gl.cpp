// GL object handles and program building; see gl.hpp.
#include "render/gl.hpp"

#include <tuple>
#include <vector>

namespace wake::render::gl {

void delete_buffer(GLuint id) {
    glDeleteBuffers(1, &id);
}
void delete_vertex_array(GLuint id) {
    glDeleteVertexArrays(1, &id);
}
void delete_texture(GLuint id) {
    glDeleteTextures(1, &id);
}
void delete_framebuffer(GLuint id) {
    glDeleteFramebuffers(1, &id);
}
void delete_renderbuffer(GLuint id) {
    glDeleteRenderbuffers(1, &id);
}
void delete_program(GLuint id) {
    glDeleteProgram(id);
}
void delete_query(GLuint id) {
    glDeleteQueries(1, &id);
}

namespace {

template <class H, class Gen>
H made(Gen gen) {
    GLuint id = 0;
    gen(1, &id);
    return H{id};
}

}  // namespace

Buffer make_buffer() {
    return made<Buffer>(glGenBuffers);
}
VertexArray make_vertex_array() {
    return made<VertexArray>(glGenVertexArrays);
}
Texture make_texture() {
    return made<Texture>(glGenTextures);
}
Query make_query() {
    return made<Query>(glGenQueries);
}

namespace {

std::string shader_log(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1));
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    return log.data();
}

common::SetupResult<> compile(GLuint program, GLenum kind, const char* source, const char* what) {
    if (source == nullptr) return {};
    const GLuint shader = glCreateShader(kind);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        std::string error = std::string{what} + " shader: " + shader_log(shader);
        glDeleteShader(shader);
        return common::SetupError{std::move(error)};
    }
    glAttachShader(program, shader);
    glDeleteShader(shader);  // freed with the program
    return {};
}

}  // namespace

common::SetupResult<Program> build_program(const ShaderSources& sources) {
    Program program{glCreateProgram()};
    for (auto [kind, source, what] :
         {std::tuple{GL_VERTEX_SHADER, sources.vertex, "vertex"},
          std::tuple{GL_GEOMETRY_SHADER, sources.geometry, "geometry"},
          std::tuple{GL_FRAGMENT_SHADER, sources.fragment, "fragment"}}) {
        if (common::SetupResult<> compiled = compile(program.id(), kind, source, what); !compiled) {
            return std::move(compiled).error();
        }
    }
    if (sources.feedback_count > 0) {
        glTransformFeedbackVaryings(program.id(), sources.feedback_count, sources.feedback,
                                    GL_INTERLEAVED_ATTRIBS);
    }
    glLinkProgram(program.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint length = 0;
        glGetProgramiv(program.id(), GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1));
        glGetProgramInfoLog(program.id(), static_cast<GLsizei>(log.size()), nullptr, log.data());
        return common::SetupError{std::string{"link: "} + log.data()};
    }
    return program;
}

GLint uniform(const Program& program, const char* name) {
    return glGetUniformLocation(program.id(), name);
}

}  // namespace wake::render::gl
