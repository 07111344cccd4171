// The NMEA 2000 writers, read back with the project's decoder (codec::n2k): every PGN for known
// vessel states, payload lengths and reserved bits as canboat's database has them, fast-packet
// splitting (frames, counters, padding) and the writer's SID and sequence counters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "codec/n2k.hpp"
#include "codec/n2k_writer.hpp"
#include "codec/nmea0183_writer.hpp"

namespace ais = wake::codec::ais;
namespace codec = wake::codec;
namespace n2k = wake::codec::n2k;

namespace {

/// 2026-01-01T00:00:00Z.
constexpr double start_unix_s = 1767225600.0;

constexpr double deg_per_rad = 180.0 / std::numbers::pi;
// Half a step of each field, in the units the observation carries.
constexpr double angle_tolerance_deg = 0.5e-4 * deg_per_rad;
constexpr double speed_tolerance_kn = 0.005 * 3600.0 / 1852.0;

/// What the codec makes of one payload of `pgn` from `source`.
codec::Result<codec::Observation> decode(std::uint32_t pgn,
                                         const std::vector<std::uint8_t>& payload,
                                         std::vector<n2k::Field>* fields = nullptr) {
    n2k::CanId id;
    id.priority = n2k::n2k_default_priority(pgn);
    id.pgn = pgn;
    id.source = 1;
    return n2k::decode_pgn(id, payload, fields);
}

/// The difference of two bearings, in (−180°, 180°].
double bearing_difference_deg(double a, double b) {
    double d = std::fmod(a - b, 360.0);
    if (d > 180.0) d -= 360.0;
    if (d <= -180.0) d += 360.0;
    return d;
}

const n2k::Field* find_field(const std::vector<n2k::Field>& fields, std::string_view name) {
    for (const n2k::Field& f : fields) {
        if (f.name == name) return &f;
    }
    return nullptr;
}

}  // namespace

TEST(N2kWriter, KnownPayloadBytes) {
    struct Case {
        const char* legend;
        std::vector<std::uint8_t> ours;
        std::vector<std::uint8_t> expected;
    };
    const Case cases[] = {
        // 90° = 1.5708 rad = 15708 × 0.0001 (0x3D5C); deviation and variation 0x7FFF; reference
        // True (0) under six reserved ones.
        {"127250 heading east",
         n2k::encode_vessel_heading(7, 90.0),
         {0x07, 0x5C, 0x3D, 0xFF, 0x7F, 0xFF, 0x7F, 0xFC}},
        // 51.950539° = 519505390 × 1e-07 (0x1EF705EE), 4.042421° = 40424210 (0x0268D312).
        {"129025 harbour",
         n2k::encode_position_rapid(51.950539, 4.042421),
         {0xEE, 0x05, 0xF7, 0x1E, 0x12, 0xD3, 0x68, 0x02}},
        // 10 °/min = 0.00290888 rad/s = 93084 × 3.125e-08 (0x00016B9C), then 24 reserved ones.
        {"127251 10 deg/min to starboard",
         n2k::encode_rate_of_turn(0, 10.0),
         {0x00, 0x9C, 0x6B, 0x01, 0x00, 0xFF, 0xFF, 0xFF}},
        // −10 °/min: the two's complement, 0xFFFE9464.
        {"127251 10 deg/min to port",
         n2k::encode_rate_of_turn(0, -10.0),
         {0x00, 0x64, 0x94, 0xFE, 0xFF, 0xFF, 0xFF, 0xFF}},
        // 18 kn = 9.26 m/s = 926 (0x039E) through the water; over the ground not available
        // (0xFFFF); Doppler (2); direction not available (0xF) and 12 reserved ones.
        {"128259 18 kn",
         n2k::encode_speed(3, 18.0),
         {0x03, 0x9E, 0x03, 0xFF, 0xFF, 0x02, 0xFF, 0xFF}},
        // True (0) under six reserved ones; 180° = 31416 (0x7AB8); 0 m/s; 16 reserved ones.
        {"129026 south, stopped",
         n2k::encode_cog_sog_rapid(252, 180.0, 0.0),
         {0xFC, 0xFC, 0xB8, 0x7A, 0x00, 0x00, 0xFF, 0xFF}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(c.ours, c.expected);
    }
}

TEST(N2kWriter, OwnShipPgnsRoundTrip) {
    struct Case {
        const char* legend;
        n2k::OwnShipFix fix;
        double expected_heading_deg;
        std::int32_t expected_date;
        double expected_time_s;
    };
    const double start = start_unix_s;
    const Case cases[] = {
        {"harbour, straight",
         {start, 51.950539, 4.042421, 90.0, 90.0, 18.0, 18.0, 0.0, 10, 0.9, 15.0},
         90.0,
         20260101,
         0.0},
        {"south-west, turning hard to port, the last tick of the day",
         {start + 86399.99996, -33.8567844, -151.2152967, 359.96, 200.0, 7.25, 7.0, -180.0, 4, 2.5,
          -12.5},
         359.96,
         20260102,  // 0.00004 s before midnight is 0.0000 of the next day at 0.0001 s
         0.0},
        {"a hair under north rounds to north",
         {start + 3723.5, 0.0, 0.0, 359.999, 0.0001, 0.0, 0.0, 0.0, 12, 0.6, 0.0},
         0.0,
         20260101,
         3723.5},
        {"near the pole and the date line, fast, turning hard to starboard",
         {start + 43200.25, 89.9999999, 179.9999999, 181.5, 181.0, 50.0, 48.0, 720.0, 30, 0.5,
          8848.0},
         181.5,
         20260101,
         43200.25},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const n2k::OwnShipFix& f = c.fix;
        {
            SCOPED_TRACE("127250");
            const auto o =
                decode(n2k::pgn_vessel_heading, n2k::encode_vessel_heading(5, f.heading_deg));
            ASSERT_TRUE(o) << codec::error_name(o.error());
            ASSERT_TRUE(o->heading_true_deg);
            EXPECT_NEAR(bearing_difference_deg(*o->heading_true_deg, c.expected_heading_deg), 0.0,
                        angle_tolerance_deg);
            EXPECT_FALSE(o->heading_magnetic_deg);
            EXPECT_FALSE(o->magnetic_variation_deg);
            EXPECT_EQ(o->identity, codec::Identity::own_ship);
        }
        {
            SCOPED_TRACE("127251");
            const auto o =
                decode(n2k::pgn_rate_of_turn, n2k::encode_rate_of_turn(5, f.rate_deg_min));
            ASSERT_TRUE(o) << codec::error_name(o.error());
            ASSERT_TRUE(o->rot_deg_per_min);
            EXPECT_NEAR(*o->rot_deg_per_min, f.rate_deg_min, 3.125e-08 * deg_per_rad * 60.0);
        }
        {
            SCOPED_TRACE("128259");
            const auto o = decode(n2k::pgn_speed, n2k::encode_speed(5, f.stw_kn));
            ASSERT_TRUE(o) << codec::error_name(o.error());
            ASSERT_TRUE(o->stw_kn);
            EXPECT_NEAR(*o->stw_kn, f.stw_kn, speed_tolerance_kn);
            EXPECT_FALSE(o->sog_kn);  // the log's ground speed is not available
        }
        {
            SCOPED_TRACE("129025");
            const auto o =
                decode(n2k::pgn_position_rapid, n2k::encode_position_rapid(f.lat_deg, f.lon_deg));
            ASSERT_TRUE(o) << codec::error_name(o.error());
            ASSERT_TRUE(o->lat_deg && o->lon_deg);
            EXPECT_NEAR(*o->lat_deg, f.lat_deg, 0.5e-07);
            EXPECT_NEAR(*o->lon_deg, f.lon_deg, 0.5e-07);
        }
        {
            SCOPED_TRACE("129026");
            const auto o =
                decode(n2k::pgn_cog_sog_rapid, n2k::encode_cog_sog_rapid(5, f.cog_deg, f.sog_kn));
            ASSERT_TRUE(o) << codec::error_name(o.error());
            ASSERT_TRUE(o->cog_true_deg && o->sog_kn);
            EXPECT_NEAR(bearing_difference_deg(*o->cog_true_deg, f.cog_deg), 0.0,
                        angle_tolerance_deg);
            EXPECT_NEAR(*o->sog_kn, f.sog_kn, speed_tolerance_kn);
        }
        {
            SCOPED_TRACE("129029");
            std::vector<n2k::Field> fields;
            const std::vector<std::uint8_t> payload = n2k::encode_gnss_position(5, f);
            EXPECT_EQ(payload.size(), 43U);
            const auto o = decode(n2k::pgn_gnss_position, payload, &fields);
            ASSERT_TRUE(o) << codec::error_name(o.error());
            ASSERT_TRUE(o->lat_deg && o->lon_deg);
            EXPECT_NEAR(*o->lat_deg, f.lat_deg, 1e-12);
            EXPECT_NEAR(*o->lon_deg, f.lon_deg, 1e-12);
            EXPECT_EQ(o->utc_date_yyyymmdd, c.expected_date);
            ASSERT_TRUE(o->utc_time_s_of_day);
            EXPECT_NEAR(*o->utc_time_s_of_day, c.expected_time_s, 0.5e-4);
            const n2k::Field* altitude = find_field(fields, "Altitude");
            ASSERT_NE(altitude, nullptr);
            EXPECT_NEAR(std::get<double>(altitude->value), f.altitude_m, 0.5e-6);
            const n2k::Field* method = find_field(fields, "Method");
            ASSERT_NE(method, nullptr);
            EXPECT_EQ(std::get<std::uint64_t>(method->value), 1U);  // GNSS fix
            // The payload's own fields the codec does not keep.
            EXPECT_EQ(payload[33], f.satellites);  // Number of SVs 264/8
            EXPECT_EQ(payload[34] | payload[35] << 8, std::lround(f.hdop * 100.0));  // HDOP 272/16
            EXPECT_EQ(payload[42], 0U);  // no reference stations
        }
    }
}

TEST(N2kWriter, AisPositionReportsRoundTrip) {
    struct Case {
        const char* legend;
        ais::AisPosition p;
    };
    const Case cases[] = {
        {"harbour, straight", {244123000, 0, 0.0, 18.0, true, 51.950539, 4.042421, 90.0, 90.0, 5}},
        {"south-west, turning to port",
         {503000001, 0, -180.0, 7.25, true, -33.8567844, -151.2152967, 359.96, 359.6, 59}},
        {"turning hard to starboard past the field",
         {211000002, 0, 5000.0, 0.0, false, 0.0, 0.0, 0.04, 0.4, 0}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        for (const bool class_a : {true, false}) {
            SCOPED_TRACE(class_a ? "129038" : "129039");
            const std::vector<std::uint8_t> payload =
                class_a ? n2k::encode_ais_class_a_position(c.p, 1, 9)
                        : n2k::encode_ais_class_b_position(c.p, 1, 9);
            EXPECT_EQ(payload.size(), class_a ? 28U : 27U);
            const auto o = decode(
                class_a ? n2k::pgn_ais_class_a_position : n2k::pgn_ais_class_b_position, payload);
            ASSERT_TRUE(o) << codec::error_name(o.error());
            EXPECT_EQ(o->identity, codec::Identity::mmsi);
            EXPECT_EQ(o->mmsi, c.p.mmsi);
            ASSERT_TRUE(o->lat_deg && o->lon_deg && o->cog_true_deg && o->sog_kn &&
                        o->heading_true_deg);
            EXPECT_NEAR(*o->lat_deg, c.p.lat_deg, 0.5e-07);
            EXPECT_NEAR(*o->lon_deg, c.p.lon_deg, 0.5e-07);
            EXPECT_NEAR(bearing_difference_deg(*o->cog_true_deg, c.p.cog_deg), 0.0,
                        angle_tolerance_deg);
            EXPECT_NEAR(*o->sog_kn, c.p.sog_kn, speed_tolerance_kn);
            EXPECT_NEAR(bearing_difference_deg(*o->heading_true_deg, c.p.heading_deg), 0.0,
                        angle_tolerance_deg);
            if (class_a) {
                ASSERT_TRUE(o->rot_deg_per_min);
                // The field ends at 32764 × 3.125e-05 rad/s = 3519.5 °/min.
                const double expected =
                    std::min(c.p.rate_deg_min, 32764 * 3.125e-05 * deg_per_rad * 60.0);
                EXPECT_NEAR(*o->rot_deg_per_min, expected, 3.125e-05 * deg_per_rad * 60.0 / 2.0);
            } else {
                EXPECT_FALSE(o->rot_deg_per_min);  // class B reports none
            }
            EXPECT_EQ(payload[13] >> 2, c.p.utc_second);  // Time Stamp 106/6
            EXPECT_EQ(payload[20] >> 3, 1);               // AIS Transceiver information 163/5
            EXPECT_EQ(payload.back(), 9U);                // Sequence ID
        }
    }
}

TEST(N2kWriter, AisStaticDataRoundTrip) {
    struct Case {
        const char* legend;
        ais::AisStatic s;
        const char* expected_name;
    };
    const Case cases[] = {
        {"container ship",
         {244123000, "NORTHERN CONCORD", "WK23000", 70, 100, 100, 16, 16},
         "NORTHERN CONCORD"},
        {"lower case, off-centre antenna",
         {244789000, "smit hunter", "pd1234", 52, 10, 20, 3, 7},
         "SMIT HUNTER"},
        {"name longer than 20",
         {244456000, "A NAME THAT IS FAR TOO LONG", "WK56000", 60, 30, 30, 7, 7},
         "A NAME THAT IS FAR T"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        std::string callsign = c.s.callsign;
        for (char& ch : callsign) {
            ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
        }
        // What each PGN carries: 129794 all of it, 129809 the name, 129810 the rest.
        struct Pgn {
            std::uint32_t pgn;
            std::vector<std::uint8_t> payload;
            std::size_t length;  // canboat.json "Length"
            bool name;
            bool callsign_type_hull;
        };
        const Pgn pgns[] = {
            {n2k::pgn_ais_class_a_static, n2k::encode_ais_class_a_static(c.s, 0, 4), 76, true,
             true},
            {n2k::pgn_ais_class_b_static_a, n2k::encode_ais_class_b_static_a(c.s, 0, 4), 27, true,
             false},
            {n2k::pgn_ais_class_b_static_b, n2k::encode_ais_class_b_static_b(c.s, 0, 4), 35, false,
             true},
        };
        for (const Pgn& p : pgns) {
            SCOPED_TRACE(p.pgn);
            EXPECT_EQ(p.payload.size(), p.length);
            const auto o = decode(p.pgn, p.payload);
            ASSERT_TRUE(o) << codec::error_name(o.error());
            EXPECT_EQ(o->identity, codec::Identity::mmsi);
            EXPECT_EQ(o->mmsi, c.s.mmsi);
            EXPECT_EQ(o->name, p.name ? std::optional<std::string>{c.expected_name} : std::nullopt);
            if (!p.callsign_type_hull) continue;
            EXPECT_EQ(o->callsign, std::optional<std::string>{callsign});
            EXPECT_EQ(o->ship_type,
                      std::optional<std::uint32_t>{static_cast<std::uint32_t>(c.s.ship_type)});
            ASSERT_TRUE(o->to_bow_m && o->to_stern_m && o->to_port_m && o->to_starboard_m);
            EXPECT_DOUBLE_EQ(*o->to_bow_m, c.s.to_bow_m);
            EXPECT_DOUBLE_EQ(*o->to_stern_m, c.s.to_stern_m);
            EXPECT_DOUBLE_EQ(*o->to_port_m, c.s.to_port_m);
            EXPECT_DOUBLE_EQ(*o->to_starboard_m, c.s.to_starboard_m);
            EXPECT_FALSE(o->draught_m);        // not available, as message 5's
            EXPECT_FALSE(o->mothership_mmsi);  // no auxiliary craft
        }
    }
}

TEST(N2kWriter, ReservedBitsAreOnesAndSpareBitsZeros) {
    struct Case {
        const char* legend;
        std::vector<std::uint8_t> payload;
        std::size_t byte;
        std::uint8_t mask;      // the bits of that byte that are reserved or spare
        std::uint8_t expected;  // their value
    };
    ais::AisPosition p{244123000, 0, 0.0, 18.0, true, 51.950539, 4.042421, 90.0, 90.0, 5};
    ais::AisStatic s{244123000, "NORTHERN CONCORD", "WK23000", 70, 100, 100, 16, 16};
    const Case cases[] = {
        {"127250 Reserved 58/6", n2k::encode_vessel_heading(0, 0.0), 7, 0xFC, 0xFC},
        {"127251 Reserved 40/24", n2k::encode_rate_of_turn(0, 0.0), 7, 0xFF, 0xFF},
        {"128259 Reserved 52/12", n2k::encode_speed(0, 0.0), 6, 0xF0, 0xF0},
        {"129026 Reserved 10/6", n2k::encode_cog_sog_rapid(0, 0.0, 0.0), 1, 0xFC, 0xFC},
        {"129026 Reserved 48/16", n2k::encode_cog_sog_rapid(0, 0.0, 0.0), 6, 0xFF, 0xFF},
        {"129038 Reserved 206/2", n2k::encode_ais_class_a_position(p, 0, 0), 25, 0xC0, 0xC0},
        {"129038 Spare 208/3, Reserved 211/5", n2k::encode_ais_class_a_position(p, 0, 0), 26, 0xFF,
         0xF8},
        {"129039 Regional Application 184/8 spare", n2k::encode_ais_class_b_position(p, 0, 0), 23,
         0xFF, 0x00},
        {"129039 Reserved 201/7", n2k::encode_ais_class_b_position(p, 0, 0), 25, 0xFE, 0xFE},
        {"129794 Reserved 591/1", n2k::encode_ais_class_a_static(s, 0, 0), 73, 0x80, 0x80},
        {"129794 Reserved 597/3", n2k::encode_ais_class_a_static(s, 0, 0), 74, 0xE0, 0xE0},
        {"129809 Reserved 205/3", n2k::encode_ais_class_b_static_a(s, 0, 0), 25, 0xE0, 0xE0},
        {"129810 Reserved 256/2, Spare 258/2", n2k::encode_ais_class_b_static_b(s, 0, 0), 32, 0x0F,
         0x03},
        {"129810 Reserved 269/3", n2k::encode_ais_class_b_static_b(s, 0, 0), 33, 0xE0, 0xE0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        ASSERT_LT(c.byte, c.payload.size());
        EXPECT_EQ(c.payload[c.byte] & c.mask, c.expected);
    }
}

TEST(N2kWriter, FastPacketsSplitIntoCountedPaddedFrames) {
    struct Case {
        const char* legend;
        std::size_t length;
        std::size_t frames;
    };
    constexpr Case cases[] = {
        {"fits the first frame", 6, 1},
        {"one byte more", 7, 2},
        {"fills two frames", 13, 2},
        {"one byte into a third", 14, 3},
        {"129029 without reference stations", 43, 7},
        {"129794", 76, 11},
        {"the most a fast packet holds", 223, 32},
    };
    std::uint8_t sequence = 0;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        std::vector<std::uint8_t> payload(c.length);
        for (std::size_t i = 0; i < c.length; ++i) payload[i] = static_cast<std::uint8_t>(i % 200);
        sequence = static_cast<std::uint8_t>((sequence + 3) % 8);
        const std::uint32_t id = n2k::make_can_id({3, n2k::pgn_gnss_position, 1, 255});
        const std::vector<n2k::CanFrame> frames = n2k::fast_packet_frames(id, payload, sequence);
        ASSERT_EQ(frames.size(), c.frames);
        std::size_t at = 0;
        for (std::size_t k = 0; k < frames.size(); ++k) {
            SCOPED_TRACE(k);
            const n2k::CanFrame& f = frames[k];
            EXPECT_EQ(f.id, id);
            EXPECT_TRUE(f.extended);
            EXPECT_EQ(f.length, 8U);  // every frame full length, the last padded
            EXPECT_EQ(f.data[0] >> 5, sequence);
            EXPECT_EQ(f.data[0] & 0x1F, static_cast<int>(k));
            std::size_t slot = 1;
            if (k == 0) {
                EXPECT_EQ(f.data[slot++], c.length);
            }
            for (; slot < 8; ++slot, ++at) {
                EXPECT_EQ(f.data[slot], at < c.length ? payload[at] : 0xFF) << "slot " << slot;
            }
        }
        // The codec's assembler puts them back together.
        n2k::FastPacketAssembler assembler;
        std::optional<std::vector<std::uint8_t>> whole;
        for (const n2k::CanFrame& f : frames) {
            const auto r = assembler.add(n2k::parse_can_id(f.id), {f.data.data(), f.length}, 0.0);
            ASSERT_TRUE(r) << codec::error_name(r.error());
            if (*r) whole.emplace((*r)->begin(), (*r)->end());
        }
        EXPECT_EQ(whole, std::optional<std::vector<std::uint8_t>>{payload});
    }
}

TEST(N2kWriter, WriterCountsSidsAndSequencesAndAddressesFrames) {
    n2k::N2kWriter w{{7, 43}};
    const n2k::OwnShipFix fix{start_unix_s, 51.95, 4.05, 90.0, 90.0, 18.0,
                              18.0,         0.0,   10,   0.9,  15.0};
    const ais::AisPosition p{244123000, 0, 0.0, 18.0, true, 51.950539, 4.042421, 90.0, 90.0, 5};
    std::vector<std::uint8_t> gnss_sequences;
    std::vector<std::uint8_t> ais_sequences;
    for (int cycle = 0; cycle < 10; ++cycle) {
        SCOPED_TRACE(cycle);
        std::vector<n2k::CanFrame> frames;
        w.own_ship(fix, frames);
        w.ais_position(p, true, frames);  // two vessels: two packets of one PGN per cycle
        w.ais_position(p, true, frames);
        ASSERT_EQ(frames.size(), 5U + 7U + 5U + 5U);  // 129029: 43 bytes; 129038: 28
        for (const n2k::CanFrame& f : frames) {
            const n2k::CanId id = n2k::parse_can_id(f.id);
            SCOPED_TRACE(id.pgn);
            EXPECT_EQ(id.priority, n2k::n2k_default_priority(id.pgn));
            EXPECT_EQ(id.destination, 255U);
            EXPECT_EQ(id.source, id.pgn == n2k::pgn_ais_class_a_position ? 43U : 7U);
            // The cycle's SID leads every own-ship PGN that has one (all but 129025).
            if (!n2k::is_fast_packet(id.pgn) && id.pgn != n2k::pgn_position_rapid) {
                EXPECT_EQ(f.data[0], cycle);
            }
            if ((f.data[0] & 0x1F) != 0 || !n2k::is_fast_packet(id.pgn)) continue;
            const bool gnss = id.pgn == n2k::pgn_gnss_position;
            (gnss ? gnss_sequences : ais_sequences)
                .push_back(static_cast<std::uint8_t>(f.data[0] >> 5));
            if (gnss) {
                EXPECT_EQ(f.data[2], cycle) << "129029's SID, its first byte";
            }
        }
        w.next_cycle();
    }
    // Per PGN and sender, one more per packet, 0..7 round.
    EXPECT_EQ(gnss_sequences, (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 0, 1}));
    EXPECT_EQ(ais_sequences, (std::vector<std::uint8_t>{0, 1, 2, 3, 4, 5, 6, 7, 0, 1,
                                                        2, 3, 4, 5, 6, 7, 0, 1, 2, 3}));

    // Another sender's packets of the same PGN count on their own.
    std::vector<n2k::CanFrame> other;
    w.append(n2k::pgn_gnss_position, 9, n2k::encode_gnss_position(0, fix), other);
    ASSERT_FALSE(other.empty());
    EXPECT_EQ(other.front().data[0], 0x00);

    // SID: 0..252, then 0 again.
    n2k::N2kWriter sids;
    for (int k = 0; k < 252; ++k) sids.next_cycle();
    EXPECT_EQ(sids.sid(), 252U);
    sids.next_cycle();
    EXPECT_EQ(sids.sid(), 0U);
}
