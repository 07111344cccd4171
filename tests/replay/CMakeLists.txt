# The fleet replay tier: gpsd's real-device captures (../shared/corpora/gpsd-daemon) and
# canboat's NMEA 2000 captures (../shared/corpora/canboat), never copied here, through the whole
# daemon (sent as datagrams, or read by its own file: and candump: sources), the fleet waked then tracks against the golden .chk
# beside each reference in gpsd-daemon/ (label `replay`), and that fleet against gpsd's own
# output for the same log (label `conformance`). `cmake --build <dir> --target regold-replay`
# rewrites the goldens; the commit says why one changed. docs/replay.md has the details.
# (The wake-decode goldens of tests/replay/nmea0183 are registered in tests/unit/codec.) The
# model's own goldens, which need no corpus, are in model/; regold-replay rewrites them too.
find_package(nlohmann_json 3 REQUIRED)

set(replay_corpora_dir ${PROJECT_SOURCE_DIR}/../shared/corpora)
set(replay_references
    ${CMAKE_CURRENT_SOURCE_DIR}/gpsd-daemon/saab-r4.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/gpsd-daemon/nmea-rtk.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/gpsd-daemon/motorola-t805.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/gpsd-daemon/ais-raw-messages.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/gpsd-daemon/saab-r4-file.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/canboat/candumpSample1.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/canboat/candumpSample2.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/canboat/candumpSample3.ref
    ${CMAKE_CURRENT_SOURCE_DIR}/nmea0183/bc-5.11-fleet.ref)

add_library(wake_fleet_replay STATIC fleet_replay.cpp)
target_include_directories(wake_fleet_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/tests/integration)
target_link_libraries(wake_fleet_replay PUBLIC wake::stream wake::codec)
wake_target_defaults(wake_fleet_replay)

add_executable(wake-fleet-replay fleet_replay_main.cpp)
target_link_libraries(wake-fleet-replay PRIVATE wake_fleet_replay)
wake_target_defaults(wake-fleet-replay)
add_dependencies(wake-fleet-replay waked)

set(regold_commands)
foreach(ref ${replay_references})
    get_filename_component(name ${ref} NAME_WLE)
    get_filename_component(dir ${ref} DIRECTORY)
    set(args --waked $<TARGET_FILE:waked> --corpora ${replay_corpora_dir} ${ref})
    add_test(NAME FleetReplay.${name}
             COMMAND wake-fleet-replay ${args} --golden ${dir}/${name}.log.chk)
    set_tests_properties(FleetReplay.${name} PROPERTIES LABELS replay TIMEOUT 60
                         SKIP_RETURN_CODE 77)
    list(APPEND regold_commands COMMAND wake-fleet-replay ${args} --regold ${dir}/${name}.log.chk)
endforeach()
add_custom_target(regold-replay ${regold_commands} DEPENDS wake-fleet-replay waked VERBATIM)

add_subdirectory(model)
add_dependencies(regold-replay regold-model)

add_executable(gpsd_fleet_cross_check_test gpsd_fleet_cross_check_test.cpp)
target_link_libraries(gpsd_fleet_cross_check_test PRIVATE wake_fleet_replay wake::track GTest::gtest
                      GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(gpsd_fleet_cross_check_test PRIVATE
    WAKED_BIN="$<TARGET_FILE:waked>" WAKE_CORPORA_DIR="${replay_corpora_dir}"
    WAKE_REPLAY_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
wake_target_defaults(gpsd_fleet_cross_check_test)
add_dependencies(gpsd_fleet_cross_check_test waked)
gtest_discover_tests(gpsd_fleet_cross_check_test PROPERTIES LABELS conformance TIMEOUT 60)

# wake-replay: its parts, and the tool playing a log to waked over UDP (its CAN paths: tests/vcan).
add_executable(wake_replay_test wake_replay_test.cpp)
target_link_libraries(wake_replay_test PRIVATE wake_fleet_replay wake_replay_lib GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(wake_replay_test PRIVATE
    WAKED_BIN="$<TARGET_FILE:waked>" WAKE_REPLAY_BIN="$<TARGET_FILE:wake-replay>"
    WAKE_DECODE_BIN="$<TARGET_FILE:wake-decode>"
    WAKE_CORPORA_DIR="${replay_corpora_dir}" WAKE_REPLAY_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
wake_target_defaults(wake_replay_test)
add_dependencies(wake_replay_test waked wake-replay wake-decode)
gtest_discover_tests(wake_replay_test PROPERTIES LABELS replay TIMEOUT 120)
