// The TCP fan-out of particle frames: one tick in, every subscribed client served, none able
// to slow the tick or each other.
//
// publish() runs inside the simulation tick, so it never waits on a socket: it encodes each
// distinct subscription once (FrameEncoder) and appends the shared bytes to every client's
// bounded queue. It comes in two halves (publish_fleet, publish_particles) so that a tick's
// FleetState goes out before its particles are born. A client that reads too slowly loses whole
// ticks, oldest queued first, and they are counted; the tick being written is never cut. A births
// client needs every tick, so it loses its whole queue at once and continues from a live-set
// snapshot: it never gets births without the ticks they build on. A client's garbage (a bad size
// varint, an oversize or unparseable message, an unknown envelope, an out-of-range Subscribe)
// closes that connection with one logged line and a count per reason. Nothing is sent before a
// client's first Subscribe.
//
// Connections cost a descriptor and a slot each before they have asked for anything, so the
// server limits what a peer that never subscribes (or subscribes and never reads) can hold:
// a Subscribe must arrive within subscribe_timeout, a frame must be written within
// write_stall_timeout, one address holds at most max_clients_per_address connections, and
// connections not yet subscribed hold at most max_unsubscribed_clients slots: when a new
// connection finds any of these full, the oldest unsubscribed connection (of that address,
// for the per-address cap) makes room; only when none is left to evict is the new one
// refused. Subscribed clients are never evicted to make room. docs/daemon.md, "Stream and
// metrics limits", has the user's view. Log lines caused by peers are rate-limited
// (LogLimiter); the counts are exact.
//
// Threads: none of its own. Everything, publish() included, runs on the executor given to the
// constructor; a single-threaded io_context is the intended use.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <asio/any_io_executor.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/steady_timer.hpp>

#include "net/tcp_listener.hpp"
#include "stream/encoder.hpp"
#include "stream/frame_build.hpp"
#include "stream/log_limiter.hpp"
#include "stream/snapshot.hpp"

namespace wake::stream {

/// Where the server's log lines go; the daemon plugs its logger in. May be empty. The same
/// sink as the listener's, so that one logger serves every server.
using LogLevel = net::LogLevel;
using LogSink = net::LogSink;

/// Why a client connection ended.
enum class DisconnectReason : std::uint8_t {
    peer_closed,            ///< end of stream or reset from the client
    socket_error,           ///< any other read or write error
    bad_varint,             ///< garbage: size varint over 5 bytes
    oversize,               ///< garbage: message over max_client_message_bytes
    unparseable,            ///< garbage: not a ClientMessage
    unknown_message,        ///< garbage: ClientMessage with no known member set
    bad_subscribe,          ///< garbage: Subscribe with an out-of-range value
    too_many_clients,       ///< refused at accept: max_clients subscribed clients connected
    server_stopped,         ///< stop() or destruction
    subscribe_timeout,      ///< no Subscribe within StreamServerOptions::subscribe_timeout
    write_stalled,          ///< a frame not written whole within write_stall_timeout
    too_many_from_address,  ///< refused at accept: max_clients_per_address subscribed there
    evicted_unsubscribed,   ///< an unsubscribed connection closed to make room for a new one
};
inline constexpr std::size_t disconnect_reason_count = 13;
[[nodiscard]] const char* disconnect_reason_name(DisconnectReason r) noexcept;

/// What became of a Subscribe on a connection already subscribed.
enum class ResubscribeOutcome : std::uint8_t {
    unchanged,  ///< the same as the subscription in force (or the one waiting): nothing done
    applied,    ///< in force at once
    deferred,   ///< births: waits until resubscribe_interval has passed since the last one
                ///< applied (its live set); it replaces any change that was waiting before it
};
inline constexpr std::size_t resubscribe_outcome_count = 3;
[[nodiscard]] const char* resubscribe_outcome_name(ResubscribeOutcome o) noexcept;

/// What a connection reads and writes through: the accepted TCP socket itself (the stream
/// port), or a protocol over it (the web port's WebSocket, web/web_transport.hpp). The
/// connection sees a byte stream of delimited messages either way. Every handler runs on the
/// server's executor, never inside the call that started it.
class ClientTransport {
public:
    using Handler = std::function<void(std::error_code, std::size_t)>;
    virtual ~ClientTransport() = default;
    /// Starts what the transport does before the stream's bytes (a handshake); the plain
    /// socket has nothing to do.
    virtual void start() {}
    /// Reads some of the stream's bytes into `into`.
    virtual void async_read_some(asio::mutable_buffer into, Handler done) = 0;
    /// A write's buffers: a frame's FleetState and its particles, or one of them (the other
    /// empty). A fixed pair, so that a write allocates nothing.
    using Buffers = std::array<asio::const_buffer, 2>;
    /// Writes all of `buffers` (their bytes kept alive by the caller until `done`); `done` is
    /// given the stream bytes written.
    virtual void async_write(Buffers buffers, Handler done) = 0;
    /// Closes the socket; handlers pending complete with an error.
    virtual void close() noexcept = 0;
};

/// Makes the transport of an accepted connection; null: the socket itself.
using TransportFactory = std::function<std::unique_ptr<ClientTransport>(asio::ip::tcp::socket)>;

/// The plain socket as a transport (the stream port's).
[[nodiscard]] std::unique_ptr<ClientTransport> socket_transport(asio::ip::tcp::socket socket);

struct StreamServerOptions {
    /// Whole ticks waiting per client beyond the one being written. 4 ticks at 60 Hz is 67 ms
    /// of slack: more only delays what a slow client sees.
    std::size_t max_queued_frames = 4;
    /// Bytes waiting per client (config stream_max_queued_bytes), frames or births; beyond it
    /// whole ticks are dropped and counted. A single tick is always accepted, whatever its size.
    std::size_t max_queued_bytes = 32U * 1024U * 1024U;
    /// Births clients need every tick, so they queue more of them than frames clients: 120 (2 s
    /// at 60 Hz). Beyond this or max_queued_bytes, a births client's whole queue is dropped (each
    /// frame needs the one before it) and it starts again from a live set; one that far behind
    /// is better served by a fresh snapshot than by seconds of backlog.
    std::size_t max_queued_births_frames = 120;
    /// SO_SNDBUF of accepted sockets in bytes; 0 leaves the kernel's autotuning alone.
    int send_buffer_bytes = 0;
    /// Connections at once, subscribed or not. When full, a new connection evicts the oldest
    /// unsubscribed one; with every slot subscribed it is closed at once (too_many_clients).
    std::size_t max_clients = 64;
    /// Connections not yet subscribed at once; a new one beyond evicts the oldest of them. A
    /// real client subscribes within a round trip of connecting, so a small share of the
    /// slots is enough for them and keeps the rest for subscribed clients.
    std::size_t max_unsubscribed_clients = 16;
    /// Connections from one IP address at once (loopback is one address). Beyond, the oldest
    /// unsubscribed one of that address is evicted, or the new one refused
    /// (too_many_from_address) if all of them are subscribed.
    std::size_t max_clients_per_address = 16;
    /// A connection that has not subscribed this long after connecting is closed
    /// (subscribe_timeout). wake-tap subscribes at once; 5 s covers a slow network.
    std::chrono::milliseconds subscribe_timeout{5000};
    /// A subscribed client whose frame under way has not been written whole for this long
    /// (it stopped reading: the kernel's buffers are full and its queue keeps dropping) is
    /// closed (write_stalled). 10 s of nothing taken is a dead or stuck reader, not a slow
    /// one: a slow one still finishes a frame and gets the newest next.
    std::chrono::milliseconds write_stall_timeout{10000};
    /// A births subscription starts from a live set (every live particle of its vessels, many
    /// ticks' births in one frame), so a client re-subscribing with a change every few
    /// milliseconds would be sent a live set every tick: fourteen clients at 5 ms once cost 8.3
    /// times the bytes of subscribing once. A births client's change therefore takes effect at
    /// most this often; one sooner waits, the latest replacing any before it, and the client
    /// goes on receiving its subscription in force meanwhile. A Subscribe the same as the one
    /// in force changes nothing at all. Frames clients' changes cost no more than the frames
    /// they get, and take effect at once (a rate limit's due time is kept across them).
    std::chrono::milliseconds resubscribe_interval{1000};
};

struct ClientStats {
    std::uint64_t id = 0;  ///< 1, 2, … in order of connection
    std::string peer;      ///< "address:port"
    bool subscribed = false;
    std::uint64_t frames_sent = 0;     ///< ticks written whole
    std::uint64_t frames_dropped = 0;  ///< ticks dropped because the queue was full
    std::uint64_t frames_skipped = 0;  ///< ticks left out by Subscribe.max_rate_hz
    bool births = false;               ///< subscribed in births mode
    std::uint64_t live_sets_sent = 0;  ///< births: live-set snapshots queued (start, resyncs)
    std::uint64_t bytes_sent = 0;
    std::size_t queued_frames = 0;  ///< waiting, the one being written not included
    std::size_t queued_bytes = 0;
    bool writing = false;  ///< a tick is being written
};

struct StreamServerStats {
    std::uint64_t clients_accepted = 0;
    std::size_t clients_connected = 0;
    std::uint64_t ticks_published = 0;
    std::uint64_t messages_encoded = 0;
    // Sums over every client since start, those gone included.
    std::uint64_t frames_sent = 0;
    std::uint64_t frames_dropped = 0;
    std::uint64_t frames_skipped = 0;
    std::uint64_t live_sets_sent = 0;
    std::uint64_t bytes_sent = 0;
    std::uint64_t accept_errors = 0;
    std::uint64_t log_lines_suppressed = 0;  ///< peer-caused log lines left out (LogLimiter)
    std::array<std::uint64_t, disconnect_reason_count> disconnects{};
    /// Subscribes after a connection's first, by outcome.
    std::array<std::uint64_t, resubscribe_outcome_count> resubscribes{};

    [[nodiscard]] std::uint64_t disconnects_for(DisconnectReason r) const noexcept {
        return disconnects[static_cast<std::size_t>(r)];
    }
    [[nodiscard]] std::uint64_t resubscribes_for(ResubscribeOutcome o) const noexcept {
        return resubscribes[static_cast<std::size_t>(o)];
    }
};

class StreamServer {
public:
    /// `name` is the port's in log lines ("stream", "web"); `transport` makes each accepted
    /// connection's (null: the socket itself).
    StreamServer(asio::any_io_executor executor, asio::ip::tcp::endpoint listen,
                 StreamServerOptions options = {}, LogSink log = {}, std::string name = "stream",
                 TransportFactory transport = {});
    ~StreamServer();
    StreamServer(const StreamServer&) = delete;
    StreamServer& operator=(const StreamServer&) = delete;

    /// Opens, binds and listens. A failure here is a start-up error (port in use, no such
    /// address); afterwards faults only end single connections.
    [[nodiscard]] std::error_code start();
    /// Closes the listener and every connection. Pending handlers find nothing to do.
    void stop() noexcept;
    /// Where it listens; the port is the kernel's choice when started on port 0.
    [[nodiscard]] asio::ip::tcp::endpoint local_endpoint() const;

    /// What the next publish() needs in its snapshot: positions for a frames client with
    /// particles, births for a births client, and every live set for a births client that
    /// starts or lost ticks. Filling no more saves the tick the rest.
    [[nodiscard]] SnapshotContent content_needed() const noexcept;

    /// Hands `snap` to every subscribed client whose rate lets this tick through. Never waits.
    /// `snap` is only read during the call: the bytes queued are its own. A births client
    /// gets a BirthsFrame each tick the snapshot has births; one that needs a live set waits
    /// for a snapshot with live sets. The same as publish_fleet then publish_particles, for a
    /// snapshot filled whole with content_needed().
    void publish(const Snapshot& snap);

    /// A tick in two halves, so that what a FleetState says (a new heading, a new vessel)
    /// reaches clients before the tick's particles are born and gathered:
    ///  - publish_fleet(snap), with the snapshot's kinematics filled (fill_fleet): decides
    ///    which clients take this tick, queues their FleetStates, writing them at once where a
    ///    socket is idle, and returns what the second half must fill;
    ///  - publish_particles(snap), the same snapshot with that filled (fill_wakes): the
    ///    ParticleFrames and BirthsFrames of the same tick follow their FleetStates.
    /// Every publish_fleet must be followed by one publish_particles before the next, on the
    /// same thread with nothing run between (no handler may see a tick half sent).
    [[nodiscard]] SnapshotContent publish_fleet(const Snapshot& snap);
    void publish_particles(const Snapshot& snap);

    /// Full frames built outside the tick that they are of (FrameBuild, over as many ticks as
    /// they take). With it on, publish_fleet asks for no positions: a frames client that takes
    /// a tick gets its FleetState at once and waits for that tick's ParticleFrame, which
    /// deliver_frames() brings; while frames are being built, frames clients take no other
    /// tick (counted as skipped: their rate is at most what the builds allow).
    void set_deferred_frames(bool deferred) noexcept { deferred_frames_ = deferred; }
    /// Deferred frames: the distinct frames the last publish_fleet's clients wait for, handed
    /// out once (empty if none are new). From then until deliver_frames, frames are being built.
    [[nodiscard]] std::vector<FrameRequest> take_frame_requests();
    /// The frames of the tick whose requests were taken, `frames[i]` for `requests[i]`, each a
    /// delimited ServerMessage{particles}; each waiting client gets its own.
    void deliver_frames(const std::vector<FrameRequest>& requests,
                        const std::vector<SharedBytes>& frames);

    [[nodiscard]] StreamServerStats stats() const;
    [[nodiscard]] std::vector<ClientStats> client_stats() const;
    [[nodiscard]] std::size_t client_count() const noexcept { return connections_.size(); }

private:
    class Connection;
    friend class Connection;

    /// The listener's on_accept: admits a connection, making room, or refuses it.
    void admit(asio::ip::tcp::socket socket);
    /// Makes room for a connection from `address`, evicting unsubscribed connections where a
    /// limit is reached; the reason to refuse it when no eviction can.
    [[nodiscard]] std::optional<DisconnectReason> make_room(const asio::ip::address& address);
    void schedule_sweep();
    void sweep();
    void log(LogLevel level, std::string_view line) const;
    /// A line about one peer's connection: rate-limited, since peers choose how many there are.
    void log_peer(LogLevel level, const std::string& line);
    void remove(const Connection& connection, DisconnectReason reason, std::string_view detail);
    void request_frame(FrameRequest request);

    asio::any_io_executor executor_;
    StreamServerOptions options_;
    std::string name_;
    TransportFactory transport_;
    LogSink log_;
    net::TcpListener listener_;       // binding, the accept back-off, accept errors
    asio::steady_timer sweep_timer_;  // subscribe and write deadlines
    LogLimiter peer_log_;
    std::vector<std::shared_ptr<Connection>> connections_;
    FrameEncoder encoder_;
    bool deferred_frames_ = false;
    bool frames_building_ = false;              // requests taken, frames not yet delivered
    std::vector<FrameRequest> frame_requests_;  // of the last publish_fleet, until taken
    StreamServerStats stats_;
    std::uint64_t next_id_ = 1;
    // Handlers still queued after the server is gone see this expired and return.
    std::shared_ptr<char> alive_ = std::make_shared<char>();
};

}  // namespace wake::stream
