// waked's wiring: sources → tracker → model tick → stream.
//
// Two kinds of thread. Each source receives and decodes on a thread of its own
// (ingest::ReceiveThread), into a bounded queue of its own (ingest::ObservationQueue), so that
// a heavy tick never leaves datagrams waiting in the kernel. Everything else runs on one Asio
// executor, the tick's: the tracker, the model, the stream, the metrics and the signals, so
// none of them waits on another's locks.
//
// The tick runs on a fixed-rate timer. It starts by taking what the sources queued before it
// began, oldest first across sources, and handing it to the tracker; what arrives while it
// runs waits for the next. A tick never blocks (the queues' locks are held for an append or a
// swap, the stream only queues frames). A tick that falls behind by a whole period is counted
// as overrun and the missed ticks are skipped, not run in a burst: the model's clock stays
// tied to time.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_set>
#include <utility>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/signal_set.hpp>
#include <asio/steady_timer.hpp>

#include "daemon/daemon_config.hpp"
#include "daemon/metrics_server.hpp"
#include "daemon/worker_pool.hpp"
#include "ingest/observation_queue.hpp"
#include "ingest/receive_thread.hpp"
#include "ingest/source.hpp"
#include "model/fleet.hpp"
#include "stream/frame_build.hpp"
#include "stream/snapshot.hpp"
#include "stream/stream_server.hpp"
#include "track/tracker.hpp"

namespace wake::v1 {
class ServerMessage;
}  // namespace wake::v1

namespace wake::daemon {

/// Tick durations, for the metrics histogram (upper bounds in seconds).
inline constexpr std::array<double, 12> tick_buckets_s = {
    0.0001, 0.00025, 0.0005, 0.001, 0.002, 0.003, 0.004, 0.006, 0.008, 0.012, 0.016, 0.033};

/// An observation's time from its source's queue to the stream (upper bounds in seconds): finer
/// about one period (16.7 ms at 60 Hz), where the tick's wait puts most of them.
inline constexpr std::array<double, 17> latency_buckets_s = {
    0.001, 0.002, 0.004, 0.008, 0.012, 0.016, 0.017, 0.018, 0.019,
    0.020, 0.025, 0.033, 0.050, 0.100, 0.250, 1.0,   5.0};

/// Counts by upper bound (`Bounds` in seconds, ascending), and their sum, for a metrics
/// histogram: the last count is past the last bound (+Inf).
template <const auto& Bounds>
struct Histogram {
    std::array<std::uint64_t, Bounds.size() + 1> counts{};
    double sum = 0.0;
    void add(double s) noexcept {
        sum += s;
        std::size_t b = 0;
        while (b < Bounds.size() && s > Bounds[b]) ++b;
        ++counts[b];
    }
};

/// The parts of a tick, in order, timed for /metrics (wake_tick_phase_seconds_total).
enum class TickPhase : std::uint8_t { ingest, fleet_state, emit, gather, encode };
inline constexpr std::size_t tick_phase_count = 5;
[[nodiscard]] constexpr const char* tick_phase_name(TickPhase p) noexcept {
    constexpr const char* names[tick_phase_count] = {"ingest", "fleet_state", "emit", "gather",
                                                     "encode"};
    return names[static_cast<std::size_t>(p)];
}

/// Takes each tick's FleetState and BirthsFrame of every vessel (FLOAT32 launch states), as a
/// births subscriber would get them, on the daemon's thread, without a socket: the daemon's own
/// view (waked --view). Nothing is made for it before the world frame has its origin.
class TickListener {
public:
    virtual ~TickListener() = default;
    /// Whether the next BirthsFrame should be a live-set snapshot (at first, and after the
    /// listener dropped ticks); asked once a tick.
    [[nodiscard]] virtual bool wants_live_set() = 0;
    /// The tick's messages, each a ServerMessage with its `fleet` or `births` set; the listener
    /// may move from them.
    virtual void on_tick(v1::ServerMessage& fleet, v1::ServerMessage& births) = 0;
};

class Daemon {
public:
    Daemon(asio::io_context& io, DaemonConfig config);
    ~Daemon();

    /// Opens every socket; on failure, says which and why in `error`.
    [[nodiscard]] bool start(std::string& error);
    /// The readiness line: `waked ready stream=… sources=… metrics=…`.
    [[nodiscard]] std::string ready_line() const;
    /// Stops timers and sockets and joins the receive threads; io.run() then returns. Says
    /// STOPPING=1 to the service manager first.
    void stop();
    /// SIGHUP: re-reads the configuration file's vessels and emitter parameters, between
    /// RELOADING=1 and READY=1 to the service manager (service_notify.hpp).
    void reload();

    [[nodiscard]] std::string metrics_text() const;
    /// Before start(): every tick's messages also go to `listener` (null: none), which outlives
    /// the daemon's ticks.
    void set_tick_listener(TickListener* listener) noexcept { tick_listener_ = listener; }

private:
    void await_signal();
    /// reload()'s work; what came of it, for the service manager's status line.
    std::string reload_configuration();
    void schedule_tick();
    /// realtime_priority, once, from the tick's thread.
    void set_scheduling();
    /// The log clock: one tick with what the logs hold up to its time, then the next.
    void step_log_clock();
    /// Each vessel's live particles per emitter, one JSON line on stdout.
    void report_particles();
    void tick();
    void take_observations();
    void stop_receiving() noexcept;
    void log_summaries();

    asio::io_context& io_;
    DaemonConfig config_;
    std::vector<model::VesselClass> classes_;  // the fleet points into this: never resized
    model::Fleet fleet_;
    WorkerPool workers_;
    track::Tracker tracker_;
    // Per source, by index. Declared in this order so that a source's socket goes before its
    // io_context and its queue; the threads are joined (stop_receiving) before any of it goes.
    std::atomic<std::uint64_t> arrivals_{0};  // numbers observations across the queues
    std::vector<std::unique_ptr<ingest::ReceiveThread>> receive_threads_;
    std::vector<std::unique_ptr<ingest::ObservationQueue>> queues_;
    std::vector<ingest::ObservationQueue*> queue_order_;  // queues_, for drain_in_order
    std::vector<std::unique_ptr<ingest::Source>> sources_;
    std::vector<track::SourceInfo> source_info_;
    std::vector<std::uint64_t> rejects_logged_;         // per source, at the last summary
    std::vector<std::uint64_t> not_decoded_logged_;     // of those, not decoded here
    std::vector<std::uint64_t> clock_jumps_logged_;     // a log's, per source
    std::vector<std::uint64_t> fields_dropped_logged_;  // per source, at the last summary
    std::vector<std::pair<ingest::SourceState, std::string>> states_logged_;  // likewise
    std::vector<std::uint64_t> queue_drops_logged_;  // per source, at the last summary
    // The simulation time for the receive threads' clocks (AIS reassembly timeouts), stored
    // after each tick.
    std::atomic<double> sim_time_s_{0.0};
    // The last tick's model and stream work: the budget for taking observations (tick()).
    std::chrono::steady_clock::duration last_tick_work_{};
    std::uint64_t observations_taken_ = 0;   // handed to the tracker by the ticks
    std::uint64_t ingest_budget_spent_ = 0;  // ticks that left observations for the next
    // "<emitter>:<vessel key>" of the stores whose refused births have been logged (once each).
    std::unordered_set<std::string> refusals_logged_;
    std::unique_ptr<stream::StreamServer> stream_;
    std::unique_ptr<MetricsServer> metrics_;
    stream::Snapshot snapshot_;
    asio::steady_timer tick_timer_;
    asio::steady_timer log_timer_;
    asio::signal_set signals_;
    std::chrono::steady_clock::time_point next_tick_;
    std::chrono::steady_clock::duration period_;
    std::uint64_t overruns_ = 0;
    std::uint64_t skipped_ticks_ = 0;
    stream::FrameBuild frame_build_{stream::FrameBuild::on_a_thread};  // a full frame under way
    TickListener* tick_listener_ = nullptr;
    std::uint64_t frames_built_ = 0;
    std::uint64_t frame_build_steps_ = 0;
    std::uint64_t removed_seen_ = 0;  // fleet_.removed_vessels() at the last prune
    std::vector<const track::TrackedVessel*> tracked_;    // the tracker's entry per fleet vessel
    std::uint64_t tracked_revision_ = ~std::uint64_t{0};  // fleet_.roster_revision() then
    Histogram<tick_buckets_s> tick_histogram_;            // wake_tick_duration_seconds
    // How late each tick began after its time (wake_tick_start_delay_seconds).
    Histogram<tick_buckets_s> delay_histogram_;
    // When each observation the tick took was queued, and how long each took from there to its
    // FleetState (wake_observation_to_stream_seconds).
    std::vector<std::chrono::steady_clock::time_point> taken_queued_at_;
    Histogram<latency_buckets_s> latency_histogram_;
    std::array<double, tick_phase_count> phase_seconds_{};
    std::uint64_t reloads_ = 0;
    // Failed reloads by reason: no file to read, then ConfigError::Kind's (unreadable, syntax,
    // invalid), in that order (wake_config_reload_failures_total).
    std::array<std::uint64_t, 4> reload_failures_{};
    bool stopping_ = false;
    bool scheduling_set_ = false;
};

}  // namespace wake::daemon
