# wake::net: the TCP listener every server of the daemon accepts through (the stream port, the
# metrics port, and the HTTP/WebSocket viewer next), so that binding, the accept back-off and
# the connection cap are written once. Standalone Asio (header-only, Debian's libasio-dev) and
# the standard library alone (tests/unit/net/purity_test enforces the include list).
find_package(Threads REQUIRED)

add_library(wake_net tcp_listener.cpp)
add_library(wake::net ALIAS wake_net)
wake_module_include_root(wake_net net)
target_compile_definitions(wake_net PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_link_libraries(wake_net PUBLIC Threads::Threads)
wake_target_defaults(wake_net)
