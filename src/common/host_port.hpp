// `host:port` as URIs and log lines write it, with an IPv6 address in brackets ("[::1]:10110",
// RFC 3986 §3.2.2): the sources' bound URIs, the stream server's peers, the daemon's ready line
// and the stream URIs all print endpoints this way, so it is written once.
//
// Header-only and pure (tests/unit/common/purity_test): ingest and stream both use it without
// a link dependency on each other or on Asio.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace wake::common {

/// `host:port`; a host holding a ':' (an IPv6 address, as asio::ip::address::to_string writes
/// one, scope included) in brackets.
[[nodiscard]] inline std::string host_port(std::string_view host, std::uint16_t port) {
    const bool v6 = host.find(':') != std::string_view::npos;
    const std::string port_text = std::to_string(port);
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on chained string +.
    std::string out;
    out.reserve(host.size() + port_text.size() + 3);
    if (v6) out.push_back('[');
    out.append(host);
    if (v6) out.push_back(']');
    out.push_back(':');
    out.append(port_text);
    return out;
}

}  // namespace wake::common
