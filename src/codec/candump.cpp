// candump lines; see candump.hpp. The forms are can-utils' (lib.c: sprint_canframe and
// parse_canframe; candump.c for the screen form).
#include "codec/candump.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace wake::codec::candump {

namespace {

constexpr std::uint32_t err_flag = 0x20000000U;  // linux/can.h CAN_ERR_FLAG
constexpr std::uint32_t eff_mask = 0x1FFFFFFFU;  // linux/can.h CAN_EFF_MASK

bool space(char c) noexcept {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

std::string_view trim(std::string_view s) noexcept {
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    while (!s.empty() && space(s.back())) s.remove_suffix(1);
    return s;
}

/// The next whitespace-separated word of `s`, taken off it.
std::string_view word(std::string_view& s) noexcept {
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    std::size_t n = 0;
    while (n < s.size() && !space(s[n])) ++n;
    const std::string_view w = s.substr(0, n);
    s.remove_prefix(n);
    return w;
}

int hex(char c) noexcept {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

std::optional<std::uint32_t> hex_number(std::string_view s) noexcept {
    if (s.empty() || s.size() > 8) return std::nullopt;
    std::uint32_t v = 0;
    for (const char c : s) {
        const int h = hex(c);
        if (h < 0) return std::nullopt;
        v = v << 4 | static_cast<std::uint32_t>(h);
    }
    return v;
}

/// The identifier: 3 hex digits standard, 8 extended (bit 29: an error frame).
bool set_id(std::string_view text, n2k::CanFrame& f) noexcept {
    const auto id = hex_number(text);
    if (!id) return false;
    if (text.size() == 8) {
        f.extended = true;
        f.error = (*id & err_flag) != 0U;
        f.id = *id & eff_mask;
        return true;
    }
    if (text.size() == 3 && *id <= 0x7FFU) {
        f.id = *id;
        return true;
    }
    return false;
}

/// `(seconds.micros)`: digits, then a dot and digits, as candump prints a struct timeval
/// (`(%010lu.%06lu)`, lib.c) and canplayer reads it back (`(%llu.%llu)`); no sign, exponent,
/// `inf` or `nan`, which from_chars would take. Beyond max_stamp_s it is out_of_range.
Result<double> stamp(std::string_view w) noexcept {
    if (w.size() < 3 || w.front() != '(' || w.back() != ')') return Error::bad_frame;
    w = w.substr(1, w.size() - 2);
    const std::size_t dot = w.find('.');
    const std::string_view whole = w.substr(0, dot);
    const std::string_view fraction = dot == std::string_view::npos ? "0" : w.substr(dot + 1);
    const auto digits = [](std::string_view d) {
        return !d.empty() &&
               std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (!digits(whole) || !digits(fraction)) return Error::bad_frame;
    double t = 0.0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), t);
    if (ec == std::errc::result_out_of_range) return Error::out_of_range;
    if (ec != std::errc{} || end != w.data() + w.size()) return Error::bad_frame;
    if (t >= max_stamp_s) return Error::out_of_range;
    return t;
}

/// `ID#DATA`, `ID#R[len]`, `ID##F DATA` (CAN FD: a flags digit, then up to 64 bytes).
bool compact(std::string_view w, n2k::CanFrame& f) noexcept {
    const std::size_t hash = w.find('#');
    if (hash == std::string_view::npos || !set_id(w.substr(0, hash), f)) return false;
    std::string_view data = w.substr(hash + 1);
    std::size_t max = 8;
    if (!data.empty() && data.front() == '#') {  // CAN FD
        f.fd = true;
        max = 64;
        if (data.size() < 2 || hex(data[1]) < 0) return false;
        f.fd_flags = static_cast<std::uint8_t>(hex(data[1]));
        data.remove_prefix(2);
    } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
        f.rtr = true;
        data.remove_prefix(1);
        if (!data.empty()) {  // the requested length, one digit
            if (data.size() != 1 || hex(data[0]) < 0 || hex(data[0]) > 8) return false;
            f.length = static_cast<std::uint8_t>(hex(data[0]));
        }
        return true;
    }
    std::size_t n = 0;
    while (!data.empty()) {
        if (data.front() == '.') {  // canplayer allows a dot between bytes
            data.remove_prefix(1);
            continue;
        }
        if (data.size() < 2 || n == max) return false;
        const int hi = hex(data[0]);
        const int lo = hex(data[1]);
        if (hi < 0 || lo < 0) return false;
        f.data[n++] = static_cast<std::uint8_t>(hi << 4 | lo);
        data.remove_prefix(2);
    }
    f.length = static_cast<std::uint8_t>(n);
    return true;
}

/// `[len]` then that many two-digit bytes (the screen form and the old one); `remote request`
/// in place of the bytes for an RTR frame.
bool spaced(std::string_view rest, n2k::CanFrame& f) noexcept {
    const std::string_view len = word(rest);
    if (len.size() < 3 || len.front() != '[' || len.back() != ']') return false;
    unsigned n = 0;
    const std::string_view digits = len.substr(1, len.size() - 2);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec != std::errc{} || end != digits.data() + digits.size() || n > 64) return false;
    rest = trim(rest);
    if (rest.substr(0, 14) == "remote request") {
        f.rtr = true;
        f.length = static_cast<std::uint8_t>(std::min(n, 8U));
        return true;
    }
    if (n > 8) f.fd = true;
    for (unsigned i = 0; i < n; ++i) {
        const std::string_view b = word(rest);
        if (b.size() != 2 || hex(b[0]) < 0 || hex(b[1]) < 0) return false;
        f.data[i] = static_cast<std::uint8_t>(hex(b[0]) << 4 | hex(b[1]));
    }
    f.length = static_cast<std::uint8_t>(n);
    // What may follow the bytes: candump -a's ASCII column ('...'), or an error frame's text.
    rest = trim(rest);
    return rest.empty() || rest.front() == '\'' || f.error || rest.front() == 'E';
}

}  // namespace

Result<std::optional<Line>> parse_line(std::string_view text) {
    if (text.size() > max_line_bytes) return Error::too_long;
    text = trim(text);
    if (text.empty() || text.front() == '#' || text.substr(0, 11) == "interface =") {
        return std::optional<Line>{};
    }
    Line line;
    std::string_view rest = text;
    if (text.front() == '<') {  // the old form: <0x18eeff01> [8] 05 a0 ...
        const std::string_view id = word(rest);
        if (id.size() < 5 || id.substr(0, 3) != "<0x" || id.back() != '>') return Error::bad_frame;
        // Printed with 8 digits when extended, 3 when standard, as the log form.
        if (!set_id(id.substr(3, id.size() - 4), line.frame)) return Error::bad_frame;
        if (!spaced(rest, line.frame)) return Error::bad_frame;
        return std::optional<Line>{std::move(line)};
    }
    std::string_view w = word(rest);
    if (w.front() == '(') {
        const Result<double> t = stamp(w);
        if (!t) return t.error();
        line.time_s = *t;
        w = word(rest);
    }
    if (w.empty()) return Error::bad_frame;
    line.interface = std::string{w};
    if (line.interface.size() > 16) return Error::bad_frame;  // IFNAMSIZ
    const std::string_view frame = word(rest);
    if (frame.find('#') != std::string_view::npos) {
        if (!compact(frame, line.frame) || !trim(rest).empty()) return Error::bad_frame;
        return std::optional<Line>{std::move(line)};
    }
    if (!set_id(frame, line.frame) || !spaced(rest, line.frame)) return Error::bad_frame;
    return std::optional<Line>{std::move(line)};
}

std::string format_log_line(double time_s, std::string_view interface, const n2k::CanFrame& f) {
    return format_log_line_us(static_cast<std::uint64_t>(std::llround(std::max(time_s, 0.0) * 1e6)),
                              interface, f);
}

std::string format_log_line_us(std::uint64_t micros, std::string_view interface,
                               const n2k::CanFrame& f) {
    static constexpr char digits[] = "0123456789ABCDEF";
    const auto decimal = [](std::string& out, std::uint64_t v, int width) {
        char buf[24];
        int n = 0;
        do {
            buf[n++] = static_cast<char>('0' + v % 10);
            v /= 10;
        } while (v > 0);
        for (int i = n; i < width; ++i) out.push_back('0');
        while (n > 0) out.push_back(buf[--n]);
    };
    // `(%010lu.%06lu)`, as candump -l writes its stamps.
    std::string out = "(";
    decimal(out, micros / 1000000U, 10);
    out.push_back('.');
    decimal(out, micros % 1000000U, 6);
    out += ") ";
    out.append(interface).push_back(' ');
    const std::uint32_t shown = f.id | (f.error ? err_flag : 0U);
    const int id_digits = f.extended || f.error ? 8 : 3;
    for (int i = id_digits - 1; i >= 0; --i) out.push_back(digits[(shown >> (4 * i)) & 0xFU]);
    out.push_back('#');
    if (f.rtr) {  // with its requested length, if any, as candump writes it
        out.push_back('R');
        if (f.length > 0 && f.length <= 8) out.push_back(digits[f.length]);
        return out;
    }
    if (f.fd) {
        out.push_back('#');
        out.push_back(digits[f.fd_flags & 0xFU]);
    }
    for (std::size_t i = 0; i < f.length; ++i) {
        out.push_back(digits[f.data[i] >> 4]);
        out.push_back(digits[f.data[i] & 0xFU]);
    }
    return out;
}

bool looks_like_candump(std::string_view text) {
    while (!text.empty()) {
        const std::size_t nl = text.find('\n');
        const std::string_view line = text.substr(0, nl);
        const auto r = parse_line(line);
        if (!r) return false;
        if (*r) return true;
        if (nl == std::string_view::npos) break;
        text.remove_prefix(nl + 1);
    }
    return false;
}

}  // namespace wake::codec::candump
