// The tracker's metric families: what it rejected or dropped itself, vessels out of range,
// evictions.
#pragma once

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::track {

class Tracker;

/// Declares them in `registry` (wake_rejects_total and wake_fields_dropped_total are shared
/// with the sources, which label theirs by source; the tracker's are source="tracker"), with a
/// collector reading `tracker` on the thread that feeds it.
void add_tracker_metrics(metrics::Registry& registry, const Tracker& tracker);

}  // namespace wake::track
