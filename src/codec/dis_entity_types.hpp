// Which hull a DIS entity gets: an Entity State PDU names its entity's type (kind, domain,
// country, category, ...) but carries no size, so a table of entity-type patterns gives each
// one a length, a beam and the AIS ship type the tracker picks its vessel class by. The
// defaults cover SISO-REF-010's surface platform categories; a configuration may add its own.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "codec/dis.hpp"

namespace wake::codec::dis {

/// An entity type with any of its seven fields left open: "1.3.*.61", "1.3" (the fields not
/// written are open too).
struct EntityPattern {
    std::optional<std::uint8_t> kind, domain;
    std::optional<std::uint16_t> country;
    std::optional<std::uint8_t> category, subcategory, specific, extra;
    friend bool operator==(const EntityPattern&, const EntityPattern&) = default;
};

/// "1.3.225.6", "1.3.*.61", "1.3": one to seven dot-separated fields, each `*` or a decimal
/// number in its field's range (country 0..65535, the others 0..255); anything else (empty,
/// an empty field, signs, spaces, an eighth field) is nullopt.
[[nodiscard]] std::optional<EntityPattern> parse_entity_pattern(std::string_view text);
/// All seven fields, open ones as `*`: "1.3.*.61.*.*.*".
[[nodiscard]] std::string format_entity_pattern(const EntityPattern& p);
/// "1.3.225.6.1.0.0".
[[nodiscard]] std::string format_entity_type(const EntityType& t);

[[nodiscard]] bool matches(const EntityPattern& p, const EntityType& t) noexcept;
/// How many of the pattern's fields are fixed: what "most specific" counts.
[[nodiscard]] int fixed_fields(const EntityPattern& p) noexcept;

struct EntityClass {
    EntityPattern pattern;
    double length_m = 0, beam_m = 0;
    std::uint32_t ais_ship_type = 0;  ///< ITU-R M.1371 type the tracker picks a vessel class with
    std::string label;
};

/// The defaults: surface platforms (kind 1, domain 3) by SISO-REF-010 Platform-Surface
/// category, any country, and a few subcategories whose sizes differ much from their
/// category's (sail and fishing boats by length class, tugs, container ships, VLCCs); a
/// "1.3" fallback for the rest. Lengths and beams are typical of the category (waterline
/// beam for carriers), rounded. Military categories are AIS type 35 (military operations),
/// coast guard 55 (law enforcement), search and rescue 51, and civilian ones as AIS would
/// class them: 60 passenger, 40 high-speed craft, 70 cargo, 80 tanker, 30 fishing, 36 sailing,
/// 37 pleasure craft, 52 tug, 90 other.
[[nodiscard]] std::span<const EntityClass> default_entity_classes();

/// The most specific pattern of `table` matching `t` (most fields fixed; ties: the first), or
/// null.
[[nodiscard]] const EntityClass* match_entity_class(std::span<const EntityClass> table,
                                                    const EntityType& t);

}  // namespace wake::codec::dis
