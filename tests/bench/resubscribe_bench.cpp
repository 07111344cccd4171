// What re-subscribing costs waked: births clients that send a Subscribe every few milliseconds,
// the same one or two in turn, against the same clients subscribing once (docs/performance.md,
// "Re-subscribing").
//
// The real waked runs on ephemeral loopback ports (readiness line, teardown by PID) with its
// own ship, a 200 m container ship at 18 kn fed as NMEA 0183 over UDP, whose wake grows for
// `--warm` seconds. Then, for each mode in turn, `--clients` births clients (quantized INT16,
// every vessel) connect, subscribe, and for `--seconds` read as fast as the stream comes while
// (modes "same" and "alternate") each sends a Subscribe every `--every-ms`; "alternate" changes
// the resolution each time. Figures per mode: the bytes waked wrote (wake_stream_bytes_total),
// the live sets it queued, the CPU time it used (utime + stime of /proc/PID/stat), each beside
// the "once" mode's, and waked's count of re-subscriptions by outcome.
//
// Run: build/release/tests/bench/wake-bench-resubscribe [--clients 14] [--every-ms 5]
//      [--seconds 4] [--warm 6] [--waked PATH]
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "codec/nmea0183_writer.hpp"
#include "figures.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using wake::bench::cpu_seconds;

/// The own ship's RMC and HDT at `t` seconds: 18 kn due east from the origin.
std::string own_ship(double t) {
    constexpr double kn = 18.0;
    const double east_m = kn * 1852.0 / 3600.0 * t;
    const double lon = 4.05 + east_m / (111'320.0 * std::cos(51.95 * M_PI / 180.0));
    return wake::codec::nmea::write_rmc(1767225600.0 + t, 51.95, lon, kn, 90.0, "GP") +
           wake::codec::nmea::write_hdt(90.0, "HE");
}

struct Mode {
    const char* name;
    bool resubscribe;
    bool alternate;
};

struct Figures {
    double bytes = 0.0;
    double live_sets = 0.0;
    double cpu_s = 0.0;
    double seconds = 0.0;
    double unchanged = 0.0, applied = 0.0, deferred = 0.0;
    std::uint64_t subscribes_sent = 0;
    bool failed = false;
};

wake::v1::Subscribe births(float resolution_m) {
    wake::v1::Subscribe s;
    s.set_mode(wake::v1::MODE_BIRTHS);
    s.set_encoding(wake::v1::ENCODING_INT16);
    s.set_resolution_m(resolution_m);
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"what re-subscribing births clients cost waked"};
    int clients = 14;
    int every_ms = 5;
    double seconds = 4.0;
    double warm_s = 6.0;
    std::string waked = WAKED_BIN;
    app.add_option("--clients", clients, "births clients")->check(CLI::Range(1, 16));
    app.add_option("--every-ms", every_ms, "a Subscribe from each this often")
        ->check(CLI::Range(1, 10'000));
    app.add_option("--seconds", seconds, "seconds per mode")->check(CLI::Range(1.0, 600.0));
    app.add_option("--warm", warm_s, "seconds for the wake to grow")->check(CLI::Range(0.0, 600.0));
    app.add_option("--waked", waked, "the waked to run (another build's, to compare)");
    CLI11_PARSE(app, argc, argv);

    wake::testing::WakedProcess w = wake::testing::start_waked(
        waked, "[[vessel]]\nkey = \"own\"\nlength_m = 200\nbeam_m = 32\nclass = \"container\"\n");
    if (w.stream_port == 0) {
        w.keep_dir = true;
        std::fprintf(stderr, "wake-bench-resubscribe: waked gave no readiness line (%s)\n",
                     (w.dir / "stderr.log").c_str());
        return 1;
    }
    const pid_t pid = w.proc->pid();
    std::atomic<bool> feeding{true};
    std::thread feed{[&] {
        const wake::testing::UdpSender udp{w.source_port};
        const auto t0 = Clock::now();
        for (int k = 0; feeding.load(); ++k) {
            std::this_thread::sleep_until(t0 + k * 100ms);
            udp.send(own_ship(0.1 * k));
        }
    }};
    std::this_thread::sleep_for(std::chrono::duration<double>(warm_s));  // the wake grows

    const Mode modes[] = {{"once", false, false}, {"same", true, false}, {"alternate", true, true}};
    std::vector<Figures> results;
    for (const Mode& mode : modes) {
        Figures fig;
        const std::string before = wake::testing::http_get(w.metrics_port, "/metrics");
        const double cpu0 = cpu_seconds(pid);
        const auto t0 = Clock::now();
        std::atomic<std::uint64_t> sent{0};
        std::atomic<bool> failed{false};
        std::vector<std::thread> threads;
        for (int i = 0; i < clients; ++i) {
            threads.emplace_back([&] {
                asio::io_context io;
                wake::stream::StreamClientOptions options;
                options.receive_buffer_bytes = 8 << 20;
                wake::stream::StreamClient c{io, options};
                const wake::v1::Subscribe a = births(0.05F);
                const wake::v1::Subscribe b = births(0.1F);
                if (c.connect(
                        asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port},
                        10s) ||
                    c.subscribe(a, 10s)) {
                    failed = true;
                    return;
                }
                const auto end = t0 + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(seconds));
                auto next = Clock::now() + std::chrono::milliseconds{every_ms};
                bool use_b = false;
                wake::v1::ServerMessage m;
                while (Clock::now() < end) {
                    if (mode.resubscribe && Clock::now() >= next) {
                        use_b = mode.alternate && !use_b;
                        if (c.subscribe(use_b ? b : a, 1s)) {
                            failed = true;
                            return;
                        }
                        ++sent;
                        next += std::chrono::milliseconds{every_ms};
                    }
                    const std::error_code ec = c.read(m, 1ms);
                    if (ec && ec != asio::error::timed_out) {
                        failed = true;
                        return;
                    }
                }
            });
        }
        for (std::thread& t : threads) t.join();
        fig.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        fig.cpu_s = cpu_seconds(pid) - cpu0;
        const std::string after = wake::testing::http_get(w.metrics_port, "/metrics");
        const auto delta = [&](const std::string& name) {
            const double a = wake::testing::metric(after, name);
            const double b = wake::testing::metric(before, name);
            return (std::isnan(a) ? 0.0 : a) - (std::isnan(b) ? 0.0 : b);
        };
        fig.bytes = delta("wake_stream_bytes_total");
        fig.live_sets = delta("wake_stream_live_sets_total");
        fig.unchanged = delta("wake_stream_resubscribes_total{outcome=\"unchanged\"}");
        fig.applied = delta("wake_stream_resubscribes_total{outcome=\"applied\"}");
        fig.deferred = delta("wake_stream_resubscribes_total{outcome=\"deferred\"}");
        fig.subscribes_sent = sent.load();
        fig.failed = failed.load();
        results.push_back(fig);
    }
    feeding = false;
    feed.join();

    std::printf(
        "waked %s: %d births clients, a Subscribe every %d ms in the modes that "
        "re-subscribe, %.0f s a mode after %.0f s of warm-up\n",
        waked.c_str(), clients, every_ms, seconds, warm_s);
    const Figures& once = results.front();
    for (std::size_t i = 0; i < results.size(); ++i) {
        const Figures& f = results[i];
        std::printf(
            "%-9s %8.2f MB/s (x%.2f of once), live sets %5.0f, waked CPU %5.1f %% (x%.2f), "
            "Subscribes sent %6llu: unchanged %.0f, applied %.0f, deferred %.0f%s\n",
            modes[i].name, f.bytes / f.seconds / 1e6, f.bytes / once.bytes, f.live_sets,
            100.0 * f.cpu_s / f.seconds, f.cpu_s / once.cpu_s,
            static_cast<unsigned long long>(f.subscribes_sent), f.unchanged, f.applied, f.deferred,
            f.failed ? " (a client FAILED)" : "");
    }
    w.proc->signal(SIGTERM);
    w.keep_dir = !w.proc->wait_exit(10s);
    return 0;
}
