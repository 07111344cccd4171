// The own-ship NMEA 0183 writers, read back with the tests' own reader: checksums, the
// 82-character limit, field layouts and positions that survive the ddmm.mmmm round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "codec/framing.hpp"
#include "codec/nmea0183_writer.hpp"
#include "sentence_reader.hpp"

namespace nmea = wake::codec::nmea;
namespace rd = wake::testing::sentence;

namespace {

/// 2026-01-01T00:00:00Z.
constexpr double start_unix_s = 1767225600.0;

struct SentenceCase {
    const char* legend;
    std::string sentence;
    const char* address;
};

std::vector<SentenceCase> sentence_cases() {
    const double t = start_unix_s + 86399.999;  // the last centisecond of a day
    return {
        {"HDT north", nmea::write_hdt(0.0, "HE"), "HEHDT"},
        {"HDT just under 360", nmea::write_hdt(359.99, "HE"), "HEHDT"},
        {"VTG fast", nmea::write_vtg(123.4, 102.3, "GP"), "GPVTG"},
        {"RMC widest position", nmea::write_rmc(t, -89.999999, -179.999999, 102.3, 359.9, "GP"),
         "GPRMC"},
        {"RMC harbour", nmea::write_rmc(t, 51.950539, 4.042421, 18.0, 90.0, "GP"), "GPRMC"},
        {"GGA widest position", nmea::write_gga(t, -89.999999, -179.999999, 12, 0.9, -12.5, "GP"),
         "GPGGA"},
        {"ROT hard to port", nmea::write_rot(-720.0, "TI"), "TIROT"},
        {"ROT straight", nmea::write_rot(-0.01, "TI"), "TIROT"},
        {"VHW", nmea::write_vhw(271.25, 35.5, "VD"), "VDVHW"},
    };
}

}  // namespace

TEST(Nmea0183Writer, EverySentenceHasAValidChecksumAndFitsTheLimit) {
    for (const SentenceCase& c : sentence_cases()) {
        SCOPED_TRACE(c.legend);
        EXPECT_TRUE(rd::checksum_ok(c.sentence)) << c.sentence;
        EXPECT_LE(c.sentence.size(), nmea::standard_sentence_length) << c.sentence;
        EXPECT_EQ(rd::fields_of(c.sentence).at(0), c.address);
    }
}

TEST(Nmea0183Writer, RmcAndGgaPositionsRoundTrip) {
    struct Case {
        const char* legend;
        double lat_deg;
        double lon_deg;
    };
    constexpr Case cases[] = {
        {"harbour", 51.950539, 4.042421},
        {"south-west", -33.8567844, -151.2152967},
        {"minutes carry into degrees", 51.99999999999, 4.99999999999},
        {"equator and meridian", 0.0, 0.0},
        {"near the date line", 12.5, 179.9999999},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::string rmc =
            nmea::write_rmc(start_unix_s, c.lat_deg, c.lon_deg, 10.0, 45.0, "GP");
        const std::vector<std::string> r = rd::fields_of(rmc);
        EXPECT_NEAR(rd::degrees_of(r.at(3), r.at(4)), c.lat_deg, 1e-6);
        EXPECT_NEAR(rd::degrees_of(r.at(5), r.at(6)), c.lon_deg, 1e-6);
        EXPECT_EQ(r.at(3).find('.'), 4U);  // ddmm.
        EXPECT_EQ(r.at(5).find('.'), 5U);  // dddmm.

        const std::string gga =
            nmea::write_gga(start_unix_s, c.lat_deg, c.lon_deg, 10, 0.9, 15.0, "GP");
        const std::vector<std::string> g = rd::fields_of(gga);
        EXPECT_NEAR(rd::degrees_of(g.at(2), g.at(3)), c.lat_deg, 1e-6);
        EXPECT_NEAR(rd::degrees_of(g.at(4), g.at(5)), c.lon_deg, 1e-6);
    }
}

TEST(Nmea0183Writer, RmcFieldLayout) {
    // 2026-01-01T01:02:03.50Z
    const std::string rmc =
        nmea::write_rmc(start_unix_s + 3723.5, 51.950539, 4.042421, 18.0, 90.0, "GP");
    const std::vector<std::string> f = rd::fields_of(rmc);
    ASSERT_EQ(f.size(), 13U);  // address + 12 fields of NMEA 0183 v2.3
    EXPECT_EQ(f[1], "010203.50");
    EXPECT_EQ(f[2], "A");
    EXPECT_EQ(f[4], "N");
    EXPECT_EQ(f[6], "E");
    EXPECT_DOUBLE_EQ(std::stod(f[7]), 18.0);
    EXPECT_DOUBLE_EQ(std::stod(f[8]), 90.0);
    EXPECT_EQ(f[9], "010126");  // ddmmyy, not Bridge Command's yyyymmdd
    EXPECT_EQ(f[10], "");
    EXPECT_EQ(f[11], "");
    EXPECT_EQ(f[12], "A");
}

TEST(Nmea0183Writer, TimeAndDateRollOverTogether) {
    // 0.996 s before midnight rounds to the next day's 00:00:00.00: date follows the time.
    const std::vector<std::string> f =
        rd::fields_of(nmea::write_rmc(start_unix_s + 86399.996, 0.0, 0.0, 0.0, 0.0, "GP"));
    EXPECT_EQ(f.at(1), "000000.00");
    EXPECT_EQ(f.at(9), "020126");
    const nmea::UtcTime t = nmea::utc_of(start_unix_s + 31.0 * 86400.0 + 61.25);
    EXPECT_EQ(t.year, 2026);
    EXPECT_EQ(t.month, 2);
    EXPECT_EQ(t.day, 1);
    EXPECT_EQ(t.hour, 0);
    EXPECT_EQ(t.minute, 1);
    EXPECT_DOUBLE_EQ(t.second, 1.25);
}

TEST(Nmea0183Writer, GgaFieldLayout) {
    const std::vector<std::string> f =
        rd::fields_of(nmea::write_gga(start_unix_s, 51.95, 4.05, 10, 0.9, 15.0, "GP"));
    ASSERT_EQ(f.size(), 15U);  // address + 14 fields
    EXPECT_EQ(f[1], "000000.00");
    EXPECT_EQ(f[6], "1");   // GNSS fix
    EXPECT_EQ(f[7], "10");  // satellites in use
    EXPECT_EQ(f[8], "0.9");
    EXPECT_EQ(f[9], "15.0");
    EXPECT_EQ(f[10], "M");
    EXPECT_EQ(f[12], "M");
}

TEST(Nmea0183Writer, HeadingSpeedAndTurnFields) {
    struct Case {
        const char* legend;
        std::string sentence;
        std::vector<std::string> expected;
    };
    const Case cases[] = {
        {"HDT", nmea::write_hdt(123.44, "HE"), {"HEHDT", "123.4", "T"}},
        {"HDT wraps 359.96 to 0", nmea::write_hdt(359.96, "HE"), {"HEHDT", "0.0", "T"}},
        {"VTG",
         nmea::write_vtg(90.0, 10.0, "GP"),
         {"GPVTG", "90.0", "T", "", "M", "10.00", "N", "18.52", "K", "A"}},
        {"ROT to starboard", nmea::write_rot(180.0, "TI"), {"TIROT", "180.0", "A"}},
        {"ROT to port", nmea::write_rot(-12.34, "TI"), {"TIROT", "-12.3", "A"}},
        {"ROT tiny negative is zero", nmea::write_rot(-0.01, "TI"), {"TIROT", "0.0", "A"}},
        {"VHW",
         nmea::write_vhw(45.0, 8.0, "VD"),
         {"VDVHW", "45.0", "T", "", "M", "8.00", "N", "14.82", "K"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(rd::fields_of(c.sentence), c.expected);
    }
}

TEST(Nmea0183Writer, TagBlockChecksumCoversTheTextBetweenBackslashes) {
    const std::string tag = nmea::write_tag_block("WAKESIM", 1767225600);
    ASSERT_GE(tag.size(), 6U);
    EXPECT_EQ(tag.front(), '\\');
    EXPECT_EQ(tag.back(), '\\');
    const std::size_t star = tag.rfind('*');
    ASSERT_NE(star, std::string::npos);
    EXPECT_EQ(tag.substr(1, star - 1), "s:WAKESIM,c:1767225600");
    unsigned sum = 0;
    for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(tag[i]);
    EXPECT_EQ(std::stoul(tag.substr(star + 1, 2), nullptr, 16), sum);
}
