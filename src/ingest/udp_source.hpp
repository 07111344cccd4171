// `udp://HOST:PORT`: NMEA 0183, AIS, IEC 61162-450 and ShipState datagrams, as bridge simulators
// send them (Bridge Command 5.11: to localhost:10110, several CRLF-terminated sentences per
// datagram). A multicast HOST is joined (IEC 61162-450 networks are multicast).
//
// Everything here runs on the thread of the executor it is given (the daemon gives each source
// a ReceiveThread of its own): the sink and the clock are called there. What other threads may
// call while it runs: name(), bound_uri(), state(), stats() and ais_stats().
#pragma once

#include <memory>
#include <string>

#include <asio/any_io_executor.hpp>
#include <asio/ip/udp.hpp>

#include "codec/decoder.hpp"
#include "ingest/source_base.hpp"
#include "ingest/source_kind.hpp"
#include "ingest/udp_receiver.hpp"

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

/// The `udp` kind: URIs `udp://HOST:PORT` (HOST an IPv4 or bracketed IPv6 literal, or
/// localhost; a multicast group is joined; port 0 lets the kernel choose), options
/// require_checksum, receive_buffer_bytes and max_sentence_length.
[[nodiscard]] const SourceKind& udp_source_kind();

/// HOST and PORT of a `udp://` URI; an error message if it is not one.
struct UdpEndpoint {
    std::string host;
    std::uint16_t port = 0;
};
[[nodiscard]] common::SetupResult<UdpEndpoint> parse_udp_uri(std::string_view uri);

class UdpSource final : public SourceBase {
public:
    UdpSource(UdpSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
              Clock clock);
    ~UdpSource() override;

    /// Opens the socket and starts waiting on it. Call before the executor's thread runs, or
    /// on it.
    [[nodiscard]] common::SetupResult<> start() override { return common::opened(open_feed()); }
    /// Closes the socket: on the executor's thread, or once that thread has stopped.
    void stop() noexcept override;
    /// Where it listens, as found by start() (the configured URI before that).
    [[nodiscard]] std::string bound_uri() const override;

private:
    /// start()'s work: the operating system's reason when it cannot open.
    [[nodiscard]] std::error_code open_feed();
    void handle(std::string_view datagram);

    UdpSourceOptions options_;
    UdpReceiver receiver_;
    codec::Decoder decoder_;
    std::string bound_uri_;  // found by start(), read-only afterwards
};

}  // namespace wake::ingest
