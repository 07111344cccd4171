// The listening half of every TCP server (the stream port, the metrics port): bind exactly the
// endpoint given, accept without spinning when descriptors run out, and hand each connection
// to its owner, which alone decides what a connection is worth and what a refusal counts as.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <system_error>

#include <asio/any_io_executor.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/steady_timer.hpp>

#include "net/log_sink.hpp"

namespace wake::net {

struct TcpListenerOptions {
    /// The first word of the listener's log lines ("stream", "metrics").
    std::string name{};
    /// Pause after a failed accept (EMFILE, ENFILE, ENOBUFS): the condition outlasts an
    /// immediate retry, which would only spin.
    std::chrono::milliseconds accept_retry_delay{200};
    /// Connections the owner holds open at once, as `open_connections` counts them; one
    /// accepted with that many open is closed at once and reported to `on_refused`. Without
    /// `open_connections` there is no cap, and the owner decides in `on_accept`.
    std::size_t max_connections = std::numeric_limits<std::size_t>::max();
};

/// What the listener asks of its owner; called on the listener's executor, never after stop().
struct TcpListenerHandlers {
    /// A connection accepted (and within max_connections): the owner's to keep or close.
    std::function<void(asio::ip::tcp::socket)> on_accept{};
    /// How many connections the owner holds now; needed only with max_connections.
    std::function<std::size_t()> open_connections{};
    /// A connection was closed at accept for max_connections; may be empty.
    std::function<void()> on_refused{};
};

class TcpListener {
public:
    TcpListener(asio::any_io_executor executor, asio::ip::tcp::endpoint listen,
                TcpListenerOptions options, TcpListenerHandlers handlers, LogSink log = {});
    ~TcpListener();
    TcpListener(const TcpListener&) = delete;
    TcpListener& operator=(const TcpListener&) = delete;

    /// Opens, binds and listens on exactly the endpoint given, then starts accepting. A failure
    /// (port in use, no such address) is a start-up error, and nothing is left listening.
    [[nodiscard]] std::error_code start();
    /// Closes the acceptor and stops accepting; handlers still queued find nothing to do.
    void stop() noexcept;
    [[nodiscard]] bool is_open() const noexcept { return acceptor_.is_open(); }
    /// Where it listens (the kernel's port when started on port 0); empty when not listening.
    [[nodiscard]] asio::ip::tcp::endpoint local_endpoint() const;
    /// Failed accepts since construction (EMFILE and the like), each retry counted.
    [[nodiscard]] std::uint64_t accept_errors() const noexcept { return accept_errors_; }

private:
    void accept();
    void on_accepted(const std::error_code& ec, asio::ip::tcp::socket socket);
    void log(LogLevel level, const std::string& line) const;

    asio::ip::tcp::endpoint listen_;
    TcpListenerOptions options_;
    TcpListenerHandlers handlers_;
    LogSink log_;
    asio::ip::tcp::acceptor acceptor_;
    asio::steady_timer accept_retry_;
    std::uint64_t accept_errors_ = 0;
    bool accept_failing_ = false;      // logged once when accepts start failing
    std::uint64_t failing_since_ = 0;  // accept_errors_ when they did
    // Handlers still queued after the listener is gone see this expired and return.
    std::shared_ptr<char> alive_ = std::make_shared<char>();
};

}  // namespace wake::net
