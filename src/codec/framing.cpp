// NMEA 0183 sentence framing: see framing.hpp.
#include "codec/framing.hpp"

#include <algorithm>

namespace wake::codec::nmea {

namespace {

constexpr bool is_address_char(char c) noexcept {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

}  // namespace

Result<Frame> frame(std::string_view line, const ParseOptions& options) noexcept {
    line = strip_line_end(line);
    if (line.empty()) return Error::empty;
    if (line[0] != '$' && line[0] != '!') return Error::no_start;
    // Length first, so nothing longer than the limit is ever scanned further.
    if (line.size() + 2 > options.max_sentence_length) return Error::too_long;
    // NMEA 0183: printable ASCII only; this also keeps stray CRs inside a line out. The least
    // and greatest byte, in a loop without an exit, which the compiler vectorises.
    unsigned char least = 0xFF;
    unsigned char greatest = 0;
    for (const char c : line) {
        const auto u = static_cast<unsigned char>(c);
        least = std::min(least, u);
        greatest = std::max(greatest, u);
    }
    if (least < 0x20 || greatest > 0x7E) return Error::bad_character;

    Frame f;
    f.start = line[0];
    std::string_view body = line.substr(1);
    // `*` is a reserved character: the first one starts the checksum field.
    const std::size_t star = body.find('*');
    if (star == std::string_view::npos) {
        if (options.require_checksum) return Error::no_checksum;
    } else {
        const std::string_view sum = body.substr(star + 1);
        if (sum.size() != 2) return Error::bad_checksum_syntax;
        const int hi = hex_value(sum[0]);
        const int lo = hex_value(sum[1]);
        if (hi < 0 || lo < 0) return Error::bad_checksum_syntax;
        body = body.substr(0, star);
        if (checksum(body) != hi * 16 + lo) return Error::bad_checksum;
        f.had_checksum = true;
    }

    const std::size_t comma = body.find(',');
    const std::string_view address = body.substr(0, comma);
    // Proprietary sentences are `P` + a three-letter manufacturer code + anything; they
    // are well-formed but never ours.
    if (!address.empty() && address[0] == 'P') return Error::unknown_sentence;
    if (address.size() != 5) return Error::bad_address;
    for (const char c : address) {
        if (!is_address_char(c)) return Error::bad_address;
    }
    f.talker = address.substr(0, 2);
    f.formatter = address.substr(2);

    if (comma == std::string_view::npos) return f;  // no fields at all
    std::string_view rest = body.substr(comma + 1);
    for (;;) {
        if (f.count_ == max_fields) return Error::too_many_fields;
        const std::size_t next = rest.find(',');
        f.fields_[f.count_++] = rest.substr(0, next);
        if (next == std::string_view::npos) break;
        rest.remove_prefix(next + 1);
    }
    return f;
}

}  // namespace wake::codec::nmea
