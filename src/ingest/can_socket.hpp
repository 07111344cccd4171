// A SocketCAN raw socket (Linux): the one place frames cross between the kernel's
// `struct can_frame` / `struct canfd_frame` and codec::n2k::CanFrame.
//
// Used by the `can://IFNAME` source (can_source.hpp) and by wake-replay, which plays logs onto a
// bus and records one. Frames are read with the kernel's receive timestamp (SO_TIMESTAMPNS,
// CLOCK_REALTIME) and its count of frames dropped for want of buffer space (SO_RXQ_OVFL).
// Receive filters are the kernel's own (CAN_RAW_FILTER, can(7)), so frames nobody decodes never
// wake the process. The layout facts are Linux's include/uapi/linux/can.h and can/raw.h.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <system_error>
#include <vector>

#include "codec/n2k.hpp"

namespace wake::ingest::can {

/// One kernel receive filter: a frame passes when (its id & mask) == (id & mask), the ids
/// carrying the kernel's flags (CAN_EFF_FLAG and so on, as in struct can_filter).
struct Filter {
    std::uint32_t id = 0;
    std::uint32_t mask = 0;
};

/// Filters that pass the extended-id data frames of these NMEA 2000 PGNs, from any sender (and,
/// for PDU1 PGNs, to any destination), and nothing else.
[[nodiscard]] std::vector<Filter> n2k_filters(std::span<const std::uint32_t> pgns);

struct SocketOptions {
    /// Empty: every frame. Otherwise only those that pass one of these.
    std::vector<Filter> filters;
    /// Take CAN FD frames too (CAN_RAW_FD_FRAMES); needed to send them.
    bool fd_frames = false;
    /// Error frames as well (CAN_RAW_ERR_FILTER, every class).
    bool error_frames = false;
    /// Frames this socket sends come back to it (CAN_RAW_RECV_OWN_MSGS): off, as the kernel.
    bool receive_own = false;
    /// SO_RCVBUF in bytes (SO_RCVBUFFORCE tried first); 0: the kernel's default.
    int receive_buffer_bytes = 0;
};

struct Received {
    codec::n2k::CanFrame frame;
    /// When the kernel took it in, seconds of CLOCK_REALTIME; 0 when it gave no stamp.
    double kernel_time_s = 0.0;
    /// The same stamp in whole microseconds (as candump prints it); 0 without a stamp.
    std::uint64_t kernel_time_us = 0;
    /// Frames the kernel dropped on this socket since the last one read (SO_RXQ_OVFL).
    std::uint32_t dropped = 0;
};

class Socket {
public:
    Socket() = default;
    ~Socket() { close(); }
    Socket(Socket&& other) noexcept : fd_(other.fd_), drops_seen_(other.drops_seen_) {
        other.fd_ = -1;
    }
    Socket& operator=(Socket&& other) noexcept;
    Socket(const Socket&) = delete;
    Socket& operator=(const Socket&) = delete;

    /// A raw socket bound to `interface` (non-blocking). EAFNOSUPPORT where the kernel has no
    /// CAN, ENODEV where there is no such interface.
    [[nodiscard]] std::error_code open(const std::string& interface, const SocketOptions& options);
    void close() noexcept;
    [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
    [[nodiscard]] int native_handle() const noexcept { return fd_; }

    /// One frame if one is waiting: std::errc::resource_unavailable_try_again when none; the
    /// socket's error otherwise (ENETDOWN when its interface went down, ENODEV when it went
    /// away).
    [[nodiscard]] std::error_code receive(Received& out);
    /// Sends one frame, waiting (poll) while the interface's transmit queue is full (ENOBUFS),
    /// as canplayer does. A CAN FD frame needs `fd_frames`.
    [[nodiscard]] std::error_code send(const codec::n2k::CanFrame& frame);

private:
    int fd_ = -1;
    std::uint32_t drops_seen_ = 0;
};

/// Whether `interface` exists and is up: std::errc::no_such_device when there is none.
[[nodiscard]] std::error_code interface_up(const std::string& interface, bool& up);

/// Whether this kernel has SocketCAN at all (a CAN_RAW socket can be made).
[[nodiscard]] bool kernel_has_can() noexcept;

/// Interface names the kernel accepts (1 to 15 bytes, no '/', ':' or whitespace).
[[nodiscard]] bool valid_interface_name(std::string_view name) noexcept;

}  // namespace wake::ingest::can
