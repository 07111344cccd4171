// Modbus polling, timed (docs/performance.md, "Modbus polling").
//
// Every measurement is against the real wake-bridge-sim playing config/scenarios/harbour.toml
// as a gateway in the default register map (config/modbus/default.toml: four vessel blocks of
// 25 holding registers each, and a validity coil per block), its readiness line read, stopped
// by PID:
//
//   1. A poll's round trip over loopback TCP. The daemon's own master (ingest::modbus::Client,
//      as the Modbus source uses it) polls the simulator back to back: the map's planned reads
//      (codec::modbus::plan_reads: holding 0..99 and coils 0..3, two requests), then
//      decode_map into observations, as waked does after each poll. Each request and each poll
//      is timed (steady_clock) after a warm-up.
//   2. The same over a socat pty pair: the simulator an RTU slave on one end, the master on the
//      other, both at the same line settings (8E1, --baud). A pty passes bytes as fast as they
//      are written whatever the baud rate, so these figures are the software's; the time the
//      same bytes take on a real line at that rate is printed beside them.
//   3. The tick with 16 pollers: waked with 16 modbus-tcp sources polling every 100 ms (two
//      simulators, 8 clients each, the most one serves; each URI its own unit id, which the
//      simulator echoes) beside waked with its UDP source idle, and beside waked fed the same
//      three vessels over UDP (the simulator's ShipState datagrams at 10 Hz, sizes included):
//      the pollers' vessels make wakes, and that run tells the pollers' own cost from the
//      wakes'. Every run has the same idle UDP source, `threads` fixed and the scenario's
//      origin. After `--warm` seconds (the pollers live first), wake_tick_duration_seconds is
//      read before and after `--duration` seconds: its p50 and p99 as the bucket they fall in,
//      the mean from its _sum and _count, the phases from wake_tick_phase_seconds_total, and
//      the pollers' counters summed over the sources.
//   4. A hung slave: waked with one source against a simulator that reads every request and
//      answers none (--modbus-faults silent=1), beside the idle run; the issue's target is a
//      tick p99 within 1 ms of a run without it. That source's timeouts and state are printed.
//
// The runs of 3 and 4 alternate round by round (in reverse order every other round), since this
// machine is shared and its load drifts; each run is printed, then the medians and their
// differences. Every process shares the machine's cores, the simulators' serving included,
// where a real gateway is a device of its own.
//
// Run: build/release/tests/bench/wake-bench-modbus [--polls 5000] [--warm-polls 500]
//      [--duration 20] [--warm 3] [--runs 2] [--threads 2] [--pollers 16] [--interval-ms 100]
//      [--baud 115200] [--part tcp --part rtu --part tick --part hung]
//      [--waked PATH] [--sim PATH] [--scenario FILE]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "codec/modbus_map.hpp"
#include "config/loaders.hpp"
#include "config/modbus_map.hpp"
#include "figures.hpp"
#include "ingest/modbus_client.hpp"
#include "modbus_server.hpp"
#include "model/vessel_class.hpp"
#include "process.hpp"
#include "pty_pair.hpp"
#include "waked_harness.hpp"

namespace {

namespace mb = wake::codec::modbus;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using wake::bench::bucket_delta;
using wake::bench::bucket_quantile;
using wake::bench::median;
using wake::bench::percentile;
using wake::bench::tick_histogram;
using wake::ingest::modbus::Client;
using wake::ingest::modbus::Endpoint;
using wake::ingest::modbus::Outcome;
using wake::testing::http_get;
using wake::testing::metric;
using wake::testing::metric_sum;
using wake::testing::Process;
using wake::testing::Read;

double seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

double micros(Clock::duration d) {
    return std::chrono::duration<double, std::micro>(d).count();
}

/// wake-bridge-sim serving the scenario, its readiness line read; stopped with SIGTERM at the
/// end (its summary line kept, for the counts).
class Sim {
public:
    Sim(const std::string& bin, const std::string& scenario, const std::vector<std::string>& args) {
        std::vector<std::string> argv{bin, "--scenario", scenario};
        argv.insert(argv.end(), args.begin(), args.end());
        proc_ = std::make_unique<Process>(argv, std::string{}, Read::stderr_lines);
        if (const auto line = proc_->read_line(10s)) ready_ = *line;
        std::smatch m;
        if (std::regex_search(ready_, m, std::regex{R"( modbus-tcp://127\.0\.0\.1:(\d+) )"})) {
            port_ = static_cast<std::uint16_t>(std::stoi(m[1]));
        }
    }
    ~Sim() { (void)stop(); }
    Sim(const Sim&) = delete;
    Sim& operator=(const Sim&) = delete;

    [[nodiscard]] bool ok() const { return ready_.rfind("wake-bridge-sim sending to", 0) == 0; }
    [[nodiscard]] const std::string& ready() const noexcept { return ready_; }
    [[nodiscard]] std::uint16_t port() const noexcept { return port_; }

    /// SIGTERM, and the summary line it prints on its way out.
    std::string stop() {
        if (!proc_->running()) return summary_;
        proc_->signal(SIGTERM);
        while (const auto line = proc_->read_line(10s)) summary_ = *line;
        (void)proc_->wait_exit(10s);
        return summary_;
    }

private:
    std::unique_ptr<Process> proc_;
    std::string ready_;
    std::string summary_;
    std::uint16_t port_ = 0;
};

/// A counter of the simulator's summary line ("modbus_tcp_replies"), or -1.
long counter(const std::string& summary, const std::string& name) {
    std::smatch m;
    if (!std::regex_search(summary, m, std::regex{" " + name + "=(\\d+)"})) return -1;
    return std::stol(m[1]);
}

const char* table_name(mb::Table t) {
    switch (t) {
        case mb::Table::holding:
            return "holding";
        case mb::Table::input:
            return "input";
        case mb::Table::coils:
            return "coils";
    }
    return "?";
}

std::size_t values_per_poll(const std::vector<mb::Range>& reads) {
    std::size_t n = 0;
    for (const mb::Range& r : reads) n += r.count;
    return n;
}

/// What polling back to back measured.
struct PollTimes {
    std::vector<std::vector<double>> request_us;  ///< per planned read
    std::vector<double> poll_us;                  ///< the reads and decode_map
    std::vector<double> decode_us;
    double measured_s = 0.0;
    std::size_t polls = 0;
    std::size_t failed = 0;        ///< reads not answered with data (timed, but not in request_us)
    std::size_t observations = 0;  ///< of the last poll
    std::string error;             ///< the first failure's
};

/// `warm` polls, then `polls` timed ones, each the planned reads and decode_map, as the Modbus
/// source does (ModbusSource::poll) without its interval.
PollTimes poll_back_to_back(Client& client, const mb::Map& map, const std::vector<mb::Range>& reads,
                            std::size_t warm, std::size_t polls) {
    PollTimes t;
    t.request_us.resize(reads.size());
    mb::RegisterImage image;
    std::vector<std::uint16_t> values;
    std::vector<wake::codec::Observation> observations;
    Clock::time_point m0 = Clock::now();
    for (std::size_t i = 0; i < warm + polls; ++i) {
        const bool timed = i >= warm;
        if (i == warm) m0 = Clock::now();
        const auto p0 = Clock::now();
        image.clear();
        bool lost = false;
        for (std::size_t r = 0; r < reads.size(); ++r) {
            const auto s = Clock::now();
            const Outcome outcome = client.read(reads[r], values);
            const auto e = Clock::now();
            if (outcome != Outcome::ok) {
                if (timed) ++t.failed;
                if (t.error.empty()) t.error = client.error();
                lost = outcome == Outcome::link_error;
                if (lost) break;
                client.flush();
                continue;
            }
            image.put(reads[r], values);
            if (timed) t.request_us[r].push_back(micros(e - s));
        }
        if (lost) break;
        const auto d0 = Clock::now();
        observations.clear();
        mb::decode_map(map, image, observations);
        const auto p1 = Clock::now();
        t.observations = observations.size();
        if (timed) {
            t.poll_us.push_back(micros(p1 - p0));
            t.decode_us.push_back(micros(p1 - d0));
            ++t.polls;
        }
    }
    t.measured_s = seconds(Clock::now() - m0);
    return t;
}

void print_poll_times(const PollTimes& t, const mb::Map& map, const std::vector<mb::Range>& reads) {
    for (std::size_t r = 0; r < reads.size(); ++r) {
        const std::vector<double>& us = t.request_us[r];
        std::printf("  request %-7s %5u..%-5u (%3u values): mean %7.1f us, p50 %7.1f, p99 %7.1f\n",
                    table_name(reads[r].table), reads[r].address,
                    reads[r].address + reads[r].count - 1U, reads[r].count, wake::bench::mean(us),
                    percentile(us, 0.50), percentile(us, 0.99));
    }
    std::printf(
        "  poll (%zu requests + decode_map):      mean %7.1f us, p50 %7.1f, p99 %7.1f; "
        "decode_map alone mean %.2f us\n",
        reads.size(), wake::bench::mean(t.poll_us), percentile(t.poll_us, 0.50),
        percentile(t.poll_us, 0.99), wake::bench::mean(t.decode_us));
    const double polls_per_s =
        t.measured_s > 0.0 ? static_cast<double>(t.polls) / t.measured_s : 0.0;
    std::printf(
        "  one poller: %.0f polls/s, %.0f registers/s, %.0f vessels/s (%zu registers and coils, "
        "%zu vessel blocks, %zu observations a poll); %zu of %zu requests failed%s%s\n",
        polls_per_s, polls_per_s * static_cast<double>(values_per_poll(reads)),
        polls_per_s * static_cast<double>(map.vessels.size()), values_per_poll(reads),
        map.vessels.size(), t.observations, t.failed, t.polls * reads.size(),
        t.error.empty() ? "" : ": ", t.error.c_str());
}

/// The seconds a poll's bytes take on a real serial line at `baud`: a read request is 8 bytes
/// (address, function, start, count, CRC), its answer 5 plus the data (2 a register, a coil a
/// bit rounded up to bytes); a character is 11 bits (start, 8 data, parity, stop: Modbus over
/// serial line v1.02 §2.5.1), and every frame is followed by 3.5 characters of silence (a fixed
/// 1.75 ms above 19,200 bit/s, §2.5.1.1).
double line_time_s(const std::vector<mb::Range>& reads, int baud) {
    const double char_s = 11.0 / static_cast<double>(baud);
    const double gap_s = baud > 19200 ? 1.75e-3 : 3.5 * char_s;
    double total = 0.0;
    for (const mb::Range& r : reads) {
        const double data = r.table == mb::Table::coils ? std::ceil(r.count / 8.0) : 2.0 * r.count;
        total += (8.0 + 5.0 + data) * char_s + 2.0 * gap_s;
    }
    return total;
}

/// One waked run's figures, between two reads of /metrics `--duration` seconds apart.
struct RunFigures {
    bool ok = false;
    double measured_s = 0.0;
    double ticks = 0.0;
    double mean_ms = 0.0;
    double p50_ms = 0.0;  ///< the bucket's upper bound
    double p99_ms = 0.0;
    double overruns = 0.0;
    double skipped = 0.0;
    double vessels = 0.0;
    double observations = 0.0;  ///< taken by the tick
    std::array<double, 5> phase_ms{};
    double polls = 0.0;  ///< summed over the Modbus sources
    double requests = 0.0;
    double responses = 0.0;
    double timeouts = 0.0;
    double response_mean_ms = 0.0;
    std::string state;  ///< of the watched source
};

constexpr std::array<const char*, 5> phases = {"ingest", "fleet_state", "emit", "gather", "encode"};

/// The state waked reports for source `uri`: "live", or "reconnecting (REASON)".
std::string source_state(const std::string& body, const std::string& uri) {
    const std::string prefix = "wake_source_state{source=\"" + uri + "\",state=\"";
    std::istringstream in{body};
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(prefix, 0) != 0 || line.substr(line.rfind(' ') + 1) != "1") continue;
        const std::size_t at = prefix.size();
        std::string state = line.substr(at, line.find('"', at) - at);
        const std::string reason_key = ",reason=\"";
        if (const std::size_t r = line.find(reason_key); r != std::string::npos) {
            const std::size_t from = r + reason_key.size();
            state += " (" + line.substr(from, line.rfind("\"}") - from) + ")";
        }
        return state;
    }
    return "unknown";
}

/// What a run is: its sources beyond the idle UDP one, whether the scenario is fed to that one,
/// how many Modbus sources must be live before the warm-up, and the source to report on.
struct Setup {
    std::string name;
    std::vector<std::string> modbus;
    bool fleet_over_udp = false;
    std::size_t live = 0;
    std::string watch;
};

struct Settings {
    std::string waked;
    std::string sim;
    std::string scenario;
    std::string config;
    double warm_s = 3.0;
    double duration_s = 20.0;
};

/// The figures of a waked listening for /metrics on `metrics_port`: the pollers live, the
/// warm-up, then `duration_s` between two reads. Throws std::system_error if waked is gone.
RunFigures measure_run(const Settings& s, const Setup& setup, std::uint16_t metrics_port) {
    RunFigures f;
    // The pollers connect after the readiness line; the warm-up starts once they are all live.
    const auto deadline = Clock::now() + 15s;
    while (setup.live > 0 && Clock::now() < deadline &&
           metric_sum(http_get(metrics_port, "/metrics"), "wake_source_up{source=\"modbus") <
               static_cast<double>(setup.live)) {
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(s.warm_s));  // the wakes grow

    const std::string before = http_get(metrics_port, "/metrics");
    const auto m0 = Clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(s.duration_s));
    const std::string after = http_get(metrics_port, "/metrics");
    f.measured_s = seconds(Clock::now() - m0);
    const auto delta = [&](const std::string& name) {
        return metric(after, name) - metric(before, name);
    };
    const auto delta_sum = [&](const std::string& prefix) {
        return metric_sum(after, prefix) - metric_sum(before, prefix);
    };
    f.ticks = delta("wake_tick_duration_seconds_count");
    const double per_tick_ms = f.ticks > 0.0 ? 1e3 / f.ticks : 0.0;
    f.mean_ms = delta("wake_tick_duration_seconds_sum") * per_tick_ms;
    const auto ticks = bucket_delta(tick_histogram(before), tick_histogram(after));
    f.p50_ms = 1e3 * bucket_quantile(ticks, 0.50);
    f.p99_ms = 1e3 * bucket_quantile(ticks, 0.99);
    f.overruns = delta("wake_tick_overruns_total");
    f.skipped = delta("wake_ticks_skipped_total");
    f.vessels = metric(after, "wake_vessels ");
    f.observations = delta("wake_tick_observations_taken_total");
    for (std::size_t p = 0; p < phases.size(); ++p) {
        f.phase_ms[p] =
            delta(std::string{"wake_tick_phase_seconds_total{phase=\""} + phases[p] + "\"") *
            per_tick_ms;
    }
    f.polls = delta_sum("wake_modbus_polls_total{");
    f.requests = delta_sum("wake_modbus_requests_total{");
    f.responses = delta_sum("wake_modbus_responses_total{");
    f.timeouts = delta_sum("wake_modbus_timeouts_total{");
    f.response_mean_ms = f.responses > 0.0
                             ? 1e3 * delta_sum("wake_modbus_response_seconds_sum{") / f.responses
                             : 0.0;
    if (!setup.watch.empty()) f.state = source_state(after, setup.watch);
    f.ok = true;
    return f;
}

/// How a child ended, as waitpid's status says ("still running" for none).
std::string describe_exit(const std::optional<int>& status) {
    if (!status) return "still running";
    if (WIFSIGNALED(*status)) return "killed by signal " + std::to_string(WTERMSIG(*status));
    return "exited with status " + std::to_string(WEXITSTATUS(*status));
}

RunFigures run_waked(const Settings& s, const Setup& setup) {
    RunFigures f;
    std::vector<std::string> sources{"udp://127.0.0.1:0"};
    sources.insert(sources.end(), setup.modbus.begin(), setup.modbus.end());
    wake::testing::WakedProcess w =
        wake::testing::start_waked_with_sources(s.waked, s.config, sources);
    if (w.metrics_port == 0 || w.source_port == 0) {
        w.keep_dir = true;
        std::fprintf(stderr, "wake-bench-modbus: waked gave no readiness line (%s)\n",
                     (w.dir / "stderr.log").c_str());
        return f;
    }
    std::optional<Sim> feed;
    if (setup.fleet_over_udp) {
        feed.emplace(s.sim, s.scenario,
                     std::vector<std::string>{"--udp", "127.0.0.1:" + std::to_string(w.source_port),
                                              "--format", "proto"});
        if (!feed->ok()) {
            std::fprintf(stderr, "wake-bench-modbus: the UDP feed did not start: %s\n",
                         feed->ready().c_str());
            return f;
        }
    }
    try {
        f = measure_run(s, setup, w.metrics_port);
    } catch (const std::system_error& e) {
        // /metrics refused: waked is gone mid-run. On a shared machine something else may have
        // stopped it; that run is left out, not the whole benchmark.
        const auto status = w.proc->wait_exit(1s);
        std::fprintf(stderr, "wake-bench-modbus: %s: /metrics: %s; waked %s; its log: %s\n",
                     setup.name.c_str(), e.what(), describe_exit(status).c_str(),
                     (w.dir / "stderr.log").c_str());
    }

    if (feed) (void)feed->stop();
    w.proc->signal(SIGTERM);
    // Its log stays if it would not stop, or stopped before its time.
    w.keep_dir = !w.proc->wait_exit(10s) || !f.ok;
    return f;
}

void print_run(std::size_t round, const Setup& setup, const RunFigures& f) {
    if (!f.ok) {
        std::printf("  round %zu  %-15s FAILED\n", round, setup.name.c_str());
        return;
    }
    std::printf(
        "  round %zu  %-15s %5.0f ticks (%.1f/s), mean %.3f ms, p50 <= %.2f ms, p99 <= %.2f ms, "
        "overruns %.0f, skipped %.0f; %.0f vessels, %.0f observations/s; phases ms:",
        round, setup.name.c_str(), f.ticks, f.ticks / f.measured_s, f.mean_ms, f.p50_ms, f.p99_ms,
        f.overruns, f.skipped, f.vessels, f.observations / f.measured_s);
    for (std::size_t p = 0; p < phases.size(); ++p) {
        std::printf(" %s %.3f", phases[p], f.phase_ms[p]);
    }
    std::printf("\n");
    if (!setup.modbus.empty()) {
        std::printf(
            "                           Modbus: %.0f polls (%.1f/s), %.0f requests, %.0f "
            "responses, %.0f timeouts; round trip mean %.3f ms%s%s\n",
            f.polls, f.polls / f.measured_s, f.requests, f.responses, f.timeouts,
            f.response_mean_ms, f.state.empty() ? "" : "; state ", f.state.c_str());
    }
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Modbus polling: round trips over TCP and a pty, and waked's tick with pollers"};
    std::size_t polls = 5000;
    std::size_t warm_polls = 500;
    int baud = 115200;
    std::size_t runs = 2;
    std::string threads = "2";
    std::size_t pollers = 16;
    int interval_ms = 100;
    Settings s;
    s.waked = WAKED_BIN;
    s.sim = WAKE_BRIDGE_SIM_BIN;
    s.scenario = std::string{WAKE_SOURCE_DIR} + "/config/scenarios/harbour.toml";
    std::string socat = WAKE_SOCAT;
    std::vector<std::string> parts{"tcp", "rtu", "tick", "hung"};
    app.add_option("--polls", polls, "polls timed over TCP and over the pty")
        ->check(CLI::Range(1, 10'000'000));
    app.add_option("--warm-polls", warm_polls, "polls before the timed ones");
    app.add_option("--baud", baud, "the pty pair's line rate, both ends (8E1)")
        ->check(CLI::IsMember({9600, 19200, 38400, 57600, 115200, 230400}));
    app.add_option("--duration", s.duration_s, "seconds measured per waked run")
        ->check(CLI::Range(1.0, 3600.0));
    app.add_option("--warm", s.warm_s, "seconds before each waked run is measured")
        ->check(CLI::Range(0.0, 600.0));
    app.add_option("--runs", runs, "rounds of waked runs (each setup once a round)")
        ->check(CLI::Range(1, 100));
    app.add_option("--threads", threads, "waked's threads key (a number)")
        ->check(CLI::Range(1, 64));
    app.add_option("--pollers", pollers, "Modbus sources in the loaded run (8 per simulator)")
        ->check(CLI::Range(1, 64));
    app.add_option("--interval-ms", interval_ms, "the pollers' interval_ms")
        ->check(CLI::Range(10, 60000));
    app.add_option("--part", parts, "what to measure: tcp, rtu, tick, hung (default: all)")
        ->check(CLI::IsMember({"tcp", "rtu", "tick", "hung"}));
    app.add_option("--waked", s.waked, "the waked to run (another build's, to compare)");
    app.add_option("--sim", s.sim, "the wake-bridge-sim to run");
    app.add_option("--scenario", s.scenario, "the scenario the simulators play");
    app.add_option("--socat", socat, "socat, for the pty pair");
    CLI11_PARSE(app, argc, argv);
    const auto wanted = [&](const char* part) {
        return std::find(parts.begin(), parts.end(), part) != parts.end();
    };

    const std::vector<mb::Map>& maps = wake::config::builtin_modbus_maps();
    const mb::Map* map = wake::config::find_modbus_map(maps, "default");
    if (map == nullptr) {
        std::fprintf(stderr, "wake-bench-modbus: no built-in map \"default\"\n");
        return 1;
    }
    const std::vector<mb::Range> reads = mb::plan_reads(map->needed());
    std::printf("wake-bench-modbus: the default map, %zu vessel blocks, %zu requests a poll:",
                map->vessels.size(), reads.size());
    for (const mb::Range& r : reads) {
        std::printf(" %s %u..%u", table_name(r.table), r.address, r.address + r.count - 1U);
    }
    std::printf("; scenario %s\n", s.scenario.c_str());

    if (wanted("tcp")) {
        Sim sim{s.sim, s.scenario, {"--modbus-tcp", "127.0.0.1:0"}};
        if (sim.port() == 0) {
            std::fprintf(stderr, "wake-bench-modbus: the simulator did not start: %s\n",
                         sim.ready().c_str());
            return 1;
        }
        Endpoint e;
        e.host = "127.0.0.1";
        e.port = std::to_string(sim.port());
        Client client;
        if (!client.connect(e, 0.5)) {
            std::fprintf(stderr, "wake-bench-modbus: %s: %s\n", e.describe().c_str(),
                         client.error().c_str());
            return 1;
        }
        std::printf("\nloopback TCP, %s: %zu polls back to back after %zu of warm-up\n",
                    e.describe().c_str(), polls, warm_polls);
        const PollTimes t = poll_back_to_back(client, *map, reads, warm_polls, polls);
        print_poll_times(t, *map, reads);
        client.close();
        const std::string summary = sim.stop();
        std::printf("  the simulator: %ld requests, %ld replies\n",
                    counter(summary, "modbus_tcp_requests"),
                    counter(summary, "modbus_tcp_replies"));
        std::fflush(stdout);
    }

    if (wanted("rtu")) {
        const wake::testing::PtyPair pty{socat};
        if (pty.b.empty()) {
            std::fprintf(stderr, "wake-bench-modbus: socat (%s) gave no pty names\n",
                         socat.c_str());
            return 1;
        }
        Sim sim{
            s.sim,
            s.scenario,
            {"--modbus-rtu", pty.a, "--modbus-baud", std::to_string(baud), "--modbus-parity", "E"}};
        if (!sim.ok()) {
            std::fprintf(stderr, "wake-bench-modbus: the simulator did not start: %s\n",
                         sim.ready().c_str());
            return 1;
        }
        Endpoint e;
        e.rtu = true;
        e.device = pty.b;
        e.baud = baud;
        e.parity = 'E';
        e.data_bits = 8;
        e.stop_bits = 1;
        e.unit = 1;
        Client client;
        if (!client.connect(e, 0.5)) {
            std::fprintf(stderr, "wake-bench-modbus: %s: %s\n", e.describe().c_str(),
                         client.error().c_str());
            return 1;
        }
        std::printf(
            "\nRTU over a socat pty pair, the simulator on %s, the master on %s, %d bit/s 8E1, "
            "unit 1: %zu polls back to back after %zu of warm-up\n",
            pty.a.c_str(), pty.b.c_str(), baud, polls, warm_polls);
        const PollTimes t = poll_back_to_back(client, *map, reads, warm_polls, polls);
        print_poll_times(t, *map, reads);
        const double line_s = line_time_s(reads, baud);
        std::printf(
            "  a pty does not pace bytes at the baud rate: on a real line at %d bit/s the bytes "
            "of a poll and the silences between frames alone take %.1f ms (at most %.0f polls/s, "
            "%.0f vessels/s)\n",
            baud, 1e3 * line_s, 1.0 / line_s, static_cast<double>(map->vessels.size()) / line_s);
        client.close();
        const std::string summary = sim.stop();
        std::printf("  the simulator: %ld requests, %ld replies, %ld bad frames\n",
                    counter(summary, "modbus_rtu_requests"), counter(summary, "modbus_rtu_replies"),
                    counter(summary, "modbus_rtu_bad_frames"));
        std::fflush(stdout);
    }

    if (!wanted("tick") && !wanted("hung")) return 0;
    const auto read_scenario =
        wake::config::load_scenario(s.scenario, wake::model::builtin_vessel_classes());
    if (!read_scenario) {
        std::fprintf(stderr, "wake-bench-modbus: %s\n", read_scenario.error().message.c_str());
        return 1;
    }
    const wake::model::Scenario& scenario = *read_scenario;
    char origin[128];
    std::snprintf(origin, sizeof origin, "origin = { lat = %.9g, lon = %.9g }\n",
                  scenario.origin_lat_deg, scenario.origin_lon_deg);
    s.config = "threads = " + threads + "\n" + origin;

    // The slaves stay up through every run, so that each run has the same processes beside
    // waked; between polls they only step the scenario.
    std::vector<std::unique_ptr<Sim>> slaves;
    std::vector<Setup> setups;
    setups.push_back({"idle", {}, false, 0, {}});
    if (wanted("tick")) {
        setups.push_back({"fleet over UDP", {}, true, 0, {}});
        Setup loaded{std::to_string(pollers) + " pollers", {}, false, pollers, {}};
        for (std::size_t i = 0; i < pollers; ++i) {
            if (i % wake::bridge_sim::max_modbus_clients == 0) {
                slaves.push_back(std::make_unique<Sim>(
                    s.sim, s.scenario, std::vector<std::string>{"--modbus-tcp", "127.0.0.1:0"}));
                if (slaves.back()->port() == 0) {
                    std::fprintf(stderr, "wake-bench-modbus: a simulator did not start: %s\n",
                                 slaves.back()->ready().c_str());
                    return 1;
                }
            }
            // URIs must differ: each its own unit id (the simulator answers every id).
            loaded.modbus.push_back(
                "modbus-tcp://127.0.0.1:" + std::to_string(slaves.back()->port()) +
                "?interval_ms=" + std::to_string(interval_ms) +
                "&unit=" + std::to_string(i % wake::bridge_sim::max_modbus_clients + 1));
        }
        setups.push_back(std::move(loaded));
    }
    if (wanted("hung")) {
        slaves.push_back(
            std::make_unique<Sim>(s.sim, s.scenario,
                                  std::vector<std::string>{"--modbus-tcp", "127.0.0.1:0",
                                                           "--modbus-faults", "silent=1"}));
        if (slaves.back()->port() == 0) {
            std::fprintf(stderr, "wake-bench-modbus: the silent simulator did not start: %s\n",
                         slaves.back()->ready().c_str());
            return 1;
        }
        const std::string uri = "modbus-tcp://127.0.0.1:" + std::to_string(slaves.back()->port()) +
                                "?interval_ms=" + std::to_string(interval_ms);
        setups.push_back({"hung slave", {uri}, false, 0, uri});
    }

    std::printf(
        "\nwaked %s, threads %s, every run with an idle udp:// source; %s; warm %.0f s, "
        "measured %.0f s, rounds: %zu\n",
        s.waked.c_str(), threads.c_str(),
        wanted("tick") ? ("the pollers every " + std::to_string(interval_ms) + " ms").c_str()
                       : "no pollers",
        s.warm_s, s.duration_s, runs);
    std::fflush(stdout);
    std::vector<std::vector<RunFigures>> results(setups.size());
    for (std::size_t round = 0; round < runs; ++round) {
        for (std::size_t k = 0; k < setups.size(); ++k) {
            const std::size_t i = round % 2 == 0 ? k : setups.size() - 1 - k;
            results[i].push_back(run_waked(s, setups[i]));
            print_run(round + 1, setups[i], results[i].back());
        }
    }

    // Medians over the rounds, and their differences.
    struct Medians {
        double mean_ms, p50_ms, p99_ms;
    };
    std::vector<Medians> medians;
    std::printf(
        "\nmedians over the rounds (%zu; of an even count, the mean of the middle two): tick mean "
        "/ p50 bucket / p99 bucket, ms\n",
        runs);
    for (std::size_t i = 0; i < setups.size(); ++i) {
        std::vector<double> mean_ms, p50_ms, p99_ms;
        for (const RunFigures& f : results[i]) {
            if (!f.ok) continue;
            mean_ms.push_back(f.mean_ms);
            p50_ms.push_back(f.p50_ms);
            p99_ms.push_back(f.p99_ms);
        }
        medians.push_back({median(mean_ms), median(p50_ms), median(p99_ms)});
        std::printf("  %-15s %.3f / %.2f / %.2f\n", setups[i].name.c_str(), medians[i].mean_ms,
                    medians[i].p50_ms, medians[i].p99_ms);
    }
    const auto difference = [&](std::size_t a, std::size_t b, const char* what) {
        std::printf("  %-15s - %-15s %+.3f / %+.2f / %+.2f ms  (%s)\n", setups[a].name.c_str(),
                    setups[b].name.c_str(), medians[a].mean_ms - medians[b].mean_ms,
                    medians[a].p50_ms - medians[b].p50_ms, medians[a].p99_ms - medians[b].p99_ms,
                    what);
    };
    std::printf("differences of the medians: mean / p50 / p99\n");
    if (wanted("tick")) {
        difference(2, 0, "all the pollers bring, their vessels' wakes included");
        difference(2, 1, "the pollers' own cost: the same vessels fed over UDP");
    }
    if (wanted("hung")) {
        const std::size_t hung = setups.size() - 1;
        difference(hung, 0, "a slave that never answers");
        const double dp99 = medians[hung].p99_ms - medians[0].p99_ms;
        std::printf("  hung slave: tick p99 within 1 ms of the idle run: %s\n",
                    std::abs(dp99) <= 1.0 + 1e-9 ? "met" : "NOT met");
    }
    if (wanted("hung")) {
        const std::string summary = slaves.back()->stop();
        std::printf("the silent simulator: %ld requests read over all its runs, %ld answered\n",
                    counter(summary, "modbus_tcp_requests"),
                    counter(summary, "modbus_tcp_replies"));
    }
    return 0;
}
