// The rate-limited libprotobuf log handler; see protobuf_log.hpp.
#include "daemon/protobuf_log.hpp"

#include "metrics/registry.hpp"

#include <mutex>
#include <string>

#include <google/protobuf/stubs/logging.h>
#include <spdlog/spdlog.h>

#include "stream/log_limiter.hpp"

namespace wake::daemon {

namespace {

// libprotobuf may log from any thread that parses; the handler is a plain function, so its
// state lives here, behind a mutex (contended only while something floods it anyway).
struct HandlerState {
    std::mutex mutex;
    stream::LogLimiter limiter{5, std::chrono::seconds{10}};
    ProtobufLogStats stats;
};

HandlerState& state() {
    static HandlerState s;
    return s;
}

void handle(google::protobuf::LogLevel level, const char* filename, int line,
            const std::string& message) {
    HandlerState& s = state();
    std::string note;
    {
        const std::lock_guard lock{s.mutex};
        ++s.stats.messages;
        // A FATAL line precedes libprotobuf's abort: never hold it back.
        if (level != google::protobuf::LOGLEVEL_FATAL && !s.limiter.admit()) {
            ++s.stats.suppressed;
            return;
        }
        note = s.limiter.suppressed_note();
    }
    const spdlog::level::level_enum to = [&] {
        switch (level) {
            case google::protobuf::LOGLEVEL_INFO:
                return spdlog::level::info;
            case google::protobuf::LOGLEVEL_WARNING:
                return spdlog::level::warn;
            case google::protobuf::LOGLEVEL_ERROR:
                return spdlog::level::err;
            case google::protobuf::LOGLEVEL_FATAL:
                break;
        }
        return spdlog::level::critical;
    }();
    spdlog::log(to, "protobuf: {} ({}:{}){}", message, filename != nullptr ? filename : "?", line,
                note);
}

}  // namespace

void install_protobuf_log_handler(ProtobufLogOptions options) {
    HandlerState& s = state();
    {
        const std::lock_guard lock{s.mutex};
        s.limiter = stream::LogLimiter{options.lines_per_interval, options.interval};
    }
    google::protobuf::SetLogHandler(&handle);
}

ProtobufLogStats protobuf_log_stats() noexcept {
    HandlerState& s = state();
    const std::lock_guard lock{s.mutex};
    return s.stats;
}

void add_protobuf_log_metrics(metrics::Registry& registry) {
    using metrics::Type;
    registry.family("wake_protobuf_log_messages_total", Type::counter,
                    "Lines libprotobuf logged (invalid UTF-8 strings in input), written or not");
    registry.family("wake_protobuf_log_suppressed_total", Type::counter,
                    "Lines of libprotobuf left out of the log by the rate limit");
    registry.add_collector([](metrics::Samples& m) {
        const ProtobufLogStats pl = protobuf_log_stats();
        m.add("wake_protobuf_log_messages_total", static_cast<double>(pl.messages));
        m.add("wake_protobuf_log_suppressed_total", static_cast<double>(pl.suppressed));
    });
}

}  // namespace wake::daemon
