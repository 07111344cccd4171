// The codec against itself: what each encoder writes, its own decoder must read back to the
// values it was given, within the precision the encoding keeps. The writer tests check the
// layouts against an independent reader; these check that encoder and decoder agree on every
// field they share, so that a change to one that the other does not follow fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "codec/ais.hpp"
#include "codec/ais_writer.hpp"
#include "codec/n2k.hpp"
#include "codec/n2k_writer.hpp"
#include "codec/nmea0183.hpp"
#include "codec/nmea0183_writer.hpp"

namespace codec = wake::codec;
namespace ais = wake::codec::ais;
namespace n2k = wake::codec::n2k;
namespace nmea = wake::codec::nmea;

namespace {

constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr double kn_per_mps = 3600.0 / 1852.0;

/// The difference of two bearings, in (−180°, 180°]: 359.96° written as 0.0 is 0.04° off.
double bearing_difference_deg(double a, double b) {
    double d = std::fmod(a - b, 360.0);
    if (d > 180.0) d -= 360.0;
    if (d <= -180.0) d += 360.0;
    return d;
}

#define EXPECT_FIELD_NEAR(field, expected, tolerance)       \
    do {                                                    \
        ASSERT_TRUE(field.has_value()) << #field;           \
        EXPECT_NEAR(*field, expected, tolerance) << #field; \
    } while (false)

#define EXPECT_BEARING_NEAR(field, expected, tolerance)                                  \
    do {                                                                                 \
        ASSERT_TRUE(field.has_value()) << #field;                                        \
        EXPECT_NEAR(bearing_difference_deg(*field, expected), 0.0, tolerance) << #field; \
    } while (false)

/// Own-ship fixes for NMEA 0183 and NMEA 2000 alike, with the UTC date each falls on.
struct FixCase {
    const char* legend;
    n2k::OwnShipFix fix;
    std::int32_t date_yyyymmdd;
};

// Times: 1767225600 is 2026-01-01T00:00:00Z; 1835481599 is 2028-02-29T23:59:59Z, a leap day.
const FixCase fix_cases[] = {
    {"harbour, under way to starboard",
     {1767225600.0 + 3723.5, 51.950539, 4.042421, 90.0, 92.5, 18.0, 17.5, 10.0, 10, 0.9, 15.0},
     20260101},
    {"all zero at the start of a day",
     {1767225600.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4, 1.0, 0.0},
     20260101},
    {"south and west, 359.9 degrees, turning to port",
     {1767225600.0 + 86399.99, -33.856784, -151.215297, 359.9, 359.9, 0.01, 0.01, -700.0, 12, 0.6,
      -3.5},
     20260101},
    {"near the pole and the antimeridian at top speed",
     {1835481599.0, 89.999999, 179.999999, 180.0, 270.0, 102.2, 102.2, 719.9, 24, 0.5, 120.0},
     20280229},
    {"just west of Greenwich, a leap day",
     {1835481599.0 - 43200.25, 60.5, -0.000001, 0.1, 0.1, 5.55, 5.25, -0.1, 7, 2.2, 30.0},
     20280229},
    {"south of the equator, east, slow",
     {1767225600.0 + 31.0 * 86400.0 + 61.25, -0.000001, 0.000001, 45.0, 225.0, 0.5, 0.25, 0.5, 9,
      1.1, 2.0},
     20260201},
};

double seconds_of_day(double unix_time_s) {
    return std::fmod(unix_time_s, 86400.0);
}

codec::Observation parsed(const std::string& sentence) {
    const codec::Result<codec::Observation> r = nmea::parse(sentence);
    EXPECT_TRUE(r) << sentence << ": " << codec::error_name(r.error());
    return r ? *r : codec::Observation{};
}

// NMEA 0183 tolerances are half the last written digit: positions to 0.000001' (under 1e-8°),
// bearings to 0.1°, speeds to 0.01 kn, ROT to 0.1°/min, time to 0.01 s.
constexpr double nmea_position_tolerance_deg = 0.5e-6 / 60.0 + 1e-12;
constexpr double nmea_bearing_tolerance_deg = 0.05 + 1e-9;
constexpr double nmea_speed_tolerance_kn = 0.005 + 1e-9;
constexpr double nmea_rot_tolerance_deg_min = 0.05 + 1e-9;
constexpr double nmea_time_tolerance_s = 0.005 + 1e-6;

TEST(CodecRoundTrip, Nmea0183RmcGgaVtgHdtRotVhw) {
    for (const FixCase& c : fix_cases) {
        SCOPED_TRACE(c.legend);
        const n2k::OwnShipFix& f = c.fix;
        {
            SCOPED_TRACE("RMC");
            const codec::Observation o = parsed(
                nmea::write_rmc(f.unix_time_s, f.lat_deg, f.lon_deg, f.sog_kn, f.cog_deg, "GP"));
            EXPECT_EQ(o.sentence, "RMC");
            EXPECT_EQ(o.talker, "GP");
            EXPECT_FIELD_NEAR(o.lat_deg, f.lat_deg, nmea_position_tolerance_deg);
            EXPECT_FIELD_NEAR(o.lon_deg, f.lon_deg, nmea_position_tolerance_deg);
            EXPECT_FIELD_NEAR(o.sog_kn, f.sog_kn, nmea_speed_tolerance_kn);
            EXPECT_BEARING_NEAR(o.cog_true_deg, f.cog_deg, nmea_bearing_tolerance_deg);
            EXPECT_FIELD_NEAR(o.utc_time_s_of_day, seconds_of_day(f.unix_time_s),
                              nmea_time_tolerance_s);
            EXPECT_EQ(o.utc_date_yyyymmdd, c.date_yyyymmdd);
            EXPECT_TRUE(o.dropped.empty());
        }
        {
            SCOPED_TRACE("GGA");
            const codec::Observation o = parsed(nmea::write_gga(
                f.unix_time_s, f.lat_deg, f.lon_deg, f.satellites, f.hdop, f.altitude_m, "GN"));
            EXPECT_EQ(o.sentence, "GGA");
            EXPECT_FIELD_NEAR(o.lat_deg, f.lat_deg, nmea_position_tolerance_deg);
            EXPECT_FIELD_NEAR(o.lon_deg, f.lon_deg, nmea_position_tolerance_deg);
            EXPECT_FIELD_NEAR(o.utc_time_s_of_day, seconds_of_day(f.unix_time_s),
                              nmea_time_tolerance_s);
            EXPECT_TRUE(o.dropped.empty());
        }
        {
            SCOPED_TRACE("VTG");
            const codec::Observation o = parsed(nmea::write_vtg(f.cog_deg, f.sog_kn, "GP"));
            EXPECT_EQ(o.sentence, "VTG");
            EXPECT_BEARING_NEAR(o.cog_true_deg, f.cog_deg, nmea_bearing_tolerance_deg);
            EXPECT_FIELD_NEAR(o.sog_kn, f.sog_kn, nmea_speed_tolerance_kn);
            EXPECT_TRUE(o.dropped.empty());
        }
        {
            SCOPED_TRACE("HDT");
            const codec::Observation o = parsed(nmea::write_hdt(f.heading_deg, "HE"));
            EXPECT_EQ(o.sentence, "HDT");
            EXPECT_EQ(o.talker, "HE");
            EXPECT_BEARING_NEAR(o.heading_true_deg, f.heading_deg, nmea_bearing_tolerance_deg);
        }
        {
            SCOPED_TRACE("ROT");
            const codec::Observation o = parsed(nmea::write_rot(f.rate_deg_min, "TI"));
            EXPECT_EQ(o.sentence, "ROT");
            EXPECT_FIELD_NEAR(o.rot_deg_per_min, f.rate_deg_min, nmea_rot_tolerance_deg_min);
        }
        {
            SCOPED_TRACE("VHW");
            const codec::Observation o = parsed(nmea::write_vhw(f.heading_deg, f.stw_kn, "VD"));
            EXPECT_EQ(o.sentence, "VHW");
            EXPECT_BEARING_NEAR(o.heading_true_deg, f.heading_deg, nmea_bearing_tolerance_deg);
            EXPECT_FIELD_NEAR(o.stw_kn, f.stw_kn, nmea_speed_tolerance_kn);
        }
    }
}

/// Another vessel as AIS and NMEA 2000's AIS PGNs carry it, with the name and call sign a
/// listener reads back (upper-cased, cut to 20 and 7 characters).
struct VesselCase {
    const char* legend;
    ais::AisPosition position;
    ais::AisStatic statics;
    const char* name_read;
    const char* callsign_read;
};

const VesselCase vessel_cases[] = {
    {"cargo ship in the harbour",
     {244123000, 0, 10.0, 18.0, true, 51.950539, 4.042421, 92.5, 90.0, 5},
     {244123000, "NORTHERN CONCORD", "PDXK", 70, 100, 80, 16, 16},
     "NORTHERN CONCORD",
     "PDXK"},
    {"all zero, moored, heading 0",
     {211000001, 5, 0.0, 0.0, false, 0.0, 0.0, 0.0, 0.0, 0},
     {211000001, "A", "B", 52, 1, 1, 1, 1},
     "A",
     "B"},
    {"south and west, 359.9 degrees, turning hard to port",
     {503999999, 0, -708.0, 0.1, true, -33.856784, -151.215297, 359.9, 359.0, 59},
     {503999999, "SPIRIT OF THE HARBOUR", "VJ1234567", 60, 20, 15, 5, 6},
     "SPIRIT OF THE HARBOU",
     "VJ12345"},
    {"top speed, the largest hull and MMSI",
     {999999999, 8, 708.0, 102.2, true, 89.999999, 179.999999, 180.0, 180.0, 30},
     {999999999, "fast craft", "abc", 40, 511, 511, 63, 63},
     "FAST CRAFT",
     "ABC"},
    {"just west of Greenwich and south of the equator",
     {235000002, 7, 1.0, 5.5, false, -0.000001, -0.000001, 0.1, 1.0, 1},
     {235000002, "TUG 7", "MABC", 52, 10, 20, 3, 4},
     "TUG 7",
     "MABC"},
};

// AIS tolerances: positions to 1/10 000' (half: 8.4e-7°), SOG and COG to 0.1, heading to 1°.
constexpr double ais_position_tolerance_deg = 0.5 / 600000.0 + 1e-12;
constexpr double ais_tenth_tolerance = 0.05 + 1e-9;
constexpr double ais_heading_tolerance_deg = 0.5 + 1e-9;

/// Every sentence through one decoder: the message the last sentence completes.
std::optional<ais::Decoded> decoded(const std::vector<std::string>& sentences) {
    ais::Decoder decoder;
    std::optional<ais::Decoded> out;
    for (const std::string& s : sentences) {
        auto r = decoder.push(s, 0.0);
        EXPECT_TRUE(r) << s << ": " << codec::error_name(r.error());
        if (r && *r) out = std::move(**r);
    }
    EXPECT_EQ(decoder.pending(), 0U);
    return out;
}

codec::Observation observed(const ais::Decoded& d) {
    const codec::Result<codec::Observation> r = ais::to_observation(d);
    EXPECT_TRUE(r) << codec::error_name(r.error());
    return r ? *r : codec::Observation{};
}

void expect_position(const codec::Observation& o, const ais::AisPosition& p) {
    EXPECT_EQ(o.identity, codec::Identity::mmsi);
    EXPECT_EQ(o.mmsi, p.mmsi);
    EXPECT_FIELD_NEAR(o.lat_deg, p.lat_deg, ais_position_tolerance_deg);
    EXPECT_FIELD_NEAR(o.lon_deg, p.lon_deg, ais_position_tolerance_deg);
    EXPECT_FIELD_NEAR(o.sog_kn, p.sog_kn, ais_tenth_tolerance);
    EXPECT_BEARING_NEAR(o.cog_true_deg, p.cog_deg, ais_tenth_tolerance);
    EXPECT_BEARING_NEAR(o.heading_true_deg, p.heading_deg, ais_heading_tolerance_deg);
}

void expect_dimensions(const codec::Observation& o, const ais::AisStatic& s) {
    EXPECT_EQ(o.to_bow_m, s.to_bow_m);
    EXPECT_EQ(o.to_stern_m, s.to_stern_m);
    EXPECT_EQ(o.to_port_m, s.to_port_m);
    EXPECT_EQ(o.to_starboard_m, s.to_starboard_m);
}

TEST(CodecRoundTrip, AisTypes1And18) {
    for (const VesselCase& c : vessel_cases) {
        SCOPED_TRACE(c.legend);
        const ais::AisPosition& p = c.position;
        {
            SCOPED_TRACE("type 1");
            const auto d = decoded({ais::write_ais_type1(p, 'A')});
            ASSERT_TRUE(d);
            EXPECT_EQ(d->channel, 'A');
            const auto* m = std::get_if<ais::PositionReportA>(&d->message);
            ASSERT_NE(m, nullptr);
            EXPECT_EQ(m->header.type, 1);
            EXPECT_EQ(m->nav_status, p.nav_status);
            EXPECT_EQ(m->position_accuracy, p.high_accuracy);
            EXPECT_EQ(m->utc_second, p.utc_second);
            EXPECT_EQ(m->rot_indicator, ais::ais_rot(p.rate_deg_min));
            const codec::Observation o = observed(*d);
            EXPECT_EQ(o.sentence, "VDM:1");
            expect_position(o, p);
            // ROT_AIS keeps 4.733·√|°/min| to the unit: the rate read back is the one that
            // indicator stands for, and within a step of it of the rate given.
            EXPECT_EQ(o.rot_deg_per_min,
                      ais::rot_deg_per_min(static_cast<std::int8_t>(ais::ais_rot(p.rate_deg_min))));
            EXPECT_TRUE(o.dropped.empty());
        }
        {
            SCOPED_TRACE("type 18");
            const auto d = decoded({ais::write_ais_type18(p, 'B')});
            ASSERT_TRUE(d);
            EXPECT_EQ(d->channel, 'B');
            const auto* m = std::get_if<ais::PositionReportB>(&d->message);
            ASSERT_NE(m, nullptr);
            EXPECT_EQ(m->header.type, 18);
            EXPECT_EQ(m->position_accuracy, p.high_accuracy);
            EXPECT_EQ(m->utc_second, p.utc_second);
            EXPECT_TRUE(m->cs_unit);
            const codec::Observation o = observed(*d);
            EXPECT_EQ(o.sentence, "VDM:18");
            expect_position(o, p);
            EXPECT_FALSE(o.rot_deg_per_min);  // type 18 carries no rate of turn
            EXPECT_TRUE(o.dropped.empty());
        }
    }
}

TEST(CodecRoundTrip, AisTypes5And19And24) {
    for (const VesselCase& c : vessel_cases) {
        SCOPED_TRACE(c.legend);
        const ais::AisStatic& s = c.statics;
        {
            SCOPED_TRACE("type 5");
            const auto d = decoded(ais::write_ais_type5(s, 3, 'A'));
            ASSERT_TRUE(d);
            ASSERT_TRUE(std::holds_alternative<ais::StaticVoyageData>(d->message));
            EXPECT_EQ(std::get<ais::StaticVoyageData>(d->message).epfd, 1);  // GPS
            const codec::Observation o = observed(*d);
            EXPECT_EQ(o.sentence, "VDM:5");
            EXPECT_EQ(o.mmsi, s.mmsi);
            EXPECT_EQ(o.name, c.name_read);
            EXPECT_EQ(o.callsign, c.callsign_read);
            EXPECT_EQ(o.ship_type, static_cast<std::uint32_t>(s.ship_type));
            expect_dimensions(o, s);
            EXPECT_FALSE(o.draught_m);  // written as "not available"
        }
        {
            SCOPED_TRACE("type 19");
            const auto d = decoded(ais::write_ais_type19(c.position, s, 4, 'B'));
            ASSERT_TRUE(d);
            const auto* m = std::get_if<ais::ExtendedReportB>(&d->message);
            ASSERT_NE(m, nullptr);
            EXPECT_EQ(m->position_accuracy, c.position.high_accuracy);
            EXPECT_EQ(m->utc_second, c.position.utc_second);
            const codec::Observation o = observed(*d);
            EXPECT_EQ(o.sentence, "VDM:19");
            expect_position(o, c.position);
            EXPECT_EQ(o.name, c.name_read);
            EXPECT_EQ(o.ship_type, static_cast<std::uint32_t>(s.ship_type));
            expect_dimensions(o, s);
            EXPECT_TRUE(o.dropped.empty());
        }
        {
            SCOPED_TRACE("type 24 A");
            const auto d = decoded({ais::write_ais_type24a(s, 'A')});
            ASSERT_TRUE(d);
            ASSERT_TRUE(std::holds_alternative<ais::StaticDataA>(d->message));
            const codec::Observation o = observed(*d);
            EXPECT_EQ(o.sentence, "VDM:24");
            EXPECT_EQ(o.mmsi, s.mmsi);
            EXPECT_EQ(o.name, c.name_read);
        }
        {
            SCOPED_TRACE("type 24 B");
            const auto d = decoded({ais::write_ais_type24b(s, 'B')});
            ASSERT_TRUE(d);
            const auto* m = std::get_if<ais::StaticDataB>(&d->message);
            ASSERT_NE(m, nullptr);
            EXPECT_FALSE(m->mothership_mmsi);
            const codec::Observation o = observed(*d);
            EXPECT_EQ(o.sentence, "VDM:24");
            EXPECT_EQ(o.mmsi, s.mmsi);
            EXPECT_EQ(o.callsign, c.callsign_read);
            EXPECT_EQ(o.ship_type, static_cast<std::uint32_t>(s.ship_type));
            expect_dimensions(o, s);
        }
    }
}

/// The frames through one bus decoder (fast packets put together by its assembler): one
/// observation per PGN, keyed by PGN.
std::map<std::uint32_t, codec::Observation> n2k_observed(const std::vector<n2k::CanFrame>& frames) {
    n2k::Decoder decoder;
    std::map<std::uint32_t, codec::Observation> out;
    for (const n2k::CanFrame& f : frames) {
        const std::uint32_t pgn = n2k::parse_can_id(f.id).pgn;
        auto r = decoder.decode_frame(f, 0.0);
        EXPECT_TRUE(r) << pgn << ": " << codec::error_name(r.error());
        if (r && *r) {
            EXPECT_EQ(out.count(pgn), 0U) << pgn;
            out[pgn] = std::move(**r);
        }
    }
    EXPECT_EQ(decoder.fast_packet_stats().lost(), 0U);
    return out;
}

// NMEA 2000 tolerances, half canboat's resolutions: angles 0.0001 rad, speeds 0.01 m/s, rate
// of turn 3.125e-08 rad/s, 129025's position 1e-07°, 129029's 1e-16°, its time 0.0001 s.
constexpr double n2k_angle_tolerance_deg = 0.5e-4 * deg_per_rad + 1e-9;
constexpr double n2k_speed_tolerance_kn = 0.005 * kn_per_mps + 1e-9;
constexpr double n2k_rot_tolerance_deg_min = 0.5 * 3.125e-8 * deg_per_rad * 60.0 + 1e-9;
constexpr double n2k_rapid_position_tolerance_deg = 0.5e-7 + 1e-12;
constexpr double n2k_gnss_position_tolerance_deg = 1e-9;
constexpr double n2k_time_tolerance_s = 0.5e-4 + 1e-6;

TEST(CodecRoundTrip, N2kOwnShipPgns) {
    for (const FixCase& c : fix_cases) {
        SCOPED_TRACE(c.legend);
        const n2k::OwnShipFix& f = c.fix;
        n2k::N2kWriter writer;
        std::vector<n2k::CanFrame> frames;
        writer.own_ship(f, frames);
        auto seen = n2k_observed(frames);
        ASSERT_EQ(seen.size(), 6U);
        for (auto& [pgn, o] : seen) {
            EXPECT_EQ(o.sentence, std::to_string(pgn));
            EXPECT_EQ(o.can_source, writer.addresses().own_ship) << pgn;
        }
        const codec::Observation& heading = seen[n2k::pgn_vessel_heading];
        EXPECT_BEARING_NEAR(heading.heading_true_deg, f.heading_deg, n2k_angle_tolerance_deg);
        const codec::Observation& rot = seen[n2k::pgn_rate_of_turn];
        EXPECT_FIELD_NEAR(rot.rot_deg_per_min, f.rate_deg_min, n2k_rot_tolerance_deg_min);
        const codec::Observation& speed = seen[n2k::pgn_speed];
        EXPECT_FIELD_NEAR(speed.stw_kn, f.stw_kn, n2k_speed_tolerance_kn);
        const codec::Observation& rapid = seen[n2k::pgn_position_rapid];
        EXPECT_FIELD_NEAR(rapid.lat_deg, f.lat_deg, n2k_rapid_position_tolerance_deg);
        EXPECT_FIELD_NEAR(rapid.lon_deg, f.lon_deg, n2k_rapid_position_tolerance_deg);
        const codec::Observation& cog_sog = seen[n2k::pgn_cog_sog_rapid];
        EXPECT_BEARING_NEAR(cog_sog.cog_true_deg, f.cog_deg, n2k_angle_tolerance_deg);
        EXPECT_FIELD_NEAR(cog_sog.sog_kn, f.sog_kn, n2k_speed_tolerance_kn);
        const codec::Observation& gnss = seen[n2k::pgn_gnss_position];
        EXPECT_FIELD_NEAR(gnss.lat_deg, f.lat_deg, n2k_gnss_position_tolerance_deg);
        EXPECT_FIELD_NEAR(gnss.lon_deg, f.lon_deg, n2k_gnss_position_tolerance_deg);
        EXPECT_FIELD_NEAR(gnss.utc_time_s_of_day, seconds_of_day(f.unix_time_s),
                          n2k_time_tolerance_s);
        EXPECT_EQ(gnss.utc_date_yyyymmdd, c.date_yyyymmdd);
    }
}

// canboat's AIS reference-point fields are 0.1 m: whole metres come back whole.
constexpr double n2k_dimension_tolerance_m = 0.05 + 1e-9;

void expect_n2k_dimensions(const codec::Observation& o, const ais::AisStatic& s) {
    EXPECT_FIELD_NEAR(o.to_bow_m, s.to_bow_m, n2k_dimension_tolerance_m);
    EXPECT_FIELD_NEAR(o.to_stern_m, s.to_stern_m, n2k_dimension_tolerance_m);
    EXPECT_FIELD_NEAR(o.to_port_m, s.to_port_m, n2k_dimension_tolerance_m);
    EXPECT_FIELD_NEAR(o.to_starboard_m, s.to_starboard_m, n2k_dimension_tolerance_m);
}

TEST(CodecRoundTrip, N2kAisPgns) {
    for (const VesselCase& c : vessel_cases) {
        SCOPED_TRACE(c.legend);
        const ais::AisPosition& p = c.position;
        const ais::AisStatic& s = c.statics;
        for (const bool class_a : {true, false}) {
            SCOPED_TRACE(class_a ? "class A" : "class B");
            n2k::N2kWriter writer;
            std::vector<n2k::CanFrame> frames;
            writer.ais_position(p, class_a, frames);
            writer.ais_static(s, class_a, frames);
            auto seen = n2k_observed(frames);
            ASSERT_EQ(seen.size(), class_a ? 2U : 3U);
            for (auto& [pgn, o] : seen) {
                EXPECT_EQ(o.identity, codec::Identity::mmsi) << pgn;
                EXPECT_EQ(o.mmsi, p.mmsi) << pgn;
                EXPECT_EQ(o.can_source, writer.addresses().ais) << pgn;
            }
            const codec::Observation& position =
                seen[class_a ? n2k::pgn_ais_class_a_position : n2k::pgn_ais_class_b_position];
            EXPECT_FIELD_NEAR(position.lat_deg, p.lat_deg, n2k_rapid_position_tolerance_deg);
            EXPECT_FIELD_NEAR(position.lon_deg, p.lon_deg, n2k_rapid_position_tolerance_deg);
            EXPECT_FIELD_NEAR(position.sog_kn, p.sog_kn, n2k_speed_tolerance_kn);
            EXPECT_BEARING_NEAR(position.cog_true_deg, p.cog_deg, n2k_angle_tolerance_deg);
            EXPECT_BEARING_NEAR(position.heading_true_deg, p.heading_deg, n2k_angle_tolerance_deg);
            if (class_a) {
                const codec::Observation& statics = seen[n2k::pgn_ais_class_a_static];
                EXPECT_EQ(statics.name, c.name_read);
                EXPECT_EQ(statics.callsign, c.callsign_read);
                EXPECT_EQ(statics.ship_type, static_cast<std::uint32_t>(s.ship_type));
                expect_n2k_dimensions(statics, s);
            } else {
                EXPECT_EQ(seen[n2k::pgn_ais_class_b_static_a].name, c.name_read);
                const codec::Observation& b = seen[n2k::pgn_ais_class_b_static_b];
                EXPECT_EQ(b.callsign, c.callsign_read);
                EXPECT_EQ(b.ship_type, static_cast<std::uint32_t>(s.ship_type));
                expect_n2k_dimensions(b, s);
            }
        }
    }
}

}  // namespace
