// HTTP request head parsing; see http_request.hpp.
#include "daemon/http_request.hpp"

namespace wake::daemon {

namespace {

// RFC 9110 §5.6.2: token characters (methods and header field names).
bool is_tchar(char c) noexcept {
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
    switch (c) {
        case '!':
        case '#':
        case '$':
        case '%':
        case '&':
        case '\'':
        case '*':
        case '+':
        case '-':
        case '.':
        case '^':
        case '_':
        case '`':
        case '|':
        case '~':
            return true;
        default:
            return false;
    }
}

bool is_token(std::string_view s) noexcept {
    if (s.empty()) return false;
    for (const char c : s) {
        if (!is_tchar(c)) return false;
    }
    return true;
}

// Visible ASCII (RFC 9112 §3.2: a request-target has no whitespace or controls).
bool is_target(std::string_view s) noexcept {
    if (s.empty() || s.front() != '/') return false;  // origin-form only: a scrape is local
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (u <= 0x20 || u >= 0x7F) return false;
    }
    return true;
}

// A field value may hold visible characters, obs-text (0x80-0xFF), spaces and tabs; other
// controls (NUL, a bare CR) are how header smuggling starts (RFC 9110 §5.5).
bool is_field_value(std::string_view s) noexcept {
    for (const char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if ((u < 0x20 && c != '\t') || u == 0x7F) return false;
    }
    return true;
}

HttpHeadStatus check_request_line(std::string_view line, HttpRequestHead& out) noexcept {
    const std::size_t sp1 = line.find(' ');
    if (sp1 == std::string_view::npos) return HttpHeadStatus::bad_request_line;
    const std::size_t sp2 = line.find(' ', sp1 + 1);
    if (sp2 == std::string_view::npos) return HttpHeadStatus::bad_request_line;
    const std::string_view method = line.substr(0, sp1);
    const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
    const std::string_view version = line.substr(sp2 + 1);
    if (!is_token(method) || !is_target(target)) return HttpHeadStatus::bad_request_line;
    if (version != "HTTP/1.0" && version != "HTTP/1.1") return HttpHeadStatus::bad_version;
    out.method = method;
    out.target = target;
    out.path = target.substr(0, target.find('?'));
    return HttpHeadStatus::complete;
}

HttpHeadStatus check_header_line(std::string_view line) noexcept {
    const std::size_t colon = line.find(':');
    // No whitespace between the field name and the colon (RFC 9112 §5.1).
    if (colon == std::string_view::npos || !is_token(line.substr(0, colon))) {
        return HttpHeadStatus::bad_header;
    }
    return is_field_value(line.substr(colon + 1)) ? HttpHeadStatus::complete
                                                  : HttpHeadStatus::bad_header;
}

}  // namespace

const char* http_head_status_name(HttpHeadStatus s) noexcept {
    switch (s) {
        case HttpHeadStatus::complete:
            return "complete";
        case HttpHeadStatus::incomplete:
            return "incomplete";
        case HttpHeadStatus::too_long:
            return "too_long";
        case HttpHeadStatus::bad_request_line:
            return "bad_request_line";
        case HttpHeadStatus::bad_version:
            return "bad_version";
        case HttpHeadStatus::bad_header:
            return "bad_header";
    }
    return "?";
}

HttpRequestHead parse_http_request_head(std::string_view bytes,
                                        std::size_t max_head_bytes) noexcept {
    HttpRequestHead out;
    const std::string_view window = bytes.substr(0, max_head_bytes);
    std::size_t at = 0;
    bool first = true;
    for (;;) {
        const std::size_t lf = window.find('\n', at);
        if (lf == std::string_view::npos) {
            out = HttpRequestHead{};  // the fields are only set for a complete head
            out.status = bytes.size() >= max_head_bytes ? HttpHeadStatus::too_long
                                                        : HttpHeadStatus::incomplete;
            return out;
        }
        // Lines end in CRLF; a bare LF is accepted as RFC 9112 §2.2 allows recipients to.
        std::string_view line = window.substr(at, lf - at);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        at = lf + 1;
        if (first) {
            const HttpHeadStatus s = check_request_line(line, out);
            if (s != HttpHeadStatus::complete) {
                out = HttpRequestHead{};
                out.status = s;
                return out;
            }
            first = false;
            continue;
        }
        if (line.empty()) {
            out.status = HttpHeadStatus::complete;
            out.head_bytes = at;
            return out;
        }
        if (const HttpHeadStatus s = check_header_line(line); s != HttpHeadStatus::complete) {
            out = HttpRequestHead{};
            out.status = s;
            return out;
        }
    }
}

}  // namespace wake::daemon
