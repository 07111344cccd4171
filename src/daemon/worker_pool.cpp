// The tick's worker pool; see worker_pool.hpp.
#include "daemon/worker_pool.hpp"

#include <algorithm>

namespace wake::daemon {

unsigned WorkerPool::automatic() noexcept {
    return std::clamp(std::thread::hardware_concurrency(), 1U, 8U);
}

WorkerPool::WorkerPool(unsigned threads) {
    const unsigned total = threads == 0U ? automatic() : threads;
    shares_ = std::make_unique<Share[]>(total);
    for (unsigned i = 1; i < total; ++i) workers_.emplace_back([this, i] { work(i); });
}

WorkerPool::~WorkerPool() {
    {
        const std::lock_guard lock{mutex_};
        stopping_ = true;
    }
    start_.notify_all();
    for (std::thread& t : workers_) t.join();
}

void WorkerPool::run(unsigned self) noexcept {
    const unsigned total = threads();
    const std::size_t grain = grain_;
    // Its own share first, then the others', each from where its owner has got to.
    for (unsigned k = 0; k < total; ++k) {
        Share& share = shares_[(self + k) % total];
        for (std::size_t i = share.next.fetch_add(grain); i < share.end;
             i = share.next.fetch_add(grain)) {
            const std::size_t last = std::min(i + grain, share.end);
            for (std::size_t j = i; j < last; ++j) (*job_)(j);
        }
    }
}

void WorkerPool::work(unsigned self) {
    std::uint64_t seen = 0;
    for (;;) {
        {
            std::unique_lock lock{mutex_};
            start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
        }
        run(self);
        // Every worker answers every round, so none is left over into the next.
        bool last = false;
        {
            const std::lock_guard lock{mutex_};
            last = --pending_ == 0;
        }
        if (last) done_.notify_one();
    }
}

void WorkerPool::for_each(std::size_t n, const std::function<void(std::size_t)>& fn) {
    if (workers_.empty() || n < 2) {
        for (std::size_t i = 0; i < n; ++i) fn(i);
        return;
    }
    const unsigned total = threads();
    for (unsigned t = 0; t < total; ++t) {
        shares_[t].next.store(n * t / total, std::memory_order_relaxed);
        shares_[t].end = n * (t + 1) / total;
    }
    // Grains small enough to even out a slow thread, large enough that the shared counters
    // are touched rarely.
    grain_ = std::max<std::size_t>(1, n / (std::size_t{total} * 16));
    job_ = &fn;
    {
        const std::lock_guard lock{mutex_};
        pending_ = static_cast<unsigned>(workers_.size());
        ++generation_;
    }
    start_.notify_all();
    run(0);
    std::unique_lock lock{mutex_};
    done_.wait(lock, [&] { return pending_ == 0; });
}

}  // namespace wake::daemon
