// The model's whole state: every vessel with its three emitters and particle stores, advanced
// by a fixed-step clock.
//
// One tick, in two halves: advance() dead-reckons every vessel over dt (so what a FleetState
// describes is known before any particle is born); emit() retires the particles whose death
// tick has come, records each stem's track and, if the vessel is live, draws new particles and
// places them in the world. Particles are never re-evaluated: each keeps its launch state and
// is evaluated where someone needs its position (Particle::at). Bow spray and stern wash are placed
// with the pose of that instant; ship-wave spray at distance d behind the stem with the pose the
// ship had when its stem was there (the track history), so the V follows the ship's track in a
// turn. Particles never move with the vessel afterwards. Time is the tick count times dt; wall time
// never enters (determinism).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "model/emitters.hpp"
#include "model/particle_store.hpp"
#include "model/rng.hpp"
#include "model/track_history.hpp"
#include "model/vessel.hpp"

namespace wake::model {

/// Fixed simulation step. 60 Hz by default, as the paper's real-time target.
struct SimClock {
    double rate_hz = 60.0;
    [[nodiscard]] double dt_s() const noexcept { return 1.0 / rate_hz; }
};

/// How long particles of a store may live, and how they die, for one batch of spawns.
struct Lifetime {
    float inv_dt = 60.0F;              ///< the clock's rate
    std::uint32_t max_life_ticks = 0;  ///< the store's
    /// Paper-mode stern: the trapezoid of the birth pose, in the vessel frame; a particle
    /// dies when it leaves it. Null: no region.
    const HullGeometry* region = nullptr;
};

/// Seconds until a particle launched in the vessel frame at (x, y) with horizontal velocity
/// (vx, vy) leaves the stern trapezoid of `hull` (its legs through the apex at ±α_max, its back
/// base); 0 if it starts outside, beyond a millimetre of slack.
[[nodiscard]] float trapezoid_exit_s(const HullGeometry& hull, float x, float y, float vx,
                                     float vy) noexcept;

/// A particle of `b` (vessel frame) placed in the world with a pose's sin/cos and origin.
[[nodiscard]] inline Particle place(const Spawn& b, float s, float c, float e0, float n0,
                                    std::uint32_t tick, const Lifetime& life) noexcept {
    const float exit =
        life.region != nullptr ? trapezoid_exit_s(*life.region, b.x, b.y, b.vx, b.vy) : 1e30F;
    // Pose::to_world, in float: x forward, y port → east, north.
    return {e0 + b.x * s - b.y * c,
            n0 + b.x * c + b.y * s,
            b.z,
            b.vx * s - b.vy * c,
            b.vx * c + b.vy * s,
            b.vz,
            b.az,
            tick,
            death_tick(b.z, b.vz, b.az, tick, life.inv_dt, life.max_life_ticks, exit)};
}

/// Draws `count` particles from `sampler` in the vessel frame and stores them in the world
/// frame with `pose` (the pose of this instant: afterwards they no longer follow the vessel).
template <class Sampler>
void spawn_batch(ParticleStore& store, const Sampler& sampler, Rng& rng, const Pose& pose,
                 std::uint32_t count, std::uint32_t tick, const Lifetime& life) noexcept {
    const auto s = static_cast<float>(std::sin(pose.heading_rad));
    const auto c = static_cast<float>(std::cos(pose.heading_rad));
    const auto e0 = static_cast<float>(pose.east_m);
    const auto n0 = static_cast<float>(pose.north_m);
    for (std::uint32_t i = 0; i < count; ++i) {
        (void)store.spawn(place(sampler(rng), s, c, e0, n0, tick, life));
    }
}

/// Draws `count` ship-wave particles and places each with the stem's place and heading on the
/// track at the particle's distance behind the source (`track`, anchored at the stem); those
/// that would start inside the hull's footprint are not spawned.
inline void spawn_along_track(ParticleStore& store, const ShipWaveSampler& sampler, Rng& rng,
                              const TrackHistory::View& track, std::uint32_t count,
                              std::uint32_t tick, const Lifetime& life) noexcept {
    for (std::uint32_t i = 0; i < count; ++i) {
        float behind = 0.0F;
        const Spawn b = sampler.along_track(rng, behind);
        if (sampler.under_hull(behind, b.y)) continue;  // no water there to throw up
        const TrackSample p = track.at(behind);
        (void)store.spawn(place(b, p.sin, p.cos, p.e, p.n, tick, life));
    }
}

/// What a vessel's wake needs at its current speed, at steady state.
struct Demand {
    double births_per_s = 0.0;
    double slots = 0.0;  ///< particle slots: rate × longest life per emitter
};

/// Runs fn(i) for every i in [0, n), on as many threads as its owner has (the model starts
/// none itself; waked's worker pool implements it). Returns when every call has. Each thread
/// is best given runs of consecutive indices, in order: the fleet's passes ask for the state of
/// the vessel two ahead while they work on one (the results do not depend on it).
class Parallel {
public:
    virtual ~Parallel() = default;
    virtual void for_each(std::size_t n, const std::function<void(std::size_t)>& fn) = 0;
};

/// fn(i) for every i in [0, n): on `parallel`'s threads if given (and n > 1), otherwise in
/// order on the caller (without wrapping fn in a std::function, which may allocate).
template <class Fn>
void for_each_index(Parallel* parallel, std::size_t n, const Fn& fn) {
    if (parallel != nullptr && n > 1) {
        parallel->for_each(n, fn);
    } else {
        for (std::size_t i = 0; i < n; ++i) fn(i);
    }
}

/// A vessel and its wake.
class WakeVessel {
public:
    WakeVessel(std::string key, const VesselClass& cls, double time_s, std::uint64_t run_seed,
               ParticlePool& pool, SimClock clock);

    [[nodiscard]] Vessel& vessel() noexcept { return vessel_; }
    [[nodiscard]] const Vessel& vessel() const noexcept { return vessel_; }
    [[nodiscard]] const ParticleStore& store(Emitter e) const noexcept {
        return stores_[static_cast<int>(e)];
    }
    [[nodiscard]] std::uint32_t live_particles() const noexcept;
    /// The stem's recorded track (physical mode).
    [[nodiscard]] const TrackHistory& track() const noexcept { return track_; }

    /// What this vessel's wake takes at its current speed, steady state: what the budget plans
    /// with.
    [[nodiscard]] Demand demand() const noexcept;
    /// The share of its births this vessel makes, in [0, 1] (level of detail; the fleet sets
    /// it from the budget each tick), and the births it has not made for it.
    void set_keep(double keep) noexcept { keep_ = keep; }
    [[nodiscard]] double keep() const noexcept { return keep_; }
    [[nodiscard]] std::uint64_t thinned() const noexcept {
        return static_cast<std::uint64_t>(thinned_);
    }
    /// A priority vessel (the own ship) is never thinned, and the others' level of detail is
    /// measured from it.
    void set_priority(bool priority) noexcept { priority_ = priority; }
    [[nodiscard]] bool priority() const noexcept { return priority_; }

    /// One step: dead reckoning (advance), then retire the dead and emit (retire_and_emit).
    /// Allocates nothing, except once after the vessel's size or class changed (its store rings and
    /// track are resized).
    void tick(std::uint32_t tick, double dt_s, double time_s) noexcept;
    /// The step's first half: dead reckoning to `time_s`, if the vessel is live.
    void advance(double dt_s, double time_s) noexcept;
    /// Asks the memory system for the vessel itself: a hint a pass over the fleet gives a
    /// vessel or two ahead (a thousand vessels' state does not stay in cache from one pass to
    /// the next). Changes nothing.
    void prefetch() const noexcept {
        const auto* p = reinterpret_cast<const char*>(this);
        for (std::size_t k = 0; k < sizeof(WakeVessel); k += 64) __builtin_prefetch(p + k);
    }
    /// The same for what its stores' retire_and_emit(tick) touches first, found from the
    /// vessel's own state (best asked for with prefetch() a vessel or two before).
    void prefetch_stores(std::uint32_t tick) const noexcept {
        for (const ParticleStore& s : stores_) s.prefetch(tick);
    }
    /// The step's second half, at the pose advance() left: retire, refit, track, emission.
    void retire_and_emit(std::uint32_t tick, double dt_s, double time_s) noexcept;

private:
    template <class Sampler>
    void emit(Emitter e, const Sampler& sampler, double rate_per_s, std::uint32_t tick,
              double dt_s) noexcept;
    [[nodiscard]] std::uint32_t spawn_count(Emitter e, double rate_per_s, double dt_s) noexcept;
    [[nodiscard]] Lifetime lifetime(Emitter e) const noexcept;
    void refit(std::uint32_t tick);
    void emit_physical(std::uint32_t tick, double dt_s, double time_s) noexcept;

    Vessel vessel_;
    Rng rng_;
    ParticlePool* pool_;
    SimClock clock_;
    ParticleStore stores_[emitter_count];
    double carry_[emitter_count]{};  // fractional spawns carried to the next tick
    TrackHistory track_;
    std::uint32_t fitted_revision_;
    double pattern_speed_mps_ = 0.0;
    double amplitude_ = 0.0;
    double anchor_path_m_ = 0.0;  // the track's path length where the pattern's source is
    double keep_ = 1.0;
    double thinned_ = 0.0;
    bool priority_ = false;
    mutable Demand demand_;  // demand() for demand_speed_ with this hull revision and class
    mutable double demand_speed_ = -1.0;
    mutable std::uint32_t demand_revision_ = 0;
    mutable const VesselClass* demand_class_ = nullptr;
};

/// The default particle budget: 16 M live particles, 576 MB of particle state at most.
inline constexpr std::uint64_t default_particle_budget = 16ULL << 20U;
/// The default births budget: 1 M particles a second, about 16,700 a tick at 60 Hz. A tick's
/// cost is its births (spawning them, gathering and encoding them for births clients): with
/// this budget about 3 ms of a 16.7 ms tick on two cores, and 15 MB/s to each births client
/// (docs/performance.md).
inline constexpr double default_births_budget_per_s = 1e6;

class Fleet {
    struct KeyHash {
        using is_transparent = void;
        std::size_t operator()(std::string_view k) const noexcept {
            return std::hash<std::string_view>{}(k);
        }
    };

public:
    /// `classes` must outlive the fleet; the first is the fallback for unknown names. Every
    /// vessel's particles come from one pool of `particle_budget` particles.
    Fleet(std::span<const VesselClass> classes, std::uint64_t seed, SimClock clock = {},
          std::uint64_t particle_budget = default_particle_budget,
          double births_budget_per_s = default_births_budget_per_s);

    /// The vessel with this key, created with class `class_name` if new.
    WakeVessel& vessel(std::string_view key, std::string_view class_name = {});
    [[nodiscard]] WakeVessel* find(std::string_view key) noexcept;
    [[nodiscard]] const WakeVessel* find(std::string_view key) const noexcept;
    void observe(std::string_view key, const VesselObservation& obs);
    /// Drops a vessel and its particles now (a tracker evicting it); false if unknown.
    bool remove(std::string_view key);

    /// Advances one fixed step: advance() then emit(parallel).
    void tick(Parallel* parallel = nullptr);
    /// The step's first half, O(vessels): the clock and every pose move on, and vessels past
    /// remove_after_s are dropped, so the fleet's vessels and poses are those of the new tick
    /// (what a FleetState describes) before any particle is born; the poses on `parallel`'s
    /// threads if given (the same result). begin_step() then move_poses().
    void advance(Parallel* parallel = nullptr);
    /// The clock moves on and vessels past remove_after_s are dropped: vessels() is the new
    /// tick's.
    void begin_step();
    /// Every pose moves on by the step, on `parallel`'s threads if given; `then(i)`, if given,
    /// right after vessel i's, on the same thread (while the vessel's data is at hand).
    void move_poses(Parallel* parallel = nullptr,
                    const std::function<void(std::size_t)>& then = {});
    /// The step's second half: level of detail, then each vessel retires and emits, on
    /// `parallel`'s threads if given (the result is the same, bit for bit); `then(i)`, if
    /// given, right after vessel i has, on the same thread.
    void emit(Parallel* parallel = nullptr, const std::function<void(std::size_t)>& then = {});
    [[nodiscard]] double births_budget_per_s() const noexcept { return births_budget_per_s_; }

    [[nodiscard]] std::uint32_t tick_count() const noexcept { return tick_; }
    [[nodiscard]] double time_s() const noexcept { return tick_ * clock_.dt_s(); }
    [[nodiscard]] const SimClock& clock() const noexcept { return clock_; }
    [[nodiscard]] const std::vector<std::unique_ptr<WakeVessel>>& vessels() const noexcept {
        return vessels_;
    }
    [[nodiscard]] const VesselClass& find_class(std::string_view name) const noexcept;
    [[nodiscard]] std::uint64_t removed_vessels() const noexcept { return removed_; }
    /// Changes whenever a vessel is added or removed: vessels() is the same list, in the same
    /// order, while it does not.
    [[nodiscard]] std::uint64_t roster_revision() const noexcept { return added_ + removed_; }
    /// Births of `e` refused since the start because a store or the pool had no room, by every
    /// vessel the fleet has had (those removed included, so the count never goes down).
    [[nodiscard]] std::uint64_t refused(Emitter e) const noexcept;
    /// Particles born since the start, per emitter, removed vessels' included.
    [[nodiscard]] std::uint64_t spawned(Emitter e) const noexcept;
    /// Births left out by level of detail since the start, every vessel included.
    [[nodiscard]] std::uint64_t thinned() const noexcept;
    [[nodiscard]] const ParticlePool& pool() const noexcept { return *pool_; }
    [[nodiscard]] ParticlePool& pool() noexcept { return *pool_; }
    /// Particle slots in use (whole chunks, dead particles in them included).
    [[nodiscard]] std::uint64_t slots_in_use() const noexcept {
        return std::uint64_t{pool_->chunks_in_use()} * ParticlePool::chunk_particles;
    }

private:
    void plan_budget() noexcept;
    void forget(const WakeVessel& v) noexcept;  // keeps its counts

    std::span<const VesselClass> classes_;
    std::uint64_t seed_;
    SimClock clock_;
    std::unique_ptr<ParticlePool> pool_;  // before the vessels: they give their chunks back
    double births_budget_per_s_;
    std::uint32_t tick_ = 0;
    std::uint64_t removed_ = 0;
    std::uint64_t added_ = 0;
    std::uint64_t refused_by_removed_[emitter_count]{};
    std::uint64_t spawned_by_removed_[emitter_count]{};
    std::uint64_t thinned_by_removed_ = 0;
    std::vector<std::unique_ptr<WakeVessel>> vessels_;  // in order of arrival: deterministic
    // Key → vessel, for constant-time look-ups with hundreds of vessels.
    std::unordered_map<std::string, WakeVessel*, KeyHash, std::equal_to<>> index_;
    struct Plan {
        Demand demand;    // at steady state (none for priority vessels: never thinned)
        double overhead;  // the chunks its stores hold beyond their particles
        double weight;    // level of detail: the larger, the later thinned
    };
    std::vector<Plan> plan_;  // scratch for plan_budget(), reserved as vessels arrive
};

}  // namespace wake::model
