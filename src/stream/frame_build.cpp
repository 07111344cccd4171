// A full frame over several ticks; see frame_build.hpp.
#include "stream/frame_build.hpp"

#include <algorithm>

#if defined(__linux__)
#include <pthread.h>
#include <sys/resource.h>
#include <unistd.h>
#endif

#include "model/fleet.hpp"
#include "stream/snapshot.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {

FrameBuild::FrameBuild(OnAThread, std::uint64_t thread_particles)
    : thread_particles_(thread_particles) {
    // Started once every member it uses is.
    thread_ = std::thread([this] { thread_main(); });
}

FrameBuild::~FrameBuild() {
    cancel();
    if (thread_.joinable()) {
        {
            const std::lock_guard lock{mutex_};
            quit_ = true;
        }
        wake_.notify_one();
        thread_.join();
    }
}

void FrameBuild::thread_main() {
#if defined(__linux__)
    // Below the tick's threads: a frame takes what they leave of the cores. (A thread's nice
    // value is its own on Linux; failing to lower it only costs the ticks some time.)
    (void)setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
    (void)pthread_setname_np(pthread_self(), "wake-frames");
#endif
    for (;;) {
        std::unique_lock lock{mutex_};
        wake_.wait(lock, [&] { return quit_ || work_; });
        if (quit_) return;
        work_ = false;
        busy_ = true;
        lock.unlock();
        bool whole = true;
        for (Vessel& v : vessels_) {
            if (stop_.load(std::memory_order_relaxed)) {
                whole = false;
                break;
            }
            gather(v);
        }
        if (whole) put_together();
        lock.lock();
        busy_ = false;
        if (whole) whole_.store(true, std::memory_order_release);
        idle_.notify_all();
    }
}

void FrameBuild::wait() {
    if (!threaded_) return;
    std::unique_lock lock{mutex_};
    idle_.wait(lock, [&] { return !work_ && !busy_; });
}

void FrameBuild::cancel() noexcept {
    if (thread_.joinable()) {
        // The thread lets go of the views and the pool before the pool is given back.
        stop_.store(true);
        std::unique_lock lock{mutex_};
        work_ = false;
        idle_.wait(lock, [&] { return !busy_; });
        stop_.store(false);
        whole_.store(false);
    }
    if (held_ != nullptr) held_->unhold();
    held_ = nullptr;
    threaded_ = false;
    vessels_.clear();
    next_ = 0;
    gathered_ = false;
}

void FrameBuild::start(model::Fleet& fleet, std::vector<FrameRequest> requests, bool vessels) {
    cancel();
    held_ = &fleet.pool();
    held_->hold();
    tick_ = fleet.tick_count();
    time_s_ = fleet.time_s();
    dt_s_ = fleet.clock().dt_s();
    requests_ = std::move(requests);
    encodings_.clear();
    encoding_of_.clear();
    for (const FrameRequest& r : requests_) {
        const auto it = std::find(encodings_.begin(), encodings_.end(), r.encoding);
        encoding_of_.push_back(static_cast<std::size_t>(it - encodings_.begin()));
        if (it == encodings_.end()) encodings_.push_back(r.encoding);
    }
    // Vessel slots are kept from build to build for their buffers' capacity.
    const auto& fleet_vessels = fleet.vessels();
    const std::size_t n = vessels ? fleet_vessels.size() : 0U;
    if (vessels_.capacity() < n) vessels_.reserve(n);
    vessels_.resize(n);
    particles_ = 0;
    for (std::size_t i = 0; i < n; ++i) {
        Vessel& v = vessels_[i];
        v.key = fleet_vessels[i]->vessel().key();
        for (int e = 0; e < model::emitter_count; ++e) {
            fleet_vessels[i]
                ->store(static_cast<model::Emitter>(e))
                .view(v.views[static_cast<std::size_t>(e)]);
            particles_ += v.views[static_cast<std::size_t>(e)].live;
        }
        v.parts.resize(encodings_.size());
    }
    next_ = 0;
    gathered_ = false;
    steps_ = 0;
    results_.clear();
    threaded_ = thread_.joinable() && particles_ > thread_particles_;
    if (threaded_) {
        whole_.store(false);
        {
            const std::lock_guard lock{mutex_};
            work_ = true;
        }
        wake_.notify_one();
    }
}

void FrameBuild::gather(Vessel& v) const {
    // Per thread: the positions of one vessel at a time, and protobuf scratch.
    thread_local SnapshotVessel scratch;
    thread_local v1::ParticleFrame frame;
    scratch.key = v.key;
    fill_particles(*held_, v.views, static_cast<std::uint32_t>(tick_), dt_s_, scratch);
    for (std::size_t e = 0; e < encodings_.size(); ++e) {
        frame.clear_vessels();
        encode_particles(scratch, encodings_[e], *frame.add_vessels());
        v.parts[e].clear();
        frame.AppendToString(&v.parts[e]);  // only field 3 is set: the vessel's entry
    }
}

bool FrameBuild::step(model::Parallel* parallel, std::chrono::steady_clock::duration budget,
                      std::size_t batch_particles) {
    if (!active()) return false;
    ++steps_;
    if (threaded_) {
        if (!whole_.load(std::memory_order_acquire)) return false;
        // The slots have been read: the pool may reuse them.
        held_->unhold();
        held_ = nullptr;
        return true;
    }
    const auto start = std::chrono::steady_clock::now();
    while (next_ < vessels_.size()) {
        // A batch of whole vessels, about batch_particles in all.
        std::size_t end = next_;
        std::size_t particles = 0;
        while (end < vessels_.size() && (end == next_ || particles < batch_particles)) {
            for (const auto& view : vessels_[end].views) particles += view.live;
            ++end;
        }
        const std::size_t first = next_;
        model::for_each_index(parallel, end - first,
                              [&](std::size_t i) { gather(vessels_[first + i]); });
        next_ = end;
        if (std::chrono::steady_clock::now() - start >= budget) break;
    }
    if (next_ < vessels_.size()) return false;
    // Putting the frames together copies them whole: a step of its own unless this one has
    // time left for it.
    if (!gathered_) {
        gathered_ = true;
        if (std::chrono::steady_clock::now() - start >= budget / 2) return false;
    }
    finish();
    return true;
}

void FrameBuild::finish() {
    // The slots have been read: the pool may reuse them.
    held_->unhold();
    held_ = nullptr;
    put_together();
}

void FrameBuild::put_together() {
    v1::ParticleFrame header;
    header.set_tick(tick_);
    header.set_time_s(time_s_);
    const std::string head = header.SerializeAsString();
    results_.clear();
    std::vector<const std::string*> parts;
    for (std::size_t r = 0; r < requests_.size(); ++r) {
        const std::size_t e = encoding_of_[r];
        parts.clear();
        for (const Vessel& v : vessels_) {
            if (requests_[r].filter.admits(v.key)) parts.push_back(&v.parts[e]);
        }
        results_.push_back(from_parts(v1::ServerMessage::kParticlesFieldNumber, head, parts));
    }
}

}  // namespace wake::stream
