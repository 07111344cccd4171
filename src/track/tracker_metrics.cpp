// The tracker's metric families; see tracker_metrics.hpp.
#include "track/tracker_metrics.hpp"

#include <string>

#include "metrics/registry.hpp"
#include "track/tracker.hpp"

namespace wake::track {

void add_tracker_metrics(metrics::Registry& registry, const Tracker& tracker) {
    using metrics::Type;
    registry.family("wake_rejects_total", Type::counter, "Rejected input, per source and reason");
    registry.family("wake_fields_dropped_total", Type::counter,
                    "Fields dropped as out of range or a sentinel while the rest of their sentence "
                    "or message was kept, per source, field and reason");
    registry.family("wake_vessels_beyond_radius", Type::gauge,
                    "Vessels farther from the origin than world_radius_km: tracked, not emitting");
    registry.family("wake_vessel_evictions_total", Type::counter,
                    "Vessels evicted to stay within max_vessels");
    registry.family("wake_vessel_removals_total", Type::counter,
                    "Vessels dropped because their sender said they left (DIS)");
    registry.add_collector([&tracker](metrics::Samples& m) {
        for (std::size_t r = 0; r < reject_reason_count; ++r) {
            if (tracker.rejects()[r] == 0) continue;
            m.add("wake_rejects_total", static_cast<double>(tracker.rejects()[r]),
                  std::string{"source=\"tracker\",reason=\""} +
                      reject_reason_name(static_cast<RejectReason>(r)) + "\"");
        }
        // Values no vessel has (120 kn, a heading of 400°) that reached it.
        for (std::size_t f = 0; f < codec::dropped_field_count; ++f) {
            if (tracker.field_drops()[f] == 0) continue;
            m.add("wake_fields_dropped_total", static_cast<double>(tracker.field_drops()[f]),
                  std::string{"source=\"tracker\",field=\""} +
                      std::string{codec::dropped_field_name(static_cast<codec::DroppedField>(f))} +
                      "\",reason=\"out_of_range\"");
        }
        m.add("wake_vessels_beyond_radius", static_cast<double>(tracker.beyond_radius()));
        m.add("wake_vessel_evictions_total", static_cast<double>(tracker.evictions()));
        m.add("wake_vessel_removals_total", static_cast<double>(tracker.removals()));
    });
}

}  // namespace wake::track
