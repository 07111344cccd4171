// HTTP and WebSocket over websocketpp's iostream transport; see ws_engine.hpp. Compiled as
// C++17 (src/web/CMakeLists.txt).
#include "web/ws_engine.hpp"

#include <websocketpp/config/core.hpp>
#include <websocketpp/server.hpp>

#include "web/wspp_config.hpp"

namespace wake::web {

namespace {

namespace wspp = websocketpp;

// The server's configuration: quiet and single-threaded (wspp_config.hpp).
struct Config : QuietConfig<wspp::config::core> {
    // A request has no body here: GET alone is served.
    static const size_t max_http_body_size = 0;
    // No permessage-deflate: births are already compact and compressing them for each client
    // would cost the tick's thread what the shared encoding saves.
    static const bool enable_extensions = false;
};

using Server = wspp::server<Config>;

}  // namespace

struct WsEngine::Impl {
    WsCallbacks callbacks;
    Server server;
    Server::connection_ptr con;
    bool over = false;

    void finish(const std::string& why) {
        if (over) return;
        over = true;
        if (callbacks.closed) callbacks.closed(why);
    }
};

namespace {

HttpRequest request_of(const Server::connection_ptr& con, bool upgrade) {
    HttpRequest r;
    r.method = con->get_request().get_method();
    r.resource = con->get_resource();
    r.host = con->get_request_header("Host");
    r.origin = con->get_request_header("Origin");
    r.upgrade = upgrade;
    return r;
}

void apply_response(const Server::connection_ptr& con, const HttpResponse& response) {
    con->set_status(static_cast<wspp::http::status_code::value>(response.status));
    if (!response.content_type.empty()) con->replace_header("Content-Type", response.content_type);
    for (const auto& [name, value] : response.headers) con->replace_header(name, value);
    con->set_body(response.body);
}

}  // namespace

WsEngine::WsEngine(WsCallbacks callbacks, std::size_t max_message_bytes)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.callbacks = std::move(callbacks);
    m.server.clear_access_channels(wspp::log::alevel::all);
    m.server.clear_error_channels(wspp::log::elevel::all);
    m.server.set_max_message_size(max_message_bytes);
    m.server.set_user_agent("waked");
    m.con = m.server.get_connection();
    Impl* self = impl_.get();
    m.con->set_vector_write_handler(
        [self](wspp::connection_hdl, const std::vector<wspp::transport::buffer>& bufs) {
            for (const auto& b : bufs) self->callbacks.output(b.buf, b.len);
            return std::error_code{};
        });
    m.con->set_write_handler([self](wspp::connection_hdl, const char* data, size_t size) {
        self->callbacks.output(data, size);
        return std::error_code{};
    });
    m.con->set_shutdown_handler([self](wspp::connection_hdl) {
        self->finish("shut down");
        return std::error_code{};
    });
    m.con->set_http_handler([self](wspp::connection_hdl) {
        const std::optional<HttpResponse> response =
            self->callbacks.http(request_of(self->con, false));
        if (response) {
            apply_response(self->con, *response);
        } else {
            (void)self->con->defer_http_response();
        }
    });
    m.con->set_validate_handler([self](wspp::connection_hdl) {
        const std::optional<HttpResponse> refusal =
            self->callbacks.upgrade(request_of(self->con, true));
        if (!refusal) return true;
        apply_response(self->con, *refusal);
        return false;
    });
    m.con->set_message_handler([self](wspp::connection_hdl, Server::message_ptr msg) {
        self->callbacks.message(std::move(msg->get_raw_payload()));
    });
    m.con->set_close_handler([self](wspp::connection_hdl) {
        self->finish("closed: " + self->con->get_remote_close_reason());
    });
    m.con->set_fail_handler(
        [self](wspp::connection_hdl) { self->finish("failed: " + self->con->get_ec().message()); });
}

WsEngine::~WsEngine() = default;

void WsEngine::start() {
    impl_->con->start();
}

std::size_t WsEngine::feed(const char* data, std::size_t size) {
    if (impl_->over) return 0;
    return impl_->con->read_some(data, size);
}

void WsEngine::eof() {
    if (impl_->over) return;
    impl_->con->eof();
    impl_->finish("end of stream");
}

void WsEngine::respond(const HttpResponse& response) {
    if (impl_->over) return;
    apply_response(impl_->con, response);
    impl_->con->send_http_response();
}

bool WsEngine::send(const char* data, std::size_t size) {
    if (!open()) return false;
    return !impl_->con->send(data, size, wspp::frame::opcode::binary);
}

std::string WsEngine::binary_frame_header(std::size_t payload_bytes) const {
    if (!open()) return {};
    // A server's frames are not masked (RFC 6455, 5.1).
    const wspp::frame::basic_header basic{wspp::frame::opcode::binary, payload_bytes,
                                          /*fin=*/true, /*mask=*/false};
    const wspp::frame::extended_header extended{payload_bytes};
    return wspp::frame::prepare_header(basic, extended);
}

bool WsEngine::open() const noexcept {
    return !impl_->over && impl_->con->get_state() == wspp::session::state::open;
}

}  // namespace wake::web
