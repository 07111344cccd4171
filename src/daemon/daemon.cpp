// waked's configuration, pipeline, metrics endpoint and signals; see daemon.hpp.
#include "daemon/daemon.hpp"

#include <csignal>

#include <spdlog/spdlog.h>

#include "common/host_port.hpp"
#include "config/config_error.hpp"
#include "daemon/journal_log.hpp"
#include "daemon/protobuf_log.hpp"
#include "daemon/service_notify.hpp"
#include "stream/stream_uri.hpp"

namespace wake::daemon {

namespace {

SetupResult<asio::ip::tcp::endpoint> http_endpoint(const std::string& uri) {
    // http:// carries HOST:PORT as tcp:// does; the stream's parser reads it once the scheme
    // is swapped.
    std::string text = uri;
    if (text.rfind("http://", 0) == 0) text = "tcp://" + text.substr(7);
    const auto parsed = stream::parse_stream_uri(text, stream::UriRole::listen);
    if (!parsed) return SetupError{uri + ": " + parsed.error().message};
    return asio::ip::tcp::endpoint{parsed->addresses.front(), parsed->port};
}

}  // namespace

Daemon::Daemon(asio::io_context& io, DaemonConfig config)
    : io_(io),
      config_(std::move(config)),
      pipeline_(io, config_),
      signals_(io, SIGINT, SIGTERM, SIGHUP) {}

Daemon::~Daemon() {
    pipeline_.stop();
}

SetupResult<> Daemon::start() {
    if (!config_.metrics.empty()) {
        SetupResult<asio::ip::tcp::endpoint> metrics_ep = http_endpoint(config_.metrics);
        if (!metrics_ep) return std::move(metrics_ep).error();
        metrics_ = std::make_unique<MetricsServer>(
            io_.get_executor(), *metrics_ep, [this] { return registry_.text(); },
            config_.metrics_options, log_to_spdlog);
        if (const std::error_code ec = metrics_->start()) {
            return SetupError{"metrics " + config_.metrics + ": cannot listen: " + ec.message(),
                              SetupError::Kind::unreadable};
        }
    }
    // The log clock's pipeline ends on its own once every log has ended, and waked with it.
    if (SetupResult<> started = pipeline_.start([this] { stop(); }); !started) {
        if (metrics_) metrics_->stop();
        return started;
    }
    pipeline_.add_metrics(registry_);
    add_metrics();
    await_signal();
    return {};
}

std::string Daemon::ready_line() const {
    std::string line = "waked ready " + pipeline_.stream_and_sources_fields();
    if (metrics_) {
        const auto m = metrics_->local_endpoint();
        line += " metrics=http://" + common::host_port(m.address().to_string(), m.port());
    }
    return line + pipeline_.outputs_field();
}

void Daemon::stop() {
    if (stopping_) return;
    notify_stopping();
    // A signal wait that had already completed when cancelled below still runs, with success:
    // it checks stopping_ before it waits again.
    stopping_ = true;
    std::error_code ignored;
    signals_.cancel(ignored);
    pipeline_.stop();
    if (metrics_) metrics_->stop();
}

void Daemon::await_signal() {
    signals_.async_wait([this](const std::error_code& ec, int signo) {
        // A wait that completed before stop() cancelled it may run after: it must not wait
        // again, or io.run() would never return.
        if (ec || stopping_) return;
        if (signo == SIGHUP) {
            reload();
            await_signal();
            return;
        }
        spdlog::info("signal {}: stopping", signo);
        stop();
    });
}

void Daemon::reload() {
    // RELOADING=1 … READY=1 whatever comes of it: a reload that fails keeps the running
    // configuration, so the service is as ready after it as before.
    notify_reloading();
    notify_ready(ready_line() + "; SIGHUP: " + reload_configuration());
}

std::string Daemon::reload_configuration() {
    if (config_.file.empty()) {
        ++reload_failures_[0];
        spdlog::warn("SIGHUP: no configuration file to reload");
        return "no configuration file to reload";
    }
    try {
        SetupResult<DaemonConfig> loaded = load_daemon_config(config_.file);
        if (!loaded) {
            const SetupError& e = loaded.error();
            ++reload_failures_[1 + static_cast<std::size_t>(e.kind)];
            spdlog::error("SIGHUP: {} (keeping the running configuration)", e.message);
            return "reload failed, running configuration kept: " + e.message;
        }
        const DaemonConfig& fresh = *loaded;
        pipeline_.reconfigure(fresh);
        ++reloads_;
        spdlog::info("SIGHUP: reloaded {} ({} classes, {} known vessels)", config_.file,
                     pipeline_.class_count(), fresh.tracker.known.size());
        return "reloaded " + config_.file;
    } catch (const std::exception& e) {
        // Anything else a reader may throw (memory, a library's own error): the reload fails
        // as a file that does not load, and never leaves the signal's handler.
        ++reload_failures_[1 + static_cast<std::size_t>(SetupError::Kind::invalid)];
        spdlog::error("SIGHUP: {}: {} (keeping the running configuration)", config_.file, e.what());
        return "reload failed, running configuration kept: " + config_.file + ": " + e.what();
    }
}

void Daemon::add_metrics() {
    if (metrics_) metrics_->add_metrics(registry_);
    add_protobuf_log_metrics(registry_);
    using metrics::Type;
    registry_.family("wake_config_reloads_total", Type::counter, "SIGHUP reloads");
    registry_.family("wake_config_reload_failures_total", Type::counter,
                     "SIGHUP reloads that failed, the running configuration kept, by reason");
    registry_.add_collector([this](metrics::Samples& m) {
        m.add("wake_config_reloads_total", static_cast<double>(reloads_));
        constexpr std::array<const char*, 4> failure_reasons{
            "no_file", common::kind_name(SetupError::Kind::unreadable),
            common::kind_name(SetupError::Kind::syntax),
            common::kind_name(SetupError::Kind::invalid)};
        for (std::size_t i = 0; i < failure_reasons.size(); ++i) {
            m.add("wake_config_reload_failures_total", static_cast<double>(reload_failures_[i]),
                  std::string{"reason=\""} + failure_reasons[i] + "\"");
        }
    });
}

}  // namespace wake::daemon
