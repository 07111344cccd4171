// When each line of a recorded log is due, so that a log plays at its own timing: shared by
// the candump: and file: sources (log_source.hpp) and wake-replay.
//
// A line's stamp is the log's own clock in seconds (candump's `(seconds.micros)`, a sentence's
// UTC time of day unwrapped across midnight by DayUnwrapper, or the line's index over a rate).
// The first stamp of a play is played at once; each later one `stamp − first` later, divided by
// the speed. Stamps that go back are due at once (they never wait, nor move the start).
// Pure: no clock of its own, the caller gives "now".
#pragma once

#include <chrono>
#include <optional>

namespace wake::ingest {

class LogPacer {
public:
    using TimePoint = std::chrono::steady_clock::time_point;

    /// `speed` divides the log's timing; none: every line at once.
    explicit LogPacer(std::optional<double> speed) : speed_(speed) {}

    /// When the line stamped `stamp_s` is due; the first call of a play fixes the start at
    /// `now`.
    [[nodiscard]] TimePoint due(double stamp_s, TimePoint now);
    /// A new play: the next stamp starts again.
    void restart() noexcept { first_stamp_.reset(); }
    [[nodiscard]] bool paced() const noexcept { return speed_.has_value(); }

private:
    std::optional<double> speed_;
    std::optional<double> first_stamp_;
    TimePoint first_played_{};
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
