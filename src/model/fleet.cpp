// Fleet and per-vessel wake tick; see fleet.hpp.
#include "model/fleet.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace wake::model {

WakeVessel::WakeVessel(std::string key, const VesselClass& cls, double time_s,
                       std::uint64_t run_seed)
    : vessel_(std::move(key), cls, time_s),
      rng_(Rng::for_vessel(run_seed, vessel_.key())),
      stores_{ParticleStore{cls.ship_wave.capacity}, ParticleStore{cls.bow.capacity},
              ParticleStore{cls.stern.capacity, /*exit_region=*/true}} {}

std::uint32_t WakeVessel::live_particles() const noexcept {
    std::uint32_t n = 0;
    for (const ParticleStore& s : stores_) n += s.live();
    return n;
}

WorldTrapezoid WakeVessel::trapezoid() const noexcept {
    const Pose& pose = vessel_.pose();
    const HullGeometry& hull = vessel_.hull();
    const BodyVec apex = pose.to_world(hull.stern_apex);
    WorldTrapezoid t;
    t.apex_e = static_cast<float>(apex.x);
    t.apex_n = static_cast<float>(apex.y);
    t.aft_e = static_cast<float>(-pose.fwd_e());
    t.aft_n = static_cast<float>(-pose.fwd_n());
    t.tan_half_angle = static_cast<float>(hull.trapezoid_tan_half_angle);
    t.apex_to_back_m = static_cast<float>(hull.trapezoid_apex_to_back_m);
    return t;
}

template <class Sampler>
void WakeVessel::emit(ParticleStore& store, const Sampler& sampler, double rate_per_s,
                      double& carry, std::uint32_t tick, double dt_s) noexcept {
    carry += rate_per_s * dt_s;
    const double whole = std::floor(carry);
    carry -= whole;
    // One tick never spawns more than the store holds: the rest would be recycled at once.
    const auto count = static_cast<std::uint32_t>(std::min<double>(whole, store.capacity()));
    spawn_batch(store, sampler, rng_, vessel_.pose(), count, tick);
}

void WakeVessel::tick(std::uint32_t tick, double dt_s, double time_s) noexcept {
    // A stale vessel holds its last pose: dead reckoning it further would only invent a track.
    if (vessel_.phase(time_s) == VesselPhase::live) vessel_.advance(dt_s);
    const VesselClass& cls = vessel_.vessel_class();
    const auto dt = static_cast<float>(dt_s);
    stores_[0].update(tick, dt, static_cast<float>(cls.ship_wave.max_life_s));
    stores_[1].update(tick, dt, static_cast<float>(cls.bow.max_life_s));
    const WorldTrapezoid tz = trapezoid();
    stores_[2].update(tick, dt, static_cast<float>(cls.stern.max_life_s), &tz);
    if (!vessel_.emitting(time_s)) {
        for (double& c : carry_) c = 0.0;
        return;
    }
    const double speed = vessel_.speed_mps();
    const double f = cls.speed_factor(speed);
    const HullGeometry& hull = vessel_.hull();
    emit(stores_[0], ShipWaveSampler{cls, hull, speed}, cls.ship_wave.rate_per_s * f, carry_[0],
         tick, dt_s);
    emit(stores_[1], BowSampler{cls, hull, speed}, cls.bow.rate_per_s * f, carry_[1], tick, dt_s);
    emit(stores_[2], SternSampler{cls, hull, speed}, cls.stern.rate_per_s * f, carry_[2], tick,
         dt_s);
}

Fleet::Fleet(std::span<const VesselClass> classes, std::uint64_t seed, SimClock clock)
    : classes_(classes), seed_(seed), clock_(clock) {
    assert(!classes_.empty());
}

const VesselClass& Fleet::find_class(std::string_view name) const noexcept {
    for (const VesselClass& c : classes_) {
        if (c.name == name) return c;
    }
    return classes_.front();
}

WakeVessel* Fleet::find(std::string_view key) noexcept {
    const auto it = index_.find(key);
    return it == index_.end() ? nullptr : it->second;
}

const WakeVessel* Fleet::find(std::string_view key) const noexcept {
    const auto it = index_.find(key);
    return it == index_.end() ? nullptr : it->second;
}

WakeVessel& Fleet::vessel(std::string_view key, std::string_view class_name) {
    if (WakeVessel* v = find(key)) return *v;
    vessels_.push_back(
        std::make_unique<WakeVessel>(std::string{key}, find_class(class_name), time_s(), seed_));
    index_.emplace(std::string{key}, vessels_.back().get());
    return *vessels_.back();
}

bool Fleet::remove(std::string_view key) {
    const auto it = index_.find(key);
    if (it == index_.end()) return false;
    const WakeVessel* gone = it->second;
    forget(*gone);
    index_.erase(it);
    std::erase_if(vessels_,
                  [gone](const std::unique_ptr<WakeVessel>& v) { return v.get() == gone; });
    ++removed_;
    return true;
}

void Fleet::forget(const WakeVessel& v) noexcept {
    for (int e = 0; e < emitter_count; ++e) {
        recycled_by_removed_[e] += v.store(static_cast<Emitter>(e)).recycled();
    }
}

std::uint64_t Fleet::recycled(Emitter e) const noexcept {
    std::uint64_t n = recycled_by_removed_[static_cast<int>(e)];
    for (const auto& v : vessels_) n += v->store(e).recycled();
    return n;
}

void Fleet::observe(std::string_view key, const VesselObservation& obs) {
    vessel(key).vessel().observe(obs);
}

void Fleet::tick() {
    ++tick_;
    const double now = time_s();
    for (auto& v : vessels_) v->tick(tick_, clock_.dt_s(), now);
    const auto before = vessels_.size();
    std::erase_if(vessels_, [&](const std::unique_ptr<WakeVessel>& v) {
        if (v->vessel().phase(now) != VesselPhase::removable) return false;
        forget(*v);
        index_.erase(index_.find(v->vessel().key()));
        return true;
    });
    removed_ += before - vessels_.size();
}

}  // namespace wake::model
