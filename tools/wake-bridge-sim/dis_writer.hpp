// --dis HOST:PORT: the scenario's vessels as a simulator federated over DIS publishes them, one
// Entity State PDU (IEEE 1278.1, version 7 or 6) per vessel per step, encoded by the codec's
// encoder, and a last one marking each deactivated when the run ends (as a simulation that
// leaves the exercise does), what waked's dis:// source reads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "codec/dis.hpp"
#include "proto_writer.hpp"

namespace wake::bridge_sim {

struct DisWriterOptions {
    std::uint8_t version = 7;
    std::uint8_t exercise = 1;
    std::uint16_t site = 1;
    std::uint16_t application = 1;
};

class DisWriter {
public:
    explicit DisWriter(DisWriterOptions options) : options_(options) {}

    /// The PDU of vessel `index` (entity `index + 1`) in `state`, of AIS ship type
    /// `ship_type` (its entity type the default table's first for that type), at `time_s`
    /// simulated seconds (the PDU's relative timestamp). `deactivated`: the last one.
    [[nodiscard]] codec::dis::EntityState entity_state(std::size_t index,
                                                       const ShipStateFields& state, int ship_type,
                                                       double time_s,
                                                       bool deactivated = false) const;
    /// The same, encoded.
    [[nodiscard]] std::vector<std::uint8_t> pdu(std::size_t index, const ShipStateFields& state,
                                                int ship_type, double time_s,
                                                bool deactivated = false) const {
        return codec::dis::encode(entity_state(index, state, ship_type, time_s, deactivated));
    }

private:
    DisWriterOptions options_;
};

/// The surface platform entity type a vessel of AIS ship type `ship_type` is given: the first
/// default entity class (codec/dis_entity_types.hpp) with that AIS type and every field fixed
/// up to its category, else "other vessels".
[[nodiscard]] codec::dis::EntityType entity_type_for(int ship_type);

}  // namespace wake::bridge_sim
