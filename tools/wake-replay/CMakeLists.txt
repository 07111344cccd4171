# wake-replay: candump logs onto SocketCAN, NMEA logs onto UDP, a bus recorded, a log decoded.
# Its parts that need no socket live in a library for the unit tests (tests/unit/replay).
find_package(CLI11 REQUIRED)

add_library(wake_replay_lib replay.cpp)
target_include_directories(wake_replay_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wake_replay_lib PUBLIC wake::codec PRIVATE wake::ingest)
wake_target_defaults(wake_replay_lib)

add_executable(wake-replay main.cpp)
target_link_libraries(wake-replay PRIVATE wake_replay_lib wake::ingest wake::codec wake::decode_json wake::common
                      wake::version CLI11::CLI11)
wake_target_defaults(wake-replay)
