// NMEA 0183 sensor sentences: every supported sentence accepted with the fields it carries, the
// framing rules (length, checksum, address, line ends) and every way a sentence can be bad,
// each rejected with its exact reason.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "codec/framing.hpp"
#include "codec/nmea0183.hpp"
#include "test_sentences.hpp"

namespace wake::codec {
namespace {

using testing::sentence;
using testing::with_bad_checksum;

/// The fields a case expects; absent ones must be absent.
struct Fields {
    std::optional<double> lat{}, lon{}, heading{}, heading_magnetic{}, variation{}, cog{}, sog{},
        stw{}, rot{}, time{};
    std::optional<std::int32_t> date{};
};

void expect_field(const char* name, const std::optional<double>& actual,
                  const std::optional<double>& expected) {
    SCOPED_TRACE(name);
    ASSERT_EQ(actual.has_value(), expected.has_value());
    if (expected) {
        EXPECT_NEAR(*actual, *expected, 1e-6);
    }
}

void expect_fields(const Observation& o, const Fields& f) {
    expect_field("lat", o.lat_deg, f.lat);
    expect_field("lon", o.lon_deg, f.lon);
    expect_field("heading", o.heading_true_deg, f.heading);
    expect_field("heading_magnetic", o.heading_magnetic_deg, f.heading_magnetic);
    expect_field("variation", o.magnetic_variation_deg, f.variation);
    expect_field("cog", o.cog_true_deg, f.cog);
    expect_field("sog", o.sog_kn, f.sog);
    expect_field("stw", o.stw_kn, f.stw);
    expect_field("rot", o.rot_deg_per_min, f.rot);
    expect_field("time", o.utc_time_s_of_day, f.time);
    EXPECT_EQ(o.utc_date_yyyymmdd, f.date);
    EXPECT_EQ(o.identity, Identity::own_ship);
    EXPECT_FALSE(o.name || o.callsign || o.ship_type || o.to_bow_m || o.tag_source);
}

constexpr double t_123519 = 12 * 3600 + 35 * 60 + 19;  // 12:35:19 UTC
constexpr double lat_4807 = 48.0 + 7.038 / 60.0;       // 4807.038,N
constexpr double lon_01131 = 11.0 + 31.0 / 60.0;       // 01131.000,E

struct AcceptCase {
    const char* legend;
    std::string line;
    const char* talker;
    const char* kind;
    Fields expected;
};

std::vector<AcceptCase> accept_cases() {
    return {
        // Bridge Command 5.11 formats (src/NMEA.cpp): tests/replay/nmea0183/bc-5.11.log.
        {"RMC as Bridge Command writes it: yyyymmdd date, mode A, nav status S",
         sentence("GPRMC,123519.00,A,4807.038,N,01131.000,E,12.5,84.4,20240131,,,A,S"),
         "GP",
         "RMC",
         {.lat = lat_4807,
          .lon = lon_01131,
          .cog = 84.4,
          .sog = 12.5,
          .time = t_123519,
          .date = 20240131}},
        {"RMC, NMEA 2.0 form: ddmmyy date, variation west",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"),
         "GP",
         "RMC",
         {.lat = lat_4807,
          .lon = lon_01131,
          .variation = -3.1,
          .cog = 84.4,
          .sog = 22.4,
          .time = t_123519,
          .date = 19940323}},
        {"RMC south and west, COG empty while slow, mode D, two-digit year 17",
         sentence("GNRMC,001031.00,A,3352.128,S,15112.558,W,0.146,,100117,,,D"),
         "GN",
         "RMC",
         {.lat = -(33.0 + 52.128 / 60.0),
          .lon = -(151.0 + 12.558 / 60.0),
          .sog = 0.146,
          .time = 631.0,
          .date = 20170110}},
        {"GGA as Bridge Command writes it (fix 1)",
         sentence("GPGGA,123519.00,4807.038,N,01131.000,E,1,12,0.0,0.0,M,0.0,M,,"),
         "GP",
         "GGA",
         {.lat = lat_4807, .lon = lon_01131, .time = t_123519}},
        {"GGA with fix quality 8 (simulation)",
         sentence("IIGGA,123519,4807.038,N,01131.000,E,8,08,0.9,545.4,M,46.9,M,,"),
         "II",
         "GGA",
         {.lat = lat_4807, .lon = lon_01131, .time = t_123519}},
        {"GLL as Bridge Command writes it (status A, mode A)",
         sentence("GPGLL,4807.038,N,01131.000,E,123519.00,A,A"),
         "GP",
         "GLL",
         {.lat = lat_4807, .lon = lon_01131, .time = t_123519}},
        {"GLL without the NMEA 2.3 mode field",
         sentence("GPGLL,4807.038,S,01131.000,W,,A"),
         "GP",
         "GLL",
         {.lat = -lat_4807, .lon = -lon_01131}},
        {"HDT from a gyro talker", sentence("HEHDT,274.1,T"), "HE", "HDT", {.heading = 274.1}},
        {"HDT 360.0 is north", sentence("GPHDT,360.0,T"), "GP", "HDT", {.heading = 0.0}},
        {"THS autonomous", sentence("INTHS,123.4,A"), "IN", "THS", {.heading = 123.4}},
        {"THS simulator mode", sentence("INTHS,10.0,S"), "IN", "THS", {.heading = 10.0}},
        {"HDG with deviation and variation: true = 98.3 + 0.6 - 12.6",
         sentence("HCHDG,98.3,0.6,E,12.6,W"),
         "HC",
         "HDG",
         {.heading = 86.3, .heading_magnetic = 98.9, .variation = -12.6}},
        {"HDG without variation: magnetic heading only",
         sentence("HCHDG,98.3,,,,"),
         "HC",
         "HDG",
         {.heading_magnetic = 98.3}},
        {"HDG true heading wraps through north",
         sentence("HCHDG,355.0,,,10.0,E"),
         "HC",
         "HDG",
         {.heading = 5.0, .heading_magnetic = 355.0, .variation = 10.0}},
        {"VHW with both headings and both speeds",
         sentence("VWVHW,45.0,T,47.5,M,11.2,N,20.7,K"),
         "VW",
         "VHW",
         {.heading = 45.0, .heading_magnetic = 47.5, .stw = 11.2}},
        {"VHW with km/h only: 18.52 km/h is 10 kn",
         sentence("VWVHW,,T,,M,,N,18.52,K"),
         "VW",
         "VHW",
         {.stw = 10.0}},
        {"VTG with mode A",
         sentence("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K,A"),
         "GP",
         "VTG",
         {.cog = 54.7, .sog = 5.5}},
        {"VTG without the NMEA 2.3 mode field",
         sentence("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K"),
         "GP",
         "VTG",
         {.cog = 54.7, .sog = 5.5}},
        {"ROT as Bridge Command writes it: turning to port",
         sentence("TIROT,-12.5,A"),
         "TI",
         "ROT",
         {.rot = -12.5}},
        {"ZDA as Bridge Command writes it",
         sentence("RAZDA,123519.00,31,01,2024,00,00"),
         "RA",
         "ZDA",
         {.time = t_123519, .date = 20240131}},
        {"time with a leap second",
         sentence("GPZDA,235960,31,12,2016,00,00"),
         "GP",
         "ZDA",
         {.time = 86400.0, .date = 20161231}},
        {"lower-case checksum digits", "$HEHDT,274.1,T*2f\r\n", "HE", "HDT", {.heading = 274.1}},
        {"no checksum: accepted unless required",
         "$HEHDT,274.1,T\r\n",
         "HE",
         "HDT",
         {.heading = 274.1}},
        {"no line end", sentence("HEHDT,274.1,T", '$', ""), "HE", "HDT", {.heading = 274.1}},
        {"LF alone", sentence("HEHDT,274.1,T", '$', "\n"), "HE", "HDT", {.heading = 274.1}},
        {"exactly 82 characters with CRLF",
         sentence("HEHDT,100." + std::string(64, '0') + ",T"),
         "HE",
         "HDT",
         {.heading = 100.0}},
        {"83 characters with CRLF: over NMEA 0183's 82, as gpsd accepts",
         sentence("HEHDT,100." + std::string(65, '0') + ",T"),
         "HE",
         "HDT",
         {.heading = 100.0}},
        {"exactly 130 characters with CRLF, gpsd's NMEA_MAX",
         sentence("HEHDT,100." + std::string(112, '0') + ",T"),
         "HE",
         "HDT",
         {.heading = 100.0}},
        // Real devices, from gpsd's regression logs (../shared/corpora/gpsd-daemon/), all of
        // which gpsd decodes.
        {"Trimble RTK GGA, 90 characters (nmea-rtk.log)",
         "$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,6.6,"
         "0133*6A\r\n",
         "GN",
         "GGA",
         {.lat = 41.0 + 34.49795459 / 60.0,
          .lon = -(93.0 + 45.03431408 / 60.0),
          .time = 13 * 3600 + 28 * 60 + 19.6}},
        {"RMC without the variation direction, mode in its place (Saab R4, saab-r4.log)",
         "$GPRMC,130711.00,A,5012.790800,N,00806.879600,W,0.5,3.0,010611,,A*6A\r\n",
         "GP",
         "RMC",
         {.lat = 50.0 + 12.7908 / 60.0,
          .lon = -(8.0 + 6.8796 / 60.0),
          .cog = 3.0,
          .sog = 0.5,
          .time = 13 * 3600 + 7 * 60 + 11.0,
          .date = 20110601}},
        {"RMC variation 0 without direction, mode in its place (Motorola T805, "
         "motorola-t805.log)",
         "$GPRMC,212614.879,A,4839.9488,N,00214.8863,E,0.56,344.41,181207,0,A*77\r\n",
         "GP",
         "RMC",
         {.lat = 48.0 + 39.9488 / 60.0,
          .lon = 2.0 + 14.8863 / 60.0,
          .variation = 0.0,
          .cog = 344.41,
          .sog = 0.56,
          .time = 21 * 3600 + 26 * 60 + 14.879,
          .date = 20071218}},
        {"RMC with an empty variation but a direction letter",
         "$GPRMC,105029.80,A,5612.9978,N,00306.7359,W,0.174,318.057,081009,,W,A*14\r\n",
         "GP",
         "RMC",
         {.lat = 56.0 + 12.9978 / 60.0,
          .lon = -(3.0 + 6.7359 / 60.0),
          .cog = 318.057,
          .sog = 0.174,
          .time = 10 * 3600 + 50 * 60 + 29.8,
          .date = 20091008}},
        {"RMC with a variation but no direction and no mode: sign unknown, dropped",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,"),
         "GP",
         "RMC",
         {.lat = lat_4807,
          .lon = lon_01131,
          .cog = 84.4,
          .sog = 22.4,
          .time = t_123519,
          .date = 19940323}},
        {"GGA cut right after the fix quality: the rest is optional",
         sentence("GPGGA,123519,4807.038,N,01131.000,E,1"),
         "GP",
         "GGA",
         {.lat = lat_4807, .lon = lon_01131, .time = t_123519}},
        {"GGA with 13 fields, nothing after the fix quality (Saab R4, saab-r4.log)",
         "$GPGGA,130711,5012.790800,N,00806.879600,W,2,,,,,,,*6A\r\n",
         "GP",
         "GGA",
         {.lat = 50.0 + 12.7908 / 60.0,
          .lon = -(8.0 + 6.8796 / 60.0),
          .time = 13 * 3600 + 7 * 60 + 11.0}},
    };
}

TEST(Nmea0183Parse, AcceptsEverySupportedSentence) {
    for (const AcceptCase& c : accept_cases()) {
        SCOPED_TRACE(c.legend);
        const Result<Observation> r = nmea::parse(c.line);
        ASSERT_TRUE(r.has_value()) << error_name(r.error());
        EXPECT_EQ(r->talker, c.talker);
        EXPECT_EQ(r->sentence, c.kind);
        expect_fields(*r, c.expected);
    }
}

TEST(Nmea0183Parse, CoversEverySupportedFormatter) {
    for (const std::string_view kind : nmea::supported_formatters) {
        bool seen = false;
        for (const AcceptCase& c : accept_cases()) seen = seen || c.kind == kind;
        EXPECT_TRUE(seen) << kind << " has no accept case";
    }
}

struct RejectCase {
    const char* legend;
    std::string line;
    Error expected;
};

std::vector<RejectCase> reject_cases() {
    return {
        // Framing.
        {"empty line", "", Error::empty},
        {"line terminators only", "\r\n", Error::empty},
        {"no start character", "GPHDT,274.1,T*0F\r\n", Error::no_start},
        {"131 characters with CRLF: over gpsd's NMEA_MAX and the default limit",
         sentence("HEHDT,100." + std::string(113, '0') + ",T"), Error::too_long},
        {"GGA cut before the fix quality", sentence("GPGGA,130711,5012.790800,N,00806.879600,W"),
         Error::too_few_fields},
        {"RMC with 11 fields whose last is neither E, W nor a mode",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,X"),
         Error::bad_field},
        {"RMC with an empty variation and a letter that is no direction",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,,Q,A"),
         Error::bad_field},
        {"checksum off by one", with_bad_checksum("HEHDT,274.1,T"), Error::bad_checksum},
        {"checksum of one digit", "$HEHDT,274.1,T*2\r\n", Error::bad_checksum_syntax},
        {"checksum not hex", "$HEHDT,274.1,T*ZZ\r\n", Error::bad_checksum_syntax},
        {"text after the checksum", "$HEHDT,274.1,T*2F,x\r\n", Error::bad_checksum_syntax},
        {"control character inside",
         "$HEHDT,27\x01"
         "4.1,T\r\n",
         Error::bad_character},
        {"byte above 0x7E inside", "$HEHDT,274.1\xB0,T\r\n", Error::bad_character},
        {"address of four characters", sentence("HEHD,274.1,T"), Error::bad_address},
        {"address in lower case", sentence("hehdt,274.1,T"), Error::bad_address},
        {"proprietary sentence", sentence("PGRME,15.0,M,45.0,M,25.0,M"), Error::unknown_sentence},
        {"formatter not decoded here", sentence("GPGSA,A,3,04,05,,,,,,,,,,,2.5,1.3,2.1"),
         Error::unknown_sentence},
        {"AIS sentence given to the sensor parser",
         sentence("AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0", '!'), Error::unknown_sentence},
        {"more fields than any sentence", sentence("GPRMC" + std::string(33, ',')),
         Error::too_many_fields},
        // Field counts.
        {"RMC with 2 fields", sentence("GPRMC,193221.00,A"), Error::too_few_fields},
        {"HDT without the T field", sentence("HEHDT,274.1"), Error::too_few_fields},
        {"ZDA without the zone fields", sentence("GPZDA,123519,31,01,2024"), Error::too_few_fields},
        {"VTG in the pre-NMEA 2.0 form", sentence("GPVTG,054.7,034.4,005.5,010.2"),
         Error::too_few_fields},
        // Fields that do not parse.
        {"heading with a letter in it", sentence("HEHDT,27x.1,T"), Error::bad_field},
        {"heading in exponent notation", sentence("HEHDT,1e2,T"), Error::bad_field},
        {"heading spelt inf", sentence("HEHDT,inf,T"), Error::bad_field},
        {"heading with two points", sentence("HEHDT,27.4.1,T"), Error::bad_field},
        {"HDT reference M instead of T", sentence("HEHDT,274.1,M"), Error::bad_field},
        {"RMC hemisphere X", sentence("GPRMC,123519,A,4807.038,X,01131.000,E,1.0,84.4,230394,,"),
         Error::bad_field},
        {"RMC latitude without hemisphere",
         sentence("GPRMC,123519,A,4807.038,,01131.000,E,1.0,84.4,230394,,"), Error::bad_field},
        {"RMC date of 4 digits", sentence("GPRMC,123519,A,4807.038,N,01131.000,E,1.0,84.4,2303,,"),
         Error::bad_field},
        {"RMC time of 4 digits", sentence("GPRMC,1235,A,4807.038,N,01131.000,E,1.0,84.4,230394,,"),
         Error::bad_field},
        {"RMC status Q", sentence("GPRMC,123519,Q,4807.038,N,01131.000,E,1.0,84.4,230394,,"),
         Error::bad_field},
        {"RMC mode letter Z", sentence("GPRMC,123519,A,4807.038,N,01131.000,E,1.0,84.4,230394,,,Z"),
         Error::bad_field},
        {"THS mode Q", sentence("INTHS,123.4,Q"), Error::bad_field},
        {"HDG variation without direction", sentence("HCHDG,98.3,,,12.6,"), Error::bad_field},
        {"GGA fix quality not a digit",
         sentence("GPGGA,123519,4807.038,N,01131.000,E,x,08,0.9,545.4,M,46.9,M,,"),
         Error::bad_field},
        {"ZDA year of two digits", sentence("GPZDA,123519,31,01,24,00,00"), Error::bad_field},
        // No data where the sentence's point is.
        {"HDT with an empty heading", sentence("HEHDT,,T"), Error::empty_field},
        {"THS with an empty heading", sentence("INTHS,,A"), Error::empty_field},
        {"ROT with an empty rate", sentence("TIROT,,A"), Error::empty_field},
        {"RMC valid but without position", sentence("GPRMC,123519,A,,,,,1.0,84.4,230394,,"),
         Error::empty_field},
        {"VTG with no course or speed", sentence("GPVTG,,T,,M,,N,,K,A"), Error::empty_field},
        {"ZDA with neither time nor date", sentence("GPZDA,,,,,,"), Error::empty_field},
        // Out of range.
        {"heading 360.1", sentence("HEHDT,360.1,T"), Error::out_of_range},
        {"negative heading", sentence("HEHDT,-0.1,T"), Error::out_of_range},
        {"latitude 91°", sentence("GPGLL,9100.000,N,01131.000,E,123519,A"), Error::out_of_range},
        {"longitude 181°", sentence("GPGLL,4807.038,N,18100.000,E,123519,A"), Error::out_of_range},
        {"60 minutes of latitude", sentence("GPGLL,4860.000,N,01131.000,E,123519,A"),
         Error::out_of_range},
        {"RMC latitude 91°", sentence("GPRMC,123519,A,9100.000,N,01131.000,E,1.0,84.4,230394,,"),
         Error::out_of_range},
        {"GGA longitude 181°",
         sentence("GPGGA,123519,4807.038,N,18100.000,E,1,08,0.9,545.4,M,46.9,M,,"),
         Error::out_of_range},
        {"GGA fix quality 9",
         sentence("GPGGA,123519,4807.038,N,01131.000,E,9,08,0.9,545.4,M,46.9,M,,"),
         Error::out_of_range},
        {"HDG sensor heading 400°", sentence("HCHDG,400.0,,,1.0,E"), Error::out_of_range},
        // Every field there dropped: nothing left to say.
        {"VTG with only a negative speed", sentence("GPVTG,,T,,M,-1.0,N,,K,A"),
         Error::out_of_range},
        {"VHW with only a heading of 999.9", sentence("VWVHW,999.9,T,,M,,N,,K"),
         Error::out_of_range},
        {"ZDA with only hour 25", sentence("GPZDA,250000,,,,,"), Error::out_of_range},
        // The sender says the data is invalid.
        {"RMC status V (no fix)", sentence("GPRMC,123519,V,,,,,,,230394,,"), Error::invalid_status},
        {"RMC status A but mode N",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,1.0,84.4,230394,,,N"),
         Error::invalid_status},
        {"GGA fix quality 0", sentence("GPGGA,123519,,,,,0,00,,,M,,M,,"), Error::invalid_status},
        {"GLL status V", sentence("GPGLL,4807.038,N,01131.000,E,123519,V,N"),
         Error::invalid_status},
        {"ROT status V", sentence("TIROT,-12.5,V"), Error::invalid_status},
        {"THS mode V", sentence("INTHS,123.4,V"), Error::invalid_status},
        {"VTG mode N", sentence("GPVTG,,T,,M,0.0,N,0.0,K,N"), Error::invalid_status},
    };
}

TEST(Nmea0183Parse, RejectsMalformedSentences) {
    for (const RejectCase& c : reject_cases()) {
        SCOPED_TRACE(c.legend);
        const Result<Observation> r = nmea::parse(c.line);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(error_name(r.error()), error_name(c.expected));
    }
}

// A field out of its range, or a receiver's all-nines "unknown", drops itself: the sentence
// keeps the rest (gpsd keeps an RMC's fix when its variation is 999.9), and the observation
// names the field so that the source counts it.
struct DropCase {
    const char* legend;
    std::string line;
    DroppedField field;
    DropReason reason;
    bool (*kept)(const Observation&);     ///< what the sentence still says
    bool (*dropped)(const Observation&);  ///< the dropped field, empty
};

std::vector<DropCase> drop_cases() {
    using O = const Observation&;
    const auto fix = [](O o) { return o.lat_deg && o.lon_deg && o.sog_kn && o.cog_true_deg; };
    return {
        {"survey receiver: RMC variation 999.9 E",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,999.9,E"),
         DroppedField::magnetic_variation, DropReason::sentinel, fix,
         [](O o) { return !o.magnetic_variation_deg; }},
        {"RMC variation 999.9 without a direction",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,999.9,"),
         DroppedField::magnetic_variation, DropReason::sentinel, fix,
         [](O o) { return !o.magnetic_variation_deg; }},
        {"RMC variation 200.0 W",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,200.0,W"),
         DroppedField::magnetic_variation, DropReason::out_of_range, fix,
         [](O o) { return !o.magnetic_variation_deg; }},
        {"RMC ddmmyy with day 32",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,1.0,84.4,320394,,"),
         DroppedField::utc_date, DropReason::out_of_range, fix,
         [](O o) { return !o.utc_date_yyyymmdd; }},
        {"RMC yyyymmdd with month 13",
         sentence("GPRMC,123519,A,4807.038,N,01131.000,E,1.0,84.4,20241301,,"),
         DroppedField::utc_date, DropReason::out_of_range, fix,
         [](O o) { return !o.utc_date_yyyymmdd; }},
        {"RMC course 400°", sentence("GPRMC,123519,A,4807.038,N,01131.000,E,1.0,400.0,230394,,"),
         DroppedField::cog, DropReason::out_of_range,
         [](O o) { return o.lat_deg && o.sog_kn && o.utc_date_yyyymmdd; },
         [](O o) { return !o.cog_true_deg; }},
        {"RMC speed -1.0", sentence("GPRMC,123519,A,4807.038,N,01131.000,E,-1.0,84.4,230394,,"),
         DroppedField::sog, DropReason::out_of_range,
         [](O o) { return o.lat_deg && o.cog_true_deg; }, [](O o) { return !o.sog_kn; }},
        {"RMC hour 25", sentence("GPRMC,250000,A,4807.038,N,01131.000,E,1.0,84.4,230394,,"),
         DroppedField::utc_time, DropReason::out_of_range, fix,
         [](O o) { return !o.utc_time_s_of_day; }},
        {"GGA time 999999",
         sentence("GPGGA,999999,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"),
         DroppedField::utc_time, DropReason::sentinel, [](O o) { return o.lat_deg && o.lon_deg; },
         [](O o) { return !o.utc_time_s_of_day; }},
        {"GLL hour 25", sentence("GPGLL,4807.038,N,01131.000,E,250000,A"), DroppedField::utc_time,
         DropReason::out_of_range, [](O o) { return o.lat_deg && o.lon_deg; },
         [](O o) { return !o.utc_time_s_of_day; }},
        {"HDG variation 200.0 E", sentence("HCHDG,98.3,,,200.0,E"),
         DroppedField::magnetic_variation, DropReason::out_of_range,
         [](O o) { return o.heading_magnetic_deg == std::optional<double>{98.3}; },
         [](O o) { return !o.magnetic_variation_deg && !o.heading_true_deg; }},
        {"HDG deviation 999.9 E: the sensor heading is the magnetic one",
         sentence("HCHDG,98.3,999.9,E,1.5,E"), DroppedField::magnetic_deviation,
         DropReason::sentinel,
         [](O o) {
             return o.heading_magnetic_deg == std::optional<double>{98.3} &&
                    o.heading_true_deg == std::optional<double>{99.8};
         },
         [](O) { return true; }},
        {"VHW true heading 400° beside a speed", sentence("VWVHW,400.0,T,,M,5.5,N,,K"),
         DroppedField::heading_true, DropReason::out_of_range,
         [](O o) { return o.stw_kn == std::optional<double>{5.5}; },
         [](O o) { return !o.heading_true_deg; }},
        {"VHW speed -5.5 beside a heading", sentence("VWVHW,120.0,T,,M,-5.5,N,,K"),
         DroppedField::stw, DropReason::out_of_range,
         [](O o) { return o.heading_true_deg == std::optional<double>{120.0}; },
         [](O o) { return !o.stw_kn; }},
        {"VHW both speeds negative: one field, counted once",
         sentence("VWVHW,120.0,T,,M,-5.5,N,-10.2,K"), DroppedField::stw, DropReason::out_of_range,
         [](O o) { return o.heading_true_deg == std::optional<double>{120.0}; },
         [](O o) { return !o.stw_kn; }},
        {"VTG speed -1.0 beside a course", sentence("GPVTG,054.7,T,034.4,M,-1.0,N,,K,A"),
         DroppedField::sog, DropReason::out_of_range,
         [](O o) { return o.cog_true_deg == std::optional<double>{54.7}; },
         [](O o) { return !o.sog_kn; }},
        {"VTG course 999.9 beside a speed", sentence("GPVTG,999.9,T,,M,5.5,N,,K,A"),
         DroppedField::cog, DropReason::sentinel,
         [](O o) { return o.sog_kn == std::optional<double>{5.5}; },
         [](O o) { return !o.cog_true_deg; }},
        {"ZDA day 32 beside a time", sentence("GPZDA,123519,32,01,2024,00,00"),
         DroppedField::utc_date, DropReason::out_of_range,
         [](O o) { return o.utc_time_s_of_day.has_value(); },
         [](O o) { return !o.utc_date_yyyymmdd; }},
    };
}

TEST(Nmea0183Parse, KeepsTheFixAndDropsTheFieldOutOfRange) {
    for (const DropCase& c : drop_cases()) {
        SCOPED_TRACE(c.legend);
        const Result<Observation> r = nmea::parse(c.line);
        ASSERT_TRUE(r.has_value()) << error_name(r.error());
        EXPECT_TRUE(c.kept(*r));
        EXPECT_TRUE(c.dropped(*r));
        ASSERT_EQ(r->dropped.size(), 1U);
        EXPECT_EQ(dropped_field_name(r->dropped.begin()->field), dropped_field_name(c.field));
        EXPECT_EQ(drop_reason_name(r->dropped.begin()->reason), drop_reason_name(c.reason));
    }
}

// GGA's HDOP and altitude (99.99 and -9999.9 from receivers without them) are not read, so
// they neither reject nor drop anything.
TEST(Nmea0183Parse, AValidSentenceDropsNothing) {
    for (const std::string& line :
         {sentence("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W"),
          sentence("GPGGA,123519,4807.038,N,01131.000,E,1,08,99.99,-9999.9,M,46.9,M,,"),
          sentence("HCHDG,98.3,0.0,E,12.6,W"), sentence("VWVHW,120.0,T,118.0,M,5.5,N,10.2,K")}) {
        SCOPED_TRACE(line);
        const Result<Observation> r = nmea::parse(line);
        ASSERT_TRUE(r.has_value());
        EXPECT_TRUE(r->dropped.empty());
    }
}

TEST(Nmea0183Parse, RequiresTheChecksumOnlyWhenAsked) {
    const nmea::ParseOptions strict{.require_checksum = true};
    const Result<Observation> without = nmea::parse("$HEHDT,274.1,T\r\n", strict);
    ASSERT_FALSE(without.has_value());
    EXPECT_EQ(without.error(), Error::no_checksum);
    EXPECT_TRUE(nmea::parse(sentence("HEHDT,274.1,T"), strict).has_value());
}

TEST(Nmea0183Parse, TakesTheLimitItIsGiven) {
    const std::string line = sentence("HEHDT,100." + std::string(65, '0') + ",T");  // 83
    EXPECT_TRUE(nmea::parse(line).has_value());
    const Result<Observation> strict =
        nmea::parse(line, {.max_sentence_length = nmea::standard_sentence_length});
    ASSERT_FALSE(strict.has_value());
    EXPECT_EQ(strict.error(), Error::too_long);
    const std::string longer = sentence("HEHDT,100." + std::string(113, '0') + ",T");  // 131
    EXPECT_FALSE(nmea::parse(longer).has_value());
    EXPECT_TRUE(nmea::parse(longer, {.max_sentence_length = 131}).has_value());
}

struct ChecksumCase {
    const char* legend;
    std::string_view body;  // between `$`/`!`/`\` and `*`
    std::uint8_t expected;
};
constexpr ChecksumCase checksum_cases[] = {
    {"nothing", "", 0x00},
    {"a heading", "HEHDT,274.1,T", 0x2F},
    {"the RMC example every NMEA 0183 reference quotes",
     "GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W", 0x6A},
    {"the GGA example NMEA references reprint",
     "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", 0x47},
    {"gpsd's AIVDM example (sample.aivdm)", "AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0", 0x5C},
    {"an IEC 61162-450 tag block", "s:WAKESIM,c:1767225600", 0x77},
};

TEST(Nmea0183Framing, ChecksumIsTheXorBetweenStartAndStar) {
    for (const ChecksumCase& c : checksum_cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(nmea::checksum(c.body), c.expected);
    }
    static_assert(nmea::checksum("HEHDT,274.1,T") == 0x2F, "usable at compile time");
}

TEST(Nmea0183Framing, SplitsFieldsIncludingEmptyOnes) {
    const std::string line = sentence("GPGLL,4807.038,N,,,123519,A");
    const Result<nmea::Frame> f = nmea::frame(line);  // views into `line`
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(f->talker, "GP");
    EXPECT_EQ(f->formatter, "GLL");
    EXPECT_TRUE(f->had_checksum);
    ASSERT_EQ(f->field_count(), 6U);
    EXPECT_EQ(f->field(0), "4807.038");
    EXPECT_EQ(f->field(2), "");
    EXPECT_EQ(f->field(5), "A");
}

TEST(Nmea0183Framing, SplitsADatagramIntoLines) {
    struct Case {
        const char* legend;
        std::string_view datagram;
        std::vector<std::string_view> lines;
    };
    const Case cases[] = {
        {"CRLF between and after", "$A\r\n$B\r\n", {"$A", "$B"}},
        {"LF alone", "$A\n$B\n", {"$A", "$B"}},
        {"CR alone, nothing after the last", "$A\r$B", {"$A", "$B"}},
        {"blank lines between", "\r\n\r\n$A\r\n\n\r$B", {"$A", "$B"}},
        {"nothing", "", {}},
        {"terminators only", "\r\n\r\n", {}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        std::string_view rest = c.datagram;
        std::vector<std::string_view> got;
        for (std::string_view l = nmea::next_line(rest); !l.empty(); l = nmea::next_line(rest)) {
            got.push_back(l);
        }
        EXPECT_EQ(got, c.lines);
    }
}

}  // namespace
}  // namespace wake::codec
