// A string as a JSON string literal (RFC 8259 §7): quotes, backslashes and control characters
// escaped, everything else (UTF-8 included) as it is. For the few JSON lines written outside
// wake-decode's writer (the daemon's log-clock reports). Header-only, pure.
#pragma once

#include <string>
#include <string_view>

namespace wake::common {

inline void append_json_string(std::string& out, std::string_view s) {
    static constexpr char hex[] = "0123456789abcdef";
    out.push_back('"');
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (ch == '"' || ch == '\\') {
            out.push_back('\\');
            out.push_back(ch);
        } else if (c < 0x20) {
            out += "\\u00";
            out.push_back(hex[c >> 4]);
            out.push_back(hex[c & 0xF]);
        } else {
            out.push_back(ch);
        }
    }
    out.push_back('"');
}

}  // namespace wake::common
