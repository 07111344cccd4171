// The one socket the bridge simulator needs: an unconnected IPv4 UDP socket that sends each
// datagram to one endpoint, unicast, broadcast or multicast. Plain POSIX, so the tool builds
// wherever the model does; send failures are counted, never fatal (a listener that is not up yet is
// normal).
#pragma once

#include <netinet/in.h>

#include <cstdint>
#include <string_view>

#include "common/setup_error.hpp"

namespace wake::bridge_sim {

/// `HOST:PORT` with HOST an IPv4 literal or `localhost`, or why it is not one.
[[nodiscard]] common::SetupResult<sockaddr_in> parse_endpoint(std::string_view host_port);

class UdpSender {
public:
    /// Opens the socket. A multicast group (224.0.0.0/4) gets loopback on, so listeners on
    /// this host hear it, and TTL 1, so it stays on the local network as IEC 61162-450
    /// traffic is meant to. Refused: a bad endpoint, or a socket the kernel will not give
    /// (kind unreadable, with the OS's reason).
    [[nodiscard]] static common::SetupResult<UdpSender> open(std::string_view host_port);

    UdpSender(UdpSender&& other) noexcept;
    UdpSender& operator=(UdpSender&& other) noexcept;
    UdpSender(const UdpSender&) = delete;
    UdpSender& operator=(const UdpSender&) = delete;
    ~UdpSender();

    /// Sends one datagram; false (and one more error counted) when the kernel refused it.
    bool send(std::string_view datagram) noexcept;

    [[nodiscard]] std::uint64_t errors() const noexcept { return errors_; }
    [[nodiscard]] bool multicast() const noexcept { return multicast_; }

private:
    UdpSender(int fd, const sockaddr_in& to, bool multicast) noexcept
        : fd_(fd), to_(to), multicast_(multicast) {}

    int fd_ = -1;
    sockaddr_in to_{};
    bool multicast_ = false;
    std::uint64_t errors_ = 0;
};

}  // namespace wake::bridge_sim
