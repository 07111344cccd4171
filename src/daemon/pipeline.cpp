// waked's pipeline; see pipeline.hpp.
#include "daemon/pipeline.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <cstdio>

#include <spdlog/spdlog.h>
#include <asio/post.hpp>

#include "common/json_string.hpp"
#include "daemon/journal_log.hpp"
#include "model/fleet_metrics.hpp"
#include "stream/tcp_output.hpp"
#include "track/tracker_metrics.hpp"

namespace wake::daemon {

namespace {

std::vector<ingest::SourceSpec> specs_of(const std::vector<SourceConfig>& sources) {
    std::vector<ingest::SourceSpec> specs;
    for (const SourceConfig& s : sources) specs.push_back({s.uri, s.kind, s.options});
    return specs;
}

}  // namespace

Pipeline::Pipeline(asio::io_context& io, const DaemonConfig& config)
    : io_(io),
      config_(config),
      classes_(config_.classes),
      fleet_(classes_, config_.seed, model::SimClock{config_.tick_hz}, config_.particle_budget,
             config_.births_budget_per_s),
      workers_(config_.threads),
      tracker_(fleet_, config_.origin, config_.tracker),
      sources_(specs_of(config_.sources), config_.source_queue_limit, sim_time_s_,
               config_.log_clock, log_to_spdlog),
      tick_timer_(io),
      log_timer_(io),
      period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / config_.tick_hz))) {
    for (const SourceConfig& s : config_.sources) {
        source_info_.push_back({s.uri, s.priority, s.own_key, s.own_class});
    }
    const stream::OutputContext context{io_.get_executor(), log_to_spdlog, config_.stream_options};
    stream::TcpOutputOptions stream_options;
    stream_options.server = config_.stream_options;
    outputs_.push_back(stream::tcp_output_kind().make(config_.stream, stream_options, context));
    for (const OutputConfig& o : config_.outputs) {
        outputs_.push_back(o.kind->make(o.uri, *o.options, context));
    }
}

Pipeline::~Pipeline() {
    stop();
}

SetupResult<> Pipeline::start(std::function<void()> finished) {
    finished_ = std::move(finished);
    for (std::size_t i = 0; i < outputs_.size(); ++i) {
        if (SetupResult<> started = outputs_[i]->start(); !started) {
            const std::string& uri = i == 0 ? config_.stream : config_.outputs[i - 1].uri;
            return SetupError{(i == 0 ? "stream " : "output ") + uri +
                                  ": cannot listen: " + started.error().message,
                              started.error().kind};
        }
    }
    if (SetupResult<> opened = sources_.open(); !opened) return opened;
    // Vessels and metrics name a source by where it really listens (an ephemeral port is only
    // known now).
    for (std::size_t i = 0; i < sources_.size(); ++i) source_info_[i].name = sources_.name(i);
    if (config_.log_clock) {
        if (const ingest::Source* src = sources_.first_unsteppable()) {
            return SetupError{"clock = \"log\": source " + src->name() +
                              " is not a log (the log clock needs every source a candump: or "
                              "file: log)"};
        }
    }
    sources_.start_threads();
    if (config_.log_clock) {
        asio::post(io_, [this] { step_log_clock(); });
    } else {
        next_tick_ = std::chrono::steady_clock::now() + period_;
        schedule_tick();
    }
    schedule_summary();
    return {};
}

void Pipeline::stop() noexcept {
    if (stopping_) return;
    // Handlers that had already completed when their timer was cancelled below still run,
    // with success: each checks stopping_ before it re-arms anything.
    stopping_ = true;
    tick_timer_.cancel();
    log_timer_.cancel();
    sources_.stop();
    for (const auto& o : outputs_) o->stop();
}

std::string Pipeline::stream_and_sources_fields() const {
    std::string line = "stream=" + outputs_.front()->bound_uri() + " sources=";
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        line += (i ? "," : "") + sources_.name(i);
    }
    return line;
}

std::string Pipeline::outputs_field() const {
    std::string field;
    for (std::size_t i = 1; i < outputs_.size(); ++i) {
        field += (i == 1 ? " outputs=" : ",") + outputs_[i]->bound_uri();
    }
    return field;
}

void Pipeline::reconfigure(const DaemonConfig& fresh) {
    // Emitter parameters change in place, class by class: the fleet's vessels point at them.
    for (model::VesselClass& c : classes_) {
        for (const model::VesselClass& f : fresh.classes) {
            if (f.name == c.name) c = f;
        }
    }
    for (const auto& wv : fleet_.vessels()) {
        wv->vessel().set_class(wv->vessel().vessel_class());  // recompute the geometry
    }
    tracker_.reconfigure(fresh.tracker);
}

void Pipeline::schedule_tick() {
    tick_timer_.expires_at(next_tick_);
    tick_timer_.async_wait([this](const std::error_code& ec) {
        if (ec || stopping_) return;
        // A tick that begins late (the thread busy with the stream's writes, or not scheduled)
        // delays what it sends as much as a long tick does.
        const double late_s = std::max(
            0.0,
            std::chrono::duration<double>(std::chrono::steady_clock::now() - next_tick_).count());
        delay_histogram_.add(late_s);
        if (!scheduling_set_) set_scheduling();
        tick();
        next_tick_ += period_;
        const auto now = std::chrono::steady_clock::now();
        if (now >= next_tick_ + period_) {
            // Behind by more than a whole tick: skip what was missed, count it.
            const auto behind = (now - next_tick_) / period_;
            skipped_ticks_ += static_cast<std::uint64_t>(behind);
            ++overruns_;
            next_tick_ += behind * period_;
        }
        schedule_tick();
    });
}

void Pipeline::set_scheduling() {
    scheduling_set_ = true;
    if (config_.realtime_priority <= 0) return;
    // On the tick's own thread (the io_context's, which is not the main one under --view), then
    // the workers and the receive threads. The full frames' thread keeps its nice 10 below them.
    sched_param param{};
    param.sched_priority = config_.realtime_priority;
    std::vector<pthread_t> threads{pthread_self()};
    for (const auto h : workers_.native_handles()) threads.push_back(h);
    const auto receive_threads = sources_.native_handles();
    threads.insert(threads.end(), receive_threads.begin(), receive_threads.end());
    for (const pthread_t t : threads) {
        if (const int e = pthread_setschedparam(t, SCHED_FIFO, &param); e != 0) {
            spdlog::warn(
                "realtime_priority = {}: SCHED_FIFO refused ({}): the tick runs at normal "
                "priority (it needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at least {}; "
                "under systemd, RestrictRealtime=no and LimitRTPRIO=)",
                config_.realtime_priority, std::error_code{e, std::system_category()}.message(),
                config_.realtime_priority);
            return;
        }
    }
    spdlog::info(
        "realtime_priority = {}: the tick, its {} workers and {} receive threads run "
        "SCHED_FIFO",
        config_.realtime_priority, threads.size() - 1 - receive_threads.size(),
        receive_threads.size());
}

void Pipeline::step_log_clock() {
    if (stopping_) return;
    // This tick takes what the logs hold up to the time it steps to.
    const double until = fleet_.time_s() + fleet_.clock().dt_s();
    const bool more = sources_.advance_to(until);
    tick();
    const std::uint64_t n = fleet_.tick_count();
    if (!more) {
        if (config_.report_every_ticks > 0) report_particles();
        spdlog::info("log clock: every log played to its end at tick {} ({:.3f} s): stopping", n,
                     fleet_.time_s());
        log_summary();
        stop();
        if (finished_) finished_();
        return;
    }
    if (config_.report_every_ticks > 0 && n % config_.report_every_ticks == 0) report_particles();
    // The next tick after whatever else waits on this thread (the stream, the metrics).
    asio::post(io_, [this] { step_log_clock(); });
}

void Pipeline::report_particles() {
    std::vector<const model::WakeVessel*> vessels;
    for (const auto& wv : fleet_.vessels()) vessels.push_back(wv.get());
    std::sort(vessels.begin(), vessels.end(),
              [](const auto* a, const auto* b) { return a->vessel().key() < b->vessel().key(); });
    std::string line = "{\"tick\":" + std::to_string(fleet_.tick_count()) + ",\"vessels\":[";
    for (std::size_t i = 0; i < vessels.size(); ++i) {
        line += i == 0 ? "{\"key\":" : ",{\"key\":";
        common::append_json_string(line, vessels[i]->vessel().key());
        for (int e = 0; e < model::emitter_count; ++e) {
            const auto emitter = static_cast<model::Emitter>(e);
            line += ",\"" + std::string{model::emitter_name(emitter)} +
                    "\":" + std::to_string(vessels[i]->store(emitter).live());
        }
        line += "}";
    }
    line += "]}";
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
}

void Pipeline::take_observations() {
    // What was queued before this tick began, oldest first across sources, each stamped with
    // the simulation time the tracker would have seen when sources shared this thread (the
    // last tick's). Updating a known vessel costs the tracker a microsecond, but a newcomer
    // costs the model a vessel made (70 us or so, a millisecond or more when memory must be
    // faulted in, and one dropped past max_vessels), so a burst of newcomers (an AIS receiver
    // passing on the thousand vessels it holds) could make one tick last seconds and hold the
    // model, the stream and SIGTERM back that long. A tick therefore takes observations for
    // half of what the last tick's work (the model and the stream) leaves of its period, so
    // that it ends by the next tick's time and no tick is skipped for ingest: half, since the
    // newcomers it takes add work to this very tick (their first emission, their stores and
    // track fitted to their size: 30 us or so each), which the last tick's did not have. And
    // for at least a quarter period, so that under a flood, or when the work alone fills the
    // period, ingest still has a fifth of this thread or more. The rest waits in its queue, in
    // order, for the next tick.
    const auto start = std::chrono::steady_clock::now();
    const auto left = next_tick_ + period_ - start - last_tick_work_;
    const auto deadline = start + std::max(left / 2, period_ / 4);
    const double now = fleet_.time_s();
    taken_queued_at_.clear();
    observations_taken_ += sources_.drain(
        [&](const ingest::QueuedObservation& q, std::size_t source) {
            (void)tracker_.ingest(q.observation, source_info_[source], now);
            taken_queued_at_.push_back(q.queued_at);
        },
        [&] {
            // The log clock takes everything: what a tick takes must not depend on the machine.
            if (config_.log_clock) return false;
            if (std::chrono::steady_clock::now() < deadline) return false;
            ++ingest_budget_spent_;
            return true;
        });
}

void Pipeline::annotate(std::size_t i, stream::SnapshotVessel& v) const {
    const track::TrackedVessel* t = tracked_[i];
    if (t == nullptr) {
        v.name.clear();
        v.sources.clear();
        v.labels_revision = 0;
        v.position_is_antenna = false;
        return;
    }
    v.position_is_antenna = t->position_is_antenna;
    // Name and sources are copied only when they changed (each copy reads and writes
    // strings elsewhere in memory, for every vessel every tick otherwise).
    if (v.labels_revision != t->labels_revision) {
        v.name = t->name;
        v.sources = t->sources;
        v.labels_revision = t->labels_revision;
    }
    v.mmsi = t->mmsi;
    const model::Vessel& vessel = fleet_.vessels()[i]->vessel();
    if (v.has_position && t->has_position) {
        const track::GeoPose g = tracker_.geodetic(*t, vessel.pose());
        v.lat_deg = g.lat_deg;
        v.lon_deg = g.lon_deg;
        v.heading_deg = g.heading_true_deg;
    } else {
        v.has_position = false;
        v.heading_deg = track::Tracker::true_heading_deg(*t, vessel.pose().heading_rad);
    }
}

void Pipeline::tick() {
    const auto t0 = std::chrono::steady_clock::now();
    take_observations();
    const auto work_t0 = std::chrono::steady_clock::now();
    auto mark = work_t0;
    const auto phase_done = [&](TickPhase p) {
        const auto now = std::chrono::steady_clock::now();
        phase_seconds_[static_cast<std::size_t>(p)] +=
            std::chrono::duration<double>(now - mark).count();
        mark = now;
    };
    phase_seconds_[static_cast<std::size_t>(TickPhase::ingest)] +=
        std::chrono::duration<double>(work_t0 - t0).count();
    // The first half: poses move on and the tick's FleetStates go out at once, so that a new
    // heading reaches clients in about the time to take it, not after the tick's particles.
    fleet_.begin_step();
    sim_time_s_.store(fleet_.time_s(), std::memory_order_relaxed);
    if (fleet_.removed_vessels() != removed_seen_) {
        tracker_.prune();
        removed_seen_ = fleet_.removed_vessels();
    }
    // Gathering particles is the tick's largest cost after the model itself: only done for
    // what the clients that take this tick ask for (positions for full frames, launch states
    // for births, live sets for a births client that starts or lost ticks).
    const model::GeoFrame* frame = tracker_.frame();
    const bool fill = frame != nullptr && std::any_of(outputs_.begin(), outputs_.end(),
                                                      [](const auto& o) { return o->active(); });
    if (fill) {
        // No frame given: the plane's lat/lon are only near the origin exact; the tracker's
        // are exact everywhere.
        // The tracker's entry of each vessel, looked up again only when vessels came or went
        // (an entry stays where it is in memory until erased, which only happens with its
        // vessel's removal).
        if (fleet_.roster_revision() != tracked_revision_) {
            tracked_.clear();
            for (const auto& wv : fleet_.vessels()) {
                tracked_.push_back(tracker_.find(wv->vessel().key()));
            }
            tracked_revision_ = fleet_.roster_revision();
        }
        // With what the tracker knows, per vessel on the workers right after its pose moved
        // on (the tracker is only read), and each vessel's FleetState entry encoded there too.
        const stream::VesselAnnotator annotate = [this](std::size_t i, stream::SnapshotVessel& v) {
            this->annotate(i, v);
        };
        stream::begin_fleet_fill(fleet_, nullptr, snapshot_, /*fleet_parts=*/true);
        fleet_.move_poses(&workers_, [&](std::size_t i) {
            // The tracker's entry two ahead asked for in time, as the fleet asks for its vessels.
            if (i + 2 < tracked_.size() && tracked_[i + 2] != nullptr) {
                const auto* p = reinterpret_cast<const char*>(tracked_[i + 2]);
                for (std::size_t k = 0; k < sizeof(track::TrackedVessel); k += 64)
                    __builtin_prefetch(p + k);
            }
            stream::fill_fleet_vessel(fleet_, nullptr, snapshot_, i, annotate);
        });
        snapshot_.origin_lat_deg = frame->origin().lat_deg;
        snapshot_.origin_lon_deg = frame->origin().lon_deg;
    } else {
        fleet_.move_poses(&workers_);
        // No origin yet (or nobody connected): a tick of no vessels, which births clients get
        // as such, with nothing to build on from before.
        snapshot_.clear();
        snapshot_.has_fleet_parts = false;
        snapshot_.time_s = fleet_.time_s();
        snapshot_.tick = fleet_.tick_count();
        snapshot_.step_s = fleet_.clock().dt_s();
    }
    // Every output's FleetStates go out now; what they need of the second half, together (in
    // a member, whose encodings keep their memory from tick to tick).
    stream::SnapshotContent& content = content_;
    content.positions = false;
    content.births = false;
    content.live_sets = false;
    content.births_encodings.clear();
    content.live_set_every = 0;
    content.live_parts = false;
    for (const auto& o : outputs_) {
        const stream::SnapshotContent c = o->publish_fleet(snapshot_);
        content.positions = content.positions || c.positions;
        content.births = content.births || c.births;
        content.live_sets = content.live_sets || c.live_sets;
        content.live_parts = content.live_parts || c.live_parts;
        if (c.live_set_every != 0 &&
            (content.live_set_every == 0 || c.live_set_every < content.live_set_every)) {
            content.live_set_every = c.live_set_every;
        }
        for (const stream::ParticleEncoding& e : c.births_encodings) {
            if (std::find(content.births_encodings.begin(), content.births_encodings.end(), e) ==
                content.births_encodings.end()) {
                content.births_encodings.push_back(e);
            }
        }
    }
    // What the tick took is in the FleetStates just handed to the outputs (and written, to a
    // client that keeps up).
    if (!taken_queued_at_.empty()) {
        const auto published = std::chrono::steady_clock::now();
        for (const auto queued : taken_queued_at_) {
            latency_histogram_.add(std::chrono::duration<double>(published - queued).count());
        }
    }
    phase_done(TickPhase::fleet_state);
    // The second half: births and deaths, and each vessel's births gathered for the stream
    // right after it is born them, on the same worker; then the full frames.
    if (fill) {
        stream::WakesFill wakes{fleet_, snapshot_, content};
        fleet_.emit(&workers_, [&](std::size_t i) { wakes.vessel(i); });
        wakes.finish();
    } else {
        fleet_.emit(&workers_);
        snapshot_.has_births = content.births;
        snapshot_.has_live_sets = content.births && content.live_sets;
    }
    phase_done(TickPhase::emit);
    // Full frames: started at the tick they are of; a large one is gathered and put together
    // on the build's own thread, below the tick's priority, and sent by the first tick that
    // finds it whole, so that no tick is made long by it; a small one is made at once.
    // The outputs take turns: a build serves one output's requests.
    for (std::size_t k = 0; k < outputs_.size() && !frame_build_.active(); ++k) {
        const std::size_t o = (frame_output_ + 1 + k) % outputs_.size();
        std::vector<stream::FrameRequest> requests = outputs_[o]->take_frame_requests();
        if (requests.empty()) continue;
        frame_build_.start(fleet_, std::move(requests), fill);
        frame_output_ = o;
    }
    if (frame_build_.active() &&
        frame_build_.step(&workers_, std::chrono::steady_clock::duration::max())) {
        outputs_[frame_output_]->deliver_frames(frame_build_.requests(), frame_build_.results());
        ++frames_built_;
        frame_build_steps_ += frame_build_.steps_taken();
    }
    phase_done(TickPhase::gather);
    for (const auto& o : outputs_) o->publish_particles(snapshot_);
    phase_done(TickPhase::encode);
    const auto t1 = std::chrono::steady_clock::now();
    last_tick_work_ = t1 - work_t0;
    tick_histogram_.add(std::chrono::duration<double>(t1 - t0).count());
}

void Pipeline::schedule_summary() {
    log_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(config_.log_interval_s)));
    log_timer_.async_wait([this](const std::error_code& ec) {
        if (ec || stopping_) return;
        log_summary();
        schedule_summary();
    });
}

void Pipeline::log_summary() {
    sources_.log_summary();
    // A store with no room refuses births: the wake looks thinner or shorter than it should.
    // Said once per vessel (and per emitter), not every interval, and at most a few lines per
    // interval whatever the fleet: the rest wait for the next.
    constexpr int max_refusal_lines = 8;
    int lines = 0;
    std::erase_if(refusals_logged_,
                  [this](const std::string& key) { return fleet_.find(key.substr(2)) == nullptr; });
    for (const auto& wv : fleet_.vessels()) {
        for (int e = 0; e < model::emitter_count; ++e) {
            const auto emitter = static_cast<model::Emitter>(e);
            const model::ParticleStore& store = wv->store(emitter);
            if (store.refused() == 0 || lines == max_refusal_lines) continue;
            // "<emitter digit>:<vessel key>"
            std::string key = std::to_string(e) + ":" + wv->vessel().key();
            if (!refusals_logged_.insert(std::move(key)).second) continue;
            ++lines;
            spdlog::warn(
                "vessel {}: its {} store ({} particles at most) or the particle budget ({}) is "
                "full; {} births refused so far, its wake is thinner than it should be",
                wv->vessel().key(), model::emitter_name(emitter),
                store.max_chunks() * model::ParticlePool::chunk_particles,
                fleet_.pool().budget_particles(), store.refused());
        }
    }
}

void Pipeline::add_metrics(metrics::Registry& registry) const {
    sources_.add_metrics(registry);
    model::add_fleet_metrics(registry, fleet_);
    track::add_tracker_metrics(registry, tracker_);
    using metrics::Type;
    registry.family("wake_tick_threads", Type::gauge, "Threads the tick's per-vessel work runs on");
    registry.family("wake_tick_duration_seconds", Type::histogram,
                    "Time spent in one simulation tick");
    registry.family("wake_tick_start_delay_seconds", Type::histogram,
                    "How late each simulation tick began after its scheduled time");
    registry.family("wake_observation_to_stream_seconds", Type::histogram,
                    "From an observation's arrival (received, decoded and queued by its source) "
                    "to the FleetState of the tick that took it, handed to the stream");
    registry.family("wake_frames_built_total", Type::counter,
                    "Full frames built for frames clients, each over one tick or more");
    registry.family("wake_frame_build_ticks_total", Type::counter,
                    "Ticks the full frames took to build, summed (one each for a small frame)");
    registry.family("wake_tick_phase_seconds_total", Type::counter,
                    "Time the ticks spent in each of their phases: ingest (observations to the "
                    "tracker), fleet_state (poses moved on, FleetStates sent), emit (births and "
                    "deaths, and the births gathered for the stream), gather (full frames), "
                    "encode (putting the frames together and queueing them)");
    registry.family("wake_tick_observations_taken_total", Type::counter,
                    "Queued observations the ticks handed the tracker, all sources");
    registry.family("wake_tick_ingest_budget_spent_total", Type::counter,
                    "Ticks that stopped taking queued observations at their budget (as long as "
                    "the last tick's model and stream work, one period at least), leaving the "
                    "rest for the next");
    registry.family("wake_tick_overruns_total", Type::counter,
                    "Ticks that fell a whole period behind");
    registry.family("wake_ticks_skipped_total", Type::counter, "Ticks skipped after overruns");
    registry.add_collector([this](metrics::Samples& m) {
        m.add("wake_tick_threads", static_cast<double>(workers_.threads()));
        m.histogram("wake_tick_duration_seconds", tick_histogram_);
        m.histogram("wake_tick_start_delay_seconds", delay_histogram_);
        m.histogram("wake_observation_to_stream_seconds", latency_histogram_);
        m.add("wake_frames_built_total", static_cast<double>(frames_built_));
        m.add("wake_frame_build_ticks_total", static_cast<double>(frame_build_steps_));
        for (std::size_t p = 0; p < tick_phase_count; ++p) {
            m.add("wake_tick_phase_seconds_total", phase_seconds_[p],
                  std::string{"phase=\""} + tick_phase_name(static_cast<TickPhase>(p)) + "\"");
        }
        m.add("wake_tick_observations_taken_total", static_cast<double>(observations_taken_));
        m.add("wake_tick_ingest_budget_spent_total", static_cast<double>(ingest_budget_spent_));
        m.add("wake_tick_overruns_total", static_cast<double>(overruns_));
        m.add("wake_ticks_skipped_total", static_cast<double>(skipped_ticks_));
    });
    for (const auto& o : outputs_) o->add_metrics(registry);
}

}  // namespace wake::daemon
