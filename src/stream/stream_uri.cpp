// Parsing tcp://HOST:PORT; see stream_uri.hpp.
#include "stream/stream_uri.hpp"

#include "uri/uri.hpp"

#include "common/host_port.hpp"

namespace wake::stream {

namespace {

constexpr std::string_view scheme = "tcp://";

common::SetupError fail(std::string message) {
    return common::SetupError{std::move(message)};
}

using uri::quoted;

}  // namespace

std::string StreamUri::to_string() const {
    std::string out{scheme};
    return out.append(common::host_port(host, port));
}

common::SetupResult<StreamUri> parse_stream_uri(std::string_view text, UriRole role) {
    const std::string_view given = uri::scheme_of(text);
    if (given.empty() || text.substr(given.size(), 3) != "://") {
        return fail("expected tcp://HOST:PORT, got " + quoted(text));
    }
    if (given != "tcp") {
        return fail("unsupported scheme " + quoted(given) + " (only tcp://HOST:PORT)");
    }
    common::SetupResult<uri::Uri> parsed = uri::parse(text);
    if (!parsed) return std::move(parsed).error();
    const uri::Uri& u = *parsed;
    if (!u.query.empty()) return fail("unexpected query after the port");
    if (auto port = uri::check_port(u, role == UriRole::listen ? 0U : 1U); !port) {
        return std::move(port).error();
    }
    const std::string_view host = u.host;
    const bool bracketed = u.bracketed;
    const unsigned port = *u.port;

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
    return uri;
}

}  // namespace wake::stream
