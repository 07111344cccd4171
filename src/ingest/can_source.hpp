// `can://IFNAME`: an NMEA 2000 bus through SocketCAN (Linux), live.
//
// A raw CAN socket on the interface, 29-bit ids only, with the kernel's receive filters set to
// the PGNs the codec decodes (codec/n2k.hpp: the rest of the bus never reaches the process;
// `kernel_filter = false` takes every frame, the others counted as unsupported_pgn). Each frame
// carries the kernel's receive stamp (SO_TIMESTAMPNS): fast packets time out by it, and an
// observation's arrival time is the daemon's clock less the time the frame waited in the
// socket. Frames the kernel dropped for want of buffer space are counted (kernel_drops).
//
// The interface going down or away does not end the source: it goes `reconnecting` ("interface
// can0 is down", "no interface can0") and tries again after 0.1 s, doubling to 2 s at most;
// when the interface is there and up again it is `live` and counts a reconnect. An interface
// missing or down at start-up is the same, so a daemon started before its USB adapter is
// plugged in picks the bus up when it comes. Only a kernel without CAN (EAFNOSUPPORT) or an
// impossible interface name fails start().
//
// Options (`[source."can://IFNAME"]`): own_key_by_address (each sender's own-ship PGNs its own
// ship, OWN_KEY/ADDRESS, as for candump:), kernel_filter (default true), receive_buffer_bytes.
//
// Runs on the thread of the executor it is given, as UdpSource does: name(), bound_uri(),
// state(), state_reason(), stats() and ais_stats() may be called from any thread.
#pragma once

#include <asio/any_io_executor.hpp>
#include <asio/posix/stream_descriptor.hpp>
#include <asio/steady_timer.hpp>

#include <optional>
#include <string>

#include "codec/n2k.hpp"
#include "ingest/can_socket.hpp"
#include "ingest/source_base.hpp"
#include "ingest/source_kind.hpp"

namespace wake::ingest {

/// The `can` kind.
[[nodiscard]] const SourceKind& can_source_kind();

/// The interface of a `can://IFNAME` URI, or the problem.
[[nodiscard]] common::SetupResult<std::string> parse_can_uri(std::string_view uri);

struct CanSourceOptions {
    std::string uri;  ///< can://IFNAME
    bool own_key_by_address = false;
    bool kernel_filter = true;
    int receive_buffer_bytes = 0;
    /// The first wait before trying the interface again, and the most it grows to.
    double reconnect_first_s = 0.1;
    double reconnect_max_s = 2.0;
};

class CanSource final : public SourceBase {
public:
    CanSource(CanSourceOptions options, asio::any_io_executor executor, ObservationSink sink,
              Clock clock);
    ~CanSource() override;

    /// Opens the socket, or starts waiting for the interface; an error only where the kernel
    /// has no CAN or the URI names no possible interface.
    [[nodiscard]] common::SetupResult<> start() override { return common::opened(open_feed()); }
    /// On the executor's thread, or once that thread has stopped.
    void stop() noexcept override;

private:
    /// start()'s work: the operating system's reason when it cannot open.
    [[nodiscard]] std::error_code open_feed();
    /// Opens and binds the socket if the interface is there and up; else says why not.
    bool try_open();
    void wait();
    void drain();
    void handle(const can::Received& r);
    /// The socket failed or the interface went: close, say why, try again later.
    void lost(std::string reason);
    void retry_later();
    void close_socket() noexcept;

    CanSourceOptions options_;
    std::string interface_;
    asio::posix::stream_descriptor descriptor_;
    asio::steady_timer timer_;
    can::Socket socket_;
    codec::n2k::Decoder decoder_;
    double backoff_s_ = 0.0;
    bool stopping_ = false;
};

}  // namespace wake::ingest
