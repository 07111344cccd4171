// Modbus register maps from the configuration: `[modbus.map.NAME]` tables (documented in
// config/modbus/default.toml, which is also the built-in map "default").
//
//   [modbus.map.NAME]
//   table = "holding"        # where fields are unless they say: "holding" or "input"
//   word_order = "ABCD"      # of multi-register values unless a field says: ABCD CDAB BADC DCBA
//   address_base = 0         # subtracted from every address: 1 (or 40001, 30001) for manuals
//                            # that number registers from 1
//   [[modbus.map.NAME.vessel]]
//   key = "tug-1"            # absent: the source's own ship
//   valid = { table = "coils", address = 0 }          # optional: the block's validity flag
//   heading_true = { address = 4, type = "u16", scale = 0.01, unit = "deg",
//                    not_available = 0xFFFF, valid = { address = 1 } }
//   name = { address = 15, registers = 10 }
//
// A field's keys: address (required), table, type (u16 i16 u32 i32 f32 f64; default u16),
// word_order, scale (default 1), offset (0), unit (the quantity's kind: deg rad "1e-7 deg" for
// angles and positions, kn m/s for speeds, deg/min rad/s for rate of turn, m for sizes; default
// deg, kn, deg/min, m), not_available (the raw value meaning "no value"; a negative one is
// taken in the type's two's complement), valid; a name's: address, registers, word_order.
// Problems are SetupErrors (file:line: key: problem).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "codec/modbus_map.hpp"
#include "config/config_error.hpp"

namespace wake::config {

/// The maps of `doc`'s `[modbus.map.*]` (`file` for messages) after the built-in ones: a map of
/// the document replaces a built-in map of its name.
[[nodiscard]] SetupResult<std::vector<codec::modbus::Map>> load_modbus_maps(
    const toml::table& doc, const std::string& file);
/// The built-in maps alone (config/modbus/default.toml as built in).
[[nodiscard]] const std::vector<codec::modbus::Map>& builtin_modbus_maps();
/// The text of config/modbus/default.toml as built in.
[[nodiscard]] std::string_view builtin_modbus_maps_text() noexcept;

/// The map called `name` among `maps`, or null.
[[nodiscard]] const codec::modbus::Map* find_modbus_map(const std::vector<codec::modbus::Map>& maps,
                                                        std::string_view name) noexcept;

}  // namespace wake::config
