// `candump:PATH[?speed=X|max][&loop=N|i]`: a can-utils candump log (any of its forms, see
// codec/candump.hpp) played as a bus: each frame at the log's own timing divided by `speed`
// (default 1), or as fast as possible with `speed=max`; `loop=N` plays it N times (default 1,
// `i` without end), as canplayer's -l does. NMEA 2000 frames are decoded (codec/n2k.hpp); the
// other PGNs are counted as unsupported_pgn. At the end of the file the source stops, state
// `stopped` with "end of file" as its reason, and the daemon goes on. A log without stamps
// (candump's screen form without -t) plays as fast as possible.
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

#include "codec/n2k.hpp"
#include "ingest/source.hpp"
#include "ingest/source_kind.hpp"

namespace wake::ingest {

/// The `candump` kind.
[[nodiscard]] const SourceKind& candump_source_kind();

struct CandumpPlay {
    std::string path;
    std::optional<double> speed = 1.0;  ///< empty: as fast as possible
    std::uint64_t plays = 1;            ///< 0: without end
};
/// The parts of a `candump:` URI, or the problem.
[[nodiscard]] std::optional<CandumpPlay> parse_candump_uri(std::string_view uri,
                                                           std::string* error);

class CandumpSource final : public Source {
public:
    CandumpSource(std::string uri, asio::any_io_executor executor, ObservationSink sink,
                  Clock clock);
    ~CandumpSource() override;

    /// Opens the file (an error if it cannot be read) and starts playing it.
    [[nodiscard]] std::error_code start() override;
    void stop() noexcept override;
    [[nodiscard]] const std::string& name() const noexcept override { return uri_; }
    [[nodiscard]] std::string bound_uri() const override { return uri_; }
    [[nodiscard]] SourceState state() const noexcept override {
        return state_.load(std::memory_order_relaxed);
    }
    [[nodiscard]] std::string state_reason() const override;
    [[nodiscard]] SourceStats stats() const override { return counters_.snapshot(); }

private:
    enum class Read : std::uint8_t { line, too_long, end };
    static constexpr std::size_t max_line_bytes = 1024;
    Read read_line();
    void step();
    void finish(std::string reason);

    std::string uri_;
    CandumpPlay play_;
    asio::steady_timer timer_;
    ObservationSink sink_;
    Clock clock_;
    std::ifstream in_;
    codec::n2k::Decoder decoder_;
    std::atomic<SourceState> state_{SourceState::stopped};
    mutable std::mutex reason_mutex_;
    std::string reason_;
    SourceCounters counters_;
    std::uint64_t plays_done_ = 0;
    std::uint64_t lines_this_play_ = 0;  // lines with something on them
    // This pass's first stamp and when it was played; the last stamp read.
    std::optional<double> first_stamp_;
    std::chrono::steady_clock::time_point first_played_{};
    double last_stamp_ = 0.0;
    std::string line_;
    bool line_pending_ = false;  // line_ read, waiting for its time
};

}  // namespace wake::ingest
