// Modbus fault injection: the parser of --modbus-faults, table-driven with its messages, and
// the per-request draws (each fault only where it can apply, in its documented order, a seed
// repeating the pattern).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "modbus_faults.hpp"

namespace bs = wake::bridge_sim;
using std::chrono::milliseconds;

TEST(BridgeSimModbusFaults, ParsesSpecs) {
    struct Case {
        const char* legend;
        const char* spec;
        bs::ModbusFaultRates expected;
    };
    const auto rates = [](double silent, double exception, int code, double slow, int slow_ms,
                          double drop, double crc) {
        bs::ModbusFaultRates r;
        r.silent = silent;
        r.exception = exception;
        r.exception_code = static_cast<std::uint8_t>(code);
        r.slow = slow;
        r.slow_delay = milliseconds{slow_ms};
        r.drop = drop;
        r.crc = crc;
        return r;
    };
    const Case cases[] = {
        {"all five", "silent=0.1,exception=0.2:6,slow=250:0.5,drop=0.3,crc=0.4",
         rates(0.1, 0.2, 6, 0.5, 250, 0.3, 0.4)},
        {"exception's code defaults to 4", "exception=1", rates(0, 1, 4, 0, 0, 0, 0)},
        {"slow alone is every reply", "slow=1500", rates(0, 0, 4, 1, 1500, 0, 0)},
        {"any order", "crc=1,silent=0", rates(0, 0, 4, 0, 0, 0, 1)},
        {"the highest code", "exception=0.5:11", rates(0, 0.5, 11, 0, 0, 0, 0)},
        {"empty", "", rates(0, 0, 4, 0, 0, 0, 0)},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto r = bs::parse_modbus_faults(c.spec);
        ASSERT_TRUE(r.has_value()) << r.error().message;
        EXPECT_DOUBLE_EQ(r->silent, c.expected.silent);
        EXPECT_DOUBLE_EQ(r->exception, c.expected.exception);
        EXPECT_EQ(r->exception_code, c.expected.exception_code);
        EXPECT_DOUBLE_EQ(r->slow, c.expected.slow);
        EXPECT_EQ(r->slow_delay, c.expected.slow_delay);
        EXPECT_DOUBLE_EQ(r->drop, c.expected.drop);
        EXPECT_DOUBLE_EQ(r->crc, c.expected.crc);
    }
}

TEST(BridgeSimModbusFaults, RejectsBadSpecsWithTheReason) {
    struct Case {
        const char* legend;
        const char* spec;
        const char* error;
    };
    const Case cases[] = {
        {"unknown fault", "lose=0.1", "unknown fault 'lose' (silent, exception, slow, drop, crc)"},
        {"no value", "crc", "expected NAME=VALUE, got 'crc'"},
        {"above one", "silent=1.5", "'silent' needs a probability in [0, 1], got '1.5'"},
        {"not a number", "drop=x", "'drop' needs a probability in [0, 1], got 'x'"},
        {"a code on a plain fault", "crc=0.1:3", "'crc' takes a probability alone, got '0.1:3'"},
        {"code 0", "exception=0.1:0",
         "'exception' needs an exception code 1..11 after ':', got '0'"},
        {"code 12", "exception=0.1:12",
         "'exception' needs an exception code 1..11 after ':', got '12'"},
        {"exception without a probability", "exception=:4",
         "'exception' needs a probability in [0, 1], got ''"},
        {"no delay", "slow=0", "'slow' needs a delay of 1..60000 ms, got '0'"},
        {"a delay past a minute", "slow=60001", "'slow' needs a delay of 1..60000 ms, got '60001'"},
        {"slow's probability above one", "slow=100:2",
         "'slow' needs a probability in [0, 1], got '2'"},
        {"trailing junk", "silent=0.1x", "'silent' needs a probability in [0, 1], got '0.1x'"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto r = bs::parse_modbus_faults(c.spec);
        ASSERT_FALSE(r.has_value());
        EXPECT_EQ(r.error().message, c.error);
    }
}

TEST(BridgeSimModbusFaults, EachFaultAppliesOnlyWhereItCan) {
    const auto decide = [](const char* spec, bool can_drop, bool can_corrupt) {
        const auto r = bs::parse_modbus_faults(spec);
        EXPECT_TRUE(r.has_value()) << r.error().message;
        bs::ModbusFaultInjector f{*r, 1};
        return f.decide(can_drop, can_corrupt);
    };
    struct Case {
        const char* legend;
        const char* spec;
        bool can_drop, can_corrupt;
        bs::ModbusOutcome outcome;
        int delay_ms;
    };
    using O = bs::ModbusOutcome;
    const Case cases[] = {
        {"no faults", "", true, true, O::reply, 0},
        {"silent", "silent=1", true, true, O::silent, 0},
        {"silent before everything", "silent=1,drop=1,exception=1,slow=50", true, true, O::silent,
         0},
        {"drop on TCP", "drop=1", true, false, O::drop, 0},
        {"no drop on RTU", "drop=1", false, true, O::reply, 0},
        {"exception", "exception=1:6", true, true, O::exception, 0},
        {"drop before exception", "drop=1,exception=1", true, false, O::drop, 0},
        {"bad CRC on an RTU read", "crc=1", false, true, O::bad_crc, 0},
        {"no bad CRC where the reply is libmodbus's", "crc=1", false, false, O::reply, 0},
        {"exception before bad CRC", "exception=1,crc=1", false, true, O::exception, 0},
        {"slow reply", "slow=250", true, true, O::reply, 250},
        {"slow exception", "exception=1,slow=80", true, true, O::exception, 80},
        {"slow bad CRC", "crc=1,slow=80", false, true, O::bad_crc, 80},
        {"slow at probability 0", "slow=80:0", true, true, O::reply, 0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const bs::ModbusFaultDecision d = decide(c.spec, c.can_drop, c.can_corrupt);
        EXPECT_EQ(d.outcome, c.outcome);
        EXPECT_EQ(d.delay, milliseconds{c.delay_ms});
    }
}

TEST(BridgeSimModbusFaults, RatesHoldAndASeedRepeatsThePattern) {
    const auto rates = bs::parse_modbus_faults("silent=0.2,exception=0.25,slow=10:0.5");
    ASSERT_TRUE(rates.has_value()) << rates.error().message;
    const auto run = [&](std::uint64_t seed) {
        bs::ModbusFaultInjector f{*rates, seed};
        std::vector<bs::ModbusFaultDecision> out;
        for (int i = 0; i < 20000; ++i) out.push_back(f.decide(true, false));
        return out;
    };
    const auto a = run(7);
    const auto b = run(7);
    const auto c = run(8);
    std::size_t silent = 0, exception = 0, slow = 0, answered = 0, differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].outcome, b[i].outcome);
        EXPECT_EQ(a[i].delay, b[i].delay);
        if (a[i].outcome != c[i].outcome) ++differ;
        if (a[i].outcome == bs::ModbusOutcome::silent) ++silent;
        if (a[i].outcome == bs::ModbusOutcome::silent) continue;
        ++answered;
        if (a[i].outcome == bs::ModbusOutcome::exception) ++exception;
        if (a[i].delay.count() > 0) ++slow;
    }
    // The draws are fixed by the seed, so these bounds (about 10 standard deviations) are the
    // rates' check, not a chance of failing.
    EXPECT_NEAR(static_cast<double>(silent) / 20000.0, 0.2, 0.03);
    EXPECT_NEAR(static_cast<double>(exception) / static_cast<double>(answered), 0.25, 0.03);
    EXPECT_NEAR(static_cast<double>(slow) / static_cast<double>(answered), 0.5, 0.03);
    EXPECT_GT(differ, 1000U);
}
