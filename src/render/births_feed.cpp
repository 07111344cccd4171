// The births stream → the renderer's fleet and particle uploads; see births_feed.hpp.
#include "render/births_feed.hpp"

#include <algorithm>

#include "wake/v1/stream.pb.h"

namespace wake::render {

std::string ViewVessel::label() const {
    if (!name.empty()) return name;
    if (mmsi != 0) return std::to_string(mmsi);
    return key;
}

BirthsFeed::BirthsFeed() : wheel_(wheel_ticks) {}

const ViewVessel* BirthsFeed::find(std::string_view key) const noexcept {
    const auto it = index_.find(std::string{key});
    return it == index_.end() ? nullptr : &vessels_[it->second];
}

void BirthsFeed::reset() {
    for (const auto& [key, slot] : slots_) invalidate(slot);
    slots_.clear();
    free_slots_.clear();
    vessels_.clear();
    index_.clear();
    pending_.clear();
    forget_live();
    have_tick_ = false;
    sync_.restart();
}

std::uint32_t BirthsFeed::slot_for(const std::string& key) {
    if (const auto it = slots_.find(key); it != slots_.end()) return it->second;
    std::uint32_t slot = 0;
    if (!free_slots_.empty()) {
        slot = free_slots_.back();
        free_slots_.pop_back();
    } else if (generations_.size() < max_slots) {
        slot = static_cast<std::uint32_t>(generations_.size());
        generations_.push_back(0);
        generations_changed_ = true;
    } else {
        ++stats_.vessels_without_slot;
        return static_cast<std::uint32_t>(max_slots);
    }
    slots_.emplace(key, slot);
    return slot;
}

void BirthsFeed::invalidate(std::uint32_t slot) {
    if (slot >= generations_.size()) return;
    generations_[slot] = (generations_[slot] + 1U) & 0xFFFFU;
    generations_changed_ = true;
}

void BirthsFeed::take(const v1::FleetState& fleet) {
    std::vector<ViewVessel> next;
    next.reserve(static_cast<std::size_t>(fleet.vessels_size()));
    std::unordered_map<std::string, std::size_t> index;
    index.reserve(static_cast<std::size_t>(fleet.vessels_size()));
    for (const auto& fv : fleet.vessels()) {
        if (!index.try_emplace(fv.key(), next.size()).second) continue;  // listed twice
        ViewVessel v;
        v.key = fv.key();
        v.mmsi = fv.mmsi();
        v.name = fv.name();
        v.has_position = fv.has_east_m() && fv.has_north_m();
        v.east_m = fv.east_m();
        v.north_m = fv.north_m();
        v.has_heading = fv.has_heading_deg();
        v.heading_deg = fv.heading_deg();
        v.has_speed = fv.has_speed_kn();
        v.speed_kn = fv.speed_kn();
        v.length_m = fv.length_m();
        v.beam_m = fv.beam_m();
        v.stale = fv.stale();
        v.emitting = fv.emitting();
        v.slot = slot_for(v.key);
        next.push_back(std::move(v));
    }
    // Vessels no longer listed: their particles go at once and their slots are free again.
    for (auto it = slots_.begin(); it != slots_.end();) {
        if (index.contains(it->first)) {
            ++it;
            continue;
        }
        invalidate(it->second);
        free_slots_.push_back(it->second);
        it = slots_.erase(it);
    }
    vessels_ = std::move(next);
    index_ = std::move(index);
    advance_to(fleet.tick());
    time_s_ = fleet.time_s();
}

void BirthsFeed::forget_live() {
    std::fill(wheel_.begin(), wheel_.end(), std::array<std::uint32_t, client::emitter_count>{});
    live_ = {};
}

void BirthsFeed::advance_to(std::uint64_t tick) {
    if (have_tick_ && tick > tick_ && tick - tick_ < wheel_ticks) {
        for (std::uint64_t t = tick_ + 1; t <= tick; ++t) {
            auto& due = wheel_[t % wheel_ticks];
            for (std::size_t e = 0; e < due.size(); ++e) {
                live_[e] -= std::min<std::uint64_t>(live_[e], due[e]);
            }
            due = {};
        }
    } else if (have_tick_ && tick != tick_) {
        // Back in time, or a jump past the wheel: whatever it counted has died by now.
        forget_live();
    }
    tick_ = tick;
    have_tick_ = true;
}

void BirthsFeed::append(std::uint32_t slot, const client::Particle& p, client::Emitter e) {
    const auto k = static_cast<std::size_t>(e);
    ++stats_.births_by_emitter[k];
    if (p.death_tick <= tick_) return;  // dead already: nothing to draw
    const std::uint64_t left = std::min<std::uint64_t>(p.death_tick - tick_, wheel_ticks - 1);
    ++wheel_[(tick_ + left) % wheel_ticks][k];
    ++live_[k];
    if (slot >= generations_.size()) return;
    pending_.push_back({p.x0, p.y0, p.z0, p.vx, p.vy, p.vz, p.az,
                        static_cast<std::uint32_t>(p.birth_tick),
                        static_cast<std::uint32_t>(p.death_tick),
                        vessel_tag(slot, generations_[slot]), static_cast<std::uint32_t>(e)});
}

void BirthsFeed::forget_all() {
    for (const auto& [key, slot] : slots_) invalidate(slot);
    forget_live();
    pending_.clear();
}

void BirthsFeed::take_vessel(const VesselBirths& births) {
    const std::uint32_t slot = slot_for(births.key);
    // A snapshot's vessels were all invalidated by forget_all(); once is enough.
    if (births.live_set && !births.in_snapshot) invalidate(slot);
    std::size_t at = 0;
    for (const client::BirthRun& r : births.runs) {
        for (const client::Particle& p : births.particles.subspan(at, r.count)) {
            append(slot, p, r.emitter);
        }
        at += r.count;
    }
}

BirthsFeed::Outcome BirthsFeed::take(const v1::BirthsFrame& births) {
    const Outcome outcome = sync_.take(births, *this);
    if (outcome != Outcome::out_of_step) {
        time_s_ = births.time_s();
        if (births.step_s() > 0.0) step_s_ = births.step_s();
    }
    const client::BirthsSync::Stats& s = sync_.stats();
    stats_.births = s.births + s.live_set_particles;
    stats_.resyncs = s.resyncs;
    stats_.vessel_sets = s.vessel_sets;
    stats_.out_of_step = s.out_of_step;
    stats_.bad_messages = s.bad_messages;
    return outcome;
}

}  // namespace wake::render
