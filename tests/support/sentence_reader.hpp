// A small reader of NMEA 0183 and AIS written for the tests alone, so that the codec's writers
// and the bridge simulator's output are checked against an independent reading of the
// standards rather than against themselves: checksums, fields, ddmm.mmmm positions and the 6-bit
// AIS payload.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace wake::testing::sentence {

/// `$…*hh\r\n` or `!…*hh\r\n` with hh the XOR of everything between the start and `*`.
inline bool checksum_ok(std::string_view line) {
    if (line.size() < 6 || (line[0] != '$' && line[0] != '!')) return false;
    if (line.substr(line.size() - 2) != "\r\n") return false;
    const std::size_t star = line.size() - 5;
    if (line[star] != '*') return false;
    unsigned sum = 0;
    for (std::size_t i = 1; i < star; ++i) sum ^= static_cast<unsigned char>(line[i]);
    const std::string hex{line.substr(star + 1, 2)};
    char* end = nullptr;
    const unsigned long given = std::strtoul(hex.c_str(), &end, 16);
    return end == hex.c_str() + 2 && given == sum;
}

/// The comma-separated fields between the start character and `*`; field 0 is the address
/// (`GPRMC`, `AIVDM`).
inline std::vector<std::string> fields_of(std::string_view line) {
    std::vector<std::string> out;
    const std::size_t star = line.rfind('*');
    std::string_view body = line.substr(1, star - 1);
    while (true) {
        const std::size_t comma = body.find(',');
        out.emplace_back(body.substr(0, comma));
        if (comma == std::string_view::npos) break;
        body.remove_prefix(comma + 1);
    }
    return out;
}

/// The lines of a datagram, each with its CR LF.
inline std::vector<std::string> lines_of(std::string_view datagram) {
    std::vector<std::string> out;
    while (!datagram.empty()) {
        const std::size_t end = datagram.find("\r\n");
        if (end == std::string_view::npos) {
            out.emplace_back(datagram);
            break;
        }
        out.emplace_back(datagram.substr(0, end + 2));
        datagram.remove_prefix(end + 2);
    }
    return out;
}

/// NMEA ddmm.mmmm / dddmm.mmmm with its hemisphere letter, to signed degrees.
inline double degrees_of(const std::string& value, const std::string& hemisphere) {
    const double raw = std::strtod(value.c_str(), nullptr);  // ddmm.mmmm as one number
    const double whole_degrees = static_cast<double>(static_cast<long long>(raw / 100.0));
    const double deg = whole_degrees + (raw - whole_degrees * 100.0) / 60.0;
    return hemisphere == "S" || hemisphere == "W" ? -deg : deg;
}

/// An armored AIS payload unpacked to bits, with field readers by offset and width.
class Payload {
public:
    Payload(std::string_view chars, int fill_bits) {
        for (const char c : chars) {
            int v = static_cast<unsigned char>(c) - 48;
            if (v > 40) v -= 8;
            for (int b = 5; b >= 0; --b) bits_.push_back((v >> b) & 1);
        }
        bits_.resize(bits_.size() - static_cast<std::size_t>(fill_bits));
    }

    [[nodiscard]] std::size_t size() const { return bits_.size(); }

    [[nodiscard]] std::uint64_t u(std::size_t start, std::size_t width) const {
        std::uint64_t v = 0;
        for (std::size_t i = start; i < start + width; ++i) {
            v = (v << 1U) | static_cast<std::uint64_t>(bits_.at(i));
        }
        return v;
    }
    [[nodiscard]] std::int64_t s(std::size_t start, std::size_t width) const {
        const std::uint64_t v = u(start, width);
        const std::uint64_t sign = std::uint64_t{1} << (width - 1);
        return (v & sign) != 0
                   ? static_cast<std::int64_t>(v) - static_cast<std::int64_t>(sign << 1U)
                   : static_cast<std::int64_t>(v);
    }
    /// 6-bit text with trailing `@` and spaces removed.
    [[nodiscard]] std::string text(std::size_t start, std::size_t chars) const {
        std::string out;
        for (std::size_t i = 0; i < chars; ++i) {
            const auto v = static_cast<int>(u(start + 6 * i, 6));
            out.push_back(static_cast<char>(v < 32 ? v + 64 : v));
        }
        while (!out.empty() && (out.back() == '@' || out.back() == ' ')) out.pop_back();
        return out;
    }

private:
    std::vector<int> bits_;
};

/// The payload of one or more `!AIVDM` fragments, joined in order.
inline Payload payload_of(const std::vector<std::string>& sentences) {
    std::string chars;
    int fill = 0;
    for (const std::string& s : sentences) {
        const std::vector<std::string> f = fields_of(s);
        chars += f.at(5);
        fill = std::atoi(f.at(6).c_str());
    }
    return Payload{chars, fill};
}

}  // namespace wake::testing::sentence
