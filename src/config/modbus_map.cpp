// Modbus register maps from TOML; see modbus_map.hpp.
#include "config/modbus_map.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "config/toml_reader.hpp"

namespace wake::config {

namespace modbus = codec::modbus;

// config/modbus/default.toml as text, written at configure time (modbus_default_map.cpp.in).
extern const std::string_view modbus_default_map_text;

namespace {

enum class UnitKind : std::uint8_t { angle, speed, rate, size, count };

UnitKind unit_kind_of(modbus::Quantity q) {
    using Q = modbus::Quantity;
    switch (q) {
        case Q::stw:
        case Q::sog:
            return UnitKind::speed;
        case Q::rate_of_turn:
            return UnitKind::rate;
        case Q::length:
        case Q::beam:
            return UnitKind::size;
        case Q::mmsi:
        case Q::name:
            return UnitKind::count;
        default:
            return UnitKind::angle;
    }
}

bool unit_fits(UnitKind kind, modbus::Unit u) {
    using U = modbus::Unit;
    switch (kind) {
        case UnitKind::angle:
            return u == U::deg || u == U::rad || u == U::deg_1e7;
        case UnitKind::speed:
            return u == U::kn || u == U::mps;
        case UnitKind::rate:
            return u == U::deg_per_min || u == U::rad_per_s;
        case UnitKind::size:
            return u == U::m;
        case UnitKind::count:
            return u == U::none;
    }
    return false;
}

modbus::Unit default_unit(UnitKind kind) {
    constexpr modbus::Unit units[] = {modbus::Unit::deg, modbus::Unit::kn,
                                      modbus::Unit::deg_per_min, modbus::Unit::m,
                                      modbus::Unit::none};
    return units[static_cast<std::size_t>(kind)];
}

const char* unit_list(UnitKind kind) {
    constexpr const char* lists[] = {"deg, rad, 1e-7 deg", "kn, m/s", "deg/min, rad/s", "m",
                                     "none (leave unit out)"};
    return lists[static_cast<std::size_t>(kind)];
}

/// What a map's fields take unless they say otherwise.
struct Defaults {
    modbus::Table table = modbus::Table::holding;
    modbus::WordOrder order = modbus::WordOrder::abcd;
    std::int64_t address_base = 0;
};

class MapReader {
public:
    MapReader(const std::string& file, Defaults defaults) : file_(file), defaults_(defaults) {}

    std::uint16_t address(TableReader& r, std::string_view key, std::uint32_t span = 1) const {
        const toml::node* n = nullptr;
        if (!r.has(key)) r.fail(key, "an address is needed");
        std::uint32_t raw = 0;
        r.count(key, raw, 0, std::numeric_limits<std::uint32_t>::max());
        (void)n;
        const std::int64_t a = std::int64_t{raw} - defaults_.address_base;
        if (a < 0) {
            r.fail(key, "address " + std::to_string(raw) + " is below address_base " +
                            std::to_string(defaults_.address_base));
        }
        if (a + span > 65536) {
            r.fail(key, "address " + std::to_string(raw) + " (register " + std::to_string(a) +
                            " as sent) with " + std::to_string(span) +
                            " register(s) runs past the last, 65535");
        }
        return static_cast<std::uint16_t>(a);
    }

    modbus::Table table(TableReader& r, modbus::Table fallback, bool coils_allowed) const {
        modbus::Table t = fallback;
        r.choice("table", {"holding", "input", "coils"},
                 [&](std::size_t i) { t = static_cast<modbus::Table>(i); });
        if (t == modbus::Table::coils && !coils_allowed) {
            r.fail("table",
                   "coils hold validity flags only; a value is in \"holding\" or "
                   "\"input\" registers");
        }
        return t;
    }

    modbus::WordOrder order(TableReader& r, modbus::WordOrder fallback) const {
        std::string text;
        r.text("word_order", text);
        if (!r.has("word_order")) return fallback;
        const auto o = modbus::parse_word_order(text);
        if (!o) r.fail("word_order", "\"" + text + "\" is not one of ABCD, CDAB, BADC, DCBA");
        return *o;
    }

    /// `valid = { table = "coils", address = N }` in `r`'s table, if there.
    std::optional<modbus::Validity> validity(TableReader& r, const std::string& path) const {
        std::optional<modbus::Validity> out;
        r.table("valid", [&](const toml::table& t, const std::string& p) {
            TableReader v{t, file_, p};
            modbus::Validity flag;
            flag.table = table(v, modbus::Table::coils, true);
            flag.address = address(v, "address");
            v.finish();
            out = flag;
        });
        (void)path;
        return out;
    }

    modbus::MapField field(modbus::Quantity q, const toml::node& node,
                           const std::string& path) const {
        const toml::table* t = node.as_table();
        if (t == nullptr) {
            fail_at(file_, node.source().begin.line, path, "expected a table, { address = N, … }");
        }
        TableReader r{*t, file_, path};
        modbus::MapField f;
        f.quantity = q;
        f.table = table(r, defaults_.table, false);
        f.field.order = order(r, defaults_.order);
        if (q == modbus::Quantity::name) {
            std::uint32_t n = 0;
            // At most 64 characters, as every name waked takes (a name becomes a label clients
            // are sent).
            r.count("registers", n, 1, 32);
            if (!r.has("registers")) r.fail("registers", "a name needs registers = N (1..32)");
            f.registers = static_cast<std::uint16_t>(n);
            std::string type = "string";
            r.text("type", type);
            if (type != "string") r.fail("type", "a name's type is \"string\"");
            f.address = address(r, "address", n);
        } else {
            std::string type = "u16";
            r.text("type", type);
            const auto ty = modbus::parse_type(type);
            if (!ty) {
                r.fail("type", "\"" + type + "\" is not one of u16, i16, u32, i32, f32, f64");
            }
            f.field.type = *ty;
            f.address =
                address(r, "address", static_cast<std::uint32_t>(modbus::register_count(*ty)));
            r.number("scale", f.field.scale, -1e12, 1e12)
                .number("offset", f.field.offset, -1e12, 1e12);
            if (f.field.scale == 0.0) r.fail("scale", "a scale of 0 reads every value as 0");
            const UnitKind kind = unit_kind_of(q);
            f.field.unit = default_unit(kind);
            std::string unit;
            r.text("unit", unit);
            if (r.has("unit")) {
                const auto u = modbus::parse_unit(unit);
                if (!u || !unit_fits(kind, *u)) {
                    r.fail("unit", "\"" + unit + "\" is not a unit of " +
                                       std::string{modbus::quantity_key(q)} + " (" +
                                       unit_list(kind) + ")");
                }
                f.field.unit = *u;
            }
            if (const toml::node* na = t->get("not_available")) {
                const auto v = na->value_exact<std::int64_t>();
                if (!v) r.fail("not_available", "expected an integer (0xFFFF, -1, …)");
                const std::size_t bits = 16 * modbus::register_count(*ty);
                const std::uint64_t mask =
                    bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1U;
                const bool fits = *v < 0 ? bits == 64 || *v >= -(std::int64_t{1} << (bits - 1))
                                         : bits == 64 || static_cast<std::uint64_t>(*v) <= mask;
                if (!fits) {
                    r.fail("not_available", std::to_string(*v) + " does not fit a " +
                                                std::string{modbus::type_name(*ty)});
                }
                f.field.not_available = static_cast<std::uint64_t>(*v) & mask;
            }
            r.known("not_available");
        }
        f.valid = validity(r, path);
        r.finish();
        return f;
    }

private:
    const std::string& file_;
    Defaults defaults_;
};

/// Where each field of a map was written, for messages about it.
struct Place {
    std::uint32_t line = 0;
    std::string path;
};

modbus::Map read_map(const std::string& name, const toml::table& t, const std::string& file,
                     const std::string& path) {
    TableReader top{t, file, path};
    Defaults d;
    MapReader probe{file, d};
    d.table = probe.table(top, modbus::Table::holding, false);
    d.order = probe.order(top, modbus::WordOrder::abcd);
    double base = 0.0;
    top.number("address_base", base, 0.0, 465536.0);
    if (base != static_cast<double>(static_cast<std::int64_t>(base))) {
        top.fail("address_base", "expected an integer");
    }
    d.address_base = static_cast<std::int64_t>(base);
    top.known("vessel").finish();
    modbus::Map map;
    map.name = name;
    const MapReader reader{file, d};
    std::vector<Place> block_places;
    std::vector<Place> block_valid_places;
    std::vector<std::vector<Place>> field_places;
    const toml::node* vessels = t.get("vessel");
    const toml::array* blocks = vessels != nullptr ? vessels->as_array() : nullptr;
    if (vessels == nullptr || blocks == nullptr || blocks->empty()) {
        top.fail(vessels == nullptr ? "vessel" : "vessel",
                 "a map needs at least one [[" + path + ".vessel]]");
    }
    for (std::size_t i = 0; i < blocks->size(); ++i) {
        const toml::node& node = *blocks->get(i);
        const std::string bpath = path + ".vessel[" + std::to_string(i) + "]";
        const toml::table* bt = node.as_table();
        if (bt == nullptr) fail_at(file, node.source().begin.line, bpath, "expected a table");
        TableReader br{*bt, file, bpath};
        modbus::VesselBlock block;
        br.text("key", block.key);
        if (br.has("key") && block.key.empty()) br.fail("key", "must not be empty");
        block.valid = reader.validity(br, bpath);
        std::vector<Place> places;
        // In the order they are written (the table's own is by key), so that of two fields
        // that overlap the later is the one reported.
        std::vector<std::pair<std::string_view, const toml::node*>> written;
        for (const auto& [k, v] : *bt) written.emplace_back(k.str(), &v);
        std::stable_sort(written.begin(), written.end(), [](const auto& a, const auto& b) {
            return a.second->source().begin.line < b.second->source().begin.line;
        });
        for (const auto& [k, v] : written) {
            const auto q = modbus::parse_quantity(k);
            if (!q) continue;
            br.known(k);
            const std::string fpath = bpath + "." + std::string{k};
            block.fields.push_back(reader.field(*q, *v, fpath));
            places.push_back({v->source().begin.line, fpath});
        }
        br.finish();
        block_places.push_back({bt->source().begin.line, bpath});
        block_valid_places.push_back({br.line_of("valid"), bpath + ".valid"});
        field_places.push_back(std::move(places));
        map.vessels.push_back(std::move(block));
    }
    if (const auto p = modbus::check_map(map)) {
        const bool block = p->field == modbus::MapProblem::npos;
        Place where = block
                          ? (p->validity ? block_valid_places[p->vessel] : block_places[p->vessel])
                          : field_places[p->vessel][p->field];
        if (!block && p->validity) where.path += ".valid";
        fail_at(file, where.line, where.path, p->problem);
    }
    return map;
}

void read_maps(const toml::table& doc, const std::string& file, std::vector<modbus::Map>& maps) {
    const toml::node* root = doc.get("modbus");
    if (root == nullptr) return;
    const toml::table* mt = root->as_table();
    if (mt == nullptr) fail_at(file, root->source().begin.line, "modbus", "expected a table");
    TableReader top{*mt, file, "modbus"};
    top.table("map", [&](const toml::table& all, const std::string& path) {
        for (const auto& [name, node] : all) {
            const std::string p = path + "." + std::string{name.str()};
            const toml::table* t = node.as_table();
            if (t == nullptr) fail_at(file, node.source().begin.line, p, "expected a table");
            modbus::Map m = read_map(std::string{name.str()}, *t, file, p);
            const auto same = std::find_if(maps.begin(), maps.end(),
                                           [&](const modbus::Map& x) { return x.name == m.name; });
            if (same != maps.end()) {
                *same = std::move(m);
            } else {
                maps.push_back(std::move(m));
            }
        }
    });
    top.finish();
}

}  // namespace

std::string_view builtin_modbus_maps_text() noexcept {
    return modbus_default_map_text;
}

const std::vector<modbus::Map>& builtin_modbus_maps() {
    static const std::vector<modbus::Map> maps = [] {
        const std::string file = "config/modbus/default.toml (built in)";
        std::vector<modbus::Map> m;
        // The text is the build's own (config/modbus/default.toml, tested by modbus_map_test):
        // a problem in it is a bug, not a setup error, so it stops the program where it is met.
        const SetupResult<> read = guarded([&] {
            try {
                read_maps(toml::parse(builtin_modbus_maps_text(), file), file, m);
            } catch (const toml::parse_error& e) {
                fail_at(file, e.source().begin.line, "(syntax)", std::string{e.description()});
            }
        });
        if (!read) {
            std::fprintf(stderr, "%s\n", read.error().message.c_str());
            std::abort();
        }
        return m;
    }();
    return maps;
}

SetupResult<std::vector<modbus::Map>> load_modbus_maps(const toml::table& doc,
                                                       const std::string& file) {
    return guarded([&] {
        std::vector<modbus::Map> maps = builtin_modbus_maps();
        read_maps(doc, file, maps);
        return maps;
    });
}

const modbus::Map* find_modbus_map(const std::vector<modbus::Map>& maps,
                                   std::string_view name) noexcept {
    for (const modbus::Map& m : maps) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

}  // namespace wake::config
