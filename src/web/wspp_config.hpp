// websocketpp's configurations as waked uses them, for its server (ws_engine.cpp) and the
// tests' client (tests/web/ws_client.cpp): `Base` (config::core or config::core_client, the
// iostream transport: bytes in and out, the socket the caller's) single-threaded, every call
// coming from the caller's one thread, and silent, the caller logging what matters. C++17, as
// websocketpp 0.8.2 must be compiled (ws_engine.hpp).
#pragma once

#include <websocketpp/concurrency/none.hpp>
#include <websocketpp/logger/basic.hpp>
#include <websocketpp/logger/levels.hpp>
#include <websocketpp/transport/iostream/endpoint.hpp>

namespace wake::web {

template <typename Base>
struct QuietConfig : Base {
    using type = QuietConfig;
    using concurrency_type = websocketpp::concurrency::none;
    using elog_type = websocketpp::log::basic<concurrency_type, websocketpp::log::elevel>;
    using alog_type = websocketpp::log::basic<concurrency_type, websocketpp::log::alevel>;
    struct transport_config : Base::transport_config {
        using concurrency_type = type::concurrency_type;
        using elog_type = type::elog_type;
        using alog_type = type::alog_type;
        using request_type = typename Base::request_type;
        using response_type = typename Base::response_type;
    };
    using transport_type = websocketpp::transport::iostream::endpoint<transport_config>;
    static const websocketpp::log::level elog_level = websocketpp::log::elevel::none;
    static const websocketpp::log::level alog_level = websocketpp::log::alevel::none;
};

}  // namespace wake::web
