// NMEA 2000 encoders; see n2k_writer.hpp. Each encoder lists its PGN's fields as canboat's
// docs/canboat.json has them, `name offset/length`, in bits from the start of the payload.
#include "codec/n2k_writer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace wake::codec::n2k {
namespace {

constexpr double rad_per_deg = std::numbers::pi / 180.0;
constexpr double mps_per_kn = 1852.0 / 3600.0;  // 1 international nautical mile = 1852 m

/// canboat's angle fields: 0.0001 rad.
constexpr double angle_resolution_rad = 1e-4;
/// canboat's speed fields: 0.01 m/s.
constexpr double speed_resolution_mps = 0.01;
/// canboat's AIS length, beam and reference-point fields: 0.1 m.
constexpr double ais_length_resolution_m = 0.1;

/// The largest bearing canboat's 0..2π field of 0.0001 rad holds: RangeMax 6.28318530717959
/// is 62831.85 steps.
constexpr long long max_bearing_steps = 62831;

/// A bearing (heading, course) for that field: wrapped into [0°, 360°) first, and a value
/// that rounds up to 2π (62832 steps) written as 0, the same direction.
double bearing_rad(double deg) noexcept {
    double d = std::fmod(deg, 360.0);
    if (d < 0.0) d += 360.0;
    const double rad = d * rad_per_deg;
    return std::llround(rad / angle_resolution_rad) > max_bearing_steps ? 0.0 : rad;
}

double mps_of(double kn) noexcept {
    return kn * mps_per_kn;
}

double rad_s_of(double deg_min) noexcept {
    return deg_min / 60.0 * rad_per_deg;
}

// Lookup values (canboat.json LookupEnumerations) written here.
constexpr std::uint64_t direction_true = 0;           // DIRECTION_REFERENCE
constexpr std::uint64_t water_reference_doppler = 2;  // WATER_REFERENCE: the NMEA 0183 VD log
constexpr std::uint64_t gns_gps = 0;                  // GNS
constexpr std::uint64_t gns_method_gnss_fix = 1;      // GNS_METHOD, as GGA's quality 1
constexpr std::uint64_t gns_integrity_none = 0;       // GNS_INTEGRITY: no integrity checking
constexpr std::uint64_t position_fix_device_gps = 1;  // POSITION_FIX_DEVICE, AIS's EPFD type
constexpr std::uint64_t ais_version_m1371_5 = 2;      // AIS_VERSION
constexpr std::uint64_t ais_available = 0;            // AVAILABLE: DTE ready
constexpr std::uint64_t repeat_initial = 0;           // REPEAT_INDICATOR
constexpr std::uint64_t special_maneuver_na = 0;      // AIS_SPECIAL_MANEUVER: not available

/// ITU-R M.1371-5: a class B "CS" unit reports this fixed communication state (ais_writer's
/// message 18 sends the same).
constexpr std::uint64_t cs_communication_state = 0b1100000000000000110U;

/// Vendor ID of message 24B (ais_writer's "WKS" manufacturer).
constexpr std::string_view vendor_id = "WKS";

/// AIS Transceiver information (AIS_TRANSCEIVER, 5 bits).
void transceiver_field(N2kFields& f, int transceiver) {
    f.raw(static_cast<std::uint64_t>(transceiver), 5);
}

/// How the static-data PGNs (129794, 129809, 129810) end: AIS Transceiver information /5,
/// Reserved /3, Sequence ID /8.
void ais_static_tail(N2kFields& f, int transceiver, std::uint8_t sid) {
    transceiver_field(f, transceiver);
    f.reserved(3);
    f.raw(sid, 8);
}

/// The three fields every AIS PGN starts with: Message ID 0/6, Repeat Indicator 6/2, User ID
/// 8/32 (the MMSI).
void ais_header(N2kFields& f, std::uint64_t message_id, std::uint32_t mmsi) {
    f.raw(message_id, 6);
    f.raw(repeat_initial, 2);
    f.raw(mmsi, 32);
}

/// The AIS position fields 129038 and 129039 share: Longitude 40/32 and Latitude 72/32 signed
/// (1e-07°), Position Accuracy 104/1, RAIM 105/1, Time Stamp 106/6, COG 112/16 (0.0001 rad),
/// SOG 128/16 (0.01 m/s), Communication State 144/19, AIS Transceiver information 163/5,
/// Heading 168/16.
void ais_position_fields(N2kFields& f, const ais::AisPosition& p, std::uint64_t communication_state,
                         int transceiver) {
    f.signed_number(p.lon_deg, 1e-07, 32);
    f.signed_number(p.lat_deg, 1e-07, 32);
    f.raw(p.high_accuracy ? 1U : 0U, 1);
    f.raw(0, 1);  // RAIM not in use, as ais_writer's messages 1 and 18
    f.raw(static_cast<std::uint64_t>(std::clamp(p.utc_second, 0, 59)), 6);
    f.number(bearing_rad(p.cog_deg), angle_resolution_rad, 16);
    f.number(mps_of(p.sog_kn), speed_resolution_mps, 16);
    f.raw(communication_state, 19);
    transceiver_field(f, transceiver);
    f.number(bearing_rad(p.heading_deg), angle_resolution_rad, 16);
}

/// Length, Beam, Position reference from Starboard, from Bow (0.1 m each), from the AIS
/// dimensions to the reference point: the whole metres a transponder sends over the VDL.
void ais_dimension_fields(N2kFields& f, const ais::AisStatic& s) {
    f.number(s.to_bow_m + s.to_stern_m, ais_length_resolution_m, 16);
    f.number(s.to_port_m + s.to_starboard_m, ais_length_resolution_m, 16);
    f.number(s.to_starboard_m, ais_length_resolution_m, 16);
    f.number(s.to_bow_m, ais_length_resolution_m, 16);
}

std::uint64_t ship_type_field(int ship_type) noexcept {
    return static_cast<std::uint64_t>(std::clamp(ship_type, 0, 255));  // SHIP_TYPE, 8 bits
}

/// Checks the payload against canboat.json "Length" and hands it out.
std::vector<std::uint8_t> finish(const N2kFields& f, std::size_t length_bytes) {
    assert(f.bits() == length_bytes * 8);
    (void)length_bytes;
    return f.bytes();
}

}  // namespace

std::uint8_t n2k_default_priority(std::uint32_t pgn) noexcept {
    switch (pgn) {
        case pgn_vessel_heading:
        case pgn_rate_of_turn:
        case pgn_speed:
        case pgn_position_rapid:
        case pgn_cog_sog_rapid:
            return 2;
        case pgn_gnss_position:
            return 3;
        case pgn_ais_class_a_position:
        case pgn_ais_class_b_position:
            return 4;
        default:  // 129794, 129809, 129810
            return 6;
    }
}

void N2kFields::raw(std::uint64_t value, int width) {
    assert(width > 0 && width <= 64);
    for (int i = 0; i < width; ++i) {
        if (bits_ % 8 == 0) bytes_.push_back(0);
        if (((value >> static_cast<unsigned>(i)) & 1U) != 0U) {
            bytes_.back() = static_cast<std::uint8_t>(bytes_.back() | (1U << (bits_ % 8)));
        }
        ++bits_;
    }
}

void N2kFields::reserved(int width) {
    raw(~std::uint64_t{0}, width);
}

void N2kFields::number(std::optional<double> value, double resolution, int width) {
    assert(width >= 8 && width <= 64);
    const std::uint64_t all_ones =
        width == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << static_cast<unsigned>(width)) - 1U;
    if (!value || !std::isfinite(*value)) {
        raw(all_ones, width);
        return;
    }
    const std::uint64_t highest = all_ones - 3U;
    const double scaled = *value / resolution;
    std::uint64_t v = 0;
    if (scaled >= static_cast<double>(highest)) {
        v = highest;
    } else if (scaled > 0.0) {
        v = static_cast<std::uint64_t>(std::llround(scaled));
    }
    raw(v, width);
}

void N2kFields::signed_number(std::optional<double> value, double resolution, int width) {
    assert(width >= 8 && width <= 64);
    const auto largest = static_cast<std::int64_t>(
        (std::uint64_t{1} << static_cast<unsigned>(width - 1)) - 1U);  // 0x7FFF for 16 bits
    if (!value || !std::isfinite(*value)) {
        raw(static_cast<std::uint64_t>(largest), width);
        return;
    }
    const std::int64_t highest = largest - 3;
    const std::int64_t lowest = -largest;  // the most negative value is not a number here
    const double scaled = *value / resolution;
    std::int64_t v = 0;
    if (scaled >= static_cast<double>(highest)) {
        v = highest;
    } else if (scaled <= static_cast<double>(lowest)) {
        v = lowest;
    } else {
        v = std::llround(scaled);
    }
    raw(static_cast<std::uint64_t>(v), width);  // two's complement: the low bits as they are
}

void N2kFields::text(std::string_view s, int bytes) {
    for (int i = 0; i < bytes; ++i) {
        const auto at = static_cast<std::size_t>(i);
        char c = at < s.size() ? s[at] : '@';
        if (c >= 'a' && c <= 'z') c = static_cast<char>(c - ('a' - 'A'));
        raw(static_cast<unsigned char>(c), 8);
    }
}

std::vector<std::uint8_t> N2kFields::bytes() const {
    assert(bits_ % 8 == 0);
    return bytes_;
}

// PGN 127250 Vessel Heading, 8 bytes: SID 0/8, Heading 8/16 (0.0001 rad), Deviation 24/16
// signed, Variation 40/16 signed, Reference 56/2 (DIRECTION_REFERENCE), Reserved 58/6. A gyro
// gives true heading: no deviation or variation (not available), reference True.
std::vector<std::uint8_t> encode_vessel_heading(std::uint8_t sid, double heading_deg) {
    N2kFields f;
    f.raw(sid, 8);
    f.number(bearing_rad(heading_deg), angle_resolution_rad, 16);
    f.signed_number(std::nullopt, angle_resolution_rad, 16);
    f.signed_number(std::nullopt, angle_resolution_rad, 16);
    f.raw(direction_true, 2);
    f.reserved(6);
    return finish(f, 8);
}

// PGN 127251 Rate of Turn, 8 bytes: SID 0/8, Rate 8/32 signed (3.125e-08 rad/s), Reserved
// 40/24.
std::vector<std::uint8_t> encode_rate_of_turn(std::uint8_t sid, double rate_deg_min) {
    N2kFields f;
    f.raw(sid, 8);
    f.signed_number(rad_s_of(rate_deg_min), 3.125e-08, 32);
    f.reserved(24);
    return finish(f, 8);
}

// PGN 128259 Speed, 8 bytes: SID 0/8, Speed Water Referenced 8/16 (0.01 m/s), Speed Ground
// Referenced 24/16, Speed Water Referenced Type 40/8 (WATER_REFERENCE), Speed Direction 48/4,
// Reserved 52/12. A Doppler log, as the NMEA 0183 path's VD talker: the speed through water;
// speed over ground comes from the GNSS (129026), so that field and the direction are not
// available.
std::vector<std::uint8_t> encode_speed(std::uint8_t sid, double stw_kn) {
    N2kFields f;
    f.raw(sid, 8);
    f.number(mps_of(stw_kn), speed_resolution_mps, 16);
    f.number(std::nullopt, speed_resolution_mps, 16);
    f.raw(water_reference_doppler, 8);
    f.raw(0xF, 4);  // not available
    f.reserved(12);
    return finish(f, 8);
}

// PGN 129025 Position, Rapid Update, 8 bytes: Latitude 0/32, Longitude 32/32, signed (1e-07°).
std::vector<std::uint8_t> encode_position_rapid(double lat_deg, double lon_deg) {
    N2kFields f;
    f.signed_number(lat_deg, 1e-07, 32);
    f.signed_number(lon_deg, 1e-07, 32);
    return finish(f, 8);
}

// PGN 129026 COG & SOG, Rapid Update, 8 bytes: SID 0/8, COG Reference 8/2
// (DIRECTION_REFERENCE), Reserved 10/6, COG 16/16 (0.0001 rad), SOG 32/16 (0.01 m/s), Reserved
// 48/16.
std::vector<std::uint8_t> encode_cog_sog_rapid(std::uint8_t sid, double cog_deg, double sog_kn) {
    N2kFields f;
    f.raw(sid, 8);
    f.raw(direction_true, 2);
    f.reserved(6);
    f.number(bearing_rad(cog_deg), angle_resolution_rad, 16);
    f.number(mps_of(sog_kn), speed_resolution_mps, 16);
    f.reserved(16);
    return finish(f, 8);
}

// PGN 129029 GNSS Position Data: SID 0/8, Date 8/16 (days since 1970-01-01), Time 24/32
// (0.0001 s since midnight), Latitude 56/64 and Longitude 120/64 signed (1e-16°), Altitude
// 184/64 signed (1e-06 m), GNSS type 248/4 (GNS), Method 252/4 (GNS_METHOD), Integrity 256/2
// (GNS_INTEGRITY), Reserved 258/6, Number of SVs 264/8, HDOP 272/16 and PDOP 288/16 signed
// (0.01), Geoidal Separation 304/32 signed (0.01 m), Reference Stations 336/8, then that many
// sets of station type, id and age. None here: 43 bytes. The same fix as the NMEA 0183 GGA:
// GPS, quality 1, no PDOP and no geoidal separation (GGA leaves it empty).
std::vector<std::uint8_t> encode_gnss_position(std::uint8_t sid, const OwnShipFix& fix) {
    constexpr std::int64_t ticks_per_day = 86400LL * 10000LL;
    // Whole 0.0001 s ticks first, so a time that rounds up to midnight is the next day's 0.
    const std::int64_t ticks = std::llround(fix.unix_time_s * 1e4);
    N2kFields f;
    f.raw(sid, 8);
    f.raw(static_cast<std::uint64_t>(ticks / ticks_per_day), 16);
    f.raw(static_cast<std::uint64_t>(ticks % ticks_per_day), 32);
    f.signed_number(fix.lat_deg, 1e-16, 64);
    f.signed_number(fix.lon_deg, 1e-16, 64);
    f.signed_number(fix.altitude_m, 1e-06, 64);
    f.raw(gns_gps, 4);
    f.raw(gns_method_gnss_fix, 4);
    f.raw(gns_integrity_none, 2);
    f.reserved(6);
    f.raw(static_cast<std::uint64_t>(std::clamp(fix.satellites, 0, 252)), 8);
    f.signed_number(fix.hdop, 0.01, 16);
    f.signed_number(std::nullopt, 0.01, 16);
    f.signed_number(std::nullopt, 0.01, 32);
    f.raw(0, 8);
    return finish(f, 43);
}

// PGN 129038 AIS Class A Position Report, 28 bytes: the header and position fields (above),
// Rate of Turn 184/16 signed (3.125e-05 rad/s), Nav Status 200/4 (NAV_STATUS), Special
// Maneuver Indicator 204/2, Reserved 206/2, Spare 208/3, Reserved 211/5, Sequence ID 216/8.
// The rate is the vessel's own, not message 1's 4.733·√ law: this PGN carries rad/s.
std::vector<std::uint8_t> encode_ais_class_a_position(const ais::AisPosition& p, int transceiver,
                                                      std::uint8_t sid) {
    N2kFields f;
    ais_header(f, 1, p.mmsi);
    ais_position_fields(f, p, 0, transceiver);  // SOTDMA state 0, as ais_writer's message 1
    f.signed_number(rad_s_of(p.rate_deg_min), 3.125e-05, 16);
    f.raw(static_cast<std::uint64_t>(std::clamp(p.nav_status, 0, 15)), 4);
    f.raw(special_maneuver_na, 2);
    f.reserved(2);
    f.spare(3);
    f.reserved(5);
    f.raw(sid, 8);
    return finish(f, 28);
}

// PGN 129039 AIS Class B Position Report, 27 bytes: the header and position fields, Regional
// Application 184/8 and Regional Application B 192/2 (spare), Unit type 194/1 (AIS_TYPE),
// Integrated Display 195/1, DSC 196/1, Band 197/1, Can handle Msg 22 198/1, AIS mode 199/1,
// AIS communication state 200/1, Reserved 201/7, Sequence ID 208/8. The flags are
// ais_writer's message 18's: a CS unit, no display, no DSC, whole band, message 22,
// autonomous, ITDMA.
std::vector<std::uint8_t> encode_ais_class_b_position(const ais::AisPosition& p, int transceiver,
                                                      std::uint8_t sid) {
    N2kFields f;
    ais_header(f, 18, p.mmsi);
    ais_position_fields(f, p, cs_communication_state, transceiver);
    f.spare(8);
    f.spare(2);
    f.raw(1, 1);  // CS
    f.raw(0, 1);
    f.raw(0, 1);
    f.raw(1, 1);  // entire marine band
    f.raw(1, 1);  // can handle message 22
    f.raw(0, 1);  // autonomous
    f.raw(1, 1);  // ITDMA
    f.reserved(7);
    f.raw(sid, 8);
    return finish(f, 27);
}

// PGN 129794 AIS Class A Static and Voyage Related Data, 76 bytes: the header, IMO number
// 40/32, Callsign 72/56, Name 128/160, Type of ship 288/8 (SHIP_TYPE), Length 296/16, Beam
// 312/16, Position reference from Starboard 328/16, from Bow 344/16 (0.1 m), ETA Date 360/16,
// ETA Time 376/32, Draft 408/16 (0.01 m), Destination 424/160, AIS version indicator 584/2,
// GNSS type 586/4 (POSITION_FIX_DEVICE), DTE 590/1 (AVAILABLE), Reserved 591/1, AIS
// Transceiver information 592/5, Reserved 597/3, Sequence ID 600/8. As ais_writer's message
// 5: no IMO number, ETA, draught or destination (not available).
std::vector<std::uint8_t> encode_ais_class_a_static(const ais::AisStatic& s, int transceiver,
                                                    std::uint8_t sid) {
    N2kFields f;
    ais_header(f, 5, s.mmsi);
    f.number(std::nullopt, 1, 32);
    f.text(s.callsign, 7);
    f.text(s.name, 20);
    f.raw(ship_type_field(s.ship_type), 8);
    ais_dimension_fields(f, s);
    f.number(std::nullopt, 1, 16);
    f.number(std::nullopt, 1e-4, 32);
    f.number(std::nullopt, 0.01, 16);
    f.text("", 20);
    f.raw(ais_version_m1371_5, 2);
    f.raw(position_fix_device_gps, 4);
    f.raw(ais_available, 1);
    f.reserved(1);
    ais_static_tail(f, transceiver, sid);
    return finish(f, 76);
}

// PGN 129809 AIS Class B static data (msg 24 Part A), 27 bytes: the header, Name 40/160, AIS
// Transceiver information 200/5, Reserved 205/3, Sequence ID 208/8.
std::vector<std::uint8_t> encode_ais_class_b_static_a(const ais::AisStatic& s, int transceiver,
                                                      std::uint8_t sid) {
    N2kFields f;
    ais_header(f, 24, s.mmsi);
    f.text(s.name, 20);
    ais_static_tail(f, transceiver, sid);
    return finish(f, 27);
}

// PGN 129810 AIS Class B static data (msg 24 Part B), 35 bytes: the header, Type of ship 40/8,
// Vendor ID 48/56, Callsign 104/56, Length 160/16, Beam 176/16, Position reference from
// Starboard 192/16, from Bow 208/16, Mothership User ID 224/32, Reserved 256/2, Spare 258/2,
// GNSS type 260/4, AIS Transceiver information 264/5, Reserved 269/3, Sequence ID 272/8. No
// mothership: the vessel is no auxiliary craft.
std::vector<std::uint8_t> encode_ais_class_b_static_b(const ais::AisStatic& s, int transceiver,
                                                      std::uint8_t sid) {
    N2kFields f;
    ais_header(f, 24, s.mmsi);
    f.raw(ship_type_field(s.ship_type), 8);
    f.text(vendor_id, 7);
    f.text(s.callsign, 7);
    ais_dimension_fields(f, s);
    f.number(std::nullopt, 1, 32);
    f.reserved(2);
    f.spare(2);
    f.raw(position_fix_device_gps, 4);
    ais_static_tail(f, transceiver, sid);
    return finish(f, 35);
}

std::vector<CanFrame> fast_packet_frames(std::uint32_t id29, std::span<const std::uint8_t> payload,
                                         std::uint8_t sequence) {
    assert(payload.size() <= max_fast_packet_bytes);
    assert(sequence < 8);
    std::vector<CanFrame> frames;
    std::size_t at = 0;
    for (std::uint8_t index = 0; index == 0 || at < payload.size(); ++index) {
        CanFrame frame;
        frame.id = id29;
        frame.extended = true;
        frame.length = 8;
        std::fill_n(frame.data.begin(), 8, std::uint8_t{0xFF});
        frame.data[0] = static_cast<std::uint8_t>(sequence << 5 | index);
        std::size_t slot = 1;
        if (index == 0) frame.data[slot++] = static_cast<std::uint8_t>(payload.size());
        for (; slot < 8 && at < payload.size(); ++slot) frame.data[slot] = payload[at++];
        frames.push_back(frame);
    }
    return frames;
}

void N2kWriter::append(std::uint32_t pgn, std::uint8_t source,
                       std::span<const std::uint8_t> payload, std::vector<CanFrame>& out) {
    CanId id;
    id.priority = n2k_default_priority(pgn);
    id.pgn = pgn;
    id.source = source;
    id.destination = 255;
    const std::uint32_t id29 = make_can_id(id);
    if (!is_fast_packet(pgn)) {
        assert(payload.size() <= 8);
        CanFrame frame;
        frame.id = id29;
        frame.extended = true;
        frame.length = static_cast<std::uint8_t>(payload.size());
        std::copy(payload.begin(), payload.end(), frame.data.begin());
        out.push_back(frame);
        return;
    }
    const std::uint32_t key = static_cast<std::uint32_t>(source) << 24 | pgn;
    auto it = std::find_if(sequences_.begin(), sequences_.end(),
                           [&](const auto& entry) { return entry.first == key; });
    if (it == sequences_.end()) it = sequences_.insert(sequences_.end(), {key, 0});
    for (const CanFrame& frame : fast_packet_frames(id29, payload, it->second)) {
        out.push_back(frame);
    }
    it->second = static_cast<std::uint8_t>((it->second + 1) % 8);
}

void N2kWriter::own_ship(const OwnShipFix& fix, std::vector<CanFrame>& out) {
    const std::uint8_t from = addresses_.own_ship;
    append(pgn_vessel_heading, from, encode_vessel_heading(sid_, fix.heading_deg), out);
    append(pgn_rate_of_turn, from, encode_rate_of_turn(sid_, fix.rate_deg_min), out);
    append(pgn_speed, from, encode_speed(sid_, fix.stw_kn), out);
    append(pgn_position_rapid, from, encode_position_rapid(fix.lat_deg, fix.lon_deg), out);
    append(pgn_cog_sog_rapid, from, encode_cog_sog_rapid(sid_, fix.cog_deg, fix.sog_kn), out);
    append(pgn_gnss_position, from, encode_gnss_position(sid_, fix), out);
}

void N2kWriter::ais_position(const ais::AisPosition& p, bool class_a, std::vector<CanFrame>& out) {
    if (class_a) {
        append(pgn_ais_class_a_position, addresses_.ais,
               encode_ais_class_a_position(p, transceiver(), sid_), out);
    } else {
        append(pgn_ais_class_b_position, addresses_.ais,
               encode_ais_class_b_position(p, transceiver(), sid_), out);
    }
}

void N2kWriter::ais_static(const ais::AisStatic& s, bool class_a, std::vector<CanFrame>& out) {
    if (class_a) {
        append(pgn_ais_class_a_static, addresses_.ais,
               encode_ais_class_a_static(s, transceiver(), sid_), out);
    } else {
        append(pgn_ais_class_b_static_a, addresses_.ais,
               encode_ais_class_b_static_a(s, transceiver(), sid_), out);
        append(pgn_ais_class_b_static_b, addresses_.ais,
               encode_ais_class_b_static_b(s, transceiver(), sid_), out);
    }
}

void N2kWriter::next_cycle() noexcept {
    sid_ = static_cast<std::uint8_t>((sid_ + 1) % 253);  // canboat SID: 0..252
    ++cycle_;
}

}  // namespace wake::codec::n2k
