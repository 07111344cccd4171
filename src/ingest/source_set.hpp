// The daemon's feeds as one stage: each source on a receive thread of its own, decoding into a
// bounded queue of its own, and the tick taking what they queued, oldest first across sources.
//
// The set owns, per source, its thread, its queue and the source (made by its kind), and the
// families every source reports (wake_datagrams_total, wake_rejects_total, …); a kind's own
// families are its sources' (Source::add_metrics). The tick's clock comes in as a cell the set
// reads, so that nothing here calls back into whoever ticks.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/setup_error.hpp"
#include "ingest/observation_queue.hpp"
#include "ingest/receive_thread.hpp"
#include "ingest/source.hpp"
#include "ingest/source_kind.hpp"
#include "net/log_sink.hpp"

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::ingest {

/// A source to make: its URI, its kind and what the kind read of its options.
struct SourceSpec {
    std::string uri;
    const SourceKind* kind = nullptr;
    std::shared_ptr<const SourceOptions> options;
};

class SourceSet {
public:
    /// `sim_time_s` is the simulation time the sources' clocks read (AIS reassembly timeouts),
    /// stored by the tick; it outlives the set. `stepped`: every source is played by the log
    /// clock (advance_to).
    SourceSet(std::span<const SourceSpec> specs, std::size_t queue_limit,
              const std::atomic<double>& sim_time_s, bool stepped, net::LogSink log);
    ~SourceSet();
    SourceSet(const SourceSet&) = delete;
    SourceSet& operator=(const SourceSet&) = delete;

    /// Opens every source; the first that cannot open says why ("source URI: cannot open:
    /// why"). Nothing receives until start_threads().
    [[nodiscard]] common::SetupResult<> open();
    /// Only once every socket is open: a start-up error leaves no thread to join but the
    /// destructor's.
    void start_threads();
    /// Each thread first (a datagram being decoded is finished; a blocking request is cut
    /// short), then its socket.
    void stop() noexcept;

    [[nodiscard]] std::size_t size() const noexcept { return sources_.size(); }
    /// Where source `i` really listens (an ephemeral port is only known once open).
    [[nodiscard]] const std::string& name(std::size_t i) const noexcept { return names_[i]; }
    /// The first source the log clock cannot play, or null.
    [[nodiscard]] const Source* first_unsteppable() const noexcept;
    /// The log clock: every log delivers what it holds up to `log_s`; false once all ended.
    bool advance_to(double log_s);
    /// The receive threads, for their scheduling.
    [[nodiscard]] std::vector<std::thread::native_handle_type> native_handles() const;

    /// What was queued before now, oldest first across sources: `sink(queued, source_index)`
    /// until `stop()` says so (asked every few observations). How many were taken.
    template <class Sink, class Stop>
    std::size_t drain(Sink&& sink, Stop&& stop) {
        return drain_in_order(queue_order_, next_sequence(arrivals_), std::forward<Sink>(sink),
                              std::forward<Stop>(stop));
    }

    /// Declares the families of every source and each source's kind, and their collector.
    /// After open(): sources are labelled by where they are bound.
    void add_metrics(metrics::Registry& registry) const;
    /// One line per source whose state changed or that rejected, dropped or jumped anything
    /// since the last summary: never a line per datagram.
    void log_summary();

private:
    net::LogSink log_;
    // Declared in this order so that a source's socket goes before its io_context and its
    // queue; the threads are joined (stop()) before any of it goes.
    std::atomic<std::uint64_t> arrivals_{0};  // numbers observations across the queues
    std::vector<std::unique_ptr<ReceiveThread>> threads_;
    std::vector<std::unique_ptr<ObservationQueue>> queues_;
    std::vector<ObservationQueue*> queue_order_;  // queues_, for drain_in_order
    std::vector<std::unique_ptr<Source>> sources_;
    std::vector<std::string> names_;
    // Per source, at the last summary.
    struct Logged {
        std::pair<SourceState, std::string> state{SourceState::live, {}};
        std::uint64_t rejects = 0;
        std::uint64_t not_decoded = 0;  // of those, what waked does not decode
        std::uint64_t fields_dropped = 0;
        std::uint64_t queue_drops = 0;
    };
    std::vector<Logged> logged_;
};

}  // namespace wake::ingest
