# wake::codec: NMEA 0183, AIS and IEC 61162-450 framing, ShipState datagrams and DIS PDUs,
# bytes in, observations out, and the encoders beside the decoders (sentences, AIS messages,
# PGN payloads and PDUs in the layouts the decoders read). Pure: no sockets, Asio, files,
# threads or logging (tests/unit/codec/purity_test enforces the include list), so a recorded
# log decodes the same anywhere. The ShipState records are parsed by their generated message
# (wake::proto), which no header of the codec shows: linked privately, as GeographicLib is,
# which converts DIS's geocentric positions (dis_geo.cpp).
find_package(nlohmann_json REQUIRED)
add_library(wake_codec
    ais.cpp
    ais_writer.cpp
    candump.cpp
    decoder.cpp
    dis.cpp
    dis_entity_types.cpp
    dis_geo.cpp
    framing.cpp
    iec61162_450.cpp
    modbus.cpp
    modbus_frame.cpp
    modbus_map.cpp
    n2k.cpp
    n2k_writer.cpp
    nmea0183.cpp
    nmea0183_writer.cpp
    ship_state_datagram.cpp
    signalk.cpp)
add_library(wake::codec ALIAS wake_codec)
wake_module_include_root(wake_codec codec)
# common PUBLIC: codec/result.hpp names common::Result.
target_link_libraries(wake_codec PUBLIC wake::common
                                 PRIVATE wake::proto GeographicLib::GeographicLib
                                         nlohmann_json::nlohmann_json)
wake_target_defaults(wake_codec)
