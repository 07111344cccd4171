// modbus-tcp:// and modbus-rtu: URIs, the backoff between reconnects, and how the kinds find
// their register maps.
#include <gtest/gtest.h>

#include <toml++/toml.h>

#include "ingest/modbus_source.hpp"
#include "ingest/source_kind.hpp"
#include "setup_message.hpp"

namespace wake::ingest {
namespace {

using wake::testing::setup_message;

ModbusUri parsed(const std::string& text) {
    const auto u = parse_modbus_uri(text);
    EXPECT_TRUE(u) << text << ": " << setup_message(u);
    return u.value_or(ModbusUri{});
}

std::string problem(const std::string& text) {
    const auto u = parse_modbus_uri(text);
    EXPECT_FALSE(u) << text;
    return setup_message(u);
}

TEST(ModbusUri, TcpWithDefaultsAndEveryKey) {
    const ModbusUri a = parsed("modbus-tcp://gateway.local");
    EXPECT_FALSE(a.endpoint.rtu);
    EXPECT_EQ(a.endpoint.host, "gateway.local");
    EXPECT_EQ(a.endpoint.port, "502");
    EXPECT_EQ(a.endpoint.unit, 1);
    EXPECT_EQ(a.map, "default");
    EXPECT_DOUBLE_EQ(a.interval_s, 0.1);
    const ModbusUri b = parsed("modbus-tcp://[::1]:5020?unit=0&map=bridge&interval_ms=250");
    EXPECT_EQ(b.endpoint.host, "::1");
    EXPECT_EQ(b.endpoint.port, "5020");
    EXPECT_EQ(b.endpoint.unit, 0);
    EXPECT_EQ(b.map, "bridge");
    EXPECT_DOUBLE_EQ(b.interval_s, 0.25);
    EXPECT_EQ(b.endpoint.describe(), "modbus-tcp://[::1]:5020");
}

TEST(ModbusUri, RtuWithDefaultsAndEveryKey) {
    const ModbusUri a = parsed("modbus-rtu:/dev/ttyUSB0");
    EXPECT_TRUE(a.endpoint.rtu);
    EXPECT_EQ(a.endpoint.device, "/dev/ttyUSB0");
    EXPECT_EQ(a.endpoint.baud, 19200);
    EXPECT_EQ(a.endpoint.parity, 'E');
    EXPECT_EQ(a.endpoint.data_bits, 8);
    EXPECT_EQ(a.endpoint.stop_bits, 1);
    const ModbusUri b =
        parsed("modbus-rtu:/dev/pts/7?baud=115200&parity=N&data=8&stop=2&unit=17&interval_ms=50");
    EXPECT_EQ(b.endpoint.baud, 115200);
    EXPECT_EQ(b.endpoint.parity, 'N');
    EXPECT_EQ(b.endpoint.stop_bits, 2);
    EXPECT_EQ(b.endpoint.unit, 17);
    EXPECT_EQ(b.endpoint.describe(), "modbus-rtu:/dev/pts/7");
}

TEST(ModbusUri, ProblemsAreNamed) {
    EXPECT_EQ(problem("modbus-tcp://host:0"), "port '0' out of 1..65535");
    EXPECT_EQ(problem("modbus-tcp://host?unit=256"), "query unit='256': expected a unit id 0..255");
    EXPECT_EQ(problem("modbus-rtu:/dev/ttyS0?unit=0"), "query unit='0': expected a unit id 1..247");
    EXPECT_EQ(problem("modbus-rtu:/dev/ttyS0?parity=X"), "query parity='X': expected N, E or O");
    EXPECT_EQ(problem("modbus-tcp://host?interval_ms=5"),
              "query interval_ms='5': expected milliseconds 10..60000");
    EXPECT_EQ(problem("modbus-tcp://host?baud=9600"),
              "unknown query key 'baud' (unit, map, interval_ms)");
    EXPECT_EQ(problem("modbus-rtu://host"),
              "expected modbus-rtu:DEVICE?… (a serial device such as /dev/ttyUSB0)");
    EXPECT_EQ(problem("modbus-tcp:host"), "expected modbus-tcp://HOST[:PORT]?…");
}

TEST(ModbusUri, BothKindsArePluggedIn) {
    EXPECT_EQ(find_source_kind("modbus-tcp://127.0.0.1:502").value_or(nullptr),
              &modbus_tcp_source_kind());
    EXPECT_EQ(find_source_kind("modbus-rtu:/dev/ttyUSB0").value_or(nullptr),
              &modbus_rtu_source_kind());
    EXPECT_EQ(setup_message(find_source_kind("modbus-rtu:/dev/ttyUSB0?stop=3")),
              "query stop='3': expected stop bits 1 or 2");
}

TEST(ModbusUri, TheMapIsLookedUpInTheConfiguration) {
    const SourceKind& kind = modbus_tcp_source_kind();
    // Without a configuration: the built-in maps only.
    EXPECT_NE(kind.read_options({"modbus-tcp://h"}).value_or(nullptr), nullptr);
    EXPECT_EQ(setup_message(kind.read_options({"modbus-tcp://h?map=bridge"})),
              "no register map \"bridge\" (maps: default; write it as [modbus.map.bridge])");
    ConfigDocument config;
    config.file = "waked.toml";
    config.document = std::make_shared<const toml::table>(
        toml::parse("[modbus.map.bridge]\n[[modbus.map.bridge.vessel]]\nsog = { address = 3 }\n"));
    EXPECT_NE(kind.read_options({"modbus-tcp://h?map=bridge", nullptr, &config}).value_or(nullptr),
              nullptr);
}

TEST(ModbusBackoff, DoublesToItsBoundWithJitterBelowEachStep) {
    Backoff b{0.2, 5.0, 7};
    double step = 0.2;
    for (int i = 0; i < 40; ++i) {
        const double w = b.next();
        EXPECT_GE(w, step / 2.0) << i;
        EXPECT_LE(w, step) << i;
        EXPECT_LE(w, 5.0);
        step = std::min(step * 2.0, 5.0);
    }
    b.reset();
    EXPECT_LE(b.next(), 0.2);
    // Jitter: two pollers with other seeds do not wait alike.
    Backoff x{1.0, 1.0, 1};
    Backoff y{1.0, 1.0, 2};
    int same = 0;
    for (int i = 0; i < 20; ++i) same += x.next() == y.next() ? 1 : 0;
    EXPECT_LT(same, 20);
}

}  // namespace
}  // namespace wake::ingest
