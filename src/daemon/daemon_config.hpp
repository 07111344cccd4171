// waked's configuration: config/waked.toml, documented key by key in that file.
#pragma once

#include "model/fleet.hpp"

#include <optional>
#include <string>
#include <vector>

#include "codec/framing.hpp"
#include "daemon/metrics_server.hpp"
#include "model/geo_frame.hpp"
#include "model/vessel_class.hpp"
#include "stream/stream_server.hpp"
#include "track/tracker.hpp"

namespace wake::daemon {

struct SourceConfig {
    std::string uri;              ///< udp://HOST:PORT
    int priority = 0;             ///< higher wins a field (track/tracker.hpp)
    std::string own_key = "own";  ///< vessel key of this feed's own-ship sentences
    std::string own_class{};      ///< vessel class of that ship; empty: the default class
    bool require_checksum = false;
    int receive_buffer_bytes = 0;  ///< SO_RCVBUF; 0: the kernel's default
    /// Longest sentence accepted, with `$`/`!` and CRLF, tag block apart (codec/framing.hpp).
    std::size_t max_sentence_length = codec::nmea::max_sentence_length;
};

struct DaemonConfig {
    std::string file;  ///< where it was read from ("" for the built-in defaults)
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
    std::string stream = "tcp://127.0.0.1:7878";
    std::string metrics = "http://127.0.0.1:9187";  ///< empty: no metrics endpoint
    /// Connection limits of the two servers (stream_* and metrics_* keys).
    stream::StreamServerOptions stream_options{};
    MetricsServerOptions metrics_options{};
    double log_interval_s = 5.0;
    std::optional<model::Geodetic> origin;  ///< absent: the first position heard
    std::vector<SourceConfig> sources = {{"udp://127.0.0.1:10110"}};
    /// Decoded observations that may wait for the tick, per source (ingest/observation_queue.hpp);
    /// more are dropped and counted.
    std::size_t source_queue_limit = 65'536;
    track::TrackerConfig tracker;
    std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
};

/// Reads `file`; throws config::ConfigError (`file:line: key: problem`).
[[nodiscard]] DaemonConfig load_daemon_config(const std::string& file);

/// Replaces the sources with `uris` (command-line --source), keeping per-source options of
/// URIs the file also lists.
void override_sources(DaemonConfig& config, const std::vector<std::string>& uris);

}  // namespace wake::daemon
