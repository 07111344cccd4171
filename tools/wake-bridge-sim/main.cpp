// wake-bridge-sim: plays a scenario as a bridge simulator would put it on the network, so the
// daemon can be run and tested end to end without Bridge Command or a ship: the own ship as
// NMEA 0183 sensor sentences, every other vessel as AIS, over UDP (unicast or multicast), at a
// fixed simulated rate, optionally faster than real time and with injected faults; and the
// same scenario as an NMEA 2000 bus, on a SocketCAN interface or written as a candump log, and
// as a Modbus gateway's registers, over TCP or a serial line, with injected Modbus faults.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "bridge_sim.hpp"
#include "codec/candump.hpp"
#include "common/setup_error.hpp"
#include "common/stop_signal.hpp"
#include "config/config_error.hpp"
#include "config/loaders.hpp"
#include "config/modbus_map.hpp"
#include "config/toml_reader.hpp"
#include "dds_writer.hpp"
#include "dis_writer.hpp"
#include "ingest/can_socket.hpp"
#include "ingest/can_source.hpp"
#include "modbus_image.hpp"
#include "modbus_server.hpp"
#include "proto_writer.hpp"
#include "udp_sender.hpp"
#include "version/version.hpp"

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
    /// `path` "-" is stdout. Refused, with the OS's reason, when the file cannot be made.
    static wake::common::SetupResult<CandumpWriter> open(const std::string& path,
                                                         std::string interface) {
        CandumpWriter w;
        w.interface_ = std::move(interface);
        if (path == "-") {
            w.to_stdout_ = true;
            return w;
        }
        w.file_.open(path, std::ios::binary | std::ios::trunc);
        if (!w.file_) {
            return wake::common::SetupError{path + ": " + std::generic_category().message(errno),
                                            wake::common::SetupError::Kind::unreadable};
        }
        return w;
    }
    bool write(double unix_time_s, const wake::codec::n2k::CanFrame& frame) {
        out() << wake::codec::candump::format_log_line(unix_time_s, interface_, frame) << '\n';
        return static_cast<bool>(out());
    }
    /// Flushes; false when anything could not be written.
    bool close() {
        out().flush();
        const bool ok = static_cast<bool>(out());
        if (file_.is_open()) file_.close();
        return ok && !file_.fail();
    }

private:
    CandumpWriter() = default;
    // Chosen at each use rather than held as a pointer, which a move would leave aimed at the
    // moved-from file.
    std::ostream& out() { return to_stdout_ ? std::cout : file_; }

    std::string interface_;
    std::ofstream file_;
    bool to_stdout_ = false;
};

/// The baud rates libmodbus 3.1 sets on Linux; it takes any other silently as 9600.
std::string check_baud(const std::string& text) {
    static constexpr long rates[] = {110,     300,     600,     1200,    2400,    4800,
                                     9600,    19200,   38400,   57600,   115200,  230400,
                                     460800,  500000,  576000,  921600,  1000000, 1152000,
                                     1500000, 2500000, 3000000, 3500000, 4000000};
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    const bool number = end != text.c_str() && *end == '\0';
    if (number && std::find(std::begin(rates), std::end(rates), v) != std::end(rates)) return {};
    return "expected a standard rate (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, …)";
}

/// Toggled by SIGUSR1: while set, the Modbus outputs read requests and answer none, so a test
/// (or a person) makes the gateway fall silent and come back at a moment of its choosing.
std::atomic<bool>& modbus_silenced() noexcept {
    static std::atomic<bool> flag{false};
    return flag;
}

extern "C" void on_toggle_silence(int /*signal*/) {
    // Only this handler writes the flag, so a load and a store are a toggle.
    std::atomic<bool>& flag = modbus_silenced();
    flag.store(!flag.load());
}

void install_silence_toggle() {
    (void)modbus_silenced();
    struct sigaction action {};
    action.sa_handler = on_toggle_silence;
    sigemptyset(&action.sa_mask);
    sigaction(SIGUSR1, &action, nullptr);
}

/// `name=value` for each of a Modbus transport's counters, each name prefixed by `prefix`.
void print_modbus_counts(std::ostream& out, std::string_view prefix,
                         const wake::bridge_sim::ModbusCounts& c) {
    const std::pair<std::string_view, std::uint64_t> counts[] = {
        {"requests", c.requests}, {"replies", c.replies},
        {"ignored", c.ignored},   {"bad_frames", c.bad_frames},
        {"silent", c.silent},     {"exceptions", c.exceptions},
        {"slow", c.slow},         {"dropped", c.dropped},
        {"bad_crc", c.bad_crc},   {"clients", c.clients},
        {"refused", c.refused},   {"errors", c.errors},
    };
    for (const auto& [name, value] : counts) out << ' ' << prefix << name << '=' << value;
}

}  // namespace

int main(int argc, char** argv) {
    namespace bs = wake::bridge_sim;
    namespace can = wake::ingest::can;
    CLI::App app{
        "Plays a wake scenario as a bridge simulator: own-ship NMEA 0183 and AIS over UDP, "
        "NMEA 2000 on a SocketCAN bus or into a candump log, and/or a Modbus gateway's "
        "registers over TCP or RTU"};
    app.set_version_flag("--version", wake::version::line("wake-bridge-sim"));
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
    std::string modbus_tcp;
    std::string modbus_rtu;
    int modbus_baud = 19200;
    std::string modbus_parity = "E";
    int modbus_data_bits = 8;
    int modbus_stop_bits = 0;  // 0: as the parity has it
    int modbus_unit = 0;
    std::string modbus_map_name = "default";
    std::string modbus_maps_file;
    std::string modbus_faults_text;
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
    app.add_option("--modbus-tcp", modbus_tcp,
                   "serve the vessels' registers as a Modbus TCP server on HOST:PORT (e.g. "
                   "127.0.0.1:1502; port 0: a free one, printed in the readiness line)");
    CLI::Option* rtu_option = app.add_option(
        "--modbus-rtu", modbus_rtu,
        "serve them as a Modbus RTU slave on a serial DEVICE (or one end of a pty pair)");
    app.add_option("--modbus-baud", modbus_baud, "RTU bit rate (default 19200)")
        ->check(check_baud)
        ->needs(rtu_option);
    app.add_option("--modbus-parity", modbus_parity, "RTU parity: N, E or O (default E)")
        ->check(CLI::IsMember({"N", "E", "O"}))
        ->needs(rtu_option);
    app.add_option("--modbus-data-bits", modbus_data_bits, "RTU data bits: 8 (default) or 7")
        ->check(CLI::IsMember({7, 8}))
        ->needs(rtu_option);
    app.add_option("--modbus-stop-bits", modbus_stop_bits,
                   "RTU stop bits: 1 or 2 (default: 1 with parity, 2 without)")
        ->check(CLI::IsMember({1, 2}))
        ->needs(rtu_option);
    CLI::Option* unit_option = app.add_option(
        "--modbus-unit", modbus_unit,
        "unit id answered: RTU 1..247 (default 1); TCP 0..255 (default every id, else the others "
        "get exception 11)");
    unit_option->check(CLI::Range(0, 255));
    app.add_option("--modbus-map", modbus_map_name,
                   "register map served (default: \"default\", config/modbus/default.toml)");
    app.add_option("--modbus-maps", modbus_maps_file,
                   "TOML file with [modbus.map.NAME] tables (a waked.toml, say) over the "
                   "built-in maps");
    app.add_option("--modbus-faults", modbus_faults_text,
                   "per-request faults: silent=P,exception=P[:CODE],slow=MS[:P],drop=P (TCP),"
                   "crc=P (RTU)");
    app.footer(
        "At least one of --udp, --can, --candump, --modbus-tcp and --modbus-rtu; any together. "
        "--format and --faults apply to --udp only, --modbus-faults to the Modbus outputs; "
        "--ais-class and --static-interval to all outputs. SIGUSR1 makes the Modbus outputs "
        "fall silent (requests read, none answered) and, sent again, answer again.");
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
    bool modbus_hold = false;
    app.add_flag("--modbus-hold", modbus_hold,
                 "after --seconds, go on serving the last step's registers until SIGINT/SIGTERM "
                 "(a scenario frozen at a known time), printing what each block holds");
    app.add_option("--seconds", seconds, "simulated seconds to run; 0: until SIGINT/SIGTERM")
        ->check(CLI::Range(0.0, 31.0 * 86400.0));
    std::string dds_uri;
    app.add_option("--dds", dds_uri,
                   "publish every vessel's ShipState_ each step into a DDS domain, "
                   "dds://DOMAIN[?partition=NAME] (what waked's dds:// source reads)");
    std::string dis_endpoint;
    app.add_option("--dis", dis_endpoint,
                   "send every vessel's Entity State PDU (IEEE 1278.1 DIS) each step to HOST:PORT "
                   "(unicast, broadcast or multicast; what waked's dis:// source reads)");
    unsigned dis_exercise = 1;
    app.add_option("--dis-exercise", dis_exercise, "DIS exercise id (default 1)")
        ->check(CLI::Range(0, 255));
    unsigned dis_version = 7;
    app.add_option("--dis-version", dis_version, "DIS protocol version: 7 (default) or 6")
        ->check(CLI::IsMember({6, 7}));
    unsigned dis_site = 1;
    unsigned dis_application = 1;
    app.add_option("--dis-site", dis_site, "DIS site number of the entities (default 1)")
        ->check(CLI::Range(1, 65534));
    app.add_option("--dis-application", dis_application,
                   "DIS application number of the entities (default 1)")
        ->check(CLI::Range(1, 65534));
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

    const bool modbus = !modbus_tcp.empty() || !modbus_rtu.empty();
    if (endpoint.empty() && can_uri.empty() && candump_file.empty() && !modbus && dds_uri.empty() &&
        dis_endpoint.empty()) {
        std::cerr << "wake-bridge-sim: give at least one output: --udp, --can, --candump, "
                     "--modbus-tcp, --modbus-rtu, --dds or --dis\n";
        return 2;
    }
    if (modbus_hold && (!modbus || seconds <= 0.0)) {
        std::cerr << "wake-bridge-sim: --modbus-hold needs --modbus-tcp or --modbus-rtu and "
                     "--seconds\n";
        return 2;
    }
    if (!modbus && (unit_option->count() > 0 || !modbus_maps_file.empty() ||
                    !modbus_faults_text.empty() || app.count("--modbus-map") > 0)) {
        std::cerr << "wake-bridge-sim: --modbus-unit, --modbus-map, --modbus-maps and "
                     "--modbus-faults need --modbus-tcp or --modbus-rtu\n";
        return 2;
    }
    if (can_source_address == can_ais_source_address) {
        std::cerr << "wake-bridge-sim: --can-source-address and --can-ais-source-address are both "
                  << can_source_address << ": every device on a bus has its own address\n";
        return 2;
    }
    std::string can_interface;
    if (!can_uri.empty()) {
        const auto name = wake::ingest::parse_can_uri(can_uri);
        if (!name) {
            std::cerr << "wake-bridge-sim: --can: " << name.error().message << '\n';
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
    // Modbus over serial line v1.02 §2.2: 0 is the broadcast address, 248..255 are reserved.
    if (!modbus_rtu.empty() && unit_option->count() > 0 && (modbus_unit < 1 || modbus_unit > 247)) {
        std::cerr << "wake-bridge-sim: --modbus-unit: an RTU slave address is 1..247, got "
                  << modbus_unit << '\n';
        return 2;
    }
    const bool log_only =
        endpoint.empty() && can_uri.empty() && !modbus && dds_uri.empty() && dis_endpoint.empty();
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
        const auto rates = bs::parse_faults(faults_text);
        if (!rates) {
            std::cerr << "wake-bridge-sim: --faults: " << rates.error().message << '\n';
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
    bs::ModbusFaultRates modbus_faults;
    if (!modbus_faults_text.empty()) {
        const auto rates = bs::parse_modbus_faults(modbus_faults_text);
        if (!rates) {
            std::cerr << "wake-bridge-sim: --modbus-faults: " << rates.error().message << '\n';
            return 2;
        }
        modbus_faults = *rates;
    }

    auto loaded = wake::config::load_classes_and_scenario(classes_file, scenario_file);
    if (!loaded) {
        std::cerr << loaded.error().message << '\n';
        return 2;
    }
    const std::vector<wake::model::VesselClass>& classes = loaded->classes;
    const wake::model::Scenario& scenario = loaded->scenario;
    std::optional<wake::codec::modbus::Map> modbus_map;
    if (modbus) {
        using Maps = std::vector<wake::codec::modbus::Map>;
        wake::common::SetupResult<Maps> maps = Maps{};
        if (modbus_maps_file.empty()) {
            maps = wake::config::builtin_modbus_maps();
        } else if (auto doc = wake::config::parse_file(modbus_maps_file); !doc) {
            maps = std::move(doc).error();
        } else {
            maps = wake::config::load_modbus_maps(*doc, modbus_maps_file);
        }
        if (!maps) {
            std::cerr << maps.error().message << '\n';
            return 2;
        }
        const wake::codec::modbus::Map* m = wake::config::find_modbus_map(*maps, modbus_map_name);
        if (m == nullptr) {
            std::string names;
            for (const wake::codec::modbus::Map& x : *maps) {
                names += (names.empty() ? "" : ", ") + x.name;
            }
            std::cerr << "wake-bridge-sim: --modbus-map: no map '" << modbus_map_name
                      << "' (there are: " << names << ")\n";
            return 2;
        }
        modbus_map = *m;
    }

    auto sim = bs::BridgeSim::create(scenario, classes, options);
    if (!sim) {
        std::cerr << "wake-bridge-sim: " << scenario_file << ": " << sim.error().message << '\n';
        return 2;
    }

    // Sockets and files open only after the configuration is known to be good.
    std::optional<bs::UdpSender> sender;
    if (!endpoint.empty()) {
        auto opened = bs::UdpSender::open(endpoint);
        if (!opened) {
            std::cerr << "wake-bridge-sim: --udp: " << opened.error().message << '\n';
            return 2;
        }
        sender = std::move(opened).value();
    }
    std::optional<bs::UdpSender> dis_sender;
    if (!dis_endpoint.empty()) {
        auto opened = bs::UdpSender::open(dis_endpoint);
        if (!opened) {
            std::cerr << "wake-bridge-sim: --dis: " << opened.error().message << '\n';
            return 2;
        }
        dis_sender = std::move(opened).value();
    }
    const bs::DisWriter dis_writer{{.version = static_cast<std::uint8_t>(dis_version),
                                    .exercise = static_cast<std::uint8_t>(dis_exercise),
                                    .site = static_cast<std::uint16_t>(dis_site),
                                    .application = static_cast<std::uint16_t>(dis_application)}};
    // Every vessel's PDU at the player's time, one datagram each.
    const auto send_dis = [&](const wake::model::ScenarioPlayer& p, bool last) {
        const std::vector<bs::ShipStateFields> states = sim->ship_states(p);
        for (std::size_t i = 0; i < states.size(); ++i) {
            const std::vector<std::uint8_t> pdu =
                dis_writer.pdu(i, states[i], sim->vessels()[i].ship_type, p.time_s(), last);
            (void)dis_sender->send(
                std::string_view{reinterpret_cast<const char*>(pdu.data()), pdu.size()});
        }
    };
    std::unique_ptr<bs::DdsShipWriter> dds_writer;
    if (!dds_uri.empty()) {
        auto opened = bs::DdsShipWriter::open(dds_uri);
        if (!opened) {
            std::cerr << "wake-bridge-sim: --dds: " << opened.error().message << '\n';
            return 2;
        }
        dds_writer = std::move(opened).value();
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
    std::optional<bs::ModbusImage> modbus_image;
    std::optional<bs::ModbusServer> modbus_server;
    if (modbus) {
        modbus_image.emplace(*modbus_map, *sim);
        bs::ModbusServerOptions mo;
        if (unit_option->count() > 0) mo.unit = static_cast<std::uint8_t>(modbus_unit);
        mo.faults = modbus_faults;
        mo.seed = seed;
        mo.silenced = &modbus_silenced();
        modbus_server.emplace(*modbus_image, mo);
        if (!modbus_tcp.empty()) {
            if (const auto listening = modbus_server->listen_tcp(modbus_tcp); !listening) {
                std::cerr << "wake-bridge-sim: --modbus-tcp: " << listening.error().message << '\n';
                return 2;
            }
        }
        bs::SerialSettings serial;
        serial.baud = modbus_baud;
        serial.parity = modbus_parity.front();
        serial.data_bits = modbus_data_bits;
        serial.stop_bits = modbus_stop_bits != 0 ? modbus_stop_bits : serial.parity == 'N' ? 2 : 1;
        if (!modbus_rtu.empty()) {
            if (const auto opened = modbus_server->open_rtu(modbus_rtu, serial); !opened) {
                std::cerr << "wake-bridge-sim: --modbus-rtu: " << opened.error().message << '\n';
                return 2;
            }
        }
    }
    std::optional<CandumpWriter> candump;
    if (!candump_file.empty()) {
        auto opened = CandumpWriter::open(candump_file, candump_interface);
        if (!opened) {
            std::cerr << "wake-bridge-sim: --candump: " << opened.error().message << '\n';
            return 2;
        }
        candump.emplace(std::move(opened).value());
    }

    wake::model::ScenarioPlayer player{scenario};
    // The registers hold the first step before anyone can have read the readiness line.
    if (modbus_image) modbus_image->update(*sim, player);
    wake::common::install_stop_handlers();
    if (modbus) install_silence_toggle();
    std::cerr << "wake-bridge-sim sending to";
    if (!endpoint.empty()) std::cerr << " udp:" << endpoint;
    if (!can_uri.empty()) std::cerr << ' ' << can_uri;
    if (!candump_file.empty()) std::cerr << " candump:" << candump_file;
    if (dds_writer) std::cerr << ' ' << dds_uri;
    if (dis_sender) {
        std::cerr << " dis:" << dis_endpoint << " dis-exercise=" << dis_exercise
                  << " dis-version=" << dis_version;
    }
    if (modbus_server) {
        if (!modbus_tcp.empty()) std::cerr << ' ' << modbus_server->tcp_endpoint();
        if (!modbus_rtu.empty()) std::cerr << ' ' << modbus_server->rtu_endpoint();
        std::cerr << " modbus-map=" << modbus_image->map().name
                  << " modbus-served=" << modbus_image->served();
    }
    if (sender) std::cerr << " format=" << bs::format_name(options.format);
    std::cerr << " vessels=" << scenario.vessels.size()
              << " own=" << sim->vessels()[sim->own_index()].id << " ais-class=" << ais_class_text
              << " rate=" << rate_hz << " speedup=" << speedup << std::endl;

    const bs::RunOptions run{rate_hz, speedup, seconds};
    bs::RunSinks sinks;
    // --modbus-hold: the last step served, block by block.
    std::vector<std::pair<std::size_t, bs::ModbusVesselValues>> held;
    double held_time_s = 0.0;
    if (sender) sinks.datagrams = [&](std::string_view d) { return sender->send(d); };
    if (can_socket.is_open() || candump) {
        sinks.frames = [&](double unix_time_s, const wake::codec::n2k::CanFrame& f) {
            bool ok = true;
            if (can_socket.is_open()) ok = !can_socket.send(f);
            if (candump) ok = candump->write(unix_time_s, f) && ok;
            return ok;
        };
    }
    if (modbus_server) {
        sinks.state = [&](const wake::model::ScenarioPlayer& p) {
            modbus_image->update(*sim, p);
            if (modbus_hold) {
                held_time_s = p.time_s();
                held.clear();
                for (std::size_t b = 0; b < modbus_image->map().vessels.size(); ++b) {
                    if (const auto i = modbus_image->vessel_of(b)) {
                        held.emplace_back(b, bs::modbus_vessel_values(*sim, p, *i));
                    }
                }
            }
        };
        sinks.wait = [&](std::chrono::steady_clock::time_point due) {
            modbus_server->serve_until(due, wake::common::stop_requested());
        };
    }
    if (dds_writer) {
        sinks.state = [&, then = std::move(sinks.state)](const wake::model::ScenarioPlayer& p) {
            for (const bs::ShipStateFields& f : sim->ship_states(p)) (void)dds_writer->write(f);
            if (then) then(p);
        };
    }
    if (dis_sender) {
        sinks.state = [&, then = std::move(sinks.state)](const wake::model::ScenarioPlayer& p) {
            send_dis(p, false);
            if (then) then(p);
        };
    }
    const bs::RunStats stats =
        bs::run_bridge_sim(player, *sim, run, sinks, wake::common::stop_requested());
    // A simulation leaving the exercise says so: each entity's last PDU marks it deactivated.
    if (dis_sender) send_dis(player, true);
    if (modbus_server && modbus_hold && !wake::common::stop_requested().load()) {
        // What each block holds, then the line that says so, so that a reader knows the truth
        // before it polls.
        namespace mb = wake::codec::modbus;
        for (const auto& [b, v] : held) {
            const std::string& key = modbus_image->map().vessels[b].key;
            std::fprintf(
                stderr,
                "wake-bridge-sim holds key=%s lat=%.9f lon=%.9f heading=%.6f sog=%.6f "
                "rot=%.6f\n",
                key.empty() ? "(own)" : key.c_str(), v[mb::Quantity::latitude].value_or(NAN),
                v[mb::Quantity::longitude].value_or(NAN),
                v[mb::Quantity::heading_true].value_or(NAN), v[mb::Quantity::sog].value_or(NAN),
                v[mb::Quantity::rate_of_turn].value_or(NAN));
        }
        std::fprintf(stderr, "wake-bridge-sim holding simulated_s=%.3f until stopped\n",
                     held_time_s);
        while (!wake::common::stop_requested().load()) {
            modbus_server->serve_until(std::chrono::steady_clock::now() + std::chrono::seconds(1),
                                       wake::common::stop_requested());
        }
    }
    const bool candump_ok = !candump || candump->close();

    const bs::FaultCounts& f = sim->fault_counts();
    std::cerr << "wake-bridge-sim: simulated_s=" << player.time_s() << " steps=" << stats.steps
              << " datagrams=" << stats.datagrams << " bytes=" << stats.bytes
              << " sentences=" << f.offered << " sent=" << f.sent << " dropped=" << f.dropped
              << " corrupted=" << f.corrupted << " duplicated=" << f.duplicated
              << " reordered=" << f.reordered << " send_errors=" << stats.send_failures
              << " can_frames=" << stats.can_frames
              << " can_send_errors=" << stats.can_send_failures;
    if (dis_sender) std::cerr << " dis_send_errors=" << dis_sender->errors();
    if (modbus_server && !modbus_tcp.empty()) {
        print_modbus_counts(std::cerr, "modbus_tcp_", modbus_server->tcp_counts());
    }
    if (modbus_server && !modbus_rtu.empty()) {
        print_modbus_counts(std::cerr, "modbus_rtu_", modbus_server->rtu_counts());
    }
    std::cerr << '\n';
    if (!candump_ok) {
        std::cerr << "wake-bridge-sim: --candump: " << candump_file << ": write failed\n";
        return 1;
    }
    return 0;
}
