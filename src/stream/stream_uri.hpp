// `tcp://HOST:PORT`, the one way the stream's tools and config name a server.
//
// HOST is an IPv4 literal, an IPv6 literal in brackets (RFC 3986 §3.2.2, so the colons of the
// address are not taken for the port's) or `localhost`. Other names are refused rather than
// resolved: a resolver call blocks, and a name resolving to several addresses makes "which
// server did it connect to" a question; an operator can write the address.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <asio/ip/address.hpp>

#include "common/setup_error.hpp"

namespace wake::stream {

struct StreamUri {
    std::string host;  ///< as written, without brackets
    std::uint16_t port = 0;
    /// What to connect to, in order: the literal, or 127.0.0.1 then ::1 for localhost.
    std::vector<asio::ip::address> addresses;

    /// The canonical text, brackets restored for IPv6.
    [[nodiscard]] std::string to_string() const;
};

/// What the URI is for: a server may listen on port 0 (the kernel picks one, as tests do); a
/// client cannot connect to it.
enum class UriRole : std::uint8_t { connect, listen };

/// A URI or the reason it is not one ("expected tcp://HOST:PORT, got 'x'").
[[nodiscard]] common::SetupResult<StreamUri> parse_stream_uri(std::string_view text,
                                                              UriRole role = UriRole::connect);

}  // namespace wake::stream
