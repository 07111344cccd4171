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

    SetupResult<std::uint16_t> address(TableReader& r, std::string_view key,
                                       std::uint32_t span = 1) const {
        if (!r.has(key)) return r.fail(key, "an address is needed");
        std::uint32_t raw = 0;
        if (SetupResult<> read =
                r.count(key, raw, 0, std::numeric_limits<std::uint32_t>::max()).status();
            !read) {
            return std::move(read).error();
        }
        const std::int64_t a = std::int64_t{raw} - defaults_.address_base;
        if (a < 0) {
            return r.fail(key, "address " + std::to_string(raw) + " is below address_base " +
                                   std::to_string(defaults_.address_base));
        }
        if (a + span > 65536) {
            return r.fail(key, "address " + std::to_string(raw) + " (register " +
                                   std::to_string(a) + " as sent) with " + std::to_string(span) +
                                   " register(s) runs past the last, 65535");
        }
        return static_cast<std::uint16_t>(a);
    }

    SetupResult<modbus::Table> table(TableReader& r, modbus::Table fallback,
                                     bool coils_allowed) const {
        modbus::Table t = fallback;
        if (SetupResult<> read = r.choice("table", {"holding", "input", "coils"},
                                          [&](std::size_t i) { t = static_cast<modbus::Table>(i); })
                                     .status();
            !read) {
            return std::move(read).error();
        }
        if (t == modbus::Table::coils && !coils_allowed) {
            return r.fail("table",
                          "coils hold validity flags only; a value is in \"holding\" or "
                          "\"input\" registers");
        }
        return t;
    }

    SetupResult<modbus::WordOrder> order(TableReader& r, modbus::WordOrder fallback) const {
        std::string text;
        if (SetupResult<> read = r.text("word_order", text).status(); !read) {
            return std::move(read).error();
        }
        if (!r.has("word_order")) return fallback;
        const auto o = modbus::parse_word_order(text);
        if (!o) {
            return r.fail("word_order", "\"" + text + "\" is not one of ABCD, CDAB, BADC, DCBA");
        }
        return *o;
    }

    /// `valid = { table = "coils", address = N }` in `r`'s table, if there.
    SetupResult<std::optional<modbus::Validity>> validity(TableReader& r) const {
        std::optional<modbus::Validity> out;
        r.table("valid", [&](const toml::table& t, const std::string& p) -> SetupResult<> {
            TableReader v{t, file_, p};
            modbus::Validity flag;
            const SetupResult<modbus::Table> table_read = table(v, modbus::Table::coils, true);
            if (!table_read) return table_read.error();
            flag.table = *table_read;
            const SetupResult<std::uint16_t> address_read = address(v, "address");
            if (!address_read) return address_read.error();
            flag.address = *address_read;
            if (SetupResult<> done = v.finish(); !done) return done;
            out = flag;
            return {};
        });
        if (SetupResult<> read = r.status(); !read) return std::move(read).error();
        return out;
    }

    SetupResult<modbus::MapField> field(modbus::Quantity q, const toml::node& node,
                                        const std::string& path) const {
        const toml::table* t = node.as_table();
        if (t == nullptr) {
            return config_error(file_, node.source().begin.line, path,
                                "expected a table, { address = N, … }");
        }
        TableReader r{*t, file_, path};
        modbus::MapField f;
        f.quantity = q;
        const SetupResult<modbus::Table> table_read = table(r, defaults_.table, false);
        if (!table_read) return table_read.error();
        f.table = *table_read;
        const SetupResult<modbus::WordOrder> order_read = order(r, defaults_.order);
        if (!order_read) return order_read.error();
        f.field.order = *order_read;
        if (q == modbus::Quantity::name) {
            std::uint32_t n = 0;
            // At most 64 characters, as every name waked takes (a name becomes a label clients
            // are sent).
            if (SetupResult<> read = r.count("registers", n, 1, 32).status(); !read) {
                return std::move(read).error();
            }
            if (!r.has("registers"))
                return r.fail("registers", "a name needs registers = N (1..32)");
            f.registers = static_cast<std::uint16_t>(n);
            std::string type = "string";
            if (SetupResult<> read = r.text("type", type).status(); !read) {
                return std::move(read).error();
            }
            if (type != "string") return r.fail("type", "a name's type is \"string\"");
            const SetupResult<std::uint16_t> address_read = address(r, "address", n);
            if (!address_read) return address_read.error();
            f.address = *address_read;
        } else {
            std::string type = "u16";
            if (SetupResult<> read = r.text("type", type).status(); !read) {
                return std::move(read).error();
            }
            const auto ty = modbus::parse_type(type);
            if (!ty) {
                return r.fail("type",
                              "\"" + type + "\" is not one of u16, i16, u32, i32, f32, f64");
            }
            f.field.type = *ty;
            const SetupResult<std::uint16_t> address_read =
                address(r, "address", static_cast<std::uint32_t>(modbus::register_count(*ty)));
            if (!address_read) return address_read.error();
            f.address = *address_read;
            if (SetupResult<> read = r.number("scale", f.field.scale, -1e12, 1e12)
                                         .number("offset", f.field.offset, -1e12, 1e12)
                                         .status();
                !read) {
                return std::move(read).error();
            }
            if (f.field.scale == 0.0) return r.fail("scale", "a scale of 0 reads every value as 0");
            const UnitKind kind = unit_kind_of(q);
            f.field.unit = default_unit(kind);
            std::string unit;
            if (SetupResult<> read = r.text("unit", unit).status(); !read) {
                return std::move(read).error();
            }
            if (r.has("unit")) {
                const auto u = modbus::parse_unit(unit);
                if (!u || !unit_fits(kind, *u)) {
                    return r.fail("unit", "\"" + unit + "\" is not a unit of " +
                                              std::string{modbus::quantity_key(q)} + " (" +
                                              unit_list(kind) + ")");
                }
                f.field.unit = *u;
            }
            if (const toml::node* na = t->get("not_available")) {
                const auto v = na->value_exact<std::int64_t>();
                if (!v) return r.fail("not_available", "expected an integer (0xFFFF, -1, …)");
                const std::size_t bits = 16 * modbus::register_count(*ty);
                const std::uint64_t mask =
                    bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1U;
                const bool fits = *v < 0 ? bits == 64 || *v >= -(std::int64_t{1} << (bits - 1))
                                         : bits == 64 || static_cast<std::uint64_t>(*v) <= mask;
                if (!fits) {
                    return r.fail("not_available", std::to_string(*v) + " does not fit a " +
                                                       std::string{modbus::type_name(*ty)});
                }
                f.field.not_available = static_cast<std::uint64_t>(*v) & mask;
            }
            r.known("not_available");
        }
        SetupResult<std::optional<modbus::Validity>> valid = validity(r);
        if (!valid) return std::move(valid).error();
        f.valid = *valid;
        if (SetupResult<> done = r.finish(); !done) return std::move(done).error();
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

SetupResult<modbus::Map> read_map(const std::string& name, const toml::table& t,
                                  const std::string& file, const std::string& path) {
    TableReader top{t, file, path};
    Defaults d;
    MapReader probe{file, d};
    const SetupResult<modbus::Table> table_read = probe.table(top, modbus::Table::holding, false);
    if (!table_read) return table_read.error();
    d.table = *table_read;
    const SetupResult<modbus::WordOrder> order_read = probe.order(top, modbus::WordOrder::abcd);
    if (!order_read) return order_read.error();
    d.order = *order_read;
    double base = 0.0;
    if (SetupResult<> read = top.number("address_base", base, 0.0, 465536.0).status(); !read) {
        return std::move(read).error();
    }
    if (base != static_cast<double>(static_cast<std::int64_t>(base))) {
        return top.fail("address_base", "expected an integer");
    }
    d.address_base = static_cast<std::int64_t>(base);
    if (SetupResult<> done = top.known("vessel").finish(); !done) return std::move(done).error();
    modbus::Map map;
    map.name = name;
    const MapReader reader{file, d};
    std::vector<Place> block_places;
    std::vector<Place> block_valid_places;
    std::vector<std::vector<Place>> field_places;
    const toml::node* vessels = t.get("vessel");
    const toml::array* blocks = vessels != nullptr ? vessels->as_array() : nullptr;
    if (blocks == nullptr || blocks->empty()) {
        return top.fail("vessel", "a map needs at least one [[" + path + ".vessel]]");
    }
    for (std::size_t i = 0; i < blocks->size(); ++i) {
        const toml::node& node = *blocks->get(i);
        const std::string bpath = path + ".vessel[" + std::to_string(i) + "]";
        const toml::table* bt = node.as_table();
        if (bt == nullptr) {
            return config_error(file, node.source().begin.line, bpath, "expected a table");
        }
        TableReader br{*bt, file, bpath};
        modbus::VesselBlock block;
        if (SetupResult<> read = br.text("key", block.key).status(); !read) {
            return std::move(read).error();
        }
        if (br.has("key") && block.key.empty()) return br.fail("key", "must not be empty");
        SetupResult<std::optional<modbus::Validity>> valid = reader.validity(br);
        if (!valid) return std::move(valid).error();
        block.valid = *valid;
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
            SetupResult<modbus::MapField> f = reader.field(*q, *v, fpath);
            if (!f) return std::move(f).error();
            block.fields.push_back(std::move(f).value());
            places.push_back({v->source().begin.line, fpath});
        }
        if (SetupResult<> done = br.finish(); !done) return std::move(done).error();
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
        return config_error(file, where.line, where.path, p->problem);
    }
    return map;
}

SetupResult<> read_maps(const toml::table& doc, const std::string& file,
                        std::vector<modbus::Map>& maps) {
    const toml::node* root = doc.get("modbus");
    if (root == nullptr) return {};
    const toml::table* mt = root->as_table();
    if (mt == nullptr) {
        return config_error(file, root->source().begin.line, "modbus", "expected a table");
    }
    TableReader top{*mt, file, "modbus"};
    top.table("map", [&](const toml::table& all, const std::string& path) -> SetupResult<> {
        for (const auto& [name, node] : all) {
            const std::string p = path + "." + std::string{name.str()};
            const toml::table* t = node.as_table();
            if (t == nullptr) {
                return config_error(file, node.source().begin.line, p, "expected a table");
            }
            SetupResult<modbus::Map> m = read_map(std::string{name.str()}, *t, file, p);
            if (!m) return std::move(m).error();
            const auto same = std::find_if(maps.begin(), maps.end(),
                                           [&](const modbus::Map& x) { return x.name == m->name; });
            if (same != maps.end()) {
                *same = std::move(m).value();
            } else {
                maps.push_back(std::move(m).value());
            }
        }
        return {};
    });
    return top.finish();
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
        const SetupResult<> read = [&]() -> SetupResult<> {
            // toml++ reports syntax by exception (its default build); caught here, as
            // parse_file() does.
            try {
                return read_maps(toml::parse(builtin_modbus_maps_text(), file), file, m);
            } catch (const toml::parse_error& e) {
                return config_error(file, e.source().begin.line, "(syntax)",
                                    std::string{e.description()});
            }
        }();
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
    std::vector<modbus::Map> maps = builtin_modbus_maps();
    if (SetupResult<> read = read_maps(doc, file, maps); !read) return std::move(read).error();
    return maps;
}

const modbus::Map* find_modbus_map(const std::vector<modbus::Map>& maps,
                                   std::string_view name) noexcept {
    for (const modbus::Map& m : maps) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

}  // namespace wake::config
