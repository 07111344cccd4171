// The Modbus register image of the harbour scenario: decoded back by the codec's own reader
// (codec::modbus::decode_map, as waked's Modbus source reads a poll) it gives the simulator's
// vessel states; vessels go to the map's blocks as documented; empty blocks and fields hold
// the not-available sentinels with their flags clear.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "bridge_sim_support.hpp"
#include "codec/modbus_map.hpp"
#include "config/modbus_map.hpp"
#include "modbus_image.hpp"

namespace bs = wake::bridge_sim;
namespace mb = wake::codec::modbus;
namespace rd = wake::bridge_sim::test;

namespace {

const mb::Map& default_map() {
    const mb::Map* m =
        wake::config::find_modbus_map(wake::config::builtin_modbus_maps(), "default");
    EXPECT_NE(m, nullptr);
    return *m;
}

/// The map `name` of a TOML text of [modbus.map.NAME] tables.
mb::Map map_from(std::string_view toml_text, const std::string& name) {
    const auto maps = wake::config::load_modbus_maps(toml::parse(toml_text), "test.toml");
    EXPECT_TRUE(maps) << maps.error().message;
    if (!maps) return mb::Map{};
    const mb::Map* m = wake::config::find_modbus_map(*maps, name);
    EXPECT_NE(m, nullptr);
    return *m;
}

/// The whole image as one poll would have read it.
mb::RegisterImage read_all(const bs::ModbusImage& image) {
    const bs::ModbusTables t = image.tables();
    mb::RegisterImage out;
    out.put({mb::Table::holding, 0, static_cast<std::uint16_t>(t.holding.size())}, t.holding);
    out.put({mb::Table::input, 0, static_cast<std::uint16_t>(t.input.size())}, t.input);
    const std::vector<std::uint16_t> coils(t.coils.begin(), t.coils.end());
    out.put({mb::Table::coils, 0, static_cast<std::uint16_t>(coils.size())}, coils);
    return out;
}

std::vector<wake::codec::Observation> decode(const bs::ModbusImage& image) {
    std::vector<wake::codec::Observation> out;
    mb::decode_map(image.map(), read_all(image), out);
    return out;
}

/// The difference of two angles in degrees, folded into [0, 180].
double angle_diff_deg(double a, double b) {
    const double d = std::fmod(std::fabs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

/// The observation of block key `key` ("" for the own ship's), or null.
const wake::codec::Observation* find_key(const std::vector<wake::codec::Observation>& obs,
                                         const std::string& key) {
    for (const auto& o : obs) {
        if (o.vessel_key.value_or("") == key) return &o;
    }
    return nullptr;
}

/// Checks that `o` holds vessel `i`'s state at `h`'s time, to the default map's resolution
/// (1e-7°, 0.01° and kn, 0.1 deg/min and m).
void expect_vessel(const wake::codec::Observation& o, const rd::Harbour& h, std::size_t i) {
    const wake::codec::ais::AisPosition p = h.sim.ais_position(h.player, i);
    const bs::SimVessel& v = h.sim.vessels()[i];
    SCOPED_TRACE(v.id);
    ASSERT_TRUE(o.lat_deg && o.lon_deg);
    EXPECT_NEAR(*o.lat_deg, p.lat_deg, 1e-6);
    EXPECT_NEAR(*o.lon_deg, p.lon_deg, 1e-6);
    ASSERT_TRUE(o.heading_true_deg && o.heading_magnetic_deg && o.cog_true_deg);
    EXPECT_LE(angle_diff_deg(*o.heading_true_deg, h.heading_deg(i)), 0.01);
    EXPECT_LE(angle_diff_deg(*o.heading_magnetic_deg, h.heading_deg(i)), 0.01);
    EXPECT_LE(angle_diff_deg(*o.cog_true_deg, h.heading_deg(i)), 0.01);
    ASSERT_TRUE(o.magnetic_variation_deg);
    EXPECT_EQ(*o.magnetic_variation_deg, 0.0);
    ASSERT_TRUE(o.sog_kn && o.stw_kn);
    EXPECT_NEAR(*o.sog_kn, p.sog_kn, 0.005 + 1e-9);
    EXPECT_NEAR(*o.stw_kn, p.sog_kn, 0.005 + 1e-9);
    ASSERT_TRUE(o.rot_deg_per_min);
    EXPECT_NEAR(*o.rot_deg_per_min, p.rate_deg_min, 0.05 + 1e-9);
    ASSERT_TRUE(o.to_bow_m && o.to_port_m);
    EXPECT_NEAR(*o.to_bow_m * 2.0, v.length_m, 0.05);
    EXPECT_NEAR(*o.to_port_m * 2.0, v.beam_m, 0.05);
    EXPECT_EQ(o.mmsi, v.mmsi);
    EXPECT_EQ(o.name, v.name);
}

}  // namespace

TEST(BridgeSimModbusImage, DefaultMapDecodesToTheSimulatorsVessels) {
    rd::Harbour h{{}};
    bs::ModbusImage image{default_map(), h.sim};
    ASSERT_EQ(image.served(), 3U);
    // t = 0; t = 9.5 s, the ferry halfway through its turn (a rate of turn to read); t = 40 s.
    for (const int steps : {0, 95, 305}) {
        h.advance(steps);
        SCOPED_TRACE("t = " + std::to_string(h.player.time_s()));
        image.update(h.sim, h.player);
        const auto obs = decode(image);
        // The fourth block has no vessel: its flag is clear, so it decodes to nothing.
        ASSERT_EQ(obs.size(), 3U);
        const auto* own = find_key(obs, "");
        const auto* one = find_key(obs, "modbus-1");
        const auto* two = find_key(obs, "modbus-2");
        ASSERT_TRUE(own && one && two);
        expect_vessel(*own, h, 0);  // the container ship, the scenario's first vessel
        expect_vessel(*one, h, 1);
        expect_vessel(*two, h, 2);
    }
}

TEST(BridgeSimModbusImage, TheFerrysTurnReadsAsARateOfTurn) {
    rd::Harbour h{{}};
    bs::ModbusImage image{default_map(), h.sim};
    h.advance(95);  // 9.5 s: the ferry turns at 3°/s from 8 s
    image.update(h.sim, h.player);
    const auto obs = decode(image);
    const auto* ferry = find_key(obs, "modbus-1");
    ASSERT_NE(ferry, nullptr);
    ASSERT_TRUE(ferry->rot_deg_per_min);
    EXPECT_NEAR(*ferry->rot_deg_per_min, 180.0, 0.05);
}

TEST(BridgeSimModbusImage, EmptyBlocksHoldTheSentinelsWithTheirFlagsClear) {
    rd::Harbour h{{}};
    bs::ModbusImage image{default_map(), h.sim};
    const auto check_empty_block = [&](std::size_t base, std::size_t coil) {
        const bs::ModbusTables t = image.tables();
        EXPECT_EQ(t.coils[coil], 0);
        const std::uint16_t expected[25] = {0x7FFF, 0xFFFF, 0x7FFF, 0xFFFF,  // latitude, longitude
                                            0xFFFF, 0xFFFF, 0x7FFF, 0xFFFF, 0xFFFF, 0xFFFF,
                                            0x7FFF, 0xFFFF, 0xFFFF, 0x0000, 0x0000,  // MMSI
                                            0x2020, 0x2020, 0x2020, 0x2020, 0x2020, 0x2020,
                                            0x2020, 0x2020, 0x2020, 0x2020};
        for (std::size_t k = 0; k < 25; ++k) {
            EXPECT_EQ(t.holding[base + k], expected[k]) << "register " << base + k;
        }
    };
    // Before the first step every block is empty.
    for (std::size_t b = 0; b < 4; ++b) check_empty_block(25 * b, b);
    image.update(h.sim, h.player);
    check_empty_block(75, 3);
    const bs::ModbusTables t = image.tables();
    EXPECT_EQ(t.coils[0], 1);
    EXPECT_EQ(t.coils[1], 1);
    EXPECT_EQ(t.coils[2], 1);
    ASSERT_EQ(t.holding.size(), 100U);
    ASSERT_EQ(t.coils.size(), 4U);
    EXPECT_TRUE(t.input.empty());
}

TEST(BridgeSimModbusImage, VesselsGoToTheBlocksInOrderTheOwnShipToTheKeylessOne) {
    constexpr std::string_view maps = R"(
[modbus.map.own_last]
[[modbus.map.own_last.vessel]]
key = "first"
valid = { table = "coils", address = 0 }
mmsi = { address = 0, type = "u32" }
[[modbus.map.own_last.vessel]]
valid = { table = "coils", address = 1 }
mmsi = { address = 2, type = "u32" }

[modbus.map.no_own]
[[modbus.map.no_own.vessel]]
key = "a"
mmsi = { address = 0, type = "u32" }
[[modbus.map.no_own.vessel]]
key = "b"
mmsi = { address = 2, type = "u32" }
[[modbus.map.no_own.vessel]]
key = "c"
valid = { table = "coils", address = 5 }
mmsi = { address = 4, type = "u32" }
)";
    struct Case {
        const char* legend;
        const char* map;
        const char* own;
        std::vector<std::optional<std::size_t>> expected;  // vessel of each block
    };
    const Case cases[] = {
        {"default map, own ship first", "default", "", {0, 1, 2, std::nullopt}},
        {"default map, the tug as own ship", "default", "tug", {2, 0, 1, std::nullopt}},
        {"own block last, one keyed: the tug is not served", "own_last", "", {1, 0}},
        {"own block last, the ferry own", "own_last", "ferry", {0, 1}},
        {"no own block: the own ship is not served", "no_own", "", {1, 2, std::nullopt}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        bs::BridgeSimOptions o;
        o.own_id = c.own;
        rd::Harbour h{o};
        bs::ModbusImage image{
            std::string{c.map} == "default" ? default_map() : map_from(maps, c.map), h.sim};
        std::size_t served = 0;
        for (std::size_t b = 0; b < c.expected.size(); ++b) {
            EXPECT_EQ(image.vessel_of(b), c.expected[b]) << "block " << b;
            if (c.expected[b]) ++served;
        }
        EXPECT_EQ(image.served(), served);
        image.update(h.sim, h.player);
        // Each served block holds its vessel's MMSI; the rest the u32's no-value 0.
        const auto obs = decode(image);
        std::size_t found = 0;
        for (std::size_t b = 0; b < c.expected.size(); ++b) {
            const auto* block = find_key(obs, image.map().vessels[b].key);
            if (!c.expected[b]) {
                // Block "c" has a flag, clear: not decoded at all. Without one a block would be
                // decoded, with no MMSI (0).
                EXPECT_EQ(block, nullptr);
                continue;
            }
            ASSERT_NE(block, nullptr) << "block " << b;
            EXPECT_EQ(block->mmsi, h.sim.vessels()[*c.expected[b]].mmsi);
            ++found;
        }
        EXPECT_EQ(found, served);
    }
}

TEST(BridgeSimModbusImage, FloatsInEveryWordOrderAndFieldFlagsInRegisters) {
    // f32 in each word order, an input-register table, per-field flags in holding registers
    // (one shared by two fields), a value that does not fit its type (an MMSI in a u16) and a
    // float with no sentinel.
    constexpr std::string_view maps = R"(
[modbus.map.floats]
table = "input"
[[modbus.map.floats.vessel]]
heading_true = { address = 0, type = "f32", word_order = "ABCD", valid = { table = "holding", address = 0 } }
cog = { address = 2, type = "f32", word_order = "CDAB", valid = { table = "holding", address = 0 } }
sog = { address = 4, type = "f32", word_order = "BADC", unit = "m/s" }
stw = { address = 6, type = "f32", word_order = "DCBA" }
latitude = { address = 8, type = "f64", word_order = "DCBA" }
longitude = { address = 12, type = "f64", word_order = "CDAB" }
mmsi = { address = 16, type = "u16", not_available = 0xFFFF, valid = { table = "holding", address = 1 } }
length = { address = 17, type = "f32", valid = { table = "holding", address = 2 } }
name = { address = 19, registers = 4, word_order = "BADC" }
)";
    rd::Harbour h{{}};
    bs::ModbusImage image{map_from(maps, "floats"), h.sim};
    // Empty before the first step: the float with no sentinel a NaN, which reads as no value.
    const auto length_regs = image.tables().input.subspan(17, 2);
    EXPECT_TRUE(std::isnan(
        std::bit_cast<float>(static_cast<std::uint32_t>(length_regs[0] << 16U | length_regs[1]))));
    h.advance(20);
    image.update(h.sim, h.player);
    const bs::ModbusTables t = image.tables();
    EXPECT_EQ(t.holding[0], 1);  // heading and COG hold values
    EXPECT_EQ(t.holding[1], 0);  // 244123000 does not fit a u16
    EXPECT_EQ(t.input[16], 0xFFFF);
    EXPECT_EQ(t.holding[2], 1);
    const auto obs = decode(image);
    ASSERT_EQ(obs.size(), 1U);
    const auto& o = obs[0];
    const wake::codec::ais::AisPosition p = h.sim.ais_position(h.player, 0);
    ASSERT_TRUE(o.heading_true_deg && o.cog_true_deg && o.sog_kn && o.stw_kn);
    EXPECT_FLOAT_EQ(static_cast<float>(*o.heading_true_deg), static_cast<float>(p.heading_deg));
    EXPECT_FLOAT_EQ(static_cast<float>(*o.cog_true_deg), static_cast<float>(p.cog_deg));
    EXPECT_NEAR(*o.sog_kn, p.sog_kn, 1e-5);
    EXPECT_FLOAT_EQ(static_cast<float>(*o.stw_kn), static_cast<float>(p.sog_kn));
    ASSERT_TRUE(o.lat_deg && o.lon_deg);
    EXPECT_DOUBLE_EQ(*o.lat_deg, p.lat_deg);
    EXPECT_DOUBLE_EQ(*o.lon_deg, p.lon_deg);
    EXPECT_EQ(o.mmsi, 0U);  // no MMSI
    ASSERT_TRUE(o.to_bow_m);
    EXPECT_FLOAT_EQ(static_cast<float>(*o.to_bow_m * 2.0), 200.0F);
    EXPECT_EQ(o.name, "NORTHERN");  // 4 registers: 8 characters
    // BADC: the first character in the low byte.
    EXPECT_EQ(t.input[19], ('O' << 8) | 'N');
}

TEST(BridgeSimModbusImage, AbsentBitsAreTheSentinelOrANaN) {
    mb::Field f;
    f.type = mb::Type::u16;
    f.not_available = 0xFFFF;
    EXPECT_EQ(bs::absent_bits(f), 0xFFFFU);
    f.not_available.reset();
    EXPECT_EQ(bs::absent_bits(f), 0U);
    f.type = mb::Type::f32;
    EXPECT_TRUE(std::isnan(std::bit_cast<float>(static_cast<std::uint32_t>(bs::absent_bits(f)))));
    f.type = mb::Type::f64;
    EXPECT_TRUE(std::isnan(std::bit_cast<double>(bs::absent_bits(f))));
}
