// wake-bridge-sim: plays a scenario as a bridge simulator would put it on the network, so the
// daemon can be run and tested end to end without Bridge Command or a ship: the own ship as
// NMEA 0183 sensor sentences, every other vessel as AIS, over UDP (unicast or multicast), at a
// fixed simulated rate, optionally faster than real time and with injected faults; and the
// same scenario as an NMEA 2000 bus, on a SocketCAN interface or written as a candump log.
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <system_error>

#include "bridge_sim.hpp"
#include "codec/candump.hpp"
#include "common/stop_signal.hpp"
#include "config/config_error.hpp"
#include "config/loaders.hpp"
#include "ingest/can_socket.hpp"
#include "ingest/can_source.hpp"
#include "proto_writer.hpp"
#include "udp_sender.hpp"

namespace {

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

/// An NMEA 2000 source address a device may claim (ISO 11783-5: 254 is the null address, 255
/// the global one).
std::string check_source_address(const std::string& text) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    return end != text.c_str() && *end == '\0' && v >= 0 && v <= 253
               ? std::string{}
               : std::string{"expected an address 0..253"};
}

/// The frames of a run as a `candump -l` log, to a file or stdout.
class CandumpWriter {
public:
    /// `path` "-" is stdout. False, with the reason, when the file cannot be made.
    bool open(const std::string& path, std::string interface, std::string& error) {
        interface_ = std::move(interface);
        if (path == "-") {
            out_ = &std::cout;
            return true;
        }
        file_.open(path, std::ios::binary | std::ios::trunc);
        if (!file_) {
            error = path + ": " + std::generic_category().message(errno);
            return false;
        }
        out_ = &file_;
        return true;
    }
    bool write(double unix_time_s, const wake::codec::n2k::CanFrame& frame) {
        *out_ << wake::codec::candump::format_log_line(unix_time_s, interface_, frame) << '\n';
        return static_cast<bool>(*out_);
    }
    /// Flushes; false when anything could not be written.
    bool close() {
        out_->flush();
        const bool ok = static_cast<bool>(*out_);
        if (file_.is_open()) file_.close();
        return ok && !file_.fail();
    }

private:
    std::string interface_;
    std::ofstream file_;
    std::ostream* out_ = nullptr;
};

}  // namespace

int main(int argc, char** argv) {
    namespace bs = wake::bridge_sim;
    namespace can = wake::ingest::can;
    CLI::App app{
        "Plays a wake scenario as a bridge simulator: own-ship NMEA 0183 and AIS over UDP, "
        "and/or NMEA 2000 on a SocketCAN bus or into a candump log"};
    std::string scenario_file;
    std::string classes_file;
    std::string endpoint;
    std::string can_uri;
    std::string candump_file;
    std::string candump_interface;
    int can_source_address = 1;
    int can_ais_source_address = 2;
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
                   "destination HOST:PORT (IPv4 literal, localhost, or a multicast group)");
    app.add_option("--can", can_uri,
                   "NMEA 2000 on a SocketCAN interface, can://IFNAME (e.g. can://vcan0)");
    app.add_option("--candump", candump_file,
                   "NMEA 2000 as a candump -l log to FILE (- for stdout), stamped with the "
                   "simulated time; alone, as fast as it computes unless --speedup is given");
    app.add_option("--candump-interface", candump_interface,
                   "interface name in the candump log (default: that of --can, else vcan0)");
    app.add_option("--can-source-address", can_source_address,
                   "NMEA 2000 source address of the own ship's sensors (0..253)")
        ->check(check_source_address);
    app.add_option("--can-ais-source-address", can_ais_source_address,
                   "NMEA 2000 source address of the AIS receiver (0..253)")
        ->check(check_source_address);
    app.footer(
        "At least one of --udp, --can and --candump; any together. --format and --faults "
        "apply to --udp only; --ais-class and --static-interval to all outputs.");
    app.add_option("--rate", rate_hz, "simulation steps per simulated second (Hz)")
        ->check(CLI::Range(0.1, 1000.0));
    CLI::Option* speedup_option =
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
    app.add_option("--format", format_text, "nmea | iec61162-450 | proto (--udp)")
        ->check(CLI::IsMember({"nmea", "iec61162-450", "proto"}));
    app.add_option("--faults", faults_text,
                   "per-sentence faults (--udp): drop=P,corrupt=P,dup=P,reorder=P");
    app.add_option("--seed", seed, "seed of the fault generator; the same seed repeats the faults");
    app.add_option("--own", own_id, "scenario id of the own ship (default: the first vessel)");
    app.add_option("--ais-class", ais_class_text,
                   "a: messages 1 and 5 (PGNs 129038, 129794); b: messages 18 and 24 (129039, "
                   "129809, 129810)")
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

    if (endpoint.empty() && can_uri.empty() && candump_file.empty()) {
        std::cerr << "wake-bridge-sim: give at least one output: --udp, --can or --candump\n";
        return 2;
    }
    if (can_source_address == can_ais_source_address) {
        std::cerr << "wake-bridge-sim: --can-source-address and --can-ais-source-address are both "
                  << can_source_address << ": every device on a bus has its own address\n";
        return 2;
    }
    std::string can_interface;
    if (!can_uri.empty()) {
        std::string why;
        const std::optional<std::string> name = wake::ingest::parse_can_uri(can_uri, &why);
        if (!name) {
            std::cerr << "wake-bridge-sim: --can: " << why << '\n';
            return 2;
        }
        can_interface = *name;
    }
    if (candump_interface.empty()) {
        candump_interface = can_interface.empty() ? "vcan0" : can_interface;
    }
    if (!can::valid_interface_name(candump_interface)) {
        std::cerr << "wake-bridge-sim: --candump-interface: '" << candump_interface
                  << "' is not a network interface name (1 to 15 characters, no '/' or ':')\n";
        return 2;
    }
    // A log alone waits for nobody: it is written as fast as it is computed, and so must end.
    const bool log_only = endpoint.empty() && can_uri.empty();
    if (log_only && speedup_option->count() == 0) speedup = 0.0;
    if (log_only && seconds <= 0.0 && !(speedup > 0.0 && std::isfinite(speedup))) {
        std::cerr << "wake-bridge-sim: --candump alone runs as fast as it computes: give "
                     "--seconds\n";
        return 2;
    }

    bs::BridgeSimOptions options;
    options.format = format_text == "proto"          ? bs::Format::proto
                     : format_text == "iec61162-450" ? bs::Format::iec61162_450
                                                     : bs::Format::nmea;
    options.ais_class = ais_class_text == "b" ? bs::AisClass::b : bs::AisClass::a;
    options.own_id = own_id;
    options.seed = seed;
    options.static_interval_s = static_interval_s;
    options.can_addresses.own_ship = static_cast<std::uint8_t>(can_source_address);
    options.can_addresses.ais = static_cast<std::uint8_t>(can_ais_source_address);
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

    // Sockets and files open only after the configuration is known to be good.
    std::string error;
    std::optional<bs::UdpSender> sender;
    if (!endpoint.empty()) {
        sender = bs::UdpSender::open(endpoint, error);
        if (!sender) {
            std::cerr << "wake-bridge-sim: --udp: " << error << '\n';
            return 2;
        }
    }
    can::Socket can_socket;
    if (!can_uri.empty()) {
        std::error_code ec = can_socket.open(can_interface, {});
        bool up = false;
        if (!ec) ec = can::interface_up(can_interface, up);
        if (ec == std::errc::address_family_not_supported) {
            std::cerr << "wake-bridge-sim: --can " << can_uri << ": this kernel has no SocketCAN ("
                      << ec.message() << ")\n";
            return 2;
        }
        if (ec == std::errc::no_such_device) {
            std::cerr << "wake-bridge-sim: --can " << can_uri << ": no interface " << can_interface
                      << '\n';
            return 2;
        }
        if (ec || !up) {
            std::cerr << "wake-bridge-sim: --can " << can_uri << ": interface " << can_interface
                      << (ec ? ": " + ec.message() : std::string{" is down"}) << '\n';
            return 2;
        }
    }
    CandumpWriter candump;
    if (!candump_file.empty() && !candump.open(candump_file, candump_interface, error)) {
        std::cerr << "wake-bridge-sim: --candump: " << error << '\n';
        return 2;
    }

    wake::common::install_stop_handlers();
    std::cerr << "wake-bridge-sim sending to";
    if (!endpoint.empty()) std::cerr << " udp:" << endpoint;
    if (!can_uri.empty()) std::cerr << ' ' << can_uri;
    if (!candump_file.empty()) std::cerr << " candump:" << candump_file;
    if (sender) std::cerr << " format=" << bs::format_name(options.format);
    std::cerr << " vessels=" << scenario.vessels.size()
              << " own=" << sim->vessels()[sim->own_index()].id << " ais-class=" << ais_class_text
              << " rate=" << rate_hz << " speedup=" << speedup << std::endl;

    wake::model::ScenarioPlayer player{scenario};
    const bs::RunOptions run{rate_hz, speedup, seconds};
    bs::RunSinks sinks;
    if (sender) sinks.datagrams = [&](std::string_view d) { return sender->send(d); };
    if (can_socket.is_open() || !candump_file.empty()) {
        sinks.frames = [&](double unix_time_s, const wake::codec::n2k::CanFrame& f) {
            bool ok = true;
            if (can_socket.is_open()) ok = !can_socket.send(f);
            if (!candump_file.empty()) ok = candump.write(unix_time_s, f) && ok;
            return ok;
        };
    }
    const bs::RunStats stats =
        bs::run_bridge_sim(player, *sim, run, sinks, wake::common::stop_requested());
    const bool candump_ok = candump_file.empty() || candump.close();

    const bs::FaultCounts& f = sim->fault_counts();
    std::cerr << "wake-bridge-sim: simulated_s=" << player.time_s() << " steps=" << stats.steps
              << " datagrams=" << stats.datagrams << " bytes=" << stats.bytes
              << " sentences=" << f.offered << " sent=" << f.sent << " dropped=" << f.dropped
              << " corrupted=" << f.corrupted << " duplicated=" << f.duplicated
              << " reordered=" << f.reordered << " send_errors=" << stats.send_failures
              << " can_frames=" << stats.can_frames
              << " can_send_errors=" << stats.can_send_failures << '\n';
    if (!candump_ok) {
        std::cerr << "wake-bridge-sim: --candump: " << candump_file << ": write failed\n";
        return 1;
    }
    return 0;
}
