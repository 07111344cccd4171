// Test input builders: NMEA 0183 sentences with their checksum computed (so a case reads as its
// fields, not as a hex digit to trust; nmea::checksum, held to published sentences in
// nmea0183_test), and AIS payloads packed field by field and armoured,
// so every field of every message type can be set to the value a case needs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/framing.hpp"

namespace wake::codec::testing {

inline std::string hex2(unsigned v) {
    static constexpr char digits[] = "0123456789ABCDEF";
    return {digits[(v >> 4) & 0xF], digits[v & 0xF]};
}

/// `$` + body + `*hh` + CRLF.
inline std::string sentence(std::string_view body, char start = '$',
                            std::string_view end = "\r\n") {
    return std::string(1, start) + std::string(body) + "*" + hex2(nmea::checksum(body)) +
           std::string(end);
}

/// A sentence whose checksum is off by one.
inline std::string with_bad_checksum(std::string_view body, char start = '$') {
    return std::string(1, start) + std::string(body) + "*" +
           hex2(static_cast<unsigned>(nmea::checksum(body) ^ 1U)) + "\r\n";
}

/// `\` + params + `*hh\` + sentence.
inline std::string tag_block(std::string_view params) {
    return "\\" + std::string(params) + "*" + hex2(nmea::checksum(params)) + "\\";
}

/// An AIS payload built field by field, most significant bit first (ITU-R M.1371 order).
class Payload {
public:
    Payload& u(std::uint64_t value, int width) {
        for (int i = width - 1; i >= 0; --i) bits_.push_back(((value >> i) & 1U) != 0);
        return *this;
    }
    Payload& s(std::int64_t value, int width) {
        return u(static_cast<std::uint64_t>(value), width);
    }
    /// Six-bit ASCII, padded with `@` to `chars`.
    Payload& text(std::string_view t, int chars) {
        for (int i = 0; i < chars; ++i) {
            const char c = i < static_cast<int>(t.size()) ? t[static_cast<std::size_t>(i)] : '@';
            u(static_cast<unsigned char>(c) >= 64 ? static_cast<unsigned char>(c) - 64U
                                                  : static_cast<unsigned char>(c),
              6);
        }
        return *this;
    }
    /// Cuts or zero-pads to `bits`.
    Payload& resize(std::size_t bits) {
        bits_.resize(bits, false);
        return *this;
    }
    [[nodiscard]] std::size_t size() const { return bits_.size(); }

    /// The 6-bit armoured characters and the fill bits that pad the last one.
    [[nodiscard]] std::pair<std::string, int> armour() const {
        std::string out;
        const std::size_t fill = (6 - bits_.size() % 6) % 6;
        for (std::size_t i = 0; i < bits_.size() + fill; i += 6) {
            unsigned v = 0;
            for (std::size_t k = 0; k < 6; ++k) {
                v = (v << 1) | ((i + k < bits_.size() && bits_[i + k]) ? 1U : 0U);
            }
            out.push_back(static_cast<char>(v < 40 ? v + 48 : v + 56));
        }
        return {out, static_cast<int>(fill)};
    }

private:
    std::vector<bool> bits_;
};

/// One `!AIVDM,1,1,,A,...` sentence for the whole payload.
inline std::string vdm(const Payload& p, char channel = 'A', std::string_view address = "AIVDM") {
    const auto [chars, fill] = p.armour();
    return sentence(std::string(address) + ",1,1,," + std::string(1, channel) + "," + chars + "," +
                        std::to_string(fill),
                    '!');
}

/// The payload split into fragments of at most `chars_per_fragment` characters.
inline std::vector<std::string> vdm_fragments(const Payload& p, std::size_t chars_per_fragment,
                                              int sequence_id, char channel = 'A') {
    const auto [chars, fill] = p.armour();
    const std::size_t count = (chars.size() + chars_per_fragment - 1) / chars_per_fragment;
    std::vector<std::string> out;
    for (std::size_t i = 0; i < count; ++i) {
        const bool last = i + 1 == count;
        out.push_back(sentence("AIVDM," + std::to_string(count) + "," + std::to_string(i + 1) +
                                   "," + std::to_string(sequence_id) + "," +
                                   std::string(1, channel) + "," +
                                   chars.substr(i * chars_per_fragment, chars_per_fragment) + "," +
                                   std::to_string(last ? fill : 0),
                               '!'));
    }
    return out;
}

// Message builders: every field with a default a case can override.

struct ClassA {  // types 1, 2, 3
    int type = 1;
    std::uint32_t mmsi = 211000001;
    int status = 0;
    int rot = 0;
    int sog = 123;  // 0.1 kn
    int accuracy = 1;
    std::int64_t lon = -74037230;  // 1/10000 minute: -123.395383°
    std::int64_t lat = 29028980;   // 48.381633°
    int cog = 2240;                // 0.1°
    int heading = 215;
    int second = 33;
    int maneuver = 0;
    int raim = 0;
    int radio = 34017;
};
inline Payload build(const ClassA& m) {
    Payload p;
    p.u(static_cast<unsigned>(m.type), 6)
        .u(0, 2)
        .u(m.mmsi, 30)
        .u(static_cast<unsigned>(m.status), 4);
    p.s(m.rot, 8).u(static_cast<unsigned>(m.sog), 10).u(static_cast<unsigned>(m.accuracy), 1);
    p.s(m.lon, 28).s(m.lat, 27).u(static_cast<unsigned>(m.cog), 12);
    p.u(static_cast<unsigned>(m.heading), 9).u(static_cast<unsigned>(m.second), 6);
    p.u(static_cast<unsigned>(m.maneuver), 2).u(0, 3).u(static_cast<unsigned>(m.raim), 1);
    p.u(static_cast<unsigned>(m.radio), 19);
    return p;
}

struct StaticVoyage {  // type 5
    std::uint32_t mmsi = 351759000;
    std::uint32_t imo = 9134270;
    std::string callsign = "3FOF8";
    std::string name = "EVER DIADEM";
    int ship_type = 70;
    int to_bow = 225, to_stern = 70, to_port = 1, to_starboard = 31;
    int epfd = 1;
    int month = 5, day = 15, hour = 14, minute = 0;
    int draught = 122;  // 0.1 m
    std::string destination = "NEW YORK";
};
inline Payload build(const StaticVoyage& m) {
    Payload p;
    p.u(5, 6).u(0, 2).u(m.mmsi, 30).u(0, 2).u(m.imo, 30).text(m.callsign, 7).text(m.name, 20);
    p.u(static_cast<unsigned>(m.ship_type), 8).u(static_cast<unsigned>(m.to_bow), 9);
    p.u(static_cast<unsigned>(m.to_stern), 9).u(static_cast<unsigned>(m.to_port), 6);
    p.u(static_cast<unsigned>(m.to_starboard), 6).u(static_cast<unsigned>(m.epfd), 4);
    p.u(static_cast<unsigned>(m.month), 4).u(static_cast<unsigned>(m.day), 5);
    p.u(static_cast<unsigned>(m.hour), 5).u(static_cast<unsigned>(m.minute), 6);
    p.u(static_cast<unsigned>(m.draught), 8).text(m.destination, 20).u(0, 1).u(0, 1);
    return p;
}

struct ClassB {  // type 18
    std::uint32_t mmsi = 338087471;
    int sog = 1;
    std::int64_t lon = -44443279;  // -74.072132°
    std::int64_t lat = 24410724;   // 40.684540°
    int cog = 796;
    int heading = 511;
    int second = 49;
};
inline Payload build(const ClassB& m) {
    Payload p;
    p.u(18, 6).u(0, 2).u(m.mmsi, 30).u(0, 8).u(static_cast<unsigned>(m.sog), 10).u(0, 1);
    p.s(m.lon, 28).s(m.lat, 27).u(static_cast<unsigned>(m.cog), 12);
    p.u(static_cast<unsigned>(m.heading), 9).u(static_cast<unsigned>(m.second), 6);
    p.u(0, 2).u(1, 1).u(0, 1).u(1, 1).u(1, 1).u(1, 1).u(0, 1).u(1, 1).u(917510, 20);
    return p;
}

struct ClassBExtended {  // type 19
    std::uint32_t mmsi = 367059850;
    int sog = 87;
    std::int64_t lon = -53286235;  // -88.810392°
    std::int64_t lat = 17726217;   // 29.543695°
    int cog = 3359;
    int heading = 511;
    std::string name = "CAPT.J.RIMES";
    int ship_type = 70;
    int to_bow = 5, to_stern = 21, to_port = 4, to_starboard = 4;
};
inline Payload build(const ClassBExtended& m) {
    Payload p;
    p.u(19, 6).u(0, 2).u(m.mmsi, 30).u(248, 8).u(static_cast<unsigned>(m.sog), 10).u(0, 1);
    p.s(m.lon, 28).s(m.lat, 27).u(static_cast<unsigned>(m.cog), 12);
    p.u(static_cast<unsigned>(m.heading), 9).u(46, 6).u(4, 4).text(m.name, 20);
    p.u(static_cast<unsigned>(m.ship_type), 8).u(static_cast<unsigned>(m.to_bow), 9);
    p.u(static_cast<unsigned>(m.to_stern), 9).u(static_cast<unsigned>(m.to_port), 6);
    p.u(static_cast<unsigned>(m.to_starboard), 6).u(1, 4).u(0, 1).u(0, 1).u(0, 1).u(0, 4);
    return p;
}

inline Payload build_24a(std::uint32_t mmsi, std::string_view name) {
    Payload p;
    p.u(24, 6).u(0, 2).u(mmsi, 30).u(0, 2).text(name, 20);
    return p;
}

/// Type 24 part B; `mothership` replaces the dimensions (for auxiliary-craft MMSIs).
inline Payload build_24b(std::uint32_t mmsi, int ship_type, std::string_view callsign, int to_bow,
                         int to_stern, int to_port, int to_starboard,
                         std::uint32_t mothership = 0) {
    Payload p;
    p.u(24, 6).u(0, 2).u(mmsi, 30).u(1, 2).u(static_cast<unsigned>(ship_type), 8);
    p.text("1D0", 3).u(12, 4).u(199796, 20).text(callsign, 7);
    if (mothership != 0) {
        p.u(mothership, 30);
    } else {
        p.u(static_cast<unsigned>(to_bow), 9).u(static_cast<unsigned>(to_stern), 9);
        p.u(static_cast<unsigned>(to_port), 6).u(static_cast<unsigned>(to_starboard), 6);
    }
    p.u(0, 6);
    return p;
}

}  // namespace wake::codec::testing
