// LogDecoder, the line-at-a-time decoder under wake-decode: the lines it prints for each kind
// of log, how it tells NMEA 0183 from candump, its line numbers and counters, and that it
// prints the wake-decode golden of tests/replay (so a tool linking it prints what wake-decode
// does).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "log_decoder.hpp"

namespace wake::decode {
namespace {

namespace codec = wake::codec;

std::string decoded(const std::vector<std::string_view>& lines, LogDecoderOptions options = {}) {
    LogDecoder decoder{std::move(options)};
    std::string out;
    for (const std::string_view line : lines) decoder.line(line, out);
    decoder.finish(out);
    return out;
}

struct LineCase {
    const char* legend;
    std::vector<std::string_view> lines;
    std::string_view expected;
};
const LineCase line_cases[] = {
    {"an NMEA 0183 sentence, CRLF left on",
     {"$GPHDT,123.4,T*31\r\n"},
     R"({"class":"NMEA","talker":"GP","sentence":"HDT","heading_true_deg":123.4})"
     "\n"},
    {"a tag block's source",
     {"\\s:GP0001*5F\\$GPHDT,123.4,T*31"},
     R"({"class":"NMEA","talker":"GP","sentence":"HDT","heading_true_deg":123.4,)"
     R"("tag_source":"GP0001"})"
     "\n"},
    {"NAIS metadata after *hh dropped; comments and blank lines skipped, still counted",
     {"# gpsd sample", "", "!AIVDM,1,1,,A,15MgK45P3@G?fl0E`JbR0OwT0@MS,0*4E,s28089,d-103",
      "$GPHDT,123.4,T*30"},
     R"({"class":"AIS","device":"stdin","type":1,"repeat":0,"mmsi":366730000,"scaled":true,)"
     R"("status":5,"status_text":"Moored","turn":"nan","speed":20.8,"accuracy":false,)"
     R"("lon":-122.392533,"lat":37.803803,"course":51.3,"heading":511,"second":50,)"
     R"("maneuver":0,"raim":false,"radio":67427})"
     "\n"
     R"({"class":"ERROR","reason":"bad_checksum","line":4})"
     "\n"},
    {"a candump log: stamps as timestamp, a PGN not decoded here an ERROR",
     {"# candump -l", "(1502984866.421964) slcan0 09F112CC#FF725AFF7FFF7FFD",
      "(1502984866.421986) slcan0 09F8012B#F12B6B1B8E5E36FF",
      "(1502984866.5) slcan0 09F20101#601A00B706670D0B"},
     R"({"pgn":127250,"prio":2,"src":204,"dst":255,"timestamp":1502984866.421964,)"
     R"("description":"Vessel Heading","fields":{"Heading":2.3154,"Reference":"Magnetic"}})"
     "\n"
     R"({"pgn":129025,"prio":2,"src":43,"dst":255,"timestamp":1502984866.421986,)"
     R"("description":"Position, Rapid Update","fields":{"Latitude":46.0008433,)"
     R"("Longitude":-1.3214066}})"
     "\n"
     R"({"class":"ERROR","reason":"unsupported_pgn","line":4})"
     "\n"},
    {"candump's screen form, no stamps",
     {"  can0  09F112CC   [8]  FF 72 5A FF 7F FF 7F FD"},
     R"({"pgn":127250,"prio":2,"src":204,"dst":255,"description":"Vessel Heading",)"
     R"("fields":{"Heading":2.3154,"Reference":"Magnetic"}})"
     "\n"},
    {"lines before the first sentence printed once it shows NMEA 0183, with their numbers",
     {"  # indented", "interface = can0", "$GPHDT,123.4,T*31"},
     R"({"class":"ERROR","reason":"no_start","line":1})"
     "\n"
     R"({"class":"ERROR","reason":"no_start","line":2})"
     "\n"
     R"({"class":"NMEA","talker":"GP","sentence":"HDT","heading_true_deg":123.4})"
     "\n"},
    {"the same lines are nothing to candump",
     {"  # indented", "interface = can0", "(0.5) can0 09F112CC#FF725AFF7FFF7FFD"},
     R"({"pgn":127250,"prio":2,"src":204,"dst":255,"timestamp":0.5,)"
     R"("description":"Vessel Heading","fields":{"Heading":2.3154,"Reference":"Magnetic"}})"
     "\n"},
    {"a log of nothing else is read as NMEA 0183 at its end",
     {"interface = can0", ""},
     R"({"class":"ERROR","reason":"no_start","line":1})"
     "\n"},
    {"a device without a fix: 129025 and 129026 all 0x7FFFFFFF / 0xFFFF, one object each as "
     "analyzerjs prints them, the unavailable fields left out",
     {"(1700000000.0) can0 09F80101#FFFFFF7FFFFFFF7F",
      "(1700000000.1) can0 09F80201#FFFCFFFFFFFFFFFF"},
     R"({"pgn":129025,"prio":2,"src":1,"dst":255,"timestamp":1700000000.0,)"
     R"("description":"Position, Rapid Update","fields":{}})"
     "\n"
     R"({"pgn":129026,"prio":2,"src":1,"dst":255,"timestamp":1700000000.1,)"
     R"("description":"COG & SOG, Rapid Update","fields":{"COG Reference":"True"}})"
     "\n"},
    {"the survey receiver's RMC: the fix kept, the variation 999.9 named as dropped",
     {"$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,999.9,E*7A"},
     R"({"class":"NMEA","talker":"GP","sentence":"RMC","lat_deg":48.11729999999999,)"
     R"("lon_deg":11.516666666666667,"cog_true_deg":84.4,"sog_kn":22.4,)"
     R"("utc_time_s_of_day":45319.0,"utc_date_yyyymmdd":19940323,)"
     R"("dropped":{"magnetic_variation":"sentinel"}})"
     "\n"},
    {"a PGN 129026 whose true course is 6.3 rad: canboat's value, and dropped by waked",
     {"(0.5) can0 09F80201#FFFC18F6C800FFFF"},
     R"({"pgn":129026,"prio":2,"src":1,"dst":255,"timestamp":0.5,)"
     R"("description":"COG & SOG, Rapid Update","fields":{"COG Reference":"True","COG":6.300000000000001,)"
     R"("SOG":2.0},"dropped":{"cog":"out_of_range"}})"
     "\n"},
    {"a bad frame after the first one is a bad frame, not NMEA 0183",
     {"(0.5) can0 09F112CC#FF725AFF7FFF7FFD", "$GPHDT,123.4,T*31"},
     R"({"pgn":127250,"prio":2,"src":204,"dst":255,"timestamp":0.5,)"
     R"("description":"Vessel Heading","fields":{"Heading":2.3154,"Reference":"Magnetic"}})"
     "\n"
     R"({"class":"ERROR","reason":"bad_frame","line":2})"
     "\n"},
};

TEST(DecodeLogDecoder, PrintsOneJsonLinePerMessage) {
    for (const LineCase& c : line_cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(decoded(c.lines), c.expected);
    }
}

TEST(DecodeLogDecoder, TakesTheFormatItIsGiven) {
    LogDecoderOptions nmea;
    nmea.format = LogFormat::nmea;
    EXPECT_EQ(decoded({"(0.5) can0 09F112CC#FF725AFF7FFF7FFD"}, nmea),
              R"({"class":"ERROR","reason":"no_start","line":1})"
              "\n");
    LogDecoderOptions candump;
    candump.format = LogFormat::candump;
    EXPECT_EQ(decoded({"$GPHDT,123.4,T*31"}, candump),
              R"({"class":"ERROR","reason":"bad_frame","line":1})"
              "\n");
}

TEST(DecodeLogDecoder, NamesTheDeviceAndAppliesTheSentenceOptions) {
    LogDecoderOptions options;
    options.device = "ais.log";
    options.sentence.require_checksum = true;
    const std::string out =
        decoded({"$GPHDT,123.4,T", "!AIVDM,1,1,,A,15MgK45P3@G?fl0E`JbR0OwT0@MS,0*4E"}, options);
    EXPECT_EQ(out.substr(0, out.find('\n')),
              R"({"class":"ERROR","reason":"no_checksum","line":1})");
    EXPECT_NE(out.find(R"("device":"ais.log")"), std::string::npos);
}

TEST(DecodeLogDecoder, CountsLinesDecodedAndRejected) {
    LogDecoder decoder{{}};
    std::string out;
    EXPECT_EQ(decoder.format(), LogFormat::automatic);
    for (const std::string_view line : {"# two fragments, one message",
                                        "!AIVDM,2,1,3,B,55P5TL01VIaAL@7WKO@mBplU@<PDhh000000001S;"
                                        "AJ::4A80?4i@E53,0*3E",
                                        "!AIVDM,2,2,3,B,1@0000000000000,2*55", "$GPHDT,123.4,T*30",
                                        "$GPHDT,123.4,T*32", "$GPXXX,1*52"}) {
        decoder.line(line, out);
    }
    decoder.finish(out);
    EXPECT_EQ(decoder.format(), LogFormat::nmea);
    EXPECT_EQ(decoder.lines(), 6U);
    EXPECT_EQ(decoder.decoded(), 1U);
    EXPECT_EQ(decoder.rejected(), 3U);
    EXPECT_EQ(decoder.rejected(codec::Error::bad_checksum), 2U);
    EXPECT_EQ(decoder.rejected(codec::Error::unknown_sentence), 1U);
    EXPECT_EQ(decoder.rejected(codec::Error::no_start), 0U);
}

TEST(DecodeLogDecoder, PrintsTheWakeDecodeGolden) {
    // tests/replay's golden was written by wake-decode reading the log on stdin.
    const std::string log = std::string{WAKE_SOURCE_DIR} + "/tests/replay/nmea0183/bc-5.11.log";
    std::ifstream in{log};
    std::ifstream golden{log + ".chk"};
    ASSERT_TRUE(in && golden) << log;
    std::stringstream expected;
    expected << golden.rdbuf();
    LogDecoder decoder{{}};
    std::string out;
    std::string line;
    while (std::getline(in, line)) decoder.line(line, out);
    decoder.finish(out);
    EXPECT_EQ(out, expected.str());
    EXPECT_GT(decoder.decoded(), 0U);
}

}  // namespace
}  // namespace wake::decode
