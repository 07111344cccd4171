// URIs as the configuration and the tools write them, split once for every scheme: feeds
// (`udp://HOST:PORT`, `can://IFNAME`, `candump:PATH?speed=max&loop=2`, `file:PATH`), the stream
// (`tcp://HOST:PORT`) and the metrics (`http://HOST:PORT`).
//
// The grammar is RFC 3986's, kept to what those need: `SCHEME:` then either `//AUTHORITY` (a
// host, an IPv6 literal in brackets per §3.2.2, or an interface name, then an optional
// `:PORT`) and nothing after it, or a PATH (a file, as written: relative or absolute); then
// an optional `?QUERY` of `key=value` pairs joined by `&`. No percent-decoding, no user info,
// no fragment: these name local things, and a `%` or `#` in one is taken as written. What a
// scheme makes of its parts (which ports, which keys) is its own business: parse() only splits.
// Pure: no sockets, resolver or files.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/setup_error.hpp"

namespace wake::uri {

struct Uri {
    std::string scheme;                 ///< lower case as written: "udp"
    bool has_authority = false;         ///< `scheme://…`
    std::string host;                   ///< the authority's host, without brackets
    bool bracketed = false;             ///< the host was written `[…]`
    std::string port_text;              ///< after the host's `:`, as written (empty: none given)
    bool has_port = false;              ///< a `:` followed the host
    std::optional<std::uint16_t> port;  ///< port_text, if a number 0..65535
    std::string path;                   ///< `scheme:PATH` (empty with an authority)
    std::vector<std::pair<std::string, std::string>> query;

    /// The value of query key `key`, if given (the last one if given twice).
    [[nodiscard]] std::optional<std::string_view> param(std::string_view key) const;
};

/// A URI or why `text` is not one (the message quotes what it could not read).
[[nodiscard]] common::SetupResult<Uri> parse(std::string_view text);

/// Success if `u` has a port number in lowest..65535, else the problem ("missing :PORT after
/// the host", "port 'x' is not a number 1..65535", "port '0' out of 1..65535").
[[nodiscard]] common::SetupResult<> check_port(const Uri& u, unsigned lowest);

/// `s` in single quotes, as the messages here quote what they could not read.
[[nodiscard]] std::string quoted(std::string_view s);

/// The scheme of `text` ("udp" of "udp://…", "candump" of "candump:x.log"), or empty if it has
/// none.
[[nodiscard]] std::string_view scheme_of(std::string_view text) noexcept;

}  // namespace wake::uri
