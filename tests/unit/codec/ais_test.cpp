// AIS: 6-bit armouring and fill bits, sentence fields, multi-fragment reassembly (order,
// timeout, eviction), every decoded message type against gpsd's sample.aivdm decodings (values
// from its golden sample.aivdm.js.chk), and the not-available values that must never reach an
// observation.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "codec/ais.hpp"
#include "test_sentences.hpp"

namespace wake::codec {
namespace {

using testing::ClassA;
using testing::Payload;
using testing::sentence;
using testing::vdm;

// Lines of gpsd's test/sample.aivdm (its line numbers in brackets).
constexpr const char* type1_line = "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A";  // [10]
constexpr const char* type2_line = "!AIVDM,1,1,,B,25Cjtd0Oj;Jp7ilG7=UkKBoB0<06,0*60";  // [56]
constexpr const char* type3_line = "!AIVDM,1,1,,A,38Id705000rRVJhE7cl9n;160000,0*40";  // [78]
constexpr const char* type4_line = "!AIVDM,1,1,,A,402Fha0000Htt<tSF0l4Q@000d20,0*65";  // [1021]
constexpr const char* type5_part1 =
    "!AIVDM,2,1,1,A,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,0*1C";  // [124]
constexpr const char* type5_part2 = "!AIVDM,2,2,1,A,88888888880,2*25";                   // [125]
constexpr const char* type18_line = "!AIVDM,1,1,,A,B52K>;h00Fc>jpUlNV@ikwpUoP06,0*4C";   // [709]
constexpr const char* type19_line =
    "!AIVDM,1,1,,B,C5N3SRgPEnJGEBT>NhWAwwo862PaLELTBJ:V00000000S0D:R220,0*0B";             // [772]
constexpr const char* type24a_line = "!AIVDM,1,1,,A,H42O55i18tMET00000000000000,2*6D";     // [904]
constexpr const char* type24b_line = "!AIVDM,1,1,,A,H42O55lti4hhhilD3nink000?050,0*40";    // [910]
constexpr const char* type1_163_bits = "!AIVDM,1,1,,A,13aIkM@P00PJ@qPNL=e@0?wJ28JO,5*63";  // [1098]

/// Built payloads go in one sentence even when longer than the 82 characters of NMEA 0183
/// (type 5, 19): a case stays one line; the limit itself is the framing tests' business.
const nmea::ParseOptions one_sentence{.max_sentence_length = 200};

/// Decodes a single-sentence message (or fails the test).
ais::Decoded decode_one(const std::string& line) {
    ais::Decoder decoder{{}, one_sentence};
    const Result<std::optional<ais::Decoded>> r = decoder.push(line, 0.0);
    EXPECT_TRUE(r.has_value()) << line << ": " << (r ? "" : error_name(r.error()));
    if (!r || !r->has_value()) return {};
    return **r;
}

Error decode_error(const std::string& line) {
    ais::Decoder decoder{{}, one_sentence};
    const Result<std::optional<ais::Decoded>> r = decoder.push(line, 0.0);
    EXPECT_FALSE(r.has_value()) << line;
    return r ? Error::empty : r.error();
}

template <class T>
const T& as(const ais::Decoded& d) {
    static const T none{};
    const T* m = std::get_if<T>(&d.message);
    EXPECT_NE(m, nullptr) << "message is another type";
    return m != nullptr ? *m : none;
}

// ---------------------------------------------------------------------------------------------

TEST(AisBits, UnarmoursBothRangesOfTheAlphabet) {
    ais::Bits b;
    ASSERT_TRUE(b.append("0W`w", 0).has_value());
    EXPECT_EQ(b.size(), 24U);
    EXPECT_EQ(b.get(0, 6), 0U);    // '0'
    EXPECT_EQ(b.get(6, 6), 39U);   // 'W'
    EXPECT_EQ(b.get(12, 6), 40U);  // '`'
    EXPECT_EQ(b.get(18, 6), 63U);  // 'w'
}

TEST(AisBits, DropsFillBitsAndReadsSignedFields) {
    ais::Bits b;
    ASSERT_TRUE(b.append("w", 2).has_value());  // 111111, the last 2 are fill
    EXPECT_EQ(b.size(), 4U);
    EXPECT_EQ(b.get(0, 4), 15U);
    EXPECT_EQ(b.get_signed(0, 4), -1);
    EXPECT_EQ(b.get(4, 2), 0U) << "fill bits must not read back";
    ais::Bits c;
    ASSERT_TRUE(c.append("P0", 0).has_value());  // 100000 000000
    EXPECT_EQ(c.get_signed(0, 8), -128);
}

TEST(AisBits, ReadsAFieldCutShortAsTheBitsThatAreThere) {
    ais::Bits b;
    ASSERT_TRUE(b.append("w", 0).has_value());
    EXPECT_EQ(b.get(2, 8), 15U);  // 4 bits left, read as a 4-bit field
    EXPECT_EQ(b.get(6, 8), 0U);   // past the end
}

TEST(AisBits, ReadsSixBitTextUpToTheFirstAt) {
    struct Case {
        const char* legend;
        std::string text;
        std::string expected;
    };
    const Case cases[] = {
        {"padded with @", "PROGUY", "PROGUY"},
        {"trailing spaces dropped, leading kept", "  LEAD  TRAIL   ", "  LEAD  TRAIL"},
        {"@ ends the text even mid-field", "AB@@CD", "AB"},
        {"punctuation of the upper half", "A_B \"Q\\ Z", "A_B \"Q\\ Z"},
        {"all @: empty", "", ""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Payload p;
        p.text(c.text, 20);
        const auto [chars, fill] = p.armour();
        ais::Bits b;
        ASSERT_TRUE(b.append(chars, static_cast<unsigned>(fill)).has_value());
        EXPECT_EQ(b.text(0, 20), c.expected);
    }
}

TEST(AisBits, RejectsBadPayloads) {
    struct Case {
        const char* legend;
        std::string payload;
        unsigned fill;
        Error expected;
    };
    const Case cases[] = {
        {"'X' is between the two ranges", "15RX", 0, Error::bad_payload_character},
        {"'_' is between the two ranges", "1_", 0, Error::bad_payload_character},
        {"'x' is above them", "1x", 0, Error::bad_payload_character},
        {"fill bits 6", "15", 6, Error::bad_fill_bits},
        {"fill bits without a payload", "", 2, Error::bad_fill_bits},
        {"169 characters: 1014 bits, more than 5 slots carry", std::string(169, '0'), 0,
         Error::payload_too_long},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        ais::Bits b;
        const Result<void> r = b.append(c.payload, c.fill);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(error_name(r.error()), error_name(c.expected));
    }
    ais::Bits longest;
    EXPECT_TRUE(longest.append(std::string(168, '0'), 0).has_value()) << "1008 bits fit";
}

// ---------------------------------------------------------------------------------------------

TEST(AisFragment, ReadsTheSentenceFields) {
    const std::string line = sentence("BSVDO,2,1,7,B,55?MbV02;H;s,0", '!');
    const Result<ais::Fragment> f = ais::parse_fragment(line);  // views into `line`
    ASSERT_TRUE(f.has_value()) << error_name(f.error());
    EXPECT_EQ(f->talker, "BS");
    EXPECT_TRUE(f->own_ship);
    EXPECT_EQ(f->count, 2);
    EXPECT_EQ(f->number, 1);
    EXPECT_EQ(f->sequence_id, 7);
    EXPECT_EQ(f->channel, 'B');
    EXPECT_EQ(f->payload, "55?MbV02;H;s");
    EXPECT_EQ(f->fill_bits, 0);

    const std::string other = sentence("AIVDM,1,1,,,15RT,2", '!');
    const Result<ais::Fragment> g = ais::parse_fragment(other);
    ASSERT_TRUE(g.has_value());
    EXPECT_FALSE(g->sequence_id.has_value());
    EXPECT_EQ(g->channel, '\0');
    EXPECT_FALSE(g->own_ship);
}

TEST(AisFragment, RejectsMalformedSentences) {
    struct Case {
        const char* legend;
        std::string line;
        Error expected;
    };
    const Case cases[] = {
        {"bad checksum", "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4B", Error::bad_checksum},
        {"no start character (gpsd sample.aivdm [978])", "AIVDM,2,2,1,B,00000000000,2*26",
         Error::no_start},
        {"VDM with $", sentence("AIVDM,1,1,,A,15RT,0"), Error::unknown_sentence},
        {"formatter other than VDM/VDO", sentence("AIVDX,1,1,,A,15RT,0", '!'),
         Error::unknown_sentence},
        {"5 fields", sentence("AIVDM,1,1,,A,15RT", '!'), Error::too_few_fields},
        {"7 fields", sentence("AIVDM,1,1,,A,15RT,0,0", '!'), Error::too_many_fields},
        {"fragment count 0", sentence("AIVDM,0,1,,A,15RT,0", '!'), Error::bad_fragment},
        {"fragment count 10", sentence("AIVDM,10,1,,A,15RT,0", '!'), Error::bad_fragment},
        {"fragment number 3 of 2", sentence("AIVDM,2,3,1,A,15RT,0", '!'), Error::bad_fragment},
        {"fragment number 0", sentence("AIVDM,2,0,1,A,15RT,0", '!'), Error::bad_fragment},
        {"sequence id a letter", sentence("AIVDM,2,1,A,A,15RT,0", '!'), Error::bad_fragment},
        {"sequence id 12", sentence("AIVDM,2,1,12,A,15RT,0", '!'), Error::bad_fragment},
        {"channel of two letters", sentence("AIVDM,1,1,,AB,15RT,0", '!'), Error::bad_field},
        {"fill bits 6", sentence("AIVDM,1,1,,A,15RT,6", '!'), Error::bad_fill_bits},
        {"fill bits empty", sentence("AIVDM,1,1,,A,15RT,", '!'), Error::bad_fill_bits},
        {"fill bits before the last fragment", sentence("AIVDM,2,1,3,A,15RT,2", '!'),
         Error::bad_fill_bits},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const Result<ais::Fragment> f = ais::parse_fragment(c.line);
        ASSERT_FALSE(f.has_value());
        EXPECT_EQ(error_name(f.error()), error_name(c.expected));
    }
}

// ---------------------------------------------------------------------------------------------

TEST(AisDecode, Type1PositionReportMatchesGpsd) {
    const ais::Decoded d = decode_one(type1_line);
    const auto& m = as<ais::PositionReportA>(d);
    EXPECT_EQ(m.header.type, 1);
    EXPECT_EQ(m.header.repeat, 0);
    EXPECT_EQ(m.header.mmsi, 371798000U);
    EXPECT_EQ(m.nav_status, 0);
    EXPECT_EQ(m.rot_indicator, ais::rot_fast_left);  // gpsd: "turn":"fastleft"
    EXPECT_EQ(m.sog_tenth_kn, 123);
    EXPECT_TRUE(m.position_accuracy);
    EXPECT_EQ(m.lon_ten_thousandth_min, -74037230);  // -123.395383°
    EXPECT_EQ(m.lat_ten_thousandth_min, 29028980);   // 48.381633°
    EXPECT_EQ(m.cog_tenth_deg, 2240);
    EXPECT_EQ(m.heading_deg, 215);
    EXPECT_EQ(m.utc_second, 33);
    EXPECT_EQ(m.maneuver, 0);
    EXPECT_FALSE(m.raim);
    EXPECT_EQ(m.radio_status, 34017U);
    EXPECT_EQ(d.talker, "AI");
    EXPECT_EQ(d.channel, 'A');
    EXPECT_FALSE(d.own_ship);
}

TEST(AisDecode, Types2And3MatchGpsd) {
    const ais::Decoded two = decode_one(type2_line);
    const auto& m2 = as<ais::PositionReportA>(two);
    EXPECT_EQ(m2.header.type, 2);
    EXPECT_EQ(m2.header.mmsi, 356302000U);
    EXPECT_EQ(m2.rot_indicator, ais::rot_fast_right);
    EXPECT_EQ(m2.sog_tenth_kn, 139);
    EXPECT_EQ(m2.cog_tenth_deg, 877);
    EXPECT_EQ(m2.heading_deg, 91);
    EXPECT_EQ(m2.radio_status, 49158U);

    const ais::Decoded three = decode_one(type3_line);
    const auto& m3 = as<ais::PositionReportA>(three);
    EXPECT_EQ(m3.header.type, 3);
    EXPECT_EQ(m3.header.mmsi, 563808000U);
    EXPECT_EQ(m3.nav_status, 5);  // moored
    EXPECT_EQ(m3.rot_indicator, 0);
    EXPECT_EQ(m3.cog_tenth_deg, 2520);
    EXPECT_EQ(m3.heading_deg, 352);
    EXPECT_NEAR(m3.lat_ten_thousandth_min / 600000.0, 36.910000, 5e-7);
}

TEST(AisDecode, ARadioStatusCutShortDecodesAsGpsdDoes) {
    // gpsd accepts this 163-bit type 1 and prints "radio":1076 (the 14 bits there are).
    const ais::Decoded decoded = decode_one(type1_163_bits);
    const auto& m = as<ais::PositionReportA>(decoded);
    EXPECT_EQ(m.header.mmsi, 244740981U);
    EXPECT_EQ(m.radio_status, 1076U);
}

TEST(AisDecode, Type5StaticAndVoyageDataMatchesGpsd) {
    ais::Decoder decoder;
    const auto first = decoder.push(type5_part1, 0.0);
    ASSERT_TRUE(first.has_value());
    EXPECT_FALSE(first->has_value()) << "waits for fragment 2";
    const auto second = decoder.push(type5_part2, 0.1);
    ASSERT_TRUE(second.has_value()) << error_name(second.error());
    ASSERT_TRUE(second->has_value());
    const auto& m = as<ais::StaticVoyageData>(**second);
    EXPECT_EQ(m.header.type, 5);
    EXPECT_EQ(m.header.mmsi, 351759000U);
    EXPECT_EQ(m.imo, 9134270U);
    EXPECT_EQ(m.ais_version, 0);
    EXPECT_EQ(m.callsign, "3FOF8");
    EXPECT_EQ(m.name, "EVER DIADEM");
    EXPECT_EQ(m.ship_type, 70);
    EXPECT_EQ(m.dimensions.to_bow_m, 225);
    EXPECT_EQ(m.dimensions.to_stern_m, 70);
    EXPECT_EQ(m.dimensions.to_port_m, 1);
    EXPECT_EQ(m.dimensions.to_starboard_m, 31);
    EXPECT_EQ(m.epfd, 1);
    EXPECT_EQ(m.eta_month, 5);
    EXPECT_EQ(m.eta_day, 15);
    EXPECT_EQ(m.eta_hour, 14);
    EXPECT_EQ(m.eta_minute, 0);
    EXPECT_EQ(m.draught_tenth_m, 122);
    EXPECT_EQ(m.destination, "NEW YORK");
    EXPECT_FALSE(m.dte);
    EXPECT_EQ(decoder.pending(), 0U);
}

TEST(AisDecode, Type18ClassBPositionMatchesGpsd) {
    const ais::Decoded decoded = decode_one(type18_line);
    const auto& m = as<ais::PositionReportB>(decoded);
    EXPECT_EQ(m.header.mmsi, 338087471U);
    EXPECT_EQ(m.sog_tenth_kn, 1);
    EXPECT_FALSE(m.position_accuracy);
    EXPECT_NEAR(m.lon_ten_thousandth_min / 600000.0, -74.072132, 5e-7);
    EXPECT_NEAR(m.lat_ten_thousandth_min / 600000.0, 40.684540, 5e-7);
    EXPECT_EQ(m.cog_tenth_deg, 796);
    EXPECT_EQ(m.heading_deg, ais::heading_not_available);
    EXPECT_EQ(m.utc_second, 49);
    EXPECT_TRUE(m.cs_unit);
    EXPECT_FALSE(m.display);
    EXPECT_TRUE(m.dsc);
    EXPECT_TRUE(m.band);
    EXPECT_TRUE(m.accepts_message_22);
    EXPECT_TRUE(m.raim);
    EXPECT_EQ(m.radio_status, 917510U);
}

TEST(AisDecode, Type19ExtendedClassBMatchesGpsd) {
    const ais::Decoded decoded = decode_one(type19_line);
    const auto& m = as<ais::ExtendedReportB>(decoded);
    EXPECT_EQ(m.header.mmsi, 367059850U);
    EXPECT_EQ(m.reserved, 248);
    EXPECT_EQ(m.sog_tenth_kn, 87);
    EXPECT_NEAR(m.lon_ten_thousandth_min / 600000.0, -88.810392, 5e-7);
    EXPECT_NEAR(m.lat_ten_thousandth_min / 600000.0, 29.543695, 5e-7);
    EXPECT_EQ(m.cog_tenth_deg, 3359);
    EXPECT_EQ(m.utc_second, 46);
    EXPECT_EQ(m.regional, 4);
    EXPECT_EQ(m.name, "CAPT.J.RIMES");
    EXPECT_EQ(m.ship_type, 70);
    EXPECT_EQ(m.dimensions.to_bow_m, 5);
    EXPECT_EQ(m.dimensions.to_stern_m, 21);
    EXPECT_EQ(m.dimensions.to_port_m, 4);
    EXPECT_EQ(m.dimensions.to_starboard_m, 4);
    EXPECT_EQ(m.epfd, 1);
    EXPECT_FALSE(m.assigned);
}

TEST(AisDecode, Type24PartsAAndBMatchGpsd) {
    const ais::Decoded decoded_a = decode_one(type24a_line);
    const auto& a = as<ais::StaticDataA>(decoded_a);
    EXPECT_EQ(a.header.mmsi, 271041815U);
    EXPECT_EQ(a.name, "PROGUY");
    const ais::Decoded decoded_b = decode_one(type24b_line);
    const auto& b = as<ais::StaticDataB>(decoded_b);
    EXPECT_EQ(b.header.mmsi, 271041815U);
    EXPECT_EQ(b.ship_type, 60);
    EXPECT_EQ(b.vendor_id, "1D00014");
    EXPECT_EQ(b.unit_model, 12);
    EXPECT_EQ(b.serial_number, 199796U);
    EXPECT_EQ(b.callsign, "TC6163");
    EXPECT_EQ(b.dimensions.to_bow_m, 0);
    EXPECT_EQ(b.dimensions.to_stern_m, 15);
    EXPECT_EQ(b.dimensions.to_port_m, 0);
    EXPECT_EQ(b.dimensions.to_starboard_m, 5);
    EXPECT_FALSE(b.mothership_mmsi.has_value());
}

TEST(AisDecode, Type24BOfAnAuxiliaryCraftCarriesTheMothership) {
    // MMSI 98MIDxxxx (ITU-R M.585): bits 132..161 are the parent ship's MMSI, not dimensions.
    const ais::Decoded decoded =
        decode_one(vdm(testing::build_24b(981234567, 60, "TENDER", 0, 0, 0, 0, 271041815)));
    const auto& b = as<ais::StaticDataB>(decoded);
    ASSERT_TRUE(b.mothership_mmsi.has_value());
    EXPECT_EQ(*b.mothership_mmsi, 271041815U);
    EXPECT_EQ(b.dimensions.to_bow_m, 0);
    EXPECT_EQ(b.dimensions.to_stern_m, 0);
}

TEST(AisDecode, OtherTypesKeepTheirHeader) {
    const ais::Decoded decoded = decode_one(type4_line);
    const auto& m = as<ais::OtherMessage>(decoded);
    EXPECT_EQ(m.header.type, 4);
    EXPECT_EQ(m.header.mmsi, 2470052U);
}

TEST(AisDecode, RejectsUnknownTypesAndShortPayloads) {
    struct Case {
        const char* legend;
        Payload payload;
        Error expected;
    };
    const auto cut = [](Payload p, std::size_t bits) { return p.resize(bits); };
    const Case cases[] = {
        {"type 0 is not defined", Payload{}.u(0, 6).u(0, 2).u(1, 30).resize(168),
         Error::unknown_type},
        {"type 28 is reserved", Payload{}.u(28, 6).u(0, 2).u(1, 30).resize(168),
         Error::unknown_type},
        {"type 63", Payload{}.u(63, 6).u(0, 2).u(1, 30).resize(168), Error::unknown_type},
        {"fewer bits than a type", Payload{}.u(1, 4), Error::payload_too_short},
        {"type 1 of 162 bits", cut(testing::build(ClassA{}), 162), Error::payload_too_short},
        {"type 3 of 162 bits", cut(testing::build(ClassA{.type = 3}), 162),
         Error::payload_too_short},
        {"type 5 of 419 bits", cut(testing::build(testing::StaticVoyage{}), 419),
         Error::payload_too_short},
        {"type 18 of 167 bits", cut(testing::build(testing::ClassB{}), 167),
         Error::payload_too_short},
        {"type 19 of 311 bits", cut(testing::build(testing::ClassBExtended{}), 311),
         Error::payload_too_short},
        {"type 24A of 159 bits", cut(testing::build_24a(271041815, "PROGUY"), 159),
         Error::payload_too_short},
        {"type 24B of 167 bits", cut(testing::build_24b(271041815, 60, "TC6163", 0, 15, 0, 5), 167),
         Error::payload_too_short},
        {"type 4 without a whole header", Payload{}.u(4, 6).u(0, 2).u(1, 20),
         Error::payload_too_short},
        {"type 24 part 2 is not defined", Payload{}.u(24, 6).u(0, 2).u(1, 30).u(2, 2).resize(168),
         Error::bad_field},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(error_name(decode_error(vdm(c.payload))), error_name(c.expected));
    }
}

TEST(AisDecode, AcceptsTheShortestLengthsGpsdAccepts) {
    struct Case {
        const char* legend;
        Payload payload;
    };
    const auto cut = [](Payload p, std::size_t bits) { return p.resize(bits); };
    const Case cases[] = {
        {"type 1 of 163 bits", cut(testing::build(ClassA{}), 163)},
        {"type 5 of 420 bits: 70 characters, no fill",
         cut(testing::build(testing::StaticVoyage{}), 420)},
        {"type 24A of 160 bits", cut(testing::build_24a(271041815, "PROGUY"), 160)},
        {"type 1 longer than 168 bits: the surplus is ignored", cut(testing::build(ClassA{}), 174)},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        ais::Decoder decoder{{}, one_sentence};
        const auto r = decoder.push(vdm(c.payload), 0.0);
        ASSERT_TRUE(r.has_value()) << error_name(r.error());
        EXPECT_TRUE(r->has_value());
    }
}

// ---------------------------------------------------------------------------------------------

TEST(AisAssembler, JoinsInterleavedMessagesByChannelAndSequenceId) {
    // gpsd sample.aivdm [1011..1014], "channel multiplexing": two type 5 messages at once.
    const char* lines[] = {
        "!AIVDM,2,1,6,B,542M92h00001@<7;?G0PD4i@R0<tqA8tj37>220o0h:2240Ht50000000000,0*3B",
        "!AIVDM,2,1,2,A,542M92h00001@<7;?G0PD4i@R0<tqA8tj37>220o0h:2240Ht500000000000000,0*3C",
        "!AIVDM,2,2,2,A,0000002,2*24",
        "!AIVDM,2,2,6,B,00000000000,2*21",
    };
    // The second line is 88 characters, beyond the 82 of NMEA 0183, as in gpsd's corpus: the
    // default limit takes it, as gpsd does.
    ais::Decoder decoder;
    int messages = 0;
    for (const char* line : lines) {
        const auto r = decoder.push(line, 0.0);
        ASSERT_TRUE(r.has_value()) << line << ": " << error_name(r.error());
        if (r->has_value()) {
            EXPECT_EQ(as<ais::StaticVoyageData>(**r).name, "HEALTH CONTROL 13");
            ++messages;
        }
    }
    EXPECT_EQ(messages, 2);
    EXPECT_EQ(decoder.pending(), 0U);
}

TEST(AisAssembler, RejectsFragmentsOutOfOrder) {
    const Payload type5 = testing::build(testing::StaticVoyage{});
    const std::vector<std::string> three = testing::vdm_fragments(type5, 30, 3);  // 71 chars
    ASSERT_EQ(three.size(), 3U);
    struct Case {
        const char* legend;
        std::vector<std::string> lines;  // the last one gives the error
        Error expected;
    };
    const Case cases[] = {
        {"fragment 2 with no fragment 1", {three[1]}, Error::fragment_out_of_order},
        {"fragment 3 after fragment 1", {three[0], three[2]}, Error::fragment_out_of_order},
        {"fragment 2 twice", {three[0], three[1], three[1]}, Error::fragment_out_of_order},
        {"fragment 2 of another count",
         {three[0], sentence("AIVDM,2,2,3,A,0000,2", '!')},
         Error::fragment_out_of_order},
        {"fragment 2 on the other channel",
         {three[0], testing::vdm_fragments(type5, 30, 3, 'B')[1]},
         Error::fragment_out_of_order},
        {"fragment 2 with another sequence id",
         {three[0], testing::vdm_fragments(type5, 30, 4)[1]},
         Error::fragment_out_of_order},
        {"fragment 2 as VDO after a VDM fragment 1",
         {three[0], sentence("AIVDO,3,2,3,A,0000,0", '!')},
         Error::fragment_out_of_order},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        ais::Decoder decoder;
        for (std::size_t i = 0; i + 1 < c.lines.size(); ++i) {
            const auto r = decoder.push(c.lines[i], 0.0);
            ASSERT_TRUE(r.has_value()) << error_name(r.error());
        }
        const auto r = decoder.push(c.lines.back(), 0.0);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(error_name(r.error()), error_name(c.expected));
    }
}

TEST(AisAssembler, TimesOutAFragmentOfAnOldMessage) {
    ais::Decoder decoder{{.timeout_s = 5.0}};
    ASSERT_TRUE(decoder.push(type5_part1, 100.0).has_value());
    const auto late = decoder.push(type5_part2, 105.5);
    ASSERT_FALSE(late.has_value());
    EXPECT_EQ(late.error(), Error::fragment_timeout);
    EXPECT_EQ(decoder.pending(), 0U);

    ASSERT_TRUE(decoder.push(type5_part1, 200.0).has_value());
    const auto in_time = decoder.push(type5_part2, 204.9);
    ASSERT_TRUE(in_time.has_value());
    EXPECT_TRUE(in_time->has_value());
}

TEST(AisAssembler, DropsAndCountsMessagesThatStoppedComing) {
    ais::Decoder decoder{{.timeout_s = 5.0}};
    const Payload type5 = testing::build(testing::StaticVoyage{});
    ASSERT_TRUE(decoder.push(testing::vdm_fragments(type5, 40, 1)[0], 0.0).has_value());
    ASSERT_TRUE(decoder.push(testing::vdm_fragments(type5, 40, 2)[0], 1.0).has_value());
    EXPECT_EQ(decoder.pending(), 2U);
    // A fragment of anything, later: both stale messages go, counted, without an error.
    ASSERT_TRUE(decoder.push(testing::vdm_fragments(type5, 40, 3)[0], 10.0).has_value());
    EXPECT_EQ(decoder.pending(), 1U);
    EXPECT_EQ(decoder.stats().timed_out, 2U);
}

TEST(AisAssembler, EvictsTheOldestWhenFull) {
    ais::Decoder decoder{{.timeout_s = 60.0, .max_pending = 2}};
    const Payload type5 = testing::build(testing::StaticVoyage{});
    for (int id = 1; id <= 3; ++id) {
        ASSERT_TRUE(decoder.push(testing::vdm_fragments(type5, 40, id)[0], id).has_value());
    }
    EXPECT_EQ(decoder.pending(), 2U);
    EXPECT_EQ(decoder.stats().evicted, 1U);
    const auto evicted = decoder.push(testing::vdm_fragments(type5, 40, 1)[1], 4.0);
    ASSERT_FALSE(evicted.has_value());
    EXPECT_EQ(evicted.error(), Error::fragment_out_of_order);
    const auto kept = decoder.push(testing::vdm_fragments(type5, 40, 3)[1], 4.0);
    ASSERT_TRUE(kept.has_value()) << error_name(kept.error());
    EXPECT_TRUE(kept->has_value());
}

TEST(AisAssembler, CountsAMessageAbandonedForANewOne) {
    ais::Decoder decoder;
    ASSERT_TRUE(decoder.push(type5_part1, 0.0).has_value());
    ASSERT_TRUE(decoder.push(type5_part1, 0.5).has_value());
    EXPECT_EQ(decoder.stats().abandoned, 1U);
    EXPECT_EQ(decoder.pending(), 1U);
    const auto r = decoder.push(type5_part2, 0.6);
    ASSERT_TRUE(r.has_value());
    EXPECT_TRUE(r->has_value());
}

TEST(AisAssembler, AcceptsMultiSentenceMessagesWithoutSequenceId) {
    const Payload type5 = testing::build(testing::StaticVoyage{});
    const auto [chars, fill] = type5.armour();
    ais::Decoder decoder;
    ASSERT_TRUE(
        decoder.push(sentence("AIVDM,2,1,,A," + chars.substr(0, 40) + ",0", '!'), 0.0).has_value());
    const auto r = decoder.push(
        sentence("AIVDM,2,2,,A," + chars.substr(40) + "," + std::to_string(fill), '!'), 0.0);
    ASSERT_TRUE(r.has_value()) << error_name(r.error());
    ASSERT_TRUE(r->has_value());
    EXPECT_EQ(as<ais::StaticVoyageData>(**r).name, "EVER DIADEM");
}

TEST(AisAssembler, DropsAMessageWithABadFragment) {
    ais::Decoder decoder;
    ASSERT_TRUE(decoder.push(type5_part1, 0.0).has_value());
    const auto r = decoder.push(sentence("AIVDM,2,2,1,A,88x8,2", '!'), 0.0);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error(), Error::bad_payload_character);
    EXPECT_EQ(decoder.pending(), 0U);
}

// ---------------------------------------------------------------------------------------------

TEST(AisObservation, PositionReportGivesPositionAndMotion) {
    const Result<Observation> o = ais::to_observation(decode_one(type1_line));
    ASSERT_TRUE(o.has_value());
    EXPECT_EQ(o->identity, Identity::mmsi);
    EXPECT_EQ(o->mmsi, 371798000U);
    EXPECT_EQ(o->talker, "AI");
    EXPECT_EQ(o->sentence, "VDM:1");
    EXPECT_NEAR(*o->lon_deg, -123.3953833, 1e-7);
    EXPECT_NEAR(*o->lat_deg, 48.3816333, 1e-7);
    EXPECT_DOUBLE_EQ(*o->sog_kn, 12.3);
    EXPECT_DOUBLE_EQ(*o->cog_true_deg, 224.0);
    EXPECT_DOUBLE_EQ(*o->heading_true_deg, 215.0);
    EXPECT_FALSE(o->rot_deg_per_min.has_value()) << "fastleft has no value";
    EXPECT_FALSE(o->name.has_value());
}

TEST(AisObservation, OwnShipFromVdoKeepsItsMmsi) {
    ClassA m;
    m.mmsi = 232001234;
    const Result<Observation> o =
        ais::to_observation(decode_one(vdm(testing::build(m), 'A', "AIVDO")));
    ASSERT_TRUE(o.has_value());
    EXPECT_EQ(o->identity, Identity::own_ship);
    EXPECT_EQ(o->mmsi, 232001234U);
    EXPECT_EQ(o->sentence, "VDO:1");
}

// Not-available codes stay empty silently; values out of range are dropped and named, and the
// report keeps its other fields.
TEST(AisObservation, NotAvailableValuesStayEmptyAndOutOfRangeOnesAreDropped) {
    struct Case {
        const char* legend;
        ClassA message;
        bool position, sog, cog, heading, rot;
        std::optional<DroppedField> dropped = std::nullopt;
    };
    const Case cases[] = {
        {"all available", ClassA{}, true, true, true, true, true},
        {"heading 511", ClassA{.heading = 511}, true, true, true, false, true},
        {"heading 360..510 is no heading either", ClassA{.heading = 400}, true, true, true, false,
         true, DroppedField::heading_true},
        {"SOG 1023", ClassA{.sog = 1023}, true, false, true, true, true},
        {"COG 3600", ClassA{.cog = 3600}, true, true, false, true, true},
        {"COG 3601 is out of range", ClassA{.cog = 3601}, true, true, false, true, true,
         DroppedField::cog},
        {"longitude 181°", ClassA{.lon = 181 * 600000}, false, true, true, true, true},
        {"latitude 91°", ClassA{.lat = 91 * 600000}, false, true, true, true, true},
        {"latitude 95°", ClassA{.lat = 95 * 600000}, false, true, true, true, true,
         DroppedField::position},
        {"longitude -190°", ClassA{.lon = -190 * 600000}, false, true, true, true, true,
         DroppedField::position},
        {"ROT -128", ClassA{.rot = -128}, true, true, true, true, false},
        {"ROT 127: faster than 5°/30 s to starboard", ClassA{.rot = 127}, true, true, true, true,
         false},
        {"ROT -127: faster than 5°/30 s to port", ClassA{.rot = -127}, true, true, true, true,
         false},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const Result<Observation> o =
            ais::to_observation(decode_one(vdm(testing::build(c.message))));
        ASSERT_TRUE(o.has_value());
        EXPECT_EQ(o->lat_deg.has_value(), c.position);
        EXPECT_EQ(o->lon_deg.has_value(), c.position);
        EXPECT_EQ(o->sog_kn.has_value(), c.sog);
        EXPECT_EQ(o->cog_true_deg.has_value(), c.cog);
        EXPECT_EQ(o->heading_true_deg.has_value(), c.heading);
        EXPECT_EQ(o->rot_deg_per_min.has_value(), c.rot);
        if (c.dropped) {
            ASSERT_EQ(o->dropped.size(), 1U);
            EXPECT_EQ(dropped_field_name(o->dropped.begin()->field),
                      dropped_field_name(*c.dropped));
            EXPECT_EQ(o->dropped.begin()->reason, DropReason::out_of_range);
        } else {
            EXPECT_TRUE(o->dropped.empty());
        }
    }
}

TEST(AisObservation, RateOfTurnIsTheSquaredIndicatorWithItsSign) {
    struct Case {
        const char* legend;
        int indicator;
        double deg_per_min;
    };
    const Case cases[] = {
        {"not turning", 0, 0.0},
        {"slowest to starboard", 1, std::pow(1 / 4.733, 2)},
        {"to port", -50, -std::pow(50 / 4.733, 2)},
        {"fastest with a value: 708.7°/min", 126, std::pow(126 / 4.733, 2)},
        {"fastest to port with a value", -126, -std::pow(126 / 4.733, 2)},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const Result<Observation> o =
            ais::to_observation(decode_one(vdm(testing::build(ClassA{.rot = c.indicator}))));
        ASSERT_TRUE(o.has_value());
        ASSERT_TRUE(o->rot_deg_per_min.has_value());
        EXPECT_NEAR(*o->rot_deg_per_min, c.deg_per_min, 1e-9);
    }
}

TEST(AisObservation, SpeedCode1022IsItsLowerBound) {
    const Result<Observation> o =
        ais::to_observation(decode_one(vdm(testing::build(ClassA{.sog = 1022}))));
    ASSERT_TRUE(o.has_value());
    EXPECT_DOUBLE_EQ(*o->sog_kn, 102.2);
}

TEST(AisObservation, StaticDataGivesNameTypeAndDimensions) {
    ais::Decoder decoder;
    ASSERT_TRUE(decoder.push(type5_part1, 0.0).has_value());
    const auto d = decoder.push(type5_part2, 0.0);
    ASSERT_TRUE(d.has_value() && d->has_value());
    const Result<Observation> o = ais::to_observation(**d);
    ASSERT_TRUE(o.has_value());
    EXPECT_EQ(o->sentence, "VDM:5");
    EXPECT_EQ(o->name, "EVER DIADEM");
    EXPECT_EQ(o->callsign, "3FOF8");
    EXPECT_EQ(o->ship_type, 70U);
    EXPECT_EQ(o->to_bow_m, 225.0);
    EXPECT_EQ(o->to_stern_m, 70.0);
    EXPECT_EQ(o->to_port_m, 1.0);
    EXPECT_EQ(o->to_starboard_m, 31.0);
    EXPECT_DOUBLE_EQ(*o->draught_m, 12.2);
    EXPECT_FALSE(o->lat_deg.has_value());
}

TEST(AisObservation, StaticDataNotAvailableStaysEmpty) {
    testing::StaticVoyage m;
    m.name = "";
    m.callsign = "";
    m.ship_type = 0;
    m.to_bow = m.to_stern = m.to_port = m.to_starboard = 0;
    m.draught = 0;
    const auto fragments = testing::vdm_fragments(testing::build(m), 60, 1);
    ais::Decoder decoder;
    ASSERT_TRUE(decoder.push(fragments[0], 0.0).has_value());
    const auto d = decoder.push(fragments[1], 0.0);
    ASSERT_TRUE(d.has_value() && d->has_value());
    const Result<Observation> o = ais::to_observation(**d);
    ASSERT_TRUE(o.has_value());
    EXPECT_FALSE(o->name || o->callsign || o->ship_type || o->to_bow_m || o->to_stern_m ||
                 o->to_port_m || o->to_starboard_m || o->draught_m);
}

TEST(AisObservation, ClassBReportsAndStaticParts) {
    const Result<Observation> b18 = ais::to_observation(decode_one(type18_line));
    ASSERT_TRUE(b18.has_value());
    EXPECT_NEAR(*b18->lat_deg, 40.684540, 5e-7);
    EXPECT_DOUBLE_EQ(*b18->sog_kn, 0.1);
    EXPECT_FALSE(b18->heading_true_deg.has_value()) << "heading 511";

    const Result<Observation> b19 = ais::to_observation(decode_one(type19_line));
    ASSERT_TRUE(b19.has_value());
    EXPECT_NEAR(*b19->lon_deg, -88.810392, 5e-7);
    EXPECT_EQ(b19->name, "CAPT.J.RIMES");
    EXPECT_EQ(b19->ship_type, 70U);
    EXPECT_EQ(b19->to_stern_m, 21.0);

    const Result<Observation> a = ais::to_observation(decode_one(type24a_line));
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->name, "PROGUY");
    EXPECT_FALSE(a->ship_type.has_value());

    const Result<Observation> b = ais::to_observation(decode_one(type24b_line));
    ASSERT_TRUE(b.has_value());
    EXPECT_FALSE(b->name.has_value());
    EXPECT_EQ(b->ship_type, 60U);
    EXPECT_EQ(b->callsign, "TC6163");
    EXPECT_EQ(b->to_bow_m, 0.0);
    EXPECT_EQ(b->to_stern_m, 15.0);
    EXPECT_EQ(b->to_starboard_m, 5.0);

    const Result<Observation> aux = ais::to_observation(
        decode_one(vdm(testing::build_24b(981234567, 0, "TENDER", 0, 0, 0, 0, 271041815))));
    ASSERT_TRUE(aux.has_value());
    EXPECT_EQ(aux->mothership_mmsi, 271041815U);
    EXPECT_FALSE(aux->to_bow_m.has_value());
    EXPECT_FALSE(aux->ship_type.has_value()) << "ship type 0 is not available";
}

TEST(AisObservation, OtherTypesAreUnsupported) {
    const Result<Observation> o = ais::to_observation(decode_one(type4_line));
    ASSERT_FALSE(o.has_value());
    EXPECT_EQ(o.error(), Error::unsupported_type);
}

TEST(AisDecoder, AnEightySixCharacterFirstFragmentKeepsTheShipsName) {
    // A first fragment of 86 characters with CRLF, as AIS receivers send them; with the old
    // 82-character limit it was too_long, its second fragment then fragment_out_of_order, and
    // the name was lost. gpsdecode -j names the ship HOURIN NO.3 from these two lines.
    ais::Decoder decoder;
    const auto first = decoder.push(
        "!AIVDM,2,1,0,A,56K2=I02ADS``C;W3J0PuE8Tr0pvs>222222221@6`8376630:2T81SP`3iQ`888,0*51\r\n",
        0.0);
    ASSERT_TRUE(first.has_value()) << error_name(first.error());
    EXPECT_FALSE(first->has_value()) << "the message has a second fragment";
    const auto second = decoder.push("!AIVDM,2,2,0,A,8888880,2*24\r\n", 0.1);
    ASSERT_TRUE(second.has_value()) << error_name(second.error());
    ASSERT_TRUE(second->has_value());
    const auto& m = as<ais::StaticVoyageData>(**second);
    EXPECT_EQ(m.header.mmsi, 431000932U);
    EXPECT_EQ(m.name, "HOURIN NO.3");
    EXPECT_EQ(m.callsign, "JD2906");
}

}  // namespace
}  // namespace wake::codec
