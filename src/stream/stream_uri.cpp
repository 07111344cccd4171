// Parsing tcp://HOST:PORT; see stream_uri.hpp.
#include "stream/stream_uri.hpp"

#include <charconv>

#include "common/host_port.hpp"

namespace wake::stream {

namespace {

constexpr std::string_view scheme = "tcp://";

ParsedStreamUri fail(std::string message) {
    return {std::nullopt, std::move(message)};
}

// Built by append: GCC 12 at -O3 warns falsely (-Wrestrict, its bug 105329) on the
// temporaries of "'" + s + "'".
std::string quoted(std::string_view s) {
    std::string out;
    out.reserve(s.size() + 2);
    out.append(1, '\'').append(s).append(1, '\'');
    return out;
}

}  // namespace

std::string StreamUri::to_string() const {
    std::string out{scheme};
    return out.append(common::host_port(host, port));
}

ParsedStreamUri parse_stream_uri(std::string_view text, UriRole role) {
    const std::size_t sep = text.find("://");
    if (sep == std::string_view::npos) {
        return fail("expected tcp://HOST:PORT, got " + quoted(text));
    }
    if (text.substr(0, sep) != "tcp") {
        return fail("unsupported scheme " + quoted(text.substr(0, sep)) +
                    " (only tcp://HOST:PORT)");
    }
    std::string_view rest = text.substr(scheme.size());
    std::string_view host;
    std::string_view port_text;
    const bool bracketed = !rest.empty() && rest.front() == '[';
    if (bracketed) {
        const std::size_t close = rest.find(']');
        if (close == std::string_view::npos) return fail("missing ']' after IPv6 host");
        host = rest.substr(1, close - 1);
        rest = rest.substr(close + 1);
        if (rest.empty() || rest.front() != ':') return fail("missing :PORT after the host");
        port_text = rest.substr(1);
    } else {
        const std::size_t colon = rest.rfind(':');
        if (colon == std::string_view::npos) return fail("missing :PORT after the host");
        host = rest.substr(0, colon);
        port_text = rest.substr(colon + 1);
        if (host.find(':') != std::string_view::npos) {
            return fail("IPv6 host " + quoted(host) + " must be in brackets: tcp://[" +
                        std::string{host} + "]:PORT");
        }
    }
    if (host.empty()) return fail("missing host");
    if (port_text.empty()) return fail("missing port");
    const unsigned lowest = role == UriRole::listen ? 0U : 1U;
    const std::string range = role == UriRole::listen ? "0..65535" : "1..65535";
    unsigned port = 0;
    const auto [end, ec] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (ec != std::errc{} || end != port_text.data() + port_text.size()) {
        const std::size_t slash = port_text.find('/');
        if (slash != std::string_view::npos && slash > 0) {
            return fail("unexpected path " + quoted(port_text.substr(slash)) + " after the port");
        }
        return fail("port " + quoted(port_text) + " is not a number " + range);
    }
    if (port < lowest || port > 65535) {
        return fail("port " + quoted(port_text) + " out of " + range);
    }

    StreamUri uri;
    uri.host = std::string{host};
    uri.port = static_cast<std::uint16_t>(port);
    if (host == "localhost") {
        uri.addresses = {asio::ip::address_v4::loopback(), asio::ip::address_v6::loopback()};
    } else {
        std::error_code ec2;
        const asio::ip::address a = asio::ip::make_address(uri.host, ec2);
        if (ec2) {
            return fail("host " + quoted(host) +
                        " is not an IPv4 address, a bracketed IPv6 address or localhost");
        }
        if (bracketed && !a.is_v6()) {
            return fail("host " + quoted(host) + " in brackets is not an IPv6 address");
        }
        uri.addresses = {a};
    }
    return {std::move(uri), {}};
}

}  // namespace wake::stream
