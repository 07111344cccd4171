// When each line of a recorded log is due, so that a log plays at its own timing: shared by
// the candump: and file: sources (log_source.hpp), the daemon's log clock and wake-replay.
//
// A line's stamp is the log's own clock in seconds (candump's `(seconds.micros)`, a sentence's
// UTC time of day unwrapped across midnight by DayUnwrapper, or the line's index over a rate).
// LogTimeline places each stamp on the play's clock, so that no stamp can stall a play or run
// it away; LogPacer turns places into instants. Pure: no clock of its own, the caller gives
// "now".
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>

namespace wake::ingest {

/// The log's own clock as a play follows it: each stamp as seconds from the first stamp of the
/// first play (a later play begins where the one before reached).
///
/// Each stamp is placed its distance from an anchor, the play's first stamp to begin with. A
/// stamp that goes back, not further than max_jump_s, lands behind what was reached: due at
/// once, it neither waits nor moves the anchor (frames of two interfaces logged slightly out of
/// order). A step of more than max_jump_s from the stamp before, forward or back, is a jump,
/// whatever its size: counted, and that stamp becomes the anchor, placed where the clock had
/// reached, so the log goes on at its own pace as if no time had passed. A non-finite stamp is
/// a jump (backward for -inf, forward otherwise) placed there too, anchoring nothing.
class LogTimeline {
public:
    /// One hour. A bus that is on is never that silent (NMEA 2000 devices send their heartbeat,
    /// PGN 126993, every 60 s; a GNSS sends its fix every second), so a longer step is a
    /// recorder paused, logs joined end to end, or a clock set between two lines: not time to
    /// wait through at speed=1, nor to tick through under the daemon's log clock (an hour is
    /// 216,000 ticks at 60 Hz, the longest a single step can cost).
    static constexpr double max_jump_s = 3600.0;
    enum class Direction : std::uint8_t { forward, backward };

    /// Where the line stamped `stamp_s` falls, seconds (at least 0); once per line, in order.
    [[nodiscard]] double place(double stamp_s) noexcept;
    /// A new play: its first stamp is placed where this one reached, and is no jump.
    void next_play() noexcept { last_stamp_.reset(); }
    [[nodiscard]] std::uint64_t jumps(Direction d) const noexcept {
        return jumps_[static_cast<std::size_t>(d)];
    }
    /// The latest place so far.
    [[nodiscard]] double reached_s() const noexcept { return reached_s_; }

private:
    std::optional<double> last_stamp_;
    double anchor_stamp_s_ = 0.0;
    double anchor_place_s_ = 0.0;
    double reached_s_ = 0.0;
    std::array<std::uint64_t, 2> jumps_{};
};

class LogPacer {
public:
    using TimePoint = std::chrono::steady_clock::time_point;

    /// `speed` divides the log's timing; none: every line at once.
    explicit LogPacer(std::optional<double> speed) : speed_(speed) {}

    /// The line's place on the log's clock (LogTimeline::place): once per line, paced or not,
    /// so that jumps are counted at any speed.
    [[nodiscard]] double place(double stamp_s) noexcept { return timeline_.place(stamp_s); }
    /// When the line at `place_s` is due: the first call of a play fixes the play's start at
    /// `now`, and each later place is `place − first` after it, over the speed. Asking again
    /// for the same line gives the same instant.
    [[nodiscard]] TimePoint due_at(double place_s, TimePoint now);
    /// Both, for a caller that asks once per line.
    [[nodiscard]] TimePoint due(double stamp_s, TimePoint now) {
        return due_at(place(stamp_s), now);
    }
    /// A new play: the next stamp starts again.
    void restart() noexcept {
        timeline_.next_play();
        start_.reset();
    }
    [[nodiscard]] bool paced() const noexcept { return speed_.has_value(); }
    [[nodiscard]] const LogTimeline& timeline() const noexcept { return timeline_; }

    /// The longest wait due_at() gives (about 31 years), whatever the places and the speed (a
    /// speed of 1e-300 is a number above 0): a steady_clock time point in nanoseconds holds
    /// about 292 years, so the instant never overflows.
    static constexpr double max_wait_s = 1e9;

private:
    struct Start {
        double place_s;
        TimePoint at;
    };
    std::optional<double> speed_;
    LogTimeline timeline_;
    std::optional<Start> start_;
};

/// Times of day (seconds since UTC midnight, as RMC, GGA and ZDA carry them) made into one
/// increasing clock: a jump back of more than 12 hours is the next day.
class DayUnwrapper {
public:
    [[nodiscard]] double unwrap(double seconds_of_day) noexcept;
    void reset() noexcept {
        last_.reset();
        offset_s_ = 0.0;
    }

private:
    std::optional<double> last_;
    double offset_s_ = 0.0;
};

}  // namespace wake::ingest
