# Render tests (label render): a real GL 3.3 core context from Mesa's llvmpipe, each test on an
# X server of its own (xvfb.sh, run as the tests' emulator so that discovery and every test go
# through it), never skipped.
add_executable(render_gl_test gl_test.cpp)
target_link_libraries(render_gl_test PRIVATE wake::render GTest::gtest GTest::gtest_main)
target_include_directories(render_gl_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(render_gl_test)
set_target_properties(render_gl_test PROPERTIES
    CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh)
gtest_discover_tests(render_gl_test PROPERTIES LABELS render TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# wake-view end to end against the real waked: ephemeral loopback ports, readiness lines,
# processes stopped by PID (tests/integration's harness).
add_executable(render_view_test view_test.cpp)
target_link_libraries(render_view_test PRIVATE wake::stream_client wake::raster PkgConfig::STB
                      GTest::gtest GTest::gtest_main)
target_include_directories(render_view_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                           ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(render_view_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
                           WAKE_VIEW_BIN="$<TARGET_FILE:wake-view>" STB_IMAGE_IMPLEMENTATION
                           WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wake_target_defaults(render_view_test)
add_dependencies(render_view_test waked wake-view)
set_target_properties(render_view_test PROPERTIES
    CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh)
gtest_discover_tests(render_view_test PROPERTIES LABELS render TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The model's wakes drawn: picture checks and the golden image (tests/render/golden/).
add_executable(render_scene_test scene_test.cpp)
target_link_libraries(render_scene_test PRIVATE wake::render wake::model PkgConfig::STB
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(render_scene_test PRIVATE WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           STB_IMAGE_IMPLEMENTATION)
wake_target_defaults(render_scene_test)
set_target_properties(render_scene_test PROPERTIES
    CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh)
gtest_discover_tests(render_scene_test PROPERTIES LABELS render TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# Rewrites the golden image from this build (say why in the commit that changes it).
add_custom_target(regold-render
    COMMAND ${CMAKE_COMMAND} -E env WAKE_REGOLD=1 ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh
            $<TARGET_FILE:render_scene_test> --gtest_filter=RenderScene.*Golden*
    COMMAND ${CMAKE_COMMAND} -E env WAKE_REGOLD=1 ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh
            $<TARGET_FILE:render_view_test> --gtest_filter=WakeView.*Golden*
    DEPENDS render_scene_test render_view_test VERBATIM)
