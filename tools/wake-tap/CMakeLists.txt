find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# wake-tap's JSON and picture, apart from its command line (tested in tests/unit/stream). A
# client of the stream like any other: the client library and the TCP client, no server, no
# model.
add_library(wake_tap_lib tap.cpp)
target_include_directories(wake_tap_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wake_tap_lib PUBLIC wake::client wake::raster
                      PRIVATE nlohmann_json::nlohmann_json)
wake_target_defaults(wake_tap_lib)

add_executable(wake-tap main.cpp)
target_link_libraries(wake-tap PRIVATE wake_tap_lib wake::stream_client wake::dds_client wake::common wake::version
                      CLI11::CLI11)
wake_target_defaults(wake-tap)
