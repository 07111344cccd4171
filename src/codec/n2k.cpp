// NMEA 2000 decoding; see n2k.hpp. Field offsets and lengths are in bits, least significant
// first (NMEA 2000 is little-endian throughout), as canboat's docs/canboat.json gives them.
#include "codec/n2k.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace wake::codec::n2k {

namespace {

constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr double knots_per_mps = 3600.0 / 1852.0;  // 1 international nautical mile = 1852 m

// The PGNs decoded here (canboat.json "Type": Single or Fast).
constexpr std::uint32_t pgn_vessel_heading = 127250;        // Single, 8 bytes
constexpr std::uint32_t pgn_rate_of_turn = 127251;          // Single
constexpr std::uint32_t pgn_magnetic_variation = 127258;    // Single
constexpr std::uint32_t pgn_speed = 128259;                 // Single
constexpr std::uint32_t pgn_position_rapid = 129025;        // Single
constexpr std::uint32_t pgn_cog_sog_rapid = 129026;         // Single
constexpr std::uint32_t pgn_gnss_position = 129029;         // Fast, 43 bytes and more
constexpr std::uint32_t pgn_ais_class_a_position = 129038;  // Fast, 28 bytes
constexpr std::uint32_t pgn_ais_class_b_position = 129039;  // Fast, 27 bytes
constexpr std::uint32_t pgn_ais_class_a_static = 129794;    // Fast, 76 bytes
constexpr std::uint32_t pgn_ais_class_b_static_a = 129809;  // Fast, 27 bytes
constexpr std::uint32_t pgn_ais_class_b_static_b = 129810;  // Fast, 35 bytes

constexpr std::array<std::uint32_t, 12> decoded = {
    pgn_vessel_heading,       pgn_rate_of_turn,
    pgn_magnetic_variation,   pgn_speed,
    pgn_position_rapid,       pgn_cog_sog_rapid,
    pgn_gnss_position,        pgn_ais_class_a_position,
    pgn_ais_class_b_position, pgn_ais_class_a_static,
    pgn_ais_class_b_static_a, pgn_ais_class_b_static_b};

/// A payload's fields by bit offset and length.
class Bits {
public:
    explicit Bits(std::span<const std::uint8_t> p) : p_(p) {}

    [[nodiscard]] bool has(std::size_t offset, std::size_t n) const noexcept {
        return offset + n <= p_.size() * 8;
    }
    /// `n` (at most 64) bits from bit `offset`: the bytes that hold them, least significant
    /// first, shifted down (a field of 64 bits at an odd offset spans nine bytes).
    [[nodiscard]] std::uint64_t raw(std::size_t offset, std::size_t n) const noexcept {
        if (n == 0) return 0;
        const std::size_t first = offset / 8;
        const std::size_t bytes = (offset + n - 1) / 8 - first + 1;
        const std::size_t shift = offset % 8;
        std::uint64_t v = 0;
        for (std::size_t i = 0; i < bytes && i < 8; ++i) {
            v |= static_cast<std::uint64_t>(p_[first + i]) << (8 * i);
        }
        v >>= shift;
        if (bytes == 9) v |= static_cast<std::uint64_t>(p_[first + 8]) << (64 - shift);
        return n >= 64 ? v : v & ((std::uint64_t{1} << n) - 1U);
    }
    /// An unsigned field, or empty when it holds one of its reserved values (the top three of
    /// a field of 4 bits or more; the top one of a 2- or 3-bit field).
    [[nodiscard]] std::optional<std::uint64_t> u(std::size_t offset, std::size_t n) const noexcept {
        const std::uint64_t v = raw(offset, n);
        const std::uint64_t max = n >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1U;
        const std::uint64_t reserved = n >= 4 ? 3U : n >= 2 ? 1U : 0U;
        if (v > max - reserved) return std::nullopt;
        return v;
    }
    /// A signed field, or empty when it holds one of its reserved values (the top three of
    /// its positive range, or its most negative value).
    [[nodiscard]] std::optional<std::int64_t> s(std::size_t offset, std::size_t n) const noexcept {
        const std::uint64_t v = raw(offset, n);
        const std::uint64_t sign = std::uint64_t{1} << (n - 1);
        const std::int64_t max = static_cast<std::int64_t>(sign - 1U);
        std::int64_t x = 0;
        if ((v & sign) != 0U) {
            if (v == sign) return std::nullopt;  // the most negative value
            // Two's complement of n bits: v − 2^n, computed without overflowing.
            x = -static_cast<std::int64_t>(((~v) & (sign - 1U)) + 1U);
        } else {
            x = static_cast<std::int64_t>(v);
        }
        if (x > max - 3) return std::nullopt;
        return x;
    }
    /// A fixed-length string of `bytes` bytes: up to the first NUL, 0xFF or non-printable
    /// byte, trailing '@' padding (AIS's) and spaces cut; empty if nothing is left.
    [[nodiscard]] std::optional<std::string> text(std::size_t offset_bits,
                                                  std::size_t bytes) const {
        std::string out;
        const std::size_t first = offset_bits / 8;
        for (std::size_t i = 0; i < bytes; ++i) {
            const std::uint8_t c = p_[first + i];
            if (c < 0x20 || c > 0x7E) break;
            out.push_back(static_cast<char>(c));
        }
        while (!out.empty() && (out.back() == '@' || out.back() == ' ')) out.pop_back();
        if (out.empty()) return std::nullopt;
        return out;
    }

private:
    std::span<const std::uint8_t> p_;
};

/// What a decoder fills: the observation, and (when asked) the fields in canboat's names and
/// units (radians, m/s, metres), for wake-decode.
struct Out {
    Observation& o;
    std::vector<Field>* fields;
    void put(std::string_view name, double v) const {
        if (fields != nullptr) fields->push_back({name, v});
    }
    void put(std::string_view name, std::uint64_t v) const {
        if (fields != nullptr) fields->push_back({name, v});
    }
    void put(std::string_view name, const std::optional<std::string>& v) const {
        if (fields != nullptr && v) fields->push_back({name, *v});
    }
    void put_text(std::string_view name, std::string v) const {
        if (fields != nullptr) fields->push_back({name, std::move(v)});
    }
    /// An unsigned / signed field at its resolution, when available.
    void field_u(std::string_view name, const Bits& b, std::size_t offset, std::size_t n,
                 double resolution) const {
        if (fields == nullptr) return;
        if (const auto v = b.u(offset, n)) put(name, static_cast<double>(*v) * resolution);
    }
    void field_s(std::string_view name, const Bits& b, std::size_t offset, std::size_t n,
                 double resolution) const {
        if (fields == nullptr) return;
        if (const auto v = b.s(offset, n)) put(name, static_cast<double>(*v) * resolution);
    }
    /// DIRECTION_REFERENCE (2 bits): True, Magnetic, Error.
    void reference(std::string_view name, const Bits& b, std::size_t offset) const {
        if (fields == nullptr) return;
        if (const auto v = b.u(offset, 2)) {
            put_text(name, *v == 0 ? "True" : *v == 1 ? "Magnetic" : "Error");
        }
    }
};

double wrap_deg(double d) noexcept {
    d = std::fmod(d, 360.0);
    return d < 0.0 ? d + 360.0 : d;
}

// Angles out of their range drop themselves (named in Observation::dropped); the PGN keeps its
// other fields. Only a position that defines its PGN (129025, 129029) rejects it.

/// An angle field of 0.0001 rad in 0..2π (headings, courses), in degrees; past 2π, dropped as
/// `field`.
std::optional<double> bearing_deg(const Bits& b, std::size_t offset, DroppedField field,
                                  Observation& o) {
    const auto raw = b.u(offset, 16);
    if (!raw) return std::nullopt;
    const double rad = static_cast<double>(*raw) * 1e-4;
    if (rad > 2.0 * std::numbers::pi + 1e-4) {
        o.dropped.add(field, DropReason::out_of_range);
        return std::nullopt;
    }
    return wrap_deg(rad * deg_per_rad);
}

/// A signed angle of 0.0001 rad in −π..π (deviation, variation), in degrees; dropped past it.
std::optional<double> signed_angle_deg(const Bits& b, std::size_t offset, DroppedField field,
                                       Observation& o) {
    const auto raw = b.s(offset, 16);
    if (!raw) return std::nullopt;
    const double rad = static_cast<double>(*raw) * 1e-4;
    if (std::abs(rad) > std::numbers::pi + 1e-4) {
        o.dropped.add(field, DropReason::out_of_range);
        return std::nullopt;
    }
    return rad * deg_per_rad;
}

/// A speed of 0.01 m/s (u16), in knots.
std::optional<double> speed_kn(const Bits& b, std::size_t offset) {
    const auto raw = b.u(offset, 16);
    if (!raw) return std::nullopt;
    return static_cast<double>(*raw) * 0.01 * knots_per_mps;
}

/// Whether a position out of range rejects its PGN (it is what the PGN is for) or only drops
/// itself (an AIS report, which still says who the vessel is and how it moves).
enum class PositionRole : std::uint8_t { defining, droppable };

/// Latitude and longitude at `lat_offset` / `lon_offset`, `n` bits each at `resolution`
/// degrees; both or neither.
Result<void> position(const Bits& b, std::size_t lat_offset, std::size_t lon_offset, std::size_t n,
                      double resolution, Observation& o, PositionRole role) {
    const auto lat = b.s(lat_offset, n);
    const auto lon = b.s(lon_offset, n);
    if (!lat || !lon) return {};
    const double lat_deg = static_cast<double>(*lat) * resolution;
    const double lon_deg = static_cast<double>(*lon) * resolution;
    if (std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 180.0) {
        if (role == PositionRole::defining) return Error::out_of_range;
        o.dropped.add(DroppedField::position, DropReason::out_of_range);
        return {};
    }
    o.lat_deg = lat_deg;
    o.lon_deg = lon_deg;
    return {};
}

/// AIS User ID (MMSI, 32 bits at bit 8 of every AIS PGN; canboat RangeMin 2000000).
Result<std::uint32_t> ais_mmsi(const Bits& b) {
    const auto mmsi = b.u(8, 32);
    if (!mmsi || *mmsi < 2000000U || *mmsi > 999999999U) return Error::out_of_range;
    return static_cast<std::uint32_t>(*mmsi);
}

bool any_state(const Observation& o) noexcept {
    return o.lat_deg || o.heading_true_deg || o.heading_magnetic_deg || o.magnetic_variation_deg ||
           o.cog_true_deg || o.sog_kn || o.stw_kn || o.rot_deg_per_min || o.utc_time_s_of_day ||
           o.utc_date_yyyymmdd || o.name || o.callsign || o.ship_type || o.to_bow_m ||
           o.to_port_m || o.draught_m || o.mothership_mmsi;
}

// PGN 127250 Vessel Heading: sid 0/8, heading 8/16 (0.0001 rad), deviation 24/16 signed,
// variation 40/16 signed, reference 56/2 (DIRECTION_REFERENCE: 0 true, 1 magnetic).
// Magnetic heading = sensor + deviation; true = magnetic + variation (as NMEA 0183 HDG).
Result<void> vessel_heading(const Bits& b, Out& out) {
    Observation& o = out.o;
    out.field_u("Heading", b, 8, 16, 1e-4);
    out.field_s("Deviation", b, 24, 16, 1e-4);
    out.field_s("Variation", b, 40, 16, 1e-4);
    out.reference("Reference", b, 56);
    const auto reference = b.u(56, 2);
    const auto heading =
        bearing_deg(b, 8,
                    reference == std::optional<std::uint64_t>{1} ? DroppedField::heading_magnetic
                                                                 : DroppedField::heading_true,
                    o);
    // A dropped deviation counts as none given, as in NMEA 0183 HDG.
    const auto deviation = signed_angle_deg(b, 24, DroppedField::magnetic_deviation, o);
    const auto variation = signed_angle_deg(b, 40, DroppedField::magnetic_variation, o);
    if (variation) o.magnetic_variation_deg = *variation;
    if (!heading || !reference) return {};
    if (*reference == 0) {
        o.heading_true_deg = *heading;
    } else if (*reference == 1) {
        const double magnetic = wrap_deg(*heading + deviation.value_or(0.0));
        o.heading_magnetic_deg = magnetic;
        if (variation) o.heading_true_deg = wrap_deg(magnetic + *variation);
    }
    return {};
}

// PGN 127251 Rate of Turn: sid 0/8, rate 8/32 signed (3.125e-08 rad/s).
Result<void> rate_of_turn(const Bits& b, Out& out) {
    Observation& o = out.o;
    out.field_s("Rate", b, 8, 32, 3.125e-08);
    const auto rate = b.s(8, 32);
    if (!rate) return {};
    o.rot_deg_per_min = static_cast<double>(*rate) * 3.125e-08 * deg_per_rad * 60.0;
    return {};
}

// PGN 127258 Magnetic Variation: sid 0/8, source 8/4, age of service 16/16 (days), variation
// 32/16 signed (0.0001 rad).
Result<void> magnetic_variation(const Bits& b, Out& out) {
    Observation& o = out.o;
    out.field_s("Variation", b, 32, 16, 1e-4);
    o.magnetic_variation_deg = signed_angle_deg(b, 32, DroppedField::magnetic_variation, o);
    return {};
}

// PGN 128259 Speed: sid 0/8, speed water referenced 8/16 (0.01 m/s), speed ground referenced
// 24/16, water referenced type 40/8, speed direction 48/4.
Result<void> speed(const Bits& b, Out& out) {
    Observation& o = out.o;
    out.field_u("Speed Water Referenced", b, 8, 16, 0.01);
    out.field_u("Speed Ground Referenced", b, 24, 16, 0.01);
    o.stw_kn = speed_kn(b, 8);
    o.sog_kn = speed_kn(b, 24);
    return {};
}

// PGN 129025 Position, Rapid Update: latitude 0/32 signed (1e-07 deg), longitude 32/32.
Result<void> position_rapid(const Bits& b, Out& out) {
    Observation& o = out.o;
    out.field_s("Latitude", b, 0, 32, 1e-07);
    out.field_s("Longitude", b, 32, 32, 1e-07);
    return position(b, 0, 32, 32, 1e-07, o, PositionRole::defining);
}

// PGN 129026 COG & SOG, Rapid Update: sid 0/8, COG reference 8/2 (0 true, 1 magnetic), COG
// 16/16 (0.0001 rad), SOG 32/16 (0.01 m/s). A magnetic COG is not kept (no field for it).
Result<void> cog_sog_rapid(const Bits& b, Out& out) {
    Observation& o = out.o;
    out.reference("COG Reference", b, 8);
    out.field_u("COG", b, 16, 16, 1e-4);
    out.field_u("SOG", b, 32, 16, 0.01);
    // A magnetic course out of range drops nothing the observation would have kept.
    if (b.u(8, 2) == std::optional<std::uint64_t>{0}) {
        o.cog_true_deg = bearing_deg(b, 16, DroppedField::cog, o);
    }
    o.sog_kn = speed_kn(b, 32);
    return {};
}

// PGN 129029 GNSS Position Data: sid 0/8, date 8/16 (days since 1970-01-01), time 24/32
// (0.0001 s since midnight), latitude 56/64 signed (1e-16 deg), longitude 120/64, altitude
// 184/64, GNSS type 248/4, method 252/4 (GNS_METHOD: 0 no GNSS), ...
Result<void> gnss_position(const Bits& b, Out& out) {
    Observation& o = out.o;
    if (b.has(0, 256)) {
        out.field_s("Latitude", b, 56, 64, 1e-16);
        out.field_s("Longitude", b, 120, 64, 1e-16);
        out.field_s("Altitude", b, 184, 64, 1e-06);
        if (const auto m = b.u(252, 4)) out.put("Method", *m);
    }
    if (!b.has(0, 256)) return Error::payload_too_short;
    const auto method = b.u(252, 4);
    if (method && *method == 0) return Error::invalid_status;
    if (const auto days = b.u(8, 16)) {
        // Days since 1970-01-01 to a civil date (proleptic Gregorian).
        const std::int64_t z = static_cast<std::int64_t>(*days) + 719468;
        const std::int64_t era = z / 146097;
        const std::int64_t doe = z - era * 146097;
        const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
        const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
        const std::int64_t mp = (5 * doy + 2) / 153;
        const std::int64_t d = doy - (153 * mp + 2) / 5 + 1;
        const std::int64_t m = mp < 10 ? mp + 3 : mp - 9;
        const std::int64_t y = yoe + era * 400 + (m <= 2 ? 1 : 0);
        o.utc_date_yyyymmdd = static_cast<std::int32_t>(y * 10000 + m * 100 + d);
        if (out.fields != nullptr) {  // canboat's "2013.03.01"
            std::string date = std::to_string(y) + ".";
            date += (m < 10 ? "0" : "") + std::to_string(m) + "." + (d < 10 ? "0" : "") +
                    std::to_string(d);
            out.put_text("Date", std::move(date));
        }
    }
    if (const auto time = b.u(24, 32)) {
        const double s = static_cast<double>(*time) * 1e-4;
        if (s >= 86401.0) {  // a leap second at most
            o.dropped.add(DroppedField::utc_time, DropReason::out_of_range);
        } else {
            o.utc_time_s_of_day = s;
        }
        if (out.fields != nullptr) {  // canboat's "19:28:16", with the fraction if any
            const auto whole = static_cast<std::uint32_t>(*time / 10000U);
            const auto frac = static_cast<std::uint32_t>(*time % 10000U);
            const auto two = [](std::uint32_t v) {
                return std::string(v < 10 ? "0" : "") + std::to_string(v);
            };
            std::string t =
                two(whole / 3600U) + ":" + two(whole / 60U % 60U) + ":" + two(whole % 60U);
            if (frac != 0) {
                std::string f = std::to_string(frac + 10000U).substr(1);
                while (f.back() == '0') f.pop_back();
                t += "." + f;
            }
            out.put_text("Time", std::move(t));
        }
    }
    return position(b, 56, 120, 64, 1e-16, o, PositionRole::defining);
}

// AIS position reports, PGN 129038 (class A) and 129039 (class B): message id 0/6, repeat 6/2,
// user id 8/32, longitude 40/32 signed (1e-07 deg), latitude 72/32, position accuracy 104/1,
// RAIM 105/1, time stamp 106/6, COG 112/16 (0.0001 rad), SOG 128/16 (0.01 m/s), communication
// state 144/19, transceiver 163/5, heading 168/16 (0.0001 rad); class A: rate of turn 184/16
// signed (3.125e-05 rad/s), nav status 200/4.
Result<void> ais_position(const Bits& b, bool class_a, Out& out) {
    Observation& o = out.o;
    if (b.has(0, class_a ? 200 : 184)) {
        if (const auto id = b.u(8, 32)) out.put("User ID", *id);
        out.field_s("Longitude", b, 40, 32, 1e-07);
        out.field_s("Latitude", b, 72, 32, 1e-07);
        out.field_u("COG", b, 112, 16, 1e-4);
        out.field_u("SOG", b, 128, 16, 0.01);
        out.field_u("Heading", b, 168, 16, 1e-4);
        if (class_a) out.field_s("Rate of Turn", b, 184, 16, 3.125e-05);
    }
    if (!b.has(0, class_a ? 200 : 184)) return Error::payload_too_short;
    auto mmsi = ais_mmsi(b);
    if (!mmsi) return mmsi.error();
    o.identity = Identity::mmsi;
    o.mmsi = *mmsi;
    if (auto r = position(b, 72, 40, 32, 1e-07, o, PositionRole::droppable); !r) return r;
    o.cog_true_deg = bearing_deg(b, 112, DroppedField::cog, o);
    o.sog_kn = speed_kn(b, 128);
    o.heading_true_deg = bearing_deg(b, 168, DroppedField::heading_true, o);
    if (class_a) {
        if (const auto rot = b.s(184, 16)) {
            o.rot_deg_per_min = static_cast<double>(*rot) * 3.125e-05 * deg_per_rad * 60.0;
        }
    }
    return {};
}

/// Hull extremes from the AIS length and beam and the reference point's distances from the
/// bow and starboard (0.1 m each), when all four are given.
void ais_dimensions(const Bits& b, std::size_t length_offset, std::size_t beam_offset,
                    std::size_t from_starboard_offset, std::size_t from_bow_offset,
                    Observation& o) {
    const auto length = b.u(length_offset, 16);
    const auto beam = b.u(beam_offset, 16);
    const auto from_starboard = b.u(from_starboard_offset, 16);
    const auto from_bow = b.u(from_bow_offset, 16);
    if (!length || !beam || !from_starboard || !from_bow || *length == 0 || *beam == 0) return;
    if (*from_bow > *length || *from_starboard > *beam) {  // the antenna outside the hull
        o.dropped.add(DroppedField::dimensions, DropReason::out_of_range);
        return;
    }
    o.to_bow_m = static_cast<double>(*from_bow) * 0.1;
    o.to_stern_m = static_cast<double>(*length - *from_bow) * 0.1;
    o.to_starboard_m = static_cast<double>(*from_starboard) * 0.1;
    o.to_port_m = static_cast<double>(*beam - *from_starboard) * 0.1;
}

/// SHIP_TYPE (8 bits): 0 is "not available" in ITU-R M.1371, as in AIS's own type 5.
void ais_ship_type(const Bits& b, std::size_t offset, Observation& o) {
    const auto type = b.raw(offset, 8);
    if (type != 0) o.ship_type = static_cast<std::uint32_t>(type);
}

// PGN 129794 AIS Class A Static and Voyage Related Data: user id 8/32, IMO 40/32, callsign
// 72/56 (7 bytes), name 128/160 (20 bytes), type of ship 288/8, length 296/16 (0.1 m), beam
// 312/16, position reference from starboard 328/16, from bow 344/16, ETA date 360/16, ETA time
// 376/32, draft 408/16 (0.01 m), destination 424/160.
Result<void> ais_class_a_static(const Bits& b, Out& out) {
    Observation& o = out.o;
    if (!b.has(0, 424)) return Error::payload_too_short;
    auto mmsi = ais_mmsi(b);
    if (!mmsi) return mmsi.error();
    o.identity = Identity::mmsi;
    o.mmsi = *mmsi;
    o.callsign = b.text(72, 7);
    o.name = b.text(128, 20);
    ais_ship_type(b, 288, o);
    out.put("User ID", std::uint64_t{*mmsi});
    out.put("Callsign", o.callsign);
    out.put("Name", o.name);
    out.put("Type of ship", b.raw(288, 8));
    out.field_u("Length", b, 296, 16, 0.1);
    out.field_u("Beam", b, 312, 16, 0.1);
    out.field_u("Position reference from Starboard", b, 328, 16, 0.1);
    out.field_u("Position reference from Bow", b, 344, 16, 0.1);
    out.field_u("Draft", b, 408, 16, 0.01);
    ais_dimensions(b, 296, 312, 328, 344, o);
    if (const auto draft = b.u(408, 16); draft && *draft > 0) {
        o.draught_m = static_cast<double>(*draft) * 0.01;
    }
    return {};
}

// PGN 129809 AIS Class B static data (msg 24 Part A): user id 8/32, name 40/160.
Result<void> ais_class_b_static_a(const Bits& b, Out& out) {
    Observation& o = out.o;
    if (!b.has(0, 200)) return Error::payload_too_short;
    auto mmsi = ais_mmsi(b);
    if (!mmsi) return mmsi.error();
    o.identity = Identity::mmsi;
    o.mmsi = *mmsi;
    o.name = b.text(40, 20);
    out.put("User ID", std::uint64_t{*mmsi});
    out.put("Name", o.name);
    return {};
}

// PGN 129810 AIS Class B static data (msg 24 Part B): user id 8/32, type of ship 40/8, vendor
// id 48/56, callsign 104/56, length 160/16 (0.1 m), beam 176/16, position reference from
// starboard 192/16, from bow 208/16, mothership user id 224/32.
Result<void> ais_class_b_static_b(const Bits& b, Out& out) {
    Observation& o = out.o;
    if (!b.has(0, 256)) return Error::payload_too_short;
    auto mmsi = ais_mmsi(b);
    if (!mmsi) return mmsi.error();
    o.identity = Identity::mmsi;
    o.mmsi = *mmsi;
    ais_ship_type(b, 40, o);
    o.callsign = b.text(104, 7);
    out.put("User ID", std::uint64_t{*mmsi});
    out.put("Type of ship", b.raw(40, 8));
    out.put("Callsign", o.callsign);
    out.field_u("Length", b, 160, 16, 0.1);
    out.field_u("Beam", b, 176, 16, 0.1);
    out.field_u("Position reference from Starboard", b, 192, 16, 0.1);
    out.field_u("Position reference from Bow", b, 208, 16, 0.1);
    if (const auto m = b.u(224, 32)) out.put("Mothership User ID", *m);
    ais_dimensions(b, 160, 176, 192, 208, o);
    if (const auto mother = b.u(224, 32); mother && *mother != 0) {
        if (*mother >= 2000000U && *mother <= 999999999U) {
            o.mothership_mmsi = static_cast<std::uint32_t>(*mother);
        } else {
            o.dropped.add(DroppedField::mothership_mmsi, DropReason::out_of_range);
        }
    }
    return {};
}

}  // namespace

CanId parse_can_id(std::uint32_t id29) noexcept {
    CanId c;
    c.priority = static_cast<std::uint8_t>((id29 >> 26) & 0x7U);
    c.source = static_cast<std::uint8_t>(id29 & 0xFFU);
    const std::uint32_t dp = (id29 >> 24) & 0x3U;  // data page and extended data page
    const std::uint32_t pf = (id29 >> 16) & 0xFFU;
    const std::uint32_t ps = (id29 >> 8) & 0xFFU;
    if (pf < 240) {  // PDU1: PS is the destination address
        c.destination = static_cast<std::uint8_t>(ps);
        c.pgn = dp << 16 | pf << 8;
    } else {  // PDU2: PS is the group extension, the message is global
        c.destination = 255;
        c.pgn = dp << 16 | pf << 8 | ps;
    }
    return c;
}

std::uint32_t make_can_id(const CanId& id) noexcept {
    const std::uint32_t pf = (id.pgn >> 8) & 0xFFU;
    const std::uint32_t ps = pf < 240 ? id.destination : id.pgn & 0xFFU;
    return static_cast<std::uint32_t>(id.priority & 0x7U) << 26 | (id.pgn & 0x30000U) << 8 |
           pf << 16 | ps << 8 | id.source;
}

std::string_view pgn_description(std::uint32_t pgn) noexcept {
    // canboat.json "Description".
    switch (pgn) {
        case pgn_vessel_heading:
            return "Vessel Heading";
        case pgn_rate_of_turn:
            return "Rate of Turn";
        case pgn_magnetic_variation:
            return "Magnetic Variation";
        case pgn_speed:
            return "Speed";
        case pgn_position_rapid:
            return "Position, Rapid Update";
        case pgn_cog_sog_rapid:
            return "COG & SOG, Rapid Update";
        case pgn_gnss_position:
            return "GNSS Position Data";
        case pgn_ais_class_a_position:
            return "AIS Class A Position Report";
        case pgn_ais_class_b_position:
            return "AIS Class B Position Report";
        case pgn_ais_class_a_static:
            return "AIS Class A Static and Voyage Related Data";
        case pgn_ais_class_b_static_a:
            return "AIS Class B static data (msg 24 Part A)";
        case pgn_ais_class_b_static_b:
            return "AIS Class B static data (msg 24 Part B)";
        default:
            return {};
    }
}

bool is_fast_packet(std::uint32_t pgn) noexcept {
    return pgn == pgn_gnss_position || pgn == pgn_ais_class_a_position ||
           pgn == pgn_ais_class_b_position || pgn == pgn_ais_class_a_static ||
           pgn == pgn_ais_class_b_static_a || pgn == pgn_ais_class_b_static_b;
}

bool is_decoded(std::uint32_t pgn) noexcept {
    return std::find(decoded.begin(), decoded.end(), pgn) != decoded.end();
}

std::span<const std::uint32_t> decoded_pgns() noexcept {
    return decoded;
}

FastPacketAssembler::FastPacketAssembler(FastPacketOptions options) : options_(options) {
    options_.max_pending_per_source = std::max<std::size_t>(options_.max_pending_per_source, 1);
}

std::size_t FastPacketAssembler::pending() const noexcept {
    return pending_.size();
}

void FastPacketAssembler::drop(std::vector<Packet>::iterator it, FastPacketDrop reason) {
    ++stats_.dropped[static_cast<std::size_t>(reason)];
    pending_.erase(it);
}

void FastPacketAssembler::expire(double now_s) {
    // A clock that went back by more than the timeout (a log replayed again) ends them too.
    const auto old = std::remove_if(pending_.begin(), pending_.end(), [&](const Packet& p) {
        return now_s - p.last_s > options_.timeout_s || now_s < p.last_s - options_.timeout_s;
    });
    stats_.dropped[static_cast<std::size_t>(FastPacketDrop::timeout)] +=
        static_cast<std::uint64_t>(pending_.end() - old);
    pending_.erase(old, pending_.end());
}

Result<std::optional<std::span<const std::uint8_t>>> FastPacketAssembler::add(
    const CanId& id, std::span<const std::uint8_t> data, double now_s) {
    using Out = std::optional<std::span<const std::uint8_t>>;
    if (data.empty()) return Error::bad_frame;
    expire(now_s);
    // Byte 0: sequence counter (top 3 bits), frame counter (low 5); frame 0 then carries the
    // total length and the first 6 bytes, every later frame 7 more (canboat, "fast packet").
    const auto sequence = static_cast<std::uint8_t>(data[0] >> 5);
    const auto frame = static_cast<std::uint32_t>(data[0] & 0x1FU);
    auto it = std::find_if(pending_.begin(), pending_.end(), [&](const Packet& p) {
        return p.source == id.source && p.pgn == id.pgn;
    });
    bool ended_one = false;
    if (it != pending_.end()) {
        // Another packet begun before this one was whole: another sequence id, or a first
        // frame again (senders count sequences 0..7 round). A frame counter the packet has
        // already had means the frames are not of one packet (canboat's analyzer starts over
        // then too). The old packet is lost; this frame begins the next.
        const bool repeated = (it->received & (1U << frame)) != 0U;
        if (it->sequence != sequence || repeated) {
            drop(it, it->sequence != sequence || frame == 0 ? FastPacketDrop::new_message
                                                            : FastPacketDrop::out_of_sequence);
            it = pending_.end();
            ended_one = true;
        }
    }
    if (it == pending_.end()) {
        std::size_t of_source = 0;
        for (const Packet& p : pending_) of_source += p.source == id.source ? 1U : 0U;
        if (of_source >= options_.max_pending_per_source) {
            const auto oldest = std::min_element(
                pending_.begin(), pending_.end(), [&](const Packet& a, const Packet& b) {
                    return (a.source == id.source ? a.last_s : INFINITY) <
                           (b.source == id.source ? b.last_s : INFINITY);
                });
            drop(oldest, FastPacketDrop::evicted);
        }
        Packet p;
        p.pgn = id.pgn;
        p.source = id.source;
        p.sequence = sequence;
        p.last_s = now_s;
        pending_.push_back(p);
        it = pending_.end() - 1;
    }
    Packet& p = *it;
    p.longest_gap_s = std::max(p.longest_gap_s, now_s - p.last_s);
    p.last_s = now_s;
    if (frame == 0) {
        if (data.size() < 2) return Error::bad_frame;
        if (data[1] > max_fast_packet_bytes) {
            drop(it, FastPacketDrop::too_long);
            return Error::fast_packet_too_long;
        }
        p.length = data[1];
        const std::size_t n = std::min<std::size_t>(data.size() - 2, 6);
        std::copy_n(data.begin() + 2, n, p.bytes.begin());
    } else {
        const std::size_t at = 6 + (frame - 1) * 7;
        if (at >= max_fast_packet_bytes ||
            (p.length >= 0 && at >= static_cast<std::size_t>(p.length))) {
            drop(it, FastPacketDrop::too_long);
            return Error::fast_packet_too_long;
        }
        const std::size_t n =
            std::min<std::size_t>({data.size() - 1, 7, max_fast_packet_bytes - at});
        std::copy_n(data.begin() + 1, n, p.bytes.begin() + static_cast<std::ptrdiff_t>(at));
    }
    p.received |= 1U << frame;
    if (p.length < 0) return ended_one ? Result<Out>{Error::fast_packet_lost} : Result<Out>{Out{}};
    // Frames needed: the first, then ceil((length − 6) / 7) more.
    const auto length = static_cast<std::size_t>(p.length);
    const std::size_t frames = length <= 6 ? 1 : 1 + (length - 6 + 6) / 7;
    const std::uint32_t need = frames >= 32 ? ~0U : (1U << frames) - 1U;
    if ((p.received & need) != need) {
        return ended_one ? Result<Out>{Error::fast_packet_lost} : Result<Out>{Out{}};
    }
    std::copy_n(p.bytes.begin(), length, done_.begin());
    ++stats_.completed;
    if (p.longest_gap_s > options_.late_s) ++stats_.late;
    pending_.erase(it);
    return Out{std::span<const std::uint8_t>{done_.data(), length}};
}

Result<Observation> decode_pgn(const CanId& id, std::span<const std::uint8_t> payload,
                               std::vector<Field>* fields) {
    const Bits b{payload};
    Observation o;
    Out out{o, fields};
    if (fields != nullptr) fields->clear();
    o.talker = "N2K";
    o.sentence = std::to_string(id.pgn);
    o.can_source = id.source;
    Result<void> r;
    switch (id.pgn) {
        case pgn_vessel_heading:
            if (!b.has(0, 58)) return Error::payload_too_short;
            r = vessel_heading(b, out);
            break;
        case pgn_rate_of_turn:
            if (!b.has(0, 40)) return Error::payload_too_short;
            r = rate_of_turn(b, out);
            break;
        case pgn_magnetic_variation:
            if (!b.has(0, 48)) return Error::payload_too_short;
            r = magnetic_variation(b, out);
            break;
        case pgn_speed:
            if (!b.has(0, 40)) return Error::payload_too_short;
            r = speed(b, out);
            break;
        case pgn_position_rapid:
            if (!b.has(0, 64)) return Error::payload_too_short;
            r = position_rapid(b, out);
            break;
        case pgn_cog_sog_rapid:
            if (!b.has(0, 48)) return Error::payload_too_short;
            r = cog_sog_rapid(b, out);
            break;
        case pgn_gnss_position:
            r = gnss_position(b, out);
            break;
        case pgn_ais_class_a_position:
            r = ais_position(b, true, out);
            break;
        case pgn_ais_class_b_position:
            r = ais_position(b, false, out);
            break;
        case pgn_ais_class_a_static:
            r = ais_class_a_static(b, out);
            break;
        case pgn_ais_class_b_static_a:
            r = ais_class_b_static_a(b, out);
            break;
        case pgn_ais_class_b_static_b:
            r = ais_class_b_static_b(b, out);
            break;
        default:
            return Error::unsupported_pgn;
    }
    if (!r) return r.error();
    // An AIS report says at least whom it is about; anything else must say something: a PGN
    // whose every field was dropped is out_of_range, one with every field not available
    // empty_field.
    if (o.identity != Identity::mmsi && !any_state(o)) {
        return o.dropped.empty() ? Error::empty_field : Error::out_of_range;
    }
    return o;
}

Result<std::optional<Observation>> Decoder::decode_frame(const CanFrame& frame, double now_s,
                                                         std::vector<Field>* fields) {
    if (frame.rtr || frame.error || frame.fd || !frame.extended) return Error::unsupported_pgn;
    if (frame.length > 8) return Error::bad_frame;
    const CanId id = parse_can_id(frame.id);
    if (!is_decoded(id.pgn)) return Error::unsupported_pgn;
    const std::span<const std::uint8_t> data{frame.data.data(), frame.length};
    if (!is_fast_packet(id.pgn)) {
        auto o = decode_pgn(id, data, fields);
        if (!o) return o.error();
        return std::optional<Observation>{std::move(*o)};
    }
    auto whole = fast_.add(id, data, now_s);
    if (!whole) return whole.error();
    if (!*whole) return std::optional<Observation>{};
    auto o = decode_pgn(id, **whole, fields);
    if (!o) return o.error();
    return std::optional<Observation>{std::move(*o)};
}

}  // namespace wake::codec::n2k
