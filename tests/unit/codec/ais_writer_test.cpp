// The AIS writers, decoded with the tests' own 6-bit unpacker: a published message 1 vector
// field by field, round trips of every field the simulator sets, the ROT law, and message 5's
// two-fragment structure.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "codec/ais_writer.hpp"
#include "codec/framing.hpp"
#include "codec/nmea0183_writer.hpp"
#include "sentence_reader.hpp"

namespace ais = wake::codec::ais;
namespace nmea = wake::codec::nmea;
namespace rd = wake::testing::sentence;

namespace {

void expect_sentence_ok(const std::string& s) {
    EXPECT_TRUE(rd::checksum_ok(s)) << s;
    EXPECT_LE(s.size(), nmea::standard_sentence_length) << s;
}

rd::Payload payload_of(const std::string& sentence) {
    return rd::payload_of(std::vector<std::string>{sentence});
}

}  // namespace

TEST(AisWriter, KnownType1VectorFieldByField) {
    // gpsd test/sample.aivdm, first message 1 (from Kurt Schwehr, checked with noaadata).
    const std::string known = "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A\r\n";
    ASSERT_TRUE(rd::checksum_ok(known));
    const rd::Payload k = payload_of(known);
    ASSERT_EQ(k.size(), 168U);
    // The independent reader agrees with the published decode.
    EXPECT_EQ(k.u(0, 6), 1U);
    EXPECT_EQ(k.u(8, 30), 371798000U);
    EXPECT_EQ(k.u(50, 10), 123U);  // 12.3 kn
    EXPECT_NEAR(static_cast<double>(k.s(61, 28)) / 600000.0, -123.395383, 1e-6);
    EXPECT_NEAR(static_cast<double>(k.s(89, 27)) / 600000.0, 48.381633, 1e-6);
    EXPECT_EQ(k.u(116, 12), 2240U);
    EXPECT_EQ(k.u(128, 9), 215U);
    EXPECT_EQ(k.u(137, 6), 33U);

    ais::AisPosition p;
    p.mmsi = 371798000;
    p.sog_kn = 12.3;
    p.lon_deg = -123.395383;
    p.lat_deg = 48.381633;
    p.cog_deg = 224.0;
    p.heading_deg = 215.0;
    p.utc_second = 33;
    const std::string ours = ais::write_ais_type1(p, 'A');
    expect_sentence_ok(ours);
    const rd::Payload o = payload_of(ours);
    ASSERT_EQ(o.size(), 168U);
    struct Field {
        const char* legend;
        std::size_t start;
        std::size_t width;
    };
    // ROT (the vector has −127, "no turn indicator") and the radio state differ by design.
    constexpr Field fields[] = {
        {"message id", 0, 6},           {"repeat", 6, 2},       {"MMSI", 8, 30},
        {"navigational status", 38, 4}, {"SOG", 50, 10},        {"position accuracy", 60, 1},
        {"longitude", 61, 28},          {"latitude", 89, 27},   {"COG", 116, 12},
        {"true heading", 128, 9},       {"time stamp", 137, 6}, {"manoeuvre", 143, 2},
    };
    for (const Field& f : fields) {
        SCOPED_TRACE(f.legend);
        EXPECT_EQ(o.u(f.start, f.width), k.u(f.start, f.width));
    }
    EXPECT_EQ(rd::fields_of(ours).at(6), "0");  // 168 bits: 28 characters, no fill
}

TEST(AisWriter, Type1FieldsRoundTrip) {
    struct Fields {
        std::int64_t rot;
        std::uint64_t sog;
        std::uint64_t cog;
        std::uint64_t heading;
    };
    struct Case {
        const char* legend;
        ais::AisPosition p;
        Fields expected;
    };
    const Case cases[] = {
        {"harbour, straight",
         {244123000, 0, 0.0, 18.0, true, 51.950539, 4.042421, 90.0, 90.0, 5},
         {0, 180, 900, 90}},
        {"south-west, turning to port",
         {503000001, 0, -180.0, 7.25, true, -33.8567844, -151.2152967, 359.96, 359.6, 59},
         {-63, 73, 0, 0}},
        {"beyond the SOG field",
         {211000002, 0, 10.0, 150.0, true, 0.0, 0.0, 0.04, 0.4, 0},
         {15, 1022, 0, 0}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string s = ais::write_ais_type1(c.p, 'B');
        expect_sentence_ok(s);
        EXPECT_EQ(rd::fields_of(s).at(4), "B");
        const rd::Payload d = payload_of(s);
        EXPECT_EQ(d.u(0, 6), 1U);
        EXPECT_EQ(d.u(8, 30), c.p.mmsi);
        EXPECT_EQ(d.u(38, 4), 0U);
        EXPECT_EQ(d.s(42, 8), c.expected.rot);
        EXPECT_EQ(d.u(50, 10), c.expected.sog);
        EXPECT_EQ(d.u(60, 1), 1U);
        EXPECT_NEAR(static_cast<double>(d.s(61, 28)) / 600000.0, c.p.lon_deg, 1e-6);
        EXPECT_NEAR(static_cast<double>(d.s(89, 27)) / 600000.0, c.p.lat_deg, 1e-6);
        EXPECT_EQ(d.u(116, 12), c.expected.cog);
        EXPECT_EQ(d.u(128, 9), c.expected.heading);
        EXPECT_EQ(d.u(137, 6), static_cast<std::uint64_t>(c.p.utc_second));
    }
}

TEST(AisWriter, RotFollowsTheSquareRootLaw) {
    struct Case {
        const char* legend;
        double deg_min;
        int expected;
    };
    constexpr Case cases[] = {
        {"straight", 0.0, 0},
        {"too slow to show", 0.01, 0},  // 4.733·0.1 = 0.47
        {"1 °/min", 1.0, 5},            // 4.733
        {"1 °/min to port", -1.0, -5},
        {"10 °/min", 10.0, 15},                   // 14.97
        {"3 °/s", 180.0, 63},                     // 63.4999
        {"at the top of the scale", 708.0, 126},  // 125.94
        {"past the top", 720.0, 126},             // 127.0, clamped
        {"far past, to port", -5000.0, -126},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(ais::ais_rot(c.deg_min), c.expected);
    }
}

TEST(AisWriter, Type5SpansTwoFragmentsWithOneSequenceId) {
    ais::AisStatic s;
    s.mmsi = 244123000;
    s.name = "Northern Concord";
    s.callsign = "WK23000";
    s.ship_type = 70;
    s.to_bow_m = 100;
    s.to_stern_m = 100;
    s.to_port_m = 16;
    s.to_starboard_m = 16;
    const std::vector<std::string> fragments = ais::write_ais_type5(s, 7, 'A');
    ASSERT_EQ(fragments.size(), 2U);
    for (std::size_t i = 0; i < fragments.size(); ++i) {
        SCOPED_TRACE(i);
        expect_sentence_ok(fragments[i]);
        const std::vector<std::string> f = rd::fields_of(fragments[i]);
        ASSERT_EQ(f.size(), 7U);
        EXPECT_EQ(f[0], "AIVDM");
        EXPECT_EQ(f[1], "2");
        EXPECT_EQ(f[2], std::to_string(i + 1));
        EXPECT_EQ(f[3], "7");
        EXPECT_EQ(f[4], "A");
    }
    EXPECT_EQ(rd::fields_of(fragments[0]).at(6), "0");  // only the last may have fill bits
    EXPECT_EQ(rd::fields_of(fragments[1]).at(6), "2");  // 424 bits = 71 characters − 2

    const rd::Payload d = rd::payload_of(fragments);
    ASSERT_EQ(d.size(), 424U);
    EXPECT_EQ(d.u(0, 6), 5U);
    EXPECT_EQ(d.u(8, 30), 244123000U);
    EXPECT_EQ(d.text(70, 7), "WK23000");
    EXPECT_EQ(d.text(112, 20), "NORTHERN CONCORD");
    EXPECT_EQ(d.u(232, 8), 70U);
    EXPECT_EQ(d.u(240, 9), 100U);  // A: to bow
    EXPECT_EQ(d.u(249, 9), 100U);  // B: to stern
    EXPECT_EQ(d.u(258, 6), 16U);   // C: to port
    EXPECT_EQ(d.u(264, 6), 16U);   // D: to starboard
    EXPECT_EQ(d.u(270, 4), 1U);    // GPS
    EXPECT_EQ(d.u(283, 5), 24U);   // ETA hour not available
    EXPECT_EQ(d.u(288, 6), 60U);   // ETA minute not available
}

TEST(AisWriter, TextIsUpperCasedPaddedAndCut) {
    struct Case {
        const char* legend;
        const char* name;
        const char* expected;
    };
    constexpr Case cases[] = {
        {"lower case", "smit hunter", "SMIT HUNTER"},
        {"longer than 20", "A NAME THAT IS FAR TOO LONG", "A NAME THAT IS FAR T"},
        {"outside the 6-bit set", "caf\x7f", "CAF?"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        ais::AisStatic s;
        s.mmsi = 244789000;
        s.name = c.name;
        const rd::Payload d = rd::payload_of(ais::write_ais_type5(s, 0, 'A'));
        EXPECT_EQ(d.text(112, 20), c.expected);
    }
}

TEST(AisWriter, ClassBMessages18And24) {
    ais::AisPosition p;
    p.mmsi = 244789000;
    p.sog_kn = 8.0;
    p.lat_deg = 51.950297;
    p.lon_deg = 4.050481;
    p.cog_deg = 45.0;
    p.heading_deg = 45.0;
    p.utc_second = 12;
    const std::string m18 = ais::write_ais_type18(p, 'A');
    expect_sentence_ok(m18);
    const rd::Payload d18 = payload_of(m18);
    ASSERT_EQ(d18.size(), 168U);
    EXPECT_EQ(d18.u(0, 6), 18U);
    EXPECT_EQ(d18.u(8, 30), 244789000U);
    EXPECT_EQ(d18.u(46, 10), 80U);
    EXPECT_NEAR(static_cast<double>(d18.s(57, 28)) / 600000.0, p.lon_deg, 1e-6);
    EXPECT_NEAR(static_cast<double>(d18.s(85, 27)) / 600000.0, p.lat_deg, 1e-6);
    EXPECT_EQ(d18.u(112, 12), 450U);
    EXPECT_EQ(d18.u(124, 9), 45U);
    EXPECT_EQ(d18.u(133, 6), 12U);
    EXPECT_EQ(d18.u(141, 1), 1U);  // class B "CS"

    ais::AisStatic s;
    s.mmsi = 244789000;
    s.name = "SMIT HUNTER";
    s.callsign = "WK89000";
    s.ship_type = 52;
    s.to_bow_m = 15;
    s.to_stern_m = 15;
    s.to_port_m = 5;
    s.to_starboard_m = 5;
    const std::string a = ais::write_ais_type24a(s, 'A');
    const std::string b = ais::write_ais_type24b(s, 'A');
    expect_sentence_ok(a);
    expect_sentence_ok(b);
    const rd::Payload da = payload_of(a);
    ASSERT_EQ(da.size(), 160U);
    EXPECT_EQ(da.u(0, 6), 24U);
    EXPECT_EQ(da.u(38, 2), 0U);
    EXPECT_EQ(da.text(40, 20), "SMIT HUNTER");
    const rd::Payload db = payload_of(b);
    ASSERT_EQ(db.size(), 168U);
    EXPECT_EQ(db.u(38, 2), 1U);
    EXPECT_EQ(db.u(40, 8), 52U);
    EXPECT_EQ(db.text(90, 7), "WK89000");
    EXPECT_EQ(db.u(132, 9), 15U);
    EXPECT_EQ(db.u(141, 9), 15U);
    EXPECT_EQ(db.u(150, 6), 5U);
    EXPECT_EQ(db.u(156, 6), 5U);
}
