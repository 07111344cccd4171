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
// state(), state_reason(), stats() and clock_jumps() may be called from any thread.
#pragma once

#include <asio/any_io_executor.hpp>
#include <asio/steady_timer.hpp>

#include <atomic>
#include <chrono>
#include <fstream>
#include <optional>
#include <string>

#include "codec/decoder.hpp"
#include "codec/n2k.hpp"
#include "ingest/log_pacer.hpp"
#include "ingest/source_base.hpp"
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

/// A log's clock (candump:, file:): its stamps that jumped further than the bound, forward or
/// back (ingest/log_pacer.hpp, LogTimeline).
struct LogClockStats {
    std::uint64_t jumps_forward = 0;
    std::uint64_t jumps_backward = 0;
};

/// A log's clock jumps (LogTimeline), as the log's thread counts them and any thread reads them.
class LogClockCounters {
public:
    /// The log's thread only: the jumps so far.
    void set(std::uint64_t forward, std::uint64_t backward) noexcept {
        forward_.store(forward, std::memory_order_relaxed);
        backward_.store(backward, std::memory_order_relaxed);
    }
    /// Any thread.
    [[nodiscard]] LogClockStats snapshot() const noexcept {
        return {forward_.load(std::memory_order_relaxed),
                backward_.load(std::memory_order_relaxed)};
    }

private:
    std::atomic<std::uint64_t> forward_{0};
    std::atomic<std::uint64_t> backward_{0};
};

class LogSource final : public SourceBase {
public:
    /// `own_key_by_address`: a candump log's own-ship PGNs keyed by their sender's address.
    /// `stepped`: it plays only as advance_to() pulls it (the daemon's log clock), not by itself.
    LogSource(std::string uri, asio::any_io_executor executor, ObservationSink sink, Clock clock,
              bool own_key_by_address = false, bool stepped = false);
    ~LogSource() override;

    /// Opens the file (an error if it cannot be read) and starts playing it.
    [[nodiscard]] common::SetupResult<> start() override { return common::opened(open_feed()); }
    void stop() noexcept override;
    /// Its clock's jumps, there at zero from the start; any thread.
    [[nodiscard]] LogClockStats clock_jumps() const noexcept { return clock_jumps_.snapshot(); }
    [[nodiscard]] bool steppable() const noexcept override { return true; }
    /// Stepped: delivers, on the caller's thread, every line up to `log_s` seconds of the log's
    /// own clock (from its first stamp; a later play goes on from the end of the one before;
    /// unstamped lines go with the line before; a jump costs no time, see LogTimeline). False
    /// once the log has ended.
    bool advance_to(double log_s) override;
    /// wake_log_clock_jumps_total, every log listed whether its stamps jumped or not, and a
    /// warning per summary when they did (log_metrics.cpp).
    void add_metrics(metrics::Registry& registry, const std::string& label) const override;
    void log_summary(const net::LogSink& log, const std::string& name) override;

private:
    /// start()'s work: the operating system's reason when it cannot open.
    [[nodiscard]] std::error_code open_feed();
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

    bool own_key_by_address_ = false;
    bool stepped_ = false;
    LogPlay play_;
    LogPacer pacer_;
    asio::steady_timer timer_;
    std::ifstream in_;
    codec::n2k::Decoder n2k_;
    codec::Decoder nmea_;
    LogClockCounters clock_jumps_;
    std::uint64_t jumps_logged_ = 0;  // at the last summary
    std::uint64_t plays_done_ = 0;
    std::uint64_t lines_this_play_ = 0;  // lines with something on them
    double last_stamp_ = 0.0;            // the last stamp, for the decoders' timeouts
    DayUnwrapper day_;                   // file: the sentences' time of day across midnights
    std::string line_;
    std::optional<Pending> pending_;
};

}  // namespace wake::ingest
