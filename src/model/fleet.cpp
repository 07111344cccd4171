// Fleet and per-vessel wake tick; see fleet.hpp.
#include "model/fleet.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace wake::model {

namespace {

// Track sampling for a hull: a sample every L/100 (0.25 to 2 m), room for the longest pattern
// up to the capacity speed, and a jump of more than a hull length (50 m at least) breaks it.
TrackHistory track_for(const VesselClass& cls, const HullGeometry& hull) {
    const double spacing = std::clamp(hull.length_m / 100.0, 0.25, 2.0);
    const double longest = pattern_extent_m(cls, hull, cls.capacity_speed_kn * knot_mps);
    return TrackHistory{spacing, cls.paper() ? 0.0 : longest + 2.0 * spacing,
                        std::max(50.0, hull.length_m)};
}

// The longest a particle of store `e` may live, in ticks.
std::uint32_t max_life_ticks(const VesselClass& cls, Emitter e, const SimClock& clock) {
    const double life = e == Emitter::ship_wave ? cls.ship_wave.max_life_s
                        : e == Emitter::bow     ? cls.bow.max_life_s
                        : cls.paper()           ? cls.stern.max_life_s
                                      : std::max(cls.stern.foam_life_s, cls.stern.max_life_s);
    return static_cast<std::uint32_t>(std::min(std::floor(life * clock.rate_hz + 1e-9), 1e7));
}

ParticleStore store_for(ParticlePool& pool, const VesselClass& cls, const HullGeometry& hull,
                        Emitter e, const SimClock& clock) {
    const std::uint32_t chunks =
        (store_capacity(cls, hull, e) + ParticlePool::chunk_particles - 1U) /
            ParticlePool::chunk_particles +
        2U;
    return ParticleStore{pool, chunks, max_life_ticks(cls, e, clock)};
}

}  // namespace

float trapezoid_exit_s(const HullGeometry& h, float x, float y, float vx, float vy) noexcept {
    // Four half-planes, each f(t) = f0 + f1·t ≥ 0: behind the apex, before the back base, and
    // inside both legs. A millimetre of slack keeps a particle born on the apex inside.
    constexpr float slack = 1e-3F;
    const auto tan_a = static_cast<float>(h.trapezoid_tan_half_angle);
    const float along = static_cast<float>(h.stern_apex.x) - x;  // aft of the apex
    const float along_v = -vx;
    const float f0[4] = {along + slack, static_cast<float>(h.trapezoid_apex_to_back_m) - along,
                         along * tan_a - y + slack, along * tan_a + y + slack};
    const float f1[4] = {along_v, -along_v, along_v * tan_a - vy, along_v * tan_a + vy};
    float exit = 1e30F;
    for (int i = 0; i < 4; ++i) {
        if (f0[i] < 0.0F) return 0.0F;
        if (f1[i] < 0.0F) exit = std::min(exit, f0[i] / -f1[i]);
    }
    return exit;
}

WakeVessel::WakeVessel(std::string key, const VesselClass& cls, double time_s,
                       std::uint64_t run_seed, ParticlePool& pool, SimClock clock)
    : vessel_(std::move(key), cls, time_s),
      rng_(Rng::for_vessel(run_seed, vessel_.key())),
      pool_(&pool),
      clock_(clock),
      stores_{store_for(pool, cls, vessel_.hull(), Emitter::ship_wave, clock),
              store_for(pool, cls, vessel_.hull(), Emitter::bow, clock),
              store_for(pool, cls, vessel_.hull(), Emitter::stern, clock)},
      track_(track_for(cls, vessel_.hull())),
      fitted_revision_(vessel_.hull_revision()) {}

void WakeVessel::refit(std::uint32_t tick) {
    // The vessel's size or class changed: store rings sized for its new rates (their particles
    // kept), and a track ring for its longest pattern.
    const VesselClass& cls = vessel_.vessel_class();
    const HullGeometry& hull = vessel_.hull();
    for (int e = 0; e < emitter_count; ++e) {
        ParticleStore fresh = store_for(*pool_, cls, hull, static_cast<Emitter>(e), clock_);
        if (fresh.max_chunks() != stores_[e].max_chunks() ||
            fresh.max_life_ticks() != stores_[e].max_life_ticks()) {
            stores_[e].move_into(fresh, tick);
            stores_[e] = std::move(fresh);
        }
    }
    TrackHistory fresh = track_for(cls, hull);
    if (fresh.capacity() != track_.capacity() || fresh.spacing_m() != track_.spacing_m()) {
        track_ = std::move(fresh);
        anchor_path_m_ = 0.0;
    }
    fitted_revision_ = vessel_.hull_revision();
}

std::uint32_t WakeVessel::live_particles() const noexcept {
    std::uint32_t n = 0;
    for (const ParticleStore& s : stores_) n += s.live();
    return n;
}

Demand WakeVessel::demand() const noexcept {
    if (!vessel_.has_position() || !vessel_.has_heading()) return {};
    const VesselClass& cls = vessel_.vessel_class();
    const HullGeometry& hull = vessel_.hull();
    const double v =
        cls.paper() ? vessel_.speed_mps() : std::max(vessel_.speed_mps(), pattern_speed_mps_);
    // Rates and lives change only with the speed, the hull and the class: computed again only
    // when one of them did (every tick for a thousand vessels would cost a millisecond).
    if (v == demand_speed_ && vessel_.hull_revision() == demand_revision_ &&
        &cls == demand_class_) {
        return demand_;
    }
    demand_speed_ = v;
    demand_revision_ = vessel_.hull_revision();
    demand_class_ = &cls;
    Demand& d = demand_;
    d = {};
    for (int e = 0; e < emitter_count; ++e) {
        const auto em = static_cast<Emitter>(e);
        const double rate = emission_rate(cls, hull, em, v);
        d.births_per_s += rate;
        d.slots += rate * longest_life_s(cls, hull, em, v);
    }
    return d;
}

Lifetime WakeVessel::lifetime(Emitter e) const noexcept {
    const VesselClass& cls = vessel_.vessel_class();
    Lifetime life;
    life.inv_dt = static_cast<float>(clock_.rate_hz);
    life.max_life_ticks = stores_[static_cast<int>(e)].max_life_ticks();
    // The paper's stern particles "move in the trapezoid": they die leaving the one of their
    // birth pose. The physical mode's cannot leave it (docs/model.md §4).
    if (e == Emitter::stern && cls.paper()) life.region = &vessel_.hull();
    return life;
}

std::uint32_t WakeVessel::spawn_count(Emitter e, double rate_per_s, double dt_s) noexcept {
    double& carry = carry_[static_cast<int>(e)];
    // Level of detail: a share keep_ of the births is made, the rest counted as thinned.
    thinned_ += (1.0 - keep_) * rate_per_s * dt_s;
    carry += keep_ * rate_per_s * dt_s;
    const double whole = std::floor(carry);
    carry -= whole;
    // One tick never spawns more than the store could hold.
    const ParticleStore& store = stores_[static_cast<int>(e)];
    return static_cast<std::uint32_t>(
        std::min<double>(whole, store.max_chunks() * double{ParticlePool::chunk_particles}));
}

template <class Sampler>
void WakeVessel::emit(Emitter e, const Sampler& sampler, double rate_per_s, std::uint32_t tick,
                      double dt_s) noexcept {
    spawn_batch(stores_[static_cast<int>(e)], sampler, rng_, vessel_.pose(),
                spawn_count(e, rate_per_s, dt_s), tick, lifetime(e));
}

void WakeVessel::tick(std::uint32_t tick, double dt_s, double time_s) noexcept {
    advance(dt_s, time_s);
    retire_and_emit(tick, dt_s, time_s);
}

void WakeVessel::advance(double dt_s, double time_s) noexcept {
    // A stale vessel holds its last pose: dead reckoning it further would only invent a track.
    if (vessel_.phase(time_s) == VesselPhase::live) vessel_.advance(dt_s);
}

void WakeVessel::retire_and_emit(std::uint32_t tick, double dt_s, double time_s) noexcept {
    for (ParticleStore& s : stores_) s.retire(tick);
    if (vessel_.hull_revision() != fitted_revision_) refit(tick);
    const VesselClass& cls = vessel_.vessel_class();
    if (!cls.paper() && vessel_.has_position() && vessel_.has_heading()) {
        // The Kelvin source is the stem, and a pattern is laid out about the direction its
        // source moves: in a turn the stem moves at the heading plus the drift of a point L/2
        // ahead of the turning centre, atan(ω·L/2 / V) (0 on a straight course).
        const BodyVec stem = vessel_.pose().to_world(vessel_.hull().bow);
        const double drift = std::atan2(vessel_.rate_of_turn_radps() * vessel_.hull().bow.x,
                                        std::max(vessel_.speed_mps(), 0.01));
        track_.record(stem.x, stem.y, vessel_.pose().heading_rad + drift);
    }
    if (!cls.paper()) {
        emit_physical(tick, dt_s, time_s);
        return;
    }
    if (!vessel_.emitting(time_s)) {
        for (double& c : carry_) c = 0.0;
        return;
    }
    const double speed = vessel_.speed_mps();
    const HullGeometry& hull = vessel_.hull();
    emit(Emitter::ship_wave, ShipWaveSampler{cls, hull, speed},
         emission_rate(cls, hull, Emitter::ship_wave, speed), tick, dt_s);
    emit(Emitter::bow, BowSampler{cls, hull, speed}, emission_rate(cls, hull, Emitter::bow, speed),
         tick, dt_s);
    emit(Emitter::stern, SternSampler{cls, hull, speed},
         emission_rate(cls, hull, Emitter::stern, speed), tick, dt_s);
}

void WakeVessel::emit_physical(std::uint32_t tick, double dt_s, double time_s) noexcept {
    const VesselClass& cls = vessel_.vessel_class();
    const HullGeometry& hull = vessel_.hull();
    const bool can = vessel_.can_emit(time_s);
    const bool moving = can && vessel_.emitting(time_s);
    const double speed = vessel_.speed_mps();
    if (moving) {
        // Under way: the pattern's source is the stem now; its speed follows the ship's.
        pattern_speed_mps_ =
            pattern_speed_mps_ <= 0.0
                ? speed
                : pattern_speed_mps_ +
                      (speed - pattern_speed_mps_) * -std::expm1(-dt_s / cls.pattern_response_s);
        amplitude_ = 1.0;
        anchor_path_m_ = track_.path_m();
    } else if (can && amplitude_ > 0.0) {
        // Stopped: the pattern stays where the stem stopped, at the speed it had, and dies out.
        amplitude_ *= std::exp(-dt_s / cls.decay_s);
        if (amplitude_ < 0.02) amplitude_ = 0.0;
    } else {
        amplitude_ = 0.0;
    }
    if (amplitude_ <= 0.0) {
        pattern_speed_mps_ = 0.0;
        for (double& c : carry_) c = 0.0;
        return;
    }
    const double before = std::max(0.0, track_.path_m() - anchor_path_m_);
    const ShipWaveSampler waves{cls, hull, pattern_speed_mps_};
    const std::uint32_t n = spawn_count(
        Emitter::ship_wave,
        emission_rate(cls, hull, Emitter::ship_wave, pattern_speed_mps_) * amplitude_, dt_s);
    spawn_along_track(stores_[0], waves, rng_, track_.view(before), n, tick,
                      lifetime(Emitter::ship_wave));
    if (!moving) {
        carry_[1] = carry_[2] = 0.0;
        return;  // no bow wave and no propeller wash without way on
    }
    emit(Emitter::bow, BowSampler{cls, hull, speed}, emission_rate(cls, hull, Emitter::bow, speed),
         tick, dt_s);
    emit(Emitter::stern, SternSampler{cls, hull, speed},
         emission_rate(cls, hull, Emitter::stern, speed), tick, dt_s);
}

Fleet::Fleet(std::span<const VesselClass> classes, std::uint64_t seed, SimClock clock,
             std::uint64_t particle_budget, double births_budget_per_s)
    : classes_(classes),
      seed_(seed),
      clock_(clock),
      pool_(std::make_unique<ParticlePool>(particle_budget)),
      births_budget_per_s_(births_budget_per_s) {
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
    ++added_;
    vessels_.push_back(std::make_unique<WakeVessel>(std::string{key}, find_class(class_name),
                                                    time_s(), seed_, *pool_, clock_));
    index_.emplace(std::string{key}, vessels_.back().get());
    plan_.reserve(vessels_.size());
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
        refused_by_removed_[e] += v.store(static_cast<Emitter>(e)).refused();
        spawned_by_removed_[e] += v.store(static_cast<Emitter>(e)).spawned();
    }
    thinned_by_removed_ += v.thinned();
}

std::uint64_t Fleet::refused(Emitter e) const noexcept {
    std::uint64_t n = refused_by_removed_[static_cast<int>(e)];
    for (const auto& v : vessels_) n += v->store(e).refused();
    return n;
}

std::uint64_t Fleet::spawned(Emitter e) const noexcept {
    std::uint64_t n = spawned_by_removed_[static_cast<int>(e)];
    for (const auto& v : vessels_) n += v->store(e).spawned();
    return n;
}

std::uint64_t Fleet::thinned() const noexcept {
    std::uint64_t n = thinned_by_removed_;
    for (const auto& v : vessels_) n += v->thinned();
    return n;
}

void Fleet::observe(std::string_view key, const VesselObservation& obs) {
    vessel(key).vessel().observe(obs);
}

void Fleet::plan_budget() noexcept {
    // Level of detail (docs/model.md §6). Two budgets: the particle slots (memory: each store
    // holds rate × longest life and up to two chunks more, its newest, filling, and its
    // oldest, kept until its last particle dies; the vessels may plan 90 % of the pool) and
    // the births per second (CPU: the tick's cost is its births). If the vessels' demand would
    // pass either, every vessel but the priority ones keeps a share min(1, k·w) of its births,
    // w its weight (hull length over 100 m, over 1 + its distance in km from the first
    // priority vessel, or from the origin), k the largest that fits both.
    constexpr double chunk = ParticlePool::chunk_particles;
    const double room = 0.9 * static_cast<double>(pool_->budget_particles());
    double fixed_slots = 0.0;
    double fixed_births = 0.0;
    double focus_e = 0.0;
    double focus_n = 0.0;
    bool focused = false;
    plan_.clear();
    for (const auto& v : vessels_) {
        const Demand d = v->demand();
        const double overhead = d.slots > 0.0 ? 2.0 * emitter_count * chunk : 0.0;
        if (v->priority()) {
            fixed_slots += d.slots + overhead;
            fixed_births += d.births_per_s;
            if (!focused) {
                focus_e = v->vessel().pose().east_m;
                focus_n = v->vessel().pose().north_m;
                focused = true;
            }
        }
        plan_.push_back({v->priority() ? Demand{} : d, overhead, 0.0});
    }
    double flexible_slots = 0.0;
    double flexible_births = 0.0;
    for (std::size_t i = 0; i < vessels_.size(); ++i) {
        const WakeVessel& v = *vessels_[i];
        const double dist_km =
            std::hypot(v.vessel().pose().east_m - focus_e, v.vessel().pose().north_m - focus_n) /
            1000.0;
        plan_[i].weight = std::max(v.vessel().hull().length_m, 1.0) / 100.0 / (1.0 + dist_km);
        if (v.priority()) continue;
        flexible_slots += plan_[i].demand.slots + plan_[i].overhead;
        flexible_births += plan_[i].demand.births_per_s;
    }
    const double births_room = births_budget_per_s_;
    if (fixed_slots + flexible_slots <= room && fixed_births + flexible_births <= births_room) {
        for (const auto& v : vessels_) v->set_keep(1.0);
        return;
    }
    const double left_slots = std::max(room - fixed_slots, 0.0);
    const double left_births = std::max(births_room - fixed_births, 0.0);
    // Bisection on log k: what is kept grows with k. A vessel thinned to nothing frees its
    // chunks' overhead too.
    const auto fits = [&](double k) {
        double slots = 0.0;
        double births = 0.0;
        for (const Plan& p : plan_) {
            const double keep = std::min(1.0, k * p.weight);
            slots += keep * p.demand.slots + (keep > 1e-3 ? p.overhead : 0.0);
            births += keep * p.demand.births_per_s;
        }
        return slots <= left_slots && births <= left_births;
    };
    double lo = -40.0;
    double hi = 40.0;
    for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (fits(std::exp(mid)) ? lo : hi) = mid;
    }
    const double k = std::exp(lo);
    for (std::size_t i = 0; i < vessels_.size(); ++i) {
        WakeVessel& v = *vessels_[i];
        const double keep = std::min(1.0, k * plan_[i].weight);
        v.set_keep(v.priority() ? 1.0 : (keep > 1e-3 ? keep : 0.0));
    }
}

void Fleet::tick(Parallel* parallel) {
    advance(parallel);
    emit(parallel);
}

void Fleet::advance(Parallel* parallel) {
    begin_step();
    move_poses(parallel);
}

void Fleet::begin_step() {
    ++tick_;
    // Only the time since its last observation makes a vessel removable, and moving its pose
    // does not change that: the same vessels go before the poses move as after.
    const double now = time_s();
    const auto before = vessels_.size();
    std::erase_if(vessels_, [&](const std::unique_ptr<WakeVessel>& v) {
        if (v->vessel().phase(now) != VesselPhase::removable) return false;
        forget(*v);
        index_.erase(index_.find(v->vessel().key()));
        return true;
    });
    removed_ += before - vessels_.size();
}

void Fleet::move_poses(Parallel* parallel, const std::function<void(std::size_t)>& then) {
    const double now = time_s();
    // Each thread takes vessels in order (Parallel): the ones two ahead are asked for.
    const auto one = [&](std::size_t i) {
        if (i + 2 < vessels_.size()) vessels_[i + 2]->prefetch();
        vessels_[i]->advance(clock_.dt_s(), now);
        if (then) then(i);
    };
    for_each_index(parallel, vessels_.size(), one);
}

void Fleet::emit(Parallel* parallel, const std::function<void(std::size_t)>& then) {
    const double now = time_s();
    plan_budget();
    // Vessels are independent but for the pool's chunks: one per worker is the same as one
    // after another, bit for bit, as long as the pool has room (the plan keeps 10 % spare).
    const auto one = [&](std::size_t i) {
        // The vessel four ahead, then what its state points to two ahead.
        if (i + 4 < vessels_.size()) vessels_[i + 4]->prefetch();
        if (i + 2 < vessels_.size()) vessels_[i + 2]->prefetch_stores(tick_);
        vessels_[i]->retire_and_emit(tick_, clock_.dt_s(), now);
        if (then) then(i);
    };
    for_each_index(parallel, vessels_.size(), one);
}

}  // namespace wake::model
