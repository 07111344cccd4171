# The CAN tests (label `vcan`): waked's can:// source, wake-replay and can-utils on virtual CAN
# interfaces. run.sh gives them vcan0: in a network namespace of their own where this kernel
# has CAN, otherwise in tools/vcan-vm's VM (Debian's kernel under qemu), where each test binary
# runs whole in one boot.
add_executable(vcan_test vcan_test.cpp)
target_link_libraries(vcan_test PRIVATE wake_fleet_replay wake::ingest wake::codec wake::stream
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(vcan_test PRIVATE
    WAKED_BIN="$<TARGET_FILE:waked>" WAKE_REPLAY_BIN="$<TARGET_FILE:wake-replay>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WAKE_CORPORA_DIR="${PROJECT_SOURCE_DIR}/../shared/corpora"
    WAKE_REPLAY_DIR="${PROJECT_SOURCE_DIR}/tests/replay")
wake_target_defaults(vcan_test)
add_dependencies(vcan_test waked wake-replay wake-bridge-sim)
add_test(NAME Vcan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:vcan_test>)
# Alone: the emulated VM takes both cores, and the tests' own timing should not share them.
set_tests_properties(Vcan PROPERTIES LABELS vcan TIMEOUT 900 RUN_SERIAL TRUE)
