// Fleet fill time under a flood of new MMSIs ("ingest never starves"), through the
// real waked (docs/performance.md, "Ingest under a flood").
//
// When the UDP sources shared the tick's thread, a tick made heavy by a full fleet left little
// time to receive: during a flood of 20,000 MMSIs the fleet grew by about a dozen vessels a
// second, and the kernel dropped the rest. This program measures how fast the fleet fills.
//
// The real waked runs on ephemeral loopback ports, started as tests/integration/ starts it
// (readiness line, teardown by PID), with `max_vessels` (512 by default). Optionally first:
// `--residents N` vessels (not in the flood) report for `--warm S` seconds, and a render client
// (`--viewer`: every vessel, with particles, read on a thread of its own as fast as they come)
// makes each tick gather and send their wakes, so that the flood meets a heavy tick. Then one
// thread sends position reports of `--mmsis` distinct vessels (tests/integration/ais_flood.hpp:
// one `!AIVDM` message 1 per datagram, all inside the world radius, at 10 kn, so every vessel
// emits), pass after pass as fast as one socket can, while this thread reads /metrics until
// `wake_vessels` reaches max_vessels or the deadline. Then the flood stops and a vessel that was
// not in it reports; the program times until a stream client subscribed to that vessel alone
// sees it (re-sending it every 500 ms until then, should the kernel have dropped it).
//
// Printed: the fill time (first flood datagram sent → metrics showing a full fleet), the fleet's
// size over time, what was sent and what waked counted (received, kernel drops, queue drops,
// evictions, ticks and their mean duration), the late vessel's latency, and how long SIGTERM
// took.
//
// Run: build/release/tests/bench/wake-bench-flood [--mmsis 20000] [--max-vessels 512]
//      [--deadline 60] [--receive-buffer BYTES] [--queue-limit N] [--viewer]
//      [--residents N --warm S] [--waked PATH]
// (--queue-limit sets source_queue_limit, which a daemon without the key refuses.)
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "ais_flood.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Fleet fill time under a flood of new MMSIs, through the real waked"};
    std::size_t mmsis = 20'000;
    std::size_t max_vessels = 512;
    double deadline_s = 60.0;
    int receive_buffer = 0;
    std::size_t queue_limit = 0;
    bool viewer = false;
    std::size_t residents = 0;
    double warm_s = 10.0;
    std::string waked = WAKED_BIN;
    app.add_option("--mmsis", mmsis, "distinct vessels in the flood")
        ->check(CLI::Range(1, 1'000'000));
    app.add_option("--max-vessels", max_vessels, "waked's max_vessels")
        ->check(CLI::Range(1, 100'000));
    app.add_option("--deadline", deadline_s, "seconds to wait for a full fleet")
        ->check(CLI::Range(1.0, 3600.0));
    app.add_option("--receive-buffer", receive_buffer, "the source's receive_buffer_bytes")
        ->check(CLI::Range(0, 1 << 30));
    app.add_option("--queue-limit", queue_limit, "waked's source_queue_limit (0: its default)")
        ->check(CLI::Range(0, 1 << 20));
    app.add_flag("--viewer", viewer,
                 "a render client subscribed to every vessel with particles from the start");
    app.add_option("--residents", residents, "vessels, not in the flood, reporting before it")
        ->check(CLI::Range(0, 10'000));
    app.add_option("--warm", warm_s, "seconds the residents report before the flood")
        ->check(CLI::Range(0.0, 600.0));
    app.add_option("--waked", waked, "the waked to run (another build's, to compare)");
    CLI11_PARSE(app, argc, argv);

    std::string config = "max_vessels = " + std::to_string(max_vessels) + "\n";
    if (queue_limit > 0) config += "source_queue_limit = " + std::to_string(queue_limit) + "\n";
    if (receive_buffer > 0) {
        config +=
            "sources = [\"udp://127.0.0.1:0\"]\n[source.\"udp://127.0.0.1:0\"]\n"
            "receive_buffer_bytes = " +
            std::to_string(receive_buffer) + "\n";
    }
    wake::testing::WakedProcess w = wake::testing::start_waked(waked, config);
    if (w.stream_port == 0) {
        w.keep_dir = true;
        std::fprintf(stderr, "wake-bench-flood: waked gave no readiness line (%s)\n",
                     (w.dir / "stderr.log").c_str());
        return 1;
    }
    std::printf(
        "waked %s, max_vessels %zu, flood of %zu MMSIs, receive_buffer_bytes %d, "
        "source_queue_limit %s, viewer %s, %zu residents for %.0f s\n",
        waked.c_str(), max_vessels, mmsis, receive_buffer,
        queue_limit > 0 ? std::to_string(queue_limit).c_str() : "default", viewer ? "yes" : "no",
        residents, residents > 0 ? warm_s : 0.0);

    // A render client: every vessel, particles included, every tick, read as fast as it comes.
    std::atomic<bool> stop_viewer{false};
    std::atomic<std::uint64_t> viewer_frames{0};
    std::thread viewer_thread;
    if (viewer) {
        viewer_thread = std::thread{[&] {
            asio::io_context vio;
            wake::stream::StreamClient v{vio};
            wake::v1::Subscribe sub;
            sub.set_include_particles(true);
            sub.set_encoding(wake::v1::ENCODING_INT16_DELTA);
            sub.set_max_rate_hz(0.0);
            if (v.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port},
                          30s) ||
                v.subscribe(sub, 30s)) {
                std::fprintf(stderr, "wake-bench-flood: the viewer cannot subscribe\n");
                return;
            }
            wake::v1::ServerMessage vm;
            while (!stop_viewer.load()) {
                if (!v.read(vm, 200ms) && vm.has_particles()) ++viewer_frames;
            }
        }};
    }

    const wake::testing::UdpSender udp{w.source_port};
    // Residents: MMSIs past the flood's, reporting ten times a second until the flood.
    if (residents > 0) {
        const std::vector<std::string> resident =
            wake::testing::flood_datagrams(residents, wake::testing::flood_first_mmsi + 5'000'000);
        const auto warm_until = Clock::now() + std::chrono::duration<double>(warm_s);
        while (Clock::now() < warm_until) {
            for (const std::string& d : resident) udp.send(d);
            std::this_thread::sleep_for(100ms);
        }
        const std::string body = wake::testing::http_get(w.metrics_port, "/metrics");
        const double ticks = wake::testing::metric(body, "wake_tick_duration_seconds_count");
        std::printf(
            "warm: %.0f vessels, %.0f live particles, mean tick %.2f ms so far, viewer frames "
            "%llu\n",
            wake::testing::metric(body, "wake_vessels "),
            wake::testing::metric(body, "wake_live_particles{emitter=\"ship_wave\"}") +
                wake::testing::metric(body, "wake_live_particles{emitter=\"bow\"}") +
                wake::testing::metric(body, "wake_live_particles{emitter=\"stern\"}"),
            ticks > 0 ? 1e3 * wake::testing::metric(body, "wake_tick_duration_seconds_sum") / ticks
                      : 0.0,
            static_cast<unsigned long long>(viewer_frames.load()));
    }
    const double ticks_before = wake::testing::metric(
        wake::testing::http_get(w.metrics_port, "/metrics"), "wake_tick_duration_seconds_count");
    const double tick_s_before = wake::testing::metric(
        wake::testing::http_get(w.metrics_port, "/metrics"), "wake_tick_duration_seconds_sum");

    const std::vector<std::string> flood = wake::testing::flood_datagrams(mmsis);
    std::atomic<bool> stop{false};
    std::atomic<std::uint64_t> sent{0};
    std::atomic<std::uint64_t> passes{0};
    const auto t0 = Clock::now();
    std::thread sender{[&] {
        while (!stop.load(std::memory_order_relaxed)) {
            for (const std::string& d : flood) {
                if (stop.load(std::memory_order_relaxed)) break;
                if (udp.send(d)) sent.fetch_add(1, std::memory_order_relaxed);
            }
            passes.fetch_add(1, std::memory_order_relaxed);
        }
    }};

    // The fleet's size, read as fast as waked answers (it answers between ticks).
    const auto target = static_cast<double>(max_vessels);
    double fill_s = std::nan("");
    double vessels = 0.0;
    double next_print_s = 0.0;
    std::string body;
    // Every read while the deadline is short, else every 2 s. "taken": observations the ticks
    // handed the tracker since the start (NaN for a daemon without queues).
    const double print_every_s = deadline_s > 20.0 ? 2.0 : 0.0;
    std::printf("\n  t (s)   vessels   datagrams       taken    ticks\n");
    while (seconds_since(t0) < deadline_s) {
        body = wake::testing::http_get(w.metrics_port, "/metrics");
        vessels = wake::testing::metric(body, "wake_vessels ");
        const double t = seconds_since(t0);
        if (t >= next_print_s || vessels >= target) {
            std::printf("  %6.2f   %7.0f   %9.0f   %9.0f   %6.0f\n", t, vessels,
                        wake::testing::metric(body, "wake_datagrams_total"),
                        wake::testing::metric(body, "wake_tick_observations_taken_total"),
                        wake::testing::metric(body, "wake_tick_duration_seconds_count"));
            next_print_s = t + print_every_s;
        }
        if (vessels >= target) {
            fill_s = t;
            break;
        }
        std::this_thread::sleep_for(10ms);  // a benchmark, not a test: pacing its own reads
    }
    stop = true;
    sender.join();
    const double flood_s = seconds_since(t0);

    // The late vessel: not in the flood, so a newcomer that must evict the least recent. The
    // client that waits for it subscribes to it alone.
    constexpr std::uint32_t late_mmsi = 244'123'456;
    const std::string late_key = std::to_string(late_mmsi);
    asio::io_context io;
    wake::stream::StreamClient client{io};
    wake::v1::Subscribe sub;
    sub.add_vessel_keys(late_key);
    sub.set_max_rate_hz(0.0);
    if (client.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port},
                       30s) ||
        client.subscribe(sub, 30s)) {
        std::fprintf(stderr, "wake-bench-flood: cannot subscribe to the stream\n");
        return 1;
    }
    const std::string late = wake::testing::flood_report(late_mmsi, 0);
    const auto late_sent = Clock::now();
    udp.send(late);
    int resends = 0;
    double late_s = std::nan("");
    wake::v1::ServerMessage m;
    auto last_send = late_sent;
    while (seconds_since(late_sent) < 60.0) {
        if (Clock::now() - last_send >= 500ms) {
            udp.send(late);
            last_send = Clock::now();
            ++resends;
        }
        if (client.read(m, 100ms) || !m.has_fleet()) continue;
        bool seen = false;
        for (const auto& v : m.fleet().vessels()) seen = seen || v.key() == late_key;
        if (seen) {
            late_s = seconds_since(late_sent);
            break;
        }
    }
    stop_viewer = true;
    if (viewer_thread.joinable()) viewer_thread.join();

    body = wake::testing::http_get(w.metrics_port, "/metrics");
    const auto value = [&](const char* name) { return wake::testing::metric(body, name); };
    const double ticks = value("wake_tick_duration_seconds_count") - ticks_before;
    std::printf(
        "\nflood: %llu datagrams sent in %.2f s (%llu passes of %zu MMSIs), waked received "
        "%.0f, kernel drops %.0f, source queue drops %.0f, evictions %.0f\n",
        static_cast<unsigned long long>(sent.load()), flood_s,
        static_cast<unsigned long long>(passes.load()), mmsis, value("wake_datagrams_total"),
        value("wake_source_kernel_drops_total"), value("wake_source_queue_drops_total"),
        value("wake_vessel_evictions_total"));
    std::printf(
        "ticks since the flood began: %.0f, mean %.2f ms; overruns %.0f, skipped %.0f "
        "since the start\n",
        ticks,
        ticks > 0 ? 1e3 * (value("wake_tick_duration_seconds_sum") - tick_s_before) / ticks : 0.0,
        value("wake_tick_overruns_total"), value("wake_ticks_skipped_total"));
    std::printf(
        "the ticks took %.0f observations from the queues; %.0f ticks stopped at their "
        "budget\n",
        value("wake_tick_observations_taken_total"), value("wake_tick_ingest_budget_spent_total"));
    if (std::isnan(fill_s)) {
        std::printf("fleet fill: NOT full after %.1f s: %.0f of %zu vessels (%.1f vessels/s)\n",
                    deadline_s, vessels, max_vessels, vessels / deadline_s);
    } else {
        std::printf("fleet fill: %zu vessels in %.2f s (%.0f vessels/s)\n", max_vessels, fill_s,
                    target / fill_s);
    }
    std::printf("late vessel %s: tracked %.3f s after it was sent (%d resends)\n", late_key.c_str(),
                late_s, resends);

    const auto stop_t0 = Clock::now();
    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(10s);
    std::printf("SIGTERM to exit: %.3f s%s\n", seconds_since(stop_t0),
                status ? "" : " (still running: killed)");
    if (!status) {
        w.keep_dir = true;
        std::printf("its log: %s\n", (w.dir / "stderr.log").c_str());
    }
    return std::isnan(fill_s) || std::isnan(late_s) ? 1 : 0;
}
