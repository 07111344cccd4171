// NMEA 0183 sentence framing shared by the sensor sentences (`$`) and the AIS encapsulation
// sentences (`!`): the length limit, the character set, the checksum, the address field and the
// comma-separated fields, checked in that order before anything is interpreted.
//
// Everything here works on string_views into the caller's buffer and allocates nothing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "codec/result.hpp"

namespace wake::codec::nmea {

using codec::Error;

/// NMEA 0183 v4.10 §5.3 allows at most 82 characters from the `$` or `!` to the CRLF
/// inclusive, but real receivers send more: Trimble RTK receivers write 90-character GGAs
/// (../shared/corpora/gpsd-daemon/nmea-rtk.log), consumer receivers 81-character ones, AIS
/// receivers 84- to 88-character first fragments (gpsd's sample.aivdm). gpsd accepts up to
/// NMEA_MAX characters (102 in 3.22, 130 in its current include/gpsd.h, which lists receivers
/// that emit 91- to 119-character sentences); so do we by default, tag blocks apart. The limit
/// still bounds what is scanned per line.
inline constexpr std::size_t standard_sentence_length = 82;
inline constexpr std::size_t max_sentence_length = 130;

/// More fields than any sentence decoded here can hold (GGA has 14); bounds the field table.
inline constexpr std::size_t max_fields = 32;

struct ParseOptions {
    /// Reject sentences without `*hh`. NMEA 0183 makes the checksum optional for some
    /// sentences and many simulators omit it, so it is accepted by default.
    bool require_checksum = false;
    /// Counted with the start character and the CRLF, whether or not the line has one.
    std::size_t max_sentence_length = nmea::max_sentence_length;
};

/// A framed sentence: views into the line it was made from.
class Frame {
public:
    char start = '$';            ///< `$` (parametric) or `!` (encapsulation)
    std::string_view talker;     ///< "GP", "AI"
    std::string_view formatter;  ///< "RMC", "VDM"
    bool had_checksum = false;

    /// The data fields after the address, without the checksum.
    [[nodiscard]] std::span<const std::string_view> fields() const noexcept {
        return {fields_.data(), count_};
    }
    [[nodiscard]] std::size_t field_count() const noexcept { return count_; }
    [[nodiscard]] std::string_view field(std::size_t i) const noexcept { return fields_[i]; }

private:
    friend Result<Frame> frame(std::string_view line, const ParseOptions& options) noexcept;
    std::array<std::string_view, max_fields> fields_{};
    std::size_t count_ = 0;
};

/// XOR of every character of `body` (the characters between `$`/`!` and `*`).
[[nodiscard]] constexpr std::uint8_t checksum(std::string_view body) noexcept {
    std::uint8_t sum = 0;
    for (const char c : body) sum = static_cast<std::uint8_t>(sum ^ static_cast<std::uint8_t>(c));
    return sum;
}

/// The line without trailing CR and LF characters.
[[nodiscard]] constexpr std::string_view strip_line_end(std::string_view line) noexcept {
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.remove_suffix(1);
    return line;
}

/// Pops the next non-empty line of a datagram or buffer: lines end at CR, LF or both (NMEA 0183
/// says CRLF; feeds send LF alone, and some nothing after the last sentence). Returns an empty
/// view when `rest` holds no more lines.
[[nodiscard]] constexpr std::string_view next_line(std::string_view& rest) noexcept {
    std::size_t begin = 0;
    while (begin < rest.size() && (rest[begin] == '\r' || rest[begin] == '\n')) ++begin;
    std::size_t end = begin;
    while (end < rest.size() && rest[end] != '\r' && rest[end] != '\n') ++end;
    const std::string_view line = rest.substr(begin, end - begin);
    rest.remove_prefix(end);
    return line;
}

/// Checks length, characters, checksum and address of one sentence and splits its fields.
/// A trailing CR/LF is allowed; nothing else may follow the checksum.
[[nodiscard]] Result<Frame> frame(std::string_view line, const ParseOptions& options = {}) noexcept;

/// Value of one hex digit, or -1.
[[nodiscard]] constexpr int hex_value(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

/// A logged line without what the log added after the sentence's `*hh`: trailing blanks and
/// line ends, and whatever follows the checksum, such as the receiving station's metadata of
/// USCG NAIS logs (`…,0*5D,s28089,d-103,T39.44,…`), which gpsd ignores too. What the sender
/// sent is left for frame() to judge. (The last `*` of the line is the sentence's: NMEA 0183
/// reserves it, and a tag block's comes before.)
[[nodiscard]] constexpr std::string_view without_log_suffix(std::string_view line) noexcept {
    while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ' ||
                             line.back() == '\t')) {
        line.remove_suffix(1);
    }
    const std::size_t star = line.rfind('*');
    if (star != std::string_view::npos && star + 3 < line.size() &&
        hex_value(line[star + 1]) >= 0 && hex_value(line[star + 2]) >= 0) {
        line = line.substr(0, star + 3);
    }
    return line;
}

}  // namespace wake::codec::nmea
