// Births-only particle storage; see particle_store.hpp.
#include "model/particle_store.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <utility>

namespace wake::model {

ParticlePool::ParticlePool(std::uint64_t budget_particles)
    : chunks_(static_cast<std::uint32_t>(
          std::clamp<std::uint64_t>((budget_particles + chunk_particles - 1) / chunk_particles, 1,
                                    (std::uint64_t{1} << 32U) / chunk_particles - 1))),
      free_count_(chunks_),
      free_(new std::uint32_t[chunks_]),
      deferred_(new std::uint32_t[chunks_]) {
    // The slots are reserved whole and left uninitialised: every slot is written by a spawn
    // before anything reads it, and pages never touched cost no memory.
    slots_ = std::make_unique_for_overwrite<Particle[]>(std::size_t{chunks_} * chunk_particles);
    // Chunk 0 on top, so a small fleet touches only the start of the arrays.
    for (std::uint32_t i = 0; i < chunks_; ++i) free_[i] = chunks_ - 1U - i;
}

std::uint32_t ParticlePool::acquire() noexcept {
    while (lock_.test_and_set(std::memory_order_acquire)) {
    }
    const std::uint32_t chunk = free_count_ == 0U ? none : free_[--free_count_];
    lock_.clear(std::memory_order_release);
    return chunk;
}

void ParticlePool::release(std::uint32_t chunk) noexcept {
    while (lock_.test_and_set(std::memory_order_acquire)) {
    }
    assert(free_count_ + deferred_count_ < chunks_);
    if (holds_ > 0U) {
        deferred_[deferred_count_++] = chunk;
    } else {
        free_[free_count_++] = chunk;
    }
    lock_.clear(std::memory_order_release);
}

void ParticlePool::hold() noexcept {
    while (lock_.test_and_set(std::memory_order_acquire)) {
    }
    ++holds_;
    lock_.clear(std::memory_order_release);
}

void ParticlePool::unhold() noexcept {
    while (lock_.test_and_set(std::memory_order_acquire)) {
    }
    assert(holds_ > 0U);
    if (--holds_ == 0U) {
        // In the order given back, so the most recently freed is again on top.
        for (std::uint32_t i = 0; i < deferred_count_; ++i) free_[free_count_++] = deferred_[i];
        deferred_count_ = 0;
    }
    lock_.clear(std::memory_order_release);
}

void ParticleStore::view(View& out) const {
    out.bases.clear();
    for (std::uint32_t c = 0; c < count_; ++c) out.bases.push_back(chunk_base(c));
    out.last_fill = fill_;
    out.live = live_;
}

ParticleStore::ParticleStore(ParticlePool& pool, std::uint32_t max_chunks,
                             std::uint32_t max_life_ticks)
    : pool_(&pool),
      max_chunks_(std::max<std::uint32_t>(max_chunks, 1U)),
      ids_(new std::uint32_t[max_chunks_]),
      last_death_(new std::uint32_t[max_chunks_]),
      wheel_mask_(std::bit_ceil(max_life_ticks + 2U) - 1U),
      max_life_ticks_(max_life_ticks) {
    wheel_.reset(new std::uint32_t[wheel_mask_ + 1U]());
}

ParticleStore::~ParticleStore() {
    release_all();
}

ParticleStore::ParticleStore(ParticleStore&& o) noexcept
    : pool_(o.pool_),
      max_chunks_(o.max_chunks_),
      ids_(std::move(o.ids_)),
      last_death_(std::move(o.last_death_)),
      head_(o.head_),
      count_(o.count_),
      fill_(o.fill_),
      wheel_(std::move(o.wheel_)),
      wheel_mask_(o.wheel_mask_),
      max_life_ticks_(o.max_life_ticks_),
      live_(o.live_),
      spawned_(o.spawned_),
      refused_(o.refused_),
      births_tick_(o.births_tick_),
      births_ring_(o.births_ring_),
      births_offset_(o.births_offset_),
      next_slot_(o.next_slot_) {
    o.count_ = 0;
    o.live_ = 0;
}

ParticleStore& ParticleStore::operator=(ParticleStore&& o) noexcept {
    if (this != &o) {
        release_all();
        pool_ = o.pool_;
        max_chunks_ = o.max_chunks_;
        ids_ = std::move(o.ids_);
        last_death_ = std::move(o.last_death_);
        head_ = o.head_;
        count_ = o.count_;
        fill_ = o.fill_;
        wheel_ = std::move(o.wheel_);
        wheel_mask_ = o.wheel_mask_;
        max_life_ticks_ = o.max_life_ticks_;
        live_ = o.live_;
        spawned_ = o.spawned_;
        refused_ = o.refused_;
        births_tick_ = o.births_tick_;
        births_ring_ = o.births_ring_;
        births_offset_ = o.births_offset_;
        next_slot_ = o.next_slot_;
        o.count_ = 0;
        o.live_ = 0;
    }
    return *this;
}

void ParticleStore::release_all() noexcept {
    if (ids_ == nullptr) return;
    for (std::uint32_t c = 0; c < count_; ++c) pool_->release(ids_[ring(c)]);
    count_ = 0;
    fill_ = 0;
    next_slot_ = ParticlePool::none;
}

bool ParticleStore::spawn(const Particle& p) noexcept {
    assert(p.z0 >= 0.0F && p.az <= 0.0F);
    assert(static_cast<std::int32_t>(p.death_tick - p.birth_tick) > 0);
    assert(p.death_tick - p.birth_tick <= max_life_ticks_ + 1U);
    if (count_ == 0U || fill_ == ParticlePool::chunk_particles) {
        if (count_ == max_chunks_) {
            ++refused_;
            return false;
        }
        const std::uint32_t chunk = pool_->acquire();
        if (chunk == ParticlePool::none) {
            ++refused_;
            return false;
        }
        const std::uint32_t entry = ring(count_);
        ids_[entry] = chunk;
        last_death_[entry] = p.death_tick;
        ++count_;
        fill_ = 0;
    }
    const std::uint32_t newest = ring(count_ - 1U);
    const std::uint32_t i = ids_[newest] * ParticlePool::chunk_particles + fill_;
    pool_->slots_[i] = p;
    if (p.birth_tick != births_tick_ || live_ == 0U) {
        births_tick_ = p.birth_tick;
        births_ring_ = newest;
        births_offset_ = fill_;
    }
    if (static_cast<std::int32_t>(p.death_tick - last_death_[newest]) > 0) {
        last_death_[newest] = p.death_tick;
    }
    ++fill_;
    next_slot_ = fill_ < ParticlePool::chunk_particles ? i + 1U : ParticlePool::none;
    ++wheel_[p.death_tick & wheel_mask_];
    ++live_;
    ++spawned_;
    return true;
}

void ParticleStore::retire(std::uint32_t tick) noexcept {
    std::uint32_t& due = wheel_[tick & wheel_mask_];
    live_ -= due;
    due = 0;
    // Chunks go back once their latest death has come; the newest only when it is the last.
    while (count_ > 0U && static_cast<std::int32_t>(last_death_[head_] - tick) <= 0) {
        pool_->release(ids_[head_]);
        head_ = head_ + 1U == max_chunks_ ? 0U : head_ + 1U;
        if (--count_ == 0U) {
            fill_ = 0;
            next_slot_ = ParticlePool::none;
        }
    }
}

void ParticleStore::move_into(ParticleStore& to, std::uint32_t tick) noexcept {
    for_each_live(tick, [&](const Particle& p) {
        if (p.death_tick - p.birth_tick <= to.max_life_ticks_ + 1U) (void)to.spawn(p);
    });
    to.spawned_ = spawned_;
    to.refused_ += refused_;
    release_all();
    live_ = 0;
    std::fill(wheel_.get(), wheel_.get() + wheel_mask_ + 1U, 0U);
}

}  // namespace wake::model
