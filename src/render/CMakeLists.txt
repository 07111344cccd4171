# wake::render: the OpenGL renderer that wake-view and the daemon's own view share (GLFW for
# windows, libepoxy for GL 3.3 core, GLM for the maths, Dear ImGui for the HUD). Its pure part,
# the births feed (births stream → the fleet and the particles to upload), is a library of its
# own so that it is tested without a GL context.
add_library(wake_render_feed births_feed.cpp)
add_library(wake::render_feed ALIAS wake_render_feed)
wake_module_include_root(wake_render_feed render)
target_link_libraries(wake_render_feed PUBLIC wake::client)
wake_target_defaults(wake_render_feed)

pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glm REQUIRED CONFIG)

add_library(wake_render gl.cpp particle_buffer.cpp camera.cpp renderer.cpp hud.cpp window.cpp
            viewer.cpp)
add_library(wake::render ALIAS wake_render)
wake_module_include_root(wake_render render)
target_link_libraries(wake_render
    PUBLIC wake::render_feed wake::raster PkgConfig::EPOXY PkgConfig::GLFW PkgConfig::IMGUI
           glm::glm)
wake_target_defaults(wake_render)

# The daemon's own view as one of its outputs (view:), linked by waked alone.
add_library(wake_view_output view_output.cpp)
add_library(wake::view_output ALIAS wake_view_output)
wake_module_include_root(wake_view_output render)
target_link_libraries(wake_view_output PUBLIC wake::render wake::stream)
wake_target_defaults(wake_view_output)
