// Log timing; see log_pacer.hpp.
#include "ingest/log_pacer.hpp"

#include <algorithm>
#include <cmath>

namespace wake::ingest {

double LogTimeline::place(double stamp_s) noexcept {
    if (!std::isfinite(stamp_s)) {
        const bool back = stamp_s < 0.0;  // -inf; NaN compares false, counted forward
        ++jumps_[static_cast<std::size_t>(back ? Direction::backward : Direction::forward)];
        return reached_s_;
    }
    if (!last_stamp_) {
        anchor_stamp_s_ = stamp_s;
        anchor_place_s_ = reached_s_;
    } else if (const double step = stamp_s - *last_stamp_; !(std::abs(step) <= max_jump_s)) {
        ++jumps_[static_cast<std::size_t>(step > 0.0 ? Direction::forward : Direction::backward)];
        anchor_stamp_s_ = stamp_s;
        anchor_place_s_ = reached_s_;
    }
    last_stamp_ = stamp_s;
    const double at = anchor_place_s_ + std::max(0.0, stamp_s - anchor_stamp_s_);
    reached_s_ = std::max(reached_s_, at);
    return at;
}

LogPacer::TimePoint LogPacer::due_at(double place_s, TimePoint now) {
    if (!speed_) return now;
    if (!start_) start_ = Start{place_s, now};
    const double wait_s = std::min(std::max(0.0, place_s - start_->place_s) / *speed_, max_wait_s);
    return start_->at +
           std::chrono::duration_cast<TimePoint::duration>(std::chrono::duration<double>(wait_s));
}

double DayUnwrapper::unwrap(double seconds_of_day) noexcept {
    constexpr double half_day_s = 43200.0;
    constexpr double day_s = 86400.0;
    if (last_ && seconds_of_day < *last_ - half_day_s) offset_s_ += day_s;
    last_ = seconds_of_day;
    return seconds_of_day + offset_s_;
}

}  // namespace wake::ingest
