// The daemon's feeds as one stage; see source_set.hpp.
#include "ingest/source_set.hpp"

#include <string_view>

#include "metrics/registry.hpp"

namespace wake::ingest {

namespace {

/// `f(field, reason, count)` for each kind of field a source dropped at least once.
template <class F>
void for_each_field_drop(const SourceStats& s, F&& f) {
    for (std::size_t d = 0; d < codec::dropped_field_count; ++d) {
        for (std::size_t r = 0; r < codec::drop_reason_count; ++r) {
            const auto field = static_cast<codec::DroppedField>(d);
            const auto reason = static_cast<codec::DropReason>(r);
            const std::uint64_t n = s.fields_dropped[field_drop_index(field, reason)];
            if (n != 0) f(codec::dropped_field_name(field), codec::drop_reason_name(reason), n);
        }
    }
}

/// What a feed carries that waked does not decode (a bus's other PGNs, AIS types or sentences
/// of no use to a wake): traffic, not a fault.
std::uint64_t not_decoded(const SourceStats& s) {
    return s.rejects[static_cast<std::size_t>(codec::Error::unsupported_pgn)] +
           s.rejects[static_cast<std::size_t>(codec::Error::unknown_sentence)] +
           s.rejects[static_cast<std::size_t>(codec::Error::unsupported_type)];
}

}  // namespace

SourceSet::SourceSet(std::span<const SourceSpec> specs, std::size_t queue_limit,
                     const std::atomic<double>& sim_time_s, bool stepped, net::LogSink log)
    : log_(std::move(log)) {
    for (const SourceSpec& s : specs) {
        const std::size_t index = sources_.size();
        threads_.push_back(std::make_unique<ReceiveThread>("waked-rx" + std::to_string(index)));
        queues_.push_back(std::make_unique<ObservationQueue>(queue_limit, arrivals_));
        queue_order_.push_back(queues_.back().get());
        // On the receive thread: the queue counts what does not fit, so the result is not
        // needed here.
        sources_.push_back(s.kind->make(
            s.uri, *s.options,
            {threads_.back()->executor(),
             [queue = queues_.back().get()](codec::Observation&& obs, double) {
                 (void)queue->push(std::move(obs));
             },
             [&sim_time_s] { return sim_time_s.load(std::memory_order_relaxed); }, stepped}));
        names_.push_back(s.uri);
    }
    logged_.resize(sources_.size());
}

SourceSet::~SourceSet() {
    stop();
}

common::SetupResult<> SourceSet::open() {
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        if (common::SetupResult<> started = sources_[i]->start(); !started) {
            return common::SetupError{
                "source " + sources_[i]->name() + ": cannot open: " + started.error().message,
                started.error().kind};
        }
        names_[i] = sources_[i]->bound_uri();
    }
    return {};
}

void SourceSet::start_threads() {
    for (const auto& t : threads_) t->start();
}

void SourceSet::stop() noexcept {
    for (const auto& s : sources_) s->interrupt();
    for (const auto& t : threads_) t->stop();
    for (const auto& s : sources_) s->stop();
}

const Source* SourceSet::first_unsteppable() const noexcept {
    for (const auto& s : sources_) {
        if (!s->steppable()) return s.get();
    }
    return nullptr;
}

bool SourceSet::advance_to(double log_s) {
    bool more = false;
    for (const auto& s : sources_) more = s->advance_to(log_s) || more;
    return more;
}

std::vector<std::thread::native_handle_type> SourceSet::native_handles() const {
    std::vector<std::thread::native_handle_type> handles;
    for (const auto& t : threads_) handles.push_back(t->native_handle());
    return handles;
}

void SourceSet::add_metrics(metrics::Registry& registry) const {
    using metrics::Type;
    registry.family("wake_datagrams_total", Type::counter, "UDP datagrams received, per source");
    registry.family("wake_source_bytes_total", Type::counter, "Bytes received, per source");
    registry.family("wake_source_receive_errors_total", Type::counter,
                    "Socket receive errors, per source");
    registry.family("wake_source_reconnects_total", Type::counter,
                    "Times a source came back after its device or socket went away");
    registry.family("wake_source_up", Type::gauge, "1 while a source is live, else 0");
    registry.family("wake_source_state", Type::gauge,
                    "A source's state (stopped, live, reconnecting, failed): 1 on the current one, "
                    "with the reason when reconnecting or failed");
    registry.family("wake_source_kernel_drops_total", Type::counter,
                    "Datagrams the kernel dropped with the receive queue full (SO_RXQ_OVFL)");
    registry.family("wake_lines_total", Type::counter,
                    "Sentences and records received; each is decoded, rejected or buffered");
    registry.family("wake_ais_fragments_buffered_total", Type::counter,
                    "AIS fragments held until their message is whole");
    registry.family("wake_n2k_fast_packet_frames_buffered_total", Type::counter,
                    "NMEA 2000 fast-packet frames held until their packet is whole");
    registry.family("wake_source_queue_depth", Type::gauge,
                    "Decoded observations waiting for the next tick, per source");
    registry.family("wake_source_queue_drops_total", Type::counter,
                    "Decoded observations dropped with source_queue_limit waiting for the tick");
    registry.family("wake_source_thread_exceptions_total", Type::counter,
                    "Exceptions that reached a receive thread's loop (a bug), per source");
    registry.family("wake_ais_reassembly_drops_total", Type::counter,
                    "Multi-sentence AIS messages dropped unfinished, per source and reason");
    registry.family("wake_n2k_fast_packet_drops_total", Type::counter,
                    "NMEA 2000 fast packets dropped unfinished, per source and reason");
    registry.family(
        "wake_n2k_fast_packets_late_total", Type::counter,
        "NMEA 2000 fast packets put together with a gap of over 1 s between two frames");
    registry.family("wake_sentences_total", Type::counter,
                    "Decoded sentences and messages, per source and kind");
    registry.family("wake_rejects_total", Type::counter, "Rejected input, per source and reason");
    registry.family("wake_fields_dropped_total", Type::counter,
                    "Fields dropped as out of range or a sentinel while the rest of their sentence "
                    "or message was kept, per source, field and reason");
    registry.add_collector([this](metrics::Samples& m) {
        // Sources are labelled with the URI they are bound to (the port a udp://…:0 got).
        std::vector<std::string> label;
        for (const std::string& name : names_) {
            label.push_back("source=\"" + metrics::escape(name) + "\"");
        }
        // Each source's state, then one copy of its counters, so that the families agree with
        // one another (a source counts on its own thread meanwhile; source.hpp): a source
        // counts a reconnect before it goes live, so a state read first is never ahead of the
        // counters.
        std::vector<std::pair<SourceState, std::string>> states;
        for (const auto& s : sources_) states.emplace_back(s->state(), s->state_reason());
        std::vector<SourceStats> stats;
        for (const auto& s : sources_) stats.push_back(s->stats());
        const auto per_source = [&](std::string_view name, auto value) {
            for (std::size_t i = 0; i < sources_.size(); ++i) {
                m.add(name, static_cast<double>(value(i)), label[i]);
            }
        };
        per_source("wake_datagrams_total", [&](std::size_t i) { return stats[i].datagrams; });
        per_source("wake_source_bytes_total", [&](std::size_t i) { return stats[i].bytes; });
        per_source("wake_source_receive_errors_total",
                   [&](std::size_t i) { return stats[i].receive_errors; });
        per_source("wake_source_reconnects_total",
                   [&](std::size_t i) { return stats[i].reconnects; });
        per_source("wake_source_up",
                   [&](std::size_t i) { return states[i].first == SourceState::live; });
        for (std::size_t i = 0; i < sources_.size(); ++i) {
            const auto& [now, reason] = states[i];
            for (std::size_t k = 0; k < source_state_count; ++k) {
                const auto st = static_cast<SourceState>(k);
                std::string labels = label[i] + ",state=\"" + source_state_name(st) + "\"";
                if (st == now && !reason.empty()) {
                    labels += ",reason=\"" + metrics::escape(reason) + "\"";
                }
                m.add("wake_source_state", st == now ? 1.0 : 0.0, labels);
            }
        }
        per_source("wake_source_kernel_drops_total",
                   [&](std::size_t i) { return stats[i].kernel_drops; });
        per_source("wake_lines_total", [&](std::size_t i) { return stats[i].lines; });
        per_source("wake_ais_fragments_buffered_total",
                   [&](std::size_t i) { return stats[i].fragments_buffered; });
        per_source("wake_n2k_fast_packet_frames_buffered_total",
                   [&](std::size_t i) { return stats[i].fast_packet_frames_buffered; });
        per_source("wake_source_queue_depth", [&](std::size_t i) { return queues_[i]->depth(); });
        per_source("wake_source_queue_drops_total",
                   [&](std::size_t i) { return queues_[i]->drops(); });
        per_source("wake_source_thread_exceptions_total",
                   [&](std::size_t i) { return threads_[i]->handler_exceptions(); });
        for (std::size_t i = 0; i < sources_.size(); ++i) {
            const codec::ais::AssemblerStats a = sources_[i]->ais_stats();
            m.add("wake_ais_reassembly_drops_total", static_cast<double>(a.timed_out),
                  label[i] + ",reason=\"timed_out\"");
            m.add("wake_ais_reassembly_drops_total", static_cast<double>(a.evicted),
                  label[i] + ",reason=\"evicted\"");
            m.add("wake_ais_reassembly_drops_total", static_cast<double>(a.abandoned),
                  label[i] + ",reason=\"abandoned\"");
        }
        // Sources that have seen fast packets only (a CAN bus or a candump log): the others
        // never will, and a UDP source's zeros would only hide the families' real samples.
        for (std::size_t i = 0; i < sources_.size(); ++i) {
            const codec::n2k::FastPacketStats& f = stats[i].fast_packets;
            if (stats[i].fast_packet_frames_buffered == 0 && f.completed == 0 && f.lost() == 0 &&
                f.dropped_for(codec::n2k::FastPacketDrop::too_long) == 0) {
                continue;
            }
            for (std::size_t r = 0; r < codec::n2k::fast_packet_drop_count; ++r) {
                m.add("wake_n2k_fast_packet_drops_total", static_cast<double>(f.dropped[r]),
                      label[i] + ",reason=\"" +
                          std::string{codec::n2k::fast_packet_drop_name(
                              static_cast<codec::n2k::FastPacketDrop>(r))} +
                          "\"");
            }
            m.add("wake_n2k_fast_packets_late_total", static_cast<double>(f.late), label[i]);
        }
        for (std::size_t i = 0; i < sources_.size(); ++i) {
            for (const auto& [kind, n] : stats[i].by_sentence) {
                m.add("wake_sentences_total", static_cast<double>(n),
                      label[i] + ",sentence=\"" + metrics::escape(kind) + "\"");
            }
            for (std::size_t r = 0; r < stats[i].rejects.size(); ++r) {
                if (stats[i].rejects[r] == 0) continue;
                m.add("wake_rejects_total", static_cast<double>(stats[i].rejects[r]),
                      label[i] + ",reason=\"" +
                          std::string{codec::error_name(static_cast<codec::Error>(r))} + "\"");
            }
            for_each_field_drop(
                stats[i], [&](std::string_view field, std::string_view reason, std::uint64_t n) {
                    m.add("wake_fields_dropped_total", static_cast<double>(n),
                          label[i] + ",field=\"" + std::string{field} + "\",reason=\"" +
                              std::string{reason} + "\"");
                });
        }
    });
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        sources_[i]->add_metrics(registry, "source=\"" + metrics::escape(names_[i]) + "\"");
    }
}

void SourceSet::log_summary() {
    const auto log = [this](net::LogLevel level, const std::string& line) {
        if (log_) log_(level, line);
    };
    for (std::size_t i = 0; i < sources_.size(); ++i) {
        Logged& logged = logged_[i];
        // A source's state when it changed (a log at its end, a bus gone and back), with why.
        std::pair<SourceState, std::string> now{sources_[i]->state(), sources_[i]->state_reason()};
        if (now != logged.state) {
            const std::string why = now.second.empty() ? "" : ": " + now.second;
            log(now.first == SourceState::failed ? net::LogLevel::error : net::LogLevel::info,
                names_[i] + ": " + source_state_name(now.first) + why);
            logged.state = std::move(now);
        }
        const SourceStats s = sources_[i]->stats();
        // One line per source that rejected something since the last summary, never one per
        // datagram: at info when all that is new is traffic waked does not decode, else a
        // warning.
        if (const std::uint64_t rejected = s.rejected(); rejected != logged.rejects) {
            std::string reasons;
            for (std::size_t r = 0; r < s.rejects.size(); ++r) {
                if (s.rejects[r] == 0) continue;
                reasons += (reasons.empty() ? "" : ", ") +
                           std::string{codec::error_name(static_cast<codec::Error>(r))} + "=" +
                           std::to_string(s.rejects[r]);
            }
            const bool only_traffic =
                rejected - logged.rejects == not_decoded(s) - logged.not_decoded;
            log(only_traffic ? net::LogLevel::info : net::LogLevel::warn,
                names_[i] + ": " + std::to_string(rejected) + " rejected since start (" +
                    std::to_string(rejected - logged.rejects) + " new): " + reasons);
            logged.rejects = rejected;
            logged.not_decoded = not_decoded(s);
        }
        // What only its kind counts (a log's clock jumps).
        sources_[i]->log_summary(log_, names_[i]);
        // Fields dropped while their sentence was kept (a receiver that writes 999.9 for an
        // unknown variation does so in every RMC): at info, one line per source and interval.
        std::uint64_t dropped = 0;
        std::string fields;
        for_each_field_drop(s,
                            [&](std::string_view field, std::string_view reason, std::uint64_t n) {
                                dropped += n;
                                fields += (fields.empty() ? "" : ", ") + std::string{field} + "/" +
                                          std::string{reason} + "=" + std::to_string(n);
                            });
        if (dropped != logged.fields_dropped) {
            log(net::LogLevel::info, names_[i] + ": " + std::to_string(dropped) +
                                         " fields dropped since start (" +
                                         std::to_string(dropped - logged.fields_dropped) +
                                         " new), their sentences kept: " + fields);
            logged.fields_dropped = dropped;
        }
        // Likewise for observations the tick could not take in time.
        if (const std::uint64_t q = queues_[i]->drops(); q != logged.queue_drops) {
            log(net::LogLevel::warn, names_[i] + ": " + std::to_string(q) +
                                         " observations dropped since start (" +
                                         std::to_string(q - logged.queue_drops) +
                                         " new): " + std::to_string(queues_[i]->limit()) +
                                         " were waiting for the tick (source_queue_limit)");
            logged.queue_drops = q;
        }
    }
}

}  // namespace wake::ingest
