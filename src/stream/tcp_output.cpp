// The stream server as an output; see tcp_output.hpp.
#include "stream/tcp_output.hpp"

#include <cctype>

#include "common/host_port.hpp"
#include "metrics/registry.hpp"
#include "stream/stream_uri.hpp"

namespace wake::stream {

namespace {

class TcpOutputKind final : public OutputKind {
public:
    [[nodiscard]] std::string_view scheme() const noexcept override { return "tcp"; }
    [[nodiscard]] std::string_view form() const noexcept override { return "tcp://HOST:PORT"; }
    [[nodiscard]] common::SetupResult<> check_uri(std::string_view uri) const override {
        return common::checked(parse_stream_uri(uri, UriRole::listen));
    }
    [[nodiscard]] common::SetupResult<std::shared_ptr<const OutputOptions>> read_options(
        config::TableReader* /*table*/) const override {
        // The stream's limits are the configuration's top-level stream_* keys
        // (daemon/daemon_config.cpp), which the daemon hands over as these options.
        return std::shared_ptr<const OutputOptions>{std::make_shared<TcpOutputOptions>()};
    }
    [[nodiscard]] std::unique_ptr<Output> make(const std::string& uri, const OutputOptions& options,
                                               OutputContext context) const override {
        return std::make_unique<TcpOutput>(uri, dynamic_cast<const TcpOutputOptions&>(options),
                                           std::move(context));
    }
};

asio::ip::tcp::endpoint endpoint_of(const std::string& uri) {
    // check_uri() took it: it parses.
    const auto parsed = parse_stream_uri(uri, UriRole::listen);
    return {parsed->addresses.front(), parsed->port};
}

}  // namespace

const OutputKind& tcp_output_kind() {
    static const TcpOutputKind kind;
    return kind;
}

TcpOutput::TcpOutput(std::string uri, const TcpOutputOptions& options, OutputContext context)
    : uri_(std::move(uri)) {
    server_ = std::make_unique<StreamServer>(
        // The limits' defaults are documented in stream_server.hpp and docs/daemon.md.
        context.executor, endpoint_of(uri_), options.server,
        [log = std::move(context.log)](LogLevel level, std::string_view line) {
            if (log) log(level, "stream: " + std::string{line});
        });
    // Full frames are built by the tick, over as many ticks as they take (frame_build.hpp).
    server_->set_deferred_frames(true);
}

common::SetupResult<> TcpOutput::start() {
    return common::opened(server_->start());
}

void TcpOutput::stop() noexcept {
    server_->stop();
}

std::string TcpOutput::bound_uri() const {
    const auto ep = server_->local_endpoint();
    return "tcp://" + common::host_port(ep.address().to_string(), ep.port());
}

void TcpOutput::add_metrics(metrics::Registry& registry) const {
    add_stream_server_metrics(registry, *server_, "wake_stream", "Stream");
}

void add_stream_server_metrics(metrics::Registry& registry, const StreamServer& server,
                               const std::string& prefix, const std::string& port) {
    using metrics::Type;
    const auto f = [prefix](const char* suffix) { return prefix + suffix; };
    std::string lower = port;
    if (!lower.empty())
        lower[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(lower[0])));
    registry.family(f("_frames_total"), Type::counter, port + " frames per client and outcome");
    registry.family(f("_clients"), Type::gauge, port + " clients connected");
    registry.family(f("_frames_dropped_total"), Type::counter,
                    "Frames dropped for slow clients, all clients");
    registry.family(f("_bytes_total"), Type::counter, port + " bytes written, all clients");
    registry.family(f("_live_sets_total"), Type::counter,
                    "Live-set snapshots queued for births clients (subscribing, or after lost "
                    "ticks)");
    registry.family(f("_resubscribes_total"), Type::counter,
                    "Subscribes on connections already subscribed, by outcome (births changes "
                    "deferred to stream_resubscribe_interval_s)");
    registry.family(f("_client_live_sets_total"), Type::counter,
                    "Live-set snapshots queued, per births client");
    registry.family(f("_disconnects_total"), Type::counter,
                    port + " clients disconnected, per reason");
    registry.family(f("_accept_errors_total"), Type::counter,
                    "Failed accepts on the " + lower + " port (EMFILE: descriptors exhausted)");
    registry.family(f("_log_lines_suppressed_total"), Type::counter,
                    port + " log lines about peers left out by the rate limit");
    registry.add_collector([&server, f](metrics::Samples& m) {
        const std::vector<ClientStats> clients = server.client_stats();
        for (const ClientStats& c : clients) {
            const std::string client =
                "client=\"" + std::to_string(c.id) + "\",peer=\"" + metrics::escape(c.peer) + "\"";
            m.add(f("_frames_total"), static_cast<double>(c.frames_sent),
                  client + ",outcome=\"sent\"");
            m.add(f("_frames_total"), static_cast<double>(c.frames_dropped),
                  client + ",outcome=\"dropped\"");
            if (c.births) {
                m.add(f("_client_live_sets_total"), static_cast<double>(c.live_sets_sent), client);
            }
        }
        const StreamServerStats st = server.stats();
        m.add(f("_clients"), static_cast<double>(st.clients_connected));
        m.add(f("_frames_dropped_total"), static_cast<double>(st.frames_dropped));
        m.add(f("_bytes_total"), static_cast<double>(st.bytes_sent));
        m.add(f("_live_sets_total"), static_cast<double>(st.live_sets_sent));
        for (std::size_t o = 0; o < resubscribe_outcome_count; ++o) {
            m.add(f("_resubscribes_total"), static_cast<double>(st.resubscribes[o]),
                  std::string{"outcome=\""} +
                      resubscribe_outcome_name(static_cast<ResubscribeOutcome>(o)) + "\"");
        }
        for (std::size_t r = 0; r < disconnect_reason_count; ++r) {
            m.add(f("_disconnects_total"), static_cast<double>(st.disconnects[r]),
                  std::string{"reason=\""} +
                      disconnect_reason_name(static_cast<DisconnectReason>(r)) + "\"");
        }
        m.add(f("_accept_errors_total"), static_cast<double>(st.accept_errors));
        m.add(f("_log_lines_suppressed_total"), static_cast<double>(st.log_lines_suppressed));
    });
}

}  // namespace wake::stream
