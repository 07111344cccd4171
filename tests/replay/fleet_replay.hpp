// Replaying a recorded log through the whole daemon: the real waked on ephemeral loopback ports,
// fed the log's lines over UDP in order, and the fleet it then tracks, as one FleetState and
// the counters of /metrics.
//
// Decoding a log needs no daemon (wake-decode and its goldens do that); what only a replay
// through waked shows is what the tracker makes of a real device's sentences together: which
// sentence sets the position last, whether true heading wins over course, which MMSIs become
// vessels and with which sizes and names, and what was rejected on the way. The fleet must
// not depend on timing, so the daemon runs with vessel classes that go stale at once
// (stale_after_s = 0: a stale vessel holds its pose, no dead reckoning after an observation)
// and are never removed, and the lines go out in small batches, each waited for on
// wake_datagrams_total, so that the kernel drops none of them.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "wake/v1/stream.pb.h"

namespace wake::replay {

/// A tests/replay/**/*.ref file: its header comment names the recording; `log = PATH` is the
/// log, relative to the corpora folder (../shared/corpora), or `./NAME` beside the reference for
/// a log of this tree's own; `origin = LAT, LON` the world
/// frame's origin (absent: the first position heard).
struct ReplayReference {
    /// How the log reaches waked (`source = …`): its lines sent as UDP datagrams (the default),
    /// or read by waked itself through its `file:` or `candump:` source at speed=max.
    enum class Feed : std::uint8_t { udp, file, candump };
    Feed feed = Feed::udp;
    std::filesystem::path file;
    std::string log_name;       ///< as written, e.g. "gpsd-daemon/saab-r4.log"
    std::filesystem::path log;  ///< the log's absolute path
    std::optional<double> origin_lat_deg;
    std::optional<double> origin_lon_deg;
};

/// Reads a reference; `error` says why not (file:line: problem) when it returns nothing.
std::optional<ReplayReference> read_reference(const std::filesystem::path& ref,
                                              const std::filesystem::path& corpora_dir,
                                              std::string& error);

struct ReplayResult {
    std::string error;  ///< empty when the replay went through
    std::size_t lines_sent = 0;
    wake::v1::FleetState fleet;
    std::string metrics;  ///< the /metrics body once every datagram sent was counted
    /// A log read by waked's own source: the particle reports of a second run under its log
    /// clock (`--clock log`), with the built-in vessel classes and seed 1, one JSON line every
    /// report_ticks ticks and at the end.
    std::vector<std::string> particle_reports;
};

/// Ticks between two particle reports of the log clock (10 s at 60 Hz).
inline constexpr int report_ticks = 600;

/// Starts `waked_bin`, sends the log's lines (not `#` comments, not blank lines, as gpsd's
/// test harness skips them) one datagram each, waits until waked has counted them all, takes
/// one FleetState with every vessel and the metrics, and stops waked by its PID.
ReplayResult replay_through_waked(const std::string& waked_bin, const ReplayReference& ref);

/// A source that waked receives live while something else plays the log onto it: `uri`
/// (`can://vcan0`) with `table` (TOML appended to the configuration, e.g. its
/// `[source."can://vcan0"]`), `play` run once waked is ready with the source's URI as waked
/// bound it (an ephemeral port filled in) and giving an error message or nothing, then waked
/// waited for until it has counted `expected_lines` lines and queued nothing more.
struct LiveSource {
    std::string uri;
    std::string table;
    std::function<std::string(const std::string& bound_uri)> play;
    std::size_t expected_lines = 0;
    std::chrono::seconds deadline{60};
};
ReplayResult replay_through_live_source(const std::string& waked_bin, const ReplayReference& ref,
                                        const LiveSource& source);

/// The golden text of a replay: one JSON line per vessel sorted by key, then the source's
/// counters (datagrams, kernel drops, lines, sentences, rejects, AIS reassembly drops) with its
/// URI replaced by "replay" (its port is ephemeral), then the vessel counts. Rounded so that it is
/// the same on every machine: lat/lon to 1e-7 degrees (1 cm), heading and speed to 0.01.
std::string fleet_chk(const ReplayReference& ref, const ReplayResult& result);

// What FleetState says is unknown: heading and speed are absent for a vessel whose sources
// gave none, position for one heard only through static data (proto/wake/v1/stream.proto).
using Vessel = wake::v1::FleetState::Vessel;
inline std::optional<double> lat_deg_of(const Vessel& v) {
    return v.has_lat_deg() ? std::optional{v.lat_deg()} : std::nullopt;
}
inline std::optional<double> lon_deg_of(const Vessel& v) {
    return v.has_lon_deg() ? std::optional{v.lon_deg()} : std::nullopt;
}
inline std::optional<double> heading_deg_of(const Vessel& v) {
    return v.has_heading_deg() ? std::optional{v.heading_deg()} : std::nullopt;
}
inline std::optional<double> speed_kn_of(const Vessel& v) {
    return v.has_speed_kn() ? std::optional{v.speed_kn()} : std::nullopt;
}

/// The vessel with this key, or null.
const wake::v1::FleetState::Vessel* find_vessel(const wake::v1::FleetState& fleet,
                                                const std::string& key);

/// The value of the first sample of /metrics whose name and labels start with `prefix`
/// (`wake_vessels `, `wake_datagrams_total{`); nothing if none.
std::optional<double> metric_value(const std::string& body, const std::string& prefix);

}  // namespace wake::replay
