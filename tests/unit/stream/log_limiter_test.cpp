// LogLimiter: at most N lines per interval, the rest counted and announced by the next line
// admitted; time is given by the test, so no clock is involved.
#include <gtest/gtest.h>

#include "stream/log_limiter.hpp"

namespace wake::stream {
namespace {

using namespace std::chrono_literals;

struct Step {
    const char* legend;
    LogLimiter::Clock::duration at;  // since the start
    bool admitted;
    std::uint64_t suppressed_before;  // what the admitted line reports
};

TEST(LogLimiter, AdmitsNLinesPerIntervalAndCountsTheRest) {
    const Step steps[] = {
        {"first line", 0s, true, 0},
        {"second line, same interval", 1s, true, 0},
        {"third: over the limit", 2s, false, 0},
        {"fourth: over the limit", 9s, false, 0},
        {"a new interval: admitted, reports the two left out", 10s, true, 2},
        {"second of the new interval", 11s, true, 0},
        {"over again", 12s, false, 0},
        {"long after: admitted, reports one", 60s, true, 1},
    };
    LogLimiter limiter{2, 10s};
    const LogLimiter::Clock::time_point t0{};
    for (const Step& s : steps) {
        SCOPED_TRACE(s.legend);
        ASSERT_EQ(limiter.admit(t0 + s.at), s.admitted);
        if (s.admitted) {
            EXPECT_EQ(limiter.take_suppressed(), s.suppressed_before);
        }
    }
    EXPECT_EQ(limiter.suppressed_total(), 3U);
}

TEST(LogLimiter, TheNoteSaysHowManyWereLeftOut) {
    LogLimiter limiter{1, 10s};
    const LogLimiter::Clock::time_point t0{};
    ASSERT_TRUE(limiter.admit(t0));
    EXPECT_EQ(limiter.suppressed_note(), "");
    EXPECT_FALSE(limiter.admit(t0 + 1s));
    EXPECT_FALSE(limiter.admit(t0 + 2s));
    ASSERT_TRUE(limiter.admit(t0 + 10s));
    EXPECT_EQ(limiter.suppressed_note(), " (2 similar line(s) suppressed before this)");
    EXPECT_EQ(limiter.suppressed_note(), "") << "reported once";
}

}  // namespace
}  // namespace wake::stream
