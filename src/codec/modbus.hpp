// Modbus registers as values: what a register map's field says (type, word order, scale and
// offset, unit, a not-available sentinel) applied to the 16-bit registers a poll read. Pure:
// the polling itself is a source's (libmodbus), the map a configuration's.
//
// A register is a 16-bit word, sent most significant byte first (Modbus Application Protocol
// v1.1b3 §4.2). Values wider than one register span consecutive ones, in an order the protocol
// leaves to the device; the four orders gateways use are named by where the value's bytes A
// (most significant) … land, as mbpoll and most gateway manuals name them:
//
//   ABCD  big-endian: the most significant word first, each word as Modbus sends it
//   CDAB  words swapped (the least significant word first), bytes in each word as sent
//   BADC  words in order, the two bytes of each swapped
//   DCBA  both: the whole value little-endian
//
// For 64-bit values the same rule over four words (CDAB: GH EF CD AB). For 16-bit values only
// the byte swap applies (BADC and DCBA read BA). The assembly is done here, not with libmodbus's
// float helpers, which do not round-trip for every order.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace wake::codec::modbus {

enum class Type : std::uint8_t { u16, i16, u32, i32, f32, f64 };
enum class WordOrder : std::uint8_t { abcd, cdab, badc, dcba };

/// The unit a register's scaled value is in; values are converted to the observation's own
/// (degrees, knots, degrees a minute, metres).
enum class Unit : std::uint8_t {
    deg,
    rad,
    kn,
    mps,          ///< m/s
    deg_per_min,  ///< deg/min
    rad_per_s,    ///< rad/s
    deg_1e7,      ///< 1e-7 degrees, as NMEA 2000's positions
    m,
    none,  ///< a count or an identifier (MMSI)
};

/// Registers a value of `type` spans: 1, 1, 2, 2, 2, 4.
[[nodiscard]] std::size_t register_count(Type type) noexcept;

/// "u16", "i16", "u32", "i32", "f32", "f64"; "ABCD", "CDAB", "BADC", "DCBA" (either case); "deg",
/// "rad", "kn", "m/s", "deg/min", "rad/s", "1e-7 deg", "m", "" (none).
[[nodiscard]] std::optional<Type> parse_type(std::string_view text) noexcept;
[[nodiscard]] std::optional<WordOrder> parse_word_order(std::string_view text) noexcept;
[[nodiscard]] std::optional<Unit> parse_unit(std::string_view text) noexcept;
[[nodiscard]] std::string_view type_name(Type type) noexcept;
[[nodiscard]] std::string_view word_order_name(WordOrder order) noexcept;

/// The raw bits of a value of `type` from its registers (register_count(type) of them, as read),
/// as an unsigned integer of 16, 32 or 64 bits.
[[nodiscard]] std::uint64_t assemble(std::span<const std::uint16_t> registers, Type type,
                                     WordOrder order) noexcept;

/// The registers a device in `order` holds for the raw bits `bits` of a value of `type` (the
/// inverse of assemble, for the simulator and tests); writes register_count(type) of them.
void disassemble(std::uint64_t bits, Type type, WordOrder order,
                 std::span<std::uint16_t> registers) noexcept;

/// The value the raw bits stand for (integers as themselves, signed ones two's complement,
/// floats IEEE 754).
[[nodiscard]] double raw_value(std::uint64_t bits, Type type) noexcept;

/// The tables a map reads (Modbus Application Protocol v1.1b3 §4.3): holding registers
/// (function 3), input registers (4), coils (1, validity flags).
enum class Table : std::uint8_t { holding, input, coils };

/// Registers (or coils) of one table a map needs: `count` from `address`.
struct Range {
    Table table = Table::holding;
    std::uint16_t address = 0;
    std::uint16_t count = 0;
    friend bool operator==(const Range&, const Range&) = default;
};

/// Most a read request may ask for: 125 registers (function 3 or 4), 2,000 coils (function 1);
/// v1.1b3 §6.1-6.4.
inline constexpr std::uint16_t max_registers_per_read = 125;
inline constexpr std::uint16_t max_coils_per_read = 2000;

/// The read requests that cover `needed` in as few as possible: ranges of one table that overlap
/// or touch are read together, never gaps between them (a device may refuse an address it does
/// not have), and none asks for more than a request may. Sorted by table and address. A range
/// past the last address (address + count > 65,536) is clipped there.
[[nodiscard]] std::vector<Range> plan_reads(std::span<const Range> needed);

/// One field of a register map: where the value is and how to read it.
struct Field {
    Type type = Type::u16;
    WordOrder order = WordOrder::abcd;
    double scale = 1.0;
    double offset = 0.0;
    Unit unit = Unit::none;
    /// The raw bits a device sends for "not available" (0xFFFF, 0x7FFF, …): no value then.
    std::optional<std::uint64_t> not_available;
};

/// The field's value from its registers in the observation's unit ((raw × scale + offset) in
/// `unit`, then converted), or nothing for the not-available sentinel, a float that is NaN or
/// infinite, or registers fewer than the type needs.
[[nodiscard]] std::optional<double> decode(std::span<const std::uint16_t> registers,
                                           const Field& field) noexcept;

}  // namespace wake::codec::modbus
