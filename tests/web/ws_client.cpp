// The tests' WebSocket client; see ws_client.hpp.
#include "ws_client.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <deque>

#include <websocketpp/client.hpp>
#include <websocketpp/config/core_client.hpp>

#include "web/wspp_config.hpp"

namespace wake::testing {

namespace {

namespace wspp = websocketpp;

struct Config : web::QuietConfig<wspp::config::core_client> {
    // Births live sets run to megabytes.
    static const size_t max_message_size = 256000000;
};

using Client = wspp::client<Config>;
using Clock = std::chrono::steady_clock;

}  // namespace

struct WsClient::Impl {
    Client client;
    Client::connection_ptr con;
    int fd = -1;
    std::deque<std::string> messages;
    bool open = false;
    bool over = false;
    std::string unfed;

    ~Impl() {
        if (fd >= 0) ::close(fd);
    }

    bool write_all(const char* data, std::size_t size) {
        while (size > 0) {
            const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) return false;
            data += n;
            size -= static_cast<std::size_t>(n);
        }
        return true;
    }

    /// Reads what comes within `until` and feeds it; false on timeout or the end.
    bool pump(Clock::time_point until) {
        const auto left =
            std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(std::max<long>(left.count(), 0))) <= 0) return false;
        char buf[65536];
        const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
        if (n <= 0) {
            over = true;
            con->eof();
            return false;
        }
        unfed.append(buf, static_cast<std::size_t>(n));
        std::size_t at = 0;
        while (at < unfed.size()) {
            const std::size_t took = con->read_some(unfed.data() + at, unfed.size() - at);
            if (took == 0) break;
            at += took;
        }
        unfed.erase(0, at);
        return true;
    }
};

WsClient::WsClient(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
WsClient::~WsClient() = default;

std::unique_ptr<WsClient> WsClient::connect(std::uint16_t port, const Options& options,
                                            std::chrono::milliseconds timeout, int& status) {
    status = 0;
    auto m = std::make_unique<Impl>();
    m->fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(m->fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) return nullptr;
    m->client.clear_access_channels(wspp::log::alevel::all);
    m->client.clear_error_channels(wspp::log::elevel::all);
    const std::string host = options.host.empty() ? "127.0.0.1" : options.host;
    std::error_code ec;
    m->con =
        m->client.get_connection("ws://" + host + ":" + std::to_string(port) + options.path, ec);
    if (ec) return nullptr;
    if (!options.origin.empty()) m->con->append_header("Origin", options.origin);
    Impl* self = m.get();
    m->con->set_write_handler([self](wspp::connection_hdl, const char* data, size_t size) {
        return self->write_all(data, size) ? std::error_code{}
                                           : std::make_error_code(std::errc::broken_pipe);
    });
    m->con->set_vector_write_handler(
        [self](wspp::connection_hdl, const std::vector<wspp::transport::buffer>& bufs) {
            for (const auto& b : bufs) {
                if (!self->write_all(b.buf, b.len)) {
                    return std::make_error_code(std::errc::broken_pipe);
                }
            }
            return std::error_code{};
        });
    m->con->set_open_handler([self](wspp::connection_hdl) { self->open = true; });
    m->con->set_fail_handler([self](wspp::connection_hdl) { self->over = true; });
    m->con->set_close_handler([self](wspp::connection_hdl) { self->over = true; });
    m->con->set_message_handler([self](wspp::connection_hdl, Client::message_ptr msg) {
        self->messages.push_back(std::move(msg->get_raw_payload()));
    });
    m->client.connect(m->con);
    const auto until = Clock::now() + timeout;
    while (!m->open && !m->over && Clock::now() < until) {
        if (!m->pump(until)) break;
    }
    status = static_cast<int>(m->con->get_response_code());
    if (!m->open) return nullptr;
    return std::unique_ptr<WsClient>{new WsClient{std::move(m)}};
}

bool WsClient::send(const std::string& payload) {
    return !impl_->con->send(payload, wspp::frame::opcode::binary);
}

bool WsClient::send_raw(const std::string& bytes) {
    return impl_->write_all(bytes.data(), bytes.size());
}

bool WsClient::send_raw_for(const std::string& bytes, std::chrono::milliseconds timeout) {
    const char* data = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        pollfd p{impl_->fd, POLLOUT, 0};
        if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
        const ssize_t n = ::send(impl_->fd, data, left, MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) continue;
        if (n <= 0) return false;
        data += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

std::optional<std::string> WsClient::receive(std::chrono::milliseconds timeout) {
    // At least one look at the socket, so that a timeout of 0 takes what has come.
    const auto until = Clock::now() + timeout;
    while (impl_->messages.empty() && !impl_->over) {
        if (!impl_->pump(until) || Clock::now() >= until) break;
    }
    if (impl_->messages.empty()) return std::nullopt;
    std::string m = std::move(impl_->messages.front());
    impl_->messages.pop_front();
    return m;
}

bool WsClient::closed() const noexcept {
    return impl_->over;
}

}  // namespace wake::testing
