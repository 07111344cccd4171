// IEC 61162-450 datagram header and NMEA 0183 v4.10 tag blocks: see iec61162_450.hpp.
#include "codec/iec61162_450.hpp"

#include <charconv>
#include <system_error>

#include "codec/framing.hpp"

namespace wake::codec::iec450 {

namespace {

Result<std::int64_t> integer(std::string_view s) noexcept {
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc{} || end != s.data() + s.size()) return Error::bad_tag_block;
    return v;
}

}  // namespace

Result<Tagged> split_tag_block(std::string_view line) noexcept {
    Tagged t;
    if (line.empty() || line[0] != '\\') {
        t.sentence = line;
        return t;
    }
    // A tag block is bounded like a sentence (real senders' are a few dozen characters), so
    // a line is never scanned without end looking for its closing backslash.
    const std::size_t close = line.substr(0, nmea::max_sentence_length + 1).find('\\', 1);
    if (close == std::string_view::npos) {
        return line.size() > nmea::max_sentence_length ? Error::string_too_long
                                                       : Error::bad_tag_block;
    }
    const std::string_view block = line.substr(1, close - 1);
    const std::size_t star = block.rfind('*');
    if (star == std::string_view::npos || block.size() - star != 3) return Error::bad_tag_block;
    const int hi = nmea::hex_value(block[star + 1]);
    const int lo = nmea::hex_value(block[star + 2]);
    if (hi < 0 || lo < 0) return Error::bad_tag_block;
    std::string_view params = block.substr(0, star);
    if (nmea::checksum(params) != hi * 16 + lo) return Error::bad_tag_block_checksum;

    t.has_tag_block = true;
    t.sentence = line.substr(close + 1);
    while (!params.empty()) {
        const std::size_t comma = params.find(',');
        const std::string_view param = params.substr(0, comma);
        params = comma == std::string_view::npos ? std::string_view{} : params.substr(comma + 1);
        // Each parameter is a one-letter code, ':', and a value.
        if (param.size() < 2 || param[1] != ':') return Error::bad_tag_block;
        const std::string_view value = param.substr(2);
        switch (param[0]) {
            case 's':
                if (value.size() > max_name_bytes) return Error::string_too_long;
                t.tags.source = value;
                break;
            case 'd':
                t.tags.destination = value;
                break;
            case 'g':
                t.tags.group = value;
                break;
            case 't':
                t.tags.text = value;
                break;
            case 'c':
            case 'r':
            case 'n': {
                const Result<std::int64_t> v = integer(value);
                if (!v) return v.error();
                (param[0] == 'c'   ? t.tags.unix_time
                 : param[0] == 'r' ? t.tags.relative_time
                                   : t.tags.line_count) = *v;
                break;
            }
            default:
                break;
        }
    }
    return t;
}

}  // namespace wake::codec::iec450
