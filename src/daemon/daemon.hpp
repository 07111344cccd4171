// waked: the configuration, the pipeline it builds (pipeline.hpp), the metrics endpoint and
// the signals. The daemon relays nothing: once it has built the pipeline it only starts it,
// stops it and, on SIGHUP, hands it the configuration read again.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <asio/io_context.hpp>
#include <asio/signal_set.hpp>

#include "daemon/daemon_config.hpp"
#include "daemon/metrics_server.hpp"
#include "daemon/pipeline.hpp"
#include "metrics/registry.hpp"

namespace wake::daemon {

class Daemon {
public:
    Daemon(asio::io_context& io, DaemonConfig config);
    ~Daemon();

    /// Opens every socket; on failure, says which and why, and leaves nothing open.
    [[nodiscard]] SetupResult<> start();
    /// The readiness line: `waked ready stream=… sources=… metrics=…[ outputs=…]`.
    [[nodiscard]] std::string ready_line() const;
    /// Stops the pipeline and the metrics endpoint; io.run() then returns. Says STOPPING=1 to
    /// the service manager first.
    void stop();
    /// SIGHUP: re-reads the configuration file's vessels and emitter parameters, between
    /// RELOADING=1 and READY=1 to the service manager (service_notify.hpp).
    void reload();

    /// The text of /metrics.
    [[nodiscard]] std::string metrics_text() const { return registry_.text(); }

private:
    void await_signal();
    /// reload()'s work; what came of it, for the service manager's status line.
    std::string reload_configuration();
    /// The daemon's own families: reloads, libprotobuf's log, the metrics endpoint's.
    void add_metrics();

    asio::io_context& io_;
    DaemonConfig config_;
    metrics::Registry registry_;
    Pipeline pipeline_;
    std::unique_ptr<MetricsServer> metrics_;
    asio::signal_set signals_;
    std::uint64_t reloads_ = 0;
    // Failed reloads by reason: no file to read, then ConfigError::Kind's (unreadable, syntax,
    // invalid), in that order (wake_config_reload_failures_total).
    std::array<std::uint64_t, 4> reload_failures_{};
    bool stopping_ = false;
};

}  // namespace wake::daemon
