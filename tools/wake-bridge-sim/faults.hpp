// Faults a bridge network really has, injected on purpose so that the daemon's robustness
// can be tested against a known pattern: sentences lost (drop), damaged on the wire
// (corrupt: one character changed, so the checksum fails), delivered twice (dup) and out of
// order (reorder). Every draw comes from one seeded generator, so a seed reproduces a run's
// faults exactly.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/setup_error.hpp"
#include "model/rng.hpp"

namespace wake::bridge_sim {

/// Probabilities in [0, 1], each drawn once per sentence.
struct FaultRates {
    double drop = 0.0;
    double corrupt = 0.0;
    double dup = 0.0;
    double reorder = 0.0;

    [[nodiscard]] bool any() const noexcept {
        return drop > 0.0 || corrupt > 0.0 || dup > 0.0 || reorder > 0.0;
    }
};

/// Parses `drop=P,corrupt=P,dup=P,reorder=P` (any subset, any order), or says which item is
/// wrong (the message --faults prints).
[[nodiscard]] common::SetupResult<FaultRates> parse_faults(std::string_view spec);

// The pieces of a fault spec, shared with the Modbus faults' parser (modbus_faults.hpp).

/// A spec's `NAME=VALUE` items, views into the spec.
using FaultSpecItems = std::vector<std::pair<std::string_view, std::string_view>>;

/// The `NAME=VALUE` items of a comma-separated spec, in order; an item without '=' is refused
/// ("expected `form`, got '…'").
[[nodiscard]] common::SetupResult<FaultSpecItems> split_fault_spec(std::string_view spec,
                                                                   std::string_view form);

/// A probability in [0, 1] as a spec writes it ("0.25", "1"); anything else is refused
/// ("'`name`' needs a probability in [0, 1], got '…'").
[[nodiscard]] common::SetupResult<double> parse_probability(std::string_view name,
                                                            std::string_view text);

/// True with probability `p`: a draw in [0, 1) below p, so p = 1 always and p = 0 never. A
/// rate of 0 draws nothing, so adding a fault at rate 0 leaves the other faults' pattern alone.
[[nodiscard]] bool chance(model::Rng& rng, double p) noexcept;

struct FaultCounts {
    std::uint64_t offered = 0;  ///< sentences (or records) handed in
    std::uint64_t sent = 0;     ///< handed out, duplicates included
    std::uint64_t dropped = 0;
    std::uint64_t corrupted = 0;
    std::uint64_t duplicated = 0;
    std::uint64_t reordered = 0;  ///< swaps with the next one
};

/// Changes one character of `item` chosen by `pick`. A sentence (`$`/`!` … `*hh`) is changed
/// in its body, between the start character and `*`, by flipping the lowest bit: that changes
/// the XOR checksum by one, so it always fails, and keeps the character printable. Anything
/// else (a binary record) gets one bit flipped anywhere.
void corrupt_item(std::string& item, std::uint32_t pick) noexcept;

class FaultInjector {
public:
    FaultInjector(FaultRates rates, std::uint64_t seed) noexcept : rates_(rates), rng_(seed) {}

    /// The items of one step after faults: dropped ones gone, corrupted ones changed,
    /// duplicates right after their original, reordered ones swapped with their successor.
    [[nodiscard]] std::vector<std::string> apply(std::vector<std::string> items);

    [[nodiscard]] const FaultCounts& counts() const noexcept { return counts_; }

private:
    FaultRates rates_;
    model::Rng rng_;
    FaultCounts counts_;
};

}  // namespace wake::bridge_sim
