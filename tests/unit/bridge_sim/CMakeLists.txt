# Unit tests of tools/wake-bridge-sim: its output read back by an independent reader
# (tests/support/sentence_reader.hpp; the NMEA 2000 frames by the codec's decoder, the Modbus
# registers by the codec's map reader), fault injection, the RTU replies it builds itself, and
# one loopback UDP run. The encoders it drives are the codec's, tested in tests/unit/codec. Added from
# tools/wake-bridge-sim/CMakeLists.txt, so it exists exactly when the tool does.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(bridge_sim_test
    bridge_sim_can_test.cpp
    bridge_sim_test.cpp
    faults_test.cpp
    modbus_faults_test.cpp
    modbus_image_test.cpp
    modbus_rtu_frame_test.cpp)
target_include_directories(bridge_sim_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bridge_sim_test PRIVATE wake_bridge_sim_lib wake::codec wake::config
                      wake::proto GTest::gtest GTest::gtest_main)
target_compile_definitions(bridge_sim_test PRIVATE WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wake_target_defaults(bridge_sim_test)
gtest_discover_tests(bridge_sim_test PROPERTIES LABELS unit TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Conformance: the NMEA 2000 output as canboat's own decoder, @canboat/canboatjs (analyzerjs),
# reads it; tools/wake.sh installs it from the npm registry into build/npm. The same cache entry
# as tests/conformance's (which is read after this directory on a first configure).
find_package(nlohmann_json 3 REQUIRED)
set(WAKE_CANBOATJS_ANALYZER ${PROJECT_SOURCE_DIR}/build/npm/node_modules/.bin/analyzerjs
    CACHE FILEPATH "canboatjs's analyzerjs, the NMEA 2000 conformance oracle")
add_executable(bridge_sim_canboat_test bridge_sim_canboat_test.cpp)
target_include_directories(bridge_sim_canboat_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bridge_sim_canboat_test PRIVATE wake_bridge_sim_lib wake::codec wake::config
                      GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(bridge_sim_canboat_test PRIVATE
    WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WAKE_CANBOATJS_ANALYZER="${WAKE_CANBOATJS_ANALYZER}")
wake_target_defaults(bridge_sim_canboat_test)
gtest_discover_tests(bridge_sim_canboat_test PROPERTIES LABELS conformance TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
