// The web port; see web_output.hpp.
#include "web/web_output.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <map>
#include <utility>

#include <google/protobuf/util/json_util.h>
#include <asio/ip/address.hpp>

#include "common/host_port.hpp"
#include "config/toml_reader.hpp"
#include "metrics/registry.hpp"
#include "stream/encoder.hpp"
#include "stream/log_limiter.hpp"
#include "stream/stream_uri.hpp"
#include "stream/tcp_output.hpp"
#include "wake/v1/stream.pb.h"
#include "web/assets.hpp"
#include "web/metrics_json.hpp"
#include "web/web_transport.hpp"

namespace wake::web {

namespace {

// Peer-caused log lines (refused requests): as the stream port's.
constexpr std::size_t peer_log_lines = 50;
constexpr auto peer_log_interval = std::chrono::seconds{10};
// /api/fleet requests waiting for the next tick, at most: beyond, a request is answered 503
// at once (a tick answers them all; this bounds what a flood of them holds between two).
constexpr std::size_t max_fleet_requests = 256;

/// What every response carries: nothing of it is cached (the page is built into this very
/// binary, the API is live), nothing is sniffed, the page reaches nothing but this port, and
/// each connection carries one request (websocketpp answers one).
void common_headers(HttpResponse& r) {
    r.headers.emplace_back("Cache-Control", "no-cache");
    r.headers.emplace_back("X-Content-Type-Options", "nosniff");
    r.headers.emplace_back("Referrer-Policy", "no-referrer");
    r.headers.emplace_back("Content-Security-Policy",
                           "default-src 'self'; connect-src 'self'; img-src 'self' data:; "
                           "frame-ancestors 'none'");
    r.headers.emplace_back("Connection", "close");
}

HttpResponse plain(int status, std::string body) {
    HttpResponse r;
    r.status = status;
    r.content_type = "text/plain; charset=utf-8";
    r.body = std::move(body);
    r.body += '\n';
    common_headers(r);
    return r;
}

HttpResponse json_response(std::string body) {
    HttpResponse r;
    r.content_type = "application/json";
    r.body = std::move(body);
    common_headers(r);
    return r;
}

/// The name part of a Host header ("[::1]:8080" → "::1", "a.local:80" → "a.local").
std::string host_name(std::string_view host) {
    if (!host.empty() && host.front() == '[') {
        const std::size_t close = host.find(']');
        return std::string{host.substr(1, close == std::string_view::npos ? host.npos : close - 1)};
    }
    return std::string{host.substr(0, host.rfind(':'))};
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

}  // namespace

/// The requests the web port answers itself, and the handshakes it lets through.
class WebSite final : public Site {
public:
    WebSite(const WebOutputOptions& options, net::LogSink log) : log_(std::move(log)) {
        for (const std::string& o : options.allowed_origins) origins_.push_back(lower(o));
        for (const std::string& h : options.allowed_hosts) hosts_.push_back(lower(h));
    }

    std::optional<HttpResponse> http(const HttpRequest& request, Respond respond) override {
        if (std::optional<HttpResponse> refused = refuse(request)) return counted(*refused);
        if (request.method != "GET" && request.method != "HEAD") {
            HttpResponse r = plain(405, "only GET and HEAD");
            r.headers.emplace_back("Allow", "GET, HEAD");
            return counted(r);
        }
        const std::string_view path = path_of(request.resource);
        if (path == "/api/fleet") {
            if (fleet_waiting_.size() >= max_fleet_requests) {
                return counted(plain(503, "too many requests waiting for the tick"));
            }
            fleet_waiting_.push_back(std::move(respond));
            return std::nullopt;
        }
        if (path == "/api/sources" || path == "/api/metrics") {
            const std::string text = registry_ != nullptr ? registry_->text() : std::string{};
            return counted(
                json_response(path == "/api/sources" ? sources_json(text) : metrics_json(text)));
        }
        for (const Asset& a : assets()) {
            if (a.path == path) {
                HttpResponse r;
                r.content_type = std::string{a.content_type};
                if (request.method == "GET") r.body = std::string{a.bytes};
                common_headers(r);
                return counted(r);
            }
        }
        return counted(plain(404, "not found"));
    }

    std::optional<HttpResponse> upgrade(const HttpRequest& request) override {
        if (std::optional<HttpResponse> refused = refuse(request)) return counted(*refused);
        if (path_of(request.resource) != "/stream") {
            return counted(plain(404, "the stream is at /stream"));
        }
        ++upgrades_;
        return std::nullopt;
    }

    /// The tick: the waiting /api/fleet requests get its FleetState.
    void answer_fleet(const stream::Snapshot& snap) {
        if (fleet_waiting_.empty()) return;
        v1::FleetState fleet;
        stream::encode_fleet_state(snap, stream::VesselFilter{}, fleet);
        std::string json;
        (void)google::protobuf::util::MessageToJsonString(fleet, &json);
        const std::string body = "{\"fleet\":" + (json.empty() ? std::string{"{}"} : json) + "}";
        std::vector<Respond> waiting = std::move(fleet_waiting_);
        fleet_waiting_.clear();
        for (Respond& r : waiting) r(counted(json_response(body)));
    }

    [[nodiscard]] bool fleet_wanted() const noexcept { return !fleet_waiting_.empty(); }
    void set_registry(const metrics::Registry* r) noexcept { registry_ = r; }

    void add_metrics(metrics::Registry& registry) const {
        registry.family("wake_web_requests_total", metrics::Type::counter,
                        "Web port requests answered (WebSocket handshakes refused included), "
                        "per HTTP status");
        registry.family("wake_web_upgrades_total", metrics::Type::counter,
                        "WebSocket handshakes accepted on the web port");
        registry.add_collector([this](metrics::Samples& m) {
            for (const auto& [status, n] : by_status_) {
                m.add("wake_web_requests_total", static_cast<double>(n),
                      "status=\"" + std::to_string(status) + "\"");
            }
            m.add("wake_web_upgrades_total", static_cast<double>(upgrades_));
        });
    }

private:
    static std::string_view path_of(std::string_view resource) {
        return resource.substr(0, resource.find('?'));
    }

    /// The refusal a request earns by its Host or Origin, if any.
    [[nodiscard]] std::optional<HttpResponse> refuse(const HttpRequest& request) {
        const std::string name = lower(host_name(request.host));
        std::error_code ec;
        (void)asio::ip::make_address(name, ec);
        const bool host_ok = !ec || name == "localhost" ||
                             std::find(hosts_.begin(), hosts_.end(), name) != hosts_.end();
        if (!host_ok) {
            log_refusal("Host \"" + request.host + "\" is not an address or an allowed_hosts name");
            return plain(421, "this host name is not served here (allowed_hosts)");
        }
        // Browsers send Origin with every WebSocket handshake and cross-origin request; tools
        // (curl, scripts) send none and are not a page of another site.
        if (request.origin.empty()) return std::nullopt;
        const std::string origin = lower(request.origin);
        // The page's own origin, served here or through a proxy that adds TLS in front.
        if (origin == "http://" + lower(request.host) ||
            origin == "https://" + lower(request.host) ||
            std::find(origins_.begin(), origins_.end(), origin) != origins_.end()) {
            return std::nullopt;
        }
        log_refusal("Origin \"" + request.origin + "\" refused for " + request.resource);
        return plain(403, "this origin may not use the stream (allowed_origins)");
    }

    void log_refusal(const std::string& line) {
        if (log_ && peer_log_.admit()) {
            log_(net::LogLevel::warn, "web: " + line + peer_log_.suppressed_note());
        }
    }

    HttpResponse counted(HttpResponse r) {
        ++by_status_[r.status];
        return r;
    }

    net::LogSink log_;
    std::vector<std::string> origins_;
    std::vector<std::string> hosts_;
    std::vector<Respond> fleet_waiting_;
    const metrics::Registry* registry_ = nullptr;
    std::map<int, std::uint64_t> by_status_;
    std::uint64_t upgrades_ = 0;
    stream::LogLimiter peer_log_{peer_log_lines, peer_log_interval};
};

namespace {

common::SetupResult<stream::StreamUri> parse_web_uri(std::string_view uri) {
    // http:// carries HOST:PORT as tcp:// does.
    if (uri.rfind("http://", 0) != 0) {
        return common::SetupError{"expected http://HOST:PORT, got " + std::string{uri}};
    }
    return stream::parse_stream_uri("tcp://" + std::string{uri.substr(7)}, stream::UriRole::listen);
}

class WebOutputKind final : public stream::OutputKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "http"; }
    [[nodiscard]] std::string_view form() const noexcept override { return "http://HOST:PORT"; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_web_uri(uri));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const stream::OutputOptions>> read_options(
        config::TableReader* table) const override {
        auto o = std::make_shared<WebOutputOptions>();
        if (table != nullptr) {
            table->texts("allowed_origins", o->allowed_origins)
                .texts("allowed_hosts", o->allowed_hosts);
            if (auto s = table->status(); !s) return s.error();
        }
        return std::shared_ptr<const stream::OutputOptions>{std::move(o)};
    }
    [[nodiscard]] std::unique_ptr<stream::Output> make(
        const std::string& uri, const stream::OutputOptions& options,
        stream::OutputContext context) const override {
        return std::make_unique<WebOutput>(uri, dynamic_cast<const WebOutputOptions&>(options),
                                           std::move(context));
    }
};

}  // namespace

const stream::OutputKind& web_output_kind() {
    static const WebOutputKind kind;
    return kind;
}

WebOutput::WebOutput(std::string uri, const WebOutputOptions& options,
                     stream::OutputContext context)
    : uri_(std::move(uri)), site_(std::make_shared<WebSite>(options, context.log)) {
    const auto parsed = parse_web_uri(uri_);  // check_uri() took it: it parses
    std::shared_ptr<WebSite> site = site_;
    server_ = std::make_unique<stream::StreamServer>(
        context.executor, asio::ip::tcp::endpoint{parsed->addresses.front(), parsed->port},
        context.stream_limits,
        [log = context.log](net::LogLevel level, std::string_view line) {
            if (log) log(level, "web: " + std::string{line});
        },
        "web",
        [site](asio::ip::tcp::socket socket) { return web_transport(std::move(socket), site); });
    server_->set_deferred_frames(true);
}

WebOutput::~WebOutput() = default;

common::SetupResult<> WebOutput::start() {
    return common::opened(server_->start());
}

void WebOutput::stop() noexcept {
    server_->stop();
}

std::string WebOutput::bound_uri() const {
    const auto ep = server_->local_endpoint();
    return "http://" + common::host_port(ep.address().to_string(), ep.port());
}

bool WebOutput::active() const noexcept {
    return server_->client_count() > 0 || site_->fleet_wanted();
}

stream::SnapshotContent WebOutput::publish_fleet(const stream::Snapshot& snap) {
    site_->answer_fleet(snap);
    return server_->publish_fleet(snap);
}

void WebOutput::publish_particles(const stream::Snapshot& snap) {
    server_->publish_particles(snap);
}

std::vector<stream::FrameRequest> WebOutput::take_frame_requests() {
    return server_->take_frame_requests();
}

void WebOutput::deliver_frames(const std::vector<stream::FrameRequest>& requests,
                               const std::vector<stream::SharedBytes>& frames) {
    server_->deliver_frames(requests, frames);
}

void WebOutput::add_metrics(metrics::Registry& registry) const {
    stream::add_stream_server_metrics(registry, *server_, "wake_web", "Web");
    site_->add_metrics(registry);
    site_->set_registry(&registry);
}

}  // namespace wake::web
