# wake::ingest: the daemon's sources (UDP, SocketCAN, candump and file logs, Modbus TCP and RTU):
# I/O on receive threads of their own, decoding through wake::codec, counters, and the queues
# that carry observations to the tick.
add_library(wake_ingest
    can_socket.cpp
    can_source.cpp
    dis_source.cpp
    log_pacer.cpp
    log_metrics.cpp
    log_source.cpp
    modbus_client.cpp
    modbus_metrics.cpp
    modbus_source.cpp
    observation_queue.cpp
    receive_thread.cpp
    signalk_source.cpp
    source.cpp
    source_base.cpp
    source_kind.cpp
    source_set.cpp
    udp_receiver.cpp
    udp_source.cpp)
add_library(wake::ingest ALIAS wake_ingest)
wake_module_include_root(wake_ingest ingest)
target_compile_definitions(wake_ingest PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
# Signal K: libcurl for its HTTP, OpenSSL under Asio for signalks://, and websocketpp's client
# through wake_ws_engine (the WebSocket protocol alone, built as C++17: web/ws_client_engine.hpp).
find_package(CURL REQUIRED)
find_package(OpenSSL REQUIRED)
target_link_libraries(wake_ingest PUBLIC wake::codec wake::config wake::uri wake::common wake::net
                      wake::metrics Threads::Threads OpenSSL::SSL OpenSSL::Crypto
                      PRIVATE CURL::libcurl wake_ws_engine)
wake_target_defaults(wake_ingest)
