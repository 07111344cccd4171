// Recorded feeds played as live ones: a log file read line by line at its own timing.
//
//   candump:PATH[?speed=X|max][&loop=N|i]   a can-utils candump log (any of its forms, see
//       codec/candump.hpp) of an NMEA 2000 bus, each frame at its stamp; its frames decoded
//       by codec/n2k.hpp, the bus's other PGNs counted as unsupported_pgn. A log without
//       stamps (candump's screen form without -t) plays as fast as it reads.
//   file:PATH[?speed=X|max][&rate=LINES_PER_S][&loop=N|i]   an NMEA 0183 / AIS log, one
//       sentence per line (gpsd's `#` comment lines skipped; what a log appends after a
//       sentence's `*hh`, such as USCG NAIS station data, dropped as gpsd does), paced by the
//       times its sentences carry (RMC, GGA, GLL, ZDA…: the lines between two timed ones go
//       with the earlier), or at `rate` lines a second; a log with neither plays as fast as it
//       reads.
//
// `speed` divides the log's timing (default 1; `max`: no waiting); `loop=N` plays the file N
// times (default 1, `i` without end), as canplayer's -l. At the end of the file the source
// stops, state `stopped` with "end of file (N plays)" as its reason, and the daemon goes on.
// Lines longer than 1,024 bytes are rejected whole (too_long) without being held. A stamp
// that jumps more than an hour from the one before, forward or back, is counted and played as
// if no time had passed (LogTimeline, log_pacer.hpp), paced or under the daemon's log clock.
//
// Runs on the thread of the executor it is given, as UdpSource does: name(), bound_uri(),
// state(), state_reason() and stats() may be called from any thread.
#pragma once

#include <asio/any_io_executor.hpp>
#include <asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <optional>
#include <string>

#include "codec/decoder.hpp"
#include "codec/n2k.hpp"
#include "ingest/log_pacer.hpp"
#include "ingest/source.hpp"
#include "ingest/source_kind.hpp"

namespace wake::ingest {

/// The `candump` and `file` kinds.
[[nodiscard]] const SourceKind& candump_source_kind();
[[nodiscard]] const SourceKind& file_source_kind();

enum class LogFormat : std::uint8_t { candump, nmea };

struct LogPlay {
    LogFormat format = LogFormat::candump;
    std::string path;
    std::optional<double> speed = 1.0;  ///< empty: as fast as it reads
    std::optional<double> rate;         ///< file: lines a second instead of the sentences' times
    std::uint64_t plays = 1;            ///< 0: without end
};
/// The parts of a `candump:` or `file:` URI, or the problem.
[[nodiscard]] common::SetupResult<LogPlay> parse_log_uri(std::string_view uri);

class LogSource final : public Source {
public:
    /// `own_key_by_address`: a candump log's own-ship PGNs keyed by their sender's address.
    /// `stepped`: it plays only as advance_to() pulls it (the daemon's log clock), not by itself.
    LogSource(std::string uri, asio::any_io_executor executor, ObservationSink sink, Clock clock,
              bool own_key_by_address = false, bool stepped = false);
    ~LogSource() override;

    /// Opens the file (an error if it cannot be read) and starts playing it.
    [[nodiscard]] std::error_code start() override;
    void stop() noexcept override;
    [[nodiscard]] const std::string& name() const noexcept override { return uri_; }
    [[nodiscard]] std::string bound_uri() const override { return uri_; }
    /// Acquire: a reader that sees `stopped` at the end of the file sees everything it queued.
    [[nodiscard]] SourceState state() const noexcept override {
        return state_.load(std::memory_order_acquire);
    }
    [[nodiscard]] std::string state_reason() const override;
    [[nodiscard]] SourceStats stats() const override { return counters_.snapshot(); }
    [[nodiscard]] codec::ais::AssemblerStats ais_stats() const noexcept override {
        return counters_.ais();
    }
    [[nodiscard]] bool steppable() const noexcept override { return true; }
    /// Stepped: delivers, on the caller's thread, every line up to `log_s` seconds of the log's
    /// own clock (from its first stamp; a later play goes on from the end of the one before;
    /// unstamped lines go with the line before; a jump costs no time, see LogTimeline). False
    /// once the log has ended.
    bool advance_to(double log_s) override;

private:
    enum class Read : std::uint8_t { line, too_long, end };
    static constexpr std::size_t max_line_bytes = 1024;
    /// One line's outcomes, decoded, with when the log says it came (its place on the log's
    /// own clock, LogTimeline), waiting for that time.
    struct Pending {
        std::optional<double> at_s;  ///< none: with the line before
        codec::Result<std::optional<codec::Observation>> result;
        std::size_t bytes = 0;
    };
    Read read_line();
    /// Makes pending_ the next line's outcome; false at the end of the last play (finish() has
    /// said why).
    bool load_next();
    /// Decodes line_ into pending_; false for a line with nothing on it.
    bool prepare();
    /// The place of a line stamped `stamp_s`, its jumps counted.
    double place(double stamp_s);
    void deliver();
    void step();
    void finish(std::string reason);
    void rewind();

    std::string uri_;
    bool own_key_by_address_ = false;
    bool stepped_ = false;
    LogPlay play_;
    LogPacer pacer_;
    asio::steady_timer timer_;
    ObservationSink sink_;
    Clock clock_;
    std::ifstream in_;
    codec::n2k::Decoder n2k_;
    codec::Decoder nmea_;
    std::atomic<SourceState> state_{SourceState::stopped};
    mutable std::mutex reason_mutex_;
    std::string reason_;
    SourceCounters counters_;
    std::uint64_t plays_done_ = 0;
    std::uint64_t lines_this_play_ = 0;  // lines with something on them
    double last_stamp_ = 0.0;            // the last stamp, for the decoders' timeouts
    DayUnwrapper day_;                   // file: the sentences' time of day across midnights
    std::string line_;
    std::optional<Pending> pending_;
};

}  // namespace wake::ingest
