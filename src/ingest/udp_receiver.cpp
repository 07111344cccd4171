// The datagram socket of the UDP-borne kinds; see udp_receiver.hpp.
#include "ingest/udp_receiver.hpp"

#include <sys/socket.h>

#include <cerrno>
#include <cstring>
#include <exception>

#include <asio/ip/multicast.hpp>

#include "common/host_port.hpp"

namespace wake::ingest {

common::SetupResult<std::string> datagram_host(const uri::Uri& u) {
    const auto fail = [](std::string why) { return common::SetupError{std::move(why)}; };
    std::string host = u.host == "localhost" ? std::string{"127.0.0.1"} : u.host;
    std::error_code ec;
    const asio::ip::address address = asio::ip::make_address(host, ec);
    if (ec) {
        return fail("host '" + u.host +
                    "' is not an IPv4 address, a bracketed IPv6 address or localhost");
    }
    if (u.bracketed != address.is_v6()) {
        return fail(u.bracketed ? "host '" + u.host + "' in brackets is not an IPv6 address"
                                : "IPv6 host '" + u.host + "' must be in brackets");
    }
    return host;
}

UdpReceiver::UdpReceiver(asio::any_io_executor executor, SourceCounters& counters, Handler handler)
    : socket_(std::move(executor)), counters_(counters), handler_(std::move(handler)) {}

std::error_code UdpReceiver::open(const UdpReceiverOptions& options) {
    std::error_code ec;
    const asio::ip::address address = asio::ip::make_address(options.host, ec);
    if (ec) return ec;
    const bool multicast = address.is_multicast();
    // A multicast group is received on the wildcard address of its family.
    const asio::ip::udp::endpoint local{
        multicast ? (address.is_v4() ? asio::ip::address{asio::ip::address_v4::any()}
                                     : asio::ip::address{asio::ip::address_v6::any()})
                  : address,
        options.port};
    socket_.open(local.protocol(), ec);
    if (ec) return ec;
    if (multicast || options.share_port) {
        socket_.set_option(asio::ip::udp::socket::reuse_address(true), ec);
        if (ec) return ec;
    }
    if (options.receive_buffer_bytes > 0) {
        // SO_RCVBUFFORCE passes net.core.rmem_max where the process may (CAP_NET_ADMIN, as a
        // daemon started by root); elsewhere SO_RCVBUF, which the kernel caps there.
        const int bytes = options.receive_buffer_bytes;
        if (::setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RCVBUFFORCE, &bytes,
                         sizeof bytes) != 0) {
            socket_.set_option(asio::socket_base::receive_buffer_size(bytes), ec);
            if (ec) return ec;
        }
    }
    // Linux: every datagram then carries the count of those the kernel dropped on this
    // socket for want of buffer space (socket(7), SO_RXQ_OVFL). Not fatal where missing.
    const int on = 1;
    (void)::setsockopt(socket_.native_handle(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    socket_.bind(local, ec);
    if (ec) return ec;
    socket_.non_blocking(true, ec);
    if (ec) return ec;
    if (multicast) {
        socket_.set_option(asio::ip::multicast::join_group(address), ec);
        if (ec) return ec;
    }
    receive();
    return {};
}

void UdpReceiver::close() noexcept {
    std::error_code ignored;
    socket_.close(ignored);
}

std::string UdpReceiver::bound_host_port(std::string_view configured_host) const {
    std::error_code ec;
    const auto ep = socket_.local_endpoint(ec);
    if (ec) return {};
    // A group is received on the wildcard address; the group is what identifies the source.
    asio::ip::address a = ep.address();
    std::error_code bad;
    const auto group = asio::ip::make_address(std::string{configured_host}, bad);
    if (!bad && group.is_multicast()) a = group;
    return common::host_port(a.to_string(), ep.port());
}

void UdpReceiver::receive() {
    // Readiness, then recvmsg() by hand: asio's receive_from has no way to hand back the
    // ancillary data that carries the kernel's drop count.
    socket_.async_wait(asio::ip::udp::socket::wait_read, [this](const std::error_code& ec) {
        if (ec == asio::error::operation_aborted || !socket_.is_open()) return;
        if (ec) {
            counters_.add_receive_error();
        } else {
            try {
                drain();
            } catch (const std::exception&) {
                // Allocation failure while decoding: that datagram is lost, the source goes on.
                counters_.add_receive_error();
            }
        }
        if (socket_.is_open()) receive();
    });
}

void UdpReceiver::drain() {
    // Everything queued now, a bounded number at a time so that a flood cannot starve what
    // else shares this thread (the daemon gives each source a thread of its own; a test may
    // run one beside its own work).
    constexpr int max_per_wakeup = 256;
    for (int i = 0; i < max_per_wakeup && socket_.is_open(); ++i) {
        iovec iov{buffer_.data(), buffer_.size()};
        alignas(cmsghdr) char control[CMSG_SPACE(sizeof(std::uint32_t))];
        msghdr msg{};
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = control;
        msg.msg_controllen = sizeof control;
        const ssize_t n = ::recvmsg(socket_.native_handle(), &msg, MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK) return;
            if (errno == EINTR) continue;
            counters_.add_receive_error();  // ICMP errors and the like: the socket stays usable
            return;
        }
        for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
                std::uint32_t dropped = 0;
                std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
                // A running count since the option was set; unsigned difference survives wrap.
                counters_.add_kernel_drops(
                    static_cast<std::uint32_t>(dropped - kernel_drops_seen_));
                kernel_drops_seen_ = dropped;
            }
        }
        handler_(std::string_view{buffer_.data(), static_cast<std::size_t>(n)});
    }
}

}  // namespace wake::ingest
