// Splitting URIs; see uri.hpp.
#include "uri/uri.hpp"

#include <charconv>

namespace wake::uri {

namespace {

common::SetupError fail(std::string message) {
    return common::SetupError{std::move(message)};
}

// RFC 3986 §3.1: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ).
bool valid_scheme(std::string_view s) noexcept {
    if (s.empty()) return false;
    const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
    if (!alpha(s.front())) return false;
    for (const char c : s) {
        if (!alpha(c) && !(c >= '0' && c <= '9') && c != '+' && c != '-' && c != '.') {
            return false;
        }
    }
    return true;
}

}  // namespace

// Built by append: GCC 12 at -O3 warns falsely (-Wrestrict, its bug 105329) on the
// temporaries of "'" + s + "'".
std::string quoted(std::string_view s) {
    std::string out;
    out.reserve(s.size() + 2);
    out.append(1, '\'').append(s).append(1, '\'');
    return out;
}

std::optional<std::string_view> Uri::param(std::string_view key) const {
    std::optional<std::string_view> out;
    for (const auto& [k, v] : query) {
        if (k == key) out = v;
    }
    return out;
}

common::SetupResult<> check_port(const Uri& u, unsigned lowest) {
    const std::string range = std::to_string(lowest) + "..65535";
    if (!u.has_port) return fail("missing :PORT after the host");
    if (u.port_text.empty()) return fail("missing port");
    if (!u.port) {
        // A number too large for a port is out of range; anything else is not a number.
        const bool digits = u.port_text.find_first_not_of("0123456789") == std::string::npos;
        return fail("port " + quoted(u.port_text) + (digits ? " out of " : " is not a number ") +
                    range);
    }
    if (*u.port < lowest) return fail("port " + quoted(u.port_text) + " out of " + range);
    return {};
}

std::string_view scheme_of(std::string_view text) noexcept {
    const std::size_t colon = text.find(':');
    if (colon == std::string_view::npos || !valid_scheme(text.substr(0, colon))) return {};
    return text.substr(0, colon);
}

common::SetupResult<Uri> parse(std::string_view text) {
    const std::size_t colon = text.find(':');
    if (colon == std::string_view::npos || colon == 0) {
        return fail("expected SCHEME:…, got " + quoted(text));
    }
    const std::string_view scheme = text.substr(0, colon);
    if (!valid_scheme(scheme)) return fail("scheme " + quoted(scheme) + " is not a URI scheme");
    Uri u;
    u.scheme.reserve(scheme.size());
    for (const char c : scheme) {
        u.scheme.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
    }
    std::string_view rest = text.substr(colon + 1);
    std::string_view query;
    if (const std::size_t q = rest.find('?'); q != std::string_view::npos) {
        query = rest.substr(q + 1);
        rest = rest.substr(0, q);
    }
    if (rest.substr(0, 2) == "//") {
        u.has_authority = true;
        rest = rest.substr(2);
        std::string_view after;  // a path, which none of these schemes has
        if (const std::size_t slash = rest.find('/'); slash != std::string_view::npos) {
            after = rest.substr(slash);
            rest = rest.substr(0, slash);
        }
        if (!rest.empty() && rest.front() == '[') {
            const std::size_t close = rest.find(']');
            if (close == std::string_view::npos) return fail("missing ']' after IPv6 host");
            u.host = std::string{rest.substr(1, close - 1)};
            u.bracketed = true;
            rest = rest.substr(close + 1);
            if (!rest.empty()) {
                if (rest.front() != ':') {
                    return fail("unexpected " + quoted(rest) + " after the host");
                }
                u.has_port = true;
                u.port_text = std::string{rest.substr(1)};
            }
        } else {
            const std::size_t c = rest.rfind(':');
            if (c != std::string_view::npos) {
                u.has_port = true;
                u.port_text = std::string{rest.substr(c + 1)};
                rest = rest.substr(0, c);
                if (rest.find(':') != std::string_view::npos) {
                    return fail("IPv6 host " + quoted(rest) + " must be in brackets: " + u.scheme +
                                "://[" + std::string{rest} + "]:PORT");
                }
            }
            u.host = std::string{rest};
        }
        if (!after.empty()) {
            return fail("unexpected path " + quoted(after) +
                        (u.has_port ? " after the port" : " after the host"));
        }
        if (u.host.empty()) return fail("missing host");
        unsigned port = 0;
        const std::string_view pt = u.port_text;
        const auto [end, ec] = std::from_chars(pt.data(), pt.data() + pt.size(), port);
        if (!pt.empty() && ec == std::errc{} && end == pt.data() + pt.size() && port <= 65535) {
            u.port = static_cast<std::uint16_t>(port);
        }
    } else {
        if (rest.empty()) return fail("missing path after " + quoted(text.substr(0, colon + 1)));
        u.path = std::string{rest};
    }
    if (!query.empty()) {
        std::size_t at = 0;
        while (at <= query.size()) {
            const std::size_t amp = std::min(query.find('&', at), query.size());
            const std::string_view pair = query.substr(at, amp - at);
            const std::size_t eq = pair.find('=');
            const std::string_view key = pair.substr(0, eq);
            if (key.empty()) return fail("empty key in query " + quoted(query));
            u.query.emplace_back(std::string{key}, eq == std::string_view::npos
                                                       ? std::string{}
                                                       : std::string{pair.substr(eq + 1)});
            at = amp + 1;
        }
    }
    return u;
}

}  // namespace wake::uri
