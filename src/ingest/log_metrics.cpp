// A log's metric family (candump:, file:): its clock's jumps.
#include "ingest/log_source.hpp"
#include "metrics/registry.hpp"

namespace wake::ingest {

void LogSource::add_metrics(metrics::Registry& registry, const std::string& label) const {
    registry.family("wake_log_clock_jumps_total", metrics::Type::counter,
                    "A log's stamps more than an hour from the one before, per log source and "
                    "direction (forward, backward): played as if no time had passed");
    registry.add_collector([this, label](metrics::Samples& m) {
        const SourceStats stats = this->stats();
        if (!stats.log_clock) return;
        m.add("wake_log_clock_jumps_total", static_cast<double>(stats.log_clock->jumps_forward),
              label + ",direction=\"forward\"");
        m.add("wake_log_clock_jumps_total", static_cast<double>(stats.log_clock->jumps_backward),
              label + ",direction=\"backward\"");
    });
}

}  // namespace wake::ingest
