// Entity-type patterns and the default hull table; see dis_entity_types.hpp.
#include "codec/dis_entity_types.hpp"

#include <array>
#include <charconv>
#include <vector>

namespace wake::codec::dis {
namespace {

template <class T>
bool parse_field(std::string_view text, std::optional<T>& out, std::uint32_t max) {
    if (text == "*") {
        out.reset();
        return true;
    }
    // Digits only: from_chars takes no sign or spaces, but would stop short of them.
    if (text.empty() || text.size() > 5) return false;
    for (const char c : text) {
        if (c < '0' || c > '9') return false;
    }
    std::uint32_t v = 0;
    std::from_chars(text.data(), text.data() + text.size(), v);
    if (v > max) return false;
    out = static_cast<T>(v);
    return true;
}

template <class T>
std::string format_field(const std::optional<T>& f) {
    return f ? std::to_string(*f) : std::string{"*"};
}

constexpr std::uint8_t kind_platform = 1;
constexpr std::uint8_t domain_surface = 3;

/// A surface platform of SISO-REF-010 Platform-Surface category `category` (UID 11), of any
/// country, and of subcategory `subcategory` where given (UIDs 441..448).
EntityPattern surface(std::uint8_t category, std::optional<std::uint8_t> subcategory = {}) {
    EntityPattern p;
    p.kind = kind_platform;
    p.domain = domain_surface;
    p.category = category;
    p.subcategory = subcategory;
    return p;
}

// ITU-R M.1371-5 Table 53, type of ship and cargo.
constexpr std::uint32_t ais_fishing = 30;
constexpr std::uint32_t ais_tug = 52;
constexpr std::uint32_t ais_military = 35;
constexpr std::uint32_t ais_sailing = 36;
constexpr std::uint32_t ais_pleasure = 37;
constexpr std::uint32_t ais_high_speed = 40;
constexpr std::uint32_t ais_search_and_rescue = 51;
constexpr std::uint32_t ais_law_enforcement = 55;
constexpr std::uint32_t ais_passenger = 60;
constexpr std::uint32_t ais_cargo = 70;
constexpr std::uint32_t ais_tanker = 80;
constexpr std::uint32_t ais_other = 90;

std::vector<EntityClass> make_defaults() {
    EntityPattern any_surface;
    any_surface.kind = kind_platform;
    any_surface.domain = domain_surface;
    return {
        // Military categories.
        {surface(1), 330, 41, ais_military, "carrier"},
        {surface(2), 175, 17, ais_military, "command ship/cruiser"},
        {surface(3), 173, 17, ais_military, "guided missile cruiser"},
        {surface(4), 155, 20, ais_military, "guided missile destroyer"},
        {surface(5), 160, 17, ais_military, "destroyer"},
        {surface(6), 135, 14, ais_military, "guided missile frigate"},
        {surface(7), 40, 7, ais_military, "light/patrol craft"},
        {surface(8), 60, 11, ais_military, "mine countermeasure ship"},
        {surface(9), 185, 26, ais_military, "dock landing ship"},
        {surface(10), 160, 21, ais_military, "tank landing ship"},
        {surface(11), 30, 9, ais_military, "landing craft"},
        {surface(12), 210, 30, ais_military, "light carrier"},
        {surface(13), 200, 30, ais_military, "cruiser/helicopter carrier"},
        {surface(14), 40, 9, ais_military, "hydrofoil"},
        {surface(15), 27, 14, ais_military, "air cushion/surface effect craft"},
        {surface(16), 180, 25, ais_military, "auxiliary"},
        {surface(17), 180, 27, ais_military, "auxiliary, merchant marine"},
        {surface(18), 40, 10, ais_military, "utility"},
        {surface(19), 12, 3, ais_military, "unmanned surface vehicle"},
        {surface(20), 118, 17, ais_military, "littoral combat ship"},
        {surface(21), 80, 20, ais_military, "surveillance ship"},
        {surface(50), 130, 15, ais_military, "frigate"},
        {surface(51), 270, 33, ais_military, "battleship"},
        {surface(52), 205, 22, ais_military, "heavy cruiser"},
        {surface(53), 195, 26, ais_military, "destroyer tender"},
        {surface(54), 257, 32, ais_military, "amphibious assault ship"},
        {surface(55), 175, 25, ais_military, "amphibious cargo ship"},
        {surface(56), 208, 32, ais_military, "amphibious transport dock"},
        {surface(57), 170, 25, ais_military, "ammunition ship"},
        {surface(58), 180, 24, ais_military, "combat stores ship"},
        {surface(59), 70, 13, ais_military, "towed array sonar ship"},
        {surface(60), 230, 33, ais_military, "fast combat support ship"},
        {surface(61), 100, 16, ais_military, "non-combatant ship"},
        {surface(62), 125, 16, ais_law_enforcement, "coast guard cutter"},
        {surface(63), 14, 4.5, ais_law_enforcement, "coast guard boat"},
        {surface(64), 50, 8, ais_military, "fast attack craft"},
        {surface(65), 7, 2.5, ais_military, "inflatable boat"},
        // Civilian categories.
        {surface(80), 200, 30, ais_passenger, "passenger vessel"},
        {surface(80, 1), 300, 38, ais_passenger, "cruise ship"},
        {surface(80, 2), 190, 30, ais_passenger, "cruise ferry"},
        {surface(80, 3), 100, 20, ais_high_speed, "high speed ferry"},
        {surface(80, 4), 120, 22, ais_passenger, "ferry"},
        {surface(80, 5), 300, 38, ais_passenger, "ocean liner"},
        {surface(81), 180, 28, ais_cargo, "dry cargo ship"},
        {surface(81, 2), 225, 32, ais_cargo, "dry bulk cargo ship"},
        {surface(81, 3), 300, 45, ais_cargo, "container ship"},
        {surface(81, 6), 60, 11, ais_cargo, "barge"},
        {surface(82), 250, 44, ais_tanker, "tanker"},
        {surface(82, 4), 100, 16, ais_tanker, "coastal tanker"},
        {surface(82, 7), 330, 60, ais_tanker, "very large crude carrier"},
        {surface(82, 8), 380, 68, ais_tanker, "ultra large crude carrier"},
        {surface(83), 80, 18, ais_other, "offshore support vessel"},
        {surface(83, 3), 30, 10, ais_tug, "tugboat"},
        {surface(84), 10, 3.5, ais_pleasure, "private motorboat"},
        {surface(85), 12, 4, ais_sailing, "private sailboat"},
        {surface(85, 1), 7, 2.5, ais_sailing, "small sailboat"},
        {surface(85, 2), 10, 3.4, ais_sailing, "medium sailboat"},
        {surface(85, 3), 16, 4.5, ais_sailing, "large sailboat"},
        {surface(85, 4), 30, 7, ais_sailing, "very large sailboat"},
        {surface(86), 25, 7, ais_fishing, "fishing vessel"},
        {surface(86, 1), 7, 2.5, ais_fishing, "small fishing vessel"},
        {surface(86, 2), 15, 5, ais_fishing, "medium fishing vessel"},
        {surface(86, 3), 45, 10, ais_fishing, "large fishing vessel"},
        {surface(87), 30, 8, ais_other, "other vessel"},
        {surface(100), 20, 6, ais_search_and_rescue, "search and rescue vessel"},
        {surface(101), 8, 3, ais_other, "life-saving equipment"},
        // Category 0 ("other") and any category not above.
        {any_surface, 50, 10, ais_other, "surface platform"},
    };
}

}  // namespace

std::optional<EntityPattern> parse_entity_pattern(std::string_view text) {
    std::array<std::string_view, 7> fields{};
    std::size_t n = 0;
    while (true) {
        if (n == fields.size()) return std::nullopt;
        const std::size_t dot = text.find('.');
        fields[n++] = text.substr(0, dot);
        if (dot == std::string_view::npos) break;
        text.remove_prefix(dot + 1);
    }
    EntityPattern p;
    constexpr std::uint32_t max8 = 0xFF, max16 = 0xFFFF;
    const std::array<std::string_view, 7>& f = fields;
    // Fields not written stay open; a written one must parse.
    if (!parse_field(f[0], p.kind, max8)) return std::nullopt;
    if (n > 1 && !parse_field(f[1], p.domain, max8)) return std::nullopt;
    if (n > 2 && !parse_field(f[2], p.country, max16)) return std::nullopt;
    if (n > 3 && !parse_field(f[3], p.category, max8)) return std::nullopt;
    if (n > 4 && !parse_field(f[4], p.subcategory, max8)) return std::nullopt;
    if (n > 5 && !parse_field(f[5], p.specific, max8)) return std::nullopt;
    if (n > 6 && !parse_field(f[6], p.extra, max8)) return std::nullopt;
    return p;
}

std::string format_entity_pattern(const EntityPattern& p) {
    return format_field(p.kind) + "." + format_field(p.domain) + "." + format_field(p.country) +
           "." + format_field(p.category) + "." + format_field(p.subcategory) + "." +
           format_field(p.specific) + "." + format_field(p.extra);
}

std::string format_entity_type(const EntityType& t) {
    return std::to_string(t.kind) + "." + std::to_string(t.domain) + "." +
           std::to_string(t.country) + "." + std::to_string(t.category) + "." +
           std::to_string(t.subcategory) + "." + std::to_string(t.specific) + "." +
           std::to_string(t.extra);
}

bool matches(const EntityPattern& p, const EntityType& t) noexcept {
    const auto field = [](const auto& f, auto v) { return !f || *f == v; };
    return field(p.kind, t.kind) && field(p.domain, t.domain) && field(p.country, t.country) &&
           field(p.category, t.category) && field(p.subcategory, t.subcategory) &&
           field(p.specific, t.specific) && field(p.extra, t.extra);
}

int fixed_fields(const EntityPattern& p) noexcept {
    return int{p.kind.has_value()} + int{p.domain.has_value()} + int{p.country.has_value()} +
           int{p.category.has_value()} + int{p.subcategory.has_value()} +
           int{p.specific.has_value()} + int{p.extra.has_value()};
}

std::span<const EntityClass> default_entity_classes() {
    static const std::vector<EntityClass> table = make_defaults();
    return table;
}

const EntityClass* match_entity_class(std::span<const EntityClass> table, const EntityType& t) {
    const EntityClass* best = nullptr;
    int best_fixed = -1;
    for (const EntityClass& c : table) {
        if (!matches(c.pattern, t)) continue;
        const int fixed = fixed_fields(c.pattern);
        if (fixed > best_fixed) {
            best = &c;
            best_fixed = fixed;
        }
    }
    return best;
}

}  // namespace wake::codec::dis
