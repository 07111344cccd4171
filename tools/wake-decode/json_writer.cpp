// JSON strings and doubles for wake-decode; see json_writer.hpp.
#include "json_writer.hpp"

// nlohmann's own double formatter, the one its dump() uses: wake-decode's doubles were always
// printed by it, and the goldens hold its digits (std::to_chars would print the shortest
// form, which differs for about one double in 500 of those wake-decode prints).
#include <nlohmann/detail/conversions/to_chars.hpp>

#include <array>
#include <cmath>

namespace wake::decode::json {

namespace {

/// Bytes that need more than a copy: control characters, `"`, `\`, and anything not ASCII.
constexpr auto special = [] {
    std::array<bool, 256> t{};
    for (std::size_t c = 0; c < t.size(); ++c)
        t[c] = c < 0x20 || c == '"' || c == '\\' || c >= 0x80;
    return t;
}();

bool continuation(unsigned char c) noexcept {
    return (c & 0xC0U) == 0x80U;
}

/// The length of the well-formed UTF-8 sequence at the start of `s` (Unicode 15, table 3-7:
/// no overlong forms, no surrogates, nothing above U+10FFFF), or 0 when there is none.
std::size_t utf8_length(std::string_view s) noexcept {
    const auto at = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
    const unsigned char c = at(0);
    std::size_t n = 0;
    unsigned char lo = 0x80;  // the range of the second byte
    unsigned char hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
        n = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        if (c == 0xE0) lo = 0xA0;
        if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        if (c == 0xF0) lo = 0x90;
        if (c == 0xF4) hi = 0x8F;
    } else {
        return 0;
    }
    if (s.size() < n || at(1) < lo || at(1) > hi) return 0;
    for (std::size_t i = 2; i < n; ++i) {
        if (!continuation(at(i))) return 0;
    }
    return n;
}

/// A control character, `"` or `\`: JSON's two-character escapes where it has one (RFC 8259
/// section 7), \u00xx (lower case, as nlohmann) for the other control characters.
void escape(Writer& w, unsigned char c) {
    static constexpr std::string_view escaped{"\"\\\b\t\n\f\r"};
    static constexpr std::string_view letters{"\"\\btnfr"};
    static constexpr char hex[] = "0123456789abcdef";
    if (const std::size_t k = escaped.find(static_cast<char>(c)); k != std::string_view::npos) {
        const char e[] = {'\\', letters[k]};
        w.put(std::string_view{e, sizeof e});
        return;
    }
    const char u[] = {'\\', 'u', '0', '0', hex[c >> 4], hex[c & 0xFU]};
    w.put(std::string_view{u, sizeof u});
}

}  // namespace

bool needs_escape(std::string_view text) noexcept {
    for (const char c : text) {
        if (special[static_cast<unsigned char>(c)]) return true;
    }
    return false;
}

void write(Writer& w, std::string_view text) {
    w.put('"');
    std::size_t i = 0;
    while (i < text.size()) {
        std::size_t run = i;
        while (run < text.size() && !special[static_cast<unsigned char>(text[run])]) ++run;
        w.put(text.substr(i, run - i));
        i = run;
        if (i == text.size()) break;
        const auto c = static_cast<unsigned char>(text[i]);
        if (c < 0x80) {
            escape(w, c);
            ++i;
        } else if (const std::size_t n = utf8_length(text.substr(i)); n > 0) {
            w.put(text.substr(i, n));
            i += n;
        } else {
            w.put("\xEF\xBF\xBD");  // U+FFFD REPLACEMENT CHARACTER
            ++i;
        }
    }
    w.put('"');
}

void write(Writer& w, double v) {
    if (!std::isfinite(v)) {
        w.put("null");
        return;
    }
    constexpr std::size_t room = 64;  // what nlohmann's serializer gives it
    char* p = w.room(room);
    const char* end = nlohmann::detail::to_chars(p, p + room, v);
    w.commit(static_cast<std::size_t>(end - p));
}

}  // namespace wake::decode::json
