// Log timing; see log_pacer.hpp.
#include "ingest/log_pacer.hpp"

#include <algorithm>

namespace wake::ingest {

LogPacer::TimePoint LogPacer::due(double stamp_s, TimePoint now) {
    if (!speed_) return now;
    if (!first_stamp_) {
        first_stamp_ = stamp_s;
        first_played_ = now;
    }
    return first_played_ +
           std::chrono::duration_cast<TimePoint::duration>(
               std::chrono::duration<double>(std::max(0.0, stamp_s - *first_stamp_) / *speed_));
}

double DayUnwrapper::unwrap(double seconds_of_day) noexcept {
    constexpr double half_day_s = 43200.0;
    constexpr double day_s = 86400.0;
    if (last_ && seconds_of_day < *last_ - half_day_s) offset_s_ += day_s;
    last_ = seconds_of_day;
    return seconds_of_day + offset_s_;
}

}  // namespace wake::ingest
