// A small pool of worker threads for the tick's per-vessel work (model::Parallel): the tick
// thread and `threads − 1` workers share each for_each, and for_each returns when all are done.
// With threads = 1 everything runs on the caller.
//
// Each thread starts on a contiguous share of the indices of its own (the same share every
// round, so a vessel's data stays in one core's cache from pass to pass), takes it a grain at a
// time, and then helps with what is left of the others' shares. Workers sleep between rounds:
// spinning for the next one (50 or 500 µs) made ticks longer, not shorter, on the two-core
// virtual machine of docs/performance.md, where a spinning core is one taken from the others.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "model/fleet.hpp"

namespace wake::daemon {

class WorkerPool final : public model::Parallel {
public:
    /// `threads` in all, the caller included; 0: one per hardware thread (at most 8).
    explicit WorkerPool(unsigned threads);
    ~WorkerPool() override;
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    void for_each(std::size_t n, const std::function<void(std::size_t)>& fn) override;
    [[nodiscard]] unsigned threads() const noexcept {
        return static_cast<unsigned>(workers_.size()) + 1U;
    }

    /// The workers' threads (not the caller's), to set their scheduling.
    [[nodiscard]] std::vector<std::thread::native_handle_type> native_handles() {
        std::vector<std::thread::native_handle_type> out;
        for (std::thread& t : workers_) out.push_back(t.native_handle());
        return out;
    }

    /// What `threads = "auto"` means on this machine.
    [[nodiscard]] static unsigned automatic() noexcept;

private:
    // One thread's share of a round: [next, end), taken `grain_` indices at a time.
    struct alignas(64) Share {
        std::atomic<std::size_t> next{0};
        std::size_t end = 0;
    };

    void work(unsigned self);
    void run(unsigned self) noexcept;

    std::vector<std::thread> workers_;
    std::unique_ptr<Share[]> shares_;
    std::mutex mutex_;
    std::condition_variable start_;
    std::condition_variable done_;
    const std::function<void(std::size_t)>* job_ = nullptr;
    std::size_t grain_ = 1;
    // Under mutex_:
    std::uint64_t generation_ = 0;
    unsigned pending_ = 0;  // workers yet to finish this round
    bool stopping_ = false;
};

}  // namespace wake::daemon
