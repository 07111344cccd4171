// The fleet's metric families; see fleet_metrics.hpp.
#include "model/fleet_metrics.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "metrics/registry.hpp"
#include "model/fleet.hpp"

namespace wake::model {

void add_fleet_metrics(metrics::Registry& registry, const Fleet& fleet) {
    using metrics::Type;
    registry.family("wake_vessels", Type::gauge, "Vessels tracked");
    registry.family("wake_live_particles", Type::gauge, "Live particles, per emitter");
    registry.family("wake_births_total", Type::counter, "Particles born, per emitter");
    registry.family("wake_births_refused_total", Type::counter,
                    "Particle births refused because a store or the particle budget had no room");
    registry.family("wake_births_thinned_total", Type::counter,
                    "Particle births left out by level of detail to keep within the budget");
    registry.family("wake_births_budget_per_second", Type::gauge,
                    "Particle births per second at most");
    registry.family("wake_particle_budget", Type::gauge,
                    "Particle slots the fleet may use (particle_budget)");
    registry.family("wake_particle_slots_in_use", Type::gauge,
                    "Particle slots held by the vessels' stores (whole chunks of 256)");
    registry.family("wake_vessel_births_thinned_total", Type::counter,
                    "Births left out by level of detail, for the 16 most thinned vessels");
    registry.add_collector([&fleet](metrics::Samples& m) {
        m.add("wake_vessels", static_cast<double>(fleet.vessels().size()));
        std::uint64_t live[emitter_count] = {};
        for (const auto& wv : fleet.vessels()) {
            for (int e = 0; e < emitter_count; ++e) {
                live[e] += wv->store(static_cast<Emitter>(e)).live();
            }
        }
        // A sample per emitter, labelled with its name.
        const auto per_emitter = [&](const char* name, auto value) {
            for (int e = 0; e < emitter_count; ++e) {
                const auto emitter = static_cast<Emitter>(e);
                m.add(name, static_cast<double>(value(emitter)),
                      std::string{"emitter=\""} + emitter_name(emitter) + "\"");
            }
        };
        per_emitter("wake_live_particles", [&](Emitter e) { return live[static_cast<int>(e)]; });
        per_emitter("wake_births_total", [&](Emitter e) { return fleet.spawned(e); });
        per_emitter("wake_births_refused_total", [&](Emitter e) { return fleet.refused(e); });
        m.add("wake_births_thinned_total", static_cast<double>(fleet.thinned()));
        m.add("wake_births_budget_per_second", fleet.births_budget_per_s());
        m.add("wake_particle_budget", static_cast<double>(fleet.pool().budget_particles()));
        m.add("wake_particle_slots_in_use", static_cast<double>(fleet.slots_in_use()));
        // The most thinned vessels, at most 16 lines whatever the fleet.
        std::vector<std::pair<std::uint64_t, const WakeVessel*>> thinned;
        for (const auto& wv : fleet.vessels()) {
            if (wv->thinned() > 0) thinned.emplace_back(wv->thinned(), wv.get());
        }
        const std::size_t top = std::min<std::size_t>(thinned.size(), 16);
        std::partial_sort(
            thinned.begin(), thinned.begin() + static_cast<std::ptrdiff_t>(top), thinned.end(),
            [](const auto& x, const auto& y) {
                return x.first > y.first ||
                       (x.first == y.first && x.second->vessel().key() < y.second->vessel().key());
            });
        for (std::size_t i = 0; i < top; ++i) {
            m.add("wake_vessel_births_thinned_total", static_cast<double>(thinned[i].first),
                  "vessel=\"" + metrics::escape(thinned[i].second->vessel().key()) + "\"");
        }
    });
}

}  // namespace wake::model
