// The datagram socket every UDP-borne kind receives on (udp://, dis://): opened on the address
// its URI names (a multicast group joined; a broadcast address bound, so that only broadcasts
// to it arrive), with its receive buffer and the kernel's drop count (SO_RXQ_OVFL), then read
// a bounded number of datagrams per wake-up. Written once so that each kind holds only what it
// does with a datagram.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <system_error>

#include <asio/any_io_executor.hpp>
#include <asio/ip/udp.hpp>

#include "common/setup_error.hpp"
#include "ingest/source.hpp"
#include "uri/uri.hpp"

namespace wake::ingest {

/// The host of a datagram kind's URI as an address literal to bind: IPv4, bracketed IPv6, or
/// localhost (127.0.0.1); the problem otherwise.
[[nodiscard]] common::SetupResult<std::string> datagram_host(const uri::Uri& u);

struct UdpReceiverOptions {
    std::string host;  ///< an address literal: unicast, broadcast or a multicast group
    std::uint16_t port = 0;
    /// SO_RCVBUF in bytes; 0 leaves the kernel's default (udp_source.hpp says what it holds).
    int receive_buffer_bytes = 0;
    /// SO_REUSEADDR, so that other programs on the host may listen on the same port (a
    /// multicast group always is; DIS simulators on one host share port 3000).
    bool share_port = false;
};

class UdpReceiver {
public:
    /// Each datagram as it arrives, on the executor's thread.
    using Handler = std::function<void(std::string_view datagram)>;

    UdpReceiver(asio::any_io_executor executor, SourceCounters& counters, Handler handler);

    /// Opens, binds and starts waiting; the operating system's reason when it cannot.
    [[nodiscard]] std::error_code open(const UdpReceiverOptions& options);
    void close() noexcept;
    /// "HOST:PORT" as bound (the group for a multicast one), after open().
    [[nodiscard]] std::string bound_host_port(std::string_view configured_host) const;

private:
    void receive();
    void drain();

    asio::ip::udp::socket socket_;
    SourceCounters& counters_;
    Handler handler_;
    std::uint32_t kernel_drops_seen_ = 0;  // SO_RXQ_OVFL's running count, as last read
    // The largest UDP payload over IPv4 (65,535 − 8 − 20 bytes).
    std::array<char, 65507> buffer_{};
};

}  // namespace wake::ingest
