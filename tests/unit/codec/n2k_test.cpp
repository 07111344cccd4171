// NMEA 2000: identifiers, fast packets put together in any order and bounded, and the PGNs of a
// vessel's state. The real frames are from canboat's candumpSample3.txt (../shared/corpora/
// canboat), with the values canboat's own decoder (@canboat/canboatjs analyzerjs) gives them.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/candump.hpp"
#include "codec/n2k.hpp"

namespace wake::codec::n2k {
namespace {

constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr double kn_per_mps = 3600.0 / 1852.0;

CanFrame frame(std::string_view candump_line) {
    const auto r = candump::parse_line(candump_line);
    EXPECT_TRUE(r.has_value() && r->has_value()) << candump_line;
    return r.has_value() && r->has_value() ? (*r)->frame : CanFrame{};
}

TEST(N2kCanId, SplitsPdu2AndPdu1Identifiers) {
    const CanId heading = parse_can_id(0x09F112CC);
    EXPECT_EQ(heading.priority, 2);
    EXPECT_EQ(heading.pgn, 127250U);
    EXPECT_EQ(heading.source, 204);
    EXPECT_EQ(heading.destination, 255);
    // PDU1 (PF < 240): the PS byte is the destination, not part of the PGN.
    const CanId request = parse_can_id(0x18EA2301);
    EXPECT_EQ(request.priority, 6);
    EXPECT_EQ(request.pgn, 59904U);
    EXPECT_EQ(request.destination, 0x23);
    EXPECT_EQ(request.source, 1);
    const CanId claim = parse_can_id(0x18EEFF01);
    EXPECT_EQ(claim.pgn, 60928U);
    EXPECT_EQ(claim.destination, 255);
    for (const std::uint32_t id :
         {0x09F112CCU, 0x18EA2301U, 0x18EEFF01U, 0x11F80E2BU, 0x1DEF0123U}) {
        EXPECT_EQ(make_can_id(parse_can_id(id)), id) << std::hex << id;
    }
}

TEST(N2kPgn, VesselHeadingMagneticWithoutVariationIsMagneticOnly) {
    // canboat: Heading 2.3154 rad, Reference Magnetic; deviation and variation not available.
    Decoder d;
    const auto r = d.decode_frame(frame("(1502984866.421964) slcan0 09F112CC#FF725AFF7FFF7FFD"), 0);
    ASSERT_TRUE(r.has_value()) << error_name(r.error());
    ASSERT_TRUE(r->has_value());
    const Observation& o = **r;
    EXPECT_EQ(o.identity, Identity::own_ship);
    EXPECT_EQ(o.sentence, "127250");
    EXPECT_EQ(o.can_source, std::optional<std::uint8_t>{204});
    ASSERT_TRUE(o.heading_magnetic_deg);
    EXPECT_NEAR(*o.heading_magnetic_deg, 2.3154 * deg_per_rad, 1e-9);
    EXPECT_FALSE(o.heading_true_deg);
    EXPECT_FALSE(o.magnetic_variation_deg);
}

TEST(N2kPgn, VesselHeadingMagneticWithDeviationAndVariationGivesTrue) {
    // heading 1.0000 rad, deviation −0.0100, variation +0.0500, reference magnetic (1).
    CanFrame f;
    f.id = 0x09F11201;
    f.extended = true;
    f.length = 8;
    const std::uint8_t bytes[8] = {0x00, 0x10, 0x27, 0x9C, 0xFF, 0xF4, 0x01, 0xFD};
    std::copy(std::begin(bytes), std::end(bytes), f.data.begin());
    Decoder d;
    const auto r = d.decode_frame(f, 0);
    ASSERT_TRUE(r.has_value() && r->has_value());
    const double magnetic = (1.0 - 0.01) * deg_per_rad;
    EXPECT_NEAR(*(*r)->heading_magnetic_deg, magnetic, 1e-9);
    EXPECT_NEAR(*(*r)->magnetic_variation_deg, 0.05 * deg_per_rad, 1e-9);
    EXPECT_NEAR(*(*r)->heading_true_deg, magnetic + 0.05 * deg_per_rad, 1e-9);
}

TEST(N2kPgn, RateOfTurnPositionAndCogSogAsCanboatReadsThem) {
    Decoder d;
    const auto rot = d.decode_frame(frame("(1) slcan0 09F113CC#FFD4E10000FFFFFF"), 0);
    ASSERT_TRUE(rot.has_value() && rot->has_value());
    // canboat: Rate 0.00180662 rad/s (57812 × 3.125e-08, printed to 8 places).
    EXPECT_NEAR(*(*rot)->rot_deg_per_min, 0.00180662 * deg_per_rad * 60.0, 2e-5);
    EXPECT_DOUBLE_EQ(*(*rot)->rot_deg_per_min, 57812 * 3.125e-08 * deg_per_rad * 60.0);

    const auto pos = d.decode_frame(frame("(1) slcan0 09F8012B#F12B6B1B8E5E36FF"), 0);
    ASSERT_TRUE(pos.has_value() && pos->has_value());
    EXPECT_NEAR(*(*pos)->lat_deg, 46.0008433, 1e-9);
    EXPECT_NEAR(*(*pos)->lon_deg, -1.3214066, 1e-9);

    const auto cog = d.decode_frame(frame("(1) slcan0 09F8022B#FF00000001000000"), 0);
    ASSERT_TRUE(cog.has_value() && cog->has_value());
    // canboat: COG Reference True, COG 0, SOG 0.01 m/s.
    EXPECT_EQ((*cog)->cog_true_deg, std::optional<double>{0.0});
    EXPECT_NEAR(*(*cog)->sog_kn, 0.01 * kn_per_mps, 1e-12);
}

TEST(N2kPgn, NotAvailableNeverBecomesStateAndImpossibleValuesAreRejected) {
    Decoder d;
    // Both coordinates 0x7FFFFFFF: nothing to say.
    const auto none = d.decode_frame(frame("(1) can0 09F80101#FFFFFF7FFFFFFF7F"), 0);
    ASSERT_FALSE(none.has_value());
    EXPECT_EQ(none.error(), Error::empty_field);
    // 91° of latitude (910000000 = 0x363D7E80).
    const auto far = d.decode_frame(frame("(1) can0 09F80101#807E3D3600000000"), 0);
    ASSERT_FALSE(far.has_value());
    EXPECT_EQ(far.error(), Error::out_of_range);
    // Speed: water referenced not available (0xFFFF), ground 2.00 m/s.
    const auto speed = d.decode_frame(frame("(1) can0 09F50301#01FFFFC800FFFFFF"), 0);
    ASSERT_TRUE(speed.has_value() && speed->has_value());
    EXPECT_FALSE((*speed)->stw_kn);
    EXPECT_NEAR(*(*speed)->sog_kn, 2.0 * kn_per_mps, 1e-12);
    // A PGN this module does not decode, and a frame too short for its PGN.
    EXPECT_EQ(d.decode_frame(frame("(1) can0 09F10D01#0000FF"), 0).error(),  // 127245 rudder
              Error::unsupported_pgn);
    EXPECT_EQ(d.decode_frame(frame("(1) can0 09F80101#0102"), 0).error(), Error::payload_too_short);
    // Standard identifiers, remote requests, CAN FD: not NMEA 2000.
    EXPECT_EQ(d.decode_frame(frame("(1) can0 123#0102"), 0).error(), Error::unsupported_pgn);
    EXPECT_EQ(d.decode_frame(frame("(1) can0 09F80101#R"), 0).error(), Error::unsupported_pgn);
}

const char* const class_a[] = {
    "(1502984871.313729) slcan0 11F80E2B#401C01603AED0E8A",
    "(1502984871.323919) slcan0 11F80E2B#413445FF10DA811B",
    "(1502984871.333430) slcan0 11F80E2B#4290CDEA0000C05E",
    "(1502984871.344306) slcan0 11F80E2B#430065A800000000",
    "(1502984871.353569) slcan0 11F80E2B#44FFFFFFFFFFFFFF",
};

void expect_class_a(const Observation& o) {
    // canboat: User ID 250428000, Longitude −1.2241782, Latitude 46.14948, COG 6.0109, SOG 0,
    // Heading 4.3109, Rate of Turn 0.
    EXPECT_EQ(o.identity, Identity::mmsi);
    EXPECT_EQ(o.mmsi, 250428000U);
    EXPECT_NEAR(*o.lon_deg, -1.2241782, 1e-9);
    EXPECT_NEAR(*o.lat_deg, 46.14948, 1e-9);
    EXPECT_NEAR(*o.cog_true_deg, 6.0109 * deg_per_rad, 1e-9);
    EXPECT_EQ(o.sog_kn, std::optional<double>{0.0});
    EXPECT_NEAR(*o.heading_true_deg, 4.3109 * deg_per_rad, 1e-9);
    EXPECT_EQ(o.rot_deg_per_min, std::optional<double>{0.0});
}

TEST(N2kFastPacket, AClassAPositionReportIsPutTogetherInOrderOrNot) {
    for (const std::vector<int>& order :
         {std::vector<int>{0, 1, 2, 3, 4}, {4, 2, 0, 3, 1}, {1, 0, 2, 4, 3}}) {
        Decoder d;
        std::optional<Observation> got;
        for (std::size_t i = 0; i < order.size(); ++i) {
            const auto r = d.decode_frame(frame(class_a[order[i]]), 0.01 * static_cast<double>(i));
            ASSERT_TRUE(r.has_value()) << error_name(r.error());
            if (i + 1 < order.size()) {
                EXPECT_FALSE(r->has_value()) << "whole before its last frame";
            } else {
                got = *r;
            }
        }
        ASSERT_TRUE(got);
        expect_class_a(*got);
        EXPECT_EQ(d.fast_packet_stats().completed, 1U);
    }
}

TEST(N2kFastPacket, TwoSendersInterleavedAreBothPutTogether) {
    Decoder d;
    int whole = 0;
    for (std::size_t i = 0; i < 5; ++i) {
        for (const char* source : {"2B", "51"}) {
            std::string line = class_a[i];
            line.replace(line.find('#') - 2, 2, source);
            const auto r = d.decode_frame(frame(line), 0.0);
            ASSERT_TRUE(r.has_value()) << error_name(r.error());
            if (r->has_value()) {
                expect_class_a(**r);
                ++whole;
            }
        }
    }
    EXPECT_EQ(whole, 2);
}

TEST(N2kFastPacket, ANewPacketOrATimeoutLosesTheUnfinishedOne) {
    FastPacketOptions options;
    options.timeout_s = 0.5;
    Decoder d{options};
    ASSERT_TRUE(d.decode_frame(frame(class_a[0]), 0.0).has_value());
    ASSERT_TRUE(d.decode_frame(frame(class_a[1]), 0.0).has_value());
    // Sequence 3's first frame while sequence 2 waits for three more.
    const auto next = d.decode_frame(frame("(1) slcan0 11F80E2B#601C01603AED0E8A"), 0.0);
    ASSERT_FALSE(next.has_value());
    EXPECT_EQ(next.error(), Error::fast_packet_lost);
    EXPECT_EQ(d.fast_packet_stats().dropped_for(FastPacketDrop::new_message), 1U);
    // Sequence 3 goes quiet past the timeout: its rest is a packet of its own, never whole.
    ASSERT_TRUE(d.decode_frame(frame("(1) slcan0 11F80E2B#613445FF10DA811B"), 0.1).has_value());
    const auto late = d.decode_frame(frame("(1) slcan0 11F80E2B#623445FF10DA811B"), 5.0);
    ASSERT_TRUE(late.has_value());
    EXPECT_FALSE(late->has_value());
    EXPECT_EQ(d.fast_packet_stats().dropped_for(FastPacketDrop::timeout), 1U);
    EXPECT_EQ(d.fast_packet_stats().lost(), 2U);
    EXPECT_EQ(d.fast_packet_stats().completed, 0U);
}

TEST(N2kFastPacket, NeverMoreThan223BytesNorUnboundedPendingState) {
    FastPacketAssembler a{{.timeout_s = 10.0, .max_pending_per_source = 4}};
    const CanId id = parse_can_id(0x11F80E2B);
    const std::uint8_t too_long[8] = {0x00, 224, 1, 2, 3, 4, 5, 6};
    const auto r = a.add(id, too_long, 0.0);
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error(), Error::fast_packet_too_long);
    // Frame 31 of an announced 28 bytes lies beyond its end.
    const std::uint8_t first[8] = {0x20, 28, 1, 2, 3, 4, 5, 6};
    const std::uint8_t beyond[8] = {0x3F, 1, 2, 3, 4, 5, 6, 7};
    ASSERT_TRUE(a.add(id, first, 0.0).has_value());
    const auto b = a.add(id, beyond, 0.0);
    ASSERT_FALSE(b.has_value());
    EXPECT_EQ(b.error(), Error::fast_packet_too_long);
    // A sender starting packets of many PGNs keeps at most four under way.
    for (std::uint32_t pgn = 130000; pgn < 130100; ++pgn) {
        CanId other = id;
        other.pgn = pgn;
        ASSERT_TRUE(a.add(other, first, 0.0).has_value());
    }
    EXPECT_EQ(a.pending(), 4U);
    EXPECT_EQ(a.stats().dropped_for(FastPacketDrop::evicted), 96U);
    EXPECT_EQ(a.stats().dropped_for(FastPacketDrop::too_long), 2U);
}

// A class A position report seen on a real bus: two frames, then the other three 1.2 s later
// (canboat's analyzer and analyzerjs put it together). Kept, and counted late.
TEST(N2kFastPacket, TwoFramesThenThreeMore1point2SecondsLaterArePutTogether) {
    Decoder d;  // the default timeout
    const double at[] = {100.0, 100.01, 101.21, 101.22, 101.23};
    std::optional<Observation> got;
    for (std::size_t i = 0; i < 5; ++i) {
        const auto r = d.decode_frame(frame(class_a[i]), at[i]);
        ASSERT_TRUE(r.has_value()) << i << ": " << error_name(r.error());
        if (r->has_value()) got = **r;
    }
    ASSERT_TRUE(got);
    expect_class_a(*got);
    EXPECT_EQ(d.fast_packet_stats().completed, 1U);
    EXPECT_EQ(d.fast_packet_stats().late, 1U);
    EXPECT_EQ(d.fast_packet_stats().lost(), 0U);
    // Back to back, it is not late.
    Decoder quick;
    for (std::size_t i = 0; i < 5; ++i) {
        ASSERT_TRUE(quick.decode_frame(frame(class_a[i]), 0.01 * static_cast<double>(i)));
    }
    EXPECT_EQ(quick.fast_packet_stats().completed, 1U);
    EXPECT_EQ(quick.fast_packet_stats().late, 0U);
}

// Frames that cannot be of the packet under way end it, each counted under its own reason;
// the frame that showed it begins the next packet.
struct FastPacketDropCase {
    const char* legend;
    std::vector<std::pair<const char*, double>> frames;  ///< candump lines and their times
    FastPacketDrop reason;
    Error last;  ///< what the last frame gives
};

TEST(N2kFastPacket, AnUnfinishedPacketIsDroppedAndCountedByReason) {
    const FastPacketDropCase cases[] = {
        {"a frame counter again (frame 1 twice): out of sequence",
         {{class_a[0], 0.0}, {class_a[1], 0.01}, {class_a[1], 0.02}},
         FastPacketDrop::out_of_sequence,
         Error::fast_packet_lost},
        {"a frame of sequence id 3 while sequence 2 waits: a new message",
         {{class_a[0], 0.0}, {class_a[1], 0.01}, {"(1) slcan0 11F80E2B#624290CDEA0000C0", 0.02}},
         FastPacketDrop::new_message,
         Error::fast_packet_lost},
        {"a first frame again, same sequence id: a new message",
         {{class_a[0], 0.0}, {class_a[1], 0.01}, {class_a[0], 0.02}},
         FastPacketDrop::new_message,
         Error::fast_packet_lost},
        {"frame 2 six seconds after frame 1: past the timeout",
         {{class_a[0], 0.0}, {class_a[1], 0.01}, {class_a[2], 6.01}},
         FastPacketDrop::timeout,
         Error::empty},  // buffered: the start of a packet of its own
    };
    for (const FastPacketDropCase& c : cases) {
        SCOPED_TRACE(c.legend);
        Decoder d;
        Result<std::optional<Observation>> r = std::optional<Observation>{};
        for (const auto& [line, t] : c.frames) r = d.decode_frame(frame(line), t);
        if (c.last == Error::empty) {
            ASSERT_TRUE(r.has_value()) << error_name(r.error());
            EXPECT_FALSE(r->has_value());
        } else {
            ASSERT_FALSE(r.has_value());
            EXPECT_EQ(error_name(r.error()), error_name(c.last));
        }
        const FastPacketStats& s = d.fast_packet_stats();
        for (std::size_t k = 0; k < fast_packet_drop_count; ++k) {
            const auto reason = static_cast<FastPacketDrop>(k);
            EXPECT_EQ(s.dropped_for(reason), reason == c.reason ? 1U : 0U)
                << fast_packet_drop_name(reason);
        }
        EXPECT_EQ(s.completed, 0U);
    }
}

/// A payload of `bytes` bytes of 0xFF ("not available" everywhere) with fields set: each
/// `n` bits at bit `offset`, least significant first, as NMEA 2000 lays them out.
std::vector<std::uint8_t> payload(std::size_t bytes,
                                  std::initializer_list<std::array<std::uint64_t, 3>> fields) {
    std::vector<std::uint8_t> p(bytes, 0xFF);
    for (const auto& [offset, n, value] : fields) {
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t bit = offset + i;
            const auto mask = static_cast<std::uint8_t>(1U << (bit % 8));
            if (((value >> i) & 1U) != 0U) {
                p[bit / 8] |= mask;
            } else {
                p[bit / 8] = static_cast<std::uint8_t>(p[bit / 8] & ~mask);
            }
        }
    }
    return p;
}

// A field out of its range drops itself; the PGN keeps the rest (the same rule as NMEA 0183's,
// docs/daemon.md "Fields that drop themselves").
struct PgnDropCase {
    const char* legend;
    std::uint32_t id29;
    std::vector<std::uint8_t> bytes;
    DroppedField field;
    bool (*kept)(const Observation&);
};

TEST(N2kPgn, KeepsTheMessageAndDropsTheFieldOutOfRange) {
    using O = const Observation&;
    constexpr std::uint64_t past_2pi = 63000;  // 6.3 rad
    constexpr std::uint64_t past_pi = 32000;   // 3.2 rad
    const PgnDropCase cases[] = {
        {"127250 heading 6.3 rad (true) beside a variation", 0x09F11201,
         payload(8, {{{8, 16, past_2pi}}, {{40, 16, 500}}, {{56, 2, 0}}}),
         DroppedField::heading_true,
         [](O o) { return o.magnetic_variation_deg && !o.heading_true_deg; }},
        {"127250 variation 3.2 rad beside a magnetic heading", 0x09F11201,
         payload(8, {{{8, 16, 10000}}, {{40, 16, past_pi}}, {{56, 2, 1}}}),
         DroppedField::magnetic_variation,
         [](O o) { return o.heading_magnetic_deg && !o.heading_true_deg; }},
        {"127250 deviation 3.2 rad: taken as none", 0x09F11201,
         payload(8, {{{8, 16, 10000}}, {{24, 16, past_pi}}, {{56, 2, 1}}}),
         DroppedField::magnetic_deviation,
         [](O o) {
             return o.heading_magnetic_deg &&
                    std::abs(*o.heading_magnetic_deg - 1.0 * deg_per_rad) < 1e-9;
         }},
        {"129026 true course 6.3 rad beside a speed", 0x09F80201,
         payload(8, {{{8, 2, 0}}, {{16, 16, past_2pi}}, {{32, 16, 200}}}), DroppedField::cog,
         [](O o) { return o.sog_kn && !o.cog_true_deg; }},
        {"129038 heading 6.3 rad: the report keeps its position", 0x11F80E2B,
         payload(28, {{{8, 32, 250428000}},
                      {{40, 32, 12241782}},
                      {{72, 32, 461494800}},
                      {{112, 16, 10000}},
                      {{128, 16, 0}},
                      {{168, 16, past_2pi}}}),
         DroppedField::heading_true,
         [](O o) {
             return o.mmsi == 250428000U && o.lat_deg && o.cog_true_deg && !o.heading_true_deg;
         }},
        {"129039 latitude 91°: the report keeps its course and speed", 0x11F80F2B,
         payload(27, {{{8, 32, 367000000}},
                      {{40, 32, 12241782}},
                      {{72, 32, 910000000}},
                      {{112, 16, 10000}},
                      {{128, 16, 300}},
                      {{168, 16, 10000}}}),
         DroppedField::position,
         [](O o) { return o.mmsi == 367000000U && !o.lat_deg && o.cog_true_deg && o.sog_kn; }},
        {"129029 time 402653 s: the fix keeps its position", 0x0DF80501,
         payload(43, {{{8, 16, 19000}},
                      {{24, 32, 0xF0000000}},
                      {{56, 64, 461494800000000000}},
                      {{120, 64, 12241782000000000}},
                      {{252, 4, 1}}}),
         DroppedField::utc_time,
         [](O o) { return o.lat_deg && o.utc_date_yyyymmdd && !o.utc_time_s_of_day; }},
    };
    for (const PgnDropCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto r = decode_pgn(parse_can_id(c.id29), c.bytes);
        ASSERT_TRUE(r.has_value()) << error_name(r.error());
        EXPECT_TRUE(c.kept(*r));
        ASSERT_EQ(r->dropped.size(), 1U);
        EXPECT_EQ(dropped_field_name(r->dropped.begin()->field), dropped_field_name(c.field));
        EXPECT_EQ(r->dropped.begin()->reason, DropReason::out_of_range);
    }
    // A PGN whose only field is dropped has nothing left: out_of_range, not empty_field.
    const auto variation_only =
        decode_pgn(parse_can_id(0x09F11A01), payload(8, {{{32, 16, past_pi}}}));
    ASSERT_FALSE(variation_only.has_value());
    EXPECT_EQ(variation_only.error(), Error::out_of_range);
    // The position that defines 129025 still rejects it.
    const auto far =
        decode_pgn(parse_can_id(0x09F80101), payload(8, {{{0, 32, 910000000}}, {{32, 32, 0}}}));
    ASSERT_FALSE(far.has_value());
    EXPECT_EQ(far.error(), Error::out_of_range);
}

TEST(N2kPgn, AisStaticDataOfClassAAndB) {
    Decoder d;
    // PGN 129794 from candumpSample3: canboat gives User ID 229569000, Callsign 9HA3414, Name
    // NAVIOS TAURUS, Type of ship Cargo (79), Length 225, Beam 32, Position reference from
    // Starboard 10 and from Bow 194, Draft 12.1 (type 79 is "Cargo ship (no additional
    // information)").
    const char* const static_a[] = {
        "(1502984882.809215) slcan0 19FB022B#204C05E8F1AE0DEA",
        "(1502984882.814392) slcan0 19FB022B#21F28D0039484133",
        "(1502984882.825256) slcan0 19FB022B#223431344E415649",
        "(1502984882.834515) slcan0 19FB022B#234F532054415552",
        "(1502984882.843154) slcan0 19FB022B#2455532020202020",
        "(1502984882.854582) slcan0 19FB022B#2520204FCA084001",
        "(1502984882.864578) slcan0 19FB022B#26640094071C4400",
        "(1502984882.874462) slcan0 19FB022B#2795BA0ABA045045",
        "(1502984882.885834) slcan0 19FB022B#2842474220202020",
        "(1502984882.896570) slcan0 19FB022B#2920202020202020",
        "(1502984882.904498) slcan0 19FB022B#2A202020200401FF",
    };
    std::optional<Observation> cargo;
    for (const char* line : static_a) {
        auto r = d.decode_frame(frame(line), 0.0);
        ASSERT_TRUE(r.has_value()) << error_name(r.error());
        if (r->has_value()) cargo = std::move(**r);
    }
    ASSERT_TRUE(cargo);
    EXPECT_EQ(cargo->mmsi, 229569000U);
    EXPECT_EQ(cargo->callsign, std::optional<std::string>{"9HA3414"});
    EXPECT_EQ(cargo->name, std::optional<std::string>{"NAVIOS TAURUS"});
    EXPECT_EQ(cargo->ship_type, std::optional<std::uint32_t>{79});
    EXPECT_NEAR(*cargo->to_bow_m, 194.0, 1e-9);
    EXPECT_NEAR(*cargo->to_stern_m, 31.0, 1e-9);
    EXPECT_NEAR(*cargo->to_starboard_m, 10.0, 1e-9);
    EXPECT_NEAR(*cargo->to_port_m, 22.0, 1e-9);
    EXPECT_NEAR(*cargo->draught_m, 12.1, 1e-9);

    // Class B part A and B built here: MMSI 227006760, name "MORGANE", type 36 (sailing),
    // callsign FB7890, 9.5 m by 3.2 m, reference 1.6 from starboard and 7.0 from bow.
    std::vector<std::uint8_t> a(27, 0xFF);
    a[0] = 24;  // message id 24, repeat 0
    const std::uint32_t mmsi = 227006760;
    for (int i = 0; i < 4; ++i) a[1 + i] = static_cast<std::uint8_t>(mmsi >> (8 * i));
    const std::string_view name = "MORGANE@@@@@@@@@@@@@";
    std::copy(name.begin(), name.end(), a.begin() + 5);
    const auto pa = decode_pgn(parse_can_id(0x19FB1101), a);
    ASSERT_TRUE(pa.has_value()) << error_name(pa.error());
    EXPECT_EQ(pa->mmsi, mmsi);
    EXPECT_EQ(pa->name, std::optional<std::string>{"MORGANE"});

    std::vector<std::uint8_t> b(35, 0xFF);
    b[0] = 24;
    for (int i = 0; i < 4; ++i) b[1 + i] = static_cast<std::uint8_t>(mmsi >> (8 * i));
    b[5] = 36;
    const std::string_view callsign = "FB7890 ";
    std::copy(callsign.begin(), callsign.end(), b.begin() + 13);
    const auto put16 = [&](std::size_t at, std::uint16_t v) {
        b[at] = static_cast<std::uint8_t>(v & 0xFF);
        b[at + 1] = static_cast<std::uint8_t>(v >> 8);
    };
    put16(20, 95);  // length 9.5 m
    put16(22, 32);  // beam 3.2 m
    put16(24, 16);  // 1.6 m from starboard
    put16(26, 70);  // 7.0 m from bow
    const auto pb = decode_pgn(parse_can_id(0x19FB1201), b);
    ASSERT_TRUE(pb.has_value()) << error_name(pb.error());
    EXPECT_EQ(pb->ship_type, std::optional<std::uint32_t>{36});
    EXPECT_EQ(pb->callsign, std::optional<std::string>{"FB7890"});
    EXPECT_NEAR(*pb->to_bow_m, 7.0, 1e-9);
    EXPECT_NEAR(*pb->to_stern_m, 2.5, 1e-9);
    EXPECT_NEAR(*pb->to_starboard_m, 1.6, 1e-9);
    EXPECT_NEAR(*pb->to_port_m, 1.6, 1e-9);
    EXPECT_FALSE(pb->mothership_mmsi);  // 0xFFFFFFFF: not available
}

}  // namespace
}  // namespace wake::codec::n2k
