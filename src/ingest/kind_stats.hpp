// The counters only some kinds of source have, as the daemon reads them through
// Source::kind_stats(): a Modbus master's requests and a log's clock jumps.
//
// Each kind counts them in a class of its own (ModbusCounters in modbus_source.hpp,
// LogClockCounters in log_source.hpp); what crosses threads is this plain copy, as SourceStats
// is for the counters every source has.
#pragma once

#include <array>
#include <cstdint>
#include <variant>

#include "codec/modbus_frame.hpp"

namespace wake::ingest {

/// What a Modbus master (modbus-tcp:, modbus-rtu:) asked and how each request ended.
struct ModbusStats {
    std::uint64_t polls = 0;      ///< rounds of the map's reads
    std::uint64_t requests = 0;   ///< read requests sent, retries included
    std::uint64_t responses = 0;  ///< answered with data
    std::uint64_t timeouts = 0;
    std::uint64_t crc_errors = 0;   ///< RTU answers with a wrong CRC
    std::uint64_t link_errors = 0;  ///< the connection or line failed under a request
    /// Answers not to the request sent, by codec::modbus::Mismatch.
    std::array<std::uint64_t, codec::modbus::mismatch_count> bad_responses{};
    /// Exception answers by their code as sent, 0..255: v1.1b3 §7 defines 1..11, but a slave
    /// may send any byte, and each is counted as what it is.
    std::array<std::uint64_t, 256> exceptions{};
    /// Round trips of the requests answered with data, summed.
    std::uint64_t response_ns_sum = 0;
};

/// A log's clock (candump:, file:): its stamps that jumped further than the bound, forward or
/// back (ingest/log_pacer.hpp, LogTimeline).
struct LogClockStats {
    std::uint64_t jumps_forward = 0;
    std::uint64_t jumps_backward = 0;
};

/// A source's own counters, by its kind: none (monostate) for a kind with nothing beyond
/// SourceStats.
using KindStats = std::variant<std::monostate, ModbusStats, LogClockStats>;

}  // namespace wake::ingest
