// wake-bench-web: what browser clients of the web port cost waked, beside the stream port's
// TCP clients, in one run (docs/performance.md, "The web port").
//
// The real waked with the moving fleet of "A thousand moving vessels" (tests/bench/
// moving_fleet.hpp: every vessel reports once a second), a web port and the stream port. Per
// arm a fresh waked; clients added 0 → 1 → 20 (--clients), each step measured: waked's CPU
// seconds (utime + stime, /proc/PID/stat) over the ticks /metrics counted, the frames each
// client took a second and the ticks they lost. A web client is what the page is to waked: a
// WebSocket (websocketpp's client, tests/web/ws_client.hpp) subscribed to the births stream
// at the page's quantum (INT16, 0.05 m), whose messages are parsed as the page parses them
// (delimited ServerMessages) and counted; a TCP client is a births-mode stream client. Each
// client is a thread of this process at nice 19 (render clients have machines of their own;
// here they take what waked leaves).
//
//   wake-bench-web [--vessels N] [--clients 0,1,20] [--warm S] [--settle S] [--duration S]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "figures.hpp"
#include "moving_fleet.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"
#include "ws_client.hpp"
#include "ws_messages.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using wake::bench::ClientCounts;
using wake::bench::cpu_seconds;

wake::v1::Subscribe births_subscription() {
    wake::v1::Subscribe s;
    s.set_mode(wake::v1::MODE_BIRTHS);
    s.set_encoding(wake::v1::ENCODING_INT16);
    s.set_resolution_m(0.05F);
    s.set_include_particles(true);
    return s;
}

/// A web client: subscribes over the WebSocket and counts as read_stream does.
void read_web(std::uint16_t port, ClientCounts& counts, const std::atomic<bool>& stop) {
    wake::bench::make_background();
    int status = 0;
    auto ws = wake::testing::WsClient::connect(port, {}, 30s, status);
    wake::v1::ClientMessage hello;
    *hello.mutable_subscribe() = births_subscription();
    if (!ws || !ws->send(wake::stream::serialize_delimited(hello))) {
        counts.failed = true;
        return;
    }
    counts.subscribed = true;
    wake::v1::ServerMessage m;
    std::uint64_t last_tick = 0;
    bool any = false;
    std::uint64_t bytes = 0;
    std::vector<std::string> bodies;
    while (!stop.load(std::memory_order_relaxed)) {
        const auto payload = ws->receive(200ms);
        if (!payload) {
            if (ws->closed()) {
                counts.failed = true;
                return;
            }
            continue;
        }
        bytes += payload->size();
        counts.bytes = bytes;
        bodies.clear();
        if (!wake::testing::delimited_bodies(*payload, bodies)) {
            counts.failed = true;
            return;
        }
        for (const std::string& body : bodies) {
            if (!m.ParseFromString(body)) {
                counts.failed = true;
                return;
            }
            wake::bench::count_message(m, counts, last_tick, any);
        }
    }
}

struct Options {
    std::string waked = WAKED_BIN;
    std::size_t vessels = 300;
    std::vector<int> clients{0, 1, 20};
    double warm_s = 5.0;
    double settle_s = 3.0;
    double duration_s = 5.0;
};

struct Step {
    int clients = 0;
    double cpu_per_tick_ms = 0.0;
};

std::vector<Step> run_arm(const Options& o, bool web) {
    std::printf("\n%s: waked with %zu vessels; clients at nice 19\n",
                web ? "web port, WebSocket births clients (INT16)"
                    : "stream port, births-mode TCP clients (INT16)",
                o.vessels);
    std::fflush(stdout);
    const std::string config =
        "log_interval_s = 0.5\nmax_vessels = " + std::to_string(o.vessels + 16) +
        "\nthreads = \"auto\"\nstream_max_clients = 256\nstream_max_clients_per_address = 128\n"
        "stream_max_unsubscribed = 128\noutputs = [\"http://127.0.0.1:0\"]\n"
        "\n[origin]\nlat = 51.95\nlon = 4.05\n";
    wake::testing::WakedProcess w = wake::testing::start_waked_in(
        wake::testing::make_waked_dir(), o.waked, config, {"udp://127.0.0.1:0"});
    std::smatch m;
    std::uint16_t web_port = 0;
    if (std::regex_search(w.outputs, m, std::regex{R"(http://127\.0\.0\.1:(\d+))"})) {
        web_port = static_cast<std::uint16_t>(std::stoi(m[1]));
    }
    std::vector<Step> steps;
    if (w.stream_port == 0 || web_port == 0) {
        std::fprintf(stderr, "wake-bench-web: waked did not start (%s)\n",
                     (w.dir / "stderr.log").c_str());
        w.keep_dir = true;
        return steps;
    }
    const pid_t pid = w.proc->pid();
    std::vector<wake::bench::Ship> fleet = wake::bench::make_fleet(o.vessels);
    wake::bench::FeedTargets targets{w.source_port};
    wake::bench::Probe probe{1};
    std::atomic<std::uint64_t> sent{0};
    std::atomic<bool> feed_stop{false};
    std::thread feed{
        [&] { wake::bench::play_feed(fleet, targets, 1.0, false, probe, sent, feed_stop); }};
    std::this_thread::sleep_for(std::chrono::duration<double>(o.warm_s));  // the wakes grow
    std::atomic<bool> stop{false};
    std::vector<std::unique_ptr<ClientCounts>> counts;
    std::vector<std::thread> threads;
    const auto ticks_now = [&] {
        return wake::testing::metric(wake::testing::http_get(w.metrics_port, "/metrics"),
                                     "wake_tick_duration_seconds_count");
    };
    for (const int n : o.clients) {
        while (counts.size() < static_cast<std::size_t>(n)) {
            counts.push_back(std::make_unique<ClientCounts>());
            ClientCounts& c = *counts.back();
            threads.emplace_back([&, web] {
                if (web) {
                    read_web(web_port, c, stop);
                } else {
                    wake::bench::read_stream(w.stream_port, births_subscription(), c, stop);
                }
            });
        }
        std::this_thread::sleep_for(std::chrono::duration<double>(o.settle_s));
        const auto sum = [&](auto field) {
            double s = 0.0;
            for (const auto& c : counts) s += static_cast<double>((*c.*field).load());
            return s;
        };
        const double cpu0 = cpu_seconds(pid);
        const double ticks0 = ticks_now();
        const double frames0 = sum(&ClientCounts::frames);
        const double gaps0 = sum(&ClientCounts::tick_gaps);
        const double bytes0 = sum(&ClientCounts::bytes);
        const auto t0 = Clock::now();
        std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
        const double cpu1 = cpu_seconds(pid);
        const double ticks1 = ticks_now();
        const double dt = wake::bench::seconds_since(t0);
        const double ticks = ticks1 - ticks0;
        Step s;
        s.clients = n;
        s.cpu_per_tick_ms = ticks > 0 ? 1e3 * (cpu1 - cpu0) / ticks : std::nan("");
        int failed = 0;
        for (const auto& c : counts) failed += c->failed ? 1 : 0;
        std::printf(
            "  %2d clients: waked %.3f CPU ms/tick (%.1f ticks/s), %.1f frames/s per "
            "client, %.0f ticks lost, received %.1f MB/s in all%s\n",
            n, s.cpu_per_tick_ms, ticks / dt,
            n > 0 ? (sum(&ClientCounts::frames) - frames0) / n / dt : 0.0,
            sum(&ClientCounts::tick_gaps) - gaps0, (sum(&ClientCounts::bytes) - bytes0) / dt / 1e6,
            failed > 0 ? (" (" + std::to_string(failed) + " failed)").c_str() : "");
        std::fflush(stdout);
        steps.push_back(s);
    }
    stop = true;
    for (std::thread& t : threads) t.join();
    feed_stop = true;
    feed.join();
    const std::string body = wake::testing::http_get(w.metrics_port, "/metrics");
    std::printf("  waked: %.0f skipped ticks, %.0f overruns, %.0f %s frames dropped\n",
                wake::testing::metric(body, "wake_ticks_skipped_total"),
                wake::testing::metric(body, "wake_tick_overruns_total"),
                wake::testing::metric(body, web ? "wake_web_frames_dropped_total"
                                                : "wake_stream_frames_dropped_total"),
                web ? "web" : "stream");
    return steps;
}

void print_ratio(const char* name, const std::vector<Step>& steps) {
    const auto at = [&](int n) -> const Step* {
        for (const Step& s : steps) {
            if (s.clients == n) return &s;
        }
        return nullptr;
    };
    const Step* one = at(1);
    const Step* most = steps.empty() ? nullptr : &steps.back();
    if (one == nullptr || most == nullptr || most->clients <= 1) return;
    std::printf("  %-28s %d clients / 1: %.2f× CPU per tick\n", name, most->clients,
                most->cpu_per_tick_ms / one->cpu_per_tick_ms);
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    CLI::App app{"wake-bench-web: waked's CPU with browser (WebSocket) clients beside TCP ones"};
    app.add_option("--vessels", o.vessels, "moving vessels in the feed")
        ->check(CLI::Range(1, 5000));
    app.add_option("--clients", o.clients, "client counts, in order (default 0,1,20)")
        ->delimiter(',');
    app.add_option("--warm", o.warm_s, "seconds before the first step");
    app.add_option("--settle", o.settle_s, "seconds after clients are added");
    app.add_option("--duration", o.duration_s, "seconds measured per step");
    app.add_option("--waked", o.waked, "the waked to run");
    CLI11_PARSE(app, argc, argv);
    std::sort(o.clients.begin(), o.clients.end());
    std::printf("wake-bench-web: waked %s\n", o.waked.c_str());
    const std::vector<Step> web = run_arm(o, true);
    const std::vector<Step> tcp = run_arm(o, false);
    std::printf("\n");
    print_ratio("web port (WebSocket)", web);
    print_ratio("stream port (TCP)", tcp);
    if (!web.empty() && web.back().clients > 1) {
        const Step* one = nullptr;
        for (const Step& s : web) {
            if (s.clients == 1) one = &s;
        }
        if (one != nullptr) {
            const double r = web.back().cpu_per_tick_ms / one->cpu_per_tick_ms;
            std::printf("  target: %d web clients ≤ 3× one: %s\n", web.back().clients,
                        r <= 3.0 ? "met" : "NOT met");
        }
    }
    return 0;
}
