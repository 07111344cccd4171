// The metrics endpoint: Prometheus text exposition format over plain HTTP/1.0, one request per
// connection. Small on purpose: a scraper sends `GET /metrics` and reads to the end.
//
// Anyone who reaches the port can connect, so nothing a peer does may cost the daemon more
// than a bounded share: the head must arrive whole within request_timeout (a slowloris peer
// that trickles bytes is cut at the deadline, however it paces them), at most max_connections
// exchanges are open at once (more are closed at accept), and after an accept error (EMFILE
// with descriptors exhausted) accepting pauses for accept_retry_delay instead of spinning.
// Every ending other than a scrape is counted by reason (MetricsServerStats).
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <asio/any_io_executor.hpp>
#include <asio/ip/tcp.hpp>

#include "daemon/http_request.hpp"
#include "net/tcp_listener.hpp"
#include "stream/stream_server.hpp"

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::daemon {

struct MetricsServerOptions {
    /// The whole exchange, request head in and response out, must end within this. Prometheus'
    /// default scrape timeout is 10 s; a scraper on the same network sends its head in one
    /// segment, so 5 s only ever cuts peers that are not scraping.
    std::chrono::milliseconds request_timeout{5000};
    /// Exchanges open at once; a connection beyond is closed at accept and counted. One
    /// Prometheus server scrapes over one connection at a time; 16 leaves room for several
    /// scrapers and a curl.
    std::size_t max_connections = 16;
    /// Request heads longer than this are answered 431 and closed.
    std::size_t max_head_bytes = max_http_head_bytes;
    /// Pause after a failed accept (EMFILE, ENFILE, ENOBUFS): the condition outlasts an
    /// immediate retry, which would only spin.
    std::chrono::milliseconds accept_retry_delay{200};
};

/// Why an exchange ended without a scrape.
enum class MetricsReject : std::uint8_t {
    timeout,       ///< no whole request (or response written) within request_timeout
    too_many,      ///< closed at accept: max_connections open
    bad_request,   ///< a malformed head (answered 400)
    too_long,      ///< a head over max_head_bytes (answered 431)
    not_found,     ///< a path other than /metrics (answered 404)
    bad_method,    ///< a method other than GET (answered 405)
    closed_early,  ///< the peer closed or reset before its head was whole
};
inline constexpr std::size_t metrics_reject_count = 7;
[[nodiscard]] const char* metrics_reject_name(MetricsReject r) noexcept;

struct MetricsServerStats {
    std::uint64_t scrapes = 0;
    std::uint64_t accept_errors = 0;
    std::size_t connections_open = 0;
    std::array<std::uint64_t, metrics_reject_count> rejects{};
    [[nodiscard]] std::uint64_t rejects_for(MetricsReject r) const noexcept {
        return rejects[static_cast<std::size_t>(r)];
    }
};

class MetricsServer {
public:
    /// `render` produces the body of /metrics when a scrape arrives.
    MetricsServer(asio::any_io_executor executor, asio::ip::tcp::endpoint listen,
                  std::function<std::string()> render, MetricsServerOptions options = {},
                  stream::LogSink log = {});
    ~MetricsServer();
    MetricsServer(const MetricsServer&) = delete;
    MetricsServer& operator=(const MetricsServer&) = delete;

    /// Opens, binds and listens on exactly the endpoint given. A failure (port in use, no such
    /// address) is a start-up error, and nothing is left listening.
    [[nodiscard]] std::error_code start();
    /// Closes the listener and every open exchange.
    void stop() noexcept;
    [[nodiscard]] asio::ip::tcp::endpoint local_endpoint() const;
    [[nodiscard]] std::uint64_t scrapes() const noexcept { return stats_.scrapes; }
    [[nodiscard]] MetricsServerStats stats() const;
    /// Its own families (scrapes, connections, rejects) and their collector.
    void add_metrics(metrics::Registry& registry) const;

private:
    class Exchange;
    friend class Exchange;

    /// The listener's on_accept, within max_connections.
    void admit(asio::ip::tcp::socket socket);
    void finish(Exchange& exchange);
    void count(MetricsReject r) noexcept { ++stats_.rejects[static_cast<std::size_t>(r)]; }

    std::function<std::string()> render_;
    MetricsServerOptions options_;
    std::vector<std::shared_ptr<Exchange>> exchanges_;
    MetricsServerStats stats_;
    // Binding, the accept back-off and max_connections; logs to the daemon's logger.
    net::TcpListener listener_;
};

}  // namespace wake::daemon
