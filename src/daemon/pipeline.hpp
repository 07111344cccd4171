// waked's pipeline: sources → observation queues → tracker → fleet → snapshot → outputs, a
// tick at a time. Each source receives on a thread of its own; everything else runs on the
// tick's executor, so no stage waits on another's locks (docs/daemon.md, "How it is built").
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_set>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/steady_timer.hpp>

#include "daemon/daemon_config.hpp"
#include "daemon/worker_pool.hpp"
#include "ingest/source_set.hpp"
#include "metrics/registry.hpp"
#include "model/fleet.hpp"
#include "stream/frame_build.hpp"
#include "stream/output.hpp"
#include "stream/snapshot.hpp"
#include "track/tracker.hpp"

namespace wake::daemon {

/// Tick durations, for the metrics histogram (upper bounds in seconds).
inline constexpr std::array<double, 12> tick_buckets_s = {
    0.0001, 0.00025, 0.0005, 0.001, 0.002, 0.003, 0.004, 0.006, 0.008, 0.012, 0.016, 0.033};

/// An observation's time from its source's queue to the stream (upper bounds in seconds): finer
/// about one period (16.7 ms at 60 Hz), where the tick's wait puts most of them.
inline constexpr std::array<double, 17> latency_buckets_s = {
    0.001, 0.002, 0.004, 0.008, 0.012, 0.016, 0.017, 0.018, 0.019,
    0.020, 0.025, 0.033, 0.050, 0.100, 0.250, 1.0,   5.0};

/// The parts of a tick, in order, timed for /metrics (wake_tick_phase_seconds_total).
enum class TickPhase : std::uint8_t { ingest, fleet_state, emit, gather, encode };
inline constexpr std::size_t tick_phase_count = 5;
[[nodiscard]] constexpr const char* tick_phase_name(TickPhase p) noexcept {
    constexpr const char* names[tick_phase_count] = {"ingest", "fleet_state", "emit", "gather",
                                                     "encode"};
    return names[static_cast<std::size_t>(p)];
}

/// The tick runs on a fixed-rate timer (or, with the log clock, as fast as it computes). It
/// takes what the sources queued before it began, oldest first across sources; what arrives
/// while it runs waits for the next. A tick never blocks (the queues' locks are held for an
/// append or a swap, outputs only queue). A tick that falls a whole period behind is counted as
/// an overrun and the missed ticks are skipped, not run in a burst: the model's clock stays
/// tied to time.
class Pipeline {
public:
    /// Every stage made, nothing opened: the sources and outputs `config` names (its `stream`
    /// first among the outputs), the tracker and the fleet of its classes.
    Pipeline(asio::io_context& io, const DaemonConfig& config);
    ~Pipeline();
    Pipeline(const Pipeline&) = delete;
    Pipeline& operator=(const Pipeline&) = delete;

    /// Opens every output and source, then starts receiving and ticking; on failure, says
    /// which and why and leaves nothing open. `finished` runs (on the tick's thread) once the
    /// pipeline has ended on its own: the log clock at the end of every log. It is the one
    /// word the pipeline says to its owner; no stage calls out of it otherwise.
    [[nodiscard]] SetupResult<> start(std::function<void()> finished);
    /// Stops ticking, joins the receive threads, closes sources and outputs.
    void stop() noexcept;
    /// `stream=… sources=…` of the readiness line, with the bound addresses.
    [[nodiscard]] std::string stream_and_sources_fields() const;
    /// ` outputs=…` of the outputs after the stream, or empty when there are none (it ends the
    /// line, after `metrics=`).
    [[nodiscard]] std::string outputs_field() const;

    /// SIGHUP: emitter parameters of the classes `fresh` has, and the tracker's configuration;
    /// a class it adds only takes effect at the next start.
    void reconfigure(const DaemonConfig& fresh);
    /// Classes now, for the reload's log line.
    [[nodiscard]] std::size_t class_count() const noexcept { return classes_.size(); }

    /// Every stage's metric families (sources and their kinds, the tracker, the fleet, the
    /// tick, the outputs), after start().
    void add_metrics(metrics::Registry& registry) const;

private:
    void schedule_tick();
    void set_scheduling();
    void step_log_clock();
    void report_particles();
    void tick();
    void take_observations();
    /// The tracker's name, MMSI, sources and true position into the snapshot's vessel `i`.
    void annotate(std::size_t i, stream::SnapshotVessel& v) const;
    void schedule_summary();
    void log_summary();

    asio::io_context& io_;
    const DaemonConfig config_;
    std::vector<model::VesselClass> classes_;  // the fleet points into this: never resized
    model::Fleet fleet_;
    WorkerPool workers_;
    track::Tracker tracker_;
    std::vector<track::SourceInfo> source_info_;
    // The simulation time for the receive threads' clocks (AIS reassembly timeouts), stored
    // after each tick.
    std::atomic<double> sim_time_s_{0.0};
    ingest::SourceSet sources_;
    std::vector<std::unique_ptr<stream::Output>> outputs_;
    std::function<void()> finished_;
    // The last tick's model and stream work: the budget for taking observations (tick()).
    std::chrono::steady_clock::duration last_tick_work_{};
    std::uint64_t observations_taken_ = 0;   // handed to the tracker by the ticks
    std::uint64_t ingest_budget_spent_ = 0;  // ticks that left observations for the next
    // "<emitter>:<vessel key>" of the stores whose refused births have been logged (once each).
    std::unordered_set<std::string> refusals_logged_;
    stream::Snapshot snapshot_;
    stream::SnapshotContent content_;  // what this tick's outputs asked for, merged
    asio::steady_timer tick_timer_;
    asio::steady_timer log_timer_;
    std::chrono::steady_clock::time_point next_tick_;
    std::chrono::steady_clock::duration period_;
    std::uint64_t overruns_ = 0;
    std::uint64_t skipped_ticks_ = 0;
    stream::FrameBuild frame_build_{stream::FrameBuild::on_a_thread};  // a full frame under way
    std::size_t frame_output_ = 0;  // the output whose requests frame_build_ serves
    std::uint64_t frames_built_ = 0;
    std::uint64_t frame_build_steps_ = 0;
    std::uint64_t removed_seen_ = 0;  // fleet_.removed_vessels() at the last prune
    std::vector<const track::TrackedVessel*> tracked_;    // the tracker's entry per fleet vessel
    std::uint64_t tracked_revision_ = ~std::uint64_t{0};  // fleet_.roster_revision() then
    metrics::Histogram<tick_buckets_s> tick_histogram_;   // wake_tick_duration_seconds
    // How late each tick began after its time (wake_tick_start_delay_seconds).
    metrics::Histogram<tick_buckets_s> delay_histogram_;
    // When each observation the tick took was queued, and how long each took from there to its
    // FleetState (wake_observation_to_stream_seconds).
    std::vector<std::chrono::steady_clock::time_point> taken_queued_at_;
    metrics::Histogram<latency_buckets_s> latency_histogram_;
    std::array<double, tick_phase_count> phase_seconds_{};
    bool stopping_ = false;
    bool scheduling_set_ = false;
};

}  // namespace wake::daemon
