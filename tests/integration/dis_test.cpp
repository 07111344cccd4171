// waked's DIS feed end to end, against an implementation of DIS nobody here wrote: open-dis (npm,
// tests/interop/dis/open_dis.mjs) decodes what wake-bridge-sim --dis sends, and encodes Entity
// State and Remove Entity PDUs that waked must track as the same vessels; the geodesy is checked
// here by closed forms of the test's own (WGS84 geocentric coordinates, the heading of a DIS
// orientation), not by the codec's. Then dead reckoning between PDUs, the DIS timeout, other
// exercises and entity kinds, and garbage, all on loopback.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "fleet_watch.hpp"
#include "process.hpp"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using json = nlohmann::json;
using wake::testing::FleetWatch;
using wake::testing::http_get;
using wake::testing::metres_between;
using wake::testing::metric;
using wake::testing::Process;

const std::string waked_bin = WAKED_BIN;
const std::string bridge_sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;
const std::string node_bin = WAKE_NODE;
const std::string open_dis = source_dir + "/tests/interop/dis/open_dis.mjs";
const std::string peers = WAKE_NPM_PEERS;

constexpr double deg = std::numbers::pi / 180.0;

// WGS84 (NIMA TR8350.2): a and f, and the geocentric position of a geodetic one (its §4).
constexpr double wgs84_a = 6378137.0;
constexpr double wgs84_f = 1.0 / 298.257223563;
struct Xyz {
    double x = 0, y = 0, z = 0;
};
Xyz geocentric(double lat_deg, double lon_deg) {
    const double e2 = wgs84_f * (2.0 - wgs84_f);
    const double s = std::sin(lat_deg * deg);
    const double n = wgs84_a / std::sqrt(1.0 - e2 * s * s);
    return {n * std::cos(lat_deg * deg) * std::cos(lon_deg * deg),
            n * std::cos(lat_deg * deg) * std::sin(lon_deg * deg), n * (1.0 - e2) * s};
}
double dot(const Xyz& a, const Xyz& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
Xyz cross(const Xyz& a, const Xyz& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// Local east and north (geodetic) at a place, in geocentric axes.
Xyz east_at(double /*lat*/, double lon) {
    return {-std::sin(lon * deg), std::cos(lon * deg), 0.0};
}
Xyz north_at(double lat, double lon) {
    return {-std::sin(lat * deg) * std::cos(lon * deg), -std::sin(lat * deg) * std::sin(lon * deg),
            std::cos(lat * deg)};
}
// IEEE 1278.1 orientation: psi, theta, phi rotate the geocentric axes into the entity's (z, then
// y, then x). Its x axis (the bow) in geocentric axes is (cosθcosψ, cosθsinψ, −sinθ): the
// heading is where it points between local north and east.
double heading_of(double psi, double theta, double lat, double lon) {
    const Xyz bow{std::cos(theta) * std::cos(psi), std::cos(theta) * std::sin(psi),
                  -std::sin(theta)};
    double h = std::atan2(dot(bow, east_at(lat, lon)), dot(bow, north_at(lat, lon))) / deg;
    return h < 0 ? h + 360.0 : h;
}
// The orientation of a level ship on heading `h` at a place: the inverse of the above, with the
// roll that keeps its starboard axis level.
struct Euler {
    double psi, theta, phi;
};
Euler orientation_of(double h, double lat, double lon) {
    const Xyz n = north_at(lat, lon), e = east_at(lat, lon);
    const Xyz bow{n.x * std::cos(h * deg) + e.x * std::sin(h * deg),
                  n.y * std::cos(h * deg) + e.y * std::sin(h * deg),
                  n.z * std::cos(h * deg) + e.z * std::sin(h * deg)};
    const Xyz starboard{e.x * std::cos(h * deg) - n.x * std::sin(h * deg),
                        e.y * std::cos(h * deg) - n.y * std::sin(h * deg),
                        e.z * std::cos(h * deg) - n.z * std::sin(h * deg)};
    const double psi = std::atan2(bow.y, bow.x);
    const double theta = -std::asin(bow.z);
    const Xyz y0{-std::sin(psi), std::cos(psi), 0.0};  // y after yaw and pitch, before roll
    const Xyz z0 = cross(bow, y0);
    return {psi, theta, std::atan2(dot(starboard, z0), dot(starboard, y0))};
}

std::vector<std::string> node_env() {
    return {"WAKE_NPM_PEERS=" + peers};
}

fs::path make_dir(const std::string& tag) {
    const fs::path d =
        fs::temp_directory_path() / ("wake-dis-" + tag + "-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

/// The port of waked's dis:// source, from its readiness line.
std::uint16_t dis_port(const wake::testing::WakedProcess& w) {
    static const std::regex port{R"(dis://127\.0\.0\.1:(\d+))"};
    std::smatch m;
    if (!std::regex_search(w.sources, m, port)) return 0;
    return static_cast<std::uint16_t>(std::stoi(m[1]));
}

/// An Entity State PDU as open_dis.mjs send takes it: a surface platform at a place.
json entity_state(int entity, double lat, double lon, double heading, double speed_mps,
                  const std::string& marking, int exercise = 1, int version = 7) {
    const Xyz p = geocentric(lat, lon);
    const Euler o = orientation_of(heading, lat, lon);
    const Xyz n = north_at(lat, lon), e = east_at(lat, lon);
    const double vn = speed_mps * std::cos(heading * deg), ve = speed_mps * std::sin(heading * deg);
    return {{"pdu", "entity_state"},
            {"protocol_version", version},
            {"exercise", exercise},
            {"entity_id", {{"site", 7}, {"application", 8}, {"entity", entity}}},
            {"force_id", 1},
            // SISO-REF-010: 1.3 surface platform, country 225 (USA), category 61 (non-combatant).
            {"entity_type",
             {{"kind", 1},
              {"domain", 3},
              {"country", 225},
              {"category", 61},
              {"subcategory", 0},
              {"specific", 0},
              {"extra", 0}}},
            {"location", {{"x", p.x}, {"y", p.y}, {"z", p.z}}},
            {"velocity",
             {{"x", vn * n.x + ve * e.x}, {"y", vn * n.y + ve * e.y}, {"z", vn * n.z + ve * e.z}}},
            {"orientation", {{"psi", o.psi}, {"theta", o.theta}, {"phi", o.phi}}},
            {"dead_reckoning", {{"algorithm", 2}}},
            {"marking", {{"character_set", 1}, {"text", marking}}}};
}

/// open_dis.mjs send: each PDU one datagram to waked's port.
bool send_with_open_dis(const fs::path& dir, std::uint16_t port, const std::vector<json>& pdus) {
    const fs::path file = dir / ("pdus-" + std::to_string(std::rand()) + ".jsonl");
    {
        std::ofstream out{file};
        for (const json& p : pdus) out << p.dump() << '\n';
    }
    Process p{{node_bin, open_dis, "send", "--to", "127.0.0.1:" + std::to_string(port), "--json",
               file.string()},
              (dir / "open-dis-send.log").string(),
              wake::testing::Read::stdout_lines,
              node_env()};
    const auto line = p.read_line(30s);
    const bool ok = line && *line == "sent " + std::to_string(pdus.size());
    (void)p.wait_exit(10s);
    return ok;
}

/// waked with one dis:// source (exercise 1), its table's keys in `table`.
wake::testing::WakedProcess start_dis_waked(const std::string& table = {},
                                            const std::string& more = {}) {
    const std::string uri = "dis://127.0.0.1:0?exercise=1";
    // Top-level keys before the tables; a source's table needs it in the file's sources.
    return wake::testing::start_waked_with_config(
        waked_bin,
        "log_interval_s = 0.5\nsources = [\"" + uri + "\"]\n" + more +
            "\n[origin]\nlat = 51.95\nlon = 4.05\n[source.\"" + uri + "\"]\n" + table,
        uri);
}

TEST(DisInterop, OpenDisDecodesWhatBridgeSimSends) {
    const fs::path dir = make_dir("decode");
    Process decoder{{node_bin, open_dis, "decode", "--listen", "0", "--count", "30"},
                    (dir / "open-dis.log").string(),
                    wake::testing::Read::stdout_lines,
                    node_env()};
    const auto ready = decoder.read_line(30s);
    std::smatch m;
    static const std::regex ready_line{R"(^open-dis ready port=(\d+)$)"};
    ASSERT_TRUE(ready && std::regex_match(*ready, m, ready_line))
        << "open_dis.mjs did not start; see " << dir / "open-dis.log";
    const std::string port = m[1];
    // Ten steps of the harbour: three vessels each, one PDU apiece.
    Process sim{
        {bridge_sim_bin, "--scenario", source_dir + "/config/scenarios/harbour.toml", "--dis",
         "127.0.0.1:" + port, "--seconds", "1", "--rate", "10", "--dis-exercise", "9"},
        (dir / "bridge-sim.out").string(),
        wake::testing::Read::stderr_lines};
    std::map<int, json> last;
    int decoded = 0;
    while (const auto line = decoder.read_line(20s)) {
        const json pdu = json::parse(*line);
        ASSERT_FALSE(pdu.contains("error")) << *line;
        ++decoded;
        EXPECT_EQ(pdu["pdu"], "entity_state");
        EXPECT_EQ(pdu["protocol_version"], 7);
        EXPECT_EQ(pdu["exercise"], 9);
        EXPECT_EQ(pdu["pdu_length"], pdu["datagram_length"]);
        EXPECT_EQ(pdu["entity_type"]["kind"], 1);
        EXPECT_EQ(pdu["entity_type"]["domain"], 3);
        last[pdu["entity_id"]["entity"].get<int>()] = pdu;
        if (decoded == 30) break;
    }
    ASSERT_EQ(decoded, 30);
    ASSERT_EQ(last.size(), 3U);
    // The harbour scenario (config/scenarios/harbour.toml): the container ship heading 090 at
    // 18 kn, the ferry 000 at 12 kn, the tug 045 at 8 kn, all within a few km of 51.95 N 4.05 E.
    const std::map<int, std::pair<std::string, std::pair<double, double>>> truth = {
        {1, {"NORTHERN CO", {90.0, 18.0}}},
        {2, {"MAASSLUIS", {0.0, 12.0}}},
        {3, {"SMIT HUNTER", {45.0, 8.0}}}};
    for (const auto& [entity, pdu] : last) {
        const auto& [marking, motion] = truth.at(entity);
        EXPECT_EQ(pdu["marking"]["text"], marking);
        const Xyz p{pdu["location"]["x"], pdu["location"]["y"], pdu["location"]["z"]};
        // Latitude and longitude of the geocentric position (Bowring's single step is exact to
        // well under a metre at sea level).
        const double lon = std::atan2(p.y, p.x) / deg;
        const double r = std::hypot(p.x, p.y);
        const double e2 = wgs84_f * (2.0 - wgs84_f);
        const double lat = std::atan2(p.z, r * (1.0 - e2)) / deg;
        EXPECT_NEAR(lat, 51.95, 0.05);
        EXPECT_NEAR(lon, 4.05, 0.05);
        const Xyz sea = geocentric(lat, lon);
        EXPECT_LT(std::sqrt(dot({p.x - sea.x, p.y - sea.y, p.z - sea.z},
                                {p.x - sea.x, p.y - sea.y, p.z - sea.z})),
                  1.0)
            << "not at sea level";
        EXPECT_NEAR(heading_of(pdu["orientation"]["psi"], pdu["orientation"]["theta"], lat, lon),
                    motion.first, 1e-3)
            << marking;
        const Xyz v{pdu["velocity"]["x"], pdu["velocity"]["y"], pdu["velocity"]["z"]};
        EXPECT_NEAR(std::sqrt(dot(v, v)) / (1852.0 / 3600.0), motion.second, 1e-3) << marking;
        EXPECT_EQ(pdu["dead_reckoning"]["algorithm"], 4);
    }
    (void)sim.wait_exit(10s);
    fs::remove_all(dir);
}

TEST(DisInterop, TracksWhatOpenDisSendsAndRemovesItOnRequest) {
    const fs::path dir = make_dir("track");
    auto w = start_dis_waked();
    ASSERT_NE(w.stream_port, 0) << "no readiness line";
    const std::uint16_t port = dis_port(w);
    ASSERT_NE(port, 0) << w.sources;
    FleetWatch watch{w.stream_port};
    // Two ships and, in DIS 6, a third; an aircraft and a ship of another exercise, ignored.
    json air = entity_state(4, 51.96, 4.06, 10.0, 100.0, "AIR");
    air["entity_type"]["domain"] = 2;
    ASSERT_TRUE(send_with_open_dis(
        dir, port,
        {entity_state(1, 51.9512345, 4.0498765, 123.4, 6.0, "FIRST"),
         entity_state(2, 51.9400000, 4.0600000, 271.0, 3.0, "SECOND"),
         entity_state(3, 51.9450000, 4.0400000, 359.5, 0.0, "OLD SIX", 1, 6), air,
         entity_state(5, 51.9500000, 4.0500000, 0.0, 1.0, "ELSEWHERE", 2)}));
    const auto fleet = watch.until(
        [](const wake::v1::FleetState& f) {
            return wake::testing::find(f, "dis:7:8:1") && wake::testing::find(f, "dis:7:8:2") &&
                   wake::testing::find(f, "dis:7:8:3");
        },
        10s);
    ASSERT_TRUE(fleet);
    const auto* first = wake::testing::find(*fleet, "dis:7:8:1");
    EXPECT_EQ(first->name(), "FIRST");
    // The stream's position is dead-reckoned since the PDU (6 m/s): within a few metres.
    EXPECT_LT(metres_between(first->lat_deg(), first->lon_deg(), 51.9512345, 4.0498765), 15.0);
    EXPECT_NEAR(first->heading_deg(), 123.4, 0.1);
    EXPECT_NEAR(first->speed_kn(), 6.0 * 3600.0 / 1852.0, 0.01);
    // Category 61 of surface platforms: the entity-type table's non-combatant ship.
    EXPECT_GT(first->length_m(), 0.0);
    const auto* old = wake::testing::find(*fleet, "dis:7:8:3");
    EXPECT_EQ(old->name(), "OLD SIX");
    EXPECT_LT(metres_between(old->lat_deg(), old->lon_deg(), 51.945, 4.04), 1.0);
    EXPECT_NEAR(old->heading_deg(), 359.5, 0.1);
    EXPECT_EQ(wake::testing::find(*fleet, "dis:7:8:4"), nullptr);
    EXPECT_EQ(wake::testing::find(*fleet, "dis:7:8:5"), nullptr);
    const std::string label = "source=\"" + w.sources + "\"";
    std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_rejects_total{" + label + ",reason=\"not_surface\"}"), 1.0);
    EXPECT_EQ(metric(body, "wake_rejects_total{" + label + ",reason=\"other_exercise\"}"), 1.0);

    // A simulation manager's Remove Entity for the second: gone at once, the others kept.
    const json remove = {{"pdu", "remove"},
                         {"protocol_version", 7},
                         {"exercise", 1},
                         {"originating_id", {{"site", 7}, {"application", 99}, {"entity", 0}}},
                         {"receiving_id", {{"site", 7}, {"application", 8}, {"entity", 2}}},
                         {"request_id", 42}};
    ASSERT_TRUE(send_with_open_dis(dir, port, {remove}));
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            return wake::testing::find(f, "dis:7:8:2") == nullptr &&
                   wake::testing::find(f, "dis:7:8:1") != nullptr;
        },
        5s));
    body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_vessel_removals_total"), 1.0);
    fs::remove_all(dir);
}

TEST(DisSource, DeadReckonsBetweenPdusAndForgetsAfterTheTimeout) {
    const fs::path dir = make_dir("reckon");
    auto w = start_dis_waked("timeout_s = 3\ndead_reckon_interval_ms = 100\n");
    ASSERT_NE(w.stream_port, 0);
    FleetWatch watch{w.stream_port};
    // Due north at 10 m/s, one PDU only.
    ASSERT_TRUE(
        send_with_open_dis(dir, dis_port(w), {entity_state(1, 51.95, 4.05, 0.0, 10.0, "RUN")}));
    const auto first = watch.until(
        [](const wake::v1::FleetState& f) { return wake::testing::find(f, "dis:7:8:1"); }, 5s);
    ASSERT_TRUE(first);
    const double t0 = first->time_s();
    const double lat0 = wake::testing::find(*first, "dis:7:8:1")->lat_deg();
    // Two seconds on, 20 m further north with no PDU between, and not stale: the source
    // reckons it by the PDU's algorithm and hands it on.
    const auto later =
        watch.until([t0](const wake::v1::FleetState& f) { return f.time_s() > t0 + 2.0; }, 5s);
    ASSERT_TRUE(later);
    const auto* v = wake::testing::find(*later, "dis:7:8:1");
    ASSERT_NE(v, nullptr);
    EXPECT_FALSE(v->stale());
    const double moved_m = (v->lat_deg() - lat0) * 111'250.0;  // metres per degree of lat at 52°
    EXPECT_NEAR(moved_m, 10.0 * (later->time_s() - t0), 1.5);
    EXPECT_NEAR(v->lon_deg(), 4.05, 1e-6);
    // Nothing for timeout_s (3 s): gone.
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            return wake::testing::find(f, "dis:7:8:1") == nullptr;
        },
        6s));
    fs::remove_all(dir);
}

TEST(DisSource, GarbageIsCountedAndTheFeedGoesOn) {
    const fs::path dir = make_dir("garbage");
    auto w = start_dis_waked();
    ASSERT_NE(w.stream_port, 0);
    const std::uint16_t port = dis_port(w);
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const auto send = [&](const std::string& bytes) {
        (void)::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to),
                       sizeof to);
    };
    // Not DIS at all; a DIS 5 header; an Entity State header claiming 144 bytes in 20; a Fire
    // PDU (type 2); a header whose length is 0; an empty datagram.
    send("$GPRMC,hello");
    send(std::string{"\x05\x01\x01\x01\0\0\0\0\0\x90\0\0", 12} + std::string(132, '\0'));
    send(std::string{"\x07\x01\x01\x01\0\0\0\0\0\x90\0\0", 12} + std::string(8, '\0'));
    send(std::string{"\x07\x01\x02\x02\0\0\0\0\0\x60\0\0", 12} + std::string(84, '\0'));
    send(std::string{"\x07\x01\x01\x01\0\0\0\0\0\0\0\0", 12});
    send("");
    ::close(fd);
    // Then a good one: still tracked.
    FleetWatch watch{w.stream_port};
    ASSERT_TRUE(send_with_open_dis(dir, port, {entity_state(1, 51.95, 4.05, 10.0, 2.0, "AFTER")}));
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) { return wake::testing::find(f, "dis:7:8:1"); }, 5s));
    const std::string body = http_get(w.metrics_port, "/metrics");
    const std::string label = "{source=\"" + w.sources + "\",reason=";
    EXPECT_GE(metric(body, "wake_rejects_total" + label + "\"bad_pdu\"}") +
                  metric(body, "wake_rejects_total" + label + "\"unsupported_pdu\"}"),
              5.0);
    EXPECT_EQ(metric(body, "wake_source_up{source=\"" + w.sources + "\"}"), 1.0);
    fs::remove_all(dir);
}

TEST(DisConfig, AnEntityTypeTableSizesTheHull) {
    const fs::path dir = make_dir("table");
    auto w = start_dis_waked(
        {}, "[dis.entity_type.\"1.3.225.61\"]\nlength_m = 77\nbeam_m = 13\nship_type = 60\n");
    ASSERT_NE(w.stream_port, 0);
    FleetWatch watch{w.stream_port};
    ASSERT_TRUE(
        send_with_open_dis(dir, dis_port(w), {entity_state(1, 51.95, 4.05, 0.0, 5.0, "SIZED")}));
    const auto fleet = watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "dis:7:8:1");
            return v != nullptr && v->length_m() > 0.0;
        },
        5s);
    ASSERT_TRUE(fleet);
    const auto* v = wake::testing::find(*fleet, "dis:7:8:1");
    EXPECT_DOUBLE_EQ(v->length_m(), 77.0);
    EXPECT_DOUBLE_EQ(v->beam_m(), 13.0);
    fs::remove_all(dir);
}

TEST(DisConfig, ABadEntityTypePatternStopsStartUp) {
    const fs::path dir = make_dir("bad");
    const auto run = wake::testing::run_waked_on_config(
        waked_bin, dir, "[dis.entity_type.\"1.3.x\"]\nlength_m = 10\nbeam_m = 3\n");
    ASSERT_TRUE(run.status);
    EXPECT_NE(*run.status, 0);
    EXPECT_NE(run.stderr_text.find("1.3.x"), std::string::npos) << run.stderr_text;
    EXPECT_NE(run.stderr_text.find(":1:"), std::string::npos) << run.stderr_text;
    fs::remove_all(dir);
}

}  // namespace
