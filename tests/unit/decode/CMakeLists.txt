# Unit tests of tools/wake-decode's library (wake::decode_json): the JSON writer against what
# nlohmann::json printed before, and LogDecoder line by line. Added from
# tools/wake-decode/CMakeLists.txt, so it exists exactly when the tool does.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(GoogleTest)

add_executable(decode_json_test json_writer_test.cpp log_decoder_test.cpp)
target_link_libraries(decode_json_test PRIVATE wake::decode_json nlohmann_json::nlohmann_json
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(decode_json_test PRIVATE WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wake_target_defaults(decode_json_test)
gtest_discover_tests(decode_json_test PROPERTIES LABELS unit TIMEOUT 120
                     WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
