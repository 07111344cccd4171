// UDP sending over POSIX sockets; see udp_sender.hpp.
#include "udp_sender.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <string>
#include <utility>

namespace wake::bridge_sim {

common::SetupResult<sockaddr_in> parse_endpoint(std::string_view host_port) {
    const std::size_t colon = host_port.rfind(':');
    if (colon == std::string_view::npos || colon == 0) {
        return common::SetupError{"expected HOST:PORT, got '" + std::string(host_port) + "'"};
    }
    std::string host{host_port.substr(0, colon)};
    const std::string_view port_text = host_port.substr(colon + 1);
    unsigned port = 0;
    const auto [end, ec] =
        std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
    if (port_text.empty() || ec != std::errc{} || end != port_text.data() + port_text.size() ||
        port == 0 || port > 65535) {
        return common::SetupError{"port must be 1..65535, got '" + std::string(port_text) + "'"};
    }
    if (host == "localhost") host = "127.0.0.1";
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    if (inet_pton(AF_INET, host.c_str(), &to.sin_addr) != 1) {
        return common::SetupError{"host must be an IPv4 address or localhost, got '" + host + "'"};
    }
    return to;
}

common::SetupResult<UdpSender> UdpSender::open(std::string_view host_port) {
    auto to = parse_endpoint(host_port);
    if (!to) return std::move(to).error();
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        return common::SetupError{std::string("socket: ") + std::strerror(errno),
                                  common::SetupError::Kind::unreadable};
    }
    // 224.0.0.0/4 is IPv4 multicast (RFC 5771).
    const bool multicast = (ntohl(to->sin_addr.s_addr) >> 28U) == 0xEU;
    if (multicast) {
        const unsigned char loop = 1;
        const unsigned char ttl = 1;
        if (::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) != 0 ||
            ::setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) != 0) {
            common::SetupError refused{std::string("multicast options: ") + std::strerror(errno),
                                       common::SetupError::Kind::unreadable};
            ::close(fd);
            return refused;
        }
    }
    // A broadcast address (DIS exercises are broadcast on their LAN) is refused with EACCES
    // unless the socket may broadcast (socket(7), SO_BROADCAST); harmless for any other.
    const int broadcast = 1;
    if (::setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &broadcast, sizeof broadcast) != 0) {
        common::SetupError refused{std::string("SO_BROADCAST: ") + std::strerror(errno),
                                   common::SetupError::Kind::unreadable};
        ::close(fd);
        return refused;
    }
    return UdpSender{fd, *to, multicast};
}

UdpSender::UdpSender(UdpSender&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      to_(other.to_),
      multicast_(other.multicast_),
      errors_(other.errors_) {}

UdpSender& UdpSender::operator=(UdpSender&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = std::exchange(other.fd_, -1);
        to_ = other.to_;
        multicast_ = other.multicast_;
        errors_ = other.errors_;
    }
    return *this;
}

UdpSender::~UdpSender() {
    if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::send(std::string_view datagram) noexcept {
    const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), 0,
                               reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
    if (n < 0 || static_cast<std::size_t>(n) != datagram.size()) {
        ++errors_;
        return false;
    }
    return true;
}

}  // namespace wake::bridge_sim
