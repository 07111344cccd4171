// Modbus register maps; see modbus_map.hpp.
#include "codec/modbus_map.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace wake::codec::modbus {

namespace {

constexpr std::array<std::string_view, quantity_count> quantity_keys = {
    "heading_true", "heading_magnetic", "variation", "stw",  "sog",  "cog", "latitude",
    "longitude",    "rate_of_turn",     "length",    "beam", "mmsi", "name"};

bool byte_swapped(WordOrder o) noexcept {
    return o == WordOrder::badc || o == WordOrder::dcba;
}

std::string table_name(Table t) {
    constexpr const char* names[] = {"holding", "input", "coils"};
    return names[static_cast<std::size_t>(t)];
}

}  // namespace

std::string_view quantity_key(Quantity q) noexcept {
    return quantity_keys[static_cast<std::size_t>(q)];
}

std::optional<Quantity> parse_quantity(std::string_view key) noexcept {
    for (std::size_t i = 0; i < quantity_keys.size(); ++i) {
        if (quantity_keys[i] == key) return static_cast<Quantity>(i);
    }
    return std::nullopt;
}

std::size_t MapField::span() const noexcept {
    return quantity == Quantity::name ? registers : register_count(field.type);
}

std::vector<Range> Map::needed() const {
    std::vector<Range> out;
    const auto flag = [&](const std::optional<Validity>& v) {
        if (v) out.push_back(Range{v->table, v->address, 1});
    };
    for (const VesselBlock& b : vessels) {
        flag(b.valid);
        for (const MapField& f : b.fields) {
            out.push_back(Range{f.table, f.address, static_cast<std::uint16_t>(f.span())});
            flag(f.valid);
        }
    }
    return out;
}

std::optional<MapProblem> check_map(const Map& map) {
    struct Occupied {
        Table table;
        std::uint32_t begin, end;  // [begin, end)
        std::size_t vessel, field;
    };
    std::vector<Occupied> taken;
    std::vector<Occupied> flags;
    bool own = false;
    for (std::size_t v = 0; v < map.vessels.size(); ++v) {
        const VesselBlock& b = map.vessels[v];
        const auto problem = [&](std::size_t f, std::string why) {
            return MapProblem{v, f, false, std::move(why)};
        };
        if (b.key.empty()) {
            if (own)
                return problem(MapProblem::npos,
                               "a second vessel without a key (only one "
                               "may be the own ship): give it a key");
            own = true;
        }
        for (std::size_t o = 0; o < v; ++o) {
            if (!b.key.empty() && map.vessels[o].key == b.key)
                return problem(MapProblem::npos, "key \"" + b.key + "\" is another vessel's too");
        }
        if (b.fields.empty()) return problem(MapProblem::npos, "a vessel with no fields");
        if (b.valid)
            flags.push_back(
                {b.valid->table, b.valid->address, b.valid->address + 1U, v, MapProblem::npos});
        std::array<bool, quantity_count> seen{};
        for (std::size_t f = 0; f < b.fields.size(); ++f) {
            const MapField& m = b.fields[f];
            auto& s = seen[static_cast<std::size_t>(m.quantity)];
            if (s) return problem(f, std::string{quantity_key(m.quantity)} + " given twice");
            s = true;
            if (m.table == Table::coils)
                return problem(f,
                               "coils hold validity flags only; a value is in holding or "
                               "input registers");
            if (m.quantity == Quantity::name) {
                if (m.registers == 0) return problem(f, "a name needs registers = N (N ≥ 1)");
            } else if (m.quantity == Quantity::mmsi &&
                       (m.field.type == Type::f32 || m.field.type == Type::f64)) {
                return problem(f, "an MMSI is an integer (u32, i32, u16)");
            }
            const auto end = static_cast<std::uint32_t>(m.address + m.span());
            if (end > 65536U) {
                return problem(f, "registers " + std::to_string(m.address) + ".." +
                                      std::to_string(end - 1) +
                                      " run past the last address, 65535");
            }
            for (const Occupied& o : taken) {
                if (o.table == m.table && m.address < o.end && o.begin < end) {
                    const std::string other =
                        o.vessel == v ? std::string{quantity_key(b.fields[o.field].quantity)}
                                      : std::string{quantity_key(
                                            map.vessels[o.vessel].fields[o.field].quantity)} +
                                            " of vessel " + std::to_string(o.vessel + 1);
                    return problem(f, table_name(m.table) + " registers " +
                                          std::to_string(m.address) + ".." +
                                          std::to_string(end - 1) + " overlap " + other);
                }
            }
            taken.push_back({m.table, m.address, end, v, f});
            if (m.valid)
                flags.push_back({m.valid->table, m.valid->address, m.valid->address + 1U, v, f});
        }
    }
    for (const Occupied& flag : flags) {
        for (const Occupied& o : taken) {
            if (o.table == flag.table && flag.begin < o.end && o.begin < flag.end) {
                return MapProblem{
                    flag.vessel, flag.field, true,
                    "validity register " + std::to_string(flag.begin) + " is a register of " +
                        std::string{quantity_key(map.vessels[o.vessel].fields[o.field].quantity)}};
            }
        }
    }
    return std::nullopt;
}

void RegisterImage::put(const Range& range, std::span<const std::uint16_t> values) {
    if (used_ == blocks_.size()) blocks_.emplace_back();
    Block& b = blocks_[used_++];
    b.range = range;
    b.values.assign(values.begin(), values.end());
    b.range.count = static_cast<std::uint16_t>(b.values.size());
}

std::span<const std::uint16_t> RegisterImage::get(Table table, std::uint16_t address,
                                                  std::size_t count) const noexcept {
    for (std::size_t i = 0; i < used_; ++i) {
        const Block& b = blocks_[i];
        if (b.range.table != table || address < b.range.address) continue;
        const std::size_t from = address - b.range.address;
        if (from + count <= b.values.size()) return {b.values.data() + from, count};
    }
    return {};
}

namespace {

/// The flag's state: true or false if read, nothing if not.
std::optional<bool> flag_state(const RegisterImage& image, const Validity& v) {
    const auto w = image.get(v.table, v.address, 1);
    if (w.empty()) return std::nullopt;
    return w[0] != 0;
}

}  // namespace

void decode_map(const Map& map, const RegisterImage& image, std::vector<Observation>& out,
                std::string_view sentence) {
    for (const VesselBlock& b : map.vessels) {
        if (b.valid && flag_state(image, *b.valid) != true) continue;
        Observation obs;
        obs.identity = Identity::own_ship;
        if (!b.key.empty()) obs.vessel_key = b.key;
        obs.sentence = std::string{sentence};
        bool any_read = false;
        std::optional<double> lat;
        std::optional<double> lon;
        for (const MapField& f : b.fields) {
            const auto regs = image.get(f.table, f.address, f.span());
            if (regs.empty()) continue;
            any_read = true;
            if (f.valid && flag_state(image, *f.valid) != true) continue;
            if (f.quantity == Quantity::name) {
                std::string text = decode_text(regs, f.field.order);
                if (!text.empty()) obs.name = std::move(text);
                continue;
            }
            const std::optional<double> v = decode(regs, f.field);
            if (!v) continue;
            switch (f.quantity) {
                case Quantity::heading_true:
                    obs.heading_true_deg = v;
                    break;
                case Quantity::heading_magnetic:
                    obs.heading_magnetic_deg = v;
                    break;
                case Quantity::variation:
                    obs.magnetic_variation_deg = v;
                    break;
                case Quantity::stw:
                    obs.stw_kn = v;
                    break;
                case Quantity::sog:
                    obs.sog_kn = v;
                    break;
                case Quantity::cog:
                    obs.cog_true_deg = v;
                    break;
                case Quantity::latitude:
                    lat = v;
                    break;
                case Quantity::longitude:
                    lon = v;
                    break;
                case Quantity::rate_of_turn:
                    obs.rot_deg_per_min = v;
                    break;
                case Quantity::length:
                    // The gateway's position is taken as the hull's centre.
                    obs.to_bow_m = *v / 2.0;
                    obs.to_stern_m = *v / 2.0;
                    break;
                case Quantity::beam:
                    obs.to_port_m = *v / 2.0;
                    obs.to_starboard_m = *v / 2.0;
                    break;
                case Quantity::mmsi:
                    if (*v >= 1.0 && *v <= 999999999.0) obs.mmsi = static_cast<std::uint32_t>(*v);
                    break;
                case Quantity::name:
                    break;
            }
        }
        if (!any_read) continue;
        // A position is both halves or neither: half a fix would put the ship on the equator.
        if (lat && lon) {
            obs.lat_deg = lat;
            obs.lon_deg = lon;
        }
        out.push_back(std::move(obs));
    }
}

std::optional<std::uint64_t> encode(double value, const Field& field) noexcept {
    if (!std::isfinite(value) || field.scale == 0.0) return std::nullopt;
    constexpr double deg_per_rad = 180.0 / std::numbers::pi;
    constexpr double kn_per_mps = 3600.0 / 1852.0;
    double v = value;
    switch (field.unit) {
        case Unit::rad:
            v /= deg_per_rad;
            break;
        case Unit::mps:
            v /= kn_per_mps;
            break;
        case Unit::rad_per_s:
            v /= deg_per_rad * 60.0;
            break;
        case Unit::deg_1e7:
            v /= 1e-7;
            break;
        case Unit::deg:
        case Unit::kn:
        case Unit::deg_per_min:
        case Unit::m:
        case Unit::none:
            break;
    }
    const double raw = (v - field.offset) / field.scale;
    std::optional<std::uint64_t> bits;
    const auto integer = [&](double lo, double hi, std::uint64_t mask) {
        const double r = std::nearbyint(raw);
        if (r < lo || r > hi) return;
        bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(r)) & mask;
    };
    switch (field.type) {
        case Type::u16:
            integer(0.0, 65535.0, 0xFFFFU);
            break;
        case Type::i16:
            integer(-32768.0, 32767.0, 0xFFFFU);
            break;
        case Type::u32:
            integer(0.0, 4294967295.0, 0xFFFFFFFFU);
            break;
        case Type::i32:
            integer(-2147483648.0, 2147483647.0, 0xFFFFFFFFU);
            break;
        case Type::f32: {
            const auto f = static_cast<float>(raw);
            if (std::isfinite(f)) bits = std::bit_cast<std::uint32_t>(f);
            break;
        }
        case Type::f64:
            bits = std::bit_cast<std::uint64_t>(raw);
            break;
    }
    if (bits && field.not_available && *bits == *field.not_available) return std::nullopt;
    return bits;
}

void encode_text(std::string_view text, WordOrder order,
                 std::span<std::uint16_t> registers) noexcept {
    for (std::size_t i = 0; i < registers.size(); ++i) {
        const auto at = [&](std::size_t k) -> std::uint8_t {
            return k < text.size() ? static_cast<std::uint8_t>(text[k]) : std::uint8_t{' '};
        };
        std::uint8_t hi = at(2 * i);
        std::uint8_t lo = at(2 * i + 1);
        if (byte_swapped(order)) std::swap(hi, lo);
        registers[i] = static_cast<std::uint16_t>(hi << 8U | lo);
    }
}

std::string decode_text(std::span<const std::uint16_t> registers, WordOrder order) {
    std::string s;
    s.reserve(registers.size() * 2);
    for (const std::uint16_t w : registers) {
        auto hi = static_cast<char>(w >> 8U);
        auto lo = static_cast<char>(w & 0xFFU);
        if (byte_swapped(order)) std::swap(hi, lo);
        s.push_back(hi);
        s.push_back(lo);
    }
    // Up to the first NUL, printable ASCII only (anything else becomes '?').
    if (const auto nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
    for (char& c : s) {
        if (c < 0x20 || c > 0x7E) c = '?';
    }
    while (!s.empty() && (s.back() == ' ' || s.back() == '@')) s.pop_back();
    return s;
}

}  // namespace wake::codec::modbus
