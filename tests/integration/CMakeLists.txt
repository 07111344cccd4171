# Integration tests: the real binaries, label `integration`.
find_package(nlohmann_json 3 REQUIRED)
add_executable(snapshot_test snapshot_test.cpp)
target_link_libraries(snapshot_test PRIVATE GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json PkgConfig::STB)
target_compile_definitions(snapshot_test PRIVATE
    WAKE_SNAPSHOT_BIN="$<TARGET_FILE:wake-snapshot>" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
wake_target_defaults(snapshot_test)
add_dependencies(snapshot_test wake-snapshot)
gtest_discover_tests(snapshot_test PROPERTIES LABELS integration TIMEOUT 300)

add_executable(waked_test waked_test.cpp)
target_link_libraries(waked_test PRIVATE GTest::gtest GTest::gtest_main wake::stream
                      wake::codec wake::config wake_bridge_sim_lib)
target_compile_definitions(waked_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_TAP_BIN="$<TARGET_FILE:wake-tap>"
    WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(waked_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(waked_test)
add_dependencies(waked_test waked wake-bridge-sim wake-tap)
gtest_discover_tests(waked_test PROPERTIES LABELS integration TIMEOUT 120)

# DDS: waked's dds:// output and source, the client library's feed, standby and shards.
add_executable(dds_test dds_test.cpp)
target_link_libraries(dds_test PRIVATE GTest::gtest GTest::gtest_main wake::dds_client
                      wake::stream_client wake::codec)
target_compile_definitions(dds_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(dds_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(dds_test)
add_dependencies(dds_test waked wake-bridge-sim)
gtest_discover_tests(dds_test PROPERTIES LABELS integration TIMEOUT 120)

# A flood of 20,000 MMSIs: the codec's AIS writer makes it.
add_executable(waked_flood_test flood_test.cpp)
target_link_libraries(waked_flood_test PRIVATE GTest::gtest GTest::gtest_main wake::stream
                      wake::codec)
target_compile_definitions(waked_flood_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
wake_target_defaults(waked_flood_test)
add_dependencies(waked_flood_test waked)
gtest_discover_tests(waked_flood_test PROPERTIES LABELS integration TIMEOUT 120)

add_test(NAME Waked.JoinsAMulticastGroupInANetworkNamespace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multicast_test.sh $<TARGET_FILE:waked>
                 $<TARGET_FILE:wake-bridge-sim> $<TARGET_FILE:wake-tap> ${PROJECT_SOURCE_DIR})
set_tests_properties(Waked.JoinsAMulticastGroupInANetworkNamespace PROPERTIES
                     LABELS integration TIMEOUT 60)

# DIS as exercises reach it: broadcast on a veth LAN and multicast, in a network namespace.
add_test(NAME Waked.DisBroadcastAndMulticastInANetworkNamespace
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dis_netns_test.sh $<TARGET_FILE:waked>
                 $<TARGET_FILE:wake-bridge-sim> $<TARGET_FILE:wake-tap> ${PROJECT_SOURCE_DIR})
set_tests_properties(Waked.DisBroadcastAndMulticastInANetworkNamespace PROPERTIES
                     LABELS integration TIMEOUT 60)

# waked's DDS output read from another network namespace over a veth pair, births by multicast.
add_test(NAME Waked.DdsAcrossNetworkNamespaces
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dds_netns_test.sh $<TARGET_FILE:waked>
                 $<TARGET_FILE:wake-bridge-sim> $<TARGET_FILE:wake-tap> ${PROJECT_SOURCE_DIR})
set_tests_properties(Waked.DdsAcrossNetworkNamespaces PROPERTIES LABELS integration TIMEOUT 120)

# socat's pty pairs: the RTU tests' serial line.
find_program(WAKE_SOCAT socat)

# The Modbus feed against peers nobody here wrote (pymodbus's server; Debian python3-pymodbus).
add_executable(waked_modbus_test modbus_test.cpp)
target_link_libraries(waked_modbus_test PRIVATE GTest::gtest GTest::gtest_main wake::stream
                      wake::codec)
target_compile_definitions(waked_modbus_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_SOCAT="${WAKE_SOCAT}"
    WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(waked_modbus_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(waked_modbus_test)
add_dependencies(waked_modbus_test waked wake-bridge-sim)
gtest_discover_tests(waked_modbus_test PROPERTIES LABELS integration TIMEOUT 120)

# The DIS feed against open-dis (npm, installed by tools/wake.sh into build/npm-peers) and
# wake-bridge-sim --dis.
find_program(WAKE_NODE node)
if(NOT WAKE_NODE)
    set(WAKE_NODE node)  # the tests then say that they find no node
endif()
set(WAKE_NPM_PEERS ${PROJECT_SOURCE_DIR}/build/npm-peers)
find_package(nlohmann_json REQUIRED)
add_executable(waked_dis_test dis_test.cpp)
target_link_libraries(waked_dis_test PRIVATE GTest::gtest GTest::gtest_main wake::stream
                      wake::codec nlohmann_json::nlohmann_json)
target_compile_definitions(waked_dis_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_NODE="${WAKE_NODE}"
    WAKE_NPM_PEERS="${WAKE_NPM_PEERS}" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(waked_dis_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(waked_dis_test)
add_dependencies(waked_dis_test waked wake-bridge-sim)
gtest_discover_tests(waked_dis_test PROPERTIES LABELS integration TIMEOUT 120)

# The signalk:// source against a hostile Signal K server (tests/interop/signalk/hostile_server.mjs,
# node with the ws package of the peers' prefix): bad deltas, a 100 MB message, broken HTTP.
add_executable(waked_signalk_hostile_test signalk_hostile_test.cpp)
target_link_libraries(waked_signalk_hostile_test PRIVATE GTest::gtest GTest::gtest_main
                      wake::stream wake::codec nlohmann_json::nlohmann_json)
target_compile_definitions(waked_signalk_hostile_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_NODE="${WAKE_NODE}" WAKE_NPM_PEERS="${WAKE_NPM_PEERS}"
    WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(waked_signalk_hostile_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(waked_signalk_hostile_test)
add_dependencies(waked_signalk_hostile_test waked)
gtest_discover_tests(waked_signalk_hostile_test PROPERTIES LABELS integration TIMEOUT 120)

# The Signal K feed against signalk-server (npm, build/npm-peers), beside a udp:// waked fed the
# same datagrams.
add_executable(waked_signalk_test signalk_test.cpp)
target_link_libraries(waked_signalk_test PRIVATE GTest::gtest GTest::gtest_main wake::stream
                      wake::codec)
target_compile_definitions(waked_signalk_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_NODE="${WAKE_NODE}"
    WAKE_NPM_PEERS="${WAKE_NPM_PEERS}" WAKE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(waked_signalk_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
wake_target_defaults(waked_signalk_test)
add_dependencies(waked_signalk_test waked wake-bridge-sim)
gtest_discover_tests(waked_signalk_test PROPERTIES LABELS integration TIMEOUT 180)

# wake-bridge-sim as a Modbus gateway, read by mbpoll over loopback TCP and over a socat pty pair
# (tools/wake.sh installs both; a missing one fails the test, it does not skip it).
find_program(WAKE_MBPOLL mbpoll)
add_executable(bridge_sim_modbus_test bridge_sim_modbus_test.cpp)
# wake_bridge_sim_lib for the fault injector alone: a seed's draws, to pick one (it links no
# libmodbus).
target_link_libraries(bridge_sim_modbus_test PRIVATE GTest::gtest GTest::gtest_main
                      wake_bridge_sim_lib)
target_compile_definitions(bridge_sim_modbus_test PRIVATE
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>" WAKE_MBPOLL="${WAKE_MBPOLL}"
    WAKE_SOCAT="${WAKE_SOCAT}")
wake_target_defaults(bridge_sim_modbus_test)
add_dependencies(bridge_sim_modbus_test wake-bridge-sim)
gtest_discover_tests(bridge_sim_modbus_test PROPERTIES LABELS integration TIMEOUT 120)

# Every executable's --version and --help (wake-view's where it is built).
add_executable(version_option_test version_option_test.cpp)
target_link_libraries(version_option_test PRIVATE GTest::gtest GTest::gtest_main wake::version)
target_compile_definitions(version_option_test PRIVATE WAKE_PROJECT_VERSION="${PROJECT_VERSION}"
    WAKED_BIN="$<TARGET_FILE:waked>" WAKE_TAP_BIN="$<TARGET_FILE:wake-tap>"
    WAKE_DECODE_BIN="$<TARGET_FILE:wake-decode>" WAKE_REPLAY_BIN="$<TARGET_FILE:wake-replay>"
    WAKE_BRIDGE_SIM_BIN="$<TARGET_FILE:wake-bridge-sim>"
    WAKE_SNAPSHOT_BIN="$<TARGET_FILE:wake-snapshot>")
add_dependencies(version_option_test waked wake-tap wake-decode wake-replay wake-bridge-sim
                 wake-snapshot)
if(TARGET wake-view)
    target_compile_definitions(version_option_test PRIVATE WAKE_VIEW_BIN="$<TARGET_FILE:wake-view>")
    add_dependencies(version_option_test wake-view)
endif()
wake_target_defaults(version_option_test)
gtest_discover_tests(version_option_test PROPERTIES LABELS integration TIMEOUT 60)

# wake-view's refusals of a recording it cannot play, where it is built (no display needed).
if(TARGET wake-view)
    add_executable(view_recording_test view_recording_test.cpp)
    target_link_libraries(view_recording_test PRIVATE GTest::gtest GTest::gtest_main)
    target_compile_definitions(view_recording_test PRIVATE
                               WAKE_VIEW_BIN="$<TARGET_FILE:wake-view>")
    wake_target_defaults(view_recording_test)
    add_dependencies(view_recording_test wake-view)
    gtest_discover_tests(view_recording_test PROPERTIES LABELS integration TIMEOUT 60)
endif()

# The man pages help2man made (docs/man), where it was found: each one rendered by man -l and
# groff without a warning, with the sections its .h2m adds.
if(WAKE_HELP2MAN AND NOT CMAKE_CROSSCOMPILING)
    # wake_man_page_test(<name> <section> [section=TITLE | text=TEXT]...)
    function(wake_man_page_test name section)
        add_test(NAME ManPage.${name}
                 COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/man_page_test.sh
                         ${PROJECT_BINARY_DIR}/man/${name}.${section} ${name} ${section}
                         ${PROJECT_VERSION} ${ARGN})
        set_tests_properties(ManPage.${name} PROPERTIES LABELS integration TIMEOUT 60)
    endfunction()
    wake_man_page_test(waked 8 section=FILES section=SIGNALS section=EXAMPLES "section=SEE ALSO"
                       text=/etc/wake/waked.toml text=/etc/wake/vessel-classes.toml
                       text=/etc/wake/modbus/default.toml text=SIGHUP text=SIGTERM)
    set(_wake_tools wake-tap wake-decode wake-replay wake-bridge-sim wake-snapshot)
    if(TARGET wake-view)
        list(APPEND _wake_tools wake-view)
    endif()
    foreach(tool IN LISTS _wake_tools)
        wake_man_page_test(${tool} 1 section=EXAMPLES "section=SEE ALSO" "text=waked(8)")
    endforeach()
endif()

# waked under systemd without systemd: this test plays the service manager (NOTIFY_SOCKET, a
# JOURNAL_STREAM naming the stderr it gives).
add_executable(waked_service_test service_test.cpp)
target_link_libraries(waked_service_test PRIVATE GTest::gtest GTest::gtest_main wake::codec)
target_compile_definitions(waked_service_test PRIVATE WAKED_BIN="$<TARGET_FILE:waked>")
wake_target_defaults(waked_service_test)
add_dependencies(waked_service_test waked)
gtest_discover_tests(waked_service_test PROPERTIES LABELS integration TIMEOUT 60)

# packaging/systemd/waked.service checked offline by systemd-analyze: verify (nothing said),
# security (exposure at most 2.0), and every system call waked makes under strace within its
# SystemCallFilter=. Exit status 77: no systemd-analyze here, which is skipped.
foreach(mode verify security syscalls)
    add_test(NAME Systemd.Unit.${mode}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/systemd_unit_test.sh ${mode}
                     ${PROJECT_SOURCE_DIR}/packaging/systemd/waked.service $<TARGET_FILE:waked>
                     $<TARGET_FILE:wake-tap>)
    set_tests_properties(Systemd.Unit.${mode} PROPERTIES LABELS integration TIMEOUT 60
                         SKIP_RETURN_CODE 77)
endforeach()
