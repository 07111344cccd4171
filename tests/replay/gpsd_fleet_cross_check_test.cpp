// The fleet replay held to gpsd: each gpsd-daemon capture goes through the real waked, and the
// fleet it tracks must agree with what gpsd's own daemon reported for the same log (the
// .log.chk beside the log: the input lines, each followed by the JSON reports gpsd made of it).
//
// The goldens of the replay tier (FleetReplay.*) only say that the fleet did not change; this
// says it is right, independently of us: gpsd has decoded these devices for years.
//   - own ship: the position of gpsd's last TPV report (within 1e-6 degrees), its speed, and
//     its heading: gpsd's last ATT heading where the log has a gyro (HDT), else the last TPV
//     track. The two differ by design: a TPV's track is course over ground, while we take true
//     heading, once heard, over COG (the bow's direction is what shapes a wake). Where gpsd's
//     last TPV has no track (a receiver that stopped moving leaves the RMC's course empty), we
//     keep the last course heard: a hull does not lose its heading when it stops.
//   - AIS vessels, for every MMSI gpsd reported in a message type we track (1, 2, 3, 18, 19
//     positions; 5, 19, 24 static data): the last position gpsd reported available (we keep a
//     position when a later report says "not available"), moved from the antenna, which gpsd
//     reports, to the hull centre, which FleetState gives, by the AIS antenna offsets known at
//     that report and along the heading known then; the last true heading, else the last
//     course (as for the own ship), the last speed, the name and the hull size (without one in
//     any report, the default of the class the ship type picks); a vessel gpsd never placed
//     must have no position in our fleet either (no ghost at the origin).
//   - the fleet holds nothing else: no vessel for a base station (type 4) or an aid to
//     navigation (21), and the own ship's AIS (!AIVDO) MMSI is the own ship, not a second one.
// Without ../shared/corpora these tests skip, saying so.
#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "fleet_replay.hpp"
#include "model/vessel_class.hpp"
#include "track/tracker.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using wake::replay::Vessel;

constexpr double position_tolerance_deg = 1e-6;
constexpr double angle_tolerance_deg = 0.01;
constexpr double knot_mps = 1852.0 / 3600.0;
// gpsd prints TPV speed in m/s to 3 decimals; our knots are rounded by nothing.
constexpr double speed_tolerance_mps = 0.001;
constexpr double ais_speed_tolerance_kn = 0.01;

const std::set<int> position_types{1, 2, 3, 18, 19};
const std::set<int> tracked_types{1, 2, 3, 5, 18, 19, 24};

/// What gpsd's reports say about one MMSI, the last available value of each field.
struct GpsdVessel {
    bool own_ship = false;  ///< reported from an !--VDO line
    /// Where gpsd placed the vessel last: its GNSS antenna, the AIS reference point.
    std::optional<double> antenna_lat_deg, antenna_lon_deg;
    /// The same fix moved to the hull centre as our tracker places it (see hull_centre()).
    std::optional<double> lat_deg, lon_deg;
    std::optional<double> heading_deg;  ///< true heading (511: not available)
    std::optional<double> course_deg;   ///< COG (3600 or 360.0: not available)
    std::optional<double> speed_kn;     ///< SOG (1023 or 102.3: not available)
    std::optional<std::string> name;
    std::optional<std::uint32_t> ship_type;
    std::optional<double> length_m, beam_m;
    double antenna_forward_m = 0.0;  ///< of the hull centre, from to_bow/to_stern
    double antenna_starboard_m = 0.0;
    int reports = 0;
};

struct GpsdOutput {
    std::optional<double> tpv_lat_deg, tpv_lon_deg, tpv_track_deg, tpv_speed_mps;
    std::optional<double> att_heading_deg;
    std::map<std::uint32_t, GpsdVessel> vessels;  ///< only message types we track
};

double number(const Json& j, const char* key) {
    return j.at(key).get<double>();
}

/// The heading we must show: true heading once heard, else course over ground.
std::optional<double> expected_heading(const GpsdVessel& v) {
    return v.heading_deg ? v.heading_deg : v.course_deg;
}

/// FleetState places a vessel's hull centre, where gpsd reports the AIS reference point (the
/// GNSS antenna, to_bow/to_stern/to_port/to_starboard from the hull's extremes). The tracker
/// moves each fix by the antenna offsets known at that moment, along the heading known then
/// (none yet: north), so the expected centre is worked out report by report, here in the local
/// tangent plane at the fix (offsets of tens of metres: exact to well under a millimetre).
void place_hull_centre(GpsdVessel& v) {
    const double psi = expected_heading(v).value_or(0.0) * std::numbers::pi / 180.0;
    const double east =
        -v.antenna_forward_m * std::sin(psi) - v.antenna_starboard_m * std::cos(psi);
    const double north =
        -v.antenna_forward_m * std::cos(psi) + v.antenna_starboard_m * std::sin(psi);
    const GeographicLib::LocalCartesian at_fix{*v.antenna_lat_deg, *v.antenna_lon_deg, 0.0};
    double lat = 0.0;
    double lon = 0.0;
    double height = 0.0;
    at_fix.Reverse(east, north, 0.0, lat, lon, height);
    v.lat_deg = lat;
    v.lon_deg = lon;
}

/// One AIS report, in the order the tracker takes its fields: static data, heading, position.
/// gpsd's AIS JSON is scaled (degrees, knots) or unscaled (the message's integers: 1/10000
/// minute, 1/10 knot, 1/10 degree), as its "scaled" member says.
void read_ais(const Json& j, GpsdVessel& v) {
    const bool scaled = j.value("scaled", false);
    ++v.reports;
    if (j.contains("shipname")) v.name = j.at("shipname").get<std::string>();
    if (j.contains("shiptype")) v.ship_type = j.at("shiptype").get<std::uint32_t>();
    if (j.contains("to_bow") && j.contains("to_stern") && j.contains("to_port") &&
        j.contains("to_starboard")) {
        const double length = number(j, "to_bow") + number(j, "to_stern");
        const double beam = number(j, "to_port") + number(j, "to_starboard");
        if (length > 0.0 && beam > 0.0) {  // 0: not available
            v.length_m = length;
            v.beam_m = beam;
            v.antenna_forward_m = 0.5 * (number(j, "to_stern") - number(j, "to_bow"));
            v.antenna_starboard_m = 0.5 * (number(j, "to_port") - number(j, "to_starboard"));
        }
    }
    if (j.contains("heading") && number(j, "heading") < 360.0) v.heading_deg = number(j, "heading");
    if (j.contains("course")) {
        const double c = scaled ? number(j, "course") : number(j, "course") / 10.0;
        if (c < 360.0) v.course_deg = c;
    }
    if (j.contains("speed")) {
        const double s = scaled ? number(j, "speed") : number(j, "speed") / 10.0;
        if (s < 102.3) v.speed_kn = s;
    }
    if (j.contains("lat") && j.contains("lon") &&
        position_types.contains(j.at("type").get<int>())) {
        const double lat = scaled ? number(j, "lat") : number(j, "lat") / 600000.0;
        const double lon = scaled ? number(j, "lon") : number(j, "lon") / 600000.0;
        if (std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0) {  // 91 and 181: not available
            v.antenna_lat_deg = lat;
            v.antenna_lon_deg = lon;
            place_hull_centre(v);
        }
    }
}

GpsdOutput read_gpsd_output(const fs::path& chk) {
    GpsdOutput out;
    std::ifstream in{chk};
    std::string input_line;  // the log line gpsd's reports that follow were made of
    for (std::string line; std::getline(in, line);) {
        if (line.empty()) continue;
        if (line[0] != '{') {
            input_line = line;
            continue;
        }
        const Json j = Json::parse(line);
        const std::string cls = j.value("class", "");
        if (cls == "TPV") {
            if (j.contains("lat") && j.contains("lon")) {
                out.tpv_lat_deg = number(j, "lat");
                out.tpv_lon_deg = number(j, "lon");
            }
            if (j.contains("track")) out.tpv_track_deg = number(j, "track");
            if (j.contains("speed")) out.tpv_speed_mps = number(j, "speed");
        } else if (cls == "ATT" && j.contains("heading")) {
            out.att_heading_deg = number(j, "heading");
        } else if (cls == "AIS" && tracked_types.contains(j.at("type").get<int>())) {
            GpsdVessel& v = out.vessels[j.at("mmsi").get<std::uint32_t>()];
            // gpsd repeats an own-ship report after later lines; the first one follows its
            // !AIVDO, which is what makes it the own ship.
            if (input_line.size() > 6 && input_line[0] == '!' && input_line.substr(3, 3) == "VDO")
                v.own_ship = true;
            read_ais(j, v);
        }
    }
    return out;
}

/// A built-in vessel class by name; the first ("default") for an empty or unknown name, as the
/// fleet picks it.
const wake::model::VesselClass& class_named(std::string_view name) {
    static const std::vector<wake::model::VesselClass> classes =
        wake::model::builtin_vessel_classes();
    for (const auto& c : classes) {
        if (c.name == name) return c;
    }
    return classes.front();
}

double angle_difference_deg(double a, double b) {
    const double d = std::fmod(std::abs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

struct Case {
    const char* name;  ///< tests/replay/gpsd-daemon/NAME.ref
};
void PrintTo(const Case& c, std::ostream* os) {
    *os << c.name;
}

class GpsdFleetCrossCheck : public ::testing::TestWithParam<Case> {};

TEST_P(GpsdFleetCrossCheck, FleetAgreesWithGpsdsReports) {
    const fs::path ref_file =
        fs::path{WAKE_REPLAY_DIR} / "gpsd-daemon" / (std::string{GetParam().name} + ".ref");
    std::string error;
    const auto ref = wake::replay::read_reference(ref_file, WAKE_CORPORA_DIR, error);
    ASSERT_TRUE(ref.has_value()) << error;
    const fs::path gpsd_chk = ref->log.string() + ".chk";
    if (!fs::exists(ref->log) || !fs::exists(gpsd_chk)) {
        GTEST_SKIP() << ref->log << " or gpsd's " << gpsd_chk.filename()
                     << " not found; the peer corpora live beside the project "
                        "(../shared/corpora/README.md), never in it";
    }
    const GpsdOutput gpsd = read_gpsd_output(gpsd_chk);
    const wake::replay::ReplayResult replay = wake::replay::replay_through_waked(WAKED_BIN, *ref);
    ASSERT_EQ(replay.error, "");
    const auto& fleet = replay.fleet;

    // The own ship.
    std::optional<std::uint32_t> own_mmsi;
    for (const auto& [mmsi, v] : gpsd.vessels) {
        if (v.own_ship) own_mmsi = mmsi;
    }
    const Vessel* own = wake::replay::find_vessel(fleet, "own");
    if (gpsd.tpv_lat_deg || own_mmsi) {
        ASSERT_NE(own, nullptr) << "gpsd has an own ship, our fleet none";
    }
    if (gpsd.tpv_lat_deg) {
        SCOPED_TRACE("own ship against gpsd's last TPV");
        const auto lat = wake::replay::lat_deg_of(*own);
        const auto lon = wake::replay::lon_deg_of(*own);
        ASSERT_TRUE(lat && lon) << "no position";
        EXPECT_NEAR(*lat, *gpsd.tpv_lat_deg, position_tolerance_deg);
        EXPECT_NEAR(*lon, *gpsd.tpv_lon_deg, position_tolerance_deg);
        if (gpsd.tpv_speed_mps) {
            const auto speed = wake::replay::speed_kn_of(*own);
            ASSERT_TRUE(speed.has_value());
            EXPECT_NEAR(*speed * knot_mps, *gpsd.tpv_speed_mps, speed_tolerance_mps);
        }
        const auto heading_wanted =
            gpsd.att_heading_deg ? gpsd.att_heading_deg : gpsd.tpv_track_deg;
        const auto heading = wake::replay::heading_deg_of(*own);
        if (heading_wanted) {
            ASSERT_TRUE(heading.has_value());
            EXPECT_LE(angle_difference_deg(*heading, *heading_wanted), angle_tolerance_deg)
                << "ours " << *heading << ", gpsd's " << *heading_wanted
                << (gpsd.att_heading_deg ? " (ATT, the gyro)" : " (TPV track)");
        } else {
            EXPECT_FALSE(heading.has_value()) << "a heading nobody reported";
        }
    }
    if (own_mmsi) {
        // The own ship's fixes are compared unmoved: an own-ship static report (!AIVDO type 5)
        // would move them to the hull centre, and none of these logs has one.
        ASSERT_FALSE(gpsd.vessels.at(*own_mmsi).length_m.has_value())
            << "own-ship antenna offsets: compare the hull centre";
        EXPECT_EQ(own->mmsi(), *own_mmsi) << "the !AIVDO MMSI is the own ship's";
        EXPECT_EQ(wake::replay::find_vessel(fleet, std::to_string(*own_mmsi)), nullptr)
            << "the own ship tracked twice";
    }

    // Every AIS vessel gpsd reported.
    std::size_t expected_vessels = gpsd.tpv_lat_deg || own_mmsi ? 1 : 0;
    for (const auto& [mmsi, g] : gpsd.vessels) {
        if (g.own_ship) continue;
        ++expected_vessels;
        SCOPED_TRACE("MMSI " + std::to_string(mmsi));
        const Vessel* v = wake::replay::find_vessel(fleet, std::to_string(mmsi));
        ASSERT_NE(v, nullptr) << "gpsd reported it " << g.reports << " times, our fleet lacks it";
        EXPECT_EQ(v->mmsi(), mmsi);
        const auto lat = wake::replay::lat_deg_of(*v);
        const auto lon = wake::replay::lon_deg_of(*v);
        if (g.lat_deg) {
            ASSERT_TRUE(lat && lon) << "gpsd placed it, we do not";
            EXPECT_NEAR(*lat, *g.lat_deg, position_tolerance_deg)
                << "gpsd's antenna at " << *g.antenna_lat_deg << ", " << *g.antenna_lon_deg;
            EXPECT_NEAR(*lon, *g.lon_deg, position_tolerance_deg)
                << "gpsd's antenna at " << *g.antenna_lat_deg << ", " << *g.antenna_lon_deg;
        } else {
            EXPECT_FALSE(lat.has_value())
                << "gpsd never placed it, we show it at " << *lat << ", " << v->lon_deg();
        }
        const auto heading = wake::replay::heading_deg_of(*v);
        if (const auto wanted = expected_heading(g)) {
            ASSERT_TRUE(heading.has_value()) << "gpsd has heading or course " << *wanted;
            EXPECT_LE(angle_difference_deg(*heading, *wanted), angle_tolerance_deg)
                << "ours " << *heading << ", gpsd's " << *wanted;
        } else {
            EXPECT_FALSE(heading.has_value()) << "a heading nobody reported: " << *heading;
        }
        const auto speed = wake::replay::speed_kn_of(*v);
        if (g.speed_kn) {
            ASSERT_TRUE(speed.has_value());
            EXPECT_NEAR(*speed, *g.speed_kn, ais_speed_tolerance_kn);
        } else {
            EXPECT_FALSE(speed.has_value()) << "a speed nobody reported: " << *speed;
        }
        EXPECT_EQ(v->name(), g.name.value_or(""));
        if (g.length_m) {
            EXPECT_DOUBLE_EQ(v->length_m(), *g.length_m);
            EXPECT_DOUBLE_EQ(v->beam_m(), *g.beam_m);
        } else {
            // No hull size in any report: the default of the class its ship type picks
            // (docs/daemon.md, Tracking).
            const auto cls = wake::track::class_for_ship_type(g.ship_type.value_or(0));
            const auto& c = class_named(cls);
            EXPECT_DOUBLE_EQ(v->length_m(), c.default_length_m)
                << "ship type " << g.ship_type.value_or(0) << ", class \"" << c.name << "\"";
            EXPECT_DOUBLE_EQ(v->beam_m(), c.default_beam_m)
                << "ship type " << g.ship_type.value_or(0) << ", class \"" << c.name << "\"";
        }
    }
    EXPECT_EQ(static_cast<std::size_t>(fleet.vessels_size()), expected_vessels)
        << "vessels gpsd did not report, or reported in a message type that is no vessel's";
    for (const Vessel& v : fleet.vessels()) {
        if (v.key() == "own") continue;
        const bool reported =
            std::any_of(gpsd.vessels.begin(), gpsd.vessels.end(), [&](const auto& kv) {
                return !kv.second.own_ship && std::to_string(kv.first) == v.key();
            });
        EXPECT_TRUE(reported) << "vessel " << v.key() << " is not among gpsd's";
    }
}

INSTANTIATE_TEST_SUITE_P(GpsdDaemonLogs, GpsdFleetCrossCheck,
                         ::testing::Values(Case{"saab-r4"}, Case{"nmea-rtk"}, Case{"motorola-t805"},
                                           Case{"ais-raw-messages"}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                             std::string n = param_info.param.name;
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

}  // namespace
