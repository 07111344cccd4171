// Signal K source; see signalk_source.hpp.
#include "ingest/signalk_source.hpp"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include <asio/connect.hpp>
#include <asio/post.hpp>
#include <asio/write.hpp>

#include "config/toml_reader.hpp"
#include "uri/uri.hpp"
#include "web/ws_client_engine.hpp"

namespace wake::ingest {

namespace sk = codec::signalk;

common::SetupResult<SignalKSourceOptions> parse_signalk_uri(std::string_view text) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    const std::string_view scheme = uri::scheme_of(text);
    if ((scheme != "signalk" && scheme != "signalks") || text.substr(scheme.size(), 3) != "://") {
        return fail("expected signalk://HOST[:PORT] or signalks://HOST[:PORT]");
    }
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    if (!u.query.empty()) return fail("unexpected query after the port");
    if (u.host.empty()) return fail("no host");
    SignalKSourceOptions o;
    o.uri = std::string{text};
    o.tls = scheme == "signalks";
    o.host = u.host;
    // signalk-server's defaults: 3000 for HTTP, 3443 for HTTPS (its settings.json "port",
    // "sslport").
    o.port = o.tls ? 3443 : 3000;
    if (!u.port_text.empty()) {
        if (auto port = uri::check_port(u, 1); !port) return std::move(port).error();
        o.port = *u.port;
    }
    return o;
}

namespace {

struct SignalKKindOptions final : SourceOptions {
    SignalKSourceOptions signalk;
};

class SignalKKind final : public SourceKind {
public:
    explicit SignalKKind(bool tls) : tls_(tls) {}
    [[nodiscard]] std::string_view scheme() const noexcept override {
        return tls_ ? "signalks" : "signalk";
    }
    [[nodiscard]] std::string_view form() const noexcept override {
        return tls_ ? "signalks://HOST[:PORT]" : "signalk://HOST[:PORT]";
    }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_signalk_uri(uri));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const SourceOptions>> read_options(
        const SourceSetting& setting) const override {
        auto o = std::make_shared<SignalKKindOptions>();
        common::SetupResult<SignalKSourceOptions> parsed = parse_signalk_uri(setting.uri);
        if (!parsed) return std::move(parsed).error();
        o->signalk = std::move(parsed).value();
        SignalKSourceOptions& s = o->signalk;
        if (config::TableReader* t = setting.table; t != nullptr) {
            double first_ms = s.reconnect_first_s * 1e3;
            double max_ms = s.reconnect_max_s * 1e3;
            double timeout_ms = s.request_timeout_s * 1e3;
            double max_message = static_cast<double>(s.limits.max_message_bytes);
            double keepalive_ms = s.keepalive_s * 1e3;
            std::string token_file;
            if (common::SetupResult<> read =
                    t->text("token", s.token)
                        .text("token_file", token_file)
                        .flag("tls_verify", s.tls_verify)
                        .text("ca_file", s.ca_file)
                        .number("reconnect_first_ms", first_ms, 10.0, 600000.0)
                        .number("reconnect_max_ms", max_ms, 10.0, 3600000.0)
                        .number("request_timeout_ms", timeout_ms, 100.0, 600000.0)
                        .number("max_message_bytes", max_message, 1024.0, 67108864.0)
                        .number("keepalive_ms", keepalive_ms, 100.0, 3600000.0)
                        .status();
                !read) {
                return std::move(read).error();
            }
            if (max_ms < first_ms) {
                return t->fail("reconnect_max_ms", "below reconnect_first_ms");
            }
            if (!s.token.empty() && !token_file.empty()) {
                return t->fail("token_file", "token is given too: one of them");
            }
            if (!token_file.empty()) {
                std::ifstream in{token_file};
                std::stringstream text;
                text << in.rdbuf();
                if (!in) return t->fail("token_file", "cannot read " + token_file);
                s.token = text.str();
                while (!s.token.empty() &&
                       std::isspace(static_cast<unsigned char>(s.token.back()))) {
                    s.token.pop_back();
                }
                if (s.token.empty()) return t->fail("token_file", token_file + " is empty");
            }
            // A token goes into a header line: nothing that could end it.
            if (s.token.find_first_of("\r\n") != std::string::npos) {
                return t->fail(token_file.empty() ? "token" : "token_file", "a line break in it");
            }
            s.reconnect_first_s = first_ms / 1e3;
            s.reconnect_max_s = max_ms / 1e3;
            s.request_timeout_s = timeout_ms / 1e3;
            s.limits.max_message_bytes = static_cast<std::size_t>(max_message);
            s.keepalive_s = keepalive_ms / 1e3;
        }
        return std::shared_ptr<const SourceOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<Source> make(const std::string& uri, const SourceOptions& options,
                                               SourceContext context) const override {
        SignalKSourceOptions o = dynamic_cast<const SignalKKindOptions&>(options).signalk;
        o.uri = uri;
        return std::make_unique<SignalKSource>(std::move(o), std::move(context.executor),
                                               std::move(context.sink), std::move(context.clock));
    }

private:
    bool tls_;
};

/// libcurl's global state, set up once before any thread uses it (curl_global_init(3)).
void curl_once() {
    static const bool done = [] { return curl_global_init(CURL_GLOBAL_DEFAULT) == CURLE_OK; }();
    (void)done;
}

struct Body {
    std::string* out;
    std::size_t max;
    CURL* curl;
    bool too_big = false;
};

std::size_t write_body(char* data, std::size_t size, std::size_t n, void* user) {
    auto* b = static_cast<Body*>(user);
    const std::size_t bytes = size * n;
    if (b->out->size() + bytes > b->max) {
        b->too_big = true;
        return 0;  // curl ends the transfer (CURLE_WRITE_ERROR)
    }
    if (b->out->empty()) {
        // The whole body at once where its length is announced: a string doubling its way to
        // 16 MiB would hold the old and the new buffer at once.
        curl_off_t length = -1;
        if (curl_easy_getinfo(b->curl, CURLINFO_CONTENT_LENGTH_DOWNLOAD_T, &length) == CURLE_OK &&
            length > 0 && static_cast<std::size_t>(length) <= b->max) {
            b->out->reserve(static_cast<std::size_t>(length));
        }
    }
    b->out->append(data, bytes);
    return bytes;
}

int progress(void* user, curl_off_t, curl_off_t, curl_off_t, curl_off_t) {
    return static_cast<const std::atomic<bool>*>(user)->load(std::memory_order_acquire) ? 1 : 0;
}

}  // namespace

const SourceKind& signalk_source_kind() {
    static const SignalKKind kind{false};
    return kind;
}

const SourceKind& signalks_source_kind() {
    static const SignalKKind kind{true};
    return kind;
}

SignalKSource::SignalKSource(SignalKSourceOptions options, asio::any_io_executor executor,
                             ObservationSink sink, Clock clock)
    : SourceBase(options.uri, std::move(sink), std::move(clock)),
      options_(std::move(options)),
      executor_(executor),
      timer_(executor),
      keepalive_(executor),
      tls_context_(asio::ssl::context::tls_client),
      parser_(options_.limits) {
    curl_once();
    if (options_.tls) {
        std::error_code ignored;
        tls_context_.set_default_verify_paths(ignored);
        if (!options_.ca_file.empty()) tls_context_.load_verify_file(options_.ca_file, ignored);
        tls_context_.set_verify_mode(
            options_.tls_verify ? asio::ssl::verify_peer : asio::ssl::verify_none, ignored);
    }
}

SignalKSource::~SignalKSource() {
    stop();
}

common::SetupResult<> SignalKSource::start() {
    running_ = true;
    interrupted_.store(false, std::memory_order_release);
    backoff_s_ = 0.0;
    set_state(SourceState::reconnecting, "connecting");
    asio::post(executor_, [this, g = generation_] {
        if (running_ && g == generation_) attempt();
    });
    return {};
}

void SignalKSource::stop() noexcept {
    running_ = false;
    ++generation_;
    timer_.cancel();
    close_stream();
    set_state(SourceState::stopped);
}

void SignalKSource::interrupt() noexcept {
    interrupted_.store(true, std::memory_order_release);
}

std::string SignalKSource::get(const std::string& url, std::string& body, std::size_t max_bytes) {
    body.clear();
    long status = 0;
    CURL* curl = curl_easy_init();
    if (curl == nullptr) return "curl_easy_init failed";
    Body sink{&body, max_bytes, curl};
    curl_slist* headers = nullptr;
    headers = curl_slist_append(headers, "Accept: application/json");
    const std::string auth = "Authorization: Bearer " + options_.token;
    if (token_for(url)) headers = curl_slist_append(headers, auth.c_str());
    const auto timeout_ms = static_cast<long>(options_.request_timeout_s * 1e3);
    curl_easy_setopt(curl, CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl, CURLOPT_HTTPHEADER, headers);
    curl_easy_setopt(curl, CURLOPT_WRITEFUNCTION, write_body);
    curl_easy_setopt(curl, CURLOPT_WRITEDATA, &sink);
    // Refused from its Content-Length before any of it is read, where the server sends one.
    curl_easy_setopt(curl, CURLOPT_MAXFILESIZE_LARGE, static_cast<curl_off_t>(max_bytes));
    curl_easy_setopt(curl, CURLOPT_NOPROGRESS, 0L);
    curl_easy_setopt(curl, CURLOPT_XFERINFOFUNCTION, progress);
    curl_easy_setopt(curl, CURLOPT_XFERINFODATA, &interrupted_);
    curl_easy_setopt(curl, CURLOPT_TIMEOUT_MS, timeout_ms);
    curl_easy_setopt(curl, CURLOPT_CONNECTTIMEOUT_MS, std::min(timeout_ms, 5000L));
    curl_easy_setopt(curl, CURLOPT_NOSIGNAL, 1L);
    // Only where the server's own documents point, and no further than a proxy in front would.
    curl_easy_setopt(curl, CURLOPT_FOLLOWLOCATION, 1L);
    curl_easy_setopt(curl, CURLOPT_MAXREDIRS, 3L);
    curl_easy_setopt(curl, CURLOPT_PROTOCOLS_STR, "http,https");
    curl_easy_setopt(curl, CURLOPT_REDIR_PROTOCOLS_STR, "http,https");
    if (options_.tls) {
        curl_easy_setopt(curl, CURLOPT_SSL_VERIFYPEER, options_.tls_verify ? 1L : 0L);
        curl_easy_setopt(curl, CURLOPT_SSL_VERIFYHOST, options_.tls_verify ? 2L : 0L);
        if (!options_.ca_file.empty())
            curl_easy_setopt(curl, CURLOPT_CAINFO, options_.ca_file.c_str());
    }
    // curl's own account of a failure ("SSL certificate problem: self-signed certificate"),
    // more than curl_easy_strerror's name of its kind.
    char error[CURL_ERROR_SIZE] = {};
    curl_easy_setopt(curl, CURLOPT_ERRORBUFFER, error);
    const CURLcode rc = curl_easy_perform(curl);
    curl_easy_getinfo(curl, CURLINFO_RESPONSE_CODE, &status);
    curl_slist_free_all(headers);
    curl_easy_cleanup(curl);
    if (sink.too_big || rc == CURLE_FILESIZE_EXCEEDED) {
        // What the server sent is refused as any over-long input is: counted.
        counters().add_reject(codec::Error::too_long);
        counters().add_line();
        return "GET " + url + ": longer than " + std::to_string(max_bytes) + " bytes";
    }
    if (rc != CURLE_OK) {
        return "GET " + url + ": " + (error[0] != '\0' ? error : curl_easy_strerror(rc));
    }
    if (status != 200) return "GET " + url + ": HTTP " + std::to_string(status);
    return {};
}

void SignalKSource::take(sk::Outcome&& outcome, std::size_t bytes) {
    const double now = now_s();
    for (const codec::Error e : outcome.rejects) {
        counters().add_reject(e);
        counters().add_line();
    }
    for (codec::Observation& obs : outcome.observations) {
        hand_on(std::move(obs), now);
        counters().add_line();
    }
    counters().add_datagram(bytes);
}

void SignalKSource::attempt() {
    const std::string base =
        std::string{options_.tls ? "https://" : "http://"} +
        (options_.host.find(':') != std::string::npos ? "[" + options_.host + "]" : options_.host) +
        ":" + std::to_string(options_.port);
    std::string body;
    // A connection's parser starts afresh: what the last server said of its self and hulls is
    // not this one's.
    parser_ = sk::Parser{options_.limits};
    // 1. Where things are (Signal K v1 §"Server discovery": GET /signalk).
    if (std::string why = get(base + "/signalk", body, 1 << 16); !why.empty()) {
        lost(why);
        return;
    }
    const codec::Result<sk::Endpoints> endpoints = sk::parse_endpoints(body);
    if (!endpoints) {
        counters().add_reject(endpoints.error());
        counters().add_line();
        lost("GET /signalk: not an endpoints document (" +
             std::string{codec::error_name(endpoints.error())} + ")");
        return;
    }
    // 2. Everything known now.
    if (!endpoints->http_url.empty()) {
        if (std::string why = get(endpoints->http_url, body, options_.limits.max_document_bytes);
            !why.empty()) {
            lost(why);
            return;
        }
        take(parser_.parse_full_model(body), body.size());
    }
    if (!running_) return;
    // 3. What changes from now on.
    std::string ws = endpoints->ws_url;
    if (ws.empty())
        ws = (options_.tls ? "wss://" : "ws://") + base.substr(base.find("://") + 3) +
             "/signalk/v1/stream";
    connect_stream(ws);
}

void SignalKSource::connect_stream(const std::string& ws_url) {
    // The authority alone goes through the URI parser (which takes no path after it); the
    // path and query go to the engine as they are.
    const std::size_t after_scheme = ws_url.find("://");
    const std::size_t path_at =
        after_scheme == std::string::npos ? std::string::npos : ws_url.find('/', after_scheme + 3);
    common::SetupResult<uri::Uri> u = uri::parse(ws_url.substr(0, path_at));
    if (!u || (u->scheme != "ws" && u->scheme != "wss") || u->host.empty()) {
        lost("the endpoints document's stream is not a ws:// or wss:// URL: " + ws_url);
        return;
    }
    const bool tls = u->scheme == "wss";
    const std::string port = u->port ? std::to_string(*u->port) : std::string{tls ? "443" : "80"};
    std::error_code ec;
    asio::ip::tcp::resolver resolver{executor_};
    const auto found = resolver.resolve(u->host, port, ec);
    if (ec) {
        lost("resolving " + u->host + ": " + ec.message());
        return;
    }
    socket_ = std::make_unique<asio::ip::tcp::socket>(executor_);
    const std::uint64_t g = ++generation_;
    asio::async_connect(
        *socket_, found,
        [this, g, tls, ws_url, host = u->host](const std::error_code& e, const auto&) {
            if (g != generation_ || !running_) return;
            if (e) {
                lost("connecting to " + ws_url + ": " + e.message());
                return;
            }
            std::error_code ignored;
            socket_->set_option(asio::ip::tcp::no_delay(true), ignored);
            const auto begin = [this, g, ws_url] {
                web::WsClientCallbacks cb;
                cb.output = [this](const char* data, std::size_t size) {
                    pending_.append(data, size);
                    write_pending();
                };
                cb.opened = [this, g] {
                    if (g != generation_) return;
                    backoff_s_ = 0.0;
                    engine_->send_text(sk::subscribe_message());
                    set_live();
                    heard_ = false;  // the handshake's bytes are not the stream's
                    keep_alive(g);
                };
                cb.message = [this](std::string payload) {
                    take(parser_.parse_message(payload), payload.size());
                };
                cb.closed = [this, g](const std::string& why, int http_status, int close_code) {
                    if (g != generation_) return;
                    // The peer's fault, which this side closed for (RFC 6455 §7.4.1), counted as
                    // the input it was: a message over the limit, text that is not UTF-8 (so not
                    // JSON), frames that break the protocol.
                    if (close_code != 0) {
                        counters().add_reject(close_code == 1009   ? codec::Error::too_long
                                              : close_code == 1007 ? codec::Error::bad_json
                                                                   : codec::Error::bad_frame);
                        counters().add_line();
                    }
                    // Ends the connection from within the engine's own call: the rest after it.
                    asio::post(executor_, [this, g, why, http_status] {
                        if (g != generation_) return;
                        lost(http_status != 0 && http_status != 101
                                 ? "the stream refused: HTTP " + std::to_string(http_status)
                                 : "the stream " + why);
                    });
                };
                engine_ = std::make_unique<web::WsClientEngine>(std::move(cb),
                                                                options_.limits.max_message_bytes);
                std::vector<std::pair<std::string, std::string>> headers;
                if (token_for(ws_url)) {
                    headers.emplace_back("Authorization", "Bearer " + options_.token);
                }
                // Signal K v1 §"Subscription protocol": nothing until the client asks.
                const std::string target =
                    ws_url + (ws_url.find('?') == std::string::npos ? "?" : "&") + "subscribe=none";
                if (!engine_->start(target, headers)) {
                    lost("the stream's URL does not parse: " + ws_url);
                    return;
                }
                read();
            };
            if (!tls) {
                begin();
                return;
            }
            tls_ =
                std::make_unique<asio::ssl::stream<asio::ip::tcp::socket&>>(*socket_, tls_context_);
            // SNI, and the certificate's name checked against the host (RFC 6125).
            // (RFC 6066 §3: a name, never an address literal.)
            std::error_code not_address;
            (void)asio::ip::make_address(host, not_address);
            if (not_address) SSL_set_tlsext_host_name(tls_->native_handle(), host.c_str());
            if (options_.tls_verify)
                tls_->set_verify_callback(asio::ssl::host_name_verification(host));
            tls_->async_handshake(asio::ssl::stream_base::client,
                                  [this, g, begin](const std::error_code& h) {
                                      if (g != generation_ || !running_) return;
                                      if (h) {
                                          lost("TLS: " + h.message());
                                          return;
                                      }
                                      begin();
                                  });
        });
}

void SignalKSource::read() {
    const std::uint64_t g = generation_;
    const auto on_read = [this, g](const std::error_code& e, std::size_t n) {
        if (g != generation_ || !running_) return;
        if (e) {
            if (engine_) engine_->eof();
            if (g == generation_)
                lost(e == asio::error::eof ? "the server closed the stream"
                                           : "reading the stream: " + e.message());
            return;
        }
        heard_ = true;
        unfed_.append(buffer_.data(), n);
        std::size_t at = 0;
        while (at < unfed_.size() && g == generation_) {
            const std::size_t took = engine_->feed(unfed_.data() + at, unfed_.size() - at);
            if (took == 0) break;
            at += took;
        }
        if (g != generation_) return;
        unfed_.erase(0, at);
        read();
    };
    if (tls_) {
        tls_->async_read_some(asio::buffer(buffer_), on_read);
    } else {
        socket_->async_read_some(asio::buffer(buffer_), on_read);
    }
}

void SignalKSource::write_pending() {
    // One write at a time: writing_ holds what is on its way.
    if (!writing_.empty() || pending_.empty() || !socket_) return;
    // What the engine writes is small (the handshake, the subscription, pongs); a peer that
    // stops reading them is dropped rather than buffered for.
    constexpr std::size_t max_pending = 1 << 20;
    if (pending_.size() > max_pending) {
        lost("the server stopped reading");
        return;
    }
    writing_.swap(pending_);
    pending_.clear();
    const std::uint64_t g = generation_;
    const auto done = [this, g](const std::error_code& e, std::size_t) {
        if (g != generation_) return;
        writing_.clear();
        if (e) {
            lost("writing to the stream: " + e.message());
            return;
        }
        write_pending();
    };
    if (tls_) {
        asio::async_write(*tls_, asio::buffer(writing_), done);
    } else {
        asio::async_write(*socket_, asio::buffer(writing_), done);
    }
}

void SignalKSource::close_stream() noexcept {
    keepalive_.cancel();
    engine_.reset();
    tls_.reset();
    if (socket_) {
        std::error_code ignored;
        socket_->close(ignored);
    }
    socket_.reset();
    pending_.clear();
    writing_.clear();
    unfed_.clear();
    heard_ = false;
    pinged_ = false;
}

bool SignalKSource::token_for(const std::string& url) const {
    if (options_.token.empty()) return false;
    // Only to the server configured: an endpoints document naming another host gets no token.
    const std::size_t at = url.find("://");
    if (at == std::string::npos) return false;
    const std::size_t end = url.find_first_of("/?", at + 3);
    const common::SetupResult<uri::Uri> u =
        uri::parse("x://" + url.substr(at + 3, end == std::string::npos ? end : end - at - 3));
    return u && u->host == options_.host;
}

std::string SignalKSource::silence() const {
    char text[64];
    std::snprintf(text, sizeof text, "nothing from the server for %.3g s",
                  2 * options_.keepalive_s);
    return text;
}

void SignalKSource::keep_alive(std::uint64_t g) {
    // A server gone without a word (its machine off, a cable out) leaves the socket open: a
    // ping when nothing came for keepalive_s, and the connection given up when nothing came
    // for another.
    keepalive_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(options_.keepalive_s)));
    keepalive_.async_wait([this, g](const std::error_code& e) {
        if (e || g != generation_ || !running_ || !engine_) return;
        if (heard_) {
            heard_ = false;
            pinged_ = false;
        } else if (pinged_) {
            lost(silence());
            return;
        } else {
            pinged_ = true;
            engine_->ping();
        }
        keep_alive(g);
    });
}

void SignalKSource::lost(const std::string& why) {
    ++generation_;
    close_stream();
    if (!running_) return;
    set_state(SourceState::reconnecting, why);
    backoff_s_ = backoff_s_ == 0.0 ? options_.reconnect_first_s
                                   : std::min(backoff_s_ * 2.0, options_.reconnect_max_s);
    timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(backoff_s_)));
    const std::uint64_t g = generation_;
    timer_.async_wait([this, g](const std::error_code& e) {
        if (e || g != generation_ || !running_) return;
        attempt();
    });
}

}  // namespace wake::ingest
