// The metric families' registry: the Prometheus text a scrape gets (exposition format 0.0.4,
// https://prometheus.io/docs/instrumenting/exposition_formats/): each family's HELP and TYPE
// once, its samples from every component that writes it grouped beneath, families in the order
// first declared, histograms as cumulative buckets with _sum and _count.
#include <gtest/gtest.h>

#include <array>

#include "metrics/registry.hpp"

namespace {

using wake::metrics::Registry;
using wake::metrics::Samples;
using wake::metrics::Type;

TEST(MetricsRegistry, SamplesOfOneFamilyFromTwoComponentsAreWrittenUnderItsOneHeader) {
    Registry r;
    // Two sources' collectors and the tracker's, as the daemon adds them: the tracker writes
    // into a family the sources declared first, and declares it again itself.
    r.family("wake_rejects_total", Type::counter, "Rejected input, per source and reason");
    r.family("wake_datagrams_total", Type::counter, "UDP datagrams received, per source");
    r.add_collector([](Samples& m) {
        m.add("wake_datagrams_total", 3, "source=\"a\"");
        m.add("wake_rejects_total", 1, "source=\"a\",reason=\"bad_checksum\"");
    });
    r.family("wake_rejects_total", Type::gauge, "a second declaration changes nothing");
    r.family("wake_vessels", Type::gauge, "Vessels tracked");
    r.add_collector([](Samples& m) {
        m.add("wake_rejects_total", 2, "source=\"tracker\",reason=\"stale\"");
        m.add("wake_vessels", 7);
    });
    EXPECT_EQ(r.text(),
              "# HELP wake_rejects_total Rejected input, per source and reason\n"
              "# TYPE wake_rejects_total counter\n"
              "wake_rejects_total{source=\"a\",reason=\"bad_checksum\"} 1\n"
              "wake_rejects_total{source=\"tracker\",reason=\"stale\"} 2\n"
              "# HELP wake_datagrams_total UDP datagrams received, per source\n"
              "# TYPE wake_datagrams_total counter\n"
              "wake_datagrams_total{source=\"a\"} 3\n"
              "# HELP wake_vessels Vessels tracked\n"
              "# TYPE wake_vessels gauge\n"
              "wake_vessels 7\n");
}

TEST(MetricsRegistry, AFamilyWithNoSamplesKeepsItsHeaderAndEachScrapeRunsTheCollectorsAgain) {
    Registry r;
    r.family("wake_modbus_polls_total", Type::counter, "Rounds of reads");
    int polls = 0;
    r.add_collector([&polls](Samples& m) {
        if (polls > 0) m.add("wake_modbus_polls_total", polls, "source=\"m\"");
    });
    EXPECT_EQ(r.text(),
              "# HELP wake_modbus_polls_total Rounds of reads\n"
              "# TYPE wake_modbus_polls_total counter\n");
    polls = 5;
    EXPECT_EQ(r.text(),
              "# HELP wake_modbus_polls_total Rounds of reads\n"
              "# TYPE wake_modbus_polls_total counter\n"
              "wake_modbus_polls_total{source=\"m\"} 5\n");
}

constexpr std::array<double, 3> bounds_s = {0.001, 0.0025, 0.01};

TEST(MetricsRegistry, AHistogramIsCumulativeBucketsThenItsSumAndCount) {
    Registry r;
    r.family("wake_tick_duration_seconds", Type::histogram, "Time spent in one tick");
    wake::metrics::Histogram<bounds_s> h;
    for (const double s : {0.0005, 0.001, 0.002, 0.02}) h.add(s);  // 0.001 is in its own bucket
    r.add_collector([&h](Samples& m) { m.histogram("wake_tick_duration_seconds", h); });
    EXPECT_EQ(r.text(),
              "# HELP wake_tick_duration_seconds Time spent in one tick\n"
              "# TYPE wake_tick_duration_seconds histogram\n"
              "wake_tick_duration_seconds_bucket{le=\"0.001\"} 2\n"
              "wake_tick_duration_seconds_bucket{le=\"0.0025\"} 3\n"
              "wake_tick_duration_seconds_bucket{le=\"0.01\"} 3\n"
              "wake_tick_duration_seconds_bucket{le=\"+Inf\"} 4\n"
              "wake_tick_duration_seconds_sum 0.0235\n"
              "wake_tick_duration_seconds_count 4\n");
}

TEST(MetricsRegistry, LabelValuesAreEscapedAndValuesKeepEveryDigit) {
    struct Case {
        const char* legend;
        std::string_view value;
        const char* escaped;
    };
    const Case cases[] = {
        {"plain", "udp://127.0.0.1:10110", "udp://127.0.0.1:10110"},
        {"a quote", "say \"hi\"", "say \\\"hi\\\""},
        {"a backslash", "C:\\log", "C:\\\\log"},
        {"a newline", "two\nlines", "two\\nlines"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(wake::metrics::escape(c.value), c.escaped);
    }
    Registry r;
    r.family("wake_big", Type::counter, "h");
    r.add_collector([](Samples& m) { m.add("wake_big", 9007199254740993.0); });
    EXPECT_NE(r.text().find("wake_big 9007199254740992\n"), std::string::npos) << r.text();
}

}  // namespace
