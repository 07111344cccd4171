// Observations on their way from a source's receive thread to the tick's thread.
//
// Receiving and decoding run on threads of their own so that a heavy tick never keeps a
// datagram waiting in the kernel (with both on one thread, a flood of 20,000 MMSIs
// grew the fleet by about a dozen vessels a second while the kernel dropped the rest). The
// tracker stays on the tick's thread, so what a source decodes waits here until the next tick
// takes it.
//
// One queue per source, one producer (its receive thread) and one consumer (the tick). It is
// bounded: an observation that finds `limit` waiting is dropped and counted, and the receiver
// never waits for the tick. Each accepted observation gets a number from a counter every queue
// of the daemon shares, so the tick can take them in the order they arrived across sources
// (drain_in_order). The lock is held only to append one or to swap the waiting batch out: the
// consumer reads a batch it owns while the producer fills the next.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <span>
#include <vector>

#include "codec/observation.hpp"

namespace wake::ingest {

struct QueuedObservation {
    /// Arrival order across every queue that shares the counter.
    std::uint64_t sequence = 0;
    /// When its source queued it (decoded, just after receiving it).
    std::chrono::steady_clock::time_point queued_at{};
    codec::Observation observation;
};

class ObservationQueue {
public:
    /// At most `limit` (at least 1) wait; `sequence` numbers arrivals across the queues that
    /// share it and must outlive this one.
    ObservationQueue(std::size_t limit, std::atomic<std::uint64_t>& sequence);
    ObservationQueue(const ObservationQueue&) = delete;
    ObservationQueue& operator=(const ObservationQueue&) = delete;

    // The producer (the source's receive thread).
    /// Appends `obs` with the next sequence number; false, and counted, if `limit` wait.
    bool push(codec::Observation&& obs);

    // The consumer (the tick's thread).
    /// The oldest waiting observation, or null if none.
    [[nodiscard]] const QueuedObservation* front();
    /// Removes front(), which must not be null.
    void pop() noexcept;

    // Any thread.
    /// Observations waiting (appended, not yet popped).
    [[nodiscard]] std::size_t depth() const noexcept {
        return depth_.load(std::memory_order_relaxed);
    }
    /// Observations dropped because `limit` were waiting.
    [[nodiscard]] std::uint64_t drops() const noexcept {
        return drops_.load(std::memory_order_relaxed);
    }
    [[nodiscard]] std::size_t limit() const noexcept { return limit_; }

private:
    const std::size_t limit_;
    std::atomic<std::uint64_t>& sequence_;
    std::atomic<std::size_t> depth_{0};
    std::atomic<std::uint64_t> drops_{0};
    std::mutex mutex_;
    std::vector<QueuedObservation> incoming_;  // the producer's, under mutex_
    std::vector<QueuedObservation> outgoing_;  // the consumer's: a batch swapped out
    std::size_t next_ = 0;                     // outgoing_'s first not yet popped
};

/// The next sequence number `sequence` will hand out: every observation numbered below it is
/// already in its queue (numbers are taken under the queue's lock, with the append).
[[nodiscard]] inline std::uint64_t next_sequence(const std::atomic<std::uint64_t>& sequence) {
    return sequence.load(std::memory_order_acquire);
}

/// Takes from `queues`, oldest first across all of them, every observation numbered below
/// `before` and hands each to `sink(const QueuedObservation&, std::size_t queue_index)`, until
/// `stop()` (asked every `check_every` observations) says to stop; the rest wait, in order, for
/// the next call. Returns how many were handed on.
template <class Sink, class Stop>
std::size_t drain_in_order(std::span<ObservationQueue* const> queues, std::uint64_t before,
                           Sink&& sink, Stop&& stop, std::size_t check_every = 32) {
    std::size_t taken = 0;
    for (;;) {
        // A handful of sources: a linear look at each front beats a heap.
        std::size_t best = queues.size();
        std::uint64_t best_sequence = before;
        for (std::size_t i = 0; i < queues.size(); ++i) {
            const QueuedObservation* q = queues[i]->front();
            if (q != nullptr && q->sequence < best_sequence) {
                best = i;
                best_sequence = q->sequence;
            }
        }
        if (best == queues.size()) return taken;
        sink(*queues[best]->front(), best);
        queues[best]->pop();
        if (++taken % check_every == 0 && stop()) return taken;
    }
}

}  // namespace wake::ingest
