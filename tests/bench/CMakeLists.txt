# Benchmarks: separate programs that print figures (docs/performance.md); never run by `test`.
find_package(benchmark REQUIRED)
add_executable(wake-bench-model model_bench.cpp)
target_link_libraries(wake-bench-model PRIVATE wake::model wake_daemon_core benchmark::benchmark)
wake_target_defaults(wake-bench-model)

# Decoders beside gpsd's gpsdecode (Debian's gpsd-clients) and canboat's analyzerjs (installed
# by tools/wake.sh into build/npm), each run as a child process.
find_package(CLI11 REQUIRED)
set(WAKE_CANBOATJS_ANALYZER ${PROJECT_SOURCE_DIR}/build/npm/node_modules/.bin/analyzerjs
    CACHE FILEPATH "canboatjs's analyzerjs, the NMEA 2000 conformance oracle")
add_executable(wake-bench-decode decode_bench.cpp)
target_link_libraries(wake-bench-decode PRIVATE wake::codec CLI11::CLI11)
target_compile_definitions(wake-bench-decode PRIVATE WAKE_DECODE_BIN="$<TARGET_FILE:wake-decode>"
                           WAKE_REPLAY_BIN="$<TARGET_FILE:wake-replay>"
                           WAKE_CANBOATJS_ANALYZER="${WAKE_CANBOATJS_ANALYZER}")
add_dependencies(wake-bench-decode wake-decode wake-replay)
wake_target_defaults(wake-bench-decode)

# DIS PDUs and Signal K deltas decoded on one core; beside open-dis and signalk-server in
# dis_signalk_peers.sh.
add_executable(wake-bench-dis-signalk dis_signalk_bench.cpp)
target_link_libraries(wake-bench-dis-signalk PRIVATE wake::codec CLI11::CLI11)
wake_target_defaults(wake-bench-dis-signalk)

# Datagram in to first particle frame out, through the real waked.
add_executable(wake-bench-latency latency_bench.cpp)
target_link_libraries(wake-bench-latency PRIVATE wake::stream wake::codec CLI11::CLI11)
target_include_directories(wake-bench-latency PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(wake-bench-latency PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
add_dependencies(wake-bench-latency waked)
wake_target_defaults(wake-bench-latency)

# Fleet fill time under a flood of new MMSIs, through the real waked.
add_executable(wake-bench-flood flood_bench.cpp)
target_link_libraries(wake-bench-flood PRIVATE wake::stream wake::codec CLI11::CLI11)
target_include_directories(wake-bench-flood PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(wake-bench-flood PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
add_dependencies(wake-bench-flood waked)
wake_target_defaults(wake-bench-flood)

# What births clients that re-subscribe every few milliseconds cost the real waked.
add_executable(wake-bench-resubscribe resubscribe_bench.cpp)
target_link_libraries(wake-bench-resubscribe PRIVATE wake::stream wake::codec CLI11::CLI11)
target_include_directories(wake-bench-resubscribe PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(wake-bench-resubscribe PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
add_dependencies(wake-bench-resubscribe waked)
wake_target_defaults(wake-bench-resubscribe)

# Stream bytes per particle for each encoding, on a real fleet.
add_executable(wake-bench-stream-size stream_size_bench.cpp)
target_link_libraries(wake-bench-stream-size PRIVATE wake::stream)
wake_target_defaults(wake-bench-stream-size)

# waked end to end with a thousand moving AIS vessels and its clients.
add_executable(wake-bench-fleet fleet_bench.cpp)
target_link_libraries(wake-bench-fleet PRIVATE wake::stream wake::codec CLI11::CLI11)
target_include_directories(wake-bench-fleet PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(wake-bench-fleet PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(wake-bench-fleet waked)
wake_target_defaults(wake-bench-fleet)

# Modbus polling: the daemon's master against wake-bridge-sim over loopback TCP and over a socat
# pty pair, and waked's tick with 16 pollers and with a hung slave. wake_bridge_sim_lib for its
# headers' directory: modbus_server.hpp's client limit (the server itself is not linked).
find_program(WAKE_SOCAT socat)
add_executable(wake-bench-modbus modbus_bench.cpp)
target_link_libraries(wake-bench-modbus PRIVATE wake::ingest wake::config wake_bridge_sim_lib
                      CLI11::CLI11)
target_include_directories(wake-bench-modbus PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(wake-bench-modbus PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_SOCAT="${WAKE_SOCAT}"
    WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(wake-bench-modbus waked wake-bridge-sim)
wake_target_defaults(wake-bench-modbus)

# The viewer's sprite pass beside a bare point draw (run under tests/render/xvfb.sh headless).
if(TARGET wake_render)
    add_executable(wake-bench-view view_bench.cpp)
    target_link_libraries(wake-bench-view PRIVATE wake::render CLI11::CLI11)
    wake_target_defaults(wake-bench-view)
endif()

# DDS distribution against the TCP births stream: fan-out cost, latency, failover, through the
# real waked.
add_executable(wake-bench-dds dds_bench.cpp)
target_link_libraries(wake-bench-dds PRIVATE wake::dds_client wake::stream wake::codec CLI11::CLI11)
target_include_directories(wake-bench-dds PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(wake-bench-dds PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
add_dependencies(wake-bench-dds waked)
wake_target_defaults(wake-bench-dds)

# What browser clients of the web port cost waked, beside TCP clients (docs/performance.md,
# "The web port").
if(TARGET wake_test_ws_client)
add_executable(wake-bench-web web_bench.cpp)
target_link_libraries(wake-bench-web PRIVATE wake_test_ws_client wake::stream wake::codec
                      CLI11::CLI11)
target_include_directories(wake-bench-web PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration
                           ${PROJECT_SOURCE_DIR}/tests/web)
target_compile_definitions(wake-bench-web PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
add_dependencies(wake-bench-web waked)
wake_target_defaults(wake-bench-web)
endif()
