# Conformance (label `conformance`): wake-decode against gpsd's gpsdecode (Debian package
# gpsd-clients) and gpsd's golden output, over gpsd's AIS corpus in ../shared/corpora/gpsd.
find_package(nlohmann_json 3 REQUIRED)
add_executable(gpsd_conformance_test gpsd_conformance_test.cpp)
target_link_libraries(gpsd_conformance_test PRIVATE wake::codec GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(gpsd_conformance_test PRIVATE
    WAKE_DECODE_BIN="$<TARGET_FILE:wake-decode>"
    WAKE_GPSD_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpora/gpsd")
target_include_directories(gpsd_conformance_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/codec)
wake_target_defaults(gpsd_conformance_test)
add_dependencies(gpsd_conformance_test wake-decode)
gtest_discover_tests(gpsd_conformance_test PROPERTIES LABELS conformance TIMEOUT 120)

# The NMEA 2000 decoder against canboat's own, @canboat/canboatjs (analyzerjs), which
# tools/wake.sh installs from the npm registry into build/npm; over canboat's candump captures.
set(WAKE_CANBOATJS_ANALYZER ${PROJECT_SOURCE_DIR}/build/npm/node_modules/.bin/analyzerjs
    CACHE FILEPATH "canboatjs's analyzerjs, the NMEA 2000 conformance oracle")
add_executable(canboat_conformance_test canboat_conformance_test.cpp)
target_link_libraries(canboat_conformance_test PRIVATE wake::codec GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(canboat_conformance_test PRIVATE
    WAKE_CANBOATJS_ANALYZER="${WAKE_CANBOATJS_ANALYZER}"
    WAKE_DECODE_BIN="$<TARGET_FILE:wake-decode>"
    WAKE_CANBOAT_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpora/canboat")
wake_target_defaults(canboat_conformance_test)
add_dependencies(canboat_conformance_test wake-decode)
gtest_discover_tests(canboat_conformance_test PROPERTIES LABELS conformance TIMEOUT 300)
