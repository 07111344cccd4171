# wake::codec: NMEA 0183, AIS and IEC 61162-450 framing and ShipState datagrams, bytes in,
# observations out, and the encoders beside the decoders (sentences, AIS messages and PGN
# payloads in the layouts the decoders read). Pure: no sockets, Asio, files, threads or logging
# (tests/unit/codec/purity_test enforces the include list), so a recorded log decodes the same
# anywhere. The ShipState records are parsed by their generated message (wake::proto), which
# no header of the codec shows: linked privately.
add_library(wake_codec
    ais.cpp
    ais_writer.cpp
    candump.cpp
    decoder.cpp
    framing.cpp
    iec61162_450.cpp
    modbus.cpp
    modbus_frame.cpp
    modbus_map.cpp
    n2k.cpp
    n2k_writer.cpp
    nmea0183.cpp
    nmea0183_writer.cpp
    ship_state_datagram.cpp)
add_library(wake::codec ALIAS wake_codec)
wake_module_include_root(wake_codec codec)
# common PUBLIC: codec/result.hpp names common::Result.
target_link_libraries(wake_codec PUBLIC wake::common PRIVATE wake::proto)
wake_target_defaults(wake_codec)
