// `signalk://HOST[:PORT]` and `signalks://HOST[:PORT]` (TLS): a Signal K server (signalk-server
// 2.x, the node one most boats run) as a source. The server has already merged what every device
// aboard sends (NMEA 0183, NMEA 2000, AIS) into one model; this reads that model rather than the
// raw feeds again:
//
//   1. GET /signalk, the endpoints document: where the REST API and the WebSocket stream are;
//   2. GET the REST API's full model, so that every vessel the server knows appears at once;
//   3. the WebSocket stream with ?subscribe=none, then one subscription to the navigation and
//      design paths of every vessel (codec/signalk.hpp), each delta handed on as it comes.
//
// The self vessel is the own ship; other vessels are keyed by their MMSI, as AIS ones are, so
// that a vessel seen both through Signal K and through an AIS feed is one. A lost connection or a
// refusal goes to `reconnecting` and the whole sequence is tried again after a backoff (doubling
// from reconnect_first_ms to reconnect_max_ms), the full model included, so nothing said while
// it was away stays missing. A server that requires it gets the configuration's access token
// (`token` or `token_file`) as `Authorization: Bearer`.
//
// HTTP is libcurl's (Debian's libcurl4-openssl-dev: redirects, chunked bodies, TLS), run
// blocking on the source's own thread with a bounded time and body and cut short by interrupt();
// the WebSocket is websocketpp's (web/ws_client_engine.hpp) over an Asio socket, TLS through
// Asio's OpenSSL stream. Everything else runs on the executor's thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include <asio/any_io_executor.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/ssl.hpp>
#include <asio/steady_timer.hpp>

#include "codec/signalk.hpp"
#include "ingest/source_base.hpp"
#include "ingest/source_kind.hpp"

namespace wake::web {
class WsClientEngine;
}  // namespace wake::web

namespace wake::ingest {

struct SignalKSourceOptions {
    std::string uri;
    bool tls = false;
    std::string host;
    std::uint16_t port = 3000;
    /// An access token for a server with security on; empty: none sent.
    std::string token;
    /// signalks://: check the server's certificate and name (off only for a test's own
    /// self-signed server); `ca_file` adds a CA to the system's.
    bool tls_verify = true;
    std::string ca_file;
    double reconnect_first_s = 1.0;
    double reconnect_max_s = 30.0;
    /// HTTP: the time a request may take in all.
    double request_timeout_s = 10.0;
    /// The stream: a ping after this long without a byte from the server, and the connection
    /// given up after as long again.
    double keepalive_s = 15.0;
    codec::signalk::Limits limits{};
};

/// The `signalk` and `signalks` kinds.
[[nodiscard]] const SourceKind& signalk_source_kind();
[[nodiscard]] const SourceKind& signalks_source_kind();
[[nodiscard]] common::SetupResult<SignalKSourceOptions> parse_signalk_uri(std::string_view uri);

class SignalKSource final : public SourceBase {
public:
    SignalKSource(SignalKSourceOptions options, asio::any_io_executor executor,
                  ObservationSink sink, Clock clock);
    ~SignalKSource() override;
    [[nodiscard]] common::SetupResult<> start() override;
    void stop() noexcept override;
    void interrupt() noexcept override;

private:
    void attempt();
    void connect_stream(const std::string& ws_url);
    void read();
    void write_pending();
    void lost(const std::string& why);
    void take(codec::signalk::Outcome&& outcome, std::size_t bytes);
    /// GET `url` into `body`: "" or why not (a body over `max_bytes` counted as too_long).
    [[nodiscard]] std::string get(const std::string& url, std::string& body, std::size_t max_bytes);
    /// Whether `url` gets the access token: only on the configured host.
    [[nodiscard]] bool token_for(const std::string& url) const;
    void keep_alive(std::uint64_t generation);
    /// The reason given when the keep-alive gives up.
    [[nodiscard]] std::string silence() const;
    void close_stream() noexcept;

    SignalKSourceOptions options_;
    asio::any_io_executor executor_;
    asio::steady_timer timer_;
    asio::steady_timer keepalive_;
    asio::ssl::context tls_context_;
    std::unique_ptr<asio::ip::tcp::socket> socket_;
    std::unique_ptr<asio::ssl::stream<asio::ip::tcp::socket&>> tls_;
    std::unique_ptr<web::WsClientEngine> engine_;
    codec::signalk::Parser parser_;
    std::string pending_;  // what the engine wrote, not yet on the socket
    std::string writing_;  // on its way; empty: no write under way
    std::string unfed_;    // read, not yet taken by the engine
    std::array<char, 65536> buffer_{};
    double backoff_s_ = 0.0;
    bool heard_ = false;            // a byte came since the keep-alive last looked
    bool pinged_ = false;           // the keep-alive pinged and has heard nothing since
    std::uint64_t generation_ = 0;  // bumped per connection: late completions of an old one see it
    bool running_ = false;
    std::atomic<bool> interrupted_{false};
};

}  // namespace wake::ingest
