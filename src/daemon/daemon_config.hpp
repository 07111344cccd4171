// waked's configuration: config/waked.toml, documented key by key in that file.
#pragma once

#include "model/fleet.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/setup_error.hpp"
#include "daemon/metrics_server.hpp"
#include "ingest/source_kind.hpp"
#include "model/geo_frame.hpp"
#include "model/vessel_class.hpp"
#include "stream/output_kind.hpp"
#include "stream/stream_server.hpp"
#include "track/tracker.hpp"

namespace wake::daemon {

using common::SetupError;
using common::SetupResult;

/// A feed: what every source has (the daemon's keys of `[source."URI"]`) and what its kind
/// read of the rest (ingest/source_kind.hpp).
struct SourceConfig {
    std::string uri;              ///< udp://HOST:PORT, …: one of ingest::source_kinds()
    int priority = 0;             ///< higher wins a field (track/tracker.hpp)
    std::string own_key = "own";  ///< vessel key of this feed's own-ship sentences
    std::string own_class{};      ///< vessel class of that ship; empty: the default class
    /// The kind of `uri`, and its options (its defaults when it has no table).
    const ingest::SourceKind* kind = nullptr;
    std::shared_ptr<const ingest::SourceOptions> options;
};

/// An output after the stream: a URI of one of stream::output_kinds() and what its kind read of
/// `[output."URI"]`.
struct OutputConfig {
    std::string uri;
    const stream::OutputKind* kind = nullptr;
    std::shared_ptr<const stream::OutputOptions> options;
};

/// `uri` as a source with the daemon's defaults and its kind's (what it refers to looked up in
/// `config`, where given), or the kind's message if no kind takes it.
[[nodiscard]] SetupResult<SourceConfig> default_source(
    const std::string& uri, const ingest::ConfigDocument* config = nullptr);

struct DaemonConfig {
    std::string file;  ///< where it was read from ("" for the built-in defaults)
    /// The whole file, for what sources given on the command line refer to (register maps).
    ingest::ConfigDocument document;
    double tick_hz = 60.0;
    std::uint64_t seed = 1;
    /// Live particles of the whole fleet at most (model::Fleet's pool); the model thins the
    /// least important vessels' wakes when demand would pass 90 % of it.
    std::uint64_t particle_budget = model::default_particle_budget;
    /// Particle births per second of the whole fleet at most: the tick's cost is its births.
    double births_budget_per_s = model::default_births_budget_per_s;
    /// Threads for the tick's per-vessel work, the tick thread included; 0 ("auto"): one per
    /// hardware thread, at most 8.
    unsigned threads = 0;
    /// SCHED_FIFO at this priority (1-99) for the tick thread, its workers and the receive
    /// threads, where the process may (root, CAP_SYS_NICE, or RLIMIT_RTPRIO at least this); 0:
    /// the normal scheduler. The full frames' thread stays below them (nice 10) either way.
    int realtime_priority = 0;
    /// The stream server, the first output (tcp://HOST:PORT).
    std::string stream = "tcp://127.0.0.1:7878";
    /// Outputs besides the stream (`outputs = [...]`), in order.
    std::vector<OutputConfig> outputs;
    std::string metrics = "http://127.0.0.1:9187";  ///< empty: no metrics endpoint
    /// Connection limits of the two servers (stream_* and metrics_* keys).
    stream::StreamServerOptions stream_options{};
    MetricsServerOptions metrics_options{};
    double log_interval_s = 5.0;
    /// `clock = "log"`: the simulation follows the logs it reads (every source a candump: or
    /// file: log), a tick at a time as fast as it computes, each tick taking what the logs hold
    /// up to its time, and waked stops once every log has ended: the same logs, seed and
    /// configuration give the same fleet and particles at every tick, on any machine.
    bool log_clock = false;
    /// With the log clock: every this many ticks (and at the end), one JSON line on stdout with
    /// each vessel's live particles per emitter. 0: none.
    std::uint64_t report_every_ticks = 0;
    std::optional<model::Geodetic> origin;  ///< absent: the first position heard
    std::vector<SourceConfig> sources = {default_source("udp://127.0.0.1:10110").value()};
    /// Decoded observations that may wait for the tick, per source (ingest/observation_queue.hpp);
    /// more are dropped and counted.
    std::size_t source_queue_limit = 65'536;
    track::TrackerConfig tracker;
    std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
};

/// Reads `file`: the configuration, or the first problem (`file:line: key: problem`, of kind
/// unreadable, syntax or invalid).
[[nodiscard]] SetupResult<DaemonConfig> load_daemon_config(const std::string& file);

/// Replaces the sources with `uris` (command-line --source), keeping per-source options of
/// URIs the file also lists; the problem with the first URI no kind takes.
[[nodiscard]] SetupResult<> override_sources(DaemonConfig& config,
                                             const std::vector<std::string>& uris);

/// Replaces the outputs with `uris` (command-line --output), keeping the options of URIs the
/// file also lists; the problem with the first URI no kind takes (or the stream server's
/// tcp://, which is --stream).
[[nodiscard]] SetupResult<> override_outputs(DaemonConfig& config,
                                             const std::vector<std::string>& uris);
/// Adds `uri` to the outputs with its kind's defaults (--web), unless listed already (then
/// it keeps the file's options).
[[nodiscard]] SetupResult<> add_output(DaemonConfig& config, const std::string& uri);

}  // namespace wake::daemon
