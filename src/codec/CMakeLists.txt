# wake::codec: NMEA 0183, AIS and IEC 61162-450 framing, bytes in, observations out. Pure: no
# sockets, Asio, files, threads or logging (tests/unit/codec/purity_test enforces the include
# list), so a recorded log decodes the same anywhere.
add_library(wake_codec
    ais.cpp
    candump.cpp
    decoder.cpp
    framing.cpp
    iec61162_450.cpp
    n2k.cpp
    nmea0183.cpp)
add_library(wake::codec ALIAS wake_codec)
target_include_directories(wake_codec PUBLIC ${PROJECT_SOURCE_DIR}/src)
wake_target_defaults(wake_codec)
