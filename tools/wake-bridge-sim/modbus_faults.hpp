// Faults a Modbus gateway really shows, injected on purpose so that a Modbus source's timeouts,
// retries, exception handling and reconnects can be tested against a known pattern: a request
// read and never answered (silent: a slave busy elsewhere, or a gateway whose serial side is
// dead), an exception reply (exception: slave device failure, code 4, unless given), a reply
// that comes late (slow), the connection closed under the client (drop, TCP), and an RTU reply
// whose CRC is wrong (crc: line noise). Drawn once per request from one seeded generator, so a
// seed reproduces a run's faults exactly, as the UDP faults (faults.hpp) are.
#pragma once

#include <chrono>
#include <cstdint>
#include <string_view>

#include "common/setup_error.hpp"
#include "model/rng.hpp"

namespace wake::bridge_sim {

/// Probabilities in [0, 1], each drawn per request where it can apply.
struct ModbusFaultRates {
    double silent = 0.0;
    double exception = 0.0;
    /// Modbus Application Protocol v1.1b3 §7: 4 is "slave device failure"; libmodbus sends the
    /// codes 1 to 11.
    std::uint8_t exception_code = 4;
    double slow = 0.0;
    std::chrono::milliseconds slow_delay{0};
    double drop = 0.0;  ///< TCP only: a serial line has no connection to close
    double crc = 0.0;   ///< RTU only: Modbus TCP has no CRC (TCP's own checksum guards it)

    [[nodiscard]] bool any() const noexcept {
        return silent > 0.0 || exception > 0.0 || slow > 0.0 || drop > 0.0 || crc > 0.0;
    }
};

/// Parses `silent=P,exception=P[:CODE],slow=MS[:P],drop=P,crc=P` (any subset, any order): P a
/// probability, CODE an exception code 1..11 (default 4), MS a delay of 1..60000 ms applied to
/// a reply with probability P (default 1); or which item is wrong (the message --modbus-faults
/// prints).
[[nodiscard]] common::SetupResult<ModbusFaultRates> parse_modbus_faults(std::string_view spec);

/// What becomes of one request.
enum class ModbusOutcome : std::uint8_t {
    reply,      ///< the normal reply (which may itself be an exception: a bad address, say)
    silent,     ///< read, never answered
    drop,       ///< the connection is closed without a reply
    exception,  ///< an exception reply with the rates' code
    bad_crc,    ///< the reply with one CRC byte flipped
};

struct ModbusFaultDecision {
    ModbusOutcome outcome = ModbusOutcome::reply;
    /// How long the reply waits (0: at once); never set for silent or drop.
    std::chrono::milliseconds delay{0};
};

class ModbusFaultInjector {
public:
    ModbusFaultInjector(ModbusFaultRates rates, std::uint64_t seed) noexcept
        : rates_(rates), rng_(seed) {}

    /// Draws one request's fate in a fixed order, each fault only where it can apply: silent,
    /// drop (if `can_drop`: a TCP connection), exception, bad CRC (if `can_corrupt`: an RTU read
    /// whose reply the server builds itself), then slow for whatever is answered.
    [[nodiscard]] ModbusFaultDecision decide(bool can_drop, bool can_corrupt) noexcept;

    [[nodiscard]] const ModbusFaultRates& rates() const noexcept { return rates_; }

private:
    ModbusFaultRates rates_;
    model::Rng rng_;
};

}  // namespace wake::bridge_sim
