// wake-bridge-sim: plays a scenario as a bridge simulator would put it on the network, so the
// daemon can be run and tested end to end without Bridge Command or a ship: the own ship as
// NMEA 0183 sensor sentences, every other vessel as AIS, over UDP (unicast or multicast), at a
// fixed simulated rate, optionally faster than real time and with injected faults.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "bridge_sim.hpp"
#include "config/config_error.hpp"
#include "config/loaders.hpp"
#include "proto_writer.hpp"
#include "udp_sender.hpp"

namespace {

std::atomic<bool> stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler may only touch lock-free");

extern "C" void on_signal(int /*signal*/) {
    stop_requested.store(true);
}

void install_signal_handlers() {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

/// `now`, or UTC as `YYYY-MM-DDTHH:MM:SSZ`, to Unix seconds.
std::optional<double> parse_start_time(const std::string& text) {
    if (text == "now") {
        return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
            .count();
    }
    int y = 0;
    unsigned mo = 0;
    unsigned d = 0;
    int h = 0;
    int mi = 0;
    int s = 0;
    char z = 0;
    char extra = 0;
    const int matched =
        std::sscanf(text.c_str(), "%d-%u-%uT%d:%d:%d%c%c", &y, &mo, &d, &h, &mi, &s, &z, &extra);
    if (matched != 7 || z != 'Z' || h < 0 || h > 23 || mi < 0 || mi > 59 || s < 0 || s > 59) {
        return std::nullopt;
    }
    const std::chrono::year_month_day ymd{std::chrono::year{y}, std::chrono::month{mo},
                                          std::chrono::day{d}};
    if (!ymd.ok()) return std::nullopt;
    const auto days = std::chrono::sys_days{ymd}.time_since_epoch().count();
    return static_cast<double>(days) * 86400.0 + h * 3600.0 + mi * 60.0 + s;
}

}  // namespace

int main(int argc, char** argv) {
    namespace bs = wake::bridge_sim;
    CLI::App app{
        "Plays a wake scenario as a bridge simulator: own-ship NMEA 0183 and AIS over UDP"};
    std::string scenario_file;
    std::string classes_file;
    std::string endpoint;
    double rate_hz = 10.0;
    double speedup = 1.0;
    double seconds = 0.0;
    std::string format_text = "nmea";
    std::string faults_text;
    std::uint64_t seed = 1;
    std::string own_id;
    std::string ais_class_text = "a";
    std::string start_time = "2026-01-01T00:00:00Z";
    double static_interval_s = 6.0;
    app.add_option("--scenario", scenario_file, "scenario TOML (config/scenarios/)")->required();
    app.add_option("--classes", classes_file, "vessel-class TOML overriding the built-in classes");
    app.add_option("--udp", endpoint,
                   "destination HOST:PORT (IPv4 literal, localhost, or a multicast group)")
        ->required();
    app.add_option("--rate", rate_hz, "simulation steps per simulated second (Hz)")
        ->check(CLI::Range(0.1, 1000.0));
    app.add_option("--speedup", speedup, "times faster than real time; 0: as fast as possible")
        ->check([](const std::string& text) {
            // Any non-negative number: huge values simply mean "no pacing", as 0 does.
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            return end != text.c_str() && *end == '\0' && v >= 0.0
                       ? std::string{}
                       : std::string{"expected a number, 0 or more"};
        });
    app.add_option("--seconds", seconds, "simulated seconds to run; 0: until SIGINT/SIGTERM")
        ->check(CLI::Range(0.0, 31.0 * 86400.0));
    app.add_option("--format", format_text, "nmea | iec61162-450 | proto")
        ->check(CLI::IsMember({"nmea", "iec61162-450", "proto"}));
    app.add_option("--faults", faults_text,
                   "per-sentence faults: drop=P,corrupt=P,dup=P,reorder=P");
    app.add_option("--seed", seed, "seed of the fault generator; the same seed repeats the faults");
    app.add_option("--own", own_id, "scenario id of the own ship (default: the first vessel)");
    app.add_option("--ais-class", ais_class_text, "a: messages 1 and 5; b: messages 18 and 24")
        ->check(CLI::IsMember({"a", "b"}));
    app.add_option("--start-time", start_time,
                   "simulated UTC at t = 0: YYYY-MM-DDTHH:MM:SSZ or now");
    app.add_option("--static-interval", static_interval_s,
                   "seconds between AIS static reports (messages 5, 24)")
        ->check(CLI::Range(0.1, 3600.0));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }

    bs::BridgeSimOptions options;
    options.format = format_text == "proto"          ? bs::Format::proto
                     : format_text == "iec61162-450" ? bs::Format::iec61162_450
                                                     : bs::Format::nmea;
    options.ais_class = ais_class_text == "b" ? bs::AisClass::b : bs::AisClass::a;
    options.own_id = own_id;
    options.seed = seed;
    options.static_interval_s = static_interval_s;
    if (!faults_text.empty()) {
        std::string error;
        const std::optional<bs::FaultRates> rates = bs::parse_faults(faults_text, error);
        if (!rates) {
            std::cerr << "wake-bridge-sim: --faults: " << error << '\n';
            return 2;
        }
        options.faults = *rates;
    }
    const std::optional<double> start = parse_start_time(start_time);
    if (!start) {
        std::cerr << "wake-bridge-sim: --start-time: expected YYYY-MM-DDTHH:MM:SSZ or now, got '"
                  << start_time << "'\n";
        return 2;
    }
    options.start_unix_s = *start;

    std::vector<wake::model::VesselClass> classes;
    wake::model::Scenario scenario;
    try {
        classes = classes_file.empty() ? wake::model::builtin_vessel_classes()
                                       : wake::config::load_vessel_classes(classes_file);
        scenario = wake::config::load_scenario(scenario_file, classes);
    } catch (const wake::config::ConfigError& e) {
        std::cerr << e.what() << '\n';
        return 2;
    }

    std::optional<bs::BridgeSim> sim;
    try {
        sim.emplace(scenario, classes, options);
    } catch (const std::invalid_argument& e) {
        std::cerr << "wake-bridge-sim: " << scenario_file << ": " << e.what() << '\n';
        return 2;
    }

    // The socket opens only after the configuration is known to be good.
    std::string error;
    std::optional<bs::UdpSender> sender = bs::UdpSender::open(endpoint, error);
    if (!sender) {
        std::cerr << "wake-bridge-sim: --udp: " << error << '\n';
        return 2;
    }

    install_signal_handlers();
    std::cerr << "wake-bridge-sim sending to " << endpoint
              << " format=" << bs::format_name(options.format)
              << " vessels=" << scenario.vessels.size()
              << " own=" << sim->vessels()[sim->own_index()].id << " ais-class=" << ais_class_text
              << " rate=" << rate_hz << " speedup=" << speedup << std::endl;

    wake::model::ScenarioPlayer player{scenario};
    const bs::RunOptions run{rate_hz, speedup, seconds};
    const bs::RunStats stats = bs::run_bridge_sim(
        player, *sim, run, [&](std::string_view d) { return sender->send(d); }, stop_requested);

    const bs::FaultCounts& f = sim->fault_counts();
    std::cerr << "wake-bridge-sim: simulated_s=" << player.time_s() << " steps=" << stats.steps
              << " datagrams=" << stats.datagrams << " bytes=" << stats.bytes
              << " sentences=" << f.offered << " sent=" << f.sent << " dropped=" << f.dropped
              << " corrupted=" << f.corrupted << " duplicated=" << f.duplicated
              << " reordered=" << f.reordered << " send_errors=" << stats.send_failures << '\n';
    return 0;
}
