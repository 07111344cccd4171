// Modbus register maps: the built-in default (config/modbus/default.toml), a gateway's own map
// read from TOML and decoded from registers laid out by hand, and every problem a map can have
// reported as file:line: key: problem.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "codec/modbus_map.hpp"
#include "config/config_error.hpp"
#include "config/modbus_map.hpp"

namespace wake::config {
namespace {

namespace mb = codec::modbus;

SetupResult<std::vector<mb::Map>> load_of(const std::string& text) {
    return load_modbus_maps(toml::parse(std::string_view{text}, std::string_view{"test.toml"}),
                            "test.toml");
}

std::vector<mb::Map> maps_of(const std::string& text) {
    auto maps = load_of(text);
    EXPECT_TRUE(maps) << maps.error().message;
    return std::move(maps).value_or(std::vector<mb::Map>{});
}

/// The message a map's load returns, or "" if it loads.
std::string problem_of(const std::string& text) {
    const auto maps = load_of(text);
    return maps ? std::string{} : maps.error().message;
}

const mb::MapField* field(const mb::VesselBlock& b, mb::Quantity q) {
    for (const auto& f : b.fields) {
        if (f.quantity == q) return &f;
    }
    return nullptr;
}

TEST(ModbusMaps, TheBuiltInDefaultIsTheFileInConfig) {
    std::ifstream in{std::string{WAKE_SOURCE_DIR} + "/config/modbus/default.toml"};
    std::ostringstream file;
    file << in.rdbuf();
    EXPECT_EQ(builtin_modbus_maps_text(), file.str());
    const auto& maps = builtin_modbus_maps();
    ASSERT_EQ(maps.size(), 1U);
    const mb::Map& m = maps[0];
    EXPECT_EQ(m.name, "default");
    ASSERT_EQ(m.vessels.size(), 4U);
    EXPECT_EQ(m.vessels[0].key, "");
    EXPECT_EQ(m.vessels[1].key, "modbus-1");
    EXPECT_EQ(m.vessels[3].key, "modbus-3");
    for (const auto& b : m.vessels) EXPECT_EQ(b.fields.size(), mb::quantity_count);
    const mb::MapField* lat = field(m.vessels[2], mb::Quantity::latitude);
    ASSERT_NE(lat, nullptr);
    EXPECT_EQ(lat->address, 50);
    EXPECT_EQ(lat->field.type, mb::Type::i32);
    EXPECT_EQ(lat->field.unit, mb::Unit::deg_1e7);
    EXPECT_EQ(lat->field.not_available, 0x7FFFFFFFU);
    // Two requests: holding 0..99 and coils 0..3, as the file says.
    const auto reads = mb::plan_reads(m.needed());
    ASSERT_EQ(reads.size(), 2U);
    EXPECT_EQ(reads[0], (mb::Range{mb::Table::holding, 0, 100}));
    EXPECT_EQ(reads[1], (mb::Range{mb::Table::coils, 0, 4}));
}

TEST(ModbusMaps, AMapOfTheFileReplacesTheBuiltInOfItsNameAndAddsOthers) {
    const auto maps = maps_of(R"(
[modbus.map.default]
[[modbus.map.default.vessel]]
sog = { address = 7 }
[modbus.map.other]
[[modbus.map.other.vessel]]
cog = { address = 1 }
)");
    ASSERT_EQ(maps.size(), 2U);
    const mb::Map* d = find_modbus_map(maps, "default");
    ASSERT_NE(d, nullptr);
    ASSERT_EQ(d->vessels.size(), 1U);
    EXPECT_EQ(d->vessels[0].fields[0].address, 7);
    EXPECT_NE(find_modbus_map(maps, "other"), nullptr);
    EXPECT_EQ(find_modbus_map(maps, "none"), nullptr);
}

// A gateway's map in every way a map can differ from the default, and registers laid out by
// hand for it (values worked out in the comments).
TEST(ModbusMaps, AGatewaysOwnMapDecodesItsRegisters) {
    const auto maps = maps_of(R"(
[modbus.map.gw]
table = "input"
word_order = "CDAB"
address_base = 40001
[[modbus.map.gw.vessel]]
key = "tug-1"
valid = { table = "holding", address = 40001 }
heading_true = { address = 40011, type = "f32", unit = "rad" }
sog = { address = 40013, scale = 0.1, unit = "m/s", valid = { table = "coils", address = 40002 } }
rate_of_turn = { address = 40014, type = "i16", scale = 0.5 }
latitude = { address = 40015, type = "i32", word_order = "ABCD", unit = "1e-7 deg" }
longitude = { address = 40017, type = "i32", unit = "1e-7 deg", not_available = -1 }
name = { address = 40019, registers = 2, word_order = "BADC" }
)");
    const mb::Map* m = find_modbus_map(maps, "gw");
    ASSERT_NE(m, nullptr);
    ASSERT_EQ(m->vessels.size(), 1U);
    const mb::VesselBlock& b = m->vessels[0];
    const mb::MapField* heading = field(b, mb::Quantity::heading_true);
    ASSERT_NE(heading, nullptr);
    EXPECT_EQ(heading->table, mb::Table::input);
    EXPECT_EQ(heading->address, 10);
    EXPECT_EQ(heading->field.order, mb::WordOrder::cdab);
    EXPECT_EQ(field(b, mb::Quantity::longitude)->field.not_available, 0xFFFFFFFFU);

    mb::RegisterImage image;
    const std::uint16_t valid[] = {1};
    image.put({mb::Table::holding, 0, 1}, valid);
    const std::uint16_t coils[] = {0, 0};  // sog's flag (coil 1) clear
    image.put({mb::Table::coils, 0, 2}, coils);
    // f32 π/2 = 0x3FC90FDB, CDAB: 0x0FDB 0x3FC9. sog 0x0064 = 100 → 10 m/s (flag clear).
    // rot -12 → -6 deg/min. lat 51.5 deg = 515000000 = 0x1EB20E40 (ABCD). lon 0xFFFFFFFF: n/a.
    // name "AB" "CD" byte-swapped: 0x4241 0x4443.
    const std::uint16_t regs[] = {0x0FDB, 0x3FC9, 0x0064, static_cast<std::uint16_t>(-12),
                                  0x1EB2, 0x0E40, 0xFFFF, 0xFFFF,
                                  0x4241, 0x4443};
    image.put({mb::Table::input, 10, 10}, regs);
    std::vector<codec::Observation> out;
    mb::decode_map(*m, image, out);
    ASSERT_EQ(out.size(), 1U);
    const codec::Observation& o = out[0];
    EXPECT_EQ(o.vessel_key, "tug-1");
    ASSERT_TRUE(o.heading_true_deg);
    EXPECT_NEAR(*o.heading_true_deg, 90.0, 1e-5);
    EXPECT_FALSE(o.sog_kn);  // its flag is clear
    ASSERT_TRUE(o.rot_deg_per_min);
    EXPECT_DOUBLE_EQ(*o.rot_deg_per_min, -6.0);
    // Latitude alone (the longitude is not available) is no position.
    EXPECT_FALSE(o.lat_deg);
    EXPECT_FALSE(o.lon_deg);
    EXPECT_EQ(o.name, "ABCD");

    // The block's flag clear: nothing of it.
    const std::uint16_t invalid[] = {0};
    mb::RegisterImage cleared;
    cleared.put({mb::Table::holding, 0, 1}, invalid);
    cleared.put({mb::Table::input, 10, 10}, regs);
    out.clear();
    mb::decode_map(*m, cleared, out);
    EXPECT_TRUE(out.empty());
}

TEST(ModbusMaps, EveryProblemIsReportedAtItsLineAndKey) {
    const auto expect = [](const std::string& text, const std::string& message) {
        EXPECT_EQ(problem_of(text), message) << text;
    };
    const std::string head = "[modbus.map.m]\n[[modbus.map.m.vessel]]\n";
    expect(head + "sog = { address = 1 }\ncog = { address = 1 }\n",
           "test.toml:4: modbus.map.m.vessel[0].cog: holding registers 1..1 overlap sog");
    expect(head + "latitude = { address = 0, type = \"i32\" }\nsog = { address = 1 }\n",
           "test.toml:4: modbus.map.m.vessel[0].sog: holding registers 1..1 overlap latitude");
    expect(head + "sog = { address = 65535, type = \"u32\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.address: address 65535 (register 65535 as "
           "sent) with 2 register(s) runs past the last, 65535");
    expect(head + "sog = { address = 1, type = \"u64\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.type: \"u64\" is not one of u16, i16, u32, "
           "i32, f32, f64");
    expect(head + "sog = { address = 1, unit = \"deg\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.unit: \"deg\" is not a unit of sog (kn, m/s)");
    expect(head + "sog = { address = 1, table = \"coils\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.table: coils hold validity flags only; a "
           "value is in \"holding\" or \"input\" registers");
    expect(head + "sog = { address = 1, word_order = \"ACBD\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.word_order: \"ACBD\" is not one of ABCD, "
           "CDAB, BADC, DCBA");
    expect(head + "sog = { address = 1, not_available = 70000 }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.not_available: 70000 does not fit a u16");
    expect(head + "sog = { address = 1, colour = 3 }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.colour: unknown key");
    expect(head + "speed = { address = 1 }\n",
           "test.toml:3: modbus.map.m.vessel[0].speed: unknown key");
    expect(head + "sog = { type = \"u16\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].sog.address: an address is needed");
    expect("[modbus.map.m]\naddress_base = 1\n[[modbus.map.m.vessel]]\nsog = { address = 0 }\n",
           "test.toml:4: modbus.map.m.vessel[0].sog.address: address 0 is below address_base 1");
    expect(head + "mmsi = { address = 1, type = \"f32\" }\n",
           "test.toml:3: modbus.map.m.vessel[0].mmsi: an MMSI is an integer (u32, i32, u16)");
    expect(head + "name = { address = 1 }\n",
           "test.toml:3: modbus.map.m.vessel[0].name.registers: a name needs registers = N "
           "(1..32)");
    expect(head + "sog = { address = 1 }\n[[modbus.map.m.vessel]]\ncog = { address = 2 }\n",
           "test.toml:4: modbus.map.m.vessel[1]: a second vessel without a key (only one may be "
           "the own ship): give it a key");
    expect(head +
               "key = \"a\"\nsog = { address = 1 }\n[[modbus.map.m.vessel]]\nkey = \"a\"\n"
               "cog = { address = 2 }\n",
           "test.toml:5: modbus.map.m.vessel[1]: key \"a\" is another vessel's too");
    expect(head + "valid = { address = 1, table = \"holding\" }\nsog = { address = 1 }\n",
           "test.toml:3: modbus.map.m.vessel[0].valid: validity register 1 is a register of sog");
    expect("[modbus.map.m]\n",
           "test.toml:1: modbus.map.m.vessel: a map needs at least one "
           "[[modbus.map.m.vessel]]");
    expect("[modbus.maps.m]\n", "test.toml:1: modbus.maps: unknown key");
    // Fields of two vessels may not share a register either; flags may be shared.
    expect(head +
               "key = \"a\"\nsog = { address = 1 }\n[[modbus.map.m.vessel]]\nkey = \"b\"\n"
               "cog = { address = 1 }\n",
           "test.toml:7: modbus.map.m.vessel[1].cog: holding registers 1..1 overlap sog of "
           "vessel 1");
    expect(head + "valid = { address = 9 }\nsog = { address = 1, valid = { address = 9 } }\n", "");
}

TEST(ModbusMaps, EncodeIsDecodesInverseForEveryType) {
    for (const mb::Type t : {mb::Type::u16, mb::Type::i16, mb::Type::u32, mb::Type::i32,
                             mb::Type::f32, mb::Type::f64}) {
        mb::Field f;
        f.type = t;
        f.order = mb::WordOrder::dcba;
        f.scale = 0.01;
        f.offset = -2.0;
        f.unit = mb::Unit::rad;
        const double deg = 57.0;
        const auto bits = mb::encode(deg, f);
        ASSERT_TRUE(bits) << mb::type_name(t);
        std::uint16_t regs[4] = {};
        mb::disassemble(*bits, t, f.order, regs);
        const auto back = mb::decode(std::span{regs, mb::register_count(t)}, f);
        ASSERT_TRUE(back);
        // Integers hold 0.01 rad steps (0.57°); floats the value.
        EXPECT_NEAR(*back, deg, t == mb::Type::f32 || t == mb::Type::f64 ? 1e-4 : 0.3)
            << mb::type_name(t);
    }
    mb::Field u16;
    EXPECT_FALSE(mb::encode(-1.0, u16));     // does not fit
    EXPECT_FALSE(mb::encode(65536.0, u16));  // does not fit
    u16.not_available = 0xFFFF;
    EXPECT_FALSE(mb::encode(65535.0, u16));  // would read as "not available"
    EXPECT_FALSE(mb::encode(std::nan(""), u16));
    std::uint16_t name[3];
    mb::encode_text("WAKE", mb::WordOrder::badc, name);
    EXPECT_EQ(name[0], 0x4157);  // "AW"
    EXPECT_EQ(name[2], 0x2020);
    EXPECT_EQ(mb::decode_text(name, mb::WordOrder::badc), "WAKE");
}

}  // namespace
}  // namespace wake::config
