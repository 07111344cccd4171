// A full frame gathered and encoded over as many ticks as it takes, so that a full-frame
// client never makes one tick long.
//
// A ParticleFrame evaluates every live particle of the fleet: a million particles of a busy
// port are tens of milliseconds of work, several ticks' worth on this machine, and a tick that
// did it all at once would be late (and every client with it). A particle's launch state never
// changes, though, so its position at tick T can be evaluated at any later tick, provided its
// slot still holds it: start() notes, at T, which slots every vessel's stores held
// (ParticleStore::view) and holds the particle pool (ParticlePool::hold), so that no chunk
// given back meanwhile is reused; step() then gathers and encodes a share of the vessels per
// tick, on the tick's worker pool, until the frame is whole, and unholds. The frame is that of
// tick T exactly, whatever the model did since: the same bytes as FrameEncoder's of tick T.
//
// On a thread of its own (FrameBuild::on_a_thread, what waked uses): a frame of more than
// `thread_particles` particles (64 Ki by default, a millisecond or so of work) is gathered and
// put together by a thread of the build's, at a lower priority than the tick's (nice 10), so
// that no tick carries any of it; the tick that starts a build only notes the views, and step()
// only looks whether the thread is done (and gives the pool back when it is). The thread reads
// nothing but the views and the held pool's slots, which no tick writes while they are held: a
// view's slots were all written before it was noted, and a held chunk is not handed out again.
//
// Encoding: each vessel's VesselParticles is serialized on its own, once per distinct encoding
// asked for; a request's frame is the ParticleFrame header and the parts of the vessels its
// filter admits, in fleet order (protobuf's wire format concatenates repeated fields), inside
// a delimited ServerMessage.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "model/emitters.hpp"
#include "model/particle_store.hpp"
#include "stream/encoder.hpp"

namespace wake::model {
class Fleet;
class Parallel;
}  // namespace wake::model

namespace wake::stream {

/// One distinct full-frame subscription: which vessels, in which encoding.
struct FrameRequest {
    VesselFilter filter;
    ParticleEncoding encoding;
    friend bool operator==(const FrameRequest&, const FrameRequest&) = default;
};

class FrameBuild {
public:
    FrameBuild() = default;
    /// A build that gathers on a thread of its own (see above) the frames of more than
    /// `thread_particles` particles; smaller ones are gathered by step() as without.
    struct OnAThread {};
    static constexpr OnAThread on_a_thread{};
    static constexpr std::uint64_t default_thread_particles = 65'536;
    explicit FrameBuild(OnAThread, std::uint64_t thread_particles = default_thread_particles);
    ~FrameBuild();
    FrameBuild(const FrameBuild&) = delete;
    FrameBuild& operator=(const FrameBuild&) = delete;

    /// At the fleet's current tick, once it has emitted: notes every vessel's particles and
    /// holds the fleet's pool until the build is whole or cancelled. `fleet` must outlive the
    /// build; it may tick, and vessels come and go, meanwhile. A build under way is cancelled.
    /// Without `vessels`, a frame of no vessels (a tick whose FleetState listed none).
    void start(model::Fleet& fleet, std::vector<FrameRequest> requests, bool vessels = true);
    /// Gathers and encodes batches of vessels of about `batch_particles` particles each, on
    /// `parallel` if given, until `budget` has passed (one batch at least) or the frame is
    /// whole. True when whole: results() holds the frames and the pool is released. A frame
    /// the build's thread gathers: true once the thread has made it whole (parallel, budget and
    /// batch are not used; the thread gathers one vessel after another).
    bool step(model::Parallel* parallel, std::chrono::steady_clock::duration budget,
              std::size_t batch_particles = 16'384);
    /// Gives the pool back and forgets the build.
    void cancel() noexcept;
    /// Until the build's thread is done with the build under way (at once if it is not the
    /// thread's): the next step() is then its last.
    void wait();

    [[nodiscard]] bool active() const noexcept { return held_ != nullptr; }
    /// The tick the build is of.
    [[nodiscard]] std::uint64_t tick() const noexcept { return tick_; }
    [[nodiscard]] const std::vector<FrameRequest>& requests() const noexcept { return requests_; }
    /// Once whole: requests()[i]'s delimited ServerMessage{particles}.
    [[nodiscard]] const std::vector<SharedBytes>& results() const noexcept { return results_; }
    /// Whether the build under way is its thread's.
    [[nodiscard]] bool on_its_thread() const noexcept { return threaded_; }
    /// Steps the last whole build took (1: all within its first tick), and its particles (the
    /// live counts its views noted).
    [[nodiscard]] std::uint32_t steps_taken() const noexcept { return steps_; }
    [[nodiscard]] std::uint64_t particles() const noexcept { return particles_; }

private:
    struct Vessel {
        std::string key;
        std::array<model::ParticleStore::View, model::emitter_count> views;
        std::vector<std::string> parts;  // per distinct encoding: a ParticleFrame's field 3
    };
    void gather(Vessel& v) const;
    void put_together();
    void finish();
    void thread_main();

    // The build's own thread, if it has one: `work_` set by start(), `whole_` set by the thread
    // when the frames are put together; `stop_` at cancel() or destruction.
    std::thread thread_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable idle_;
    std::uint64_t thread_particles_ = 0;
    bool threaded_ = false;  // the build under way is the thread's
    bool work_ = false;
    bool busy_ = false;
    bool quit_ = false;
    std::atomic<bool> stop_{false};
    std::atomic<bool> whole_{false};

    model::ParticlePool* held_ = nullptr;  // the pool, held while the build is under way
    std::uint64_t tick_ = 0;
    double time_s_ = 0.0;
    double dt_s_ = 0.0;
    std::vector<FrameRequest> requests_;
    std::vector<ParticleEncoding> encodings_;  // distinct, of the requests
    std::vector<std::size_t> encoding_of_;     // per request, its index in encodings_
    std::vector<Vessel> vessels_;
    std::size_t next_ = 0;   // the first vessel not gathered yet
    bool gathered_ = false;  // every vessel is: the frames are put together next
    std::vector<SharedBytes> results_;
    std::uint32_t steps_ = 0;
    std::uint64_t particles_ = 0;
};

}  // namespace wake::stream
