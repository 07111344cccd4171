// Modbus register values; see modbus.hpp.
#include "codec/modbus.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <numbers>

namespace wake::codec::modbus {

namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) noexcept {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (std::tolower(static_cast<unsigned char>(a[i])) !=
            std::tolower(static_cast<unsigned char>(b[i]))) {
            return false;
        }
    }
    return true;
}

constexpr std::array<std::string_view, 6> type_names = {"u16", "i16", "u32", "i32", "f32", "f64"};
constexpr std::array<std::string_view, 4> order_names = {"ABCD", "CDAB", "BADC", "DCBA"};

bool words_swapped(WordOrder o) noexcept {
    return o == WordOrder::cdab || o == WordOrder::dcba;
}
bool bytes_swapped(WordOrder o) noexcept {
    return o == WordOrder::badc || o == WordOrder::dcba;
}
std::uint16_t swap_bytes(std::uint16_t w) noexcept {
    return static_cast<std::uint16_t>(static_cast<unsigned>(w) << 8U |
                                      static_cast<unsigned>(w) >> 8U);
}

}  // namespace

std::size_t register_count(Type type) noexcept {
    switch (type) {
        case Type::u16:
        case Type::i16:
            return 1;
        case Type::u32:
        case Type::i32:
        case Type::f32:
            return 2;
        case Type::f64:
            return 4;
    }
    return 1;
}

std::optional<Type> parse_type(std::string_view text) noexcept {
    for (std::size_t i = 0; i < type_names.size(); ++i) {
        if (equal_ignoring_case(text, type_names[i])) return static_cast<Type>(i);
    }
    return std::nullopt;
}

std::optional<WordOrder> parse_word_order(std::string_view text) noexcept {
    for (std::size_t i = 0; i < order_names.size(); ++i) {
        if (equal_ignoring_case(text, order_names[i])) return static_cast<WordOrder>(i);
    }
    return std::nullopt;
}

std::optional<Unit> parse_unit(std::string_view text) noexcept {
    struct Name {
        std::string_view text;
        Unit unit;
    };
    static constexpr Name names[] = {{"deg", Unit::deg},
                                     {"rad", Unit::rad},
                                     {"kn", Unit::kn},
                                     {"m/s", Unit::mps},
                                     {"deg/min", Unit::deg_per_min},
                                     {"rad/s", Unit::rad_per_s},
                                     {"1e-7 deg", Unit::deg_1e7},
                                     {"m", Unit::m},
                                     {"", Unit::none}};
    for (const Name& n : names) {
        if (text == n.text) return n.unit;
    }
    return std::nullopt;
}

std::string_view type_name(Type type) noexcept {
    return type_names[static_cast<std::size_t>(type)];
}

std::string_view word_order_name(WordOrder order) noexcept {
    return order_names[static_cast<std::size_t>(order)];
}

std::uint64_t assemble(std::span<const std::uint16_t> registers, Type type,
                       WordOrder order) noexcept {
    const std::size_t n = register_count(type);
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < n && i < registers.size(); ++i) {
        // The i-th most significant word of the value.
        std::uint16_t w = registers[words_swapped(order) ? n - 1 - i : i];
        if (bytes_swapped(order)) w = swap_bytes(w);
        bits = bits << 16U | w;
    }
    return bits;
}

void disassemble(std::uint64_t bits, Type type, WordOrder order,
                 std::span<std::uint16_t> registers) noexcept {
    const std::size_t n = register_count(type);
    for (std::size_t i = 0; i < n && i < registers.size(); ++i) {
        auto w = static_cast<std::uint16_t>(bits >> (16U * (n - 1 - i)));
        if (bytes_swapped(order)) w = swap_bytes(w);
        registers[words_swapped(order) ? n - 1 - i : i] = w;
    }
}

double raw_value(std::uint64_t bits, Type type) noexcept {
    switch (type) {
        case Type::u16:
            return static_cast<double>(static_cast<std::uint16_t>(bits));
        case Type::i16:
            return static_cast<double>(static_cast<std::int16_t>(static_cast<std::uint16_t>(bits)));
        case Type::u32:
            return static_cast<double>(static_cast<std::uint32_t>(bits));
        case Type::i32:
            return static_cast<double>(static_cast<std::int32_t>(static_cast<std::uint32_t>(bits)));
        case Type::f32:
            return static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(bits)));
        case Type::f64:
            return std::bit_cast<double>(bits);
    }
    return 0.0;
}

std::optional<double> decode(std::span<const std::uint16_t> registers,
                             const Field& field) noexcept {
    if (registers.size() < register_count(field.type)) return std::nullopt;
    const std::uint64_t bits = assemble(registers, field.type, field.order);
    if (field.not_available && bits == *field.not_available) return std::nullopt;
    const double raw = raw_value(bits, field.type);
    if (!std::isfinite(raw)) return std::nullopt;
    const double v = raw * field.scale + field.offset;
    constexpr double deg_per_rad = 180.0 / std::numbers::pi;
    constexpr double kn_per_mps = 3600.0 / 1852.0;  // the international knot, 1852 m an hour
    switch (field.unit) {
        case Unit::rad:
            return v * deg_per_rad;
        case Unit::mps:
            return v * kn_per_mps;
        case Unit::rad_per_s:
            return v * deg_per_rad * 60.0;
        case Unit::deg_1e7:
            return v * 1e-7;
        case Unit::deg:
        case Unit::kn:
        case Unit::deg_per_min:
        case Unit::m:
        case Unit::none:
            return v;
    }
    return v;
}

std::vector<Range> plan_reads(std::span<const Range> needed) {
    std::vector<Range> sorted;
    for (const Range& r : needed) {
        if (r.count > 0) sorted.push_back(r);
    }
    std::sort(sorted.begin(), sorted.end(), [](const Range& a, const Range& b) {
        return a.table != b.table ? a.table < b.table : a.address < b.address;
    });
    std::vector<Range> out;
    // Spans [begin, end) of one table, merged while they overlap or touch, then cut into
    // requests of the most a request may ask for.
    const auto emit = [&](Table table, std::uint32_t begin, std::uint32_t end) {
        const std::uint32_t limit =
            table == Table::coils ? max_coils_per_read : max_registers_per_read;
        for (std::uint32_t a = begin; a < end; a += limit) {
            out.push_back(Range{table, static_cast<std::uint16_t>(a),
                                static_cast<std::uint16_t>(std::min(limit, end - a))});
        }
    };
    std::size_t i = 0;
    while (i < sorted.size()) {
        const Table table = sorted[i].table;
        const std::uint32_t begin = sorted[i].address;
        std::uint32_t end = std::min<std::uint32_t>(begin + sorted[i].count, 65536U);
        ++i;
        while (i < sorted.size() && sorted[i].table == table && sorted[i].address <= end) {
            end = std::max(end, std::min<std::uint32_t>(
                                    std::uint32_t{sorted[i].address} + sorted[i].count, 65536U));
            ++i;
        }
        emit(table, begin, end);
    }
    return out;
}

}  // namespace wake::codec::modbus
