// A Modbus master's metric families (modbus-tcp:, modbus-rtu:): each lists the sources that
// poll, so a feed of another kind adds nothing to them.
#include "ingest/modbus_source.hpp"
#include "metrics/registry.hpp"

namespace wake::ingest {

void ModbusSource::add_metrics(metrics::Registry& registry, const std::string& label) const {
    using metrics::Type;
    registry.family("wake_modbus_polls_total", Type::counter,
                    "Rounds of a register map's reads, per Modbus source");
    registry.family("wake_modbus_requests_total", Type::counter,
                    "Read requests sent, retries included");
    registry.family("wake_modbus_responses_total", Type::counter,
                    "Read requests answered with data");
    registry.family("wake_modbus_timeouts_total", Type::counter,
                    "Read requests unanswered within the timeout");
    registry.family("wake_modbus_crc_errors_total", Type::counter,
                    "RTU answers whose CRC was wrong");
    registry.family("wake_modbus_link_errors_total", Type::counter,
                    "Requests the connection or line failed under");
    registry.family("wake_modbus_response_seconds_sum", Type::counter,
                    "Round trips of the answered requests, summed (seconds)");
    registry.family("wake_modbus_bad_responses_total", Type::counter,
                    "Answers not to the request sent, never applied, per Modbus source and reason");
    registry.family("wake_modbus_exceptions_total", Type::counter,
                    "Exception answers, per Modbus source and exception code as sent (0..255)");
    registry.add_collector([this, label](metrics::Samples& m) {
        const ModbusStats s = modbus_stats();
        m.add("wake_modbus_polls_total", static_cast<double>(s.polls), label);
        m.add("wake_modbus_requests_total", static_cast<double>(s.requests), label);
        m.add("wake_modbus_responses_total", static_cast<double>(s.responses), label);
        m.add("wake_modbus_timeouts_total", static_cast<double>(s.timeouts), label);
        m.add("wake_modbus_crc_errors_total", static_cast<double>(s.crc_errors), label);
        m.add("wake_modbus_link_errors_total", static_cast<double>(s.link_errors), label);
        m.add("wake_modbus_response_seconds_sum", static_cast<double>(s.response_ns_sum) / 1e9,
              label);
        for (std::size_t r = 0; r < codec::modbus::mismatch_count; ++r) {
            const auto why = static_cast<codec::modbus::Mismatch>(r);
            m.add("wake_modbus_bad_responses_total", static_cast<double>(s.bad_responses[r]),
                  label + ",reason=\"" + std::string{codec::modbus::mismatch_name(why)} + "\"");
        }
        // Only the codes a slave sent: at most 256 labels a source, whatever it sends.
        for (std::size_t c = 0; c < s.exceptions.size(); ++c) {
            if (s.exceptions[c] == 0) continue;
            m.add("wake_modbus_exceptions_total", static_cast<double>(s.exceptions[c]),
                  label + ",code=\"" + std::to_string(c) + "\"");
        }
    });
}

}  // namespace wake::ingest
