# Unit tests of wake::codec (label `unit`): table-driven, exact error reasons.
wake_unit_test(codec_test
    SOURCES nmea0183_test.cpp iec61162_450_test.cpp ais_test.cpp decoder_test.cpp
            ship_state_datagram_test.cpp
    LIBS wake::codec wake::common wake::proto)

wake_unit_test(codec_purity_test SOURCES purity_test.cpp LIBS wake::codec)

# Modbus register values (the Modbus feed's decoding; fixtures from Python's struct), and the
# checks on every answer a master reads (modbus_frame_test.cpp).
wake_unit_test(codec_modbus_test SOURCES modbus_test.cpp modbus_frame_test.cpp LIBS wake::codec)

# The encoders: each writer read back by an independent reader (tests/support/sentence_reader.hpp,
# the frames by the codec's NMEA 2000 decoder), and round trips through the codec's own decoders.
wake_unit_test(codec_writer_test
    SOURCES nmea0183_writer_test.cpp ais_writer_test.cpp n2k_writer_test.cpp roundtrip_test.cpp
    LIBS wake::codec)

# CAN: candump lines and NMEA 2000.
wake_unit_test(codec_can_test SOURCES n2k_test.cpp candump_test.cpp LIBS wake::codec)

# Replay (label `replay`): wake-decode over the logs in tests/replay against the golden .chk
# beside each; `cmake --build <dir> --target regold-decode` rewrites the goldens. Registered here,
# beside the codec's unit tests, as tests/replay has no CMake directory of its own.
set(decode_replay_logs ${PROJECT_SOURCE_DIR}/tests/replay/nmea0183/bc-5.11.log)
set(regold_commands)
foreach(log ${decode_replay_logs})
    get_filename_component(name ${log} NAME_WLE)
    set(args -DDECODE=$<TARGET_FILE:wake-decode> -DLOG=${log} -DGOLDEN=${log}.chk)
    add_test(NAME DecodeReplay.${name}
             COMMAND ${CMAKE_COMMAND} ${args}
                     -P ${PROJECT_SOURCE_DIR}/tests/replay/decode_golden.cmake)
    set_tests_properties(DecodeReplay.${name} PROPERTIES LABELS replay TIMEOUT 60)
    list(APPEND regold_commands COMMAND ${CMAKE_COMMAND} ${args} -DREGOLD=1
         -P ${PROJECT_SOURCE_DIR}/tests/replay/decode_golden.cmake)
endforeach()
add_custom_target(regold-decode ${regold_commands} DEPENDS wake-decode VERBATIM)

# DIS: Entity State and Remove Entity PDUs against hand-built bytes, the geodesy against
# closed-form WGS84 numbers, dead reckoning against hand-computed paths, the entity-type table.
wake_unit_test(codec_dis_test SOURCES dis_test.cpp dis_geo_test.cpp LIBS wake::codec)

# Signal K: deltas, hello, endpoints and full models in the shapes signalk-server 2.x sends,
# unit conversions against hand numbers, and hostile JSON (depth, size, types).
wake_unit_test(codec_signalk_test SOURCES signalk_test.cpp LIBS wake::codec)
