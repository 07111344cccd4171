// Bounded observation queue; see observation_queue.hpp.
#include "ingest/observation_queue.hpp"

#include <cassert>
#include <utility>

namespace wake::ingest {

ObservationQueue::ObservationQueue(std::size_t limit, std::atomic<std::uint64_t>& sequence)
    : limit_(limit < 1 ? 1 : limit), sequence_(sequence) {}

bool ObservationQueue::push(codec::Observation&& obs) {
    // depth_ only grows here, on this thread, so a check outside the lock cannot let one too
    // many in.
    if (depth_.load(std::memory_order_relaxed) >= limit_) {
        drops_.fetch_add(1, std::memory_order_relaxed);
        return false;
    }
    const auto now = std::chrono::steady_clock::now();
    const std::lock_guard lock{mutex_};
    // Numbered under the lock: whoever reads the counter and then takes the lock finds every
    // observation numbered below what it read (next_sequence).
    const std::uint64_t n = sequence_.fetch_add(1, std::memory_order_acq_rel);
    incoming_.push_back({n, now, std::move(obs)});
    depth_.fetch_add(1, std::memory_order_relaxed);
    return true;
}

const QueuedObservation* ObservationQueue::front() {
    if (next_ == outgoing_.size()) {
        // This batch is done: trade it, emptied (its capacity kept), for what has arrived.
        outgoing_.clear();
        next_ = 0;
        const std::lock_guard lock{mutex_};
        outgoing_.swap(incoming_);
    }
    return next_ < outgoing_.size() ? &outgoing_[next_] : nullptr;
}

void ObservationQueue::pop() noexcept {
    assert(next_ < outgoing_.size());
    ++next_;
    depth_.fetch_sub(1, std::memory_order_relaxed);
}

}  // namespace wake::ingest
