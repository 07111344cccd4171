// waked's wiring; see daemon.hpp.
#include "daemon/daemon.hpp"

#include <pthread.h>
#include <sched.h>

#include <csignal>

#include <spdlog/spdlog.h>

#include "common/host_port.hpp"
#include "common/json_string.hpp"
#include "config/config_error.hpp"
#include "daemon/protobuf_log.hpp"
#include "daemon/service_notify.hpp"
#include "ingest/log_pacer.hpp"
#include "stream/births_encoder.hpp"
#include "stream/encoder.hpp"
#include "stream/stream_uri.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::daemon {

namespace {

std::optional<asio::ip::tcp::endpoint> tcp_endpoint(const std::string& uri, std::string& error) {
    // Both tcp:// and http:// carry HOST:PORT; the stream's parser reads either once the
    // scheme is swapped.
    std::string text = uri;
    if (text.rfind("http://", 0) == 0) text = "tcp://" + text.substr(7);
    const auto parsed = stream::parse_stream_uri(text, stream::UriRole::listen);
    if (!parsed) {
        error = uri + ": " + parsed.error().message;
        return std::nullopt;
    }
    return asio::ip::tcp::endpoint{parsed->addresses.front(), parsed->port};
}

/// `f(field, reason, count)` for each kind of field a source dropped at least once.
template <class F>
void for_each_field_drop(const ingest::SourceStats& s, F&& f) {
    for (std::size_t d = 0; d < codec::dropped_field_count; ++d) {
        for (std::size_t r = 0; r < codec::drop_reason_count; ++r) {
            const auto field = static_cast<codec::DroppedField>(d);
            const auto reason = static_cast<codec::DropReason>(r);
            const std::uint64_t n = s.fields_dropped[ingest::field_drop_index(field, reason)];
            if (n != 0) f(codec::dropped_field_name(field), codec::drop_reason_name(reason), n);
        }
    }
}

}  // namespace

Daemon::Daemon(asio::io_context& io, DaemonConfig config)
    : io_(io),
      config_(std::move(config)),
      classes_(config_.classes),
      fleet_(classes_, config_.seed, model::SimClock{config_.tick_hz}, config_.particle_budget,
             config_.births_budget_per_s),
      workers_(config_.threads),
      tracker_(fleet_, config_.origin, config_.tracker),
      tick_timer_(io),
      log_timer_(io),
      signals_(io, SIGINT, SIGTERM, SIGHUP),
      period_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(1.0 / config_.tick_hz))) {
    for (const SourceConfig& s : config_.sources) {
        const std::size_t index = source_info_.size();
        source_info_.push_back({s.uri, s.priority, s.own_key, s.own_class});
        receive_threads_.push_back(
            std::make_unique<ingest::ReceiveThread>("waked-rx" + std::to_string(index)));
        queues_.push_back(
            std::make_unique<ingest::ObservationQueue>(config_.source_queue_limit, arrivals_));
        queue_order_.push_back(queues_.back().get());
        // On the receive thread: the queue counts what does not fit, so the result is not
        // needed here.
        sources_.push_back(s.kind->make(
            s.uri, *s.options,
            {receive_threads_.back()->executor(),
             [queue = queues_.back().get()](codec::Observation&& obs, double) {
                 (void)queue->push(std::move(obs));
             },
             [this] { return sim_time_s_.load(std::memory_order_relaxed); }, config_.log_clock}));
    }
    rejects_logged_.assign(sources_.size(), 0);
    not_decoded_logged_.assign(sources_.size(), 0);
    clock_jumps_logged_.assign(sources_.size(), 0);
    fields_dropped_logged_.assign(sources_.size(), 0);
    queue_drops_logged_.assign(sources_.size(), 0);
}

Daemon::~Daemon() {
    stop_receiving();
}

bool Daemon::start(std::string& error) {
    const auto stream_ep = tcp_endpoint(config_.stream, error);
    if (!stream_ep) return false;
    stream_ = std::make_unique<stream::StreamServer>(
        // The limits' defaults are documented in stream_server.hpp and docs/daemon.md.
        io_.get_executor(), *stream_ep, config_.stream_options,
        [](stream::LogLevel level, std::string_view line) {
            if (level == stream::LogLevel::warn) {
                spdlog::warn("stream: {}", line);
            } else if (level == stream::LogLevel::info) {
                spdlog::info("stream: {}", line);
            } else {
                spdlog::debug("stream: {}", line);
            }
        });
    stream_->set_deferred_frames(true);
    if (const std::error_code ec = stream_->start()) {
        error = "stream " + config_.stream + ": cannot listen: " + ec.message();
        return false;
    }
    if (!config_.metrics.empty()) {
        const auto metrics_ep = tcp_endpoint(config_.metrics, error);
        if (!metrics_ep) return false;
        metrics_ = std::make_unique<MetricsServer>(
            io_.get_executor(), *metrics_ep, [this] { return metrics_text(); },
            config_.metrics_options,
            [](stream::LogLevel level, std::string_view line) {
                if (level == stream::LogLevel::warn) {
                    spdlog::warn("{}", line);
                } else {
                    spdlog::info("{}", line);
                }
            });
        if (const std::error_code ec = metrics_->start()) {
            error = "metrics " + config_.metrics + ": cannot listen: " + ec.message();
            return false;
        }
    }
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (const std::error_code ec = sources_[i]->start()) {
            error = "source " + sources_[i]->name() + ": cannot open: " + ec.message();
            return false;
        }
        // Vessels and metrics name a source by where it really listens (an ephemeral port is
        // only known now).
        source_info_[i].name = sources_[i]->bound_uri();
    }
    if (config_.log_clock) {
        for (const auto& src : sources_) {
            if (!src->steppable()) {
                error = "clock = \"log\": source " + src->name() +
                        " is not a log (the log clock needs every source a candump: or file: log)";
                return false;
            }
        }
    }
    // Only once every socket is open: a start-up error leaves no thread to join but the
    // destructor's.
    for (const auto& t : receive_threads_) t->start();
    await_signal();
    if (config_.log_clock) {
        asio::post(io_, [this] { step_log_clock(); });
    } else {
        next_tick_ = std::chrono::steady_clock::now() + period_;
        schedule_tick();
    }
    log_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(config_.log_interval_s)));
    log_timer_.async_wait([this](const std::error_code& ec) {
        if (!ec && !stopping_) log_summaries();
    });
    return true;
}

std::string Daemon::ready_line() const {
    std::string line = "waked ready stream=tcp://";
    const auto ep = stream_->local_endpoint();
    line += common::host_port(ep.address().to_string(), ep.port());
    line += " sources=";
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        line += (i ? "," : "") + sources_[i]->bound_uri();
    }
    if (metrics_) {
        const auto m = metrics_->local_endpoint();
        line += " metrics=http://" + common::host_port(m.address().to_string(), m.port());
    }
    return line;
}

void Daemon::stop() {
    if (stopping_) return;
    notify_stopping();
    // Handlers that had already completed when their timer or signal set was cancelled below
    // still run, with success: each checks stopping_ before it re-arms anything.
    stopping_ = true;
    std::error_code ignored;
    tick_timer_.cancel();
    log_timer_.cancel();
    signals_.cancel(ignored);
    stop_receiving();
    if (stream_) stream_->stop();
    if (metrics_) metrics_->stop();
}

void Daemon::stop_receiving() noexcept {
    // Each thread first (a datagram being decoded is finished; a blocking request is cut
    // short), then its socket, from here.
    for (const auto& s : sources_) s->interrupt();
    for (const auto& t : receive_threads_) t->stop();
    for (const auto& s : sources_) s->stop();
}

void Daemon::await_signal() {
    signals_.async_wait([this](const std::error_code& ec, int signo) {
        // A wait that completed before stop() cancelled it may run after: it must not wait
        // again, or io.run() would never return.
        if (ec || stopping_) return;
        if (signo == SIGHUP) {
            reload();
            await_signal();
            return;
        }
        spdlog::info("signal {}: stopping", signo);
        stop();
    });
}

void Daemon::reload() {
    // RELOADING=1 … READY=1 whatever comes of it: a reload that fails keeps the running
    // configuration, so the service is as ready after it as before.
    notify_reloading();
    notify_ready(ready_line() + "; SIGHUP: " + reload_configuration());
}

std::string Daemon::reload_configuration() {
    if (config_.file.empty()) {
        ++reload_failures_[0];
        spdlog::warn("SIGHUP: no configuration file to reload");
        return "no configuration file to reload";
    }
    try {
        SetupResult<DaemonConfig> loaded = load_daemon_config(config_.file);
        if (!loaded) {
            const SetupError& e = loaded.error();
            ++reload_failures_[1 + static_cast<std::size_t>(e.kind)];
            spdlog::error("SIGHUP: {} (keeping the running configuration)", e.message);
            return "reload failed, running configuration kept: " + e.message;
        }
        DaemonConfig& fresh = *loaded;
        // Emitter parameters change in place, class by class: the fleet's vessels point at
        // them. A class the file adds only takes effect at the next start.
        for (model::VesselClass& c : classes_) {
            for (const model::VesselClass& f : fresh.classes) {
                if (f.name == c.name) c = f;
            }
        }
        for (const auto& wv : fleet_.vessels()) {
            wv->vessel().set_class(wv->vessel().vessel_class());  // recompute the geometry
        }
        tracker_.reconfigure(fresh.tracker);
        ++reloads_;
        spdlog::info("SIGHUP: reloaded {} ({} classes, {} known vessels)", config_.file,
                     classes_.size(), fresh.tracker.known.size());
        return "reloaded " + config_.file;
    } catch (const std::exception& e) {
        // Anything else a reader may throw (memory, a library's own error): the reload fails
        // as a file that does not load, and never leaves the signal's handler.
        ++reload_failures_[1 + static_cast<std::size_t>(SetupError::Kind::invalid)];
        spdlog::error("SIGHUP: {}: {} (keeping the running configuration)", config_.file, e.what());
        return "reload failed, running configuration kept: " + config_.file + ": " + e.what();
    }
}

void Daemon::schedule_tick() {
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

void Daemon::set_scheduling() {
    scheduling_set_ = true;
    if (config_.realtime_priority <= 0) return;
    // On the tick's own thread (the io_context's, which is not the main one under --view), then
    // the workers and the receive threads. The full frames' thread keeps its nice 10 below them.
    sched_param param{};
    param.sched_priority = config_.realtime_priority;
    std::vector<pthread_t> threads{pthread_self()};
    for (const auto h : workers_.native_handles()) threads.push_back(h);
    for (const auto& t : receive_threads_) threads.push_back(t->native_handle());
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
        config_.realtime_priority, threads.size() - 1 - receive_threads_.size(),
        receive_threads_.size());
}

void Daemon::step_log_clock() {
    if (stopping_) return;
    // This tick takes what the logs hold up to the time it steps to.
    const double until = fleet_.time_s() + fleet_.clock().dt_s();
    bool more = false;
    for (const auto& src : sources_) more = src->advance_to(until) || more;
    tick();
    const std::uint64_t n = fleet_.tick_count();
    if (!more) {
        if (config_.report_every_ticks > 0) report_particles();
        spdlog::info("log clock: every log played to its end at tick {} ({:.3f} s): stopping", n,
                     fleet_.time_s());
        log_summaries();
        stop();
        return;
    }
    if (config_.report_every_ticks > 0 && n % config_.report_every_ticks == 0) report_particles();
    // The next tick after whatever else waits on this thread (the stream, the metrics).
    asio::post(io_, [this] { step_log_clock(); });
}

void Daemon::report_particles() {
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

void Daemon::take_observations() {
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
    observations_taken_ += ingest::drain_in_order(
        queue_order_, ingest::next_sequence(arrivals_),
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

void Daemon::tick() {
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
    const bool fill =
        frame != nullptr && (stream_->client_count() > 0 || tick_listener_ != nullptr);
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
        const stream::VesselAnnotator annotate = [&](std::size_t i, stream::SnapshotVessel& v) {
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
    stream::SnapshotContent content = stream_->publish_fleet(snapshot_);
    // What the tick took is in the FleetStates just handed to the stream (and written, to a
    // client that keeps up).
    if (!taken_queued_at_.empty()) {
        const auto published = std::chrono::steady_clock::now();
        for (const auto queued : taken_queued_at_) {
            latency_histogram_.add(std::chrono::duration<double>(published - queued).count());
        }
    }
    // The daemon's own view takes births every tick, and live sets when it starts or lost some.
    const bool to_listener = fill && tick_listener_ != nullptr;
    const bool listener_live_set = to_listener && tick_listener_->wants_live_set();
    if (to_listener) {
        content.births = true;
        content.live_sets = content.live_sets || listener_live_set;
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
    if (!frame_build_.active()) {
        std::vector<stream::FrameRequest> requests = stream_->take_frame_requests();
        if (!requests.empty()) frame_build_.start(fleet_, std::move(requests), fill);
    }
    if (frame_build_.active() &&
        frame_build_.step(&workers_, std::chrono::steady_clock::duration::max())) {
        stream_->deliver_frames(frame_build_.requests(), frame_build_.results());
        ++frames_built_;
        frame_build_steps_ += frame_build_.steps_taken();
    }
    phase_done(TickPhase::gather);
    stream_->publish_particles(snapshot_);
    if (to_listener) {
        v1::ServerMessage fleet;
        v1::ServerMessage births;
        stream::encode_fleet_state(snapshot_, {}, *fleet.mutable_fleet());
        stream::encode_births_frame(snapshot_, {}, {stream::Encoding::float32, 0.0F},
                                    listener_live_set, *births.mutable_births());
        tick_listener_->on_tick(fleet, births);
    }
    phase_done(TickPhase::encode);
    const auto t1 = std::chrono::steady_clock::now();
    last_tick_work_ = t1 - work_t0;
    tick_histogram_.add(std::chrono::duration<double>(t1 - t0).count());
}

void Daemon::log_summaries() {
    // A source's state when it changed (a log at its end, a bus gone and back), with why.
    states_logged_.resize(sources_.size(), {ingest::SourceState::live, {}});
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        std::pair<ingest::SourceState, std::string> now{sources_[i]->state(),
                                                        sources_[i]->state_reason()};
        if (now == states_logged_[i]) continue;
        const std::string why = now.second.empty() ? "" : ": " + now.second;
        if (now.first == ingest::SourceState::failed) {
            spdlog::error("{}: {}{}", source_info_[i].name, ingest::source_state_name(now.first),
                          why);
        } else {
            spdlog::info("{}: {}{}", source_info_[i].name, ingest::source_state_name(now.first),
                         why);
        }
        states_logged_[i] = std::move(now);
    }
    // One line per source that rejected something since the last summary, never one per
    // datagram.
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        const ingest::SourceStats s = sources_[i]->stats();
        const std::uint64_t rejected = s.rejected();
        if (rejected == rejects_logged_[i]) continue;
        std::string reasons;
        for (std::size_t r = 0; r < s.rejects.size(); ++r) {
            if (s.rejects[r] == 0) continue;
            reasons += (reasons.empty() ? "" : ", ") +
                       std::string{codec::error_name(static_cast<codec::Error>(r))} + "=" +
                       std::to_string(s.rejects[r]);
        }
        // What a feed carries that waked does not decode (a bus's other PGNs, AIS types or
        // sentences of no use to a wake) is traffic, not a fault: said at info. Anything else
        // that is new is a warning.
        const auto not_decoded = [](const ingest::SourceStats& st) {
            return st.rejects[static_cast<std::size_t>(codec::Error::unsupported_pgn)] +
                   st.rejects[static_cast<std::size_t>(codec::Error::unknown_sentence)] +
                   st.rejects[static_cast<std::size_t>(codec::Error::unsupported_type)];
        };
        const bool only_traffic =
            rejected - rejects_logged_[i] == not_decoded(s) - not_decoded_logged_[i];
        spdlog::log(only_traffic ? spdlog::level::info : spdlog::level::warn,
                    "{}: {} rejected since start ({} new): {}", source_info_[i].name, rejected,
                    rejected - rejects_logged_[i], reasons);
        rejects_logged_[i] = rejected;
        not_decoded_logged_[i] = not_decoded(s);
    }
    // A log whose stamps jumped (ingest/log_pacer.hpp) plays on as if no time had passed: its
    // timing is not the recording's there, which is worth a warning, once per summary.
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        const auto c = sources_[i]->stats().log_clock;
        if (!c || c->jumps_forward + c->jumps_backward == clock_jumps_logged_[i]) continue;
        const std::uint64_t jumps = c->jumps_forward + c->jumps_backward;
        spdlog::warn(
            "{}: {} log clock jump{} since start ({} new; forward={}, backward={}): stamps more "
            "than {:.0f} s from the one before, played as if no time had passed",
            source_info_[i].name, jumps, jumps == 1 ? "" : "s", jumps - clock_jumps_logged_[i],
            c->jumps_forward, c->jumps_backward, ingest::LogTimeline::max_jump_s);
        clock_jumps_logged_[i] = jumps;
    }
    // Fields dropped while their sentence was kept (a receiver that writes 999.9 for an
    // unknown variation does so in every RMC): at info, one line per source and interval.
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        const ingest::SourceStats s = sources_[i]->stats();
        std::uint64_t dropped = 0;
        std::string fields;
        for_each_field_drop(s,
                            [&](std::string_view field, std::string_view reason, std::uint64_t n) {
                                dropped += n;
                                fields += (fields.empty() ? "" : ", ") + std::string{field} + "/" +
                                          std::string{reason} + "=" + std::to_string(n);
                            });
        if (dropped == fields_dropped_logged_[i]) continue;
        spdlog::info("{}: {} fields dropped since start ({} new), their sentences kept: {}",
                     source_info_[i].name, dropped, dropped - fields_dropped_logged_[i], fields);
        fields_dropped_logged_[i] = dropped;
    }
    // Likewise for observations the tick could not take in time.
    for (std::size_t i = 0; i < queues_.size(); ++i) {
        const std::uint64_t dropped = queues_[i]->drops();
        if (dropped == queue_drops_logged_[i]) continue;
        spdlog::warn(
            "{}: {} observations dropped since start ({} new): {} were waiting for the tick "
            "(source_queue_limit)",
            source_info_[i].name, dropped, dropped - queue_drops_logged_[i], queues_[i]->limit());
        queue_drops_logged_[i] = dropped;
    }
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
    log_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(config_.log_interval_s)));
    log_timer_.async_wait([this](const std::error_code& ec) {
        if (!ec && !stopping_) log_summaries();
    });
}

std::string Daemon::metrics_text() const {
    MetricsText m;
    // Sources are labelled with the URI they are bound to (the port a udp://…:0 got).
    std::vector<std::string> label;
    for (const track::SourceInfo& info : source_info_) {
        label.push_back("source=\"" + MetricsText::escape(info.name) + "\"");
    }
    // Each source's state, then one copy of its counters, so that the families agree with one
    // another (a source counts on its own thread meanwhile; ingest/source.hpp): a source counts
    // a reconnect before it goes live, so a state read first is never ahead of the counters.
    std::vector<std::pair<ingest::SourceState, std::string>> states;
    for (const auto& s : sources_) states.emplace_back(s->state(), s->state_reason());
    std::vector<ingest::SourceStats> stats;
    for (const auto& s : sources_) stats.push_back(s->stats());
    const auto per_source = [&](const std::string& name, const char* type, const char* help,
                                auto value) {
        m.family(name, type, help);
        for (std::size_t i = 0; i < sources_.size(); ++i) {
            m.sample(name, static_cast<double>(value(i)), label[i]);
        }
    };
    per_source("wake_datagrams_total", "counter", "UDP datagrams received, per source",
               [&](std::size_t i) { return stats[i].datagrams; });
    per_source("wake_source_bytes_total", "counter", "Bytes received, per source",
               [&](std::size_t i) { return stats[i].bytes; });
    per_source("wake_source_receive_errors_total", "counter", "Socket receive errors, per source",
               [&](std::size_t i) { return stats[i].receive_errors; });
    per_source("wake_source_reconnects_total", "counter",
               "Times a source came back after its device or socket went away",
               [&](std::size_t i) { return stats[i].reconnects; });
    per_source("wake_source_up", "gauge", "1 while a source is live, else 0",
               [&](std::size_t i) { return states[i].first == ingest::SourceState::live; });
    m.family("wake_source_state", "gauge",
             "A source's state (stopped, live, reconnecting, failed): 1 on the current one, "
             "with the reason when reconnecting or failed");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        const auto& [now, reason] = states[i];
        for (std::size_t k = 0; k < ingest::source_state_count; ++k) {
            const auto st = static_cast<ingest::SourceState>(k);
            std::string labels = label[i] + ",state=\"" + ingest::source_state_name(st) + "\"";
            if (st == now && !reason.empty()) {
                labels += ",reason=\"" + MetricsText::escape(reason) + "\"";
            }
            m.sample("wake_source_state", st == now ? 1.0 : 0.0, labels);
        }
    }
    per_source("wake_source_kernel_drops_total", "counter",
               "Datagrams the kernel dropped with the receive queue full (SO_RXQ_OVFL)",
               [&](std::size_t i) { return stats[i].kernel_drops; });
    per_source("wake_lines_total", "counter",
               "Sentences and records received; each is decoded, rejected or buffered",
               [&](std::size_t i) { return stats[i].lines; });
    per_source("wake_ais_fragments_buffered_total", "counter",
               "AIS fragments held until their message is whole",
               [&](std::size_t i) { return stats[i].fragments_buffered; });
    per_source("wake_n2k_fast_packet_frames_buffered_total", "counter",
               "NMEA 2000 fast-packet frames held until their packet is whole",
               [&](std::size_t i) { return stats[i].fast_packet_frames_buffered; });
    per_source("wake_source_queue_depth", "gauge",
               "Decoded observations waiting for the next tick, per source",
               [&](std::size_t i) { return queues_[i]->depth(); });
    per_source("wake_source_queue_drops_total", "counter",
               "Decoded observations dropped with source_queue_limit waiting for the tick",
               [&](std::size_t i) { return queues_[i]->drops(); });
    per_source("wake_source_thread_exceptions_total", "counter",
               "Exceptions that reached a receive thread's loop (a bug), per source",
               [&](std::size_t i) { return receive_threads_[i]->handler_exceptions(); });
    // Modbus masters only: each family lists the sources that poll.
    const auto per_modbus = [&](const std::string& name, const char* help, auto value) {
        m.family(name, "counter", help);
        for (std::size_t i = 0; i < sources_.size(); ++i) {
            if (stats[i].modbus) {
                m.sample(name, static_cast<double>(value(*stats[i].modbus)), label[i]);
            }
        }
    };
    using ingest::ModbusStats;
    per_modbus("wake_modbus_polls_total", "Rounds of a register map's reads, per Modbus source",
               [](const ModbusStats& s) { return s.polls; });
    per_modbus("wake_modbus_requests_total", "Read requests sent, retries included",
               [](const ModbusStats& s) { return s.requests; });
    per_modbus("wake_modbus_responses_total", "Read requests answered with data",
               [](const ModbusStats& s) { return s.responses; });
    per_modbus("wake_modbus_timeouts_total", "Read requests unanswered within the timeout",
               [](const ModbusStats& s) { return s.timeouts; });
    per_modbus("wake_modbus_crc_errors_total", "RTU answers whose CRC was wrong",
               [](const ModbusStats& s) { return s.crc_errors; });
    per_modbus("wake_modbus_link_errors_total", "Requests the connection or line failed under",
               [](const ModbusStats& s) { return s.link_errors; });
    per_modbus("wake_modbus_response_seconds_sum",
               "Round trips of the answered requests, summed (seconds)",
               [](const ModbusStats& s) { return static_cast<double>(s.response_ns_sum) / 1e9; });
    m.family("wake_modbus_bad_responses_total", "counter",
             "Answers not to the request sent, never applied, per Modbus source and reason");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (!stats[i].modbus) continue;
        for (std::size_t r = 0; r < codec::modbus::mismatch_count; ++r) {
            const auto why = static_cast<codec::modbus::Mismatch>(r);
            m.sample(
                "wake_modbus_bad_responses_total",
                static_cast<double>(stats[i].modbus->bad_responses[r]),
                label[i] + ",reason=\"" + std::string{codec::modbus::mismatch_name(why)} + "\"");
        }
    }
    // Only the codes a slave sent: at most 256 labels a source, whatever it sends.
    m.family("wake_modbus_exceptions_total", "counter",
             "Exception answers, per Modbus source and exception code as sent (0..255)");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (!stats[i].modbus) continue;
        for (std::size_t c = 0; c < stats[i].modbus->exceptions.size(); ++c) {
            if (stats[i].modbus->exceptions[c] == 0) continue;
            m.sample("wake_modbus_exceptions_total",
                     static_cast<double>(stats[i].modbus->exceptions[c]),
                     label[i] + ",code=\"" + std::to_string(c) + "\"");
        }
    }
    // Logs only (candump:, file:).
    m.family("wake_log_clock_jumps_total", "counter",
             "A log's stamps more than an hour from the one before, per log source and "
             "direction (forward, backward): played as if no time had passed");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (!stats[i].log_clock) continue;
        m.sample("wake_log_clock_jumps_total",
                 static_cast<double>(stats[i].log_clock->jumps_forward),
                 label[i] + ",direction=\"forward\"");
        m.sample("wake_log_clock_jumps_total",
                 static_cast<double>(stats[i].log_clock->jumps_backward),
                 label[i] + ",direction=\"backward\"");
    }
    m.family("wake_ais_reassembly_drops_total", "counter",
             "Multi-sentence AIS messages dropped unfinished, per source and reason");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        const codec::ais::AssemblerStats a = sources_[i]->ais_stats();
        m.sample("wake_ais_reassembly_drops_total", static_cast<double>(a.timed_out),
                 label[i] + ",reason=\"timed_out\"");
        m.sample("wake_ais_reassembly_drops_total", static_cast<double>(a.evicted),
                 label[i] + ",reason=\"evicted\"");
        m.sample("wake_ais_reassembly_drops_total", static_cast<double>(a.abandoned),
                 label[i] + ",reason=\"abandoned\"");
    }
    // Sources that have seen fast packets only (a CAN bus or a candump log): the others never
    // will, and a UDP source's zeros would only hide the families' real samples.
    const auto has_fast_packets = [&](std::size_t i) {
        const codec::n2k::FastPacketStats& f = stats[i].fast_packets;
        return stats[i].fast_packet_frames_buffered != 0 || f.completed != 0 || f.lost() != 0 ||
               f.dropped_for(codec::n2k::FastPacketDrop::too_long) != 0;
    };
    m.family("wake_n2k_fast_packet_drops_total", "counter",
             "NMEA 2000 fast packets dropped unfinished, per source and reason");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (!has_fast_packets(i)) continue;
        for (std::size_t r = 0; r < codec::n2k::fast_packet_drop_count; ++r) {
            m.sample("wake_n2k_fast_packet_drops_total",
                     static_cast<double>(stats[i].fast_packets.dropped[r]),
                     label[i] + ",reason=\"" +
                         std::string{codec::n2k::fast_packet_drop_name(
                             static_cast<codec::n2k::FastPacketDrop>(r))} +
                         "\"");
        }
    }
    m.family("wake_n2k_fast_packets_late_total", "counter",
             "NMEA 2000 fast packets put together with a gap of over 1 s between two frames");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (!has_fast_packets(i)) continue;
        m.sample("wake_n2k_fast_packets_late_total",
                 static_cast<double>(stats[i].fast_packets.late), label[i]);
    }
    m.family("wake_sentences_total", "counter",
             "Decoded sentences and messages, per source and kind");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        for (const auto& [kind, n] : stats[i].by_sentence) {
            m.sample("wake_sentences_total", static_cast<double>(n),
                     label[i] + ",sentence=\"" + MetricsText::escape(kind) + "\"");
        }
    }
    m.family("wake_rejects_total", "counter", "Rejected input, per source and reason");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        const ingest::SourceStats& st = stats[i];
        for (std::size_t r = 0; r < st.rejects.size(); ++r) {
            if (st.rejects[r] == 0) continue;
            m.sample("wake_rejects_total", static_cast<double>(st.rejects[r]),
                     label[i] + ",reason=\"" +
                         std::string{codec::error_name(static_cast<codec::Error>(r))} + "\"");
        }
    }
    for (std::size_t r = 0; r < track::reject_reason_count; ++r) {
        if (tracker_.rejects()[r] == 0) continue;
        m.sample("wake_rejects_total", static_cast<double>(tracker_.rejects()[r]),
                 "source=\"tracker\",reason=\"" +
                     std::string{track::reject_reason_name(static_cast<track::RejectReason>(r))} +
                     "\"");
    }
    m.family("wake_fields_dropped_total", "counter",
             "Fields dropped as out of range or a sentinel while the rest of their sentence or "
             "message was kept, per source, field and reason");
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        for_each_field_drop(stats[i],
                            [&](std::string_view field, std::string_view reason, std::uint64_t n) {
                                m.sample("wake_fields_dropped_total", static_cast<double>(n),
                                         label[i] + ",field=\"" + std::string{field} +
                                             "\",reason=\"" + std::string{reason} + "\"");
                            });
    }
    // The tracker's own: values no vessel has (120 kn, a heading of 400°) that reached it.
    for (std::size_t f = 0; f < codec::dropped_field_count; ++f) {
        if (tracker_.field_drops()[f] == 0) continue;
        m.sample("wake_fields_dropped_total", static_cast<double>(tracker_.field_drops()[f]),
                 "source=\"tracker\",field=\"" +
                     std::string{codec::dropped_field_name(static_cast<codec::DroppedField>(f))} +
                     "\",reason=\"out_of_range\"");
    }
    m.family("wake_vessels", "gauge", "Vessels tracked");
    m.sample("wake_vessels", static_cast<double>(fleet_.vessels().size()));
    m.family("wake_vessels_beyond_radius", "gauge",
             "Vessels farther from the origin than world_radius_km: tracked, not emitting");
    m.sample("wake_vessels_beyond_radius", static_cast<double>(tracker_.beyond_radius()));
    m.family("wake_vessel_evictions_total", "counter",
             "Vessels evicted to stay within max_vessels");
    m.sample("wake_vessel_evictions_total", static_cast<double>(tracker_.evictions()));
    m.family("wake_live_particles", "gauge", "Live particles, per emitter");
    std::uint64_t live[model::emitter_count] = {};
    for (const auto& wv : fleet_.vessels()) {
        for (int e = 0; e < model::emitter_count; ++e) {
            live[e] += wv->store(static_cast<model::Emitter>(e)).live();
        }
    }
    // A sample per emitter, labelled with its name.
    const auto per_emitter = [&](const char* name, auto value) {
        for (int e = 0; e < model::emitter_count; ++e) {
            const auto emitter = static_cast<model::Emitter>(e);
            m.sample(name, static_cast<double>(value(emitter)),
                     std::string{"emitter=\""} + model::emitter_name(emitter) + "\"");
        }
    };
    per_emitter("wake_live_particles", [&](model::Emitter e) { return live[static_cast<int>(e)]; });
    m.family("wake_births_total", "counter", "Particles born, per emitter");
    per_emitter("wake_births_total", [&](model::Emitter e) { return fleet_.spawned(e); });
    m.family("wake_births_refused_total", "counter",
             "Particle births refused because a store or the particle budget had no room");
    per_emitter("wake_births_refused_total", [&](model::Emitter e) { return fleet_.refused(e); });
    m.family("wake_births_thinned_total", "counter",
             "Particle births left out by level of detail to keep within the budget");
    m.sample("wake_births_thinned_total", static_cast<double>(fleet_.thinned()));
    m.family("wake_tick_threads", "gauge", "Threads the tick's per-vessel work runs on");
    m.sample("wake_tick_threads", static_cast<double>(workers_.threads()));
    m.family("wake_births_budget_per_second", "gauge", "Particle births per second at most");
    m.sample("wake_births_budget_per_second", fleet_.births_budget_per_s());
    m.family("wake_particle_budget", "gauge", "Particle slots the fleet may use (particle_budget)");
    m.sample("wake_particle_budget", static_cast<double>(fleet_.pool().budget_particles()));
    m.family("wake_particle_slots_in_use", "gauge",
             "Particle slots held by the vessels' stores (whole chunks of 256)");
    m.sample("wake_particle_slots_in_use", static_cast<double>(fleet_.slots_in_use()));
    // The most thinned vessels, at most 16 lines whatever the fleet.
    m.family("wake_vessel_births_thinned_total", "counter",
             "Births left out by level of detail, for the 16 most thinned vessels");
    {
        std::vector<std::pair<std::uint64_t, const model::WakeVessel*>> thinned;
        for (const auto& wv : fleet_.vessels()) {
            if (wv->thinned() > 0) thinned.emplace_back(wv->thinned(), wv.get());
        }
        const std::size_t top = std::min<std::size_t>(thinned.size(), 16);
        std::partial_sort(
            thinned.begin(), thinned.begin() + static_cast<std::ptrdiff_t>(top), thinned.end(),
            [](const auto& x, const auto& y) {
                return x.first > y.first ||
                       (x.first == y.first && x.second->vessel().key() < y.second->vessel().key());
            });
        for (std::size_t i = 0; i < top; ++i) {
            m.sample("wake_vessel_births_thinned_total", static_cast<double>(thinned[i].first),
                     "vessel=\"" + MetricsText::escape(thinned[i].second->vessel().key()) + "\"");
        }
    }
    const auto histogram = [&](const std::string& name, const char* help,
                               std::span<const double> bounds, const auto& h) {
        const std::span<const std::uint64_t> counts = h.counts;
        m.family(name, "histogram", help);
        std::uint64_t cumulative = 0;
        for (std::size_t b = 0; b < bounds.size(); ++b) {
            cumulative += counts[b];
            char le[32];
            std::snprintf(le, sizeof le, "%g", bounds[b]);
            m.sample(name + "_bucket", static_cast<double>(cumulative),
                     std::string{"le=\""} + le + "\"");
        }
        cumulative += counts.back();
        m.sample(name + "_bucket", static_cast<double>(cumulative), "le=\"+Inf\"");
        m.sample(name + "_sum", h.sum);
        m.sample(name + "_count", static_cast<double>(cumulative));
    };
    histogram("wake_tick_duration_seconds", "Time spent in one simulation tick", tick_buckets_s,
              tick_histogram_);
    histogram("wake_tick_start_delay_seconds",
              "How late each simulation tick began after its scheduled time", tick_buckets_s,
              delay_histogram_);
    histogram("wake_observation_to_stream_seconds",
              "From an observation's arrival (received, decoded and queued by its source) to the "
              "FleetState of the tick that took it, handed to the stream",
              latency_buckets_s, latency_histogram_);
    m.family("wake_frames_built_total", "counter",
             "Full frames built for frames clients, each over one tick or more");
    m.sample("wake_frames_built_total", static_cast<double>(frames_built_));
    m.family("wake_frame_build_ticks_total", "counter",
             "Ticks the full frames took to build, summed (one each for a small frame)");
    m.sample("wake_frame_build_ticks_total", static_cast<double>(frame_build_steps_));
    m.family("wake_tick_phase_seconds_total", "counter",
             "Time the ticks spent in each of their phases: ingest (observations to the tracker), "
             "fleet_state (poses moved on, FleetStates sent), emit (births and deaths, and the "
             "births gathered for the stream), gather (full frames), encode (putting the "
             "frames together and queueing them)");
    for (std::size_t p = 0; p < tick_phase_count; ++p) {
        m.sample("wake_tick_phase_seconds_total", phase_seconds_[p],
                 std::string{"phase=\""} + tick_phase_name(static_cast<TickPhase>(p)) + "\"");
    }
    m.family("wake_tick_observations_taken_total", "counter",
             "Queued observations the ticks handed the tracker, all sources");
    m.sample("wake_tick_observations_taken_total", static_cast<double>(observations_taken_));
    m.family("wake_tick_ingest_budget_spent_total", "counter",
             "Ticks that stopped taking queued observations at their budget (as long as the last "
             "tick's model and stream work, one period at least), leaving the rest for the next");
    m.sample("wake_tick_ingest_budget_spent_total", static_cast<double>(ingest_budget_spent_));
    m.family("wake_tick_overruns_total", "counter", "Ticks that fell a whole period behind");
    m.sample("wake_tick_overruns_total", static_cast<double>(overruns_));
    m.family("wake_ticks_skipped_total", "counter", "Ticks skipped after overruns");
    m.sample("wake_ticks_skipped_total", static_cast<double>(skipped_ticks_));
    m.family("wake_stream_frames_total", "counter", "Stream frames per client and outcome");
    if (stream_) {
        for (const stream::ClientStats& c : stream_->client_stats()) {
            const std::string client = "client=\"" + std::to_string(c.id) + "\",peer=\"" +
                                       MetricsText::escape(c.peer) + "\"";
            m.sample("wake_stream_frames_total", static_cast<double>(c.frames_sent),
                     client + ",outcome=\"sent\"");
            m.sample("wake_stream_frames_total", static_cast<double>(c.frames_dropped),
                     client + ",outcome=\"dropped\"");
        }
        const stream::StreamServerStats st = stream_->stats();
        m.family("wake_stream_clients", "gauge", "Stream clients connected");
        m.sample("wake_stream_clients", static_cast<double>(st.clients_connected));
        m.family("wake_stream_frames_dropped_total", "counter",
                 "Frames dropped for slow clients, all clients");
        m.sample("wake_stream_frames_dropped_total", static_cast<double>(st.frames_dropped));
        m.family("wake_stream_bytes_total", "counter", "Stream bytes written, all clients");
        m.sample("wake_stream_bytes_total", static_cast<double>(st.bytes_sent));
        m.family("wake_stream_live_sets_total", "counter",
                 "Live-set snapshots queued for births clients (subscribing, or after lost ticks)");
        m.sample("wake_stream_live_sets_total", static_cast<double>(st.live_sets_sent));
        m.family("wake_stream_resubscribes_total", "counter",
                 "Subscribes on connections already subscribed, by outcome (births changes "
                 "deferred to stream_resubscribe_interval_s)");
        for (std::size_t o = 0; o < stream::resubscribe_outcome_count; ++o) {
            m.sample(
                "wake_stream_resubscribes_total", static_cast<double>(st.resubscribes[o]),
                std::string{"outcome=\""} +
                    stream::resubscribe_outcome_name(static_cast<stream::ResubscribeOutcome>(o)) +
                    "\"");
        }
        m.family("wake_stream_client_live_sets_total", "counter",
                 "Live-set snapshots queued, per births client");
        for (const stream::ClientStats& c : stream_->client_stats()) {
            if (!c.births) continue;
            m.sample("wake_stream_client_live_sets_total", static_cast<double>(c.live_sets_sent),
                     "client=\"" + std::to_string(c.id) + "\",peer=\"" +
                         MetricsText::escape(c.peer) + "\"");
        }
        m.family("wake_stream_disconnects_total", "counter",
                 "Stream clients disconnected, per reason");
        for (std::size_t r = 0; r < stream::disconnect_reason_count; ++r) {
            m.sample("wake_stream_disconnects_total", static_cast<double>(st.disconnects[r]),
                     std::string{"reason=\""} +
                         stream::disconnect_reason_name(static_cast<stream::DisconnectReason>(r)) +
                         "\"");
        }
        m.family("wake_stream_accept_errors_total", "counter",
                 "Failed accepts on the stream port (EMFILE: descriptors exhausted)");
        m.sample("wake_stream_accept_errors_total", static_cast<double>(st.accept_errors));
        m.family("wake_stream_log_lines_suppressed_total", "counter",
                 "Stream log lines about peers left out by the rate limit");
        m.sample("wake_stream_log_lines_suppressed_total",
                 static_cast<double>(st.log_lines_suppressed));
    }
    if (metrics_) {
        const MetricsServerStats ms = metrics_->stats();
        m.family("wake_metrics_scrapes_total", "counter", "Requests for /metrics answered");
        m.sample("wake_metrics_scrapes_total", static_cast<double>(ms.scrapes));
        m.family("wake_metrics_connections", "gauge", "Metrics connections open");
        m.sample("wake_metrics_connections", static_cast<double>(ms.connections_open));
        m.family("wake_metrics_accept_errors_total", "counter",
                 "Failed accepts on the metrics port (EMFILE: descriptors exhausted)");
        m.sample("wake_metrics_accept_errors_total", static_cast<double>(ms.accept_errors));
        m.family("wake_metrics_rejects_total", "counter",
                 "Metrics connections ended without a scrape, per reason");
        for (std::size_t r = 0; r < metrics_reject_count; ++r) {
            m.sample("wake_metrics_rejects_total", static_cast<double>(ms.rejects[r]),
                     std::string{"reason=\""} + metrics_reject_name(static_cast<MetricsReject>(r)) +
                         "\"");
        }
    }
    const ProtobufLogStats pl = protobuf_log_stats();
    m.family("wake_protobuf_log_messages_total", "counter",
             "Lines libprotobuf logged (invalid UTF-8 strings in input), written or not");
    m.sample("wake_protobuf_log_messages_total", static_cast<double>(pl.messages));
    m.family("wake_protobuf_log_suppressed_total", "counter",
             "Lines of libprotobuf left out of the log by the rate limit");
    m.sample("wake_protobuf_log_suppressed_total", static_cast<double>(pl.suppressed));
    m.family("wake_config_reloads_total", "counter", "SIGHUP reloads");
    m.sample("wake_config_reloads_total", static_cast<double>(reloads_));
    m.family("wake_config_reload_failures_total", "counter",
             "SIGHUP reloads that failed, the running configuration kept, by reason");
    constexpr std::array<const char*, 4> failure_reasons{
        "no_file", common::kind_name(SetupError::Kind::unreadable),
        common::kind_name(SetupError::Kind::syntax), common::kind_name(SetupError::Kind::invalid)};
    for (std::size_t i = 0; i < failure_reasons.size(); ++i) {
        m.sample("wake_config_reload_failures_total", static_cast<double>(reload_failures_[i]),
                 std::string{"reason=\""} + failure_reasons[i] + "\"");
    }
    return m.str();
}

}  // namespace wake::daemon
