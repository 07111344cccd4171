// Conformance (label `conformance`): wake-bridge-sim's NMEA 2000 as canboat's own decoder reads
// it. The harbour scenario's first second, class A and class B, goes through BridgeSim into a
// candump -l log; @canboat/canboatjs's analyzerjs (installed from the npm registry by
// tools/wake.sh into build/npm) decodes it; every message it prints is paired, in order per PGN
// and sender, with what the simulator meant to send: each field in canboat's name, unit and
// lookup text, priority, source and destination. A field canboat prints that was not meant (one
// left "not available" shows up as a number) fails, except reserved ones: canboatjs's database
// (canboat 6.2) counts 129039's Sequence ID into a reserved field and ends 129794 before it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bridge_sim.hpp"
#include "bridge_sim_support.hpp"
#include "codec/candump.hpp"
#include "codec/n2k.hpp"

namespace {

namespace bs = wake::bridge_sim;
namespace rd = wake::bridge_sim::test;
namespace n2k = wake::codec::n2k;
using Json = nlohmann::json;

constexpr double rad_per_deg = std::numbers::pi / 180.0;
constexpr double mps_per_kn = 1852.0 / 3600.0;

/// One field as canboat should print it: a number within `tolerance`, or a text. `optional`:
/// where this version of canboatjs prints it at all.
struct Check {
    std::string name;
    Json value;
    double tolerance = 0.0;
    bool optional = false;
};

/// One message as the simulator meant it.
struct Meant {
    std::uint32_t pgn = 0;
    std::uint8_t source = 0;
    std::vector<Check> checks;
};

Check number(std::string name, double value, double tolerance) {
    return {std::move(name), value, tolerance, false};
}
Check text(std::string name, std::string value) {
    return {std::move(name), std::move(value), 0.0, false};
}

void append(std::vector<Check>& to, const std::vector<Check>& more) {
    to.insert(to.end(), more.begin(), more.end());
}

/// canboat.json's SHIP_TYPE texts for the harbour's classes.
std::string ship_type_text(int type) {
    switch (type) {
        case 52:
            return "Tug";
        case 60:
            return "Passenger ship";
        default:
            return "Cargo ship";  // 70
    }
}

/// "HH:MM:SS" or "HH:MM:SS.fffff", canboat's TIME, in seconds.
double seconds_of(const std::string& t) {
    int h = 0;
    int m = 0;
    double s = 0.0;
    if (std::sscanf(t.c_str(), "%d:%d:%lf", &h, &m, &s) != 3) return -1.0;
    return h * 3600.0 + m * 60.0 + s;
}

/// The SID, and AIS's Sequence ID where canboatjs prints it.
Check sid_check(std::uint8_t sid, bool ais) {
    return {ais ? "Sequence ID" : "SID", sid, 0.0, ais};
}

void own_ship(std::vector<Meant>& out, const wake::codec::n2k::OwnShipFix& f, std::uint8_t sid,
              std::uint8_t source) {
    const double heading_rad = f.heading_deg * rad_per_deg;
    const double cog_rad = f.cog_deg * rad_per_deg;
    out.push_back({wake::codec::n2k::pgn_vessel_heading,
                   source,
                   {sid_check(sid, false), number("Heading", heading_rad, 0.6e-4),
                    text("Reference", "True")}});
    out.push_back(
        {wake::codec::n2k::pgn_rate_of_turn,
         source,
         {sid_check(sid, false), number("Rate", f.rate_deg_min / 60.0 * rad_per_deg, 2e-8)}});
    out.push_back(
        {wake::codec::n2k::pgn_speed,
         source,
         {sid_check(sid, false), number("Speed Water Referenced", f.stw_kn * mps_per_kn, 0.006),
          text("Speed Water Referenced Type", "Doppler")}});
    out.push_back(
        {wake::codec::n2k::pgn_position_rapid,
         source,
         {number("Latitude", f.lat_deg, 0.6e-7), number("Longitude", f.lon_deg, 0.6e-7)}});
    out.push_back({wake::codec::n2k::pgn_cog_sog_rapid,
                   source,
                   {sid_check(sid, false), text("COG Reference", "True"),
                    number("COG", cog_rad, 0.6e-4), number("SOG", f.sog_kn * mps_per_kn, 0.006)}});
    const double day_s = std::fmod(f.unix_time_s, 86400.0);
    out.push_back({wake::codec::n2k::pgn_gnss_position,
                   source,
                   {sid_check(sid, false),
                    text("Date", "2026.01.01"),
                    number("Time", day_s, 1e-4),
                    number("Latitude", f.lat_deg, 1e-9),
                    number("Longitude", f.lon_deg, 1e-9),
                    number("Altitude", f.altitude_m, 1e-6),
                    text("GNSS type", "GPS"),
                    text("Method", "GNSS fix"),
                    text("Integrity", "No integrity checking"),
                    number("Number of SVs", f.satellites, 0.0),
                    number("HDOP", f.hdop, 0.006),
                    number("Reference Stations", 0, 0.0),
                    {"list", Json::array(), 0.0, false}}});
}

std::vector<Check> ais_header(int message_id, std::uint32_t mmsi) {
    static const std::map<int, std::string> names = {
        {1, "Scheduled Class A position report"},
        {5, "Static and voyage related data"},
        {18, "Standard Class B position report"},
        {24, "Static data report"},
    };
    return {text("Message ID", names.at(message_id)), text("Repeat Indicator", "Initial"),
            number("User ID", mmsi, 0.0)};
}

std::string transceiver_text(int channel) {
    return channel == 0 ? "Channel A VDL reception" : "Channel B VDL reception";
}

void ais_position(std::vector<Meant>& out, const wake::codec::ais::AisPosition& p, bool class_a,
                  int channel, std::uint8_t sid, std::uint8_t source) {
    std::vector<Check> c = ais_header(class_a ? 1 : 18, p.mmsi);
    append(c, {
                  number("Longitude", p.lon_deg, 0.6e-7),
                  number("Latitude", p.lat_deg, 0.6e-7),
                  text("Position Accuracy", p.high_accuracy ? "High" : "Low"),
                  text("RAIM", "not in use"),
                  text("Time Stamp", std::to_string(p.utc_second)),
                  number("COG", p.cog_deg * rad_per_deg, 0.6e-4),
                  number("SOG", p.sog_kn * mps_per_kn, 0.006),
                  number("Communication State", class_a ? 0 : 0b1100000000000000110, 0.0),
                  text("AIS Transceiver information", transceiver_text(channel)),
                  number("Heading", p.heading_deg * rad_per_deg, 0.6e-4),
                  sid_check(sid, true),
              });
    if (class_a) {
        c.push_back(number("Rate of Turn", p.rate_deg_min / 60.0 * rad_per_deg, 2e-5));
        c.push_back(text("Nav Status", "Under way using engine"));
        c.push_back(text("Special Maneuver Indicator", "Not available"));
        c.push_back({"Spare", 0, 0.0, true});
    } else {
        append(c, {
                      number("Regional Application", 0, 0.0),
                      number("Regional Application B", 0, 0.0),
                      text("Unit type", "CS"),
                      text("Integrated Display", "No"),
                      text("DSC", "No"),
                      text("Band", "Entire marine band"),
                      text("Can handle Msg 22", "Yes"),
                      text("AIS mode", "Autonomous"),
                      text("AIS communication state", "ITDMA"),
                  });
    }
    out.push_back({class_a ? wake::codec::n2k::pgn_ais_class_a_position
                           : wake::codec::n2k::pgn_ais_class_b_position,
                   source, std::move(c)});
}

std::vector<Check> dimensions(const wake::codec::ais::AisStatic& s) {
    return {number("Length", s.to_bow_m + s.to_stern_m, 0.05),
            number("Beam", s.to_port_m + s.to_starboard_m, 0.05),
            number("Position reference from Starboard", s.to_starboard_m, 0.05),
            number("Position reference from Bow", s.to_bow_m, 0.05)};
}

void ais_static(std::vector<Meant>& out, const wake::codec::ais::AisStatic& s, bool class_a,
                int channel, std::uint8_t sid, std::uint8_t source) {
    if (class_a) {
        std::vector<Check> c = ais_header(5, s.mmsi);
        append(c, dimensions(s));
        append(c, {
                      text("Callsign", s.callsign),
                      text("Name", s.name),
                      text("Type of ship", ship_type_text(s.ship_type)),
                      text("AIS version indicator", "ITU-R M.1371-5"),
                      text("GNSS type", "GPS"),
                      text("DTE", "Available"),
                      text("AIS Transceiver information", transceiver_text(channel)),
                      sid_check(sid, true),
                  });
        out.push_back({wake::codec::n2k::pgn_ais_class_a_static, source, std::move(c)});
        return;
    }
    std::vector<Check> a = ais_header(24, s.mmsi);
    a.push_back(text("Name", s.name));
    a.push_back(text("AIS Transceiver information", transceiver_text(channel)));
    a.push_back(sid_check(sid, true));
    out.push_back({wake::codec::n2k::pgn_ais_class_b_static_a, source, std::move(a)});
    std::vector<Check> b = ais_header(24, s.mmsi);
    append(b, dimensions(s));
    append(b, {
                  text("Type of ship", ship_type_text(s.ship_type)),
                  text("Vendor ID", "WKS"),
                  text("Callsign", s.callsign),
                  {"Spare", 0, 0.0, true},
                  text("GNSS type", "GPS"),
                  text("AIS Transceiver information", transceiver_text(channel)),
                  sid_check(sid, true),
              });
    out.push_back({wake::codec::n2k::pgn_ais_class_b_static_b, source, std::move(b)});
}

/// What `command` prints on stdout.
std::string run(const std::string& command) {
    FILE* p = ::popen(command.c_str(), "r");
    if (p == nullptr) return {};
    std::string out;
    std::array<char, 65536> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    ::pclose(p);
    return out;
}

/// The disagreements of canboat's message `j` with `meant`.
std::vector<std::string> compare(const Json& j, const Meant& meant) {
    std::vector<std::string> problems;
    const auto problem = [&](const std::string& what) { problems.push_back(what); };
    if (j.value("prio", -1) != wake::codec::n2k::n2k_default_priority(meant.pgn))
        problem("priority");
    if (j.value("dst", -1) != 255) problem("destination");
    const Json fields = j.value("fields", Json::object());
    std::map<std::string, bool> checked;
    for (const Check& c : meant.checks) {
        checked[c.name] = true;
        if (!fields.contains(c.name)) {
            if (!c.optional) problem(c.name + ": missing");
            continue;
        }
        const Json& theirs = fields[c.name];
        if (c.value.is_number()) {
            double v = 0.0;
            if (theirs.is_number()) {
                v = theirs.get<double>();
            } else if (c.name == "Time" && theirs.is_string()) {
                v = seconds_of(theirs.get<std::string>());
            } else {
                problem(c.name + ": " + theirs.dump() + " is no number");
                continue;
            }
            if (std::abs(v - c.value.get<double>()) > c.tolerance + 1e-12) {
                problem(c.name + ": " + theirs.dump() + ", meant " + c.value.dump());
            }
        } else if (theirs != c.value) {
            problem(c.name + ": " + theirs.dump() + ", meant " + c.value.dump());
        }
    }
    for (const auto& [name, value] : fields.items()) {
        if (checked.count(name) != 0 || name.rfind("Reserved", 0) == 0) continue;
        problem(name + ": " + value.dump() + " printed, not meant");
    }
    return problems;
}

}  // namespace

TEST(BridgeSimCanboat, CanboatjsDecodesEveryPgnAsMeant) {
    ASSERT_TRUE(std::filesystem::exists(WAKE_CANBOATJS_ANALYZER))
        << WAKE_CANBOATJS_ANALYZER
        << " is missing: tools/wake.sh installs @canboat/canboatjs from the npm registry";
    struct Case {
        const char* legend;
        bs::AisClass ais_class;
        const char* own_id;
    };
    constexpr Case cases[] = {
        {"class A, the container ship own", bs::AisClass::a, "container"},
        {"class B, the turning ferry own", bs::AisClass::b, "ferry"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        bs::BridgeSimOptions o;
        o.ais_class = c.ais_class;
        o.own_id = c.own_id;
        o.static_interval_s = 60.0;  // once, at the first step taken
        rd::Harbour h{o};
        h.advance(90);  // from t = 9 s: the ferry turns
        const bool class_a = c.ais_class == bs::AisClass::a;
        const wake::codec::n2k::N2kAddresses& a = o.can_addresses;

        const std::string path = ::testing::TempDir() + "bridge_sim_canboat.log";
        std::vector<Meant> meant;
        {
            std::ofstream log{path};
            // Ten steps, the SID counting and the AIS channel alternating from the first; the
            // static reports with the first.
            for (int k = 0; k < 10; ++k) {
                const auto sid = static_cast<std::uint8_t>(k);
                own_ship(meant, h.sim.own_ship_fix(h.player), sid, a.own_ship);
                for (std::size_t i = 0; i < h.sim.vessels().size(); ++i) {
                    if (i == h.sim.own_index()) continue;
                    ais_position(meant, h.sim.ais_position(h.player, i), class_a, k % 2, sid,
                                 a.ais);
                    if (k == 0) ais_static(meant, h.sim.ais_static(i), class_a, k % 2, sid, a.ais);
                }
                for (const n2k::CanFrame& f : h.sim.can_frames(h.player)) {
                    log << wake::codec::candump::format_log_line(h.sim.unix_time(h.player), "vcan0",
                                                                 f)
                        << '\n';
                }
                h.player.step(0.1);
            }
        }

        std::map<std::pair<std::uint32_t, int>, std::vector<Json>> theirs;
        std::istringstream lines{
            run(std::string{"'"} + WAKE_CANBOATJS_ANALYZER + "' < '" + path + "' 2>/dev/null")};
        std::string line;
        while (std::getline(lines, line)) {
            if (line.empty() || line[0] != '{') continue;
            Json j = Json::parse(line, nullptr, false);
            if (j.is_discarded() || !j.contains("pgn")) continue;
            theirs[{j["pgn"].get<std::uint32_t>(), j.value("src", -1)}].push_back(std::move(j));
        }
        std::map<std::pair<std::uint32_t, int>, std::size_t> next;
        std::vector<std::string> problems;
        for (const Meant& m : meant) {
            const std::pair<std::uint32_t, int> key{m.pgn, m.source};
            std::size_t& k = next[key];
            const std::string where = "PGN " + std::to_string(m.pgn) + " #" + std::to_string(k);
            if (k >= theirs[key].size()) {
                problems.push_back(where + ": canboat printed none");
                continue;
            }
            for (const std::string& p : compare(theirs[key][k++], m)) {
                problems.push_back(where + ": " + p);
            }
        }
        std::size_t printed = 0;
        for (const auto& [key, list] : theirs) {
            printed += list.size();
            if (list.size() > next[key]) {
                problems.push_back("PGN " + std::to_string(key.first) + " from " +
                                   std::to_string(key.second) + ": canboat printed more");
            }
        }
        EXPECT_EQ(printed, meant.size());
        for (std::size_t i = 0; i < problems.size() && i < 20; ++i) ADD_FAILURE() << problems[i];
        EXPECT_EQ(problems.size(), 0U);
    }
}
