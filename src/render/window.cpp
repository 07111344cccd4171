// Opening a GL 3.3 core window; see window.hpp.
#include "render/window.hpp"

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace wake::render {

namespace {

std::string glfw_error(const char* otherwise) {
    const char* why = nullptr;
    glfwGetError(&why);
    return why != nullptr ? why : otherwise;
}

}  // namespace

common::SetupResult<GLFWwindow*> open_gl_window(int width, int height, const char* title,
                                                bool visible) {
    if (glfwInit() != GLFW_TRUE) {
        return common::SetupError{"no display: " + glfw_error("glfwInit failed") +
                                      " (headless, run it under Xvfb: tests/render/xvfb.sh or "
                                      "xvfb-run)",
                                  common::SetupError::Kind::unreadable};
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    GLFWwindow* window = glfwCreateWindow(width, height, title, nullptr, nullptr);
    if (window == nullptr) {
        std::string why = "no OpenGL 3.3 core context: " + glfw_error("glfwCreateWindow failed");
        glfwTerminate();
        return common::SetupError{std::move(why), common::SetupError::Kind::unreadable};
    }
    glfwMakeContextCurrent(window);
    return window;
}

void close_gl_window(GLFWwindow* window) {
    if (window != nullptr) glfwDestroyWindow(window);
    glfwTerminate();
}

}  // namespace wake::render
