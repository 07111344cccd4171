// What a bridge's Modbus gateway holds for the scenario's vessels: the registers and coils of a
// register map (codec::modbus::Map, as waked's Modbus source reads it) filled step by step from
// the simulator's vessel states, so that the source can be tested end to end against a known
// truth. Pure: serving it is modbus_server.hpp's (libmodbus); a test decodes it with
// codec::modbus::decode_map and compares with the simulator.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bridge_sim.hpp"
#include "codec/modbus_map.hpp"
#include "model/scenario.hpp"

namespace wake::bridge_sim {

/// A vessel's values as a map's quantities hold them (degrees, knots, degrees a minute,
/// metres, the MMSI), nothing where the simulator has none, and its name.
struct ModbusVesselValues {
    std::array<std::optional<double>, codec::modbus::quantity_count> values;
    std::string name;

    [[nodiscard]] const std::optional<double>& operator[](codec::modbus::Quantity q) const {
        return values[static_cast<std::size_t>(q)];
    }
};

/// Vessel `i` of `sim` at the player's time. A scenario has no current, wind or magnetic
/// field: COG is the heading, STW the SOG, the magnetic heading the true one with a variation
/// of 0 (served as such, not as absent, so a map's variation register reads a value).
[[nodiscard]] ModbusVesselValues modbus_vessel_values(const BridgeSim& sim,
                                                      const model::ScenarioPlayer& player,
                                                      std::size_t i);

/// The raw bits a field holds when it has no value: its not_available sentinel; where the map
/// gives none, a quiet NaN for floats (which a reader takes as no value too) and 0 for integers.
[[nodiscard]] std::uint64_t absent_bits(const codec::modbus::Field& field) noexcept;

/// The three tables from address 0, as a server reads them; coils one a byte, 0 or 1, as
/// libmodbus keeps them.
struct ModbusTables {
    std::span<const std::uint16_t> holding;
    std::span<const std::uint16_t> input;
    std::span<const std::uint8_t> coils;
};

class ModbusImage {
public:
    /// Assigns `sim`'s vessels to `map`'s blocks: the own ship to the block without a key, if
    /// the map has one; the other vessels, in scenario order, to the keyed blocks in the map's
    /// order. Vessels beyond the blocks are not served; blocks beyond the vessels stay empty
    /// (their flags clear, their fields at the sentinels). `map` must pass check_map. The
    /// tables cover every address the map names, from 0; all blocks start empty.
    ModbusImage(codec::modbus::Map map, const BridgeSim& sim);

    /// Writes every block from the vessel states at the player's time. A block's flag and each
    /// field's own flag are set when it holds a value; a flag shared by several blocks or
    /// fields is set if any of them does.
    void update(const BridgeSim& sim, const model::ScenarioPlayer& player);

    [[nodiscard]] const codec::modbus::Map& map() const noexcept { return map_; }
    /// The scenario vessel block `b` serves, or nothing.
    [[nodiscard]] std::optional<std::size_t> vessel_of(std::size_t b) const {
        return block_vessel_.at(b);
    }
    /// How many of the scenario's vessels have a block.
    [[nodiscard]] std::size_t served() const noexcept;

    [[nodiscard]] ModbusTables tables() const noexcept { return {holding_, input_, coils_}; }
    /// The buffers themselves, for a libmodbus mapping over them (which takes non-const
    /// pointers; the server refuses every write function, so they are only read). Their size
    /// never changes after construction.
    [[nodiscard]] std::span<std::uint16_t> holding_buffer() noexcept { return holding_; }
    [[nodiscard]] std::span<std::uint16_t> input_buffer() noexcept { return input_; }
    [[nodiscard]] std::span<std::uint8_t> coil_buffer() noexcept { return coils_; }

private:
    /// Writes block `b` from `values`, or empty when there are none.
    void write_block(std::size_t b, const ModbusVesselValues* values);
    void set_flag(const codec::modbus::Validity& flag, bool on);
    [[nodiscard]] std::span<std::uint16_t> registers(codec::modbus::Table table);

    codec::modbus::Map map_;
    std::vector<std::optional<std::size_t>> block_vessel_;
    std::vector<std::uint16_t> holding_;
    std::vector<std::uint16_t> input_;
    std::vector<std::uint8_t> coils_;
};

}  // namespace wake::bridge_sim
