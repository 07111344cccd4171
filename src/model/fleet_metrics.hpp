// The fleet's metric families: vessels, live particles, births, budgets and thinning.
#pragma once

namespace wake::metrics {
class Registry;
}  // namespace wake::metrics

namespace wake::model {

class Fleet;

/// Declares them in `registry`, with a collector reading `fleet` (on the thread that ticks it).
void add_fleet_metrics(metrics::Registry& registry, const Fleet& fleet);

}  // namespace wake::model
