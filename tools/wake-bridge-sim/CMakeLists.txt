# wake-bridge-sim: a scenario played as a bridge simulator's NMEA 0183 / AIS / ShipState UDP
# feed, as an NMEA 2000 bus (SocketCAN, or a candump log), and as a Modbus gateway's registers
# (TCP, RTU). The sentence, AIS and PGN encoders are wake::codec's; the stepper, the faults and
# the register image live in a library so the unit tests use them without a socket; the Modbus
# server, the one part that links libmodbus, in a library of its own that only the tool links.
find_package(CLI11 REQUIRED)

add_library(wake_bridge_sim_lib
    bridge_sim.cpp
    dis_writer.cpp
    faults.cpp
    modbus_faults.cpp
    modbus_image.cpp
    modbus_rtu_frame.cpp
    proto_writer.cpp
    udp_sender.cpp)
target_include_directories(wake_bridge_sim_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# wake::common public: the parsers return its SetupResult.
target_link_libraries(wake_bridge_sim_lib PUBLIC wake::model wake::codec wake::common
                      PRIVATE wake::proto)
wake_target_defaults(wake_bridge_sim_lib)

add_library(wake_bridge_sim_modbus modbus_server.cpp)
target_link_libraries(wake_bridge_sim_modbus PUBLIC wake_bridge_sim_lib
                      PRIVATE PkgConfig::MODBUS wake::uri wake::common)
wake_target_defaults(wake_bridge_sim_modbus)

# --dds: ShipState_ samples through the DDS client library's participant (Fast DDS).
add_library(wake_bridge_sim_dds dds_writer.cpp)
target_link_libraries(wake_bridge_sim_dds PUBLIC wake::common PRIVATE wake::dds_client)
target_include_directories(wake_bridge_sim_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
wake_target_defaults(wake_bridge_sim_dds)

add_executable(wake-bridge-sim main.cpp)
# wake::ingest for its SocketCAN socket and can:// URI parsing (--can).
target_link_libraries(wake-bridge-sim PRIVATE wake_bridge_sim_lib wake_bridge_sim_modbus wake_bridge_sim_dds
                      wake::config wake::ingest wake::common wake::version
                      CLI11::CLI11)
wake_target_defaults(wake-bridge-sim)

if(WAKE_BUILD_TESTS)
    # The root enables testing only after the tools are added; without this the tests below
    # would build but stay invisible to ctest.
    enable_testing()
    add_subdirectory(${PROJECT_SOURCE_DIR}/tests/unit/bridge_sim
                     ${CMAKE_BINARY_DIR}/tests/unit/bridge_sim)
endif()
