// libprotobuf's own log lines, kept within bounds.
//
// libprotobuf writes one ERROR line to stderr for every string field it parses that is not
// valid UTF-8 ("String field 'wake.v1.Subscribe.vessel_keys' contains invalid UTF-8 data
// when parsing a protocol buffer..."), whatever the caller does with the failed parse: 10,000
// such datagrams made 2.1 MB of log in 0.5 s. The message is already rejected and counted by
// whoever parsed it; this handler routes libprotobuf's lines to spdlog at most a few per
// interval, says how many it left out, and counts them all for /metrics.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::daemon {

struct ProtobufLogOptions {
    /// Lines written per interval; the rest are counted and summed up in the next line.
    std::size_t lines_per_interval = 5;
    std::chrono::steady_clock::duration interval = std::chrono::seconds{10};
};

struct ProtobufLogStats {
    std::uint64_t messages = 0;    ///< every line libprotobuf logged since installation
    std::uint64_t suppressed = 0;  ///< of those, not written
};

/// Installs the process-wide handler (google::protobuf::SetLogHandler). Call once, before
/// anything parses; calling again replaces the options and keeps the counts.
void install_protobuf_log_handler(ProtobufLogOptions options = {});

[[nodiscard]] ProtobufLogStats protobuf_log_stats() noexcept;

/// Its families (lines logged, lines left out) and their collector.
void add_protobuf_log_metrics(metrics::Registry& registry);

}  // namespace wake::daemon
