// IEC 61162-450 framing: the UdPbC datagram header and NMEA 0183 v4.10 tag blocks, accepted
// with their source, and rejected with exact reasons when malformed.
#include <gtest/gtest.h>

#include <string>

#include "codec/iec61162_450.hpp"
#include "test_sentences.hpp"

namespace wake::codec {
namespace {

using testing::sentence;
using testing::tag_block;

TEST(Iec61162450Header, IsRecognisedAndStripped) {
    struct Case {
        const char* legend;
        std::string datagram;
        bool has_header;
        std::string rest;
    };
    const std::string hdt = sentence("HEHDT,274.1,T");
    const Case cases[] = {
        {"UdPbC and NUL before a sentence", std::string("UdPbC\0", 6) + hdt, true, hdt},
        {"plain NMEA 0183 over UDP", hdt, false, hdt},
        {"UdPbC without its NUL is not the header", "UdPbC" + hdt, false, "UdPbC" + hdt},
        {"binary-image token RaUdP is not a sentence datagram", std::string("RaUdP\0", 6), false,
         std::string("RaUdP\0", 6)},
        {"header alone", std::string("UdPbC\0", 6), true, ""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(iec450::has_udpbc_header(c.datagram), c.has_header);
        EXPECT_EQ(iec450::strip_udpbc_header(c.datagram), c.rest);
    }
}

TEST(Iec61162450TagBlock, SplitsSourceTimeAndSentence) {
    // A line of the Norwegian Coastal Administration's open AIS feed (as quoted in pyais's
    // tests): source and UNIX time, checksum 0B over "s:2573135,c:1671620143".
    const std::string kystverket =
        "\\s:2573135,c:1671620143*0B\\!AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0*5C";
    const Result<iec450::Tagged> t = iec450::split_tag_block(kystverket);
    ASSERT_TRUE(t.has_value()) << error_name(t.error());
    EXPECT_TRUE(t->has_tag_block);
    EXPECT_EQ(t->tags.source, "2573135");
    EXPECT_EQ(t->tags.unix_time, 1671620143);
    EXPECT_EQ(t->sentence, "!AIVDM,1,1,,B,177KQJ5000G?tO`K>RA1wUbN0TKH,0*5C");
}

TEST(Iec61162450TagBlock, ReadsEveryParameter) {
    const std::string line =
        tag_block("s:GP0001,d:EI0002,g:1-2-137,t:hello,c:1700000000,r:42,n:7,x:unknown") +
        sentence("GPHDT,1.0,T");
    const Result<iec450::Tagged> t = iec450::split_tag_block(line);
    ASSERT_TRUE(t.has_value()) << error_name(t.error());
    EXPECT_EQ(t->tags.source, "GP0001");
    EXPECT_EQ(t->tags.destination, "EI0002");
    EXPECT_EQ(t->tags.group, "1-2-137");  // accepted, not interpreted
    EXPECT_EQ(t->tags.text, "hello");
    EXPECT_EQ(t->tags.unix_time, 1700000000);
    EXPECT_EQ(t->tags.relative_time, 42);
    EXPECT_EQ(t->tags.line_count, 7);
    EXPECT_EQ(t->sentence, sentence("GPHDT,1.0,T"));
}

TEST(Iec61162450TagBlock, PassesALineWithoutOneThrough) {
    const std::string line = sentence("GPHDT,1.0,T");
    const Result<iec450::Tagged> t = iec450::split_tag_block(line);
    ASSERT_TRUE(t.has_value());
    EXPECT_FALSE(t->has_tag_block);
    EXPECT_EQ(t->sentence, line);
    EXPECT_TRUE(t->tags.source.empty());
}

TEST(Iec61162450TagBlock, RejectsMalformedBlocks) {
    struct Case {
        const char* legend;
        std::string line;
        Error expected;
    };
    const std::string hdt = sentence("HEHDT,274.1,T");
    const Case cases[] = {
        {"checksum off by one", "\\s:GP0001*5E\\" + hdt, Error::bad_tag_block_checksum},
        // NemaStudio 1.32 (its manual's example \s:HE0002,c:1474107266,n:5*20\) folds the
        // opening backslash into the checksum; NMEA 0183 v4.10 does not.
        {"checksum that counts the opening backslash", "\\s:HE0002,c:1474107266,n:5*20\\" + hdt,
         Error::bad_tag_block_checksum},
        {"no closing backslash", "\\s:GP0001*5F" + hdt, Error::bad_tag_block},
        {"no checksum", "\\s:GP0001\\" + hdt, Error::bad_tag_block},
        {"checksum not hex", "\\s:GP0001*ZZ\\" + hdt, Error::bad_tag_block},
        {"parameter without a colon", tag_block("sGP0001") + hdt, Error::bad_tag_block},
        {"empty parameter", tag_block("s:GP0001,,c:1") + hdt, Error::bad_tag_block},
        {"time not a number", tag_block("c:12x4") + hdt, Error::bad_tag_block},
        {"line count empty", tag_block("n:") + hdt, Error::bad_tag_block},
        {"a source of 65 characters: it would become a vessel key",
         tag_block("s:" + std::string(65, 'G')) + hdt, Error::string_too_long},
        {"a tag block longer than any sentence, never closed", "\\s:" + std::string(200, 'G') + hdt,
         Error::string_too_long},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const Result<iec450::Tagged> t = iec450::split_tag_block(c.line);
        ASSERT_FALSE(t.has_value());
        EXPECT_EQ(error_name(t.error()), error_name(c.expected));
    }
}

}  // namespace
}  // namespace wake::codec
