# Interoperability with a second DDS vendor (label `integration`): Cyclone DDS (Debian
# cyclonedds-dev, C API) reads and writes wake's topics beside Fast DDS, and rogue writers put
# bytes of other shapes under wake's type names. Cyclone's C types are generated from the same
# proto/wake/v1/wake.idl by its idlc at build time, final like the IDL's own annotations: an
# appendable type is XCDR2 on Cyclone's side, which Fast DDS 2.9's final XCDR1 types never match.
enable_language(C)
find_package(CycloneDDS REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

idlc_generate(TARGET wake_cyclone_types FILES ${PROJECT_SOURCE_DIR}/proto/wake/v1/wake.idl
              DEFAULT_EXTENSIBILITY final)
# A different struct under the name wake_msgs::msg::dds_::ShipState_ (rogue.idl): a binary of
# its own, its C names being those of the real type.
idlc_generate(TARGET wake_cyclone_rogue_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/rogue.idl
              DEFAULT_EXTENSIBILITY final)

# What the Cyclone tools share: joining a domain on loopback, the command line.
add_library(wake_cyclone_common STATIC cyclone_common.c)
target_include_directories(wake_cyclone_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wake_cyclone_common PUBLIC CycloneDDS::ddsc)
target_compile_options(wake_cyclone_common PRIVATE -Wall -Wextra -Wpedantic)

add_executable(wake-cyclone-tap cyclone_tap.c)
target_link_libraries(wake-cyclone-tap PRIVATE wake_cyclone_common wake_cyclone_types)
target_compile_options(wake-cyclone-tap PRIVATE -Wall -Wextra)

add_executable(wake-cyclone-pub cyclone_pub.c)
target_link_libraries(wake-cyclone-pub PRIVATE wake_cyclone_common wake_cyclone_types)
target_compile_options(wake-cyclone-pub PRIVATE -Wall -Wextra)

add_executable(wake-cyclone-rogue cyclone_rogue.c)
target_link_libraries(wake-cyclone-rogue PRIVATE wake_cyclone_common wake_cyclone_rogue_types)
target_compile_options(wake-cyclone-rogue PRIVATE -Wall -Wextra)

# The Fast DDS side of the comparison: the daemon's own participant and types, no DdsFeed.
add_executable(wake-dds-dump dds_dump.cpp)
target_link_libraries(wake-dds-dump PRIVATE wake::dds_client CLI11::CLI11)
wake_target_defaults(wake-dds-dump)

add_executable(dds_interop_test dds_interop_test.cpp)
target_link_libraries(dds_interop_test PRIVATE GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json wake::stream wake::codec)
target_include_directories(dds_interop_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/integration)
target_compile_definitions(dds_interop_test PRIVATE
    WAKED_BIN="$<TARGET_FILE:waked>" WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>"
    WAKE_TAP_BIN="$<TARGET_FILE:wake-tap>" WAKE_CYCLONE_TAP_BIN="$<TARGET_FILE:wake-cyclone-tap>"
    WAKE_CYCLONE_PUB_BIN="$<TARGET_FILE:wake-cyclone-pub>"
    WAKE_CYCLONE_ROGUE_BIN="$<TARGET_FILE:wake-cyclone-rogue>"
    WAKE_DDS_DUMP_BIN="$<TARGET_FILE:wake-dds-dump>" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wake_target_defaults(dds_interop_test)
add_dependencies(dds_interop_test waked wake-bridge-sim wake-tap wake-cyclone-tap
                 wake-cyclone-pub wake-cyclone-rogue wake-dds-dump)
gtest_discover_tests(dds_interop_test PROPERTIES LABELS integration TIMEOUT 180)
