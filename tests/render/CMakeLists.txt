# Render tests (label render): a real GL 3.3 core context from Mesa's llvmpipe, each test on an
# X server of its own (xvfb.sh, run as the tests' emulator so that discovery and every test go
# through it), never skipped.
function(wake_render_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                               ${PROJECT_SOURCE_DIR}/tests/integration)
    target_compile_definitions(${name} PRIVATE WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               ${ARG_DEFINITIONS})
    wake_target_defaults(${name})
    set_target_properties(${name} PROPERTIES
        CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh)
    gtest_discover_tests(${name} PROPERTIES LABELS render TIMEOUT 120
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

wake_render_test(render_gl_test SOURCES gl_test.cpp LIBS wake::render)

# wake-view end to end against the real waked: ephemeral loopback ports, readiness lines,
# processes stopped by PID (tests/integration's harness).
wake_render_test(render_view_test SOURCES view_test.cpp
    LIBS wake::stream_client wake::raster wake::codec PkgConfig::STB
    DEFINITIONS WAKED_BIN="$<TARGET_FILE:waked>" WAKE_VIEW_BIN="$<TARGET_FILE:wake-view>"
                STB_IMAGE_IMPLEMENTATION)
add_dependencies(render_view_test waked wake-view)

# The model's wakes drawn: picture checks and the golden image (tests/render/golden/).
wake_render_test(render_scene_test SOURCES scene_test.cpp
    LIBS wake::render wake::model PkgConfig::STB DEFINITIONS STB_IMAGE_IMPLEMENTATION)

# Rewrites the golden images from this build (say why in the commit that changes one).
add_custom_target(regold-render
    COMMAND ${CMAKE_COMMAND} -E env WAKE_REGOLD=1 ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh
            $<TARGET_FILE:render_scene_test> --gtest_filter=RenderScene.*Golden*
    COMMAND ${CMAKE_COMMAND} -E env WAKE_REGOLD=1 ${CMAKE_CURRENT_SOURCE_DIR}/xvfb.sh
            $<TARGET_FILE:render_view_test> --gtest_filter=WakeView.*Golden*
    DEPENDS render_scene_test render_view_test VERBATIM)
