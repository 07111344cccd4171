// Modbus fault injection; see modbus_faults.hpp.
#include "modbus_faults.hpp"

#include <charconv>
#include <optional>
#include <string>
#include <utility>

#include "faults.hpp"

namespace wake::bridge_sim {
namespace {

/// An integer in [lo, hi] that is the whole of `text`, or nothing.
std::optional<unsigned> parse_integer(std::string_view text, unsigned lo, unsigned hi) noexcept {
    unsigned v = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc{} || end != text.data() + text.size() || v < lo || v > hi) {
        return std::nullopt;
    }
    return v;
}

/// `value` split at its first ':' into the part before and, if there is one, the part after.
std::pair<std::string_view, std::optional<std::string_view>> split_colon(std::string_view value) {
    const std::size_t colon = value.find(':');
    if (colon == std::string_view::npos) return {value, std::nullopt};
    return {value.substr(0, colon), value.substr(colon + 1)};
}

/// The longest delay a slow reply may have: a minute is past every client's timeout.
constexpr unsigned max_slow_ms = 60000;
/// Exception codes libmodbus's modbus_reply_exception sends (MODBUS_EXCEPTION_ILLEGAL_FUNCTION
/// .. MODBUS_EXCEPTION_GATEWAY_TARGET).
constexpr unsigned max_exception_code = 11;

}  // namespace

common::SetupResult<ModbusFaultRates> parse_modbus_faults(std::string_view spec) {
    auto items = split_fault_spec(spec, "NAME=VALUE");
    if (!items) return std::move(items).error();
    ModbusFaultRates rates;
    // A probability into `out`, or why not: the first failure ends the parse.
    const auto probability = [](std::string_view name, std::string_view text,
                                double& out) -> common::SetupResult<> {
        auto p = parse_probability(name, text);
        if (!p) return std::move(p).error();
        out = *p;
        return {};
    };
    for (const auto& [name, value] : *items) {
        const auto [head, tail] = split_colon(value);
        const bool simple = name == "silent" || name == "drop" || name == "crc";
        if (simple && tail) {
            return common::SetupError{"'" + std::string(name) +
                                      "' takes a probability alone, got '" + std::string(value) +
                                      "'"};
        }
        common::SetupResult<> read;
        if (name == "silent") {
            read = probability(name, value, rates.silent);
        } else if (name == "drop") {
            read = probability(name, value, rates.drop);
        } else if (name == "crc") {
            read = probability(name, value, rates.crc);
        } else if (name == "exception") {
            read = probability(name, head, rates.exception);
            if (read && tail) {
                const std::optional<unsigned> code = parse_integer(*tail, 1, max_exception_code);
                if (!code) {
                    return common::SetupError{
                        "'exception' needs an exception code 1..11 after ':', got '" +
                        std::string(*tail) + "'"};
                }
                rates.exception_code = static_cast<std::uint8_t>(*code);
            }
        } else if (name == "slow") {
            const std::optional<unsigned> ms = parse_integer(head, 1, max_slow_ms);
            if (!ms) {
                return common::SetupError{"'slow' needs a delay of 1..60000 ms, got '" +
                                          std::string(head) + "'"};
            }
            rates.slow_delay = std::chrono::milliseconds{*ms};
            rates.slow = 1.0;
            if (tail) read = probability(name, *tail, rates.slow);
        } else {
            return common::SetupError{"unknown fault '" + std::string(name) +
                                      "' (silent, exception, slow, drop, crc)"};
        }
        if (!read) return std::move(read).error();
    }
    return rates;
}

ModbusFaultDecision ModbusFaultInjector::decide(bool can_drop, bool can_corrupt) noexcept {
    ModbusFaultDecision d;
    if (chance(rng_, rates_.silent)) {
        d.outcome = ModbusOutcome::silent;
        return d;
    }
    if (can_drop && chance(rng_, rates_.drop)) {
        d.outcome = ModbusOutcome::drop;
        return d;
    }
    if (chance(rng_, rates_.exception)) {
        d.outcome = ModbusOutcome::exception;
    } else if (can_corrupt && chance(rng_, rates_.crc)) {
        d.outcome = ModbusOutcome::bad_crc;
    }
    if (chance(rng_, rates_.slow)) d.delay = rates_.slow_delay;
    return d;
}

}  // namespace wake::bridge_sim
