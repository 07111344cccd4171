// A Modbus register map: where a gateway keeps each vessel's state, and the observations a poll
// of it makes. Pure, as codec/modbus.hpp is: the configuration builds a Map
// (config/modbus_map.hpp), a source polls the reads it plans and hands the registers here.
//
// A map holds one block per vessel the gateway serves. A block without a key is the source's
// own ship (the tracker keys it by the source's own_key); a block with one is the vessel of
// that key. Each block names the registers of the quantities it has (heading, speeds, position,
// rate of turn, size, MMSI, name), each read as a Field says, and may name a validity flag (a
// coil, or a register that is non-zero when valid) for the whole block or for one quantity: a
// flag that is clear leaves that block or quantity out of the observation.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "codec/modbus.hpp"
#include "codec/observation.hpp"

namespace wake::codec::modbus {

/// What a map's field is of, in the observation's terms.
enum class Quantity : std::uint8_t {
    heading_true,      ///< degrees
    heading_magnetic,  ///< degrees
    variation,         ///< degrees, east positive
    stw,               ///< speed through water, knots
    sog,               ///< knots
    cog,               ///< true, degrees
    latitude,          ///< degrees, north positive
    longitude,         ///< degrees, east positive
    rate_of_turn,      ///< degrees a minute, positive turning to starboard
    length,            ///< metres
    beam,              ///< metres
    mmsi,
    name,  ///< ASCII, two characters a register, the first in the high byte
};
inline constexpr std::size_t quantity_count = 13;

/// The configuration's key of each quantity ("heading_true", "sog", "latitude", …), and back.
[[nodiscard]] std::string_view quantity_key(Quantity q) noexcept;
[[nodiscard]] std::optional<Quantity> parse_quantity(std::string_view key) noexcept;

/// A flag that says whether a block or field holds a value: a coil that is set, or a register
/// that is not zero.
struct Validity {
    Table table = Table::coils;
    std::uint16_t address = 0;
};

struct MapField {
    Quantity quantity = Quantity::heading_true;
    Table table = Table::holding;  ///< holding or input
    std::uint16_t address = 0;
    Field field;
    /// For name: how many registers the text spans (two characters each).
    std::uint16_t registers = 0;
    std::optional<Validity> valid;

    /// Registers it spans: register_count(field.type), or `registers` for a name.
    [[nodiscard]] std::size_t span() const noexcept;
};

struct VesselBlock {
    std::string key;  ///< empty: the source's own ship
    std::optional<Validity> valid;
    std::vector<MapField> fields;
};

struct Map {
    std::string name;
    std::vector<VesselBlock> vessels;

    /// Every register and coil the map reads, as Ranges.
    [[nodiscard]] std::vector<Range> needed() const;
};

/// Why a map cannot be read as it is, and which field (block and index in it, or the block's
/// own flag for field == npos) the problem is with.
struct MapProblem {
    static constexpr std::size_t npos = static_cast<std::size_t>(-1);
    std::size_t vessel = 0;
    std::size_t field = npos;
    bool validity = false;  ///< about the block's or field's validity flag
    std::string problem;
};

/// Empty if the map is consistent: no two fields share a register (flags may be shared, but no
/// flag is a field's register), every field lies inside the 65,536 addresses of its table, value
/// fields are in the register tables, MMSIs are integers, names have registers, no block has a
/// quantity twice, keys are distinct and at most one block is the own ship.
[[nodiscard]] std::optional<MapProblem> check_map(const Map& map);

/// What one poll read: the registers and coils of the ranges that were answered.
class RegisterImage {
public:
    /// Forgets every range (the buffers are kept).
    void clear() noexcept { used_ = 0; }
    /// Stores what a read of `range` returned (registers, or coils one a word, 0 or 1).
    void put(const Range& range, std::span<const std::uint16_t> values);
    /// The `count` values from `address` of `table`, if one stored range holds them all.
    [[nodiscard]] std::span<const std::uint16_t> get(Table table, std::uint16_t address,
                                                     std::size_t count) const noexcept;

private:
    struct Block {
        Range range;
        std::vector<std::uint16_t> values;
    };
    std::vector<Block> blocks_;
    std::size_t used_ = 0;
};

/// The observations of a poll, one per block that is valid and read: each quantity whose
/// registers were read, whose flag (if any) is set and whose value is not the not-available
/// sentinel. A block whose flag could not be read or is clear gives none; nor does a block of
/// which nothing could be read. `sentence` names them for the counters.
void decode_map(const Map& map, const RegisterImage& image, std::vector<Observation>& out,
                std::string_view sentence = "MODBUS");

/// The raw bits a device holds for `value` (the observation's unit) in `field`: the inverse of
/// decode, rounded to the nearest integer for integer types, or nothing if the value does not fit
/// the type (or is the sentinel's own bits, or not finite).
[[nodiscard]] std::optional<std::uint64_t> encode(double value, const Field& field) noexcept;

/// Writes `text` as a name field spans it (two characters a register, space padded, truncated);
/// with BADC or DCBA order the two bytes of each register are swapped.
void encode_text(std::string_view text, WordOrder order,
                 std::span<std::uint16_t> registers) noexcept;
/// The text of a name field's registers: printable ASCII, trailing spaces, NULs and '@' (AIS's
/// padding) trimmed; empty if nothing is left.
[[nodiscard]] std::string decode_text(std::span<const std::uint16_t> registers, WordOrder order);

}  // namespace wake::codec::modbus
