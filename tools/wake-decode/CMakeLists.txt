# wake-decode: NMEA 0183 / AIS and candump logs to JSON lines (AIS as gpsdecode -j prints it,
# NMEA 2000 as canboat's analyzerjs does).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The log-to-JSON-lines decoder apart from the command line, for wake-decode and for any tool
# that prints the same lines. nlohmann_json only for its double formatter (json_writer.cpp).
add_library(wake_decode_json json_writer.cpp json_output.cpp log_decoder.cpp)
add_library(wake::decode_json ALIAS wake_decode_json)
target_include_directories(wake_decode_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wake_decode_json PUBLIC wake::codec PRIVATE nlohmann_json::nlohmann_json)
wake_target_defaults(wake_decode_json)

add_executable(wake-decode main.cpp)
target_link_libraries(wake-decode PRIVATE wake::decode_json wake::version CLI11::CLI11)
wake_target_defaults(wake-decode)

if(WAKE_BUILD_TESTS)
    # The root enables testing only after the tools are added; without this the tests below
    # would build but stay invisible to ctest.
    enable_testing()
    add_subdirectory(${PROJECT_SOURCE_DIR}/tests/unit/decode ${CMAKE_BINARY_DIR}/tests/unit/decode)
endif()
