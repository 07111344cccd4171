// waked end to end with a busy port's AIS feed (docs/performance.md,
// "A thousand moving vessels, end to end").
//
// The real waked runs on ephemeral loopback ports, started as tests/integration/ starts it
// (readiness line, teardown by PID), with max_vessels just above the fleet and every other key
// its default (particle_budget, births_budget_per_s, threads "auto"). One thread plays a fleet
// of `--vessels` moving Class A vessels of mixed sizes, as an AIS receiver on the bridge network
// would pass them on: message 5 (name, type, dimensions) once each at the start, then message 1
// position reports, each vessel once a second, spread evenly over the second. They move as
// reported (speed along the heading, some of them turning), on a 500 m grid around the origin.
//
// Clients, each reading on a thread of its own as fast as the stream comes (the births and
// full-frame clients at nice 19: render clients have machines of their own, and here they
// take only what waked leaves of its two cores):
//   - a births client (MODE_BIRTHS, quantized, every vessel), counting births frames, live sets
//     (the first, and one per resync after lost ticks) and ticks missing between frames;
//   - a full-frame client (INT16, every vessel, max_rate_hz 2), counting frames;
//   - a probe client subscribed to one vessel, FleetState only, every tick. The probe vessel
//     (the first of the fleet, a 150 m cargo ship) reports `--probe-hz` times a second on
//     average, at random intervals (so at every phase of the tick), its heading alternating
//     between 90° and 110°; each report is timed from its sendto() to the
//     first FleetState showing its heading (within 1°, the meridian convergence apart): the
//     datagram → stream latency.
//
// After `--warm` seconds (the wakes grow to their length, the budget fills), the program
// measures for `--duration` seconds: skipped ticks and overruns, the tick's duration
// (wake_tick_duration_seconds: its p99 read off the histogram, the bucket it falls in), RSS
// (VmRSS sampled every 200 ms, and VmHWM), the latency samples, and what the clients got.
// Each target is printed with its figure and "met" or "NOT met".
//
// Run: build/release/tests/bench/wake-bench-fleet [--vessels 1000] [--duration 60] [--warm 30]
//      [--probe-hz 5] [--threads auto|N] [--budget N] [--births-budget N] [--realtime N]
//      [--instrument-realtime true|false] [--no-clients]
//
// The instrument, the probe's reader and the sender that stamps each probe report, runs at
// SCHED_FIFO 50 where permitted (root; --instrument-realtime false: not), so that the latency
// measured is waked's and not this process's own wait for a core beside the load it makes.
//      [--waked PATH]
#include <CLI/CLI.hpp>

#include <pthread.h>
#include <sched.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "figures.hpp"
#include "moving_fleet.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using wake::bench::bucket_delta;
using wake::bench::bucket_quantile;
using wake::bench::Clock;
using wake::bench::percentile;
using wake::bench::seconds_since;
using wake::bench::tick_histogram;

struct ProcStatus {
    double rss_mib = 0.0;
    double hwm_mib = 0.0;
};

ProcStatus proc_status(pid_t pid) {
    ProcStatus s;
    std::ifstream in{"/proc/" + std::to_string(pid) + "/status"};
    std::string key;
    while (in >> key) {
        double kib = 0.0;
        if (key == "VmRSS:" && in >> kib) s.rss_mib = kib / 1024.0;
        if (key == "VmHWM:" && in >> kib) s.hwm_mib = kib / 1024.0;
    }
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"waked end to end with a thousand moving AIS vessels"};
    std::size_t vessels = 1000;
    double duration_s = 60.0;
    double warm_s = 30.0;
    double probe_hz = 5.0;
    std::string threads = "auto";
    std::size_t budget = 0;
    double births_budget = 0.0;
    bool no_clients = false;
    std::string waked = WAKED_BIN;
    app.add_option("--vessels", vessels, "moving vessels in the feed")
        ->check(CLI::Range(1, 20'000));
    app.add_option("--duration", duration_s, "seconds measured")->check(CLI::Range(1.0, 3600.0));
    app.add_option("--warm", warm_s, "seconds before the measurement")
        ->check(CLI::Range(0.0, 3600.0));
    app.add_option("--probe-hz", probe_hz, "reports a second of the probe vessel")
        ->check(CLI::Range(1.0, 50.0));
    app.add_option("--threads", threads, "waked's threads key (auto or a number)");
    app.add_option("--budget", budget, "waked's particle_budget (0: its default)");
    app.add_option("--births-budget", births_budget,
                   "waked's births_budget_per_s (0: its default)");
    bool instrument_realtime = true;
    app.add_option("--instrument-realtime", instrument_realtime,
                   "the probe's reader and the sender at SCHED_FIFO 50 where permitted "
                   "(default true)");
    int realtime = 0;
    app.add_option("--realtime", realtime,
                   "waked's realtime_priority (SCHED_FIFO for its tick; 0: its default, off)")
        ->check(CLI::Range(0, 99));
    app.add_flag("--no-clients", no_clients, "no births or full-frame client (the probe stays)");
    app.add_option("--waked", waked, "the waked to run (another build's, to compare)");
    bool shipped = false;
    app.add_flag("--shipped-config", shipped,
                 "config/waked.toml as shipped (its max_vessels) instead of max_vessels just "
                 "above the fleet");
    bool burst = false;
    app.add_flag("--burst", burst,
                 "every vessel's static report at once at the start, as fast as one socket "
                 "sends (an AIS receiver passing on the picture it holds), instead of over a "
                 "second");
    CLI11_PARSE(app, argc, argv);

    // The shipped file as it is (its keys may not be set twice, so --threads, --budget,
    // --births-budget and --realtime do not apply), with the bench's origin.
    std::string shipped_text;
    if (shipped) {
        std::ifstream in{std::string{WAKE_SOURCE_DIR} + "/config/waked.toml"};
        shipped_text.assign(std::istreambuf_iterator<char>{in}, {});
        if (shipped_text.empty()) {
            std::fprintf(stderr, "wake-bench-fleet: cannot read config/waked.toml\n");
            return 1;
        }
    }
    std::string config = "max_vessels = " + std::to_string(vessels + 16) + "\n";
    config += threads == "auto" ? "threads = \"auto\"\n" : "threads = " + threads + "\n";
    if (budget > 0) config += "particle_budget = " + std::to_string(budget) + "\n";
    if (realtime > 0) config += "realtime_priority = " + std::to_string(realtime) + "\n";
    if (births_budget > 0.0) {
        config += "births_budget_per_s = " + std::to_string(births_budget) + "\n";
    }
    wake::testing::WakedProcess w =
        shipped ? wake::testing::start_waked_with_config(
                      waked, shipped_text + "\n[origin]\nlat = 51.95\nlon = 4.05\n")
                : wake::testing::start_waked(waked, config);
    if (w.stream_port == 0) {
        w.keep_dir = true;
        std::fprintf(stderr, "wake-bench-fleet: waked gave no readiness line (%s)\n",
                     (w.dir / "stderr.log").c_str());
        return 1;
    }
    const pid_t pid = w.proc->pid();

    std::vector<wake::bench::Ship> fleet = wake::bench::make_fleet(vessels);
    const std::string probe_key = std::to_string(fleet[0].mmsi);
    wake::bench::Probe probe{1};

    std::atomic<bool> stop{false};
    std::atomic<bool> instrument_fifo{instrument_realtime};
    const auto instrument = [&] {
        if (instrument_realtime && !wake::bench::make_realtime()) instrument_fifo.store(false);
    };
    std::thread probe_thread{[&] {
        instrument();
        if (!wake::bench::read_probe(w.stream_port, probe_key, probe, 0, stop)) {
            std::fprintf(stderr, "wake-bench-fleet: the probe cannot subscribe\n");
        }
    }};

    wake::bench::ClientCounts births_counts;
    wake::bench::ClientCounts frames_counts;
    std::thread births_thread;
    std::thread frames_thread;
    if (!no_clients) {
        wake::v1::Subscribe births;
        births.set_mode(wake::v1::MODE_BIRTHS);
        births.set_encoding(wake::v1::ENCODING_INT16);
        births_thread = std::thread{
            [&, births] { wake::bench::read_stream(w.stream_port, births, births_counts, stop); }};
        wake::v1::Subscribe frames;
        frames.set_include_particles(true);
        frames.set_encoding(wake::v1::ENCODING_INT16);
        frames.set_max_rate_hz(2.0);
        frames_thread = std::thread{
            [&, frames] { wake::bench::read_stream(w.stream_port, frames, frames_counts, stop); }};
    }

    // The feed: statics over the first second, then every vessel once a second, spread evenly;
    // the probe `probe_hz` times a second between them.
    wake::bench::FeedTargets udp{w.source_port};
    std::atomic<std::uint64_t> sent{0};
    std::thread sender{[&] {
        instrument();
        wake::bench::play_feed(fleet, udp, probe_hz, burst, probe, sent, stop);
    }};

    std::printf(
        "waked %s: %zu moving AIS vessels at 1 Hz (the probe at %.0f Hz), threads %s, "
        "particle_budget %s, births_budget_per_s %s; warm %.0f s, measured %.0f s; clients: %s\n",
        waked.c_str(), vessels, probe_hz, threads.c_str(),
        budget > 0 ? std::to_string(budget).c_str() : "default",
        births_budget > 0.0 ? std::to_string(births_budget).c_str() : "default", warm_s, duration_s,
        no_clients ? "the probe only" : "births, full frames at 2 Hz, the probe");
    std::printf("instrument (probe reader, sender): %s; waked's realtime_priority %d\n",
                instrument_fifo.load() ? "SCHED_FIFO 50" : "the normal scheduler", realtime);
    std::fflush(stdout);
    std::this_thread::sleep_for(std::chrono::duration<double>(warm_s));  // the wakes grow

    const std::string before = wake::testing::http_get(w.metrics_port, "/metrics");
    // The start: every vessel first heard within the first second (its static report), then
    // its first position within the next; the warm-up's ticks and evictions.
    std::printf(
        "start (the first %.0f s): %.0f ticks, skipped %.0f, overruns %.0f, longest tick "
        "≤ %.1f ms (histogram bucket), %.0f vessels tracked, %.0f evictions, %.0f datagrams "
        "dropped by the kernel\n",
        warm_s, wake::testing::metric(before, "wake_tick_duration_seconds_count"),
        wake::testing::metric(before, "wake_ticks_skipped_total"),
        wake::testing::metric(before, "wake_tick_overruns_total"),
        1e3 * bucket_quantile(tick_histogram(before), 1.0),
        wake::testing::metric(before, "wake_vessels "),
        wake::testing::metric(before, "wake_vessel_evictions_total"),
        wake::testing::metric_sum(before, "wake_source_kernel_drops_total{"));
    std::fflush(stdout);
    const auto births_before = births_counts.frames.load();
    const auto frames_before = frames_counts.frames.load();
    const auto births_bytes_before = births_counts.bytes.load();
    const auto frames_bytes_before = frames_counts.bytes.load();
    const auto gaps_before = births_counts.tick_gaps.load();
    const auto resyncs_before = births_counts.live_sets.load();
    const auto sent_before = sent.load();
    probe.measuring = true;
    const auto m0 = Clock::now();
    double rss_max = 0.0;
    double rss_sum = 0.0;
    int rss_samples = 0;
    while (seconds_since(m0) < duration_s) {
        const ProcStatus s = proc_status(pid);
        rss_max = std::max(rss_max, s.rss_mib);
        rss_sum += s.rss_mib;
        ++rss_samples;
        std::this_thread::sleep_for(200ms);  // a benchmark's sampling period, not a wait
    }
    probe.measuring = false;
    const double measured_s = seconds_since(m0);
    const std::string after = wake::testing::http_get(w.metrics_port, "/metrics");
    const ProcStatus end_status = proc_status(pid);
    stop = true;
    sender.join();
    probe_thread.join();
    if (births_thread.joinable()) births_thread.join();
    if (frames_thread.joinable()) frames_thread.join();

    const auto delta = [&](const char* name) {
        return wake::testing::metric(after, name) - wake::testing::metric(before, name);
    };
    const auto now_value = [&](const char* name) { return wake::testing::metric(after, name); };
    const double ticks = delta("wake_tick_duration_seconds_count");
    const double skipped = delta("wake_ticks_skipped_total");
    const double overruns = delta("wake_tick_overruns_total");
    // p99 from the histogram: the upper bound of the bucket the 99th percentile falls in.
    const auto tick_delta = bucket_delta(tick_histogram(before), tick_histogram(after));
    const double p99_bound = bucket_quantile(tick_delta, 0.99);
    const double p50_bound = bucket_quantile(tick_delta, 0.50);
    double within_8ms = 0.0;
    for (const auto& [bound, n] : tick_delta) {
        if (bound <= 0.008 + 1e-12) within_8ms = n;
    }
    // The same for how late the ticks began.
    const auto d1 = tick_histogram(after, "wake_tick_start_delay_seconds");
    const double delay_p99_bound = bucket_quantile(
        bucket_delta(tick_histogram(before, "wake_tick_start_delay_seconds"), d1), 0.99);
    // Waked's own figure for every observation: from its source's queue to the FleetState.
    const auto l1 = tick_histogram(after, "wake_observation_to_stream_seconds");
    const auto latency_delta =
        bucket_delta(tick_histogram(before, "wake_observation_to_stream_seconds"), l1);
    const double observed = delta("wake_observation_to_stream_seconds_count");
    const double waked_p50_bound = bucket_quantile(latency_delta, 0.50);
    const double waked_p99_bound = bucket_quantile(latency_delta, 0.99);
    const double live = now_value("wake_live_particles{emitter=\"ship_wave\"}") +
                        now_value("wake_live_particles{emitter=\"bow\"}") +
                        now_value("wake_live_particles{emitter=\"stern\"}");
    const double budget_particles = now_value("wake_particle_budget ");
    // The pool's memory (36-byte records) is what the budget bounds.
    const double budget_mib = budget_particles * 36.0 / (1024.0 * 1024.0);
    const double period_ms = 1e3 / 60.0;
    const std::vector<double> latencies_ms = probe.latencies_ms(0);
    const double latency_p50 = percentile(latencies_ms, 0.50);
    const double latency_p99 = percentile(latencies_ms, 0.99);

    std::printf(
        "\nfleet: %.0f vessels tracked, %.0f live particles (budget %.0f, slots in use "
        "%.0f), births %.2f M/s, thinned %.2f M/s, refused %.0f\n",
        now_value("wake_vessels "), live, budget_particles,
        now_value("wake_particle_slots_in_use "),
        (delta("wake_births_total{emitter=\"ship_wave\"}") +
         delta("wake_births_total{emitter=\"bow\"}") +
         delta("wake_births_total{emitter=\"stern\"}")) /
            measured_s / 1e6,
        delta("wake_births_thinned_total") / measured_s / 1e6,
        delta("wake_births_refused_total{emitter=\"ship_wave\"}") +
            delta("wake_births_refused_total{emitter=\"bow\"}") +
            delta("wake_births_refused_total{emitter=\"stern\"}"));
    std::printf(
        "feed: %.0f datagrams/s sent, waked received %.0f/s, kernel drops %.0f, "
        "queue drops %.0f\n",
        static_cast<double>(sent.load() - sent_before) / measured_s,
        delta("wake_datagrams_total") / measured_s, delta("wake_source_kernel_drops_total"),
        delta("wake_source_queue_drops_total"));
    std::printf(
        "ticks: %.0f in %.1f s (%.1f/s), mean %.2f ms, p50 ≤ %.1f ms, p99 ≤ %.1f ms "
        "(histogram bucket), %.2f %% within 8 ms; overruns %.0f, skipped %.0f; ",
        ticks, measured_s, ticks / measured_s,
        ticks > 0 ? 1e3 * delta("wake_tick_duration_seconds_sum") / ticks : 0.0, 1e3 * p50_bound,
        1e3 * p99_bound, ticks > 0 ? 100.0 * within_8ms / ticks : 0.0, overruns, skipped);
    if (d1.empty()) {
        std::printf("start delays not exported (an older waked)\n");
    } else {
        std::printf("began late by %.2f ms on average, p99 ≤ %.2f ms\n",
                    ticks > 0 ? 1e3 * delta("wake_tick_start_delay_seconds_sum") / ticks : 0.0,
                    1e3 * delay_p99_bound);
    }
    std::printf("full frames: %.0f built, %.1f ticks each on average\n",
                delta("wake_frames_built_total"),
                delta("wake_frames_built_total") > 0
                    ? delta("wake_frame_build_ticks_total") / delta("wake_frames_built_total")
                    : 0.0);
    std::printf("tick phases, mean ms:");
    for (const char* phase : {"ingest", "fleet_state", "emit", "gather", "encode"}) {
        const std::string name =
            std::string{"wake_tick_phase_seconds_total{phase=\""} + phase + "\"";
        std::printf(" %s %.2f", phase, ticks > 0 ? 1e3 * delta(name.c_str()) / ticks : 0.0);
    }
    std::printf("\n");
    std::printf(
        "memory: RSS mean %.0f MiB, max %.0f MiB, VmHWM %.0f MiB; pool at the budget "
        "%.0f MiB\n",
        rss_samples > 0 ? rss_sum / rss_samples : 0.0, rss_max, end_status.hwm_mib, budget_mib);
    std::printf(
        "probe: %zu heading changes timed, p50 %.2f ms, p99 %.2f ms, max %.2f ms; "
        "%llu superseded unseen\n",
        latencies_ms.size(), latency_p50, latency_p99,
        latencies_ms.empty() ? std::nan("")
                             : *std::max_element(latencies_ms.begin(), latencies_ms.end()),
        static_cast<unsigned long long>(probe.missed(0)));
    if (l1.empty()) {
        std::printf("waked: observation to stream not exported (an older waked)\n");
    } else {
        std::printf(
            "waked: %.0f observations from queue to FleetState, mean %.2f ms, p50 ≤ %.0f ms, "
            "p99 ≤ %.0f ms (histogram bucket)\n",
            observed,
            observed > 0 ? 1e3 * delta("wake_observation_to_stream_seconds_sum") / observed : 0.0,
            1e3 * waked_p50_bound, 1e3 * waked_p99_bound);
    }
    if (!no_clients) {
        std::printf(
            "births client: %llu frames (%.1f/s), %.2f MB/s, %llu live sets after the "
            "first, %llu ticks lost%s\n",
            static_cast<unsigned long long>(births_counts.frames - births_before),
            static_cast<double>(births_counts.frames - births_before) / measured_s,
            static_cast<double>(births_counts.bytes - births_bytes_before) / measured_s / 1e6,
            static_cast<unsigned long long>(births_counts.live_sets - resyncs_before),
            static_cast<unsigned long long>(births_counts.tick_gaps - gaps_before),
            births_counts.failed ? " (FAILED)" : "");
        std::printf(
            "full-frame client: %llu frames (%.2f/s), %.2f MB/s%s\n",
            static_cast<unsigned long long>(frames_counts.frames - frames_before),
            static_cast<double>(frames_counts.frames - frames_before) / measured_s,
            static_cast<double>(frames_counts.bytes - frames_bytes_before) / measured_s / 1e6,
            frames_counts.failed ? " (FAILED)" : "");
        std::printf("stream (server): frames dropped %.0f since the start\n",
                    now_value("wake_stream_frames_dropped_total"));
    }

    // The targets.
    const auto verdict = [](bool met) { return met ? "met" : "NOT met"; };
    const double rss_limit = budget_mib + 256.0;
    std::printf("\ntargets:\n");
    const double start_skipped = wake::testing::metric(before, "wake_ticks_skipped_total");
    std::printf("  zero skipped ticks at the start       %6.0f          %s\n", start_skipped,
                verdict(start_skipped == 0.0));
    std::printf("  zero skipped ticks                    %6.0f          %s\n", skipped,
                verdict(skipped == 0.0));
    std::printf("  tick p99 <= 8 ms                      %6.1f ms       %s\n", 1e3 * p99_bound,
                verdict(p99_bound <= 0.008 + 1e-12));
    std::printf("  RSS <= budget + 256 MiB (%4.0f MiB)   %6.0f MiB      %s\n", rss_limit,
                end_status.hwm_mib, verdict(end_status.hwm_mib <= rss_limit));
    std::printf("  datagram -> stream p99 <= %.1f ms     %6.2f ms       %s\n", period_ms + 2.0,
                latency_p99, verdict(latency_p99 <= period_ms + 2.0));
    if (!no_clients) {
        const bool served = !births_counts.failed && !frames_counts.failed &&
                            births_counts.tick_gaps == gaps_before &&
                            births_counts.live_sets == resyncs_before &&
                            frames_counts.frames - frames_before >=
                                static_cast<std::uint64_t>(2.0 * measured_s * 0.95);
        std::printf("  both clients served, none lost a tick                   %s\n",
                    verdict(served));
    }

    w.proc->signal(SIGTERM);
    w.keep_dir = !w.proc->wait_exit(10s);  // its log stays if it would not stop
    return 0;
}
