// A WebSocket client over websocketpp's iostream transport; see ws_client_engine.hpp. Compiled
// as C++17 (src/web/CMakeLists.txt).
#include "web/ws_client_engine.hpp"

#include <websocketpp/client.hpp>
#include <websocketpp/config/core_client.hpp>

#include "web/wspp_config.hpp"

namespace wake::web {

namespace {

namespace wspp = websocketpp;

// Extensions stay on as core_client has them: its permessage-deflate is the "disabled" stub, so
// nothing is offered or taken, while with enable_extensions off websocketpp 0.8.2's client
// fails every handshake ("Extension negotiation failed": hybi13.hpp reports extensions_disabled
// as an error on the response, which connection_impl.hpp treats as fatal).
using Config = QuietConfig<wspp::config::core_client>;

using Client = wspp::client<Config>;

}  // namespace

struct WsClientEngine::Impl {
    WsClientCallbacks callbacks;
    Client client;
    Client::connection_ptr con;
    bool is_open = false;
    bool over = false;

    void finish(const std::string& why, int local_close_code) {
        if (over) return;
        over = true;
        is_open = false;
        const int status = con ? static_cast<int>(con->get_response_code()) : 0;
        if (callbacks.closed) callbacks.closed(why, status, local_close_code);
    }
};

WsClientEngine::WsClientEngine(WsClientCallbacks callbacks, std::size_t max_message_bytes)
    : impl_(std::make_unique<Impl>()) {
    impl_->callbacks = std::move(callbacks);
    impl_->client.clear_access_channels(wspp::log::alevel::all);
    impl_->client.clear_error_channels(wspp::log::elevel::all);
    impl_->client.set_max_message_size(max_message_bytes);
    impl_->client.set_user_agent("waked");
}

WsClientEngine::~WsClientEngine() = default;

bool WsClientEngine::start(const std::string& uri,
                           const std::vector<std::pair<std::string, std::string>>& headers) {
    Impl& m = *impl_;
    // websocketpp builds its request from a ws:// URI; the TLS of wss:// is below this engine.
    std::string plain = uri;
    if (plain.rfind("wss://", 0) == 0) plain = "ws://" + plain.substr(6);
    std::error_code ec;
    m.con = m.client.get_connection(plain, ec);
    if (ec || !m.con) return false;
    for (const auto& [name, value] : headers) m.con->append_header(name, value);
    Impl* self = impl_.get();
    m.con->set_write_handler([self](wspp::connection_hdl, const char* data, size_t size) {
        self->callbacks.output(data, size);
        return std::error_code{};
    });
    m.con->set_vector_write_handler(
        [self](wspp::connection_hdl, const std::vector<wspp::transport::buffer>& bufs) {
            for (const auto& b : bufs) self->callbacks.output(b.buf, b.len);
            return std::error_code{};
        });
    m.con->set_open_handler([self](wspp::connection_hdl) {
        self->is_open = true;
        if (self->callbacks.opened) self->callbacks.opened();
    });
    m.con->set_fail_handler([self](wspp::connection_hdl) {
        self->finish("handshake failed: " + self->con->get_ec().message(), 0);
    });
    m.con->set_close_handler([self](wspp::connection_hdl) {
        const std::error_code why = self->con->get_ec();
        // A close this side began for the peer's fault carries its code; one the peer began
        // (or a clean close of ours) counts as none.
        int code = static_cast<int>(self->con->get_local_close_code());
        if (why ==
            wspp::processor::error::make_error_code(wspp::processor::error::message_too_big)) {
            code = wspp::close::status::message_too_big;
        }
        if (code == wspp::close::status::normal || code == wspp::close::status::going_away ||
            code == wspp::close::status::blank || code == wspp::close::status::no_status) {
            code = 0;
        }
        std::string reason = "closed";
        if (why) reason += ": " + why.message();
        if (!self->con->get_remote_close_reason().empty()) {
            reason += " (" + self->con->get_remote_close_reason() + ")";
        }
        self->finish(reason, code);
    });
    m.con->set_message_handler([self](wspp::connection_hdl, Client::message_ptr msg) {
        if (self->callbacks.message) self->callbacks.message(std::move(msg->get_raw_payload()));
    });
    m.client.connect(m.con);
    return true;
}

std::size_t WsClientEngine::feed(const char* data, std::size_t size) {
    if (!impl_->con || impl_->over) return size;
    return impl_->con->read_some(data, size);
}

void WsClientEngine::eof() {
    if (!impl_->con || impl_->over) return;
    impl_->con->eof();
    impl_->finish("the server closed the connection", 0);
}

bool WsClientEngine::send_text(const std::string& text) {
    if (!impl_->is_open) return false;
    return !impl_->con->send(text, wspp::frame::opcode::text);
}

void WsClientEngine::ping() {
    if (!impl_->is_open) return;
    std::error_code ignored;
    impl_->con->ping("", ignored);
}

void WsClientEngine::close() {
    if (!impl_->is_open) return;
    std::error_code ignored;
    impl_->con->close(wspp::close::status::going_away, "", ignored);
}

bool WsClientEngine::open() const noexcept {
    return impl_->is_open;
}

}  // namespace wake::web
