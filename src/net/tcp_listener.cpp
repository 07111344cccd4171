// The accept loop shared by the TCP servers; see tcp_listener.hpp.
#include "net/tcp_listener.hpp"

#include <utility>

namespace wake::net {

TcpListener::TcpListener(asio::any_io_executor executor, asio::ip::tcp::endpoint listen,
                         TcpListenerOptions options, TcpListenerHandlers handlers, LogSink log)
    : listen_(std::move(listen)),
      options_(std::move(options)),
      handlers_(std::move(handlers)),
      log_(std::move(log)),
      acceptor_(executor),
      accept_retry_(executor) {}

TcpListener::~TcpListener() {
    stop();
}

std::error_code TcpListener::start() {
    // Everything happens here, so that a failure can only be reported, never half-done: a
    // socket that failed to bind must not reach listen(), which would bind it to the wildcard
    // address on a port of the kernel's choosing (ip(7): listen on an unbound socket binds it
    // to INADDR_ANY and a random free port).
    std::error_code ec;
    acceptor_.open(listen_.protocol(), ec);
    if (ec) return ec;
    // A restarted daemon must not wait out TIME_WAIT of its previous run's connections. On
    // Linux this never lets two listeners share a port (socket(7), SO_REUSEADDR).
    acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor_.bind(listen_, ec);
    if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
        std::error_code ignored;
        acceptor_.close(ignored);
        return ec;
    }
    accept();
    return {};
}

void TcpListener::stop() noexcept {
    std::error_code ignored;
    acceptor_.close(ignored);
    accept_retry_.cancel();
}

asio::ip::tcp::endpoint TcpListener::local_endpoint() const {
    std::error_code ec;
    asio::ip::tcp::endpoint ep = acceptor_.local_endpoint(ec);
    return ec ? asio::ip::tcp::endpoint{} : ep;
}

void TcpListener::accept() {
    acceptor_.async_accept([this, alive = std::weak_ptr<char>(alive_)](
                               const std::error_code& ec, asio::ip::tcp::socket socket) {
        if (alive.expired()) return;
        on_accepted(ec, std::move(socket));
    });
}

void TcpListener::on_accepted(const std::error_code& ec, asio::ip::tcp::socket socket) {
    if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
    if (ec) {
        // EMFILE leaves the pending connection in the backlog, so the next accept fails at
        // once: without the pause this loop took a whole core. One line when accepts
        // start failing, one when they recover.
        ++accept_errors_;
        if (!accept_failing_) {
            accept_failing_ = true;
            failing_since_ = accept_errors_ - 1;
            log(LogLevel::warn, options_.name + " accept failed: " + ec.message() +
                                    "; retrying every " +
                                    std::to_string(options_.accept_retry_delay.count()) + " ms");
        }
        accept_retry_.expires_after(options_.accept_retry_delay);
        accept_retry_.async_wait(
            [this, alive = std::weak_ptr<char>(alive_)](const std::error_code& wait_ec) {
                if (!alive.expired() && !wait_ec && acceptor_.is_open()) accept();
            });
        return;
    }
    if (accept_failing_) {
        accept_failing_ = false;
        log(LogLevel::info, options_.name + " accepting again after " +
                                std::to_string(accept_errors_ - failing_since_) +
                                " failed accept(s)");
    }
    if (handlers_.open_connections && handlers_.open_connections() >= options_.max_connections) {
        std::error_code ignored;
        socket.close(ignored);
        if (handlers_.on_refused) handlers_.on_refused();
    } else if (handlers_.on_accept) {
        handlers_.on_accept(std::move(socket));
    }
    // The owner may have stopped the listener from its handler.
    if (acceptor_.is_open()) accept();
}

void TcpListener::log(LogLevel level, const std::string& line) const {
    if (log_) log_(level, line);
}

}  // namespace wake::net
