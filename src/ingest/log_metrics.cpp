// A log's own metric family and summary line (candump:, file:): its clock's jumps.
#include "ingest/log_pacer.hpp"
#include "ingest/log_source.hpp"
#include "metrics/registry.hpp"

namespace wake::ingest {

void LogSource::add_metrics(metrics::Registry& registry, const std::string& label) const {
    registry.family("wake_log_clock_jumps_total", metrics::Type::counter,
                    "A log's stamps more than an hour from the one before, per log source and "
                    "direction (forward, backward): played as if no time had passed");
    registry.add_collector([this, label](metrics::Samples& m) {
        const LogClockStats c = clock_jumps();
        m.add("wake_log_clock_jumps_total", static_cast<double>(c.jumps_forward),
              label + ",direction=\"forward\"");
        m.add("wake_log_clock_jumps_total", static_cast<double>(c.jumps_backward),
              label + ",direction=\"backward\"");
    });
}

void LogSource::log_summary(const net::LogSink& log, const std::string& name) {
    // A log whose stamps jumped (log_pacer.hpp) plays on as if no time had passed: its timing
    // is not the recording's there, which is worth a warning, once per summary.
    const LogClockStats c = clock_jumps();
    const std::uint64_t jumps = c.jumps_forward + c.jumps_backward;
    if (jumps == jumps_logged_ || !log) return;
    log(net::LogLevel::warn,
        name + ": " + std::to_string(jumps) + " log clock jump" + (jumps == 1 ? "" : "s") +
            " since start (" + std::to_string(jumps - jumps_logged_) +
            " new; forward=" + std::to_string(c.jumps_forward) +
            ", backward=" + std::to_string(c.jumps_backward) + "): stamps more than " +
            std::to_string(static_cast<long long>(LogTimeline::max_jump_s)) +
            " s from the one before, played as if no time had passed");
    jumps_logged_ = jumps;
}

}  // namespace wake::ingest
