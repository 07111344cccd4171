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
