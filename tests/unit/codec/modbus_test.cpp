// Modbus register values: every type in every word order against fixtures laid out by Python's
// struct module (data/modbus_registers.txt, made by data/make_modbus_fixtures.py), and the
// field's scale, offset, unit and not-available sentinel.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "codec/modbus.hpp"

namespace {

using namespace wake::codec::modbus;

struct Fixture {
    Type type;
    WordOrder order;
    std::string value_text;
    double value;
    std::vector<std::uint16_t> registers;
};

std::vector<Fixture> fixtures() {
    std::ifstream in{std::string{WAKE_SOURCE_DIR} + "/tests/unit/codec/data/modbus_registers.txt"};
    std::vector<Fixture> out;
    for (std::string line; std::getline(in, line);) {
        std::istringstream words{line};
        std::string type, order, value;
        words >> type >> order >> value;
        Fixture f{*parse_type(type),
                  *parse_word_order(order),
                  value,
                  std::strtod(value.c_str(), nullptr),
                  {}};
        for (std::string reg; words >> reg;) {
            f.registers.push_back(static_cast<std::uint16_t>(std::stoul(reg, nullptr, 16)));
        }
        out.push_back(std::move(f));
    }
    return out;
}

TEST(ModbusRegisters, EveryTypeInEveryWordOrderReadsAsStructLaidItOut) {
    const auto all = fixtures();
    ASSERT_EQ(all.size(), 160U);
    for (const Fixture& f : all) {
        SCOPED_TRACE(std::string{type_name(f.type)} + " " + std::string{word_order_name(f.order)} +
                     " " + f.value_text);
        ASSERT_EQ(f.registers.size(), register_count(f.type));
        const std::uint64_t bits = assemble(f.registers, f.type, f.order);
        const double got = raw_value(bits, f.type);
        EXPECT_EQ(got, f.value);
        EXPECT_EQ(std::signbit(got), std::signbit(f.value));  // -0.0 stays -0.0
        // And back: the simulator's registers are the device's.
        std::vector<std::uint16_t> again(f.registers.size());
        disassemble(bits, f.type, f.order, again);
        EXPECT_EQ(again, f.registers);
    }
}

TEST(ModbusRegisters, NamesAreReadInEitherCase) {
    EXPECT_EQ(parse_type("F32"), Type::f32);
    EXPECT_EQ(parse_word_order("cdab"), WordOrder::cdab);
    EXPECT_FALSE(parse_type("f16"));
    EXPECT_FALSE(parse_word_order("ABDC"));
    EXPECT_EQ(parse_unit("1e-7 deg"), Unit::deg_1e7);
    EXPECT_EQ(parse_unit("m/s"), Unit::mps);
    EXPECT_FALSE(parse_unit("furlong/fortnight"));
}

TEST(ModbusFields, ScaleOffsetAndUnitGiveTheObservationsUnits) {
    // A heading in hundredths of a degree, u16.
    Field heading{Type::u16, WordOrder::abcd, 0.01, 0.0, Unit::deg, 0xFFFF};
    const std::uint16_t h[] = {35999};
    EXPECT_DOUBLE_EQ(*decode(h, heading), 359.99);
    const std::uint16_t na[] = {0xFFFF};
    EXPECT_FALSE(decode(na, heading));
    // A latitude in 1e-7 degrees, i32 with its words swapped (CDAB): 51.95 N.
    Field lat{Type::i32, WordOrder::cdab, 1.0, 0.0, Unit::deg_1e7, 0x7FFFFFFF};
    std::uint16_t regs[2];
    disassemble(static_cast<std::uint32_t>(519500000), Type::i32, WordOrder::cdab, regs);
    EXPECT_EQ(regs[0], 0xF0E0);  // 519,500,000 = 0x1EF6_F0E0: the low word first
    EXPECT_EQ(regs[1], 0x1EF6);
    EXPECT_DOUBLE_EQ(*decode(regs, lat), 51.95);
    // Speed in m/s as f32 → knots; rate of turn in rad/s → degrees a minute.
    Field speed{Type::f32, WordOrder::abcd, 1.0, 0.0, Unit::mps, std::nullopt};
    disassemble(std::bit_cast<std::uint32_t>(5.0F), Type::f32, WordOrder::abcd, regs);
    EXPECT_NEAR(*decode(regs, speed), 5.0 * 3600.0 / 1852.0, 1e-12);
    Field rot{Type::i16, WordOrder::abcd, 1e-4, 0.0, Unit::rad_per_s, std::nullopt};
    const std::uint16_t r[] = {static_cast<std::uint16_t>(-100)};  // −0.01 rad/s: to port
    EXPECT_NEAR(*decode(r, rot), -0.01 * 180.0 / 3.141592653589793 * 60.0, 1e-9);
    // An offset, and radians.
    Field variation{Type::i16, WordOrder::badc, 0.001, 0.5, Unit::rad, std::nullopt};
    const std::uint16_t v[] = {0x0100};  // BADC: the bytes swapped, raw 1
    EXPECT_NEAR(*decode(v, variation), 0.501 * 180.0 / 3.141592653589793, 1e-12);
    // A NaN float is no value, nor are registers fewer than the type needs.
    Field f{Type::f32, WordOrder::abcd, 1.0, 0.0, Unit::deg, std::nullopt};
    disassemble(0x7FC00000U, Type::f32, WordOrder::abcd, regs);
    EXPECT_FALSE(decode(regs, f));
    EXPECT_FALSE(decode(std::span<const std::uint16_t>{regs, 1}, f));
}

TEST(ModbusReads, FewestRequestsWithoutGapsOrOversizedReads) {
    // Two vessel blocks of holding registers that touch, one overlapping field, an input
    // register apart, a coil: three requests.
    const Range needed[] = {{Table::holding, 10, 4}, {Table::holding, 0, 10},
                            {Table::holding, 12, 2}, {Table::input, 5, 2},
                            {Table::coils, 3, 1},    {Table::holding, 100, 0}};
    EXPECT_EQ(
        plan_reads(needed),
        (std::vector<Range>{{Table::holding, 0, 14}, {Table::input, 5, 2}, {Table::coils, 3, 1}}));
    // A gap is never read across.
    const Range gap[] = {{Table::holding, 0, 2}, {Table::holding, 3, 2}};
    EXPECT_EQ(plan_reads(gap),
              (std::vector<Range>{{Table::holding, 0, 2}, {Table::holding, 3, 2}}));
    // 300 contiguous registers: 125 + 125 + 50; 2,500 coils: 2,000 + 500.
    const Range big[] = {{Table::input, 1000, 300}, {Table::coils, 0, 2500}};
    EXPECT_EQ(plan_reads(big), (std::vector<Range>{{Table::input, 1000, 125},
                                                   {Table::input, 1125, 125},
                                                   {Table::input, 1250, 50},
                                                   {Table::coils, 0, 2000},
                                                   {Table::coils, 2000, 500}}));
    // Past the last address: clipped.
    const Range end[] = {{Table::holding, 65530, 10}};
    EXPECT_EQ(plan_reads(end), (std::vector<Range>{{Table::holding, 65530, 6}}));
    EXPECT_TRUE(plan_reads({}).empty());
}

}  // namespace
