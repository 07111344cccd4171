# wake: the networked ship-wake server.
# One library target per module under src/, with one-way dependencies:
#   model (pure) <- codec (pure) <- track (pure), ingest <- daemon -> stream; net (the TCP
#   listener) <- stream, daemon; config (TOML), raster (CPU pictures) and the tools beside
#   them (../shared/STYLE.md has the table). Each
#   target's include root holds its own module alone (cmake/WakeModule.cmake), so a module
#   includes only the headers of the modules it links.
cmake_minimum_required(VERSION 3.25)
project(wake VERSION 0.1.0 LANGUAGES CXX)

option(WAKE_WERROR "Treat compiler warnings as errors" OFF)
option(WAKE_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(WAKE_BUILD_TESTS "Build the test suite" ON)
option(WAKE_BUILD_BENCH "Build the benchmarks (not run by the test suite)" ON)
# wake-view and the daemon's own view: GLFW, libepoxy, GLM and Dear ImGui (tools/wake.sh
# installs them); off builds the server and its tools alone.
option(WAKE_BUILD_RENDER "Build the OpenGL viewer (wake-view) and the daemon's view" ON)
# The `fuzz` preset: libFuzzer targets (tests/fuzz) with clang, every library they link built
# with ASan, UBSan and coverage instrumentation. Their corpus replays are built without it too.
option(WAKE_BUILD_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(WAKE_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WAKE_BUILD_FUZZ needs clang (cmake --preset fuzz)")
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WakeWarnings)
include(WakeModule)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# The Modbus feed's master (src/ingest) and wake-bridge-sim's slave.
pkg_check_modules(MODBUS REQUIRED IMPORTED_TARGET libmodbus)

# Debian's libgeographiclib-dev ships a Find module outside CMake's default path; a plain
# library search is enough and works on both layouts.
find_path(GEOGRAPHICLIB_INCLUDE_DIR GeographicLib/LocalCartesian.hpp REQUIRED)
find_library(GEOGRAPHICLIB_LIBRARY NAMES GeographicLib REQUIRED)
add_library(GeographicLib::GeographicLib UNKNOWN IMPORTED)
set_target_properties(GeographicLib::GeographicLib PROPERTIES
    IMPORTED_LOCATION ${GEOGRAPHICLIB_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${GEOGRAPHICLIB_INCLUDE_DIR})

add_subdirectory(src/common)
add_subdirectory(src/metrics)
add_subdirectory(src/version)
add_subdirectory(src/uri)
add_subdirectory(src/model)
add_subdirectory(src/config)
add_subdirectory(src/raster)
add_subdirectory(src/codec)
add_subdirectory(src/track)
add_subdirectory(src/net)
add_subdirectory(src/stream)
add_subdirectory(src/ingest)
add_subdirectory(src/dds)
add_subdirectory(src/web)
add_subdirectory(src/daemon)
if(WAKE_BUILD_RENDER)
    add_subdirectory(src/render)
    add_subdirectory(tools/wake-view)
    # waked --view: the same renderer on the daemon's own ticks (the daemon's library itself
    # never includes GL; only its executable links the renderer).
    target_link_libraries(waked PRIVATE wake::render wake::view_output)
    target_compile_definitions(waked PRIVATE WAKE_HAVE_VIEW=1)
endif()
add_subdirectory(tools/wake-snapshot)
add_subdirectory(tools/wake-tap)
add_subdirectory(tools/wake-bridge-sim)
add_subdirectory(tools/wake-decode)
add_subdirectory(tools/wake-replay)
# Their man pages (help2man, from each one's --help and --version).
add_subdirectory(docs/man)

# The client libraries' promise, held at configure time once every target exists: nothing
# they link, directly or through another target's link interface, is the server, the model or
# GeographicLib (cmake/WakeLinkCheck.cmake).
include(WakeLinkCheck)
wake_forbid_links(wake_client wake_stream wake_stream_client wake_model wake_daemon
                  wake_daemon_core GeographicLib::GeographicLib)
wake_forbid_links(wake_stream_client wake_stream wake_model wake_daemon wake_daemon_core
                  GeographicLib::GeographicLib)
# The tracker's: observations in, vessel state out, with no sockets or stream below it
# (libprotobuf it links through the codec's ShipState decoder; its purity test keeps protobuf
# out of its includes).
wake_forbid_links(wake_track wake_ingest wake_stream wake_stream_client wake_client wake_daemon
                  wake_daemon_core)

# cmake --install, cpack -G DEB (tools/wake.sh package).
include(WakePackaging)

if(WAKE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(WAKE_BUILD_TESTS OR WAKE_BUILD_FUZZ)
    enable_testing()
    add_subdirectory(tests/fuzz)
endif()
if(WAKE_BUILD_BENCH)
    add_subdirectory(tests/bench)
endif()
