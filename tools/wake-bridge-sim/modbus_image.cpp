// The Modbus gateway's registers; see modbus_image.hpp.
#include "modbus_image.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <limits>
#include <utility>

namespace wake::bridge_sim {

namespace mb = codec::modbus;

ModbusVesselValues modbus_vessel_values(const BridgeSim& sim, const model::ScenarioPlayer& player,
                                        std::size_t i) {
    const codec::ais::AisPosition p = sim.ais_position(player, i);
    const SimVessel& v = sim.vessels()[i];
    ModbusVesselValues out;
    const auto set = [&](mb::Quantity q, std::optional<double> value) {
        out.values[static_cast<std::size_t>(q)] = value;
    };
    set(mb::Quantity::heading_true, p.heading_deg);
    set(mb::Quantity::heading_magnetic, p.heading_deg);
    set(mb::Quantity::variation, 0.0);
    set(mb::Quantity::stw, p.sog_kn);
    set(mb::Quantity::sog, p.sog_kn);
    set(mb::Quantity::cog, p.cog_deg);
    set(mb::Quantity::latitude, p.lat_deg);
    set(mb::Quantity::longitude, p.lon_deg);
    set(mb::Quantity::rate_of_turn, p.rate_deg_min);
    // A class with no size leaves it 0: unknown, not a hull of no length.
    if (v.length_m > 0.0) set(mb::Quantity::length, v.length_m);
    if (v.beam_m > 0.0) set(mb::Quantity::beam, v.beam_m);
    set(mb::Quantity::mmsi, static_cast<double>(v.mmsi));
    out.name = v.name;
    return out;
}

std::uint64_t absent_bits(const mb::Field& field) noexcept {
    if (field.not_available) return *field.not_available;
    switch (field.type) {
        case mb::Type::f32:
            return std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN());
        case mb::Type::f64:
            return std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN());
        case mb::Type::u16:
        case mb::Type::i16:
        case mb::Type::u32:
        case mb::Type::i32:
            break;
    }
    return 0;
}

ModbusImage::ModbusImage(mb::Map map, const BridgeSim& sim)
    : map_(std::move(map)), block_vessel_(map_.vessels.size()) {
    assert(!mb::check_map(map_));
    std::size_t next = 0;  // the next scenario vessel for a keyed block
    const std::size_t own = sim.own_index();
    const std::size_t count = sim.vessels().size();
    for (std::size_t b = 0; b < map_.vessels.size(); ++b) {
        if (map_.vessels[b].key.empty()) {
            block_vessel_[b] = own;
            continue;
        }
        if (next == own) ++next;
        if (next < count) block_vessel_[b] = next++;
    }
    std::size_t holding = 0;
    std::size_t input = 0;
    std::size_t coils = 0;
    for (const mb::Range& r : map_.needed()) {
        const std::size_t end = std::size_t{r.address} + r.count;
        std::size_t& size = r.table == mb::Table::holding ? holding
                            : r.table == mb::Table::input ? input
                                                          : coils;
        size = std::max(size, end);
    }
    holding_.assign(holding, 0);
    input_.assign(input, 0);
    coils_.assign(coils, 0);
    for (std::size_t b = 0; b < map_.vessels.size(); ++b) write_block(b, nullptr);
}

std::size_t ModbusImage::served() const noexcept {
    return static_cast<std::size_t>(std::count_if(block_vessel_.begin(), block_vessel_.end(),
                                                  [](const auto& v) { return v.has_value(); }));
}

void ModbusImage::update(const BridgeSim& sim, const model::ScenarioPlayer& player) {
    // Every flag clear first, so that a flag shared by blocks ends up set if any sets it.
    for (const mb::VesselBlock& block : map_.vessels) {
        if (block.valid) set_flag(*block.valid, false);
        for (const mb::MapField& f : block.fields) {
            if (f.valid) set_flag(*f.valid, false);
        }
    }
    for (std::size_t b = 0; b < map_.vessels.size(); ++b) {
        if (!block_vessel_[b]) continue;
        const ModbusVesselValues values = modbus_vessel_values(sim, player, *block_vessel_[b]);
        write_block(b, &values);
    }
}

std::span<std::uint16_t> ModbusImage::registers(mb::Table table) {
    return table == mb::Table::input ? std::span<std::uint16_t>{input_}
                                     : std::span<std::uint16_t>{holding_};
}

void ModbusImage::set_flag(const mb::Validity& flag, bool on) {
    if (flag.table == mb::Table::coils) {
        coils_[flag.address] = on ? 1 : 0;
    } else {
        registers(flag.table)[flag.address] = on ? 1 : 0;
    }
}

void ModbusImage::write_block(std::size_t b, const ModbusVesselValues* values) {
    const mb::VesselBlock& block = map_.vessels[b];
    for (const mb::MapField& f : block.fields) {
        const std::span<std::uint16_t> regs = registers(f.table).subspan(f.address, f.span());
        bool has_value = false;
        if (f.quantity == mb::Quantity::name) {
            const std::string_view name = values != nullptr ? values->name : std::string_view{};
            mb::encode_text(name, f.field.order, regs);
            has_value = !name.empty();
        } else {
            std::optional<std::uint64_t> bits;
            if (values != nullptr) {
                if (const std::optional<double>& v = (*values)[f.quantity]) {
                    bits = mb::encode(*v, f.field);
                }
            }
            has_value = bits.has_value();
            mb::disassemble(bits.value_or(absent_bits(f.field)), f.field.type, f.field.order, regs);
        }
        if (f.valid && has_value) set_flag(*f.valid, true);
    }
    if (block.valid && values != nullptr) set_flag(*block.valid, true);
}

}  // namespace wake::bridge_sim
