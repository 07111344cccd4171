// waked's journal lines: which JOURNAL_STREAM values name stderr, and the priority each spdlog
// level gets (sd-daemon(3)'s <N> prefixes, as journald reads them).
#include <gtest/gtest.h>

#include <string_view>

#include <spdlog/common.h>

#include "daemon/journal_log.hpp"

namespace wake::daemon {
namespace {

struct StreamCase {
    const char* legend;
    std::string_view value;
    bool names_it;  // names device 64769, inode 1234567
};
constexpr StreamCase stream_cases[] = {
    {"as systemd writes it", "64769:1234567", true},
    {"another inode", "64769:1234568", false},
    {"another device", "64770:1234567", false},
    {"device and inode swapped", "1234567:64769", false},
    {"empty", "", false},
    {"no colon", "647691234567", false},
    {"no inode", "64769:", false},
    {"no device", ":1234567", false},
    {"a third field", "64769:1234567:1", false},
    {"trailing space", "64769:1234567 ", false},
    {"leading plus", "+64769:1234567", false},
    {"hexadecimal", "0xfd01:1234567", false},
    {"past 64 bits", "64769:18446744073709551617", false},
};

TEST(JournalLog, JournalStreamNamesOnlyItsOwnDeviceAndInode) {
    for (const StreamCase& c : stream_cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(journal_stream_names(c.value, 64769, 1234567), c.names_it);
    }
}

TEST(JournalLog, JournalStreamReadsAll64Bits) {
    EXPECT_TRUE(journal_stream_names("18446744073709551615:18446744073709551614",
                                     18446744073709551615ULL, 18446744073709551614ULL));
}

struct PriorityCase {
    const char* legend;
    spdlog::level::level_enum level;
    std::string_view prefix;
};
constexpr PriorityCase priority_cases[] = {
    {"critical is LOG_CRIT", spdlog::level::critical, "<2>"},
    {"error is LOG_ERR", spdlog::level::err, "<3>"},
    {"warning is LOG_WARNING", spdlog::level::warn, "<4>"},
    {"info is LOG_INFO", spdlog::level::info, "<6>"},
    {"debug is LOG_DEBUG", spdlog::level::debug, "<7>"},
    {"trace has no syslog level of its own: LOG_DEBUG", spdlog::level::trace, "<7>"},
};

TEST(JournalLog, EachLevelHasItsSyslogPriority) {
    for (const PriorityCase& c : priority_cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(journal_priority(c.level), c.prefix);
    }
}

}  // namespace
}  // namespace wake::daemon
