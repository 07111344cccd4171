// TCP fan-out: accepting, per-client queues, subscriptions and garbage handling; see
// stream_server.hpp.
#include "stream/stream_server.hpp"

#include <algorithm>
#include <deque>
#include <limits>

#include <asio/write.hpp>

#include "common/host_port.hpp"
#include "stream/subscription.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {

namespace {

// Rate limiting compares simulation times that are sums of float steps; a microsecond of
// slack keeps 1/30 s from missing the tick at 2/60 s by one ulp.
constexpr double rate_slack_s = 1e-6;
// A slow client's drops are logged at most once per this much simulation time.
constexpr double drop_log_interval_s = 10.0;
// After an accept error (EMFILE: descriptors exhausted), accepting pauses this long.
constexpr auto accept_retry_delay = std::chrono::milliseconds{200};
// Peer-caused log lines (connects, disconnects, refusals): a real fleet of render clients
// writes far fewer; a flood of connections writes this many and a count.
constexpr std::size_t peer_log_lines = 50;
constexpr auto peer_log_interval = std::chrono::seconds{10};
// Deadlines are checked by one sweep over the connections, not a timer each: a quarter of
// the shortest deadline keeps them within 25 % late, within these bounds.
constexpr auto min_sweep_interval = std::chrono::milliseconds{10};
constexpr auto max_sweep_interval = std::chrono::milliseconds{1000};

using Clock = std::chrono::steady_clock;

std::string endpoint_text(const asio::ip::tcp::endpoint& ep) {
    return common::host_port(ep.address().to_string(), ep.port());
}

DisconnectReason classify(const std::error_code& ec) {
    if (ec == asio::error::eof || ec == asio::error::connection_reset ||
        ec == asio::error::broken_pipe || ec == asio::error::connection_aborted) {
        return DisconnectReason::peer_closed;
    }
    return DisconnectReason::socket_error;
}

bool is_garbage(DisconnectReason r) {
    switch (r) {
        case DisconnectReason::bad_varint:
        case DisconnectReason::oversize:
        case DisconnectReason::unparseable:
        case DisconnectReason::unknown_message:
        case DisconnectReason::bad_subscribe:
            return true;
        default:
            return false;
    }
}

}  // namespace

const char* resubscribe_outcome_name(ResubscribeOutcome o) noexcept {
    switch (o) {
        case ResubscribeOutcome::unchanged:
            return "unchanged";
        case ResubscribeOutcome::applied:
            return "applied";
        case ResubscribeOutcome::deferred:
            return "deferred";
    }
    return "?";
}

const char* disconnect_reason_name(DisconnectReason r) noexcept {
    switch (r) {
        case DisconnectReason::peer_closed:
            return "peer_closed";
        case DisconnectReason::socket_error:
            return "socket_error";
        case DisconnectReason::bad_varint:
            return "bad_varint";
        case DisconnectReason::oversize:
            return "oversize";
        case DisconnectReason::unparseable:
            return "unparseable";
        case DisconnectReason::unknown_message:
            return "unknown_message";
        case DisconnectReason::bad_subscribe:
            return "bad_subscribe";
        case DisconnectReason::too_many_clients:
            return "too_many_clients";
        case DisconnectReason::server_stopped:
            return "server_stopped";
        case DisconnectReason::subscribe_timeout:
            return "subscribe_timeout";
        case DisconnectReason::write_stalled:
            return "write_stalled";
        case DisconnectReason::too_many_from_address:
            return "too_many_from_address";
        case DisconnectReason::evicted_unsubscribed:
            return "evicted_unsubscribed";
    }
    return "?";
}

namespace {

/// The stream port's transport: the socket, as it is.
class SocketTransport final : public ClientTransport {
public:
    explicit SocketTransport(asio::ip::tcp::socket socket) : socket_(std::move(socket)) {}
    void async_read_some(asio::mutable_buffer into, Handler done) override {
        socket_.async_read_some(into, std::move(done));
    }
    void async_write(Buffers buffers, Handler done) override {
        asio::async_write(socket_, buffers, std::move(done));
    }
    void close() noexcept override {
        std::error_code ignored;
        socket_.close(ignored);
    }

private:
    asio::ip::tcp::socket socket_;
};

}  // namespace

std::unique_ptr<ClientTransport> socket_transport(asio::ip::tcp::socket socket) {
    return std::make_unique<SocketTransport>(std::move(socket));
}

// One connection. Owned by the server's list while open; its pending handlers keep it alive
// after removal and return at once once it is closed.
class StreamServer::Connection : public std::enable_shared_from_this<Connection> {
public:
    Connection(StreamServer& server, std::unique_ptr<ClientTransport> transport, std::uint64_t id,
               std::string peer, asio::ip::address address)
        : server_(&server),
          transport_(std::move(transport)),
          address_(std::move(address)),
          connected_at_(Clock::now()) {
        stats_.id = id;
        stats_.peer = std::move(peer);
    }

    [[nodiscard]] bool subscribed() const noexcept { return stats_.subscribed; }
    [[nodiscard]] const asio::ip::address& address() const noexcept { return address_; }

    /// Closes the connection for `reason` if one of its deadlines has passed at `now`.
    void check_deadlines(Clock::time_point now) {
        if (closed_) return;
        const StreamServerOptions& o = server_->options_;
        if (!stats_.subscribed && now - connected_at_ >= o.subscribe_timeout) {
            fail(DisconnectReason::subscribe_timeout,
                 "no Subscribe within " + std::to_string(o.subscribe_timeout.count()) + " ms");
        } else if (writing_ && now - write_started_ >= o.write_stall_timeout) {
            fail(DisconnectReason::write_stalled,
                 "a frame not taken within " + std::to_string(o.write_stall_timeout.count()) +
                     " ms");
        }
    }

    /// Closed by the server to make room (or for another reason of its own).
    void evict(DisconnectReason reason, const std::string& detail) { fail(reason, detail); }

    void start() {
        transport_->start();
        read_next();
    }

    /// The server is going away: close without reporting back.
    void detach() noexcept {
        closed_ = true;
        server_ = nullptr;
        transport_->close();
    }

    [[nodiscard]] bool births() const noexcept { return births_; }
    /// After a tick: a deferred births subscription whose time has come takes effect, so that
    /// the next tick's snapshot is filled with its live set.
    void apply_waiting(Clock::time_point now) {
        if (closed_ || !waiting_ || !live_set_allowed(now)) return;
        Subscription sub = std::move(*waiting_);
        waiting_.reset();
        apply(std::move(sub), std::move(waiting_key_), now);
    }

    /// A births client that needs a live-set snapshot with its next frame.
    [[nodiscard]] bool needs_live_set() const noexcept {
        return !closed_ && stats_.subscribed && births_ && !synced_ && !writing_;
    }
    [[nodiscard]] bool wants_positions() const noexcept {
        return !closed_ && stats_.subscribed && !births_ && particles_;
    }

    /// The tick's first half: whether this client takes the tick; if so its FleetState is
    /// queued (written at once on an idle socket) and `need` gets what its second half needs.
    void offer_fleet(const Snapshot& snap, FrameEncoder& encoder, SnapshotContent& need) {
        pending_ = Pending::none;
        if (closed_ || !stats_.subscribed) return;
        if (births_) {
            offer_births_fleet(encoder, need);
            log_drops(snap.time_s);
            return;
        }
        const bool deferred = particles_ && server_->deferred_frames_;
        if ((deferred && (server_->frames_building_ || awaiting_build_)) ||
            !rate_due(snap.time_s)) {
            ++stats_.frames_skipped;
            ++server_->stats_.frames_skipped;
            return;
        }
        Frame f;
        f.fleet = encoder.fleet_state(filter_);
        f.awaiting = particles_;
        f.bytes = f.fleet->size();
        if (enqueue(std::move(f)) && particles_) {
            if (deferred) {
                awaiting_build_ = true;
                server_->request_frame({filter_, encoding_});
            } else {
                pending_ = Pending::particles;
                need.positions = true;
            }
        }
        log_drops(snap.time_s);
    }

    /// Deferred frames: the ParticleFrame this client's last FleetState waits for.
    void deliver(const std::vector<FrameRequest>& requests,
                 const std::vector<SharedBytes>& frames) {
        if (!awaiting_build_ || closed_) return;
        awaiting_build_ = false;
        for (std::size_t i = 0; i < requests.size() && i < frames.size(); ++i) {
            if (requests[i].filter == filter_ && requests[i].encoding == encoding_) {
                attach(frames[i]);
                trim_frames();
                return;
            }
        }
        settle_awaiting();  // not built for this subscription: the FleetState goes alone
    }

    /// The frame awaiting particles that will not come (a new subscription): it goes out
    /// as a FleetState alone.
    void settle_awaiting() {
        awaiting_build_ = false;
        pending_ = Pending::none;
        if (!queue_.empty() && queue_.back().awaiting) {
            queue_.back().awaiting = false;
        } else {
            settle_in_flight();
        }
    }

    /// The tick's second half: the particles or births that follow the FleetState queued by
    /// offer_fleet.
    void offer_wakes(const Snapshot& snap, FrameEncoder& encoder) {
        const Pending pending = pending_;
        pending_ = Pending::none;
        if (closed_ || pending == Pending::none) return;
        if (pending == Pending::particles) {
            attach(encoder.particle_frame(filter_, encoding_));
            trim_frames();
            return;
        }
        offer_births(snap, encoder);
        log_drops(snap.time_s);
    }

    [[nodiscard]] ClientStats stats() const {
        ClientStats s = stats_;
        s.queued_frames = queue_.size();
        s.queued_bytes = queued_bytes_;
        s.writing = writing_;
        return s;
    }

private:
    struct Frame {
        SharedBytes fleet;
        SharedBytes particles;  // null without particles
        std::size_t bytes = 0;
        bool awaiting = false;  // particles to come from this tick's second half
    };
    enum class Pending : std::uint8_t { none, particles, births };

    void read_next() {
        const std::span<std::uint8_t> space = reader_.prepare();
        transport_->async_read_some(asio::buffer(space.data(), space.size()),
                                    [self = shared_from_this()](std::error_code ec, std::size_t n) {
                                        self->on_read(ec, n);
                                    });
    }

    void on_read(std::error_code ec, std::size_t n) {
        if (closed_) return;
        if (ec) {
            fail(classify(ec), ec.message());
            return;
        }
        reader_.commit(n);
        for (;;) {
            const FrameReader::Next next = reader_.next();
            switch (next.status) {
                case FrameReader::Status::message:
                    if (!handle(next.body)) return;
                    continue;
                case FrameReader::Status::need_more:
                    break;
                case FrameReader::Status::bad_varint:
                    fail(DisconnectReason::bad_varint, "size varint longer than 5 bytes");
                    return;
                case FrameReader::Status::oversize:
                    fail(DisconnectReason::oversize, "message announced over " +
                                                         std::to_string(max_client_message_bytes) +
                                                         " bytes");
                    return;
            }
            break;
        }
        read_next();
    }

    /// One client message; false if it ended the connection.
    bool handle(std::span<const std::uint8_t> body) {
        v1::ClientMessage msg;
        if (!msg.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
            fail(DisconnectReason::unparseable,
                 std::to_string(body.size()) + "-byte message is not a ClientMessage");
            return false;
        }
        switch (msg.message_case()) {
            case v1::ClientMessage::kSubscribe:
                return subscribe(msg.subscribe());
            case v1::ClientMessage::MESSAGE_NOT_SET:
                break;
        }
        fail(DisconnectReason::unknown_message, "ClientMessage with no known member set");
        return false;
    }

    bool subscribe(const v1::Subscribe& s) {
        SubscriptionResult checked = check_subscribe(s);
        if (!checked.subscription) {
            fail(DisconnectReason::bad_subscribe, checked.error);
            return false;
        }
        // Parsed and serialized again, equal requests are equal bytes whatever order the
        // client wrote their fields in.
        std::string key = s.SerializeAsString();
        if (!stats_.subscribed) {
            apply(std::move(*checked.subscription), std::move(key), Clock::now());
            return true;
        }
        // A re-subscription (StreamServerOptions::resubscribe_interval says why it is bounded).
        const auto outcome = [&](ResubscribeOutcome o) {
            ++server_->stats_.resubscribes[static_cast<std::size_t>(o)];
        };
        if (key == (waiting_ ? waiting_key_ : applied_key_)) {
            outcome(ResubscribeOutcome::unchanged);
            return true;
        }
        if (key == applied_key_) {  // back to what is in force: the change waiting is dropped
            waiting_.reset();
            outcome(ResubscribeOutcome::unchanged);
            return true;
        }
        const Clock::time_point now = Clock::now();
        if (!checked.subscription->births || live_set_allowed(now)) {
            waiting_.reset();
            apply(std::move(*checked.subscription), std::move(key), now);
            outcome(ResubscribeOutcome::applied);
            return true;
        }
        waiting_ = std::move(checked.subscription);
        waiting_key_ = std::move(key);
        outcome(ResubscribeOutcome::deferred);
        return true;
    }

    [[nodiscard]] bool live_set_allowed(Clock::time_point now) const noexcept {
        return !births_applied_at_ ||
               now - *births_applied_at_ >= server_->options_.resubscribe_interval;
    }

    void apply(Subscription sub, std::string key, Clock::time_point now) {
        const std::string description = describe(sub);
        const bool first = !stats_.subscribed;
        filter_ = std::move(sub.filter);
        encoding_ = sub.encoding;
        particles_ = sub.particles;
        // A rate limit's due time is kept across re-subscriptions, which would otherwise each
        // let the next tick through whatever the rate: a new subscription starts with the
        // next tick, a changed one when the interval under way is up (the new rate's after).
        if (first) have_due_ = false;
        max_rate_hz_ = sub.max_rate_hz;
        settle_awaiting();  // particles being made for the old one are not sent
        // A births subscription starts from a live set, also when it replaces another: what is
        // queued was encoded for the old one, and the client starts over at the new.
        births_ = sub.births;
        synced_ = false;
        if (births_) births_applied_at_ = now;
        applied_key_ = std::move(key);
        stats_.births = births_;
        stats_.subscribed = true;
        server_->log_peer(LogLevel::info,
                          "client " + std::to_string(stats_.id) + " (" + stats_.peer + ") " +
                              (first ? "subscribed: " : "re-subscribed: ") + description);
    }

    bool rate_due(double time_s) {
        if (max_rate_hz_ <= 0.0) return true;
        const double interval_s = 1.0 / max_rate_hz_;
        if (have_due_ && time_s + rate_slack_s < next_due_s_) return false;
        // Advancing the due time by whole intervals, not from the tick sent, keeps the mean
        // rate at max_rate_hz when it does not divide the tick rate (25 Hz of 60 Hz ticks).
        next_due_s_ = have_due_ ? next_due_s_ + interval_s : time_s + interval_s;
        // Far behind (the first tick after a long pause): start afresh from now.
        if (next_due_s_ + rate_slack_s < time_s) next_due_s_ = time_s + interval_s;
        have_due_ = true;
        return true;
    }

    /// Births mode: every tick, and every frame builds on the one before it, so a client that
    /// would queue beyond its budget loses its whole queue and starts again from a live set.
    /// First half: the FleetState, unless a live set is due and must wait.
    void offer_births_fleet(FrameEncoder& encoder, SnapshotContent& need) {
        need.births = true;  // every births client's continuity is kept, tick after tick
        if (!synced_ && writing_) {
            // A live set goes out once the socket has taken what is in flight (a stalled reader
            // gets no snapshot queued behind a write that does not move, and costs no encoding
            // while it stalls). Until then ticks are lost for it.
            count_drop();
            return;
        }
        live_set_due_ = !synced_;
        need.live_sets = need.live_sets || live_set_due_;
        if (!live_set_due_) {
            const ParticleEncoding layout = births_encoding(encoding_);
            auto& layouts = need.births_encodings;
            if (std::find(layouts.begin(), layouts.end(), layout) == layouts.end()) {
                layouts.push_back(layout);
            }
        }
        Frame f;
        f.fleet = encoder.fleet_state(filter_);
        f.awaiting = true;
        f.bytes = f.fleet->size();
        pending_ = Pending::births;
        if (!writing_) {
            in_flight_ = std::move(f);
            write_next();
            return;
        }
        queued_bytes_ += f.bytes;  // offer_births decides whether it stays
        queue_.push_back(std::move(f));
    }

    /// Second half: the BirthsFrame, or the whole queue dropped if it would not fit. The
    /// tick's FleetState is in flight exactly when nothing is queued (it is the newest).
    void offer_births(const Snapshot& snap, FrameEncoder& encoder) {
        if (!snap.has_births || (live_set_due_ && !snap.has_live_sets)) {
            // Nothing to build on (a snapshot filled without what offer_births_fleet asked):
            // the tick is lost, and whatever comes next must be a live set.
            unqueue_pending();
            synced_ = false;
            return;
        }
        SharedBytes births = encoder.births_frame(filter_, encoding_, live_set_due_);
        const StreamServerOptions& o = server_->options_;
        const bool fits = queue_.empty() || (queue_.size() <= o.max_queued_births_frames &&
                                             queued_bytes_ + births->size() <= o.max_queued_bytes);
        if (!fits) {
            // Each queued frame needs the one before it: losing the oldest loses them all. The
            // frame being written is never cut; what follows it is a live set.
            while (!queue_.empty()) {
                queued_bytes_ -= queue_.front().bytes;
                queue_.pop_front();
                count_drop();
            }
            synced_ = false;
            return;
        }
        if (live_set_due_) {
            ++stats_.live_sets_sent;
            ++server_->stats_.live_sets_sent;
        }
        synced_ = true;
        attach(std::move(births));
    }

    /// Drops the tick offer_fleet queued, if it is still queued; one in flight goes out as a
    /// FleetState alone.
    void unqueue_pending() {
        if (!queue_.empty() && queue_.back().awaiting) {
            queued_bytes_ -= queue_.back().bytes;
            queue_.pop_back();
            count_drop();
        } else {
            settle_in_flight();
        }
    }

    /// The frame in flight awaits particles that will not come: it ends with its FleetState.
    void settle_in_flight() {
        if (!writing_ || !in_flight_.awaiting) return;
        in_flight_.awaiting = false;
        if (idle_) {
            idle_ = false;
            on_write({}, 0);
        }
    }

    /// The particles (or births) of the frame offer_fleet queued: the newest in the queue, or
    /// the one in flight when nothing is queued.
    void attach(SharedBytes particles) {
        const std::size_t size = particles->size();
        if (!queue_.empty()) {
            Frame& f = queue_.back();
            f.particles = std::move(particles);
            f.awaiting = false;
            f.bytes += size;
            queued_bytes_ += size;
            return;
        }
        in_flight_.particles = std::move(particles);
        in_flight_.awaiting = false;
        in_flight_.bytes += size;
        if (idle_) {  // its FleetState is written: the particles follow now
            idle_ = false;
            write_particles();
        }
    }

    /// Frames mode, once the particles are attached: the oldest whole ticks go while the
    /// queue is over its byte budget (the newest always stays).
    void trim_frames() {
        const StreamServerOptions& o = server_->options_;
        while (queue_.size() > 1 && queued_bytes_ > o.max_queued_bytes) {
            queued_bytes_ -= queue_.front().bytes;
            queue_.pop_front();
            count_drop();
        }
    }

    /// Frames mode: false if the frame was dropped at once (max_queued_frames 0).
    bool enqueue(Frame f) {
        if (!writing_) {
            in_flight_ = std::move(f);
            write_next();
            return true;
        }
        // Oldest first: a slow client is better served by the newest tick than by a backlog.
        const StreamServerOptions& o = server_->options_;
        while (!queue_.empty() && (queue_.size() >= o.max_queued_frames ||
                                   queued_bytes_ + f.bytes > o.max_queued_bytes)) {
            queued_bytes_ -= queue_.front().bytes;
            queue_.pop_front();
            count_drop();
        }
        if (queue_.size() >= o.max_queued_frames) {  // max_queued_frames == 0
            count_drop();
            return false;
        }
        queued_bytes_ += f.bytes;
        queue_.push_back(std::move(f));
        return true;
    }

    void count_drop() {
        ++stats_.frames_dropped;
        ++server_->stats_.frames_dropped;
        ++drops_unlogged_;
    }

    void log_drops(double time_s) {
        if (drops_unlogged_ == 0 || time_s - last_drop_log_s_ < drop_log_interval_s) return;
        server_->log_peer(LogLevel::info, "client " + std::to_string(stats_.id) + " (" +
                                              stats_.peer + ") reads too slowly: dropped " +
                                              std::to_string(drops_unlogged_) + " tick(s)");
        drops_unlogged_ = 0;
        last_drop_log_s_ = time_s;
    }

    /// Starts writing in_flight_: its FleetState, and its particles if they are there (a
    /// frame whose particles are still being made gets them written when they come).
    void write_next() {
        writing_ = true;
        write_started_ = Clock::now();
        particles_started_ = !in_flight_.awaiting;
        const ClientTransport::Buffers buffers{asio::buffer(*in_flight_.fleet),
                                               particles_started_ && in_flight_.particles
                                                   ? asio::buffer(*in_flight_.particles)
                                                   : asio::const_buffer{}};
        transport_->async_write(buffers,
                                [self = shared_from_this()](std::error_code ec, std::size_t n) {
                                    self->on_write(ec, n);
                                });
    }

    void write_particles() {
        particles_started_ = true;
        const ClientTransport::Buffers buffers{asio::buffer(*in_flight_.particles),
                                               asio::const_buffer{}};
        transport_->async_write(buffers,
                                [self = shared_from_this()](std::error_code ec, std::size_t n) {
                                    self->on_write(ec, n);
                                });
    }

    void on_write(std::error_code ec, std::size_t n) {
        if (closed_) return;
        stats_.bytes_sent += n;
        server_->stats_.bytes_sent += n;
        if (ec) {
            fail(classify(ec), ec.message());
            return;
        }
        if (!particles_started_) {
            // The FleetState is out; its particles follow when the tick has made them.
            if (in_flight_.awaiting) {
                idle_ = true;
                return;
            }
            if (in_flight_.particles) {
                write_particles();
                return;
            }
        }
        ++stats_.frames_sent;
        ++server_->stats_.frames_sent;
        if (queue_.empty()) {
            in_flight_ = {};
            writing_ = false;
            return;
        }
        in_flight_ = std::move(queue_.front());
        queue_.pop_front();
        queued_bytes_ -= in_flight_.bytes;
        write_next();
    }

    void fail(DisconnectReason reason, const std::string& detail) {
        if (closed_) return;
        closed_ = true;
        StreamServer* server = server_;
        server_ = nullptr;
        transport_->close();
        server->remove(*this, reason, detail);  // may drop the list's reference to this
    }

    StreamServer* server_;
    std::unique_ptr<ClientTransport> transport_;
    asio::ip::address address_;
    Clock::time_point connected_at_;
    Clock::time_point write_started_{};
    FrameReader reader_{max_client_message_bytes};
    ClientStats stats_;
    bool closed_ = false;

    VesselFilter filter_;
    ParticleEncoding encoding_;
    bool particles_ = false;
    double max_rate_hz_ = 0.0;
    bool births_ = false;
    bool synced_ = false;      // births: what is queued builds on everything before it
    std::string applied_key_;  // the Subscribe in force, serialized
    // A births re-subscription waiting for resubscribe_interval, and its Subscribe serialized.
    std::optional<Subscription> waiting_;
    std::string waiting_key_;
    std::optional<Clock::time_point> births_applied_at_;  // the last births subscription's
    bool have_due_ = false;
    double next_due_s_ = 0.0;

    Frame in_flight_;
    bool writing_ = false;             // a frame is in flight (its FleetState at least)
    bool particles_started_ = false;   // in flight: its particles are being written too
    bool idle_ = false;                // in flight: FleetState written, particles awaited
    Pending pending_ = Pending::none;  // what this tick's second half owes this client
    bool awaiting_build_ = false;      // deferred frames: a frame being built is this client's
    bool live_set_due_ = false;        // births: this tick's frame is a live set
    std::deque<Frame> queue_;
    std::size_t queued_bytes_ = 0;
    std::uint64_t drops_unlogged_ = 0;
    double last_drop_log_s_ = -std::numeric_limits<double>::infinity();
};

StreamServer::StreamServer(asio::any_io_executor executor, asio::ip::tcp::endpoint listen,
                           StreamServerOptions options, LogSink log, std::string name,
                           TransportFactory transport)
    : executor_(std::move(executor)),
      options_(options),
      name_(std::move(name)),
      transport_(transport ? std::move(transport) : TransportFactory{socket_transport}),
      log_(std::move(log)),
      // Every cap of the stream port evicts or refuses by its own rules (make_room), so the
      // listener's plain cap is left off.
      listener_(
          executor_, std::move(listen), {.name = name_, .accept_retry_delay = accept_retry_delay},
          {.on_accept = [this](asio::ip::tcp::socket socket) { admit(std::move(socket)); }}, log_),
      sweep_timer_(executor_),
      peer_log_(peer_log_lines, peer_log_interval) {}

StreamServer::~StreamServer() {
    stop();
}

std::error_code StreamServer::start() {
    if (const std::error_code ec = listener_.start()) return ec;
    log(LogLevel::info, name_ + " listening on tcp://" + endpoint_text(local_endpoint()));
    schedule_sweep();
    return {};
}

void StreamServer::stop() noexcept {
    listener_.stop();
    sweep_timer_.cancel();
    for (const auto& s : connections_) {
        s->detach();
        ++stats_.disconnects[static_cast<std::size_t>(DisconnectReason::server_stopped)];
    }
    connections_.clear();
}

asio::ip::tcp::endpoint StreamServer::local_endpoint() const {
    return listener_.local_endpoint();
}

void StreamServer::admit(asio::ip::tcp::socket socket) {
    std::error_code peer_ec;
    const asio::ip::tcp::endpoint peer_ep = socket.remote_endpoint(peer_ec);
    const std::string peer = peer_ec ? std::string{"?"} : endpoint_text(peer_ep);
    if (const std::optional<DisconnectReason> refused = make_room(peer_ep.address())) {
        ++stats_.disconnects[static_cast<std::size_t>(*refused)];
        log_peer(LogLevel::warn, name_ + " refused " + peer + ": " +
                                     disconnect_reason_name(*refused) + ", " +
                                     std::to_string(connections_.size()) + " clients");
        std::error_code ignored;
        socket.close(ignored);
        return;
    }
    std::error_code ignored;
    // Frames are whole messages written at once; Nagle would only hold the tail back.
    socket.set_option(asio::ip::tcp::no_delay(true), ignored);
    if (options_.send_buffer_bytes > 0) {
        socket.set_option(asio::socket_base::send_buffer_size(options_.send_buffer_bytes), ignored);
    }
    auto connection = std::make_shared<Connection>(*this, transport_(std::move(socket)), next_id_++,
                                                   peer, peer_ep.address());
    ++stats_.clients_accepted;
    connections_.push_back(connection);
    log_peer(LogLevel::info, "client " + std::to_string(next_id_ - 1) + " connected from " + peer);
    connection->start();
}

std::optional<DisconnectReason> StreamServer::make_room(const asio::ip::address& address) {
    // connections_ is in order of connection, so the first match is the oldest.
    const auto oldest_unsubscribed = [&](bool same_address) -> std::shared_ptr<Connection> {
        for (const auto& c : connections_) {
            if (!c->subscribed() && (!same_address || c->address() == address)) return c;
        }
        return nullptr;
    };
    const auto evict = [&](const std::shared_ptr<Connection>& victim, const char* limit) {
        victim->evict(DisconnectReason::evicted_unsubscribed,
                      std::string{"making room for a new connection: "} + limit);
    };
    const std::size_t from_address = static_cast<std::size_t>(std::count_if(
        connections_.begin(), connections_.end(),
        [&](const std::shared_ptr<Connection>& c) { return c->address() == address; }));
    if (from_address >= options_.max_clients_per_address) {
        const auto victim = oldest_unsubscribed(true);
        if (!victim) return DisconnectReason::too_many_from_address;
        evict(victim, "max_clients_per_address");
    }
    const std::size_t unsubscribed = static_cast<std::size_t>(
        std::count_if(connections_.begin(), connections_.end(),
                      [](const std::shared_ptr<Connection>& c) { return !c->subscribed(); }));
    if (unsubscribed >= options_.max_unsubscribed_clients) {
        if (const auto victim = oldest_unsubscribed(false)) {
            evict(victim, "max_unsubscribed_clients");
        } else if (options_.max_unsubscribed_clients == 0) {
            return DisconnectReason::too_many_clients;
        }
    }
    if (connections_.size() >= options_.max_clients) {
        const auto victim = oldest_unsubscribed(false);
        if (!victim) return DisconnectReason::too_many_clients;
        evict(victim, "max_clients");
    }
    return std::nullopt;
}

void StreamServer::schedule_sweep() {
    const auto shortest = std::min(options_.subscribe_timeout, options_.write_stall_timeout);
    const auto interval =
        std::clamp<std::chrono::milliseconds>(shortest / 4, min_sweep_interval, max_sweep_interval);
    sweep_timer_.expires_after(interval);
    sweep_timer_.async_wait([this, alive = std::weak_ptr<char>(alive_)](std::error_code ec) {
        if (alive.expired() || ec || !listener_.is_open()) return;
        sweep();
        schedule_sweep();
    });
}

void StreamServer::sweep() {
    const Clock::time_point now = Clock::now();
    // A copy: a connection whose deadline passed removes itself from the list.
    const std::vector<std::shared_ptr<Connection>> all = connections_;
    for (const auto& c : all) c->check_deadlines(now);
}

void StreamServer::log(LogLevel level, std::string_view line) const {
    if (log_) log_(level, line);
}

void StreamServer::log_peer(LogLevel level, const std::string& line) {
    if (!peer_log_.admit()) {
        ++stats_.log_lines_suppressed;
        return;
    }
    log(level, line + peer_log_.suppressed_note());
}

void StreamServer::remove(const Connection& connection, DisconnectReason reason,
                          std::string_view detail) {
    ++stats_.disconnects[static_cast<std::size_t>(reason)];
    const ClientStats s = connection.stats();
    log_peer(is_garbage(reason) || reason == DisconnectReason::socket_error ||
                     reason == DisconnectReason::write_stalled
                 ? LogLevel::warn
                 : LogLevel::info,
             "client " + std::to_string(s.id) + " (" + s.peer +
                 ") disconnected: " + disconnect_reason_name(reason) + ": " + std::string{detail} +
                 "; sent " + std::to_string(s.frames_sent) + " frame(s), dropped " +
                 std::to_string(s.frames_dropped));
    std::erase_if(connections_,
                  [&](const std::shared_ptr<Connection>& p) { return p.get() == &connection; });
}

SnapshotContent StreamServer::content_needed() const noexcept {
    SnapshotContent c;
    c.positions = false;
    for (const auto& s : connections_) {
        c.positions = c.positions || s->wants_positions();
        if (s->births()) c.births = c.births || s->subscribed();
        c.live_sets = c.live_sets || s->needs_live_set();
    }
    return c;
}

void StreamServer::publish(const Snapshot& snap) {
    (void)publish_fleet(snap);
    publish_particles(snap);
}

SnapshotContent StreamServer::publish_fleet(const Snapshot& snap) {
    ++stats_.ticks_published;
    encoder_.begin_tick(snap);
    SnapshotContent need;
    need.positions = false;
    for (const auto& s : connections_) s->offer_fleet(snap, encoder_, need);
    return need;
}

void StreamServer::publish_particles(const Snapshot& snap) {
    for (const auto& s : connections_) s->offer_wakes(snap, encoder_);
    const Clock::time_point now = Clock::now();
    for (const auto& s : connections_) s->apply_waiting(now);
}

void StreamServer::request_frame(FrameRequest request) {
    if (std::find(frame_requests_.begin(), frame_requests_.end(), request) ==
        frame_requests_.end()) {
        frame_requests_.push_back(std::move(request));
    }
}

std::vector<FrameRequest> StreamServer::take_frame_requests() {
    std::vector<FrameRequest> out = std::move(frame_requests_);
    frame_requests_.clear();
    if (!out.empty()) frames_building_ = true;
    return out;
}

void StreamServer::deliver_frames(const std::vector<FrameRequest>& requests,
                                  const std::vector<SharedBytes>& frames) {
    frames_building_ = false;
    for (const auto& s : connections_) s->deliver(requests, frames);
}

StreamServerStats StreamServer::stats() const {
    StreamServerStats s = stats_;
    s.clients_connected = connections_.size();
    s.accept_errors = listener_.accept_errors();
    s.messages_encoded = encoder_.messages_encoded();
    return s;
}

std::vector<ClientStats> StreamServer::client_stats() const {
    std::vector<ClientStats> out;
    out.reserve(connections_.size());
    for (const auto& s : connections_) out.push_back(s->stats());
    return out;
}

}  // namespace wake::stream
