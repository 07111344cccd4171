// A GLFW window with an OpenGL 3.3 core context, made current: what wake-view, the render
// tests and the viewer's benchmark each open (hidden where nothing is to be shown).
#pragma once

#include <string>

struct GLFWwindow;

namespace wake::render {

/// Initialises GLFW if needed and opens the window; nullptr with the reason in `why` (no
/// display, no 3.3 core context). Close it with close_gl_window.
[[nodiscard]] GLFWwindow* open_gl_window(int width, int height, const char* title, bool visible,
                                         std::string& why);
/// Destroys the window and ends GLFW.
void close_gl_window(GLFWwindow* window);

}  // namespace wake::render
