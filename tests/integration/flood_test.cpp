// waked under a flood of new MMSIs ("ingest never starves"): the real daemon on
// ephemeral loopback ports, readiness line, stopped by PID, fed by a sender thread as fast as
// one socket goes. With the sources on the tick's thread a full fleet's heavy tick left them
// no time: the fleet grew by about a dozen vessels a second. Now each source receives on a
// thread of its own and the tick takes what they queued.
//
// Times are printed, never asserted against a target (tests/bench/flood_bench.cpp measures);
// the deadlines are generous for a loaded machine.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "ais_flood.hpp"
#include "process.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using wake::testing::http_get;
using wake::testing::metric;

const std::string waked_bin = WAKED_BIN;

/// Sends the flood pass after pass from a thread of its own until stopped.
class Flood {
public:
    Flood(std::uint16_t port, std::size_t mmsis)
        : datagrams_(wake::testing::flood_datagrams(mmsis)),
          udp_(port),
          thread_([this] { run(); }) {}
    ~Flood() { stop(); }
    Flood(const Flood&) = delete;
    Flood& operator=(const Flood&) = delete;
    void stop() {
        stop_ = true;
        if (thread_.joinable()) thread_.join();
    }
    [[nodiscard]] std::uint64_t sent() const { return sent_.load(); }

private:
    void run() {
        while (!stop_) {
            for (const std::string& d : datagrams_) {
                if (stop_) return;
                if (udp_.send(d)) ++sent_;
            }
        }
    }
    std::vector<std::string> datagrams_;
    wake::testing::UdpSender udp_;
    std::atomic<bool> stop_{false};
    std::atomic<std::uint64_t> sent_{0};
    std::thread thread_;
};

/// The metrics body once `pred(body)` holds, or the last one read by the deadline.
template <class Pred>
std::string metrics_when(std::uint16_t port, Pred pred, std::chrono::milliseconds timeout) {
    std::string body;
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
        body = http_get(port, "/metrics");
        if (pred(body)) break;
    }
    return body;
}

/// max_vessels as config/waked.toml and TrackerConfig set it: these tests run on the defaults.
constexpr std::size_t default_max_vessels = 2048;

TEST(WakedFlood, TheFleetFillsDuringAFloodAndALateShipIsTracked) {
    // Each newcomer past max_vessels costs the model a vessel (about a millisecond on the
    // development machine), so a deep queue of them takes seconds to clear once the flood
    // stops; a small source_queue_limit keeps the late ship's wait short, and drops the rest.
    wake::testing::WakedProcess w =
        wake::testing::start_waked(waked_bin, "source_queue_limit = 2048\n");
    ASSERT_NE(w.stream_port, 0) << "no readiness line";
    constexpr std::size_t max_vessels = default_max_vessels;
    constexpr std::size_t mmsis = 20'000;

    const auto t0 = Clock::now();
    Flood flood{w.source_port, mmsis};
    std::string body = metrics_when(
        w.metrics_port,
        [](const std::string& b) { return metric(b, "wake_vessels ") >= max_vessels; }, 10s);
    const double fill_s = std::chrono::duration<double>(Clock::now() - t0).count();
    // The fleet can reach max_vessels a moment before the first newcomer evicts anyone: the
    // flood goes on until one has.
    if (metric(body, "wake_vessels ") >= max_vessels) {
        body = metrics_when(
            w.metrics_port,
            [](const std::string& b) { return metric(b, "wake_vessel_evictions_total") > 0.0; },
            10s);
    }
    flood.stop();
    std::printf("fleet of %zu filled in %.2f s; %llu datagrams sent, %.0f received\n", max_vessels,
                fill_s, static_cast<unsigned long long>(flood.sent()),
                metric(body, "wake_datagrams_total"));
    RecordProperty("fleet_fill_ms", static_cast<int>(fill_s * 1e3));
    ASSERT_EQ(metric(body, "wake_vessels "), static_cast<double>(max_vessels)) << body;
    EXPECT_GT(metric(body, "wake_vessel_evictions_total"), 0.0) << "a flood past max_vessels";

    // A ship that was not in the flood: a newcomer the tracker must take, evicting the vessel
    // heard from least recently (never this one, the latest). A stream client asks for it
    // alone; it is sent again each half second it is not seen, in case the kernel dropped it.
    constexpr std::uint32_t late_mmsi = 244'123'456;
    const std::string late_key = std::to_string(late_mmsi);
    asio::io_context io;
    wake::stream::StreamClient client{io};
    ASSERT_FALSE(client.connect(
        asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port}, 10s));
    wake::v1::Subscribe sub;
    sub.add_vessel_keys(late_key);
    sub.set_max_rate_hz(0.0);
    ASSERT_FALSE(client.subscribe(sub, 10s));
    const std::string late = wake::testing::flood_report(late_mmsi, 0);
    const wake::testing::UdpSender udp{w.source_port};
    const auto late_sent = Clock::now();
    auto last_send = late_sent;
    udp.send(late);
    bool seen = false;
    int sends = 1;
    wake::v1::ServerMessage m;
    while (!seen && Clock::now() < late_sent + 20s) {
        if (Clock::now() - last_send >= 500ms) {
            last_send = Clock::now();
            udp.send(late);
            ++sends;
        }
        if (client.read(m, 100ms) || !m.has_fleet()) continue;
        for (const auto& v : m.fleet().vessels()) seen = seen || v.key() == late_key;
    }
    const double late_s = std::chrono::duration<double>(Clock::now() - late_sent).count();
    std::printf("late ship tracked after %.2f s (%d sends)\n", late_s, sends);
    EXPECT_TRUE(seen) << "the late ship was never tracked";

    body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_vessels "), static_cast<double>(max_vessels)) << body;
    EXPECT_TRUE(std::isnan(metric(body, "reason=\"fleet_full\""))) << body;
    // Every source reports its queue; what it could not hold, it counted.
    EXPECT_FALSE(std::isnan(metric(body, "wake_source_queue_depth{"))) << body;
    EXPECT_FALSE(std::isnan(metric(body, "wake_source_queue_drops_total{"))) << body;

    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(5s);
    ASSERT_TRUE(status.has_value()) << "still running 5 s after SIGTERM";
    EXPECT_TRUE(WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 0);
}

TEST(WakedFlood, StopsPromptlyOnASignalInTheMiddleOfAFlood) {
    // The receive threads are joined and the tick, however heavy, is bounded: nothing hangs.
    struct Case {
        const char* legend;
        int signo;
    };
    const Case cases[] = {{"SIGTERM", SIGTERM}, {"SIGINT", SIGINT}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        wake::testing::WakedProcess w = wake::testing::start_waked(waked_bin);
        ASSERT_NE(w.stream_port, 0) << "no readiness line";
        Flood flood{w.source_port, 20'000};
        // In the thick of it: the fleet full and the queue busy.
        const std::string body = metrics_when(
            w.metrics_port,
            [](const std::string& b) { return metric(b, "wake_vessels ") >= default_max_vessels; },
            10s);
        ASSERT_GE(metric(body, "wake_vessels "), static_cast<double>(default_max_vessels)) << body;
        const auto t0 = Clock::now();
        w.proc->signal(c.signo);
        const auto status = w.proc->wait_exit(5s);
        const double stop_s = std::chrono::duration<double>(Clock::now() - t0).count();
        flood.stop();
        ASSERT_TRUE(status.has_value()) << "still running 5 s after the signal";
        std::printf("%s: exited %.3f s after the signal, during the flood\n", c.legend, stop_s);
        EXPECT_TRUE(WIFEXITED(*status));
        EXPECT_EQ(WEXITSTATUS(*status), 0);
    }
}

TEST(WakedFlood, TwoSourcesEachOnItsOwnThreadFeedOneFleet) {
    // --source, repeated: two UDP sources, each with its receive thread and queue.
    const auto dir =
        std::filesystem::temp_directory_path() / ("waked-two-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream{dir / "waked.toml"} << "[origin]\nlat = 51.95\nlon = 4.05\n";
    wake::testing::Process p{{waked_bin, "--config", (dir / "waked.toml").string(), "--source",
                              "udp://127.0.0.1:0", "--source", "udp://127.0.0.1:0", "--stream",
                              "tcp://127.0.0.1:0", "--metrics", "http://127.0.0.1:0"},
                             (dir / "stderr.log").string()};
    const auto line = p.read_line(10s);
    ASSERT_TRUE(line.has_value()) << "no readiness line";
    const std::regex ready{
        R"(^waked ready stream=tcp://127\.0\.0\.1:\d+ sources=udp://127\.0\.0\.1:(\d+),)"
        R"(udp://127\.0\.0\.1:(\d+) metrics=http://127\.0\.0\.1:(\d+)$)"};
    std::smatch match;
    ASSERT_TRUE(std::regex_match(*line, match, ready)) << *line;
    const auto port = [&](int i) { return static_cast<std::uint16_t>(std::stoi(match[i])); };
    const std::uint16_t metrics_port = port(3);
    // Each source's own vessels: 100 MMSIs through the first, 100 others through the second.
    const std::vector<std::string> first = wake::testing::flood_datagrams(100);
    const std::vector<std::string> second =
        wake::testing::flood_datagrams(100, wake::testing::flood_first_mmsi + 1000);
    const wake::testing::UdpSender a{port(1)};
    const wake::testing::UdpSender b{port(2)};
    std::string body;
    const auto deadline = Clock::now() + 10s;
    while (Clock::now() < deadline) {
        // Resent until tracked: loopback drops what a full receive queue cannot take.
        for (std::size_t i = 0; i < first.size(); ++i) {
            a.send(first[i]);
            b.send(second[i]);
        }
        body = http_get(metrics_port, "/metrics");
        if (metric(body, "wake_vessels ") >= 200) break;
    }
    EXPECT_EQ(metric(body, "wake_vessels "), 200.0) << body;
    for (int i = 1; i <= 2; ++i) {
        const std::string source = "source=\"udp://127.0.0.1:" + match[i].str() + "\"";
        SCOPED_TRACE(source);
        EXPECT_GE(metric(body, "wake_datagrams_total{" + source), 100.0) << body;
        EXPECT_FALSE(std::isnan(metric(body, "wake_source_queue_depth{" + source))) << body;
        EXPECT_EQ(metric(body, "wake_source_queue_drops_total{" + source), 0.0) << body;
    }
    p.signal(SIGTERM);
    const auto status = p.wait_exit(5s);
    ASSERT_TRUE(status.has_value());
    EXPECT_EQ(WEXITSTATUS(*status), 0);
    std::filesystem::remove_all(dir);
}

}  // namespace
