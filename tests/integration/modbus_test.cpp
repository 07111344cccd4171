// waked's Modbus feed end to end: the real daemon polling a Modbus server it did not write
// (pymodbus, tests/integration/modbus/pymodbus_gateway.py) over loopback TCP, through that
// server's death, restart and silence; polling wake-bridge-sim's gateway over TCP and over RTU
// through a socat pty pair, tracking its scenario, and counting the faults it injects; polling a
// hostile slave (tests/integration/modbus/hostile_slave.py) whose every answer is wrong in one
// way, over TCP and RTU, believing none; and the configuration's register maps refused with
// file:line: key: problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <string>

#include "fleet_watch.hpp"
#include "process.hpp"
#include "pty_pair.hpp"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using wake::testing::FleetWatch;
using wake::testing::http_get;
using wake::testing::metres_between;
using wake::testing::metric;
using wake::testing::Process;

const std::string waked_bin = WAKED_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;
const std::string python = "/usr/bin/python3";  // Debian's, where python3-pymodbus is
const std::string gateway_script = source_dir + "/tests/integration/modbus/pymodbus_gateway.py";
const std::string hostile_script = source_dir + "/tests/integration/modbus/hostile_slave.py";
const std::string bridge_sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string socat_bin = WAKE_SOCAT;

// The vessel pymodbus_gateway.py holds (keep in step with it).
constexpr double gateway_lat = 51.9512345;
constexpr double gateway_lon = 4.0498765;
constexpr double gateway_heading = 123.4;
constexpr double gateway_sog = 12.3;

// The map "bridge" of pymodbus_gateway.py, as a gateway's manual would give it: input
// registers numbered from 1, words swapped by default, angles in radians, speeds in m/s.
const std::string bridge_map = R"(
[modbus.map.bridge]
table = "input"
word_order = "CDAB"
address_base = 1
[[modbus.map.bridge.vessel]]
key = "pymodbus-ship"
valid = { table = "coils", address = 1 }
latitude = { address = 1, type = "f64", word_order = "DCBA" }
longitude = { address = 5, type = "f64", word_order = "DCBA" }
heading_true = { address = 11, type = "f32", unit = "rad" }
sog = { address = 13, type = "f32", word_order = "BADC", unit = "m/s" }
rate_of_turn = { address = 15, type = "i16", word_order = "ABCD", scale = 0.0001, unit = "rad/s" }
cog = { address = 16, type = "u32", scale = 0.0001 }
length = { address = 18, scale = 0.1, unit = "m" }
beam = { address = 19, scale = 0.1 }
mmsi = { address = 20, type = "u32" }
name = { address = 22, registers = 6, word_order = "BADC" }
heading_magnetic = { address = 28, scale = 0.01, not_available = 0xFFFF }
stw = { address = 29, scale = 0.01, valid = { table = "holding", address = 1 } }
)";

/// pymodbus_gateway.py running, and the port it listens on (0 if it did not start).
struct Gateway {
    std::unique_ptr<Process> proc;
    std::uint16_t port = 0;
};

Gateway start_gateway(const fs::path& dir, std::uint16_t port = 0, int silent_after = -1) {
    Gateway g;
    g.proc = std::make_unique<Process>(
        std::vector<std::string>{python, gateway_script, "--port", std::to_string(port),
                                 "--silent-after", std::to_string(silent_after)},
        (dir / "gateway.log").string());
    const auto line = g.proc->read_line(30s);
    std::smatch m;
    static const std::regex ready{R"(^pymodbus-gateway ready port=(\d+)$)"};
    if (line && std::regex_match(*line, m, ready)) {
        g.port = static_cast<std::uint16_t>(std::stoi(m[1]));
    }
    return g;
}

fs::path make_dir(const std::string& tag) {
    const fs::path d =
        fs::temp_directory_path() / ("wake-modbus-" + tag + "-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

std::string gateway_uri(std::uint16_t port, const std::string& query = "map=bridge") {
    return "modbus-tcp://127.0.0.1:" + std::to_string(port) + "?" + query;
}

/// The metric `name` of source `uri` (NaN if absent).
double source_metric(std::uint16_t metrics_port, const std::string& name, const std::string& uri,
                     const std::string& more = {}) {
    return metric(http_get(metrics_port, "/metrics"), name + "{source=\"" + uri + "\"" + more);
}

/// Reads /metrics until `pred(body)` or the deadline.
template <class Pred>
bool metrics_until(std::uint16_t metrics_port, Pred pred, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (pred(http_get(metrics_port, "/metrics"))) return true;
    }
    return false;
}

const std::string origin = "origin = { lat = 51.95, lon = 4.05 }\nlog_interval_s = 0.5\n";

TEST(ModbusInterop, TracksAPymodbusGatewayInANonDefaultMap) {
    const fs::path dir = make_dir("interop");
    Gateway g = start_gateway(dir);
    ASSERT_NE(g.port, 0) << "pymodbus_gateway.py did not start; see " << dir / "gateway.log";
    const std::string uri = gateway_uri(g.port, "map=bridge&interval_ms=20");
    auto w = wake::testing::start_waked_with_config(waked_bin, origin + bridge_map, uri);
    ASSERT_NE(w.stream_port, 0) << "no readiness line";
    FleetWatch watch{w.stream_port};
    const auto fleet = watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "pymodbus-ship");
            return v != nullptr && v->name() == "PYMODBUS" && v->has_lat_deg() && v->length_m() > 0;
        },
        20s);
    ASSERT_TRUE(fleet) << "the gateway's vessel never came whole";
    const auto* v = wake::testing::find(*fleet, "pymodbus-ship");
    // The stream tells the fix moved by dead reckoning since the last poll (20 ms at 12.3 kn is
    // 13 cm); a wrong word order, unit or offset would be off by kilometres or degrees.
    EXPECT_LT(metres_between(v->lat_deg(), v->lon_deg(), gateway_lat, gateway_lon), 1.0);
    EXPECT_NEAR(v->heading_deg(), gateway_heading, 0.1);
    EXPECT_NEAR(v->speed_kn(), gateway_sog, 0.01);
    EXPECT_EQ(v->mmsi(), 244123456U);
    EXPECT_DOUBLE_EQ(v->length_m(), 85.0);
    EXPECT_NEAR(v->beam_m(), 14.2, 1e-9);
    EXPECT_FALSE(v->stale());
    const std::string body = http_get(w.metrics_port, "/metrics");
    const std::string label = "{source=\"" + uri + "\"}";
    EXPECT_GT(metric(body, "wake_modbus_responses_total" + label), 0.0);
    EXPECT_EQ(metric(body, "wake_modbus_timeouts_total" + label), 0.0);
    EXPECT_EQ(
        wake::testing::metric_sum(body, "wake_modbus_bad_responses_total{source=\"" + uri + "\""),
        0.0);
    // Four requests a poll, none retried: input registers 0..7 and 10..28 (never across the gap
    // at 8 and 9), coil 0 and holding register 0 (stw's flag). A poll is counted as it begins,
    // so one may be under way.
    const double polls = metric(body, "wake_modbus_polls_total" + label);
    const double requests = metric(body, "wake_modbus_requests_total" + label);
    EXPECT_GT(polls, 0.0);
    EXPECT_LE(requests, 4.0 * polls);
    EXPECT_GE(requests, 4.0 * (polls - 1.0));
    EXPECT_EQ(metric(body, "wake_source_up" + label), 1.0);
    fs::remove_all(dir);
}

TEST(ModbusFaults, AGatewayKilledAndRestartedIsPolledAgain) {
    const fs::path dir = make_dir("restart");
    Gateway g = start_gateway(dir);
    ASSERT_NE(g.port, 0);
    const std::uint16_t port = g.port;
    const std::string uri = gateway_uri(port, "map=bridge&interval_ms=50");
    // Top-level keys before the tables.
    const std::string config = origin + "sources = [\"" + uri + "\"]\n" + bridge_map +
                               "[source.\"" + uri +
                               "\"]\nresponse_timeout_ms = 200\nretries = 1\n"
                               "reconnect_first_ms = 100\nreconnect_max_ms = 400\n";
    auto w = wake::testing::start_waked_with_config(waked_bin, config, uri);
    ASSERT_NE(w.stream_port, 0);
    FleetWatch watch{w.stream_port};
    const auto live_vessel = [](const wake::v1::FleetState& f) {
        const auto* v = wake::testing::find(f, "pymodbus-ship");
        return v != nullptr && !v->stale();
    };
    ASSERT_TRUE(watch.until(live_vessel, 20s));

    g.proc->signal(SIGKILL);
    ASSERT_TRUE(g.proc->wait_exit(5s));
    // The slave is gone: the source says so and its vessel is stale at once (not after the
    // class's stale_after_s, 10 s, of dead reckoning).
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "pymodbus-ship");
            return v != nullptr && v->stale();
        },
        5s));
    EXPECT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) {
            return metric(body,
                          "wake_source_state{source=\"" + uri + "\",state=\"reconnecting\"") == 1.0;
        },
        5s));
    const std::string state = http_get(w.metrics_port, "/metrics");
    EXPECT_NE(state.find("state=\"reconnecting\",reason=\"modbus-tcp://127.0.0.1:" +
                         std::to_string(port)),
              std::string::npos);

    // Back on the same port: polled again, live, a reconnect counted, the vessel fresh.
    Gateway again = start_gateway(dir, port);
    ASSERT_EQ(again.port, port) << "the gateway could not listen on its port again";
    const auto restarted = std::chrono::steady_clock::now();
    ASSERT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) {
            return metric(body, "wake_source_reconnects_total{source=\"" + uri + "\"") >= 1.0 &&
                   metric(body, "wake_source_up{source=\"" + uri + "\"") == 1.0;
        },
        20s));
    // For the log (not asserted: the machine may be slow): the backoff's bound is 400 ms.
    std::cout << "reconnected "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - restarted).count()
              << " s after the gateway was back\n";
    EXPECT_TRUE(watch.until(live_vessel, 10s));
    EXPECT_GT(source_metric(w.metrics_port, "wake_modbus_link_errors_total", uri) +
                  source_metric(w.metrics_port, "wake_modbus_timeouts_total", uri),
              0.0);
    fs::remove_all(dir);
}

TEST(ModbusFaults, AHungSlaveIsCountedGoesStaleAndDelaysNoOtherSource) {
    const fs::path dir = make_dir("hung");
    // Answers 30 requests (10 polls), then reads requests and says nothing.
    Gateway g = start_gateway(dir, 0, 30);
    ASSERT_NE(g.port, 0);
    const std::string uri = gateway_uri(g.port, "map=bridge&interval_ms=20");
    const std::string config = origin + "sources = [\"" + uri + "\", \"udp://127.0.0.1:0\"]\n" +
                               bridge_map + "[source.\"" + uri +
                               "\"]\nresponse_timeout_ms = 300\nretries = 2\n";
    auto w = wake::testing::start_waked_with_sources(waked_bin, config, {uri, "udp://127.0.0.1:0"});
    ASSERT_NE(w.stream_port, 0);
    ASSERT_NE(w.source_port, 0);
    FleetWatch watch{w.stream_port};
    ASSERT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "pymodbus-ship");
            return v != nullptr && !v->stale();
        },
        20s));
    // Timeouts after the retries: reconnecting, and the vessel stale.
    ASSERT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) {
            return metric(body, "wake_modbus_timeouts_total{source=\"" + uri + "\"") >= 3.0 &&
                   metric(body, "wake_source_up{source=\"" + uri + "\"") == 0.0;
        },
        20s));
    EXPECT_NE(http_get(w.metrics_port, "/metrics").find("no answer to 3 requests"),
              std::string::npos);
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "pymodbus-ship");
            return v != nullptr && v->stale();
        },
        5s));
    // Meanwhile the UDP source and the tick go on as ever: a heading sent now is in the fleet
    // within a few ticks of the one waked had run when it was sent (two on an idle machine; six
    // leave room for a loaded one), where a tick held by the hung slave's 300 ms waits would
    // be 18 or more behind. The tick it had run is waked's own count, read from its metrics
    // (served between ticks), not the last frame this client has read, which lags under load.
    wake::testing::UdpSender udp{w.source_port};
    for (const double heading : {45.0, 200.0, 310.0}) {
        const double ticks_run =
            metric(http_get(w.metrics_port, "/metrics"), "wake_tick_duration_seconds_count");
        ASSERT_GT(ticks_run, 0.0);
        ASSERT_TRUE(udp.send(wake::testing::own_ship_datagram(heading, 8.0)));
        const auto f = watch.until(
            [&](const wake::v1::FleetState& s) {
                const auto* v = wake::testing::find(s, "own");
                return v != nullptr && std::abs(v->heading_deg() - heading) < 0.01;
            },
            5s);
        ASSERT_TRUE(f) << "heading " << heading << " never showed";
        // Not before it was sent either: the two counts are of the same ticks.
        EXPECT_GT(static_cast<double>(f->tick()), ticks_run) << "heading " << heading;
        EXPECT_LE(static_cast<double>(f->tick()), ticks_run + 6.0) << "heading " << heading;
    }
    fs::remove_all(dir);
}

TEST(ModbusConfig, AMapProblemStopsStartUpWithFileLineKey) {
    const fs::path dir = make_dir("config");
    struct Case {
        std::string text;
        std::string error;
    };
    const Case cases[] = {
        {"[modbus.map.m]\n[[modbus.map.m.vessel]]\nsog = { address = 1 }\ncog = { address = 1 }\n",
         ":4: modbus.map.m.vessel[0].cog: holding registers 1..1 overlap sog\n"},
        {"[modbus.map.m]\n[[modbus.map.m.vessel]]\nsog = { address = 70000 }\n",
         ":3: modbus.map.m.vessel[0].sog.address: address 70000 (register 70000 as sent) with 1 "
         "register(s) runs past the last, 65535\n"},
        {"[modbus.map.m]\n[[modbus.map.m.vessel]]\nsog = { address = 1, type = \"float\" }\n",
         ":3: modbus.map.m.vessel[0].sog.type: \"float\" is not one of u16, i16, u32, i32, f32, "
         "f64\n"},
        // A map nobody uses is checked all the same; a URI naming one nobody wrote is refused.
        {"sources = [\"modbus-tcp://127.0.0.1:1502?map=gw\"]\n",
         ":1: sources: \"modbus-tcp://127.0.0.1:1502?map=gw\": no register map \"gw\" (maps: "
         "default; write it as [modbus.map.gw])\n"},
        {"sources = [\"modbus-tcp://127.0.0.1:1502\"]\n[source.\"modbus-tcp://127.0.0.1:1502\"]\n"
         "retries = 11\n",
         ":3: source.\"modbus-tcp://127.0.0.1:1502\".retries: value 11 outside [0, 10]\n"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const wake::testing::ConfigRun r =
            wake::testing::run_waked_on_config(waked_bin, dir, c.text);
        ASSERT_TRUE(r.status.has_value());
        EXPECT_EQ(WEXITSTATUS(*r.status), 2);
        EXPECT_EQ(r.stderr_text, (dir / "bad.toml").string() + c.error);
    }
    fs::remove_all(dir);
}

// wake-bridge-sim as the gateway: the harbour scenario played for two seconds, then frozen
// (--modbus-hold) with what each block holds printed, so the truth is known while waked polls.
struct Held {
    std::string key;  ///< as waked keys it: "own" for the block without a key
    double lat = 0, lon = 0, heading = 0, sog = 0;
};

struct SimGateway {
    std::unique_ptr<Process> proc;
    std::uint16_t port = 0;  ///< TCP
    std::vector<Held> held;  ///< once holding
    std::string ready;
};

/// Starts the simulator with `args` (the output and faults) and, with `hold`, reads what it
/// holds once frozen.
SimGateway start_sim(const std::vector<std::string>& args, bool hold = true) {
    SimGateway g;
    std::vector<std::string> argv{bridge_sim_bin, "--scenario",
                                  source_dir + "/config/scenarios/harbour.toml"};
    if (hold) {
        for (const char* a : {"--seconds", "2", "--modbus-hold"}) argv.emplace_back(a);
    }
    argv.insert(argv.end(), args.begin(), args.end());
    g.proc = std::make_unique<Process>(argv, std::string{}, wake::testing::Read::stderr_lines);
    const auto line = g.proc->read_line(30s);
    if (!line) return g;
    g.ready = *line;
    static const std::regex tcp{R"( modbus-tcp://127\.0\.0\.1:(\d+) )"};
    std::smatch m;
    if (std::regex_search(g.ready, m, tcp)) g.port = static_cast<std::uint16_t>(std::stoi(m[1]));
    if (!hold) return g;
    static const std::regex holds{
        R"(^wake-bridge-sim holds key=(\S+) lat=(\S+) lon=(\S+) heading=(\S+) sog=(\S+) )"};
    while (const auto l = g.proc->read_line(30s)) {
        if (l->rfind("wake-bridge-sim holding ", 0) == 0) break;
        if (std::regex_search(*l, m, holds)) {
            g.held.push_back({m[1] == "(own)" ? std::string{"own"} : std::string{m[1]},
                              std::stod(m[2]), std::stod(m[3]), std::stod(m[4]), std::stod(m[5])});
        }
    }
    return g;
}

/// Every vessel the simulator holds, as waked streams it: within 1 m of its fix moved on by
/// the speed and heading held for the vessel's age (waked's dead reckoning since its last
/// poll), and within 0.1° of its heading.
void expect_tracked(FleetWatch& watch, const std::vector<Held>& held) {
    ASSERT_FALSE(held.empty());
    const auto all_there = [&](const wake::v1::FleetState& f) {
        for (const Held& h : held) {
            const auto* v = wake::testing::find(f, h.key);
            if (v == nullptr || !v->has_lat_deg() || v->stale()) return false;
        }
        return true;
    };
    const auto fleet = watch.until(all_there, 20s);
    ASSERT_TRUE(fleet) << "not every vessel of the gateway was tracked";
    for (const Held& h : held) {
        SCOPED_TRACE(h.key);
        const auto* v = wake::testing::find(*fleet, h.key);
        const double run_m = h.sog * 1852.0 / 3600.0 * v->age_s();
        const double north_m = run_m * std::cos(h.heading * M_PI / 180.0);
        const double east_m = run_m * std::sin(h.heading * M_PI / 180.0);
        const double lat = h.lat + north_m / 111'320.0;
        const double lon = h.lon + east_m / (111'320.0 * std::cos(h.lat * M_PI / 180.0));
        EXPECT_LT(metres_between(v->lat_deg(), v->lon_deg(), lat, lon), 1.0)
            << "age " << v->age_s() << " s";
        EXPECT_NEAR(v->heading_deg(), h.heading, 0.1);
        EXPECT_NEAR(v->speed_kn(), h.sog, 0.01);
    }
}

/// waked polling `uri` tracks what the gateway holds, answered every time and without a count
/// of `fault`.
void tracks_without_fault(const std::string& uri, const std::vector<Held>& held,
                          const std::string& fault) {
    auto w = wake::testing::start_waked_with_config(waked_bin, origin, uri);
    ASSERT_NE(w.stream_port, 0);
    FleetWatch watch{w.stream_port};
    expect_tracked(watch, held);
    const std::string label = "{source=\"" + uri + "\"}";
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, fault + label), 0.0);
    EXPECT_GT(metric(body, "wake_modbus_responses_total" + label), 0.0);
}

TEST(ModbusBridgeSim, WakedTracksTheScenarioOverTcp) {
    SimGateway g = start_sim({"--modbus-tcp", "127.0.0.1:0"});
    ASSERT_NE(g.port, 0) << g.ready;
    ASSERT_EQ(g.held.size(), 3U);  // the harbour's three vessels, in the default map's blocks
    const std::string uri = "modbus-tcp://127.0.0.1:" + std::to_string(g.port) + "?interval_ms=20";
    tracks_without_fault(uri, g.held, "wake_modbus_timeouts_total");
}

TEST(ModbusBridgeSim, WakedTracksTheScenarioOverRtuThroughAPtyPair) {
    wake::testing::PtyPair pty{socat_bin};
    ASSERT_FALSE(pty.b.empty()) << "socat gave no pty names";
    SimGateway g = start_sim({"--modbus-rtu", pty.a, "--modbus-baud", "115200", "--modbus-parity",
                              "N", "--modbus-unit", "7"});
    ASSERT_EQ(g.held.size(), 3U) << g.ready;
    const std::string uri = "modbus-rtu:" + pty.b + "?baud=115200&parity=N&unit=7&interval_ms=20";
    tracks_without_fault(uri, g.held, "wake_modbus_crc_errors_total");
}

TEST(ModbusBridgeSim, ExceptionsAreCountedByCodeAndTheSlaveIsNotLost) {
    // Every answer an exception 2 (illegal data address): the slave is there and says no.
    SimGateway g =
        start_sim({"--modbus-tcp", "127.0.0.1:0", "--modbus-faults", "exception=1:2"}, false);
    ASSERT_NE(g.port, 0) << g.ready;
    const std::string uri = "modbus-tcp://127.0.0.1:" + std::to_string(g.port) + "?interval_ms=20";
    auto w = wake::testing::start_waked_with_config(waked_bin, origin, uri);
    ASSERT_NE(w.stream_port, 0);
    const std::string label = "{source=\"" + uri + "\"";
    ASSERT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) {
            return metric(body, "wake_modbus_exceptions_total" + label + ",code=\"2\"") >= 10.0;
        },
        20s));
    const std::string body = http_get(w.metrics_port, "/metrics");
    // Not retried: one request per exception; never a timeout; still live; nothing tracked.
    EXPECT_EQ(metric(body, "wake_modbus_requests_total" + label + "}"),
              metric(body, "wake_modbus_exceptions_total" + label + ",code=\"2\""));
    EXPECT_EQ(metric(body, "wake_modbus_timeouts_total" + label + "}"), 0.0);
    EXPECT_EQ(metric(body, "wake_source_up" + label + "}"), 1.0);
    EXPECT_EQ(metric(body, "wake_source_reconnects_total" + label + "}"), 0.0);
    EXPECT_EQ(metric(body, "wake_vessels"), 0.0);
}

TEST(ModbusBridgeSim, CrcErrorsAreCountedAndRetriedOverRtu) {
    wake::testing::PtyPair pty{socat_bin};
    ASSERT_FALSE(pty.b.empty()) << "socat gave no pty names";
    // A third of the answers with a bad CRC: each is counted and asked again.
    SimGateway g = start_sim({"--modbus-rtu", pty.a, "--modbus-faults", "crc=0.3"});
    ASSERT_EQ(g.held.size(), 3U) << g.ready;
    const std::string uri = "modbus-rtu:" + pty.b + "?interval_ms=20";
    auto w = wake::testing::start_waked_with_config(
        waked_bin, origin + "sources = [\"" + uri + "\"]\n[source.\"" + uri + "\"]\nretries = 4\n",
        uri);
    ASSERT_NE(w.stream_port, 0);
    FleetWatch watch{w.stream_port};
    expect_tracked(watch, g.held);
    const std::string label = "{source=\"" + uri + "\"}";
    ASSERT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) {
            return metric(body, "wake_modbus_crc_errors_total" + label) >= 5.0;
        },
        20s));
    const std::string body = http_get(w.metrics_port, "/metrics");
    // Every request is answered, well or badly: requests = responses + CRC errors (one may be
    // under way).
    const double requests = metric(body, "wake_modbus_requests_total" + label);
    const double answered = metric(body, "wake_modbus_responses_total" + label) +
                            metric(body, "wake_modbus_crc_errors_total" + label);
    EXPECT_LE(requests - answered, 1.0);
    EXPECT_GE(requests - answered, 0.0);
    EXPECT_EQ(metric(body, "wake_modbus_timeouts_total" + label), 0.0);
}

TEST(ModbusBridgeSim, SlowAnswersTimeOutAndAreCounted) {
    // Each answer 400 ms late, where waked waits 100 ms: every request times out.
    SimGateway g = start_sim({"--modbus-tcp", "127.0.0.1:0", "--modbus-faults", "slow=400"}, false);
    ASSERT_NE(g.port, 0) << g.ready;
    const std::string uri = "modbus-tcp://127.0.0.1:" + std::to_string(g.port) + "?interval_ms=20";
    auto w = wake::testing::start_waked_with_config(
        waked_bin,
        origin + "sources = [\"" + uri + "\"]\n[source.\"" + uri +
            "\"]\nresponse_timeout_ms = 100\nretries = 1\n",
        uri);
    ASSERT_NE(w.stream_port, 0);
    const std::string label = "{source=\"" + uri + "\"";
    ASSERT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) {
            return metric(body, "wake_modbus_timeouts_total" + label + "}") >= 4.0;
        },
        20s));
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_source_up" + label + "}"), 0.0);
    EXPECT_NE(body.find("no answer to 2 requests"), std::string::npos);
    EXPECT_EQ(metric(body, "wake_modbus_responses_total" + label + "}"), 0.0);
}

// hostile_slave.py: a slave whose every answer is wrong in one way (its --mode), holding the
// vessel the map "hostile" reads (keep in step with it). Its answers carry that vessel's
// registers whatever else is wrong with them, so a master that believed one would track it;
// mode "good" is the control that the map and the registers do track.
constexpr double hostile_lat = 51.9612345;
constexpr double hostile_lon = 4.0612345;
const std::string hostile_map = R"(
[modbus.map.hostile]
table = "holding"
[[modbus.map.hostile.vessel]]
key = "hostile-ship"
latitude = { address = 0, type = "i32", unit = "1e-7 deg" }
longitude = { address = 2, type = "i32", unit = "1e-7 deg" }
heading_true = { address = 4, scale = 0.1 }
sog = { address = 5, scale = 0.1 }
)";

struct Hostile {
    std::unique_ptr<Process> proc;
    bool ready = false;
    std::uint16_t port = 0;  ///< TCP
};

/// hostile_slave.py in `mode`, over TCP on an ephemeral port or, with `rtu`, on that pty.
Hostile start_hostile(const fs::path& dir, const std::string& mode, const std::string& rtu = {}) {
    std::vector<std::string> argv{python, hostile_script, "--mode", mode};
    if (!rtu.empty()) {
        argv.emplace_back("--rtu");
        argv.push_back(rtu);
    }
    Hostile h;
    h.proc = std::make_unique<Process>(argv, (dir / "hostile.log").string());
    const auto line = h.proc->read_line(30s);
    static const std::regex ready{R"(^hostile-slave ready (?:port=(\d+)|rtu=\S+)$)"};
    std::smatch m;
    if (line && std::regex_match(*line, m, ready)) {
        h.ready = true;
        if (m[1].matched) h.port = static_cast<std::uint16_t>(std::stoi(m[1]));
    }
    return h;
}

/// waked polling `uri` (the map "hostile") with one retry and a short backoff, so that a slave
/// given up on is polled again soon.
wake::testing::WakedProcess start_waked_on_hostile(const std::string& uri,
                                                   int response_timeout_ms = 200) {
    const std::string config = origin + "sources = [\"" + uri + "\"]\n" + hostile_map +
                               "[source.\"" + uri +
                               "\"]\nresponse_timeout_ms = " + std::to_string(response_timeout_ms) +
                               "\nretries = 1\nreconnect_first_ms = 50\nreconnect_max_ms = 100\n";
    return wake::testing::start_waked_with_config(waked_bin, config, uri);
}

std::string hostile_tcp_uri(std::uint16_t port) {
    return gateway_uri(port, "map=hostile&interval_ms=20");
}

std::string hostile_rtu_uri(const std::string& pty) {
    return "modbus-rtu:" + pty + "?baud=115200&parity=N&map=hostile&interval_ms=20";
}

TEST(ModbusHostileSlave, ItsRightAnswersAreTracked) {
    const fs::path dir = make_dir("hostile-good");
    Hostile h = start_hostile(dir, "good");
    ASSERT_NE(h.port, 0) << "hostile_slave.py did not start; see " << dir / "hostile.log";
    const std::string uri = hostile_tcp_uri(h.port);
    auto w = start_waked_on_hostile(uri);
    ASSERT_NE(w.stream_port, 0);
    FleetWatch watch{w.stream_port};
    const auto fleet = watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "hostile-ship");
            return v != nullptr && v->has_lat_deg() && !v->stale();
        },
        20s);
    ASSERT_TRUE(fleet) << "the control: the map \"hostile\" should track the slave's vessel";
    const auto* v = wake::testing::find(*fleet, "hostile-ship");
    EXPECT_LT(metres_between(v->lat_deg(), v->lon_deg(), hostile_lat, hostile_lon), 1.0);
    EXPECT_NEAR(v->heading_deg(), 77.7, 0.01);
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(
        wake::testing::metric_sum(body, "wake_modbus_bad_responses_total{source=\"" + uri + "\""),
        0.0);
    fs::remove_all(dir);
}

struct BadAnswerCase {
    const char* legend;
    const char* mode;    ///< hostile_slave.py's
    const char* reason;  ///< the label of wake_modbus_bad_responses_total that counts it
    const char* says;    ///< in the source's state reason once it has given up
};

/// waked polling `uri`, whose every answer is wrong by `c`: counted under its reason and no
/// other, never applied (nothing tracked, nothing answered with data, never live), and polled
/// again and again.
void expect_every_answer_refused(const std::string& uri, const BadAnswerCase& c) {
    auto w = start_waked_on_hostile(uri);
    ASSERT_NE(w.stream_port, 0);
    const std::string src = "{source=\"" + uri + "\"";
    const std::string bad =
        "wake_modbus_bad_responses_total" + src + ",reason=\"" + c.reason + "\"}";
    // More wrong answers than one poll gets (two requests: retries = 1), or, where the answer
    // leaves the stream unframed and the connection is closed, than one connection gets: waked
    // went on polling after giving up on each.
    ASSERT_TRUE(metrics_until(
        w.metrics_port, [&](const std::string& body) { return metric(body, bad) >= 4.0; }, 20s))
        << "see " << w.dir / "stderr.log";
    EXPECT_TRUE(metrics_until(
        w.metrics_port,
        [&](const std::string& body) { return body.find(c.says) != std::string::npos; }, 10s))
        << "no state reason with \"" << c.says << "\"";
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_GE(metric(body, "wake_modbus_polls_total" + src + "}"), 2.0);
    // Each request ended as one such answer (one may be under way), and no other reason moved.
    EXPECT_LE(metric(body, "wake_modbus_requests_total" + src + "}") - metric(body, bad), 1.0);
    EXPECT_EQ(wake::testing::metric_sum(body, "wake_modbus_bad_responses_total" + src),
              metric(body, bad));
    EXPECT_EQ(metric(body, "wake_modbus_responses_total" + src + "}"), 0.0);
    EXPECT_EQ(metric(body, "wake_modbus_timeouts_total" + src + "}"), 0.0);
    EXPECT_EQ(metric(body, "wake_datagrams_total" + src + "}"), 0.0);
    EXPECT_EQ(metric(body, "wake_source_up" + src + "}"), 0.0);
    EXPECT_EQ(metric(body, "wake_vessels"), 0.0) << "a vessel tracked from a wrong answer";
}

TEST(ModbusHostileSlave, WrongAnswersOverTcpAreCountedByReasonAndNeverApplied) {
    const BadAnswerCase cases[] = {
        {"unit id 7 to a poll of unit 1", "unit", "unit_id", "answer from unit 7, not 1"},
        {"the transaction id one above the request's", "transaction", "transaction_id",
         "answer to another transaction than the request's"},
        {"function 4 to a read of holding registers (3)", "function", "function",
         "answer of function 4 to function 3"},
        {"MBAP protocol id 1", "protocol", "protocol_id",
         "answer of a protocol id other than 0 (Modbus)"},
        {"MBAP length 0", "length0", "length", "answer of an MBAP length outside 2..254"},
        {"MBAP length 65535", "length65535", "length", "answer of an MBAP length outside 2..254"},
        {"a register short, MBAP length and byte count agreeing with it", "short", "length",
         "not the 12 data bytes asked for"},
    };
    const fs::path dir = make_dir("hostile-tcp");
    for (const BadAnswerCase& c : cases) {
        SCOPED_TRACE(c.legend);
        Hostile h = start_hostile(dir, c.mode);
        ASSERT_NE(h.port, 0) << "hostile_slave.py did not start; see " << dir / "hostile.log";
        expect_every_answer_refused(hostile_tcp_uri(h.port), c);
    }
    fs::remove_all(dir);
}

TEST(ModbusHostileSlave, WrongAnswersOverRtuAreCountedByReasonAndNeverApplied) {
    const BadAnswerCase cases[] = {
        {"slave address 7 to a poll of slave 1, its CRC right", "unit", "unit_id",
         "answer from unit 7, not 1"},
        {"function 4 to a read of holding registers (3)", "function", "function",
         "answer of function 4 to function 3"},
    };
    const fs::path dir = make_dir("hostile-rtu");
    for (const BadAnswerCase& c : cases) {
        SCOPED_TRACE(c.legend);
        wake::testing::PtyPair pty{socat_bin};
        ASSERT_FALSE(pty.b.empty()) << "socat gave no pty names";
        Hostile h = start_hostile(dir, c.mode, pty.a);
        ASSERT_TRUE(h.ready) << "see " << dir / "hostile.log";
        expect_every_answer_refused(hostile_rtu_uri(pty.b), c);
    }
    fs::remove_all(dir);
}

TEST(ModbusHostileSlave, EveryExceptionCodeIsCountedUnderItsCode) {
    const fs::path dir = make_dir("hostile-exceptions");
    // 0 and 12..255 are codes the protocol does not define (v1.1b3 §7 defines 1..11): a slave
    // sends them all the same, and each is counted as what it is.
    for (const int code : {0, 12, 255}) {
        SCOPED_TRACE("exception code " + std::to_string(code));
        Hostile h = start_hostile(dir, "exception:" + std::to_string(code));
        ASSERT_NE(h.port, 0) << "see " << dir / "hostile.log";
        const std::string uri = hostile_tcp_uri(h.port);
        auto w = start_waked_on_hostile(uri);
        ASSERT_NE(w.stream_port, 0);
        const std::string src = "{source=\"" + uri + "\"";
        const std::string exceptions =
            "wake_modbus_exceptions_total" + src + ",code=\"" + std::to_string(code) + "\"}";
        ASSERT_TRUE(metrics_until(
            w.metrics_port,
            [&](const std::string& body) { return metric(body, exceptions) >= 3.0; }, 20s));
        const std::string body = http_get(w.metrics_port, "/metrics");
        // Under that code alone, one request each (not retried); the slave is there: live, no
        // link error, no reconnect; and an exception carries no registers.
        EXPECT_EQ(wake::testing::metric_sum(body, "wake_modbus_exceptions_total" + src),
                  metric(body, exceptions));
        EXPECT_LE(metric(body, "wake_modbus_requests_total" + src + "}") - metric(body, exceptions),
                  1.0);
        EXPECT_EQ(metric(body, "wake_modbus_link_errors_total" + src + "}"), 0.0);
        EXPECT_EQ(wake::testing::metric_sum(body, "wake_modbus_bad_responses_total" + src), 0.0);
        EXPECT_EQ(metric(body, "wake_source_up" + src + "}"), 1.0);
        EXPECT_EQ(metric(body, "wake_source_reconnects_total" + src + "}"), 0.0);
        EXPECT_EQ(metric(body, "wake_vessels"), 0.0);
    }
    fs::remove_all(dir);
}

struct SlowAnswerCase {
    const char* legend;
    const char* mode;
    bool rtu;
};

TEST(ModbusHostileSlave, ATrickleOrATruncatedAnswerEndsAtTheRequestsDeadline) {
    // One byte every 0.4 s restarts a per-byte timeout for ever; the deadline is the whole
    // answer's. 500 ms, as the field's gateway was polled.
    const SlowAnswerCase cases[] = {
        {"a right answer, one byte every 0.4 s, over TCP", "trickle", false},
        {"the MBAP header and half the PDU, then nothing", "truncated", false},
        {"a right answer, one byte every 0.4 s, over RTU", "trickle", true},
    };
    const fs::path dir = make_dir("hostile-slow");
    for (const SlowAnswerCase& c : cases) {
        SCOPED_TRACE(c.legend);
        std::optional<wake::testing::PtyPair> pty;
        if (c.rtu) {
            pty.emplace(socat_bin);
            ASSERT_FALSE(pty->b.empty()) << "socat gave no pty names";
        }
        Hostile h = start_hostile(dir, c.mode, c.rtu ? pty->a : std::string{});
        ASSERT_TRUE(h.ready) << "see " << dir / "hostile.log";
        const std::string uri = c.rtu ? hostile_rtu_uri(pty->b) : hostile_tcp_uri(h.port);
        auto w = start_waked_on_hostile(uri, 500);
        ASSERT_NE(w.stream_port, 0);
        const std::string src = "{source=\"" + uri + "\"";
        const std::string polls = "wake_modbus_polls_total" + src + "}";
        // Three polls begun: the first two ended, however long the slave would go on.
        ASSERT_TRUE(metrics_until(
            w.metrics_port, [&](const std::string& body) { return metric(body, polls) >= 3.0; },
            30s));
        const std::string says = "no answer to 2 requests (response timeout: ";
        EXPECT_TRUE(metrics_until(
            w.metrics_port,
            [&](const std::string& body) { return body.find(says) != std::string::npos; }, 10s))
            << "no state reason with \"" << says << "\"";
        const std::string body = http_get(w.metrics_port, "/metrics");
        // Each poll ended after exactly its two requests' deadlines, each counted a timeout:
        // the poll under way may have had none, one or both.
        const double n = metric(body, polls);
        const double timeouts = metric(body, "wake_modbus_timeouts_total" + src + "}");
        EXPECT_GE(timeouts, 2.0 * (n - 1.0));
        EXPECT_LE(timeouts, 2.0 * n);
        EXPECT_LE(metric(body, "wake_modbus_requests_total" + src + "}") - timeouts, 1.0);
        EXPECT_EQ(metric(body, "wake_modbus_responses_total" + src + "}"), 0.0);
        EXPECT_EQ(wake::testing::metric_sum(body, "wake_modbus_bad_responses_total" + src), 0.0);
        EXPECT_EQ(metric(body, "wake_vessels"), 0.0);
        // Connected, not "connecting": the state never claims it is still reaching the slave.
        EXPECT_EQ(body.find("reason=\"connecting to "), std::string::npos);
    }
    fs::remove_all(dir);
}

}  // namespace
