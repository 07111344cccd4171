// Latency of the whole daemon: one UDP datagram in, the first ParticleFrame that reflects it
// out (docs/performance.md, "Daemon, decoders and stream").
//
// The real waked runs on ephemeral loopback ports, started as tests/integration/waked_test.cpp
// starts it (readiness line, teardown by PID). A stream client subscribes with particles; an
// own-ship feed (GGA, HEHDT, VHW at 10 kn, ROT 0) makes the ship emit. Then, sample after
// sample, a datagram with a new heading is sent and timed (steady_clock) until the ParticleFrame
// that reflects it has been read whole.
//
// "Reflects it", precisely: the server sends, per tick, a FleetState and then the ParticleFrame
// of the same tick (src/stream/stream_server.cpp writes the two back to back, in that order).
// The sample ends with the first ParticleFrame whose tick equals that of a FleetState showing
// vessel "own" at the new heading (within 0.01°), and whose "own" particles include a run of
// age 0: particles spawned at that tick, from the pose with the new heading. Positions are not
// checked one by one: the older particles keep the places they were launched from.
//
// Before each send the client is caught up: it reads until nothing arrives for 10 ms (as the
// integration test's Client::drain does), then waits for the next tick's frame, so it is never
// reading a backlog. Two ways to place the send, alternated sample by sample:
//   - at a random phase of the tick (uniform over one period after a frame arrives): the
//     latency a datagram arriving at any moment sees, the figure the target is stated in;
//   - right after a frame arrives: the datagram always waits almost a whole period, the worst
//     case of the tick loop itself.
// The daemon and this program share the machine's cores, so the figures include scheduling
// delays of a loaded machine; the tick period is printed from the frames themselves.
//
// Run: build/release/tests/bench/wake-bench-latency [--samples 300] [--encoding int16|float32|both]
#include <CLI/CLI.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "figures.hpp"
#include "process.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using wake::bench::percentile;
using wake::testing::Process;

using wake::testing::own_ship_datagram;

using wake::testing::UdpSender;

const wake::v1::FleetState::Vessel* find_vessel(const wake::v1::FleetState& f) {
    for (const auto& v : f.vessels()) {
        if (v.key() == "own") return &v;
    }
    return nullptr;
}

const wake::v1::ParticleFrame::VesselParticles* find_particles(const wake::v1::ParticleFrame& f) {
    for (const auto& v : f.vessels()) {
        if (v.key() == "own") return &v;
    }
    return nullptr;
}

std::size_t particle_count(const wake::v1::ParticleFrame::VesselParticles& v) {
    std::size_t n = 0;
    for (const auto& r : v.runs()) n += r.count();
    return n;
}

bool has_newborn_run(const wake::v1::ParticleFrame::VesselParticles& v) {
    return std::any_of(v.runs().begin(), v.runs().end(),
                       [](const auto& r) { return r.age_s() == 0.0F && r.count() > 0; });
}

struct Client {
    asio::io_context io;
    std::unique_ptr<wake::stream::StreamClient> c;
    wake::v1::ServerMessage m;

    bool connect(std::uint16_t port) {
        c = std::make_unique<wake::stream::StreamClient>(io);
        return !c->connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), port}, 5s);
    }
    bool subscribe(wake::v1::Encoding encoding) {
        wake::v1::Subscribe sub;
        sub.set_include_particles(true);
        sub.set_encoding(encoding);
        return !c->subscribe(sub, 5s);
    }
    /// Reads everything already queued: caught up when nothing arrives for 10 ms.
    void drain() {
        const auto deadline = Clock::now() + 3s;
        while (Clock::now() < deadline && !c->read(m, 10ms)) {
        }
    }
    /// Reads on to the end of the next tick: a FleetState and its ParticleFrame. The tick and
    /// when its frame was read, or nothing by the deadline.
    std::optional<std::pair<std::uint64_t, Clock::time_point>> next_tick() {
        const auto deadline = Clock::now() + 2s;
        bool seen = false;
        std::uint64_t fleet_tick = 0;
        while (Clock::now() < deadline) {
            if (c->read(m, 200ms)) continue;
            if (m.has_fleet()) {
                seen = true;
                fleet_tick = m.fleet().tick();
            } else if (m.has_particles() && seen && m.particles().tick() == fleet_tick) {
                return std::pair{fleet_tick, Clock::now()};
            }
        }
        return std::nullopt;
    }
};

struct Sample {
    double latency_ms = 0.0;
    std::uint64_t ticks_after = 0;  ///< the reflecting tick minus the last tick read before sending
};

struct Pass {
    std::vector<Sample> random_phase;
    std::vector<Sample> after_frame;
    std::vector<double> frame_interval_ms;  ///< between consecutive frames read while caught up
    double tick_period_ms = 0.0;            ///< from FleetState.time_s
    std::size_t particles = 0;              ///< "own" particles in the last frame
    std::size_t frame_bytes = 0;            ///< serialized ParticleFrame, last sample
    int failures = 0;
};

/// Sends a new heading and reads until the ParticleFrame reflecting it; nothing on a timeout.
std::optional<Sample> one_sample(Client& client, const UdpSender& udp, double heading_deg,
                                 std::uint64_t last_tick, Pass& pass) {
    const std::string datagram = own_ship_datagram(heading_deg, 10.0);
    const auto sent = Clock::now();
    udp.send(datagram);
    // A plain flag beside the tick rather than an optional: GCC 12 warns of an uninitialized
    // optional here at -O3 (a false positive).
    bool seen = false;
    std::uint64_t reflecting = 0;
    const auto deadline = sent + 2s;
    while (Clock::now() < deadline) {
        if (client.c->read(client.m, 200ms)) continue;
        const auto& m = client.m;
        if (m.has_fleet()) {
            const auto* v = find_vessel(m.fleet());
            seen = v != nullptr && std::abs(v->heading_deg() - heading_deg) < 0.01;
            reflecting = m.fleet().tick();
        } else if (m.has_particles() && seen && m.particles().tick() == reflecting) {
            const auto received = Clock::now();
            const auto* p = find_particles(m.particles());
            if (p == nullptr || !has_newborn_run(*p)) return std::nullopt;
            pass.particles = particle_count(*p);
            pass.frame_bytes = m.ByteSizeLong();
            return Sample{std::chrono::duration<double, std::milli>(received - sent).count(),
                          reflecting - last_tick};
        }
    }
    return std::nullopt;
}

Pass run_pass(Client& client, const UdpSender& udp, wake::v1::Encoding encoding, int samples,
              std::mt19937_64& rng) {
    Pass pass;
    if (!client.subscribe(encoding)) {
        pass.failures = samples;
        return pass;
    }
    // The ship live and emitting, every store filled to its steady state (the stern's
    // particles live 8 s).
    const auto warm_until = Clock::now() + 9s;
    double heading = 90.0;
    while (Clock::now() < warm_until) {
        udp.send(own_ship_datagram(heading, 10.0));
        client.drain();
    }
    // The tick period, from simulation time, and frames arriving while caught up.
    client.drain();
    double last_time_s = std::nan("");
    std::optional<Clock::time_point> last_arrival;
    for (int i = 0; i < 61; ++i) {
        if (client.c->read(client.m, 1s)) break;
        if (client.m.has_fleet()) {
            if (!std::isnan(last_time_s)) {
                pass.tick_period_ms = (client.m.fleet().time_s() - last_time_s) * 1e3;
            }
            last_time_s = client.m.fleet().time_s();
        } else {
            const auto now = Clock::now();
            if (last_arrival) {
                pass.frame_interval_ms.push_back(
                    std::chrono::duration<double, std::milli>(now - *last_arrival).count());
            }
            last_arrival = now;
        }
    }
    const double period_ms = pass.tick_period_ms > 0 ? pass.tick_period_ms : 1000.0 / 60.0;
    std::uniform_real_distribution<double> phase_ms{0.0, period_ms};
    int index = 0;
    for (int i = 0; i < 2 * samples; ++i) {
        const bool random_phase = i % 2 == 0;
        client.drain();
        const auto fresh = client.next_tick();
        if (!fresh) {
            ++pass.failures;
            continue;
        }
        if (random_phase) {
            std::this_thread::sleep_until(fresh->second +
                                          std::chrono::duration<double, std::milli>(phase_ms(rng)));
        }
        // A heading the ship has not had in the last few hundred samples, written as the
        // sentence writes it (one decimal).
        heading = static_cast<double>((100 + 73 * ++index) % 3600) / 10.0;
        if (const auto s = one_sample(client, udp, heading, fresh->first, pass)) {
            (random_phase ? pass.random_phase : pass.after_frame).push_back(*s);
        } else {
            ++pass.failures;
        }
    }
    return pass;
}

void print_series(const char* name, const std::vector<Sample>& samples) {
    std::vector<double> ms;
    std::size_t next = 0;
    std::size_t later = 0;
    for (const Sample& s : samples) {
        ms.push_back(s.latency_ms);
        (s.ticks_after <= 1 ? next : later) += 1;
    }
    std::printf(
        "  %-22s n=%-4zu p50 %6.2f ms  p99 %6.2f ms  max %6.2f ms  min %5.2f ms  "
        "(reflected by the next tick: %zu, later: %zu)\n",
        name, ms.size(), percentile(ms, 0.5), percentile(ms, 0.99), percentile(ms, 1.0),
        percentile(ms, 0.0), next, later);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Datagram in to first ParticleFrame reflecting it, through the real waked"};
    int samples = 300;
    std::string encoding_name = "both";
    app.add_option("--samples", samples, "samples per placement of the send and per encoding")
        ->check(CLI::Range(10, 100000));
    app.add_option("--encoding", encoding_name, "int16, float32 or both")
        ->check(CLI::IsMember({"int16", "float32", "both"}));
    CLI11_PARSE(app, argc, argv);

    wake::testing::WakedProcess w = wake::testing::start_waked(WAKED_BIN);
    if (w.stream_port == 0) {
        w.keep_dir = true;
        std::fprintf(stderr, "wake-bench-latency: waked gave no readiness line (%s)\n",
                     (w.dir / "stderr.log").c_str());
        return 1;
    }
    Client client;
    if (!client.connect(w.stream_port)) {
        std::fprintf(stderr, "wake-bench-latency: cannot connect to the stream\n");
        return 1;
    }
    const UdpSender udp{w.source_port};
    std::mt19937_64 rng{2026};

    std::vector<std::pair<const char*, wake::v1::Encoding>> encodings;
    // "int16": the compact INT16_DELTA, as the figures in docs/performance.md were taken.
    if (encoding_name != "float32") encodings.emplace_back("int16", wake::v1::ENCODING_INT16_DELTA);
    if (encoding_name != "int16") encodings.emplace_back("float32", wake::v1::ENCODING_FLOAT32);

    int failures = 0;
    double worst_p99_ms = 0.0;
    double period_ms = 0.0;
    std::printf("waked %s, stream and sources on loopback, %d samples per row\n", WAKED_BIN,
                samples);
    for (const auto& [name, encoding] : encodings) {
        const Pass pass = run_pass(client, udp, encoding, samples, rng);
        failures += pass.failures;
        period_ms = pass.tick_period_ms;
        std::printf(
            "\n%s: %zu own-ship particles, ParticleFrame %zu bytes; tick period %.3f ms "
            "(simulation), frames read every %.2f ms (median wall)\n",
            name, pass.particles, pass.frame_bytes, pass.tick_period_ms,
            percentile(pass.frame_interval_ms, 0.5));
        print_series("random phase", pass.random_phase);
        print_series("right after a frame", pass.after_frame);
        std::vector<double> ms;
        for (const Sample& s : pass.random_phase) ms.push_back(s.latency_ms);
        worst_p99_ms = std::max(worst_p99_ms, percentile(ms, 0.99));
        if (pass.failures > 0) std::printf("  %d samples failed (timeout)\n", pass.failures);
    }

    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(2s);
    std::printf(
        "\ndatagram to reflecting ParticleFrame, random phase: p99 %.2f ms "
        "(target <= one tick + 2 ms = %.2f ms): %s\n",
        worst_p99_ms, period_ms + 2.0, worst_p99_ms <= period_ms + 2.0 ? "met" : "not met");
    if (!status) std::printf("note: waked did not stop within 2 s of SIGTERM\n");
    return failures > 0 ? 1 : 0;
}
