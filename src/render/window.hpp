// A GLFW window with an OpenGL 3.3 core context, made current: what wake-view, the render
// tests and the viewer's benchmark each open (hidden where nothing is to be shown).
#pragma once

#include <string>

#include "common/setup_error.hpp"

struct GLFWwindow;

namespace wake::render {

/// Initialises GLFW if needed and opens the window, or says why not (no display, no 3.3 core
/// context). Close it with close_gl_window.
[[nodiscard]] common::SetupResult<GLFWwindow*> open_gl_window(int width, int height,
                                                              const char* title, bool visible);
/// Destroys the window and ends GLFW.
void close_gl_window(GLFWwindow* window);

}  // namespace wake::render
