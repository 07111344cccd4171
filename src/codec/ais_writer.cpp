// AIS encoders; see ais_writer.hpp. Bit offsets in the comments are from the start of the
// message, as ITU-R M.1371-5 numbers them.
#include "codec/ais_writer.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "codec/nmea0183_writer.hpp"

namespace wake::codec::ais {
namespace {

/// IEC 61162-1 `!AIVDM,n,k,s,c,` is 14 characters with an empty sequence id, 15 with one; with
/// `,f*hh` and CR LF that leaves 61 and 60 payload characters under the 82-character limit.
constexpr std::size_t single_payload_chars = 61;
constexpr std::size_t fragment_payload_chars = 60;

/// Positions in 1/10 000 minute (ITU-R M.1371-5 message 1 longitude and latitude).
std::int64_t ten_thousandth_minutes(double deg) noexcept {
    return std::llround(deg * 600000.0);
}

std::uint64_t clamp_field(long long value, long long lo, long long hi) noexcept {
    return static_cast<std::uint64_t>(std::clamp(value, lo, hi));
}

/// SOG in 0.1 kn; 1022 means "102.2 kn or more", 1023 "not available".
std::uint64_t sog_field(double sog_kn) noexcept {
    return clamp_field(std::llround(sog_kn * 10.0), 0, 1022);
}

/// COG in 0.1°, 0-3599 (3600 is "not available", so 359.96° wraps to 0).
std::uint64_t cog_field(double cog_deg) noexcept {
    long long tenths = std::llround(cog_deg * 10.0) % 3600;
    if (tenths < 0) tenths += 3600;
    return static_cast<std::uint64_t>(tenths);
}

/// True heading in whole degrees, 0-359 (511 is "not available").
std::uint64_t heading_field(double heading_deg) noexcept {
    long long deg = std::llround(heading_deg) % 360;
    if (deg < 0) deg += 360;
    return static_cast<std::uint64_t>(deg);
}

/// The four dimension fields shared by messages 5, 19 and 24B: 9, 9, 6 and 6 bits, where 511 and
/// 63 mean "that many metres or more".
void push_dimensions(AisBits& bits, const AisStatic& s) {
    bits.push(clamp_field(s.to_bow_m, 0, 511), 9);
    bits.push(clamp_field(s.to_stern_m, 0, 511), 9);
    bits.push(clamp_field(s.to_port_m, 0, 63), 6);
    bits.push(clamp_field(s.to_starboard_m, 0, 63), 6);
}

/// Bits 38-138 of messages 18 and 19, the same in both: spare 8, SOG, accuracy, longitude,
/// latitude, COG, true heading and time stamp.
void push_class_b_position(AisBits& bits, const AisPosition& p) {
    bits.push(0, 8);
    bits.push(sog_field(p.sog_kn), 10);
    bits.push(p.high_accuracy ? 1U : 0U, 1);
    bits.push_signed(ten_thousandth_minutes(p.lon_deg), 28);
    bits.push_signed(ten_thousandth_minutes(p.lat_deg), 27);
    bits.push(cog_field(p.cog_deg), 12);
    bits.push(heading_field(p.heading_deg), 9);
    bits.push(clamp_field(p.utc_second, 0, 59), 6);
}

/// Type of electronic position fixing device: 1 GPS.
constexpr std::uint64_t epfd_gps = 1;

}  // namespace

void AisBits::push(std::uint64_t value, int width) {
    assert(width > 0 && width <= 64);
    for (int i = width - 1; i >= 0; --i) {
        bits_.push_back(static_cast<std::uint8_t>((value >> static_cast<unsigned>(i)) & 1U));
    }
}

void AisBits::push_signed(std::int64_t value, int width) {
    push(static_cast<std::uint64_t>(value), width);  // two's complement: the low bits as they are
}

void AisBits::push_text(std::string_view text, int chars) {
    for (int i = 0; i < chars; ++i) {
        const auto at = static_cast<std::size_t>(i);
        int c = at < text.size() ? static_cast<unsigned char>(text[at]) : '@';
        if (c >= 'a' && c <= 'z') c -= 'a' - 'A';
        if (c < 32 || c > 95) c = '?';
        // ITU-R M.1371-5 6-bit ASCII: '@'..'_' are 0-31, ' '..'?' keep their codes 32-63.
        push(static_cast<std::uint64_t>(c >= 64 ? c - 64 : c), 6);
    }
}

ArmoredPayload armor(const AisBits& bits) {
    ArmoredPayload out;
    const std::size_t chars = (bits.size() + 5) / 6;
    out.fill_bits = static_cast<int>(chars * 6 - bits.size());
    out.chars.reserve(chars);
    for (std::size_t c = 0; c < chars; ++c) {
        unsigned v = 0;
        for (std::size_t b = 0; b < 6; ++b) {
            const std::size_t i = c * 6 + b;
            v = (v << 1U) | (i < bits.size() && bits.bit(i) ? 1U : 0U);
        }
        // IEC 61162-1 armoring: 0-39 map to '0'..'W', 40-63 to '`'..'w' (skipping X-_).
        out.chars.push_back(static_cast<char>(v < 40 ? v + 48 : v + 56));
    }
    return out;
}

std::vector<std::string> write_aivdm(const AisBits& bits, int sequence_id, char channel) {
    const ArmoredPayload payload = armor(bits);
    const std::size_t n_chars = payload.chars.size();
    std::vector<std::string> sentences;
    if (n_chars <= single_payload_chars) {
        std::string body = "AIVDM,1,1,,";
        body.push_back(channel);
        body.push_back(',');
        body.append(payload.chars).push_back(',');
        body.append(std::to_string(payload.fill_bits));
        sentences.push_back(nmea::finish_sentence('!', body));
        return sentences;
    }
    const std::size_t count = (n_chars + fragment_payload_chars - 1) / fragment_payload_chars;
    assert(count <= 9);  // IEC 61162-1: a sentence count is one digit
    for (std::size_t k = 0; k < count; ++k) {
        const bool last = k + 1 == count;
        std::string body = "AIVDM,";
        body.append(std::to_string(count)).push_back(',');
        body.append(std::to_string(k + 1)).push_back(',');
        body.append(std::to_string(sequence_id % 10)).push_back(',');
        body.push_back(channel);
        body.push_back(',');
        body.append(payload.chars.substr(k * fragment_payload_chars, fragment_payload_chars));
        body.push_back(',');
        // Only the last fragment can end inside a character.
        body.append(std::to_string(last ? payload.fill_bits : 0));
        sentences.push_back(nmea::finish_sentence('!', body));
    }
    return sentences;
}

int ais_rot(double rate_deg_min) noexcept {
    if (!std::isfinite(rate_deg_min)) return 0;
    const long long magnitude =
        std::min(std::llround(4.733 * std::sqrt(std::abs(rate_deg_min))), 126LL);
    return static_cast<int>(rate_deg_min < 0.0 ? -magnitude : magnitude);
}

// ITU-R M.1371-5 message 1, 168 bits: id 6, repeat 2, MMSI 30 (8), navigational status 4 (38),
// ROT 8 (42), SOG 10 (50), position accuracy 1 (60), longitude 28 (61), latitude 27 (89),
// COG 12 (116), true heading 9 (128), time stamp 6 (137), special manoeuvre 2 (143), spare 3
// (146), RAIM 1 (148), communication state 19 (149).
AisBits encode_type1(const AisPosition& p) {
    AisBits bits;
    bits.push(1, 6);
    bits.push(0, 2);
    bits.push(p.mmsi, 30);
    bits.push(clamp_field(p.nav_status, 0, 15), 4);
    bits.push_signed(ais_rot(p.rate_deg_min), 8);
    bits.push(sog_field(p.sog_kn), 10);
    bits.push(p.high_accuracy ? 1U : 0U, 1);
    bits.push_signed(ten_thousandth_minutes(p.lon_deg), 28);
    bits.push_signed(ten_thousandth_minutes(p.lat_deg), 27);
    bits.push(cog_field(p.cog_deg), 12);
    bits.push(heading_field(p.heading_deg), 9);
    bits.push(clamp_field(p.utc_second, 0, 59), 6);
    bits.push(0, 2);  // no special manoeuvre information
    bits.push(0, 3);
    bits.push(0, 1);   // RAIM not in use
    bits.push(0, 19);  // SOTDMA state: UTC direct, no slot data a listener could use
    assert(bits.size() == 168);
    return bits;
}

// ITU-R M.1371-5 message 5, 424 bits: id 6, repeat 2, MMSI 30, AIS version 2 (38), IMO number
// 30 (40), call sign 42 (70), name 120 (112), type of ship 8 (232), dimensions 30 (240), EPFD
// type 4 (270), ETA month 4, day 5, hour 5, minute 6 (274), draught 8 (294), destination 120
// (302), DTE 1 (422), spare 1 (423).
AisBits encode_type5(const AisStatic& s) {
    AisBits bits;
    bits.push(5, 6);
    bits.push(0, 2);
    bits.push(s.mmsi, 30);
    bits.push(2, 2);   // station compliant with ITU-R M.1371-5
    bits.push(0, 30);  // IMO number not available
    bits.push_text(s.callsign, 7);
    bits.push_text(s.name, 20);
    bits.push(clamp_field(s.ship_type, 0, 255), 8);
    push_dimensions(bits, s);
    bits.push(epfd_gps, 4);
    // ETA not available: month 0, day 0, hour 24, minute 60.
    bits.push(0, 4);
    bits.push(0, 5);
    bits.push(24, 5);
    bits.push(60, 6);
    bits.push(0, 8);  // draught not available
    bits.push_text("", 20);
    bits.push(0, 1);  // DTE available
    bits.push(0, 1);
    assert(bits.size() == 424);
    return bits;
}

// ITU-R M.1371-5 message 18, 168 bits: id 6, repeat 2, MMSI 30, spare 8 (38), SOG 10 (46),
// position accuracy 1 (56), longitude 28 (57), latitude 27 (85), COG 12 (112), true heading 9
// (124), time stamp 6 (133), spare 2 (139), class B unit, display, DSC, band, message 22 and
// mode flags 1 each (141-146), RAIM 1 (147), communication state selector 1 (148),
// communication state 19 (149).
AisBits encode_type18(const AisPosition& p) {
    AisBits bits;
    bits.push(18, 6);
    bits.push(0, 2);
    bits.push(p.mmsi, 30);
    push_class_b_position(bits, p);
    bits.push(0, 2);
    bits.push(1, 1);  // class B "CS" (carrier-sense) unit, the common leisure-craft kind
    bits.push(0, 1);  // no display
    bits.push(0, 1);  // no DSC
    bits.push(1, 1);  // whole marine band
    bits.push(1, 1);  // frequency management by message 22
    bits.push(0, 1);  // autonomous mode
    bits.push(0, 1);  // RAIM not in use
    bits.push(1, 1);  // ITDMA state follows
    // A CS unit has no slot state to report; M.1371-5 fixes its state to 1100000000000000110.
    bits.push(0b1100000000000000110U, 19);
    assert(bits.size() == 168);
    return bits;
}

// ITU-R M.1371-5 message 19, 312 bits: id 6, repeat 2, MMSI 30, spare 8 (38), SOG 10 (46),
// position accuracy 1 (56), longitude 28 (57), latitude 27 (85), COG 12 (112), true heading 9
// (124), time stamp 6 (133), spare 4 (139), name 120 (143), type of ship 8 (263), dimensions 30
// (271), EPFD type 4 (301), RAIM 1 (305), DTE 1 (306), assigned mode 1 (307), spare 4 (308).
AisBits encode_type19(const AisPosition& p, const AisStatic& s) {
    AisBits bits;
    bits.push(19, 6);
    bits.push(0, 2);
    bits.push(p.mmsi, 30);
    push_class_b_position(bits, p);
    bits.push(0, 4);
    bits.push_text(s.name, 20);
    bits.push(clamp_field(s.ship_type, 0, 255), 8);
    push_dimensions(bits, s);
    bits.push(epfd_gps, 4);
    bits.push(0, 1);  // RAIM not in use
    bits.push(0, 1);  // DTE available
    bits.push(0, 1);  // autonomous mode
    bits.push(0, 4);
    assert(bits.size() == 312);
    return bits;
}

// ITU-R M.1371-5 message 24 part A, 160 bits: id 6, repeat 2, MMSI 30, part number 2 (38) = 0,
// name 120 (40).
AisBits encode_type24a(const AisStatic& s) {
    AisBits bits;
    bits.push(24, 6);
    bits.push(0, 2);
    bits.push(s.mmsi, 30);
    bits.push(0, 2);
    bits.push_text(s.name, 20);
    assert(bits.size() == 160);
    return bits;
}

// ITU-R M.1371-5 message 24 part B, 168 bits: id 6, repeat 2, MMSI 30, part number 2 (38) = 1,
// type of ship 8 (40), vendor ID 42 (48: manufacturer 3 characters, unit model 4 bits, serial
// number 20 bits), call sign 42 (90), dimensions 30 (132), EPFD type 4 (162), spare 2 (166).
AisBits encode_type24b(const AisStatic& s) {
    AisBits bits;
    bits.push(24, 6);
    bits.push(0, 2);
    bits.push(s.mmsi, 30);
    bits.push(1, 2);
    bits.push(clamp_field(s.ship_type, 0, 255), 8);
    bits.push_text("WKS", 3);
    bits.push(1, 4);
    bits.push(s.mmsi & 0xFFFFFU, 20);
    bits.push_text(s.callsign, 7);
    push_dimensions(bits, s);
    bits.push(epfd_gps, 4);
    bits.push(0, 2);
    assert(bits.size() == 168);
    return bits;
}

std::string write_ais_type1(const AisPosition& p, char channel) {
    return write_aivdm(encode_type1(p), 0, channel).front();
}

std::vector<std::string> write_ais_type5(const AisStatic& s, int sequence_id, char channel) {
    return write_aivdm(encode_type5(s), sequence_id, channel);
}

std::string write_ais_type18(const AisPosition& p, char channel) {
    return write_aivdm(encode_type18(p), 0, channel).front();
}

std::vector<std::string> write_ais_type19(const AisPosition& p, const AisStatic& s, int sequence_id,
                                          char channel) {
    return write_aivdm(encode_type19(p, s), sequence_id, channel);
}

std::string write_ais_type24a(const AisStatic& s, char channel) {
    return write_aivdm(encode_type24a(s), 0, channel).front();
}

std::string write_ais_type24b(const AisStatic& s, char channel) {
    return write_aivdm(encode_type24b(s), 0, channel).front();
}

}  // namespace wake::codec::ais
