// A hidden window's GL 3.3 core context, current for a whole render test program (a GoogleTest
// environment): the render tests' one way to get a context (under tests/render/xvfb.sh).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "render/window.hpp"

namespace wake::render::testing {

class GlContext : public ::testing::Environment {
public:
    void SetUp() override {
        const common::SetupResult<GLFWwindow*> opened =
            open_gl_window(64, 64, "render test", false);
        ASSERT_TRUE(opened) << opened.error().message;
        window_ = *opened;
    }
    // The window goes; GLFW stays initialised until the process exits: glfwTerminate unloads
    // Mesa's driver, which leaves 112 bytes behind that LeakSanitizer (the dev preset) then
    // reports from an unknown module. Everything the tests themselves allocate is checked.
    void TearDown() override {
        if (window_ != nullptr) glfwDestroyWindow(window_);
    }

private:
    GLFWwindow* window_ = nullptr;
};

/// Every GL object a test makes must be gone before the environment's TearDown.
inline const ::testing::Environment* const gl_context =
    ::testing::AddGlobalTestEnvironment(new GlContext);

}  // namespace wake::render::testing
