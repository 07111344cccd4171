// Gathering the model's particle rings into a snapshot; see snapshot.hpp.
#include "stream/snapshot.hpp"

#include <algorithm>

#include "model/fleet.hpp"
#include "model/geo_frame.hpp"
#include "stream/births_encoder.hpp"
#include "stream/encoder.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {

SnapshotVessel& Snapshot::add_vessel() {
    if (size_ == slots_.size()) slots_.emplace_back();
    return slots_[size_++];
}

std::size_t Snapshot::particle_count() const noexcept {
    std::size_t n = 0;
    for (const SnapshotVessel& v : vessels()) n += v.particle_count();
    return n;
}

namespace {

// The live particles that `for_each(e, fn)` gives per emitter e, `live` of them in all,
// evaluated at `tick` into `out`'s positions and runs.
template <class ForEach>
void gather(const ForEach& for_each, std::size_t live, std::uint32_t tick, double dt_s,
            SnapshotVessel& out) {
    out.runs.clear();
    // Live counts move from tick to tick (spray falls back into the sea early), so reserving
    // the live count would reallocate whenever it rose by one: half as much again is kept, so a
    // steady wake costs no allocation, and a vessel slot holds no more than its wake needs.
    if (out.xyz.capacity() < 3 * live) {
        out.xyz.clear();
        out.xyz.reserve(3 * (live + live / 2));
    }
    out.xyz.resize(3 * live);
    float* xyz = out.xyz.data();
    std::size_t n = 0;
    const auto dt = static_cast<float>(dt_s);
    for (int e = 0; e < model::emitter_count; ++e) {
        const auto emitter = static_cast<model::Emitter>(e);
        bool open = false;  // is runs.back() this store's, still growing?
        std::uint32_t run_birth = 0;
        // Positions are evaluated here, for the frame: the model keeps launch states only.
        for_each(e, [&](const model::Particle& p) {
            if (n == live) return;  // the stores' live counts are exact: never taken
            const model::Particle::Position at = p.at(tick, dt);
            xyz[3 * n] = at.x;
            xyz[3 * n + 1] = at.y;
            xyz[3 * n + 2] = at.z;
            ++n;
            if (open && p.birth_tick == run_birth) {
                ++out.runs.back().count;
                return;
            }
            run_birth = p.birth_tick;
            open = true;
            // Ticks are unsigned and births never lie ahead of the current tick.
            const double age_s = static_cast<double>(tick - run_birth) * dt_s;
            out.runs.push_back({emitter, 1U, static_cast<float>(age_s)});
        });
    }
    out.xyz.resize(3 * n);
}

}  // namespace

void fill_particles(const model::WakeVessel& v, std::uint32_t tick, double dt_s,
                    SnapshotVessel& out) {
    std::size_t live = 0;
    for (int e = 0; e < model::emitter_count; ++e) {
        live += v.store(static_cast<model::Emitter>(e)).live();
    }
    gather([&](int e,
               const auto& fn) { v.store(static_cast<model::Emitter>(e)).for_each_live(tick, fn); },
           live, tick, dt_s, out);
}

void fill_particles(const model::ParticlePool& pool,
                    const std::array<model::ParticleStore::View, model::emitter_count>& views,
                    std::uint32_t tick, double dt_s, SnapshotVessel& out) {
    std::size_t live = 0;
    for (const auto& view : views) live += view.live;
    gather(
        [&](int e, const auto& fn) {
            model::ParticleStore::for_each_live(pool, views[static_cast<std::size_t>(e)], tick, fn);
        },
        live, tick, dt_s, out);
}

void fill_kinematics(const model::WakeVessel& v, const model::GeoFrame* frame, double time_s,
                     SnapshotVessel& out) {
    const model::Vessel& vessel = v.vessel();
    const model::Pose& pose = vessel.pose();
    out.key = vessel.key();
    out.has_position = vessel.has_position();
    out.has_heading = vessel.has_heading();
    out.has_speed = vessel.has_speed();
    out.east_m = pose.east_m;
    out.north_m = pose.north_m;
    if (frame != nullptr) {
        const model::Geodetic g = frame->to_geodetic({pose.east_m, pose.north_m, 0.0});
        out.lat_deg = g.lat_deg;
        out.lon_deg = g.lon_deg;
    }
    out.heading_deg = model::wrap_two_pi(pose.heading_rad) / model::deg_to_rad;
    // wrap_two_pi may round 2π − ε up to exactly 360 after the division.
    if (out.heading_deg >= 360.0) out.heading_deg = 0.0;
    out.speed_kn = vessel.speed_mps() / model::knot_mps;
    out.length_m = vessel.hull().length_m;
    out.beam_m = vessel.hull().beam_m;
    out.age_s = time_s - vessel.last_update_s();
    out.stale = vessel.phase(time_s) != model::VesselPhase::live;
    out.emitting = vessel.emitting(time_s);
}

void fill_births(const model::WakeVessel& v, std::uint32_t tick, LaunchSet& out) {
    out.clear();
    for (int e = 0; e < model::emitter_count; ++e) {
        const model::ParticleStore& s = v.store(static_cast<model::Emitter>(e));
        const std::size_t before = out.particles.size();
        s.for_each_birth(tick, [&](const model::Particle& p) { out.particles.push_back(p); });
        out.counts[static_cast<std::size_t>(e)] =
            static_cast<std::uint32_t>(out.particles.size() - before);
    }
}

void fill_live(const model::WakeVessel& v, std::uint32_t tick, LaunchSet& out) {
    out.clear();
    out.particles.reserve(v.live_particles());
    for (int e = 0; e < model::emitter_count; ++e) {
        const model::ParticleStore& s = v.store(static_cast<model::Emitter>(e));
        const std::size_t before = out.particles.size();
        s.for_each_live(tick, [&](const model::Particle& p) { out.particles.push_back(p); });
        out.counts[static_cast<std::size_t>(e)] =
            static_cast<std::uint32_t>(out.particles.size() - before);
    }
}

namespace {

std::uint64_t spawned(const model::WakeVessel& v) noexcept {
    std::uint64_t n = 0;
    for (int e = 0; e < model::emitter_count; ++e) {
        n += v.store(static_cast<model::Emitter>(e)).spawned();
    }
    return n;
}

// Whether `v`'s births at `tick` build on what the previous fill saw of it. The stores count
// every birth they accepted, so between two consecutive ticks the count grows by exactly this
// tick's births, unless the vessel is a new one under the same key (its count starts again);
// a refit moves the live particles into new stores and may drop some, and only follows a hull
// revision.
bool continues(const BirthsContinuity* was, const model::WakeVessel& v, std::uint32_t tick,
               std::size_t births) noexcept {
    return was != nullptr && was->tick + 1U == tick &&
           was->hull_revision == v.vessel().hull_revision() && was->spawned + births == spawned(v);
}

}  // namespace

void begin_fleet_fill(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                      bool fleet_parts) {
    out.time_s = fleet.time_s();
    out.tick = fleet.tick_count();
    out.step_s = fleet.clock().dt_s();
    if (frame != nullptr) {
        out.origin_lat_deg = frame->origin().lat_deg;
        out.origin_lon_deg = frame->origin().lon_deg;
    }
    out.has_births = false;
    out.has_live_sets = false;
    out.clear();
    for (std::size_t i = 0; i < fleet.vessels().size(); ++i) (void)out.add_vessel();
    out.births_part_encodings.clear();
    out.has_fleet_parts = fleet_parts;
}

namespace {

// The slot two ahead of the one being filled, asked for in time (see model::Parallel).
void prefetch_slot(std::span<SnapshotVessel> slots, std::size_t i) noexcept {
    if (i + 2 >= slots.size()) return;
    const auto* p = reinterpret_cast<const char*>(&slots[i + 2]);
    for (std::size_t k = 0; k < sizeof(SnapshotVessel); k += 64) __builtin_prefetch(p + k, 1);
}

}  // namespace

void fill_fleet_vessel(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                       std::size_t i, const VesselAnnotator& annotate) {
    prefetch_slot(out.vessels(), i);
    SnapshotVessel& sv = out.vessels()[i];
    fill_kinematics(*fleet.vessels()[i], frame, out.time_s, sv);
    sv.mmsi = 0;
    if (!annotate) {
        sv.name.clear();
        sv.sources.clear();
        sv.labels_revision = 0;
        sv.position_is_antenna = false;
    }
    sv.xyz.clear();
    sv.runs.clear();
    sv.births.clear();
    sv.live.clear();
    sv.has_live = false;
    sv.births_continue = false;
    // births_parts are left as they are, for their memory: the fill with births rewrites them,
    // and without one Snapshot::births_part_encodings says there are none.
    if (annotate) annotate(i, sv);
    if (out.has_fleet_parts) {
        encode_fleet_part(sv, sv.fleet_part);
    } else {
        sv.fleet_part.clear();
    }
}

void fill_fleet(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                model::Parallel* parallel, const VesselAnnotator& annotate, bool fleet_parts) {
    begin_fleet_fill(fleet, frame, out, fleet_parts);
    model::for_each_index(parallel, out.vessels().size(), [&](std::size_t i) {
        fill_fleet_vessel(fleet, frame, out, i, annotate);
    });
}

WakesFill::WakesFill(const model::Fleet& fleet, Snapshot& out, SnapshotContent content)
    : fleet_(fleet),
      out_(out),
      content_(std::move(content)),
      tick_(fleet.tick_count()),
      dt_s_(fleet.clock().dt_s()),
      n_(std::min(fleet.vessels().size(), out.vessels().size())) {
    out.has_births = content_.births;
    out.has_live_sets = content_.births && content_.live_sets;
    // What each vessel's births build on: while the fleet's vessels are the ones of the last
    // fill with births, in the same order, each slot holds its own vessel's; otherwise they
    // are looked up by key before the threads start (they overwrite the slots').
    const Snapshot::BirthsFill& last = out.births_fill();
    by_slot_ = last.slots == n_ && last.roster_revision == fleet.roster_revision() && n_ > 0;
    std::unordered_map<std::string, BirthsContinuity>& by_key = out.continuity_by_key();
    std::vector<const BirthsContinuity*>& was = out.continuity_scratch();
    by_key.clear();
    was.clear();
    const std::span<SnapshotVessel> slots = out.vessels();
    if (content_.births && !by_slot_) {
        const std::span<SnapshotVessel> all = out.all_slots();
        for (std::size_t i = 0; i < std::min(last.slots, all.size()); ++i) {
            by_key.emplace(all[i].births_key, all[i].births_seen);
        }
        was.assign(n_, nullptr);
        for (std::size_t i = 0; i < n_; ++i) {
            const auto it = by_key.find(slots[i].key);
            if (it != by_key.end()) was[i] = &it->second;
        }
    }
    // Assigned in place (a conditional expression would copy into a new vector first).
    if (content_.births) {
        out.births_part_encodings = content_.births_encodings;
    } else {
        out.births_part_encodings.clear();
    }
}

void WakesFill::vessel(std::size_t i) const {
    if (i >= n_) return;
    prefetch_slot(out_.vessels(), i);
    const model::WakeVessel& wv = *fleet_.vessels()[i];
    SnapshotVessel& sv = out_.vessels()[i];
    if (content_.positions) fill_particles(wv, tick_, dt_s_, sv);
    if (!content_.births) return;
    fill_births(wv, tick_, sv.births);
    const BirthsContinuity* before = by_slot_
                                         ? (sv.births_key == sv.key ? &sv.births_seen : nullptr)
                                         : out_.continuity_scratch()[i];
    sv.births_continue = continues(before, wv, tick_, sv.births.particles.size());
    // Only vessels of this tick are remembered: a key gone for a tick and back starts again.
    sv.births_key = sv.key;
    sv.births_seen = {tick_, wv.vessel().hull_revision(), spawned(wv)};
    if (content_.live_sets || !sv.births_continue ||
        live_set_turn(sv.key, tick_, content_.live_set_every)) {
        fill_live(wv, tick_, sv.live);
        sv.has_live = true;
    }
    // This vessel's entry of the tick's BirthsFrame in each layout asked for, encoded here
    // while its births are at hand (FrameEncoder puts the frame together).
    thread_local v1::BirthsFrame scratch;
    static const LaunchSet none;
    sv.births_parts.resize(content_.births_encodings.size());
    for (std::size_t k = 0; k < content_.births_encodings.size(); ++k) {
        std::string& part = sv.births_parts[k];
        part.clear();
        const bool whole = !sv.births_continue;
        if (!whole && sv.births.particles.empty()) continue;
        scratch.clear_vessels();
        encode_vessel_births(sv.key, whole ? (sv.has_live ? sv.live : none) : sv.births, tick_,
                             out_.step_s, whole, content_.births_encodings[k],
                             *scratch.add_vessels());
        scratch.AppendToString(&part);  // only field 5 is set: the vessel's entry
    }
    sv.live_parts.resize(content_.live_parts ? content_.births_encodings.size() : 0);
    for (std::size_t k = 0; k < sv.live_parts.size(); ++k) {
        std::string& part = sv.live_parts[k];
        part.clear();
        if (!sv.has_live) continue;
        scratch.clear_vessels();
        encode_vessel_births(sv.key, sv.live, tick_, out_.step_s, true,
                             content_.births_encodings[k], *scratch.add_vessels());
        scratch.AppendToString(&part);
    }
}

bool live_set_turn(std::string_view key, std::uint64_t tick, std::uint32_t every) noexcept {
    if (every == 0) return false;
    // FNV-1a, 64 bits (its offset basis and prime).
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const char c : key) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    return (tick + h) % every == 0;
}

void WakesFill::finish() {
    out_.births_fill() = content_.births ? Snapshot::BirthsFill{fleet_.roster_revision(), n_}
                                         : Snapshot::BirthsFill{};
}

void fill_wakes(const model::Fleet& fleet, Snapshot& out, SnapshotContent content,
                model::Parallel* parallel) {
    WakesFill fill{fleet, out, std::move(content)};
    model::for_each_index(parallel, fleet.vessels().size(), [&](std::size_t i) { fill.vessel(i); });
    fill.finish();
}

void fill_snapshot(const model::Fleet& fleet, const model::GeoFrame* frame, Snapshot& out,
                   SnapshotContent content) {
    fill_fleet(fleet, frame, out);
    fill_wakes(fleet, out, content);
}

}  // namespace wake::stream
