// dds://DOMAIN URIs: which DDS domain, partition and network a participant joins, for the
// daemon's dds:// output and source and for the clients (wake-view, wake-tap).
//
//     dds://DOMAIN[?partition=NAME][&interface=ADDR][&peer=ADDR][&multicast=GROUP|off][&lease=S]
//
// DOMAIN is a DDS domain id, 0..232 (RTPS's port mapping ends there). Without `interface`, a
// participant speaks on the loopback interface alone and finds its peers by unicast to
// 127.0.0.1: nothing reaches it from another machine. `interface=ADDR` (IPv4, repeatable) opens
// those interfaces instead, with RTPS's multicast discovery; `peer=ADDR` (repeatable) adds a
// unicast discovery peer (a network without multicast). `multicast` is a reader's: the group
// births are sent to, one datagram for every reader of the group (default 239.255.0.1 where an
// interface is named, none on loopback); `off` asks for unicast. `lease` is a reader's too: how
// long a writer may stay silent before the reader takes it for dead (and an exclusive vessel
// passes to the next strongest writer); at least the writers' liveliness_lease_s, which a
// reader with a shorter one does not match (default 0.25 s, the writers' default).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/setup_error.hpp"

namespace wake::dds {

struct DdsUri {
    std::uint32_t domain = 0;
    std::string partition;                ///< empty: DDS's default partition
    std::vector<std::string> interfaces;  ///< empty: loopback alone
    std::vector<std::string> peers;
    std::string multicast;  ///< empty: none
    double lease_s = 0.25;  ///< readers' liveliness lease
    /// The URI as written.
    std::string text;

    [[nodiscard]] bool loopback_only() const noexcept { return interfaces.empty(); }
};

/// The highest domain id (RTPS 2.2 §9.6.1.1: port 7400 + 250 × domain must stay a port).
inline constexpr std::uint32_t max_domain = 232;
/// RTPS's default discovery multicast group, used for births where an interface is named.
inline constexpr std::string_view default_multicast_group = "239.255.0.1";

/// How the kinds of the output and source tables name their URIs in messages.
inline constexpr std::string_view dds_uri_form = "dds://DOMAIN[?partition=NAME]";

/// The URI or what is wrong with it ("dds://DOMAIN: domain 'x' is not a number 0..232").
[[nodiscard]] common::SetupResult<DdsUri> parse_dds_uri(std::string_view text);
/// Success if `text` parses, else parse_dds_uri's problem: the kinds' check_uri.
[[nodiscard]] common::SetupResult<> check_dds_uri(std::string_view text);

/// RTPS's discovery (SPDP) multicast port of `domain`: 7400 + 250 × domain + 0 (RTPS 2.2
/// §9.6.1.1, PB 7400, DG 250, d0 0).
[[nodiscard]] constexpr std::uint32_t discovery_multicast_port(std::uint32_t domain) noexcept {
    return 7400 + 250 * domain;
}

/// RTPS's user-traffic multicast port of `domain`: 7400 + 250 × domain + 1 (RTPS 2.2 §9.6.1.1,
/// PB 7400, DG 250, d2 1).
[[nodiscard]] constexpr std::uint32_t user_multicast_port(std::uint32_t domain) noexcept {
    return discovery_multicast_port(domain) + 1;
}

}  // namespace wake::dds
