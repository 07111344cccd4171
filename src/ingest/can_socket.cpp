// SocketCAN raw sockets; see can_socket.hpp.
#include "ingest/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

namespace wake::ingest::can {

namespace {

std::error_code last_error() {
    return {errno, std::system_category()};
}

/// The PGN's place in a 29-bit id: bits 8-25 (data page, PDU format, PDU specific).
constexpr std::uint32_t pgn_shift = 8;
constexpr std::uint32_t pgn_bits = 0x3FFFFU;
/// PDU1 (PDU format below 240): the PDU specific byte is the destination, not the PGN's.
constexpr std::uint32_t pdu1_pgn_bits = 0x3FF00U;

void to_kernel(const codec::n2k::CanFrame& f, canfd_frame& k) {
    std::memset(&k, 0, sizeof k);
    canid_t id = f.extended ? (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG : f.id & CAN_SFF_MASK;
    if (f.error) id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
    if (f.rtr) id |= CAN_RTR_FLAG;
    k.can_id = id;
    k.len = f.length;
    if (f.fd) k.flags = f.fd_flags;
    if (!f.rtr) std::memcpy(k.data, f.data.data(), std::min<std::size_t>(f.length, CANFD_MAX_DLEN));
}

void from_kernel(const canfd_frame& k, bool fd, codec::n2k::CanFrame& f) {
    f = codec::n2k::CanFrame{};
    if ((k.can_id & CAN_ERR_FLAG) != 0U) {
        f.error = true;
        f.extended = true;  // candump writes error frames with 8 digits
        f.id = k.can_id & CAN_ERR_MASK;
    } else if ((k.can_id & CAN_EFF_FLAG) != 0U) {
        f.extended = true;
        f.id = k.can_id & CAN_EFF_MASK;
    } else {
        f.id = k.can_id & CAN_SFF_MASK;
    }
    f.rtr = (k.can_id & CAN_RTR_FLAG) != 0U;
    f.fd = fd;
    if (fd) f.fd_flags = k.flags;
    f.length = std::min<std::uint8_t>(k.len, fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN);
    if (!f.rtr) std::memcpy(f.data.data(), k.data, f.length);
}

}  // namespace

std::vector<Filter> n2k_filters(std::span<const std::uint32_t> pgns) {
    std::vector<Filter> out;
    out.reserve(pgns.size());
    for (const std::uint32_t pgn : pgns) {
        const bool pdu1 = ((pgn >> 8) & 0xFFU) < 240U;
        const std::uint32_t bits = pdu1 ? pdu1_pgn_bits : pgn_bits;
        out.push_back(Filter{((pgn & bits) << pgn_shift) | CAN_EFF_FLAG,
                             (bits << pgn_shift) | CAN_EFF_FLAG | CAN_RTR_FLAG});
    }
    return out;
}

Socket& Socket::operator=(Socket&& other) noexcept {
    if (this != &other) {
        close();
        fd_ = other.fd_;
        drops_seen_ = other.drops_seen_;
        other.fd_ = -1;
    }
    return *this;
}

std::error_code Socket::open(const std::string& interface, const SocketOptions& options) {
    close();
    if (!valid_interface_name(interface)) return std::make_error_code(std::errc::invalid_argument);
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return last_error();
    fd_ = fd;
    drops_seen_ = 0;
    const auto fail = [this] {
        const std::error_code ec = last_error();
        close();
        return ec;
    };
    const unsigned index = ::if_nametoindex(interface.c_str());
    if (index == 0) {
        close();
        return std::make_error_code(std::errc::no_such_device);
    }
    if (!options.filters.empty()) {
        std::vector<can_filter> filters;
        filters.reserve(options.filters.size());
        for (const Filter& f : options.filters) filters.push_back(can_filter{f.id, f.mask});
        if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                         static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
            return fail();
        }
    }
    if (options.error_frames) {
        const can_err_mask_t all = CAN_ERR_MASK;
        if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &all, sizeof all) != 0) return fail();
    }
    const int on = 1;
    if (options.fd_frames &&
        ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
        return fail();
    }
    if (options.receive_own &&
        ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) != 0) {
        return fail();
    }
    if (options.receive_buffer_bytes > 0) {
        const int bytes = options.receive_buffer_bytes;
        if (::setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) != 0 &&
            ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) != 0) {
            return fail();
        }
    }
    // The stamp and the drop count ride on each frame as ancillary data; neither is fatal where
    // missing (the frame is then stamped when it is read, and drops go uncounted).
    (void)::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
    (void)::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(index);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) return fail();
    return {};
}

void Socket::close() noexcept {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

std::error_code Socket::receive(Received& out) {
    canfd_frame k{};
    iovec iov{&k, sizeof k};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    ssize_t n = 0;
    do {
        n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    } while (n < 0 && errno == EINTR);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) {
            return std::make_error_code(std::errc::resource_unavailable_try_again);
        }
        return last_error();
    }
    if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
        return std::make_error_code(std::errc::message_size);
    }
    from_kernel(k, n == static_cast<ssize_t>(CANFD_MTU), out.frame);
    out.kernel_time_s = 0.0;
    out.kernel_time_us = 0;
    out.dropped = 0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level != SOL_SOCKET) continue;
        if (c->cmsg_type == SCM_TIMESTAMPNS) {
            timespec ts{};
            std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
            out.kernel_time_s =
                static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
            out.kernel_time_us = static_cast<std::uint64_t>(ts.tv_sec) * 1000000U +
                                 static_cast<std::uint64_t>(ts.tv_nsec) / 1000U;
        } else if (c->cmsg_type == SO_RXQ_OVFL) {
            std::uint32_t count = 0;
            std::memcpy(&count, CMSG_DATA(c), sizeof count);
            out.dropped =
                count - drops_seen_;  // a running count; unsigned difference survives wrap
            drops_seen_ = count;
        }
    }
    return {};
}

std::error_code Socket::send(const codec::n2k::CanFrame& frame) {
    canfd_frame k{};
    to_kernel(frame, k);
    const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;
    // A full transmit queue (ENOBUFS; EAGAIN on a non-blocking socket) drains at the bus's
    // pace: wait for room, for a second at most.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    for (;;) {
        const ssize_t n = ::write(fd_, &k, size);
        if (n == static_cast<ssize_t>(size)) return {};
        if (n >= 0) return std::make_error_code(std::errc::message_size);
        if (errno == EINTR) continue;
        if (errno != ENOBUFS && errno != EAGAIN) return last_error();
        if (std::chrono::steady_clock::now() >= deadline) return last_error();
        pollfd p{fd_, POLLOUT, 0};
        (void)::poll(&p, 1, 10);
    }
}

std::error_code interface_up(const std::string& interface, bool& up) {
    up = false;
    if (!valid_interface_name(interface)) return std::make_error_code(std::errc::invalid_argument);
    if (::if_nametoindex(interface.c_str()) == 0)
        return std::make_error_code(std::errc::no_such_device);
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return last_error();
    ifreq request{};
    std::memcpy(request.ifr_name, interface.data(), interface.size());
    const int r = ::ioctl(fd, SIOCGIFFLAGS, &request);
    const std::error_code ec = r == 0 ? std::error_code{} : last_error();
    ::close(fd);
    if (ec) return ec;
    up = (request.ifr_flags & IFF_UP) != 0;
    return {};
}

bool kernel_has_can() noexcept {
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return false;
    ::close(fd);
    return true;
}

bool valid_interface_name(std::string_view name) noexcept {
    if (name.empty() || name.size() >= IFNAMSIZ || name == "." || name == "..") return false;
    return std::none_of(name.begin(), name.end(), [](char c) {
        return c == '/' || c == ':' || c == ' ' || c == '\t' || c == '\n' || c == '\0';
    });
}

}  // namespace wake::ingest::can
