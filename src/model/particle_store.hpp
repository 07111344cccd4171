// Births-only particle storage: a particle's whole life is known when it is born, so the tick
// only writes births and retires the dead, and never sweeps the live set.
//
// A particle is its launch state and its life: p(t) = p0 + v·t + ½·a·t² (§2.2 (4)) with
// t = (tick − birth)·dt, alive from its birth tick up to (not including) its death tick, which is
// fixed at birth (the surface crossing from the quadratic, the maximum life, the stern region of
// the birth pose; see death_tick()). Positions are evaluated on demand, by whoever needs them.
//
// Memory comes from one ParticlePool for the whole fleet: fixed chunks of 256 particles, the
// pool's size is the particle budget, and its arrays are reserved once (untouched pages cost
// nothing), so nothing is allocated per tick and RSS is bounded by the budget whatever arrives.
// Each ParticleStore (one emitter of one vessel) holds a short ring of chunks in birth order; a
// chunk goes back to the pool when its last particle has died. A timing wheel of death counts
// keeps the live count exact without looking at particles.
#pragma once

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace wake::model {

/// One particle: launch state (world ENU, vertical acceleration only) and life, 36 bytes. No
/// default member values: the pool's slots stay untouched (and cost no memory) until written.
struct Particle {
    float x0, y0, z0;
    float vx, vy, vz;
    float az;
    std::uint32_t birth_tick;
    std::uint32_t death_tick;  ///< first tick it is gone: alive for birth ≤ tick < death

    struct Position {
        float x = 0.0F, y = 0.0F, z = 0.0F;
    };
    /// Its position at `tick` (clock step dt_s), never below the surface.
    [[nodiscard]] Position at(std::uint32_t tick, float dt_s) const noexcept {
        const float t = static_cast<float>(static_cast<std::int32_t>(tick - birth_tick)) * dt_s;
        const float z = z0 + (vz + 0.5F * az * t) * t;
        return {x0 + vx * t, y0 + vy * t, z > 0.0F ? z : 0.0F};
    }
    [[nodiscard]] bool alive(std::uint32_t tick) const noexcept {
        return static_cast<std::int32_t>(tick - birth_tick) >= 0 &&
               static_cast<std::int32_t>(death_tick - tick) > 0;
    }
};

/// The death tick of a particle born at `birth` from height z0 ≥ 0 rising at vz under vertical
/// acceleration az ≤ 0: the first tick k > birth at which z ≤ 0, or past `max_life_ticks`
/// (alive while (k − birth) ≤ max_life_ticks), or `exit_s` seconds after birth (a region it
/// leaves; none by default), whichever is first. A particle lives at least its birth tick.
/// `inv_dt` is the clock's rate in Hz.
[[nodiscard]] inline std::uint32_t death_tick(float z0, float vz, float az, std::uint32_t birth,
                                              float inv_dt, std::uint32_t max_life_ticks,
                                              float exit_s = 1e30F) noexcept {
    // z(t) = z0 + vz·t + ½az·t² > 0 on (0, t*), t* its positive root (none if it never falls).
    float sink = 1e30F;
    if (az < 0.0F) {
        const float disc = vz * vz - 2.0F * az * z0;
        sink = (vz + std::sqrt(disc > 0.0F ? disc : 0.0F)) / -az;
    } else if (vz < 0.0F || z0 <= 0.0F) {
        sink = vz < 0.0F ? z0 / -vz : 0.0F;
    }
    // Alive at offset k ≥ 1 while k·dt < t* and k·dt ≤ exit; at most max_life_ticks.
    float last = std::ceil(sink * inv_dt) - 1.0F;
    const float by_exit = std::floor(exit_s * inv_dt);
    if (by_exit < last) last = by_exit;
    const auto cap = static_cast<float>(max_life_ticks);
    if (last > cap) last = cap;
    if (!(last > 0.0F)) last = 0.0F;  // it is still born: alive at its birth tick (NaN too)
    return birth + static_cast<std::uint32_t>(last) + 1U;
}

/// The fleet's particle memory: `budget` particles in chunks of chunk_particles.
class ParticlePool {
public:
    static constexpr std::uint32_t chunk_particles = 256;
    static constexpr std::uint32_t none = 0xFFFFFFFFU;

    explicit ParticlePool(std::uint64_t budget_particles);

    [[nodiscard]] std::uint32_t chunks() const noexcept { return chunks_; }
    [[nodiscard]] std::uint32_t chunks_in_use() const noexcept { return chunks_ - free_count_; }
    [[nodiscard]] std::uint64_t budget_particles() const noexcept {
        return std::uint64_t{chunks_} * chunk_particles;
    }
    /// Bytes of state per particle slot.
    static constexpr std::size_t bytes_per_particle = sizeof(Particle);

    /// While held, chunks given back are kept aside rather than reused, so that every slot
    /// keeps what it held: a reader that noted chunks at one tick (ParticleStore::view) may read
    /// them ticks later. unhold() returns them when the last holder is done. Counted holds.
    void hold() noexcept;
    void unhold() noexcept;
    /// Chunks kept aside by a hold.
    [[nodiscard]] std::uint32_t chunks_held_back() const noexcept { return deferred_count_; }
    /// One slot's particle (pool index: chunk × chunk_particles + offset).
    [[nodiscard]] const Particle& slot(std::uint32_t i) const noexcept { return slots_[i]; }

private:
    friend class ParticleStore;
    std::uint32_t acquire() noexcept;
    void release(std::uint32_t chunk) noexcept;

    std::uint32_t chunks_;
    std::uint32_t free_count_;
    // Stores of different vessels may tick on different threads (Fleet::tick with a
    // Parallel): taking and giving back chunks is the one thing they share.
    std::atomic_flag lock_ = ATOMIC_FLAG_INIT;
    std::unique_ptr<std::uint32_t[]> free_;      // a stack: the most recently freed is reused first
    std::unique_ptr<std::uint32_t[]> deferred_;  // given back while held
    std::uint32_t deferred_count_ = 0;
    std::uint32_t holds_ = 0;
    // One particle's fields together: a birth writes one place, wherever its chunk is.
    std::unique_ptr<Particle[]> slots_;
};

class ParticleStore {
public:
    /// Draws chunks from `pool`, at most `max_chunks` at once; no particle lives longer than
    /// `max_life_ticks` + 1 ticks.
    ParticleStore(ParticlePool& pool, std::uint32_t max_chunks, std::uint32_t max_life_ticks);
    ~ParticleStore();
    ParticleStore(ParticleStore&& other) noexcept;
    ParticleStore& operator=(ParticleStore&& other) noexcept;
    ParticleStore(const ParticleStore&) = delete;
    ParticleStore& operator=(const ParticleStore&) = delete;

    /// Adds a particle born at p.birth_tick (not before the last one) and dying at
    /// p.death_tick (after its birth, within the store's longest life). False, and counted in
    /// refused(), when the store's ring or the pool has no room.
    bool spawn(const Particle& p) noexcept;
    /// The start of `tick`: particles whose death tick it is are gone, and chunks whose every
    /// particle is gone go back to the pool. Call once per tick, every tick, in order.
    void retire(std::uint32_t tick) noexcept;
    /// Asks the memory system for what retire(tick) and the spawns after it touch first (the
    /// death wheel's entry, the ring's ends): a hint only, ahead of the call, for a fleet whose
    /// stores do not all fit in cache. Reads nothing but the store itself; changes nothing.
    void prefetch(std::uint32_t tick) const noexcept {
        __builtin_prefetch(&wheel_[tick & wheel_mask_], 1);
        __builtin_prefetch(&last_death_[head_]);
        if (count_ > 0U) __builtin_prefetch(&ids_[ring(count_ - 1U)]);
        if (next_slot_ != ParticlePool::none) __builtin_prefetch(&pool_->slots_[next_slot_], 1);
    }
    /// Moves every particle alive at `tick` (birth order kept) into `to`, a store of another
    /// size; what does not fit is refused there.
    void move_into(ParticleStore& to, std::uint32_t tick) noexcept;

    /// Where a store's particles were at one tick: its chunks' first slots, oldest first, and
    /// how full the newest was. With the pool held, the particles alive then can be read from
    /// it later, whatever the store did since (for_each_live below).
    struct View {
        std::vector<std::uint32_t> bases;
        std::uint32_t last_fill = 0;
        std::uint32_t live = 0;  ///< particles alive at the tick noted
    };
    void view(View& out) const;
    /// fn(const Particle&) for every particle of `v` alive at `tick` (the view's), oldest
    /// first.
    template <class Fn>
    static void for_each_live(const ParticlePool& pool, const View& v, std::uint32_t tick,
                              Fn&& fn) {
        const std::size_t n = v.bases.size();
        for (std::size_t c = 0; c < n; ++c) {
            const std::uint32_t end = c + 1 == n ? v.last_fill : ParticlePool::chunk_particles;
            for (std::uint32_t k = 0; k < end; ++k) {
                const Particle& p = pool.slot(v.bases[c] + k);
                if (p.alive(tick)) fn(p);
            }
        }
    }

    /// Calls fn(const Particle&) for every particle alive at `tick`, oldest first.
    template <class Fn>
    void for_each_live(std::uint32_t tick, Fn&& fn) const {
        for_each_slot([&](std::uint32_t i) {
            const Particle& p = particle(i);
            if (p.alive(tick)) fn(p);
        });
    }
    /// Calls fn(const Particle&) for every particle born at `tick`.
    template <class Fn>
    void for_each_birth(std::uint32_t tick, Fn&& fn) const {
        if (count_ == 0U) return;
        if (births_tick_ == tick) {
            // The newest births: from where spawn() saw the tick's first, without a look at
            // the older slots (a chunk holds many ticks of a thinned wake's births).
            const std::uint32_t first =
                births_ring_ >= head_ ? births_ring_ - head_ : births_ring_ + max_chunks_ - head_;
            std::uint32_t offset = births_offset_;
            for (std::uint32_t c = first; c < count_; ++c) {
                const std::uint32_t base = chunk_base(c);
                const std::uint32_t n = c + 1U == count_ ? fill_ : ParticlePool::chunk_particles;
                for (std::uint32_t k = offset; k < n; ++k) fn(particle(base + k));
                offset = 0;
            }
            return;
        }
        if (static_cast<std::int32_t>(tick - births_tick_) > 0) return;  // none since
        // An older tick: births are in order, so start from the newest chunk that began before
        // it rather than walk the whole store.
        std::uint32_t first = count_;
        while (first > 0U && static_cast<std::int32_t>(
                                 pool_->slots_[chunk_base(first - 1U)].birth_tick - tick) >= 0) {
            --first;
        }
        for_each_slot(
            [&](std::uint32_t i) {
                if (pool_->slots_[i].birth_tick == tick) fn(particle(i));
            },
            first > 0U ? first - 1U : 0U);
    }

    /// Live particles as of the last retire() and spawn().
    [[nodiscard]] std::uint32_t live() const noexcept { return live_; }
    [[nodiscard]] std::uint64_t spawned() const noexcept { return spawned_; }
    [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }
    [[nodiscard]] std::uint32_t chunks_held() const noexcept { return count_; }
    [[nodiscard]] std::uint32_t max_chunks() const noexcept { return max_chunks_; }
    [[nodiscard]] std::uint32_t max_life_ticks() const noexcept { return max_life_ticks_; }

private:
    [[nodiscard]] const Particle& particle(std::uint32_t i) const noexcept {
        return pool_->slots_[i];
    }
    /// The pool index of the first slot of the c-th chunk from the oldest.
    [[nodiscard]] std::uint32_t chunk_base(std::uint32_t c) const noexcept {
        return ids_[ring(c)] * ParticlePool::chunk_particles;
    }
    /// The ring entry of the c-th chunk from the oldest, c ≤ max_chunks_ (no division: this is
    /// in every spawn).
    [[nodiscard]] std::uint32_t ring(std::uint32_t c) const noexcept {
        const std::uint32_t r = head_ + c;
        return r >= max_chunks_ ? r - max_chunks_ : r;
    }
    /// fn(pool index) for every slot held, from the `from`-th chunk on, oldest first.
    template <class Fn>
    void for_each_slot(Fn&& fn, std::uint32_t from = 0) const {
        for (std::uint32_t c = from; c < count_; ++c) {
            const std::uint32_t base = chunk_base(c);
            const std::uint32_t n = c + 1U == count_ ? fill_ : ParticlePool::chunk_particles;
            for (std::uint32_t k = 0; k < n; ++k) fn(base + k);
        }
    }
    void release_all() noexcept;

    ParticlePool* pool_;
    std::uint32_t max_chunks_;
    std::unique_ptr<std::uint32_t[]> ids_;         // ring of chunk ids, oldest at head_
    std::unique_ptr<std::uint32_t[]> last_death_;  // per ring entry: its latest death tick
    std::uint32_t head_ = 0;
    std::uint32_t count_ = 0;
    std::uint32_t fill_ = 0;                  // particles in the newest chunk
    std::unique_ptr<std::uint32_t[]> wheel_;  // deaths due per tick, by tick & wheel_mask_
    std::uint32_t wheel_mask_;
    std::uint32_t max_life_ticks_;
    std::uint32_t live_ = 0;
    std::uint64_t spawned_ = 0;
    std::uint64_t refused_ = 0;
    // Where the latest birth tick's first particle went: its ring entry and slot offset.
    std::uint32_t births_tick_ = 0;
    std::uint32_t births_ring_ = 0;
    std::uint32_t births_offset_ = 0;
    // The pool slot the next spawn writes, if it goes into the newest chunk (none otherwise):
    // only for prefetch().
    std::uint32_t next_slot_ = ParticlePool::none;
};

}  // namespace wake::model
