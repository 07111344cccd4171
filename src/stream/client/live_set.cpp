// Live-set reconstruction from births; see live_set.hpp.
#include "stream/client/live_set.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <span>

#include "wake/v1/stream.pb.h"

namespace wake::client {

std::size_t LiveSet::Vessel::live() const noexcept {
    std::size_t n = 0;
    for (const auto& p : particles) n += p.size();
    return n;
}

const LiveSet::Vessel* LiveSet::find(std::string_view key) const noexcept {
    const auto it = index_.find(std::string{key});
    return it == index_.end() ? nullptr : &vessels_[it->second];
}

LiveSet::Vessel& LiveSet::vessel(std::string_view key) {
    const auto [it, added] = index_.try_emplace(std::string{key}, vessels_.size());
    if (added) vessels_.push_back({std::string{key}, {}});
    return vessels_[it->second];
}

std::size_t LiveSet::live() const noexcept {
    std::size_t n = 0;
    for (const Vessel& v : vessels_) n += v.live();
    return n;
}

void LiveSet::take(const v1::FleetState& fleet) {
    // Rebuilt in the FleetState's order; a vessel it does not list is gone with its particles.
    std::vector<Vessel> next;
    next.reserve(static_cast<std::size_t>(fleet.vessels_size()));
    std::vector<bool> kept(vessels_.size(), false);
    std::unordered_map<std::string, std::size_t> index;
    index.reserve(static_cast<std::size_t>(fleet.vessels_size()));
    for (const auto& fv : fleet.vessels()) {
        // A key listed twice (no server does so) is kept once.
        if (!index.try_emplace(fv.key(), next.size()).second) continue;
        const auto it = index_.find(fv.key());
        if (it != index_.end() && !kept[it->second]) {
            kept[it->second] = true;
            next.push_back(std::move(vessels_[it->second]));
        } else {
            next.push_back({fv.key(), {}});
        }
    }
    stats_.vessels_dropped +=
        static_cast<std::uint64_t>(std::count(kept.begin(), kept.end(), false));
    vessels_ = std::move(next);
    index_ = std::move(index);
}

void LiveSet::forget_all() {
    for (Vessel& v : vessels_) {
        for (auto& list : v.particles) list.clear();
    }
}

void LiveSet::advance_to(std::uint64_t tick) {
    for (Vessel& v : vessels_) {
        for (auto& list : v.particles) {
            std::erase_if(list, [tick](const Particle& p) { return p.death_tick <= tick; });
        }
    }
}

void LiveSet::take_vessel(const VesselBirths& births) {
    Vessel& v = vessel(births.key);
    if (births.live_set) {
        for (auto& list : v.particles) list.clear();
    }
    std::size_t at = 0;
    for (const BirthRun& r : births.runs) {
        auto& list = v.particles[static_cast<std::size_t>(r.emitter)];
        const std::span<const Particle> run = births.particles.subspan(at, r.count);
        list.insert(list.end(), run.begin(), run.end());
        at += r.count;
    }
}

LiveSet::Outcome LiveSet::take(const v1::BirthsFrame& births) {
    const Outcome outcome = sync_.take(births, *this);
    const BirthsSync::Stats& s = sync_.stats();
    stats_.births = s.births;
    stats_.resyncs = s.resyncs;
    stats_.vessel_sets = s.vessel_sets + s.snapshot_vessels;
    stats_.out_of_step = s.out_of_step;
    stats_.bad_messages = s.bad_messages;
    return outcome;
}

void LiveSet::positions(const Vessel& v, std::uint64_t tick, std::vector<float>& xyz) const {
    xyz.clear();
    xyz.reserve(v.live() * 3);
    const auto step = static_cast<float>(sync_.step_s());
    for (const auto& list : v.particles) {
        for (const Particle& p : list) {
            const Position at = position_at(p, tick, step);
            xyz.push_back(at.x);
            xyz.push_back(at.y);
            xyz.push_back(at.z);
        }
    }
}

void LiveSet::frame(v1::ParticleFrame& out) const {
    out.Clear();
    out.set_tick(tick());
    out.set_time_s(time_s());
    std::vector<float> xyz;
    for (const Vessel& v : vessels_) {
        v1::ParticleFrame_VesselParticles& w = *out.add_vessels();
        w.set_key(v.key);
        w.set_encoding(v1::ENCODING_FLOAT32);
        for (int e = 0; e < emitter_count; ++e) {
            bool open = false;
            std::uint64_t birth = 0;
            for (const Particle& p : v.particles[static_cast<std::size_t>(e)]) {
                if (open && p.birth_tick == birth) {
                    auto* run = w.mutable_runs(w.runs_size() - 1);
                    run->set_count(run->count() + 1);
                    continue;
                }
                open = true;
                birth = p.birth_tick;
                v1::ParticleFrame_Run& run = *w.add_runs();
                run.set_emitter(static_cast<v1::Emitter>(e));
                run.set_count(1);
                // As the server computes a run's age: ticks × step in double, then float.
                run.set_age_s(static_cast<float>(static_cast<double>(tick() - birth) * step_s()));
            }
        }
        positions(v, tick(), xyz);
        std::string& bytes = *w.mutable_positions();
        bytes.resize(xyz.size() * sizeof(float));
        for (std::size_t i = 0; i < xyz.size(); ++i) {
            const auto u = std::bit_cast<std::uint32_t>(xyz[i]);
            for (unsigned b = 0; b < 4; ++b) {
                bytes[i * 4 + b] = static_cast<char>((u >> (8U * b)) & 0xFFU);
            }
        }
    }
}

}  // namespace wake::client
