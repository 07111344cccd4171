// The log timing shared by the log sources, the daemon's log clock and wake-replay: each stamp
// its distance from the first over the speed, and stamps that jump (forward or back, by any
// amount, or that are not numbers) counted and played as if no time had passed; and the
// candump: source stepped through a log by hand, as the log clock steps it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include <asio/io_context.hpp>

#include "codec/error.hpp"
#include "ingest/log_pacer.hpp"
#include "ingest/log_source.hpp"

namespace {

using namespace wake::ingest;
using std::chrono::milliseconds;
using Direction = LogTimeline::Direction;

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double bound = LogTimeline::max_jump_s;

TEST(LogPacer, PlaysEachStampItsDistanceFromTheFirstLaterOverTheSpeed) {
    const auto t0 = LogPacer::TimePoint{} + std::chrono::hours(1);
    LogPacer twice{2.0};
    EXPECT_EQ(twice.due(100.0, t0), t0);
    EXPECT_EQ(twice.due(101.0, t0 + milliseconds(3)), t0 + milliseconds(500));
    EXPECT_EQ(twice.due(99.0, t0 + milliseconds(600)), t0);  // back in time: at once
    twice.restart();
    EXPECT_EQ(twice.due(5.0, t0 + milliseconds(700)), t0 + milliseconds(700));
    LogPacer max{std::nullopt};
    EXPECT_FALSE(max.paced());
    EXPECT_EQ(max.due(1e9, t0), t0);
}

struct JumpCase {
    const char* legend;
    std::vector<double> stamps_s;
    std::vector<double> due_s;  ///< after the first line's instant, at speed 1
    std::uint64_t forward;
    std::uint64_t backward;
};

// Each line asked for at the instant the one before was due: a jump costs no time, and the
// lines after it keep their spacing.
const JumpCase jump_cases[] = {
    {"forward 1.5e9 s: the source that stalled half-way",
     {1000.0, 1001.0, 1001.0 + 1.5e9, 1002.0 + 1.5e9},
     {0.0, 1.0, 1.0, 2.0},
     1,
     0},
    {"forward 1e10 s: once an overflow, played at once",
     {1000.0, 1001.0, 1e10, 1e10 + 1.0},
     {0.0, 1.0, 1.0, 2.0},
     1,
     0},
    {"forward to inf: anchors nothing, the next stamp goes on from the one before",
     {1000.0, 1001.0, inf, 1002.0},
     {0.0, 1.0, 1.0, 2.0},
     1,
     0},
    {"not a number: a jump forward", {1000.0, std::nan(""), 1001.0}, {0.0, 0.0, 1.0}, 1, 0},
    {"backward 1e9 s: a log joined to an older one",
     {1e9, 1e9 + 1.0, 5.0, 6.0},
     {0.0, 1.0, 1.0, 2.0},
     0,
     1},
    {"back to -inf", {1000.0, -inf, 1001.0}, {0.0, 0.0, 1.0}, 0, 1},
    {"forward just under the bound: waited through",
     {1000.0, 1000.0 + bound, 1001.0 + bound},
     {0.0, bound, bound + 1.0},
     0,
     0},
    {"forward just over the bound",
     {1000.0, 1000.5 + bound, 1001.5 + bound},
     {0.0, 0.0, 1.0},
     1,
     0},
    {"back just under the bound: at once, and the start unmoved",
     {5000.0, 5000.0 - bound, 5001.0 - bound, 5001.0},
     {0.0, 0.0, 0.0, 1.0},
     0,
     0},
    {"back just over the bound: played on from there",
     {5000.0, 4999.5 - bound, 5000.5 - bound},
     {0.0, 0.0, 1.0},
     0,
     1},
    {"back and forward again over the bound",
     {5000.0, 5001.0, 1.0, 2.0, 5003.0},
     {0.0, 1.0, 1.0, 2.0, 2.0},
     1,
     1},
};

TEST(LogPacer, AJumpBeyondTheBoundIsCountedAndCostsNoTimeWhateverItsSize) {
    for (const JumpCase& c : jump_cases) {
        SCOPED_TRACE(c.legend);
        ASSERT_EQ(c.stamps_s.size(), c.due_s.size());
        const auto t0 = LogPacer::TimePoint{} + std::chrono::hours(1);
        LogPacer pacer{1.0};
        auto now = t0;
        for (std::size_t i = 0; i < c.stamps_s.size(); ++i) {
            SCOPED_TRACE(i);
            const auto due = pacer.due(c.stamps_s[i], now);
            EXPECT_EQ(due, t0 + std::chrono::duration_cast<LogPacer::TimePoint::duration>(
                                    std::chrono::duration<double>(c.due_s[i])));
            now = std::max(now, due);
        }
        EXPECT_EQ(pacer.timeline().jumps(Direction::forward), c.forward);
        EXPECT_EQ(pacer.timeline().jumps(Direction::backward), c.backward);
    }
}

TEST(LogPacer, NoSpeedAndNoPlaceMakeAnInstantThatOverflows) {
    const auto t0 = LogPacer::TimePoint{} + std::chrono::hours(1);
    // A speed of 1e-300 is above 0: the wait is bounded, not infinite or wrapped around.
    LogPacer slow{1e-300};
    EXPECT_EQ(slow.due(0.0, t0), t0);
    EXPECT_EQ(slow.due(1.0, t0),
              t0 + std::chrono::seconds(static_cast<long>(LogPacer::max_wait_s)));
    // Unpaced, jumps are counted all the same.
    LogPacer max{std::nullopt};
    EXPECT_EQ(max.due(0.0, t0), t0);
    EXPECT_EQ(max.due(1e10, t0), t0);
    EXPECT_EQ(max.timeline().jumps(Direction::forward), 1U);
}

TEST(LogTimeline, APlayGoesOnWhereTheOneBeforeReached) {
    LogTimeline t;
    EXPECT_EQ(t.place(10.0), 0.0);
    EXPECT_EQ(t.place(12.0), 2.0);
    EXPECT_EQ(t.place(11.0), 1.0);  // back: behind what was reached
    t.next_play();
    EXPECT_EQ(t.place(10.0), 2.0);  // the loop back to the first stamp is no jump
    EXPECT_EQ(t.place(12.0), 4.0);
    EXPECT_EQ(t.jumps(Direction::forward) + t.jumps(Direction::backward), 0U);
    EXPECT_EQ(t.reached_s(), 4.0);
}

TEST(DayUnwrapper, CarriesTheClockAcrossMidnight) {
    DayUnwrapper d;
    EXPECT_EQ(d.unwrap(86390.0), 86390.0);
    EXPECT_EQ(d.unwrap(86399.0), 86399.0);
    EXPECT_EQ(d.unwrap(2.0), 86402.0);
    EXPECT_EQ(d.unwrap(1.0), 86401.0);  // a step back within the day is not a new day
    d.reset();
    EXPECT_EQ(d.unwrap(2.0), 2.0);
}

/// A candump: source over `text`, stepped by hand as the daemon's log clock steps it.
struct SteppedLog {
    explicit SteppedLog(const std::string& text)
        : path(std::filesystem::temp_directory_path() /
               ("wake-log-pacer-" + std::to_string(::getpid()) + ".log")) {
        std::ofstream{path, std::ios::binary} << text;
        source = std::make_unique<LogSource>(
            "candump:" + path.string(), io.get_executor(),
            [this](wake::codec::Observation&&, double) { ++observations; }, [] { return 0.0; },
            false, true);
        EXPECT_TRUE(source->start());
    }
    ~SteppedLog() {
        source.reset();
        std::filesystem::remove(path);
    }
    [[nodiscard]] std::uint64_t rejects(wake::codec::Error e) const {
        return source->stats().rejects[static_cast<std::size_t>(e)];
    }
    std::filesystem::path path;
    asio::io_context io;
    std::unique_ptr<LogSource> source;
    int observations = 0;
};

/// One 129025 position (46.0000241 N, 1.3214066 W) stamped `stamp`.
std::string position_at(const std::string& stamp) {
    return "(" + stamp + ") can0 09F8012B#F12B6B1B8E5E36FF\n";
}

TEST(LogSourceClock, StampsThatAreNotStampsAreBadLinesAndTheClockEnds) {
    SteppedLog log{position_at("1502984866.000000") + position_at("inf") +
                   position_at("10000000000.0") + position_at("nan") +
                   position_at("1502984867.000000")};
    EXPECT_TRUE(log.source->advance_to(0.5));  // the first line, then the bad ones, at once
    EXPECT_EQ(log.observations, 1);
    EXPECT_FALSE(log.source->advance_to(1.0));  // the last: the log has ended
    EXPECT_EQ(log.observations, 2);
    EXPECT_EQ(log.rejects(wake::codec::Error::bad_frame), 2U);
    EXPECT_EQ(log.rejects(wake::codec::Error::out_of_range), 1U);
    EXPECT_EQ(log.source->stats().lines, 5U);
    EXPECT_EQ(log.source->clock_jumps().jumps_forward, 0U);
}

TEST(LogSourceClock, AJumpIsCountedAndTheRestOfTheLogFollowsWithoutAGap) {
    SteppedLog log{position_at("1000.0") + position_at("1001.0") + position_at("1500001001.0") +
                   position_at("1500001002.0") + position_at("3.0") + position_at("4.0")};
    EXPECT_TRUE(log.source->advance_to(1.5));  // 0, 1, the jump at 1
    EXPECT_EQ(log.observations, 3);
    EXPECT_TRUE(log.source->advance_to(2.5));  // 2, the jump back at 2
    EXPECT_EQ(log.observations, 5);
    EXPECT_FALSE(log.source->advance_to(3.0));  // 3: the end
    EXPECT_EQ(log.observations, 6);
    EXPECT_EQ(log.source->clock_jumps().jumps_forward, 1U);
    EXPECT_EQ(log.source->clock_jumps().jumps_backward, 1U);
}

TEST(LogSourceClock, AnOverlongLineIsTooLong) {
    // A line beyond 1,024 bytes (a frame followed by spaces), refused whole; those around it
    // are read.
    SteppedLog log{position_at("1.0") + "(1.5) can0 09F8012B#F12B6B1B8E5E36FF" +
                   std::string(2000, ' ') + "\n" + position_at("2.0")};
    EXPECT_FALSE(log.source->advance_to(10.0));
    EXPECT_EQ(log.observations, 2);
    EXPECT_EQ(log.rejects(wake::codec::Error::too_long), 1U);
    EXPECT_EQ(log.rejects(wake::codec::Error::bad_frame), 0U);
    EXPECT_EQ(log.source->stats().lines, 3U);
}

}  // namespace
