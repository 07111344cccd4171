// The DIS codec against PDUs built here byte by byte at the offsets IEEE 1278.1 gives (not by
// the encoder), every way a datagram can be bad with its exact reason, dead reckoning against
// paths worked out by hand (lines, arcs, a numerically integrated spiral), the observations
// the tracker gets, and the entity-type table.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "codec/dis.hpp"
#include "codec/dis_entity_types.hpp"
#include "codec/dis_geo.hpp"

namespace codec = wake::codec;
namespace dis = wake::codec::dis;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg_per_rad = 180.0 / pi;
constexpr double kn_per_mps = 3600.0 / 1852.0;

/// A PDU written field by field at absolute offsets, big-endian.
class Bytes {
public:
    explicit Bytes(std::size_t n) : b_(n, 0) {}
    Bytes& u8(std::size_t at, std::uint8_t v) {
        b_.at(at) = v;
        return *this;
    }
    Bytes& u16(std::size_t at, std::uint16_t v) {
        return u8(at, static_cast<std::uint8_t>(v >> 8)).u8(at + 1, static_cast<std::uint8_t>(v));
    }
    Bytes& u32(std::size_t at, std::uint32_t v) {
        return u16(at, static_cast<std::uint16_t>(v >> 16))
            .u16(at + 2, static_cast<std::uint16_t>(v));
    }
    Bytes& u64(std::size_t at, std::uint64_t v) {
        return u32(at, static_cast<std::uint32_t>(v >> 32))
            .u32(at + 4, static_cast<std::uint32_t>(v));
    }
    Bytes& f32(std::size_t at, float v) { return u32(at, std::bit_cast<std::uint32_t>(v)); }
    Bytes& f64(std::size_t at, double v) { return u64(at, std::bit_cast<std::uint64_t>(v)); }
    Bytes& text(std::size_t at, std::string_view s) {
        for (std::size_t i = 0; i < s.size(); ++i) u8(at + i, static_cast<std::uint8_t>(s[i]));
        return *this;
    }
    [[nodiscard]] const std::vector<std::uint8_t>& bytes() const { return b_; }
    [[nodiscard]] std::vector<std::uint8_t>& bytes() { return b_; }

private:
    std::vector<std::uint8_t> b_;
};

constexpr double location_x_m = 3925375.100749, location_y_m = 274488.966478,
                 location_z_m = 5002803.345483;  // 52°N 4°E on the ellipsoid

/// An Entity State PDU as IEEE 1278.1-2012 §7.2.2 lays it out, every field set to a value
/// that is easy to tell from its neighbours (floats exactly representable in float32).
Bytes hand_entity_state(std::uint8_t version = 7, std::uint8_t variable_parameters = 0) {
    const std::size_t length = 144 + 16 * std::size_t{variable_parameters};
    Bytes b{length};
    b.u8(0, version).u8(1, 3).u8(2, 1).u8(3, 1);  // version, exercise, type ES, family
    b.u32(4, 0x12345678).u16(8, static_cast<std::uint16_t>(length));
    b.u8(10, 0x20);                                     // PDU status in 7, padding in 6
    b.u16(12, 0x0102).u16(14, 0x0304).u16(16, 0x0506);  // site, application, entity
    b.u8(18, 2).u8(19, variable_parameters);            // force, variable parameter count
    b.u8(20, 1).u8(21, 3).u16(22, 225).u8(24, 4).u8(25, 2).u8(26, 1).u8(27, 0);   // type
    b.u8(28, 1).u8(29, 3).u16(30, 222).u8(32, 50).u8(33, 0).u8(34, 0).u8(35, 9);  // alt type
    b.f32(36, 1.5f).f32(40, -2.25f).f32(44, 0.125f);                              // velocity
    b.f64(48, location_x_m).f64(56, location_y_m).f64(64, location_z_m);          // location
    b.f32(72, 0.5f).f32(76, -0.25f).f32(80, 0.125f);                              // psi, theta, phi
    b.u32(84, 0x00001000);  // appearance: running lights
    b.u8(88, 4);            // dead reckoning: RVW
    for (std::uint8_t i = 0; i < 15; ++i) b.u8(89 + i, static_cast<std::uint8_t>(i + 1));
    b.f32(104, 0.5f).f32(108, 0.0f).f32(112, -0.5f);           // linear acceleration
    b.f32(116, 0.0f).f32(120, 0.0f).f32(124, 0.0625f);         // angular velocity
    b.u8(128, 1).text(129, "DDG 51");                          // ASCII marking, NUL padded
    b.u32(140, 0xA5A5A5A5);                                    // capabilities
    for (std::size_t i = 144; i < length; ++i) b.u8(i, 0x77);  // the records: skipped
    return b;
}

/// The same PDU as a struct.
dis::EntityState struct_entity_state(std::uint8_t version = 7) {
    dis::EntityState s;
    s.header.version = version;
    s.header.exercise = 3;
    s.header.type = 1;
    s.header.family = 1;
    s.header.timestamp = 0x12345678;
    s.header.length = 144;
    s.header.status = version == 7 ? 0x20 : 0;
    s.id = {0x0102, 0x0304, 0x0506};
    s.force = 2;
    s.type = {1, 3, 225, 4, 2, 1, 0};
    s.alternative_type = {1, 3, 222, 50, 0, 0, 9};
    s.velocity_mps = {1.5, -2.25, 0.125};
    s.location_m = {location_x_m, location_y_m, location_z_m};
    s.orientation = {0.5, -0.25, 0.125};
    s.appearance = 0x00001000;
    s.dead_reckoning.algorithm = 4;
    for (std::uint8_t i = 0; i < 15; ++i)
        s.dead_reckoning.other[i] = static_cast<std::uint8_t>(i + 1);
    s.dead_reckoning.linear_acceleration_mps2 = {0.5, 0.0, -0.5};
    s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.0625};
    s.marking_charset = 1;
    s.marking = "DDG 51";
    s.capabilities = 0xA5A5A5A5;
    return s;
}

/// A Remove Entity PDU as IEEE 1278.1-2012 §7.5.3 lays it out.
Bytes hand_remove_entity() {
    Bytes b{28};
    b.u8(0, 7).u8(1, 3).u8(2, 12).u8(3, 5).u32(4, 0x01020304).u16(8, 28);
    b.u16(12, 1).u16(14, 2).u16(16, 3);  // originating: the simulation manager
    b.u16(18, 4).u16(20, 5).u16(22, 6);  // receiving: the entity to remove
    b.u32(24, 0xDEADBEEF);
    return b;
}

dis::EntityState decode_entity_state(const std::vector<std::uint8_t>& bytes) {
    const auto r = dis::decode(bytes);
    EXPECT_TRUE(r.has_value()) << (r.has_value() ? "" : codec::error_name(r.error()));
    if (!r.has_value()) return {};
    const auto* s = std::get_if<dis::EntityState>(&*r);
    EXPECT_NE(s, nullptr);
    return s != nullptr ? *s : dis::EntityState{};
}

void expect_same(const dis::EntityState& a, const dis::EntityState& b) {
    EXPECT_EQ(a.header.version, b.header.version);
    EXPECT_EQ(a.header.exercise, b.header.exercise);
    EXPECT_EQ(a.header.timestamp, b.header.timestamp);
    EXPECT_EQ(a.header.status, b.header.status);
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.force, b.force);
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.alternative_type, b.alternative_type);
    const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
    EXPECT_EQ(bits(a.velocity_mps.x), bits(b.velocity_mps.x));
    EXPECT_EQ(bits(a.velocity_mps.y), bits(b.velocity_mps.y));
    EXPECT_EQ(bits(a.velocity_mps.z), bits(b.velocity_mps.z));
    EXPECT_EQ(bits(a.location_m.x), bits(b.location_m.x));
    EXPECT_EQ(bits(a.location_m.y), bits(b.location_m.y));
    EXPECT_EQ(bits(a.location_m.z), bits(b.location_m.z));
    EXPECT_EQ(bits(a.orientation.psi_rad), bits(b.orientation.psi_rad));
    EXPECT_EQ(bits(a.orientation.theta_rad), bits(b.orientation.theta_rad));
    EXPECT_EQ(bits(a.orientation.phi_rad), bits(b.orientation.phi_rad));
    EXPECT_EQ(a.appearance, b.appearance);
    EXPECT_EQ(a.dead_reckoning.algorithm, b.dead_reckoning.algorithm);
    EXPECT_EQ(a.dead_reckoning.other, b.dead_reckoning.other);
    const dis::DeadReckoning &da = a.dead_reckoning, &db = b.dead_reckoning;
    EXPECT_EQ(bits(da.linear_acceleration_mps2.x), bits(db.linear_acceleration_mps2.x));
    EXPECT_EQ(bits(da.linear_acceleration_mps2.y), bits(db.linear_acceleration_mps2.y));
    EXPECT_EQ(bits(da.linear_acceleration_mps2.z), bits(db.linear_acceleration_mps2.z));
    EXPECT_EQ(bits(da.angular_velocity_radps.x), bits(db.angular_velocity_radps.x));
    EXPECT_EQ(bits(da.angular_velocity_radps.y), bits(db.angular_velocity_radps.y));
    EXPECT_EQ(bits(da.angular_velocity_radps.z), bits(db.angular_velocity_radps.z));
    EXPECT_EQ(a.marking_charset, b.marking_charset);
    EXPECT_EQ(a.marking, b.marking);
    EXPECT_EQ(a.capabilities, b.capabilities);
    EXPECT_EQ(a.variable_parameters, b.variable_parameters);
}

/// a − b in (−180°, 180°].
double angle_difference_deg(double a, double b) {
    double d = std::fmod(a - b, 360.0);
    if (d > 180.0) d -= 360.0;
    if (d <= -180.0) d += 360.0;
    return d;
}

}  // namespace

// --- Decoding and encoding ------------------------------------------------------------------

TEST(DisDecode, EntityStateVersion7FieldByField) {
    const dis::EntityState s = decode_entity_state(hand_entity_state(7).bytes());
    EXPECT_EQ(s.header.version, 7);
    EXPECT_EQ(s.header.exercise, 3);
    EXPECT_EQ(s.header.type, 1);
    EXPECT_EQ(s.header.family, 1);
    EXPECT_EQ(s.header.timestamp, 0x12345678U);
    EXPECT_EQ(s.header.length, 144);
    EXPECT_EQ(s.header.status, 0x20);
    EXPECT_EQ(s.id, (dis::EntityId{0x0102, 0x0304, 0x0506}));
    EXPECT_EQ(s.force, 2);
    EXPECT_EQ(s.type, (dis::EntityType{1, 3, 225, 4, 2, 1, 0}));
    EXPECT_EQ(s.alternative_type, (dis::EntityType{1, 3, 222, 50, 0, 0, 9}));
    EXPECT_EQ(s.velocity_mps.x, 1.5);
    EXPECT_EQ(s.velocity_mps.y, -2.25);
    EXPECT_EQ(s.velocity_mps.z, 0.125);
    EXPECT_EQ(s.location_m.x, location_x_m);
    EXPECT_EQ(s.location_m.y, location_y_m);
    EXPECT_EQ(s.location_m.z, location_z_m);
    EXPECT_EQ(s.orientation.psi_rad, 0.5);
    EXPECT_EQ(s.orientation.theta_rad, -0.25);
    EXPECT_EQ(s.orientation.phi_rad, 0.125);
    EXPECT_EQ(s.appearance, 0x00001000U);
    EXPECT_EQ(s.dead_reckoning.algorithm, 4);
    EXPECT_EQ(s.dead_reckoning.other[0], 1);
    EXPECT_EQ(s.dead_reckoning.other[14], 15);
    EXPECT_EQ(s.dead_reckoning.linear_acceleration_mps2.x, 0.5);
    EXPECT_EQ(s.dead_reckoning.linear_acceleration_mps2.z, -0.5);
    EXPECT_EQ(s.dead_reckoning.angular_velocity_radps.z, 0.0625);
    EXPECT_EQ(s.marking_charset, 1);
    EXPECT_EQ(s.marking, "DDG 51");
    EXPECT_EQ(s.capabilities, 0xA5A5A5A5U);
    EXPECT_EQ(s.variable_parameters, 0);
}

TEST(DisDecode, Version6HasPaddingWhereVersion7HasStatus) {
    const dis::EntityState s = decode_entity_state(hand_entity_state(6).bytes());
    EXPECT_EQ(s.header.version, 6);
    EXPECT_EQ(s.header.status, 0);  // byte 10 was 0x20: padding in DIS 6
    EXPECT_EQ(s.id.entity, 0x0506);
    EXPECT_EQ(s.marking, "DDG 51");
}

TEST(DisDecode, VariableParameterRecordsAreCountedAndSkipped) {
    const dis::EntityState s = decode_entity_state(hand_entity_state(7, 3).bytes());
    EXPECT_EQ(s.variable_parameters, 3);
    EXPECT_EQ(s.header.length, 144 + 3 * 16);
    EXPECT_EQ(s.capabilities, 0xA5A5A5A5U);
}

TEST(DisDecode, BytesPastTheFieldsButWithinTheLengthAreIgnored) {
    Bytes b = hand_entity_state();
    b.bytes().resize(152, 0xEE);
    b.u16(8, 152);
    const dis::EntityState s = decode_entity_state(b.bytes());
    EXPECT_EQ(s.header.length, 152);
    EXPECT_EQ(s.marking, "DDG 51");
}

TEST(DisDecode, RemoveEntityFieldByField) {
    const auto r = dis::decode(hand_remove_entity().bytes());
    ASSERT_TRUE(r.has_value());
    const auto* e = std::get_if<dis::RemoveEntity>(&*r);
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->header.type, 12);
    EXPECT_EQ(e->header.family, 5);
    EXPECT_EQ(e->header.timestamp, 0x01020304U);
    EXPECT_EQ(e->header.length, 28);
    EXPECT_EQ(e->originating, (dis::EntityId{1, 2, 3}));
    EXPECT_EQ(e->receiving, (dis::EntityId{4, 5, 6}));
    EXPECT_EQ(e->request_id, 0xDEADBEEFU);
}

TEST(DisDecode, Markings) {
    struct Case {
        const char* legend;
        std::string_view bytes;  // the 11 bytes after the character set
        std::string expected;
    };
    const Case cases[] = {
        {"NUL padded", std::string_view{"HMS X\0\0\0\0\0\0", 11}, "HMS X"},
        {"space padded", "FGS 1 X    ", "FGS 1 X"},
        {"all eleven used", "ABCDEFGHIJK", "ABCDEFGHIJK"},
        {"cut at the first NUL", std::string_view{"AB\0CD\0\0\0\0\0\0", 11}, "AB"},
        {"leading spaces kept", std::string_view{"  X\0\0\0\0\0\0\0\0", 11}, "  X"},
        {"all NUL", std::string_view{"\0\0\0\0\0\0\0\0\0\0\0", 11}, ""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Bytes b = hand_entity_state();
        b.text(129, c.bytes);
        EXPECT_EQ(decode_entity_state(b.bytes()).marking, c.expected);
    }
}

TEST(DisEncode, EntityStateIsTheHandBuiltBytes) {
    for (const std::uint8_t version : {std::uint8_t{6}, std::uint8_t{7}}) {
        SCOPED_TRACE(int{version});
        dis::EntityState s = struct_entity_state(version);
        s.header.status = 0x20;  // written in 7 only
        s.header.type = 0;       // encode() writes type and family itself
        s.header.family = 0;
        s.header.length = 0;
        Bytes expected = hand_entity_state(version);
        if (version == 6) expected.u8(10, 0);
        EXPECT_EQ(dis::encode(s), expected.bytes());
    }
}

TEST(DisEncode, VariableParameterRecordsAreZeros) {
    dis::EntityState s = struct_entity_state();
    s.variable_parameters = 2;
    const std::vector<std::uint8_t> bytes = dis::encode(s);
    ASSERT_EQ(bytes.size(), 176U);
    EXPECT_EQ(bytes[8], 0);
    EXPECT_EQ(bytes[9], 176);
    EXPECT_EQ(bytes[19], 2);
    for (std::size_t i = 144; i < 176; ++i) EXPECT_EQ(bytes[i], 0);
}

TEST(DisEncode, MarkingIsCutToElevenBytes) {
    dis::EntityState s = struct_entity_state();
    s.marking = "A NAME OF MORE THAN ELEVEN";
    const std::vector<std::uint8_t> bytes = dis::encode(s);
    EXPECT_EQ(std::string(bytes.begin() + 129, bytes.begin() + 140), "A NAME OF M");
    EXPECT_EQ(decode_entity_state(bytes).marking, "A NAME OF M");
}

TEST(DisEncode, RemoveEntityIsTheHandBuiltBytes) {
    dis::RemoveEntity r;
    r.header.version = 7;
    r.header.exercise = 3;
    r.header.timestamp = 0x01020304;
    r.originating = {1, 2, 3};
    r.receiving = {4, 5, 6};
    r.request_id = 0xDEADBEEF;
    EXPECT_EQ(dis::encode(r), hand_remove_entity().bytes());
}

TEST(DisEncode, RoundTripIsBitExactForFloat32Values) {
    dis::EntityState s = struct_entity_state();
    // Float32-representable, of every kind: negative zero, a subnormal, the largest float,
    // and a location double that no float could hold.
    s.velocity_mps = {-0.0, static_cast<double>(1e-40f), static_cast<double>(3.4028234e38f)};
    s.orientation = {static_cast<double>(-3.14159274f), static_cast<double>(1.57079637f), 0.0};
    s.location_m = {-4646719.123456789, 2553628.987654321, -3534357.000000001};
    s.dead_reckoning.algorithm = 9;
    s.dead_reckoning.linear_acceleration_mps2 = {static_cast<double>(0.1f), -7.0, 1e-3f};
    s.dead_reckoning.angular_velocity_radps = {static_cast<double>(-0.333f), 0.0, 2.0};
    s.variable_parameters = 5;
    s.marking = "ROUND TRIP";
    s.marking_charset = 0;
    const std::vector<std::uint8_t> bytes = dis::encode(s);
    const dis::EntityState back = decode_entity_state(bytes);
    expect_same(s, back);
    EXPECT_EQ(back.header.length, bytes.size());
    EXPECT_EQ(dis::encode(back), bytes);
}

TEST(DisEncode, DoublesAreRoundedToFloat32) {
    dis::EntityState s = struct_entity_state();
    s.velocity_mps.x = 0.1;
    const dis::EntityState back = decode_entity_state(dis::encode(s));
    EXPECT_EQ(back.velocity_mps.x, static_cast<double>(0.1f));
}

// --- Bad input ------------------------------------------------------------------------------

TEST(DisDecode, EveryTruncationIsBadPdu) {
    for (const std::uint8_t parameters : {std::uint8_t{0}, std::uint8_t{2}}) {
        const std::vector<std::uint8_t> full = hand_entity_state(7, parameters).bytes();
        for (std::size_t n = 0; n < full.size(); ++n) {
            SCOPED_TRACE(n);
            const auto r = dis::decode(std::span{full}.first(n));
            ASSERT_FALSE(r.has_value());
            EXPECT_EQ(r.error(), codec::Error::bad_pdu);
        }
    }
    const std::vector<std::uint8_t> remove = hand_remove_entity().bytes();
    for (std::size_t n = 0; n < remove.size(); ++n) {
        SCOPED_TRACE(n);
        const auto r = dis::decode(std::span{remove}.first(n));
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error(), codec::Error::bad_pdu);
    }
}

TEST(DisDecode, RejectsMalformedPdus) {
    struct Case {
        const char* legend;
        std::size_t offset;  // where `patch` goes; an f64 for 8-byte values
        enum { u8, u16, f32, f64 } kind;
        double value;
        codec::Error expected;
    };
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const Case cases[] = {
        {"version 5 (IEEE 1278.1-1995)", 0, Case::u8, 5, codec::Error::unsupported_pdu},
        {"version 8", 0, Case::u8, 8, codec::Error::unsupported_pdu},
        {"version 0", 0, Case::u8, 0, codec::Error::unsupported_pdu},
        {"type 2 (Fire)", 2, Case::u8, 2, codec::Error::unsupported_pdu},
        {"type 0 (other)", 2, Case::u8, 0, codec::Error::unsupported_pdu},
        {"type 11 (Create Entity)", 2, Case::u8, 11, codec::Error::unsupported_pdu},
        {"length past the datagram", 8, Case::u16, 200, codec::Error::bad_pdu},
        {"length 65535", 8, Case::u16, 65535, codec::Error::bad_pdu},
        {"length below the fixed 144", 8, Case::u16, 100, codec::Error::bad_pdu},
        {"length below a header", 8, Case::u16, 11, codec::Error::bad_pdu},
        {"length 0", 8, Case::u16, 0, codec::Error::bad_pdu},
        {"255 variable parameters in 144 bytes", 19, Case::u8, 255, codec::Error::bad_pdu},
        {"1 variable parameter in 144 bytes", 19, Case::u8, 1, codec::Error::bad_pdu},
        {"NaN location x", 48, Case::f64, nan, codec::Error::bad_pdu},
        {"infinite location z", 64, Case::f64, -inf, codec::Error::bad_pdu},
        {"NaN velocity y", 40, Case::f32, nan, codec::Error::bad_pdu},
        {"infinite velocity x", 36, Case::f32, inf, codec::Error::bad_pdu},
        {"NaN psi", 72, Case::f32, nan, codec::Error::bad_pdu},
        {"NaN phi", 80, Case::f32, nan, codec::Error::bad_pdu},
        {"NaN acceleration", 108, Case::f32, nan, codec::Error::bad_pdu},
        {"infinite angular velocity", 124, Case::f32, inf, codec::Error::bad_pdu},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Bytes b = hand_entity_state();
        switch (c.kind) {
            case Case::u8:
                b.u8(c.offset, static_cast<std::uint8_t>(c.value));
                break;
            case Case::u16:
                b.u16(c.offset, static_cast<std::uint16_t>(c.value));
                break;
            case Case::f32:
                b.f32(c.offset, static_cast<float>(c.value));
                break;
            case Case::f64:
                b.f64(c.offset, c.value);
                break;
        }
        const auto r = dis::decode(b.bytes());
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error(), c.expected);
    }
}

TEST(DisDecode, LengthTooShortForItsVariableParameters) {
    // Two records announced, the length (and datagram) holding one.
    Bytes b = hand_entity_state(7, 2);
    b.bytes().resize(160);
    b.u16(8, 160);
    const auto r = dis::decode(b.bytes());
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error(), codec::Error::bad_pdu);
    // 255 records announced and the length saying so, in a datagram of 144 bytes.
    Bytes c = hand_entity_state();
    c.u8(19, 255).u16(8, 144 + 255 * 16);
    const auto rc = dis::decode(c.bytes());
    ASSERT_FALSE(rc.has_value());
    EXPECT_EQ(rc.error(), codec::Error::bad_pdu);
}

TEST(DisDecode, RemoveEntityShorterThan28) {
    Bytes b = hand_remove_entity();
    b.u16(8, 24);
    const auto r = dis::decode(b.bytes());
    ASSERT_FALSE(r.has_value());
    EXPECT_EQ(r.error(), codec::Error::bad_pdu);
}

TEST(DisDecode, NonAsciiMarkingDecodesButNamesNothing) {
    Bytes b = hand_entity_state();
    b.text(129, "\xC3\xA9TOILE\x01");
    const dis::EntityState s = decode_entity_state(b.bytes());
    EXPECT_EQ(s.marking, "\xC3\xA9TOILE\x01");
    const codec::Observation o = dis::observation_of(s);
    EXPECT_FALSE(o.name.has_value());
    EXPECT_TRUE(o.lat_deg.has_value());
}

// --- Several PDUs in one datagram -----------------------------------------------------------

namespace {

std::vector<codec::Result<dis::Pdu>> decode_all(const std::vector<std::uint8_t>& datagram) {
    std::vector<codec::Result<dis::Pdu>> out;
    dis::decode_all(datagram, [&](codec::Result<dis::Pdu>&& r) { out.push_back(std::move(r)); });
    return out;
}

std::vector<std::uint8_t> concat(std::initializer_list<std::vector<std::uint8_t>> parts) {
    std::vector<std::uint8_t> out;
    for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
    return out;
}

}  // namespace

TEST(DisDecodeAll, BackToBack) {
    const auto all =
        decode_all(concat({hand_entity_state(7, 1).bytes(), hand_remove_entity().bytes(),
                           hand_entity_state(7).bytes()}));
    ASSERT_EQ(all.size(), 3U);
    ASSERT_TRUE(all[0].has_value());
    EXPECT_EQ(std::get<dis::EntityState>(*all[0]).variable_parameters, 1);
    ASSERT_TRUE(all[1].has_value());
    EXPECT_EQ(std::get<dis::RemoveEntity>(*all[1]).request_id, 0xDEADBEEFU);
    ASSERT_TRUE(all[2].has_value());
    EXPECT_EQ(std::get<dis::EntityState>(*all[2]).marking, "DDG 51");
    // decode() takes the first.
    const auto first =
        dis::decode(concat({hand_remove_entity().bytes(), hand_entity_state(7).bytes()}));
    ASSERT_TRUE(first.has_value());
    EXPECT_TRUE(std::holds_alternative<dis::RemoveEntity>(*first));
}

TEST(DisDecodeAll, AnUnsupportedPduIsSteppedOver) {
    Bytes fire{96};  // a Fire PDU's size; its body does not matter here
    fire.u8(0, 7).u8(2, 2).u8(3, 2).u16(8, 96);
    const auto all = decode_all(concat({fire.bytes(), hand_entity_state().bytes()}));
    ASSERT_EQ(all.size(), 2U);
    ASSERT_FALSE(all[0].has_value());
    EXPECT_EQ(all[0].error(), codec::Error::unsupported_pdu);
    EXPECT_TRUE(all[1].has_value());
}

TEST(DisDecodeAll, ABadFieldIsSteppedOverByItsLength) {
    Bytes nan_pdu = hand_entity_state();
    nan_pdu.f64(48, std::numeric_limits<double>::quiet_NaN());
    const auto all = decode_all(concat({nan_pdu.bytes(), hand_remove_entity().bytes()}));
    ASSERT_EQ(all.size(), 2U);
    EXPECT_EQ(all[0].error(), codec::Error::bad_pdu);
    EXPECT_TRUE(all[1].has_value());
}

TEST(DisDecodeAll, AnUntrustworthyHeaderEndsTheDatagram) {
    Bytes lying = hand_remove_entity();
    lying.u16(8, 1000);
    const auto a = decode_all(
        concat({hand_remove_entity().bytes(), lying.bytes(), hand_remove_entity().bytes()}));
    ASSERT_EQ(a.size(), 2U);
    EXPECT_TRUE(a[0].has_value());
    EXPECT_EQ(a[1].error(), codec::Error::bad_pdu);

    Bytes old = hand_remove_entity();
    old.u8(0, 5);
    const auto b = decode_all(concat({old.bytes(), hand_remove_entity().bytes()}));
    ASSERT_EQ(b.size(), 1U);
    EXPECT_EQ(b[0].error(), codec::Error::unsupported_pdu);

    const std::vector<std::uint8_t> tail{1, 2, 3};
    const auto c = decode_all(concat({hand_remove_entity().bytes(), tail}));
    ASSERT_EQ(c.size(), 2U);
    EXPECT_EQ(c[1].error(), codec::Error::bad_pdu);
}

TEST(DisDecodeAll, TrailingNulPaddingIsNoPdu) {
    const auto a = decode_all(concat({hand_remove_entity().bytes(), {0, 0, 0, 0}}));
    ASSERT_EQ(a.size(), 1U);
    EXPECT_TRUE(a[0].has_value());
    EXPECT_TRUE(decode_all({}).empty());
}

// --- Small predicates -----------------------------------------------------------------------

TEST(Dis, Constants) {
    EXPECT_EQ(dis::default_port, 3000);
    EXPECT_EQ(dis::all_entities, 0xFFFF);
    EXPECT_EQ(dis::entity_state_fixed_bytes, 144U);
    EXPECT_EQ(dis::remove_entity_bytes, 28U);
}

TEST(Dis, SurfacePlatformsAndDeactivation) {
    EXPECT_TRUE(dis::is_surface_platform({1, 3, 225, 4, 0, 0, 0}));
    EXPECT_TRUE(dis::is_surface_platform({1, 3, 0, 0, 0, 0, 0}));
    EXPECT_FALSE(dis::is_surface_platform({1, 2, 225, 1, 0, 0, 0}));  // air
    EXPECT_FALSE(dis::is_surface_platform({1, 4, 225, 1, 0, 0, 0}));  // subsurface
    EXPECT_FALSE(dis::is_surface_platform({2, 3, 225, 1, 0, 0, 0}));  // a munition
    dis::EntityState s;
    s.appearance = 0x00800000;
    EXPECT_TRUE(dis::deactivated(s));
    s.appearance = 0xFF7FFFFF;  // every bit but 23
    EXPECT_FALSE(dis::deactivated(s));
}

TEST(Dis, RemoveEntityAddresses) {
    const dis::EntityId ship{1, 2, 3};
    EXPECT_TRUE(dis::addresses({1, 2, 3}, ship));
    EXPECT_TRUE(dis::addresses({1, 2, dis::all_entities}, ship));
    EXPECT_TRUE(dis::addresses({0xFFFF, 0xFFFF, 0xFFFF}, ship));
    EXPECT_FALSE(dis::addresses({1, 2, 4}, ship));
    EXPECT_FALSE(dis::addresses({1, 9, dis::all_entities}, ship));
}

TEST(Dis, VesselKey) {
    EXPECT_EQ(dis::vessel_key({1, 2, 3}), "dis:1:2:3");
    EXPECT_EQ(dis::vessel_key({65535, 0, 4096}), "dis:65535:0:4096");
}

// --- Dead reckoning -------------------------------------------------------------------------

namespace {

constexpr double lat0_deg = 52.0, lon0_deg = 4.0;

/// A ship at 52°N 4°E, level, on `heading_deg`, with dead-reckoning `algorithm`. Built with
/// the geodesy of dis_geo (checked against hand-built axes in dis_geo_test).
dis::EntityState ship(double heading_deg, std::uint8_t algorithm) {
    dis::EntityState s;
    s.id = {1, 2, 3};
    s.type = {1, 3, 225, 4, 0, 0, 0};
    s.location_m = dis::to_geocentric({lat0_deg, lon0_deg, 0.0});
    s.orientation = dis::euler_angles({heading_deg, 0.0, 0.0}, lat0_deg, lon0_deg);
    s.dead_reckoning.algorithm = algorithm;
    return s;
}

dis::Vector3 world(double east_mps, double north_mps, double up_mps = 0.0) {
    return dis::geocentric_velocity({east_mps, north_mps, up_mps}, lat0_deg, lon0_deg);
}

/// How far `s` moved from the start, in east, north, up at the start.
dis::LocalVelocity moved(const dis::EntityState& start, const dis::EntityState& s) {
    const dis::Vector3 d{s.location_m.x - start.location_m.x, s.location_m.y - start.location_m.y,
                         s.location_m.z - start.location_m.z};
    return dis::local_velocity(d, lat0_deg, lon0_deg);  // the same rotation, for a distance
}

double heading_at_start(const dis::EntityState& s) {
    return dis::local_attitude(s.orientation, lat0_deg, lon0_deg).heading_deg;
}

}  // namespace

TEST(DisDeadReckoning, StaticDoesNotMove) {
    dis::EntityState s = ship(90.0, 1);
    s.velocity_mps = world(5.0, 0.0);
    s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.1};
    const dis::EntityState later = dis::extrapolate(s, 100.0);
    expect_same(s, later);
}

TEST(DisDeadReckoning, FpwIsAStraightLine) {
    dis::EntityState s = ship(90.0, 2);
    s.velocity_mps = world(5.0, 2.0, 0.0);
    s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.1};  // ignored by FPW
    const dis::EntityState later = dis::extrapolate(s, 10.0);
    const dis::LocalVelocity d = moved(s, later);
    EXPECT_NEAR(d.east_mps, 50.0, 1e-6);
    EXPECT_NEAR(d.north_mps, 20.0, 1e-6);
    EXPECT_NEAR(d.up_mps, 0.0, 1e-6);
    EXPECT_EQ(later.orientation.psi_rad, s.orientation.psi_rad);
    const dis::LocalVelocity back = moved(s, dis::extrapolate(s, -4.0));
    EXPECT_NEAR(back.east_mps, -20.0, 1e-6);
    EXPECT_NEAR(back.north_mps, -8.0, 1e-6);
}

TEST(DisDeadReckoning, UnknownAlgorithmsAreTakenForFpw) {
    for (const std::uint8_t algorithm : {std::uint8_t{0}, std::uint8_t{10}, std::uint8_t{255}}) {
        SCOPED_TRACE(int{algorithm});
        dis::EntityState s = ship(0.0, algorithm);
        s.velocity_mps = world(0.0, 3.0);
        s.dead_reckoning.linear_acceleration_mps2 = world(1.0, 0.0);
        s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.2};
        const dis::EntityState later = dis::extrapolate(s, 10.0);
        const dis::LocalVelocity d = moved(s, later);
        EXPECT_NEAR(d.east_mps, 0.0, 1e-6);
        EXPECT_NEAR(d.north_mps, 30.0, 1e-6);
        EXPECT_EQ(later.orientation.psi_rad, s.orientation.psi_rad);
        EXPECT_EQ(later.velocity_mps.x, s.velocity_mps.x);
        EXPECT_EQ(later.dead_reckoning.algorithm, algorithm);
    }
}

TEST(DisDeadReckoning, FvwAddsTheAcceleration) {
    dis::EntityState s = ship(0.0, 5);
    s.velocity_mps = world(0.0, 4.0);
    s.dead_reckoning.linear_acceleration_mps2 = world(0.5, -0.25);
    const dis::EntityState later = dis::extrapolate(s, 8.0);
    const dis::LocalVelocity d = moved(s, later);
    EXPECT_NEAR(d.east_mps, 0.5 * 0.5 * 64.0, 1e-6);           // 16 m
    EXPECT_NEAR(d.north_mps, 32.0 - 0.5 * 0.25 * 64.0, 1e-6);  // 24 m
    const dis::LocalVelocity v = dis::local_velocity(later.velocity_mps, lat0_deg, lon0_deg);
    EXPECT_NEAR(v.east_mps, 4.0, 1e-9);
    EXPECT_NEAR(v.north_mps, 2.0, 1e-9);
    EXPECT_EQ(later.orientation.psi_rad, s.orientation.psi_rad);  // F: fixed orientation
}

TEST(DisDeadReckoning, RvwTurnsAtTheYawRate) {
    dis::EntityState s = ship(90.0, 4);
    s.velocity_mps = world(5.0, 0.0);
    s.dead_reckoning.linear_acceleration_mps2 = world(0.2, 0.0);
    s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.01};  // bow to starboard
    const dis::EntityState later = dis::extrapolate(s, 20.0);
    const dis::LocalVelocity d = moved(s, later);
    EXPECT_NEAR(d.east_mps, 100.0 + 0.5 * 0.2 * 400.0, 1e-6);  // 140 m
    EXPECT_NEAR(d.north_mps, 0.0, 1e-6);
    EXPECT_NEAR(heading_at_start(later), 90.0 + 0.2 * deg_per_rad, 1e-9);  // +11.459°
    const dis::LocalVelocity v = dis::local_velocity(later.velocity_mps, lat0_deg, lon0_deg);
    EXPECT_NEAR(v.east_mps, 9.0, 1e-9);
    EXPECT_NEAR(
        dis::local_attitude(dis::extrapolate(s, -20.0).orientation, lat0_deg, lon0_deg).heading_deg,
        90.0 - 0.2 * deg_per_rad, 1e-9);
}

TEST(DisDeadReckoning, RpwRollsAtTheRollRate) {
    dis::EntityState s = ship(45.0, 3);
    s.dead_reckoning.angular_velocity_radps = {0.05, 0.0, 0.0};
    const dis::LocalAttitude a =
        dis::local_attitude(dis::extrapolate(s, 2.0).orientation, lat0_deg, lon0_deg);
    EXPECT_NEAR(a.heading_deg, 45.0, 1e-9);
    EXPECT_NEAR(a.pitch_deg, 0.0, 1e-9);
    EXPECT_NEAR(a.roll_deg, 0.1 * deg_per_rad, 1e-9);
}

TEST(DisDeadReckoning, FpbMovesAlongTheBow) {
    dis::EntityState s = ship(90.0, 6);
    s.velocity_mps = {10.0, 0.0, 0.0};                          // body axes: 10 m/s ahead
    s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.3};  // F: not turned
    const dis::EntityState later = dis::extrapolate(s, 3.0);
    const dis::LocalVelocity d = moved(s, later);
    EXPECT_NEAR(d.east_mps, 30.0, 1e-6);
    EXPECT_NEAR(d.north_mps, 0.0, 1e-6);
    EXPECT_EQ(later.orientation.psi_rad, s.orientation.psi_rad);
}

TEST(DisDeadReckoning, FvbAcceleratesAlongTheBow) {
    dis::EntityState s = ship(45.0, 9);
    s.velocity_mps = {10.0, 0.0, 0.0};
    s.dead_reckoning.linear_acceleration_mps2 = {1.0, 0.0, 0.0};
    const dis::EntityState later = dis::extrapolate(s, 4.0);
    const dis::LocalVelocity d = moved(s, later);
    const double along = 10.0 * 4.0 + 0.5 * 1.0 * 16.0;  // 48 m
    EXPECT_NEAR(d.east_mps, along * std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(d.north_mps, along * std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(later.velocity_mps.x, 14.0, 1e-12);  // still in body axes
}

TEST(DisDeadReckoning, RpbIsAnArc) {
    // 10 m/s ahead turning 0.05 rad/s to starboard from north: a circle of radius 200 m whose
    // centre is 200 m east. After t: north 200·sin(0.05·t), east 200·(1 − cos(0.05·t)).
    for (const double t : {10.0, -10.0, 40.0, 0.01}) {
        SCOPED_TRACE(t);
        dis::EntityState s = ship(0.0, 7);
        s.velocity_mps = {10.0, 0.0, 0.0};
        s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, 0.05};
        const dis::EntityState later = dis::extrapolate(s, t);
        const dis::LocalVelocity d = moved(s, later);
        EXPECT_NEAR(d.north_mps, 200.0 * std::sin(0.05 * t), 1e-6);
        EXPECT_NEAR(d.east_mps, 200.0 * (1.0 - std::cos(0.05 * t)), 1e-6);
        EXPECT_NEAR(d.up_mps, 0.0, 1e-6);
        EXPECT_NEAR(angle_difference_deg(heading_at_start(later), 0.05 * t * deg_per_rad), 0.0,
                    1e-9);
        EXPECT_EQ(later.velocity_mps.x, 10.0);  // P: the body velocity stays
    }
}

TEST(DisDeadReckoning, RpbIsContinuousAcrossItsSmallTurnSeries) {
    // Turns just under and just over the 1e-3 rad where the closed form takes over.
    for (const double turn_rad : {0.5e-3, 0.999e-3, 1.001e-3, 2e-3}) {
        SCOPED_TRACE(turn_rad);
        const double t = 100.0, rate = turn_rad / t, v = 12.0, radius = v / rate;
        dis::EntityState s = ship(0.0, 7);
        s.velocity_mps = {v, 0.0, 0.0};
        s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, rate};
        const dis::LocalVelocity d = moved(s, dis::extrapolate(s, t));
        EXPECT_NEAR(d.north_mps, radius * std::sin(turn_rad), 1e-6);
        EXPECT_NEAR(d.east_mps, radius * (1.0 - std::cos(turn_rad)), 1e-6);
    }
}

TEST(DisDeadReckoning, RvbAgainstANumericalIntegral) {
    // 5 m/s ahead gaining 0.5 m/s² along the bow, turning 0.1 rad/s to starboard from north:
    // speed 5 + 0.5τ along heading 0.1τ, integrated over 8 s by Simpson's rule.
    constexpr double v0 = 5.0, a = 0.5, w = 0.1, t = 8.0;
    constexpr int steps = 20000;
    double north = 0.0, east = 0.0;
    for (int i = 0; i <= steps; ++i) {
        const double tau = t * i / steps;
        const double weight = (i == 0 || i == steps) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
        north += weight * (v0 + a * tau) * std::cos(w * tau);
        east += weight * (v0 + a * tau) * std::sin(w * tau);
    }
    north *= t / steps / 3.0;
    east *= t / steps / 3.0;

    dis::EntityState s = ship(0.0, 8);
    s.velocity_mps = {v0, 0.0, 0.0};
    s.dead_reckoning.linear_acceleration_mps2 = {a, 0.0, 0.0};
    s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, w};
    const dis::EntityState later = dis::extrapolate(s, t);
    const dis::LocalVelocity d = moved(s, later);
    EXPECT_NEAR(d.north_mps, north, 1e-6);
    EXPECT_NEAR(d.east_mps, east, 1e-6);
    EXPECT_NEAR(heading_at_start(later), 0.8 * deg_per_rad, 1e-9);
    EXPECT_NEAR(later.velocity_mps.x, v0 + a * t, 1e-12);
}

// --- Observations ---------------------------------------------------------------------------

TEST(DisObservation, AShipHeadingEast) {
    dis::EntityState s = ship(90.0, 2);
    s.velocity_mps = world(5.0, 0.0);
    s.marking = "DDG 51";
    const codec::Observation o = dis::observation_of(s);
    EXPECT_EQ(o.vessel_key, "dis:1:2:3");
    EXPECT_EQ(o.talker, "DIS");
    EXPECT_EQ(o.sentence, "ESPDU");
    EXPECT_EQ(o.identity, codec::Identity::own_ship);  // the key decides, as for ShipState
    ASSERT_TRUE(o.lat_deg && o.lon_deg && o.heading_true_deg && o.sog_kn && o.cog_true_deg);
    EXPECT_NEAR(*o.lat_deg, 52.0, 1e-9);
    EXPECT_NEAR(*o.lon_deg, 4.0, 1e-9);
    EXPECT_NEAR(*o.heading_true_deg, 90.0, 1e-9);
    EXPECT_NEAR(*o.sog_kn, 5.0 * kn_per_mps, 1e-9);  // 9.7192 kn
    EXPECT_NEAR(*o.cog_true_deg, 90.0, 1e-9);
    EXPECT_FALSE(o.rot_deg_per_min.has_value());  // FPW carries no rotation
    EXPECT_EQ(o.name, "DDG 51");
    EXPECT_FALSE(o.removed);
    EXPECT_TRUE(o.dropped.empty());
}

TEST(DisObservation, ThroughTheWire) {
    // float32 orientation and velocity: heading good to about 1e-5°.
    dis::EntityState s = ship(271.5, 2);
    s.velocity_mps = world(-3.0, 0.2);
    s.header.version = 6;
    const dis::EntityState back = decode_entity_state(dis::encode(s));
    const codec::Observation o = dis::observation_of(back);
    EXPECT_NEAR(*o.heading_true_deg, 271.5, 1e-4);
    EXPECT_NEAR(*o.cog_true_deg, std::atan2(-3.0, 0.2) * deg_per_rad + 360.0, 1e-4);
    EXPECT_NEAR(*o.sog_kn, std::hypot(3.0, 0.2) * kn_per_mps, 1e-5);
}

TEST(DisObservation, RateOfTurnWhereTheAlgorithmRotates) {
    struct Case {
        const char* legend;
        std::uint8_t algorithm;
        double yaw_rate_radps;
        std::optional<double> expected_deg_per_min;
    };
    const double per_min = 0.01 * deg_per_rad * 60.0;  // 34.3775°/min
    const Case cases[] = {
        {"RPW to starboard", 3, 0.01, per_min},
        {"RVW to port", 4, -0.01, -per_min},
        {"RPB", 7, 0.01, per_min},
        {"RVB", 8, 0.01, per_min},
        {"FPW: none", 2, 0.01, std::nullopt},
        {"FVB: none", 9, 0.01, std::nullopt},
        {"static: none", 1, 0.01, std::nullopt},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        dis::EntityState s = ship(30.0, c.algorithm);
        s.dead_reckoning.angular_velocity_radps = {0.0, 0.0, c.yaw_rate_radps};
        const codec::Observation o = dis::observation_of(s);
        ASSERT_EQ(o.rot_deg_per_min.has_value(), c.expected_deg_per_min.has_value());
        if (c.expected_deg_per_min) {
            EXPECT_NEAR(*o.rot_deg_per_min, *c.expected_deg_per_min, 1e-9);
        }
    }
}

TEST(DisObservation, BodyAxisVelocity) {
    dis::EntityState s = ship(30.0, 8);
    s.velocity_mps = {6.0, 0.0, 0.0};  // 6 m/s ahead, in body axes
    const codec::Observation o = dis::observation_of(s);
    EXPECT_NEAR(*o.sog_kn, 6.0 * kn_per_mps, 1e-9);
    EXPECT_NEAR(*o.cog_true_deg, 30.0, 1e-9);
}

TEST(DisObservation, NoCourseWhenAlmostStill) {
    dis::EntityState s = ship(30.0, 2);
    s.velocity_mps = world(0.03, 0.0);
    const codec::Observation o = dis::observation_of(s);
    EXPECT_NEAR(*o.sog_kn, 0.03 * kn_per_mps, 1e-9);
    EXPECT_FALSE(o.cog_true_deg.has_value());
    // Vertical speed (a ship on a swell) is not speed over ground.
    s.velocity_mps = world(0.0, 0.0, 2.0);
    EXPECT_NEAR(*dis::observation_of(s).sog_kn, 0.0, 1e-9);
}

TEST(DisObservation, DeactivatedIsARemoval) {
    dis::EntityState s = ship(30.0, 2);
    s.appearance = 0x00800000;
    s.marking = "GONE";
    const codec::Observation o = dis::observation_of(s);
    EXPECT_TRUE(o.removed);
    EXPECT_EQ(o.vessel_key, "dis:1:2:3");
    EXPECT_FALSE(o.lat_deg.has_value());
    EXPECT_FALSE(o.name.has_value());
}

TEST(DisObservation, ALocationOffTheSurfaceIsDropped) {
    dis::EntityState s = ship(30.0, 2);
    s.location_m = {0.0, 0.0, 0.0};  // a sender that never set it
    s.marking = "NOWHERE";
    const codec::Observation o = dis::observation_of(s);
    EXPECT_FALSE(o.lat_deg.has_value());
    EXPECT_FALSE(o.heading_true_deg.has_value());
    EXPECT_TRUE(o.dropped.contains(codec::DroppedField::position));
    EXPECT_EQ(o.name, "NOWHERE");
}

TEST(DisObservation, Names) {
    struct Case {
        const char* legend;
        std::uint8_t charset;
        std::string marking;
        std::optional<std::string> expected;
    };
    const Case cases[] = {
        {"ASCII", 1, "HMS DARING", "HMS DARING"},
        {"empty", 1, "", std::nullopt},
        {"unused character set (0)", 0, "HMS DARING", std::nullopt},
        {"army marking (2)", 2, "HMS DARING", std::nullopt},
        {"a control byte", 1, "AB\tC", std::nullopt},
        {"a byte above 0x7E", 1, "AB\x7F", std::nullopt},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        dis::EntityState s = ship(0.0, 2);
        s.marking_charset = c.charset;
        s.marking = c.marking;
        EXPECT_EQ(dis::observation_of(s).name, c.expected);
    }
}

// --- Entity types ---------------------------------------------------------------------------

TEST(DisEntityTypes, ParsesPatterns) {
    const auto p = dis::parse_entity_pattern("1.3.225.6");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->kind, 1);
    EXPECT_EQ(p->domain, 3);
    EXPECT_EQ(p->country, 225);
    EXPECT_EQ(p->category, 6);
    EXPECT_FALSE(p->subcategory || p->specific || p->extra);

    const auto q = dis::parse_entity_pattern("1.3.*.61");
    ASSERT_TRUE(q);
    EXPECT_FALSE(q->country);
    EXPECT_EQ(q->category, 61);
    EXPECT_EQ(dis::fixed_fields(*q), 3);

    const auto full = dis::parse_entity_pattern("1.3.65535.255.255.255.255");
    ASSERT_TRUE(full);
    EXPECT_EQ(full->country, 65535);
    EXPECT_EQ(full->extra, 255);
    EXPECT_EQ(dis::fixed_fields(*full), 7);

    EXPECT_EQ(dis::fixed_fields(*dis::parse_entity_pattern("*")), 0);
    EXPECT_EQ(dis::parse_entity_pattern("1.3"), dis::parse_entity_pattern("1.3.*.*.*.*.*"));
    EXPECT_EQ(dis::format_entity_pattern(*q), "1.3.*.61.*.*.*");
}

TEST(DisEntityTypes, RejectsBadPatterns) {
    constexpr const char* bad[] = {
        "",
        "1..3",
        "1.3.",
        ".1.3",
        "256.3",
        "1.3.65536",
        "1.-3",
        "+1.3",
        " 1.3",
        "1.3 ",
        "1.3.225.6.1.0.0.0",
        "a.b",
        "1.3.0x10",
        "1.3.999999",
        "1.3.**",
        "1,3",
    };
    for (const char* text : bad) {
        SCOPED_TRACE(text);
        EXPECT_FALSE(dis::parse_entity_pattern(text).has_value());
    }
}

TEST(DisEntityTypes, FormatsTypes) {
    EXPECT_EQ(dis::format_entity_type({1, 3, 225, 6, 1, 0, 0}), "1.3.225.6.1.0.0");
    EXPECT_EQ(dis::format_entity_type({255, 0, 65535, 0, 0, 0, 255}), "255.0.65535.0.0.0.255");
}

TEST(DisEntityTypes, TheMostSpecificPatternWins) {
    const auto pattern = [](const char* text) { return *dis::parse_entity_pattern(text); };
    const dis::EntityClass table[] = {
        {pattern("1.3"), 50, 10, 90, "A"},      {pattern("1.3.225"), 60, 10, 90, "B"},
        {pattern("1.3.*.4"), 155, 20, 35, "C"}, {pattern("1.3.225.4"), 150, 20, 35, "D"},
        {pattern("1.3.*.*.1"), 10, 3, 37, "E"},  // ties with C for 1.3.x.4.1: C is first
    };
    const auto label = [&](const dis::EntityType& t) {
        const dis::EntityClass* c = dis::match_entity_class(table, t);
        return c != nullptr ? c->label : std::string{"none"};
    };
    EXPECT_EQ(label({1, 3, 225, 4, 0, 0, 0}), "D");
    EXPECT_EQ(label({1, 3, 225, 5, 0, 0, 0}), "B");
    EXPECT_EQ(label({1, 3, 222, 4, 0, 0, 0}), "C");
    EXPECT_EQ(label({1, 3, 222, 4, 1, 0, 0}), "C");
    EXPECT_EQ(label({1, 3, 222, 9, 1, 0, 0}), "E");
    EXPECT_EQ(label({1, 3, 0, 0, 0, 0, 0}), "A");
    EXPECT_EQ(label({1, 2, 225, 4, 0, 0, 0}), "none");
}

TEST(DisEntityTypes, Defaults) {
    struct Case {
        dis::EntityType type;
        const char* label;
        std::uint32_t ais_ship_type;
    };
    const Case cases[] = {
        {{1, 3, 225, 4, 2, 1, 0}, "guided missile destroyer", 35},
        {{1, 3, 224, 1, 0, 0, 0}, "carrier", 35},
        {{1, 3, 225, 62, 0, 0, 0}, "coast guard cutter", 55},
        {{1, 3, 153, 80, 0, 0, 0}, "passenger vessel", 60},
        {{1, 3, 153, 80, 3, 0, 0}, "high speed ferry", 40},
        {{1, 3, 0, 81, 3, 0, 0}, "container ship", 70},
        {{1, 3, 0, 82, 0, 0, 0}, "tanker", 80},
        {{1, 3, 0, 83, 3, 0, 0}, "tugboat", 52},
        {{1, 3, 0, 84, 0, 0, 0}, "private motorboat", 37},
        {{1, 3, 222, 85, 2, 0, 0}, "medium sailboat", 36},
        {{1, 3, 222, 85, 9, 0, 0}, "private sailboat", 36},
        {{1, 3, 0, 86, 1, 0, 0}, "small fishing vessel", 30},
        {{1, 3, 0, 87, 0, 0, 0}, "other vessel", 90},
        {{1, 3, 0, 100, 0, 0, 0}, "search and rescue vessel", 51},
        {{1, 3, 0, 0, 0, 0, 0}, "surface platform", 90},
        {{1, 3, 0, 200, 0, 0, 0}, "surface platform", 90},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(dis::format_entity_type(c.type));
        const dis::EntityClass* k = dis::match_entity_class(dis::default_entity_classes(), c.type);
        ASSERT_NE(k, nullptr);
        EXPECT_EQ(k->label, c.label);
        EXPECT_EQ(k->ais_ship_type, c.ais_ship_type);
    }
    EXPECT_EQ(dis::match_entity_class(dis::default_entity_classes(), {1, 2, 225, 1, 0, 0, 0}),
              nullptr);
    EXPECT_EQ(dis::match_entity_class(dis::default_entity_classes(), {1, 4, 225, 1, 0, 0, 0}),
              nullptr);
}

TEST(DisEntityTypes, DefaultsAreSurfacePlatformsWithHulls) {
    const auto table = dis::default_entity_classes();
    ASSERT_GT(table.size(), 40U);
    for (std::size_t i = 0; i < table.size(); ++i) {
        const dis::EntityClass& c = table[i];
        SCOPED_TRACE(c.label);
        EXPECT_EQ(c.pattern.kind, 1);
        EXPECT_EQ(c.pattern.domain, 3);
        EXPECT_GT(c.beam_m, 0.0);
        EXPECT_GT(c.length_m, 1.5 * c.beam_m);
        EXPECT_GE(c.ais_ship_type, 30U);
        EXPECT_LE(c.ais_ship_type, 90U);
        EXPECT_FALSE(c.label.empty());
        for (std::size_t j = i + 1; j < table.size(); ++j) {
            EXPECT_FALSE(table[j].pattern == c.pattern) << table[j].label;
        }
    }
}
