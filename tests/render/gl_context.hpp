// A hidden window's GL 3.3 core context, current for a whole render test program (a GoogleTest
// environment): the render tests' one way to get a context (under tests/render/xvfb.sh).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "render/window.hpp"

namespace wake::render::testing {

class GlContext : public ::testing::Environment {
public:
    void SetUp() override {
        std::string why;
        window_ = open_gl_window(64, 64, "render test", false, why);
        ASSERT_NE(window_, nullptr) << why;
    }
    void TearDown() override { close_gl_window(window_); }

private:
    GLFWwindow* window_ = nullptr;
};

/// Every GL object a test makes must be gone before the environment's TearDown.
inline const ::testing::Environment* const gl_context =
    ::testing::AddGlobalTestEnvironment(new GlContext);

}  // namespace wake::render::testing
