// `udp://HOST:PORT`: NMEA 0183, AIS, IEC 61162-450 and ShipState datagrams, as bridge simulators
// send them (Bridge Command 5.11: to localhost:10110, several CRLF-terminated sentences per
// datagram). A multicast HOST is joined (IEC 61162-450 networks are multicast).
#pragma once

#include <array>
#include <memory>
#include <string>

#include <asio/any_io_executor.hpp>
#include <asio/ip/udp.hpp>

#include "codec/decoder.hpp"
#include "ingest/source.hpp"

namespace wake::ingest {

struct UdpSourceOptions {
    std::string uri;                ///< udp://HOST:PORT
    bool require_checksum = false;  ///< reject sentences without `*hh`
    /// SO_RCVBUF in bytes; 0 leaves the kernel's default (net.core.rmem_default, often
    /// 208 KiB; a loopback datagram takes about 4.6 KiB of it whatever its size, so about 46
    /// fit). The kernel doubles it for its bookkeeping and caps it at net.core.rmem_max unless
    /// the process may override that (CAP_NET_ADMIN: SO_RCVBUFFORCE is tried first).
    int receive_buffer_bytes = 0;
    /// Passed on to the codec (accepted sentence length and so on).
    codec::DecoderOptions decoder{};
};

/// HOST and PORT of a `udp://` URI; an error message if it is not one.
struct UdpEndpoint {
    std::string host;
    std::uint16_t port = 0;
};
[[nodiscard]] std::optional<UdpEndpoint> parse_udp_uri(std::string_view uri, std::string* error);

class UdpSource final : public Source {
public:
    UdpSource(UdpSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
              Clock clock);
    ~UdpSource() override;

    [[nodiscard]] std::error_code start() override;
    void stop() noexcept override;
    [[nodiscard]] const std::string& name() const noexcept override { return options_.uri; }
    [[nodiscard]] std::string bound_uri() const override;
    [[nodiscard]] SourceState state() const noexcept override { return state_; }
    [[nodiscard]] const SourceStats& stats() const noexcept override { return stats_; }
    /// AIS fragments dropped while waiting for the rest (timeout, eviction, reused key).
    [[nodiscard]] const codec::ais::AssemblerStats& ais_stats() const noexcept {
        return decoder_.ais_stats();
    }

private:
    void receive();
    void drain();
    void handle(std::size_t bytes);
    void accept(const codec::Observation& obs, double now);

    UdpSourceOptions options_;
    asio::ip::udp::socket socket_;
    ObservationSink sink_;
    Clock clock_;
    codec::Decoder decoder_;
    SourceState state_ = SourceState::stopped;
    SourceStats stats_;
    std::uint32_t kernel_drops_seen_ = 0;  // SO_RXQ_OVFL's running count, as last read
    // The largest UDP payload over IPv4 (65,535 − 8 − 20 bytes).
    std::array<char, 65507> buffer_{};
};

}  // namespace wake::ingest
