// candump's forms, as can-utils writes them and canboat's samples hold them (../shared/corpora/
// canboat): the -l log, the screen form, candump 4.0's; and what is not a frame.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "codec/candump.hpp"

namespace wake::codec::candump {
namespace {

Line parsed(std::string_view text) {
    const auto r = parse_line(text);
    EXPECT_TRUE(r.has_value()) << text;
    EXPECT_TRUE(r.has_value() && r->has_value()) << text;
    return r.has_value() && r->has_value() ? **r : Line{};
}

TEST(Candump, ReadsTheLogForm) {
    const Line l = parsed("(1502984866.421964) slcan0 09F112CC#FF725AFF7FFF7FFD");
    ASSERT_TRUE(l.time_s);
    EXPECT_DOUBLE_EQ(*l.time_s, 1502984866.421964);
    EXPECT_EQ(l.interface, "slcan0");
    EXPECT_TRUE(l.frame.extended);
    EXPECT_EQ(l.frame.id, 0x09F112CCU);
    ASSERT_EQ(l.frame.length, 8);
    EXPECT_EQ(l.frame.data[0], 0xFF);
    EXPECT_EQ(l.frame.data[7], 0xFD);
    // Standard ids, remote requests, empty frames, CAN FD, an error frame, dots between bytes.
    const Line standard = parsed("(0.5) vcan0 123#DEADBEEF");
    EXPECT_FALSE(standard.frame.extended);
    EXPECT_EQ(standard.frame.id, 0x123U);
    EXPECT_EQ(standard.frame.length, 4);
    const Line rtr = parsed("(0.5) vcan0 123#R");
    EXPECT_TRUE(rtr.frame.rtr);
    const Line rtr_len = parsed("(0.5) vcan0 123#R3");
    EXPECT_EQ(rtr_len.frame.length, 3);
    EXPECT_EQ(parsed("(0.5) vcan0 09F80101#").frame.length, 0);
    const Line fd = parsed("(0.5) vcan0 09F80101##1" + std::string(24, 'A'));
    EXPECT_TRUE(fd.frame.fd);
    EXPECT_EQ(fd.frame.fd_flags, 1);  // bit rate switch
    EXPECT_EQ(fd.frame.length, 12);
    const Line err = parsed("(0.5) vcan0 20000080#0000000000000000");
    EXPECT_TRUE(err.frame.error);
    EXPECT_EQ(err.frame.id, 0x80U);
    EXPECT_EQ(parsed("(0.5) vcan0 123#DE.AD.BE.EF").frame.length, 4);
}

TEST(Candump, ReadsTheScreenFormAndTheOldOne) {
    const Line screen = parsed("  can0  09F8027F   [8]  00 FC FF FF 00 00 FF FF");
    EXPECT_FALSE(screen.time_s);
    EXPECT_EQ(screen.interface, "can0");
    EXPECT_EQ(screen.frame.id, 0x09F8027FU);
    EXPECT_EQ(screen.frame.length, 8);
    EXPECT_EQ(screen.frame.data[1], 0xFC);
    const Line remote = parsed("  can0  123   [4]  remote request");
    EXPECT_TRUE(remote.frame.rtr);
    EXPECT_EQ(remote.frame.length, 4);
    const Line stamped = parsed(" (000.000123)  can0  123   [2]  01 02   '..'");
    EXPECT_DOUBLE_EQ(*stamped.time_s, 0.000123);
    EXPECT_EQ(stamped.frame.length, 2);
    const Line old = parsed("<0x18eeff01> [8] 05 a0 be 1c 00 a0 a0 c0 ");
    EXPECT_TRUE(old.frame.extended);
    EXPECT_EQ(old.frame.id, 0x18EEFF01U);
    EXPECT_EQ(old.frame.data[7], 0xC0);
    EXPECT_EQ(old.interface, "");
}

TEST(Candump, SkipsCommentsAndHeadersAndRejectsWhatIsNotAFrame) {
    for (const char* nothing :
         {"", "   ", "# candump sample", "interface = can0, family = 29, type = 3, proto = 1"}) {
        const auto r = parse_line(nothing);
        ASSERT_TRUE(r.has_value()) << nothing;
        EXPECT_FALSE(r->has_value()) << nothing;
    }
    for (const char* bad :
         {"(x) can0 123#00", "(1) can0 12345#00", "(1) can0 123#0", "(1) can0 123#GG",
          "(1) can0 123#000102030405060708", "can0 123 [9] 00", "(1) can0", "  can0  123   [2]  01",
          "<0x18eeff01 [8] 00", "$GPRMC,1,2,3*00", "(1) can0 123#00 trailing",
          "  can0  123   [4]  remote51 19"}) {
        const auto r = parse_line(bad);
        ASSERT_FALSE(r.has_value()) << bad;
        EXPECT_EQ(r.error(), Error::bad_frame) << bad;
    }
}

struct StampCase {
    const char* legend;
    std::string line;
    Error expected;
};

const StampCase stamp_cases[] = {
    {"inf: from_chars reads it, candump never writes it", "(inf) can0 123#00", Error::bad_frame},
    {"infinity", "(infinity) can0 123#00", Error::bad_frame},
    {"nan", "(nan) can0 123#00", Error::bad_frame},
    {"an exponent", "(1e5) can0 123#00", Error::bad_frame},
    {"a sign", "(+1.0) can0 123#00", Error::bad_frame},
    {"negative", "(-1.0) can0 123#00", Error::bad_frame},
    {"hexadecimal", "(0x10) can0 123#00", Error::bad_frame},
    {"no digits before the dot", "(.5) can0 123#00", Error::bad_frame},
    {"no digits after the dot", "(1.) can0 123#00", Error::bad_frame},
    {"two dots", "(1.2.3) can0 123#00", Error::bad_frame},
    {"1e10 s, the year 2286", "(10000000000.0) can0 123#00", Error::out_of_range},
    {"2^32 s, the first second beyond the bound", "(4294967296.000000) can0 123#00",
     Error::out_of_range},
    {"too many digits for a double", "(" + std::string(400, '9') + ".0) can0 123#00",
     Error::out_of_range},
    {"the screen form's stamp too", " (10000000000.000000)  can0  123   [1]  01",
     Error::out_of_range},
};

TEST(Candump, AStampIsDigitsADotAndDigitsBefore2106) {
    for (const StampCase& c : stamp_cases) {
        SCOPED_TRACE(c.legend);
        const auto r = parse_line(c.line);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error(), c.expected);
    }
    EXPECT_DOUBLE_EQ(*parsed("(4294967295.999999) can0 123#00").time_s, 4294967295.999999);
    EXPECT_DOUBLE_EQ(*parsed("(7) can0 123#00").time_s, 7.0);  // as the tests' own logs write
}

TEST(Candump, ALineOverItsLimitIsTooLong) {
    // candump writes about 310 bytes at most; 1,024 are read, padding included.
    const std::string frame = "(1.0) can0 123#00";
    const std::string at_limit = frame + std::string(max_line_bytes - frame.size(), ' ');
    EXPECT_EQ(parsed(at_limit).frame.length, 1);
    const auto over = parse_line(at_limit + " ");
    ASSERT_FALSE(over.has_value());
    EXPECT_EQ(over.error(), Error::too_long);
    const auto comment = parse_line("#" + std::string(max_line_bytes, 'x'));
    ASSERT_FALSE(comment.has_value());
    EXPECT_EQ(comment.error(), Error::too_long);
}

TEST(Candump, WritesWhatItReadsBack) {
    for (const char* text :
         {"(1502984866.421964) slcan0 09F112CC#FF725AFF7FFF7FFD", "(0000000001.000000) vcan0 123#R",
          "(0000000002.500000) vcan0 7FF#", "(0000000003.000001) vcan0 20000080#0102",
          "(0000000004.000000) vcan0 123##3"
          "00112233445566778899AABB"}) {
        const Line l = parsed(text);
        EXPECT_EQ(parse_line(format_log_line(*l.time_s, l.interface, l.frame))->value().frame.id,
                  l.frame.id);
        EXPECT_EQ(format_log_line(*l.time_s, l.interface, l.frame).substr(20),
                  std::string{text}.substr(std::string{text}.find(' ') + 1))
            << text;
    }
}

TEST(Candump, EveryLineOfCanboatsSamplesIsReadOrSkipped) {
    const std::string dir = std::string{WAKE_SOURCE_DIR} + "/../shared/corpora/canboat/";
    for (const char* file : {"candumpSample1.txt", "candumpSample2.txt", "candumpSample3.txt",
                             "candump-fast.txt", "actisense-522.candump.log"}) {
        SCOPED_TRACE(file);
        std::ifstream in{dir + file};
        ASSERT_TRUE(in) << "missing " << dir << file;
        std::string line;
        std::size_t frames = 0;
        std::size_t lines = 0;
        std::size_t content = 0;
        while (std::getline(in, line)) {
            ++lines;
            const auto r = parse_line(line);
            ASSERT_TRUE(r.has_value()) << lines << ": " << line;
            frames += r->has_value() ? 1U : 0U;
            const std::string_view t = line;
            const auto first = t.find_first_not_of(" \t\r");
            if (first != std::string_view::npos && t[first] != '#' &&
                t.substr(first, 11) != "interface =") {
                ++content;
            }
        }
        // Every line with something on it is a frame.
        EXPECT_EQ(frames, content);
        EXPECT_GT(frames, 20U);
    }
}

}  // namespace
}  // namespace wake::codec::candump
