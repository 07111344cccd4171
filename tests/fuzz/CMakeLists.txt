# Fuzz targets: one per decoder or parser of outside bytes (tests/fuzz/README.md).
#
# Every target is built twice over the same LLVMFuzzerTestOneInput:
#   <name>_replay  always (gcc or clang, release or dev): replay_main.cpp runs it over the
#                  target's seed corpus and every crash ever found, as the CTest test
#                  Fuzz.<name>.Replay, label `fuzz`;
#   fuzz_<name>    with WAKE_BUILD_FUZZ (the `fuzz` preset, clang): linked with libFuzzer,
#                  for tools/wake.sh fuzz.
set(wake_fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
# Real captures of peers (../shared/corpora/README.md), read where they lie, never copied in.
set(wake_shared_corpora ${PROJECT_SOURCE_DIR}/../shared/corpora)

add_custom_target(wake_fuzz)

function(wake_fuzz_target name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;EXTRA_CORPORA" ${ARGN})
    add_executable(${name}_replay ${ARG_SOURCES} replay_main.cpp)
    target_link_libraries(${name}_replay PRIVATE ${ARG_LIBS})
    wake_target_defaults(${name}_replay)
    add_test(NAME Fuzz.${name}.Replay
             COMMAND ${name}_replay ${wake_fuzz_dir}/corpus/${name}
                     ${wake_fuzz_dir}/regressions/${name} ${ARG_EXTRA_CORPORA})
    set_tests_properties(Fuzz.${name}.Replay PROPERTIES LABELS fuzz TIMEOUT 120)
    if(WAKE_BUILD_FUZZ)
        add_executable(fuzz_${name} ${ARG_SOURCES})
        target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
        wake_target_defaults(fuzz_${name})
        target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
        add_dependencies(wake_fuzz fuzz_${name})
    endif()
endfunction()

wake_fuzz_target(codec_decoder SOURCES codec_decoder.cpp LIBS wake::codec
    EXTRA_CORPORA ${wake_shared_corpora}/gpsd/sample.aivdm ${wake_shared_corpora}/gpsd-daemon)
wake_fuzz_target(can_decoder SOURCES can_decoder.cpp LIBS wake::codec
    EXTRA_CORPORA ${wake_shared_corpora}/canboat)
wake_fuzz_target(ship_state_datagram SOURCES ship_state_datagram.cpp LIBS wake::codec wake::proto)
wake_fuzz_target(modbus_answer SOURCES modbus_answer.cpp LIBS wake::codec)
wake_fuzz_target(signalk_delta SOURCES signalk_delta.cpp LIBS wake::codec)
wake_fuzz_target(dis_pdu SOURCES dis_pdu.cpp LIBS wake::codec)
wake_fuzz_target(client_message SOURCES client_message.cpp LIBS wake::stream)
wake_fuzz_target(web_request SOURCES web_request.cpp LIBS wake_ws_engine)
wake_fuzz_target(server_message SOURCES server_message.cpp LIBS wake::stream)
wake_fuzz_target(http_request SOURCES http_request.cpp LIBS wake::daemon)
wake_fuzz_target(daemon_config SOURCES daemon_config.cpp LIBS wake_daemon_core
    EXTRA_CORPORA ${PROJECT_SOURCE_DIR}/config/waked.toml)
wake_fuzz_target(scenario SOURCES scenario.cpp LIBS wake::config
    EXTRA_CORPORA ${PROJECT_SOURCE_DIR}/config/scenarios)
