// udp:// URIs as sources are written: unicast, multicast, IPv6, localhost; and the errors.
#include <gtest/gtest.h>

#include "ingest/source_kind.hpp"
#include "ingest/udp_source.hpp"
#include "setup_message.hpp"

namespace wake::ingest {
namespace {

using wake::testing::setup_message;

TEST(UdpUri, ParsesTheAcceptedForms) {
    struct Case {
        const char* uri;
        const char* host;
        std::uint16_t port;
    };
    const Case cases[] = {
        {"udp://127.0.0.1:10110", "127.0.0.1", 10110},
        {"udp://localhost:10110", "127.0.0.1", 10110},
        {"udp://239.192.0.1:60001", "239.192.0.1", 60001},
        {"udp://[::1]:0", "::1", 0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.uri);
        const auto ep = parse_udp_uri(c.uri);
        ASSERT_TRUE(ep.has_value()) << setup_message(ep);
        EXPECT_EQ(ep->host, c.host);
        EXPECT_EQ(ep->port, c.port);
    }
}

TEST(UdpUri, RejectsWithAReason) {
    struct Case {
        const char* uri;
        const char* why;
    };
    const Case cases[] = {
        {"tcp://127.0.0.1:1", "expected udp://HOST:PORT"},
        {"udp:127.0.0.1:1", "expected udp://HOST:PORT"},
        {"udp://127.0.0.1", "missing :PORT after the host"},
        {"udp://:10110", "missing host"},
        {"udp://127.0.0.1:70000", "port '70000' out of 0..65535"},
        {"udp://127.0.0.1:x", "port 'x' is not a number 0..65535"},
        {"udp://[::1:5", "missing ']' after IPv6 host"},
        {"udp://::1:5", "IPv6 host '::1' must be in brackets: udp://[::1]:PORT"},
        {"udp://[10.0.0.1]:5", "host '10.0.0.1' in brackets is not an IPv6 address"},
        {"udp://bridge.local:5",
         "host 'bridge.local' is not an IPv4 address, a bracketed IPv6 address or localhost"},
        {"udp://127.0.0.1:5?rate=2", "unexpected query after the port"},
        {"udp://127.0.0.1:5/x", "unexpected path '/x' after the port"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.uri);
        const auto ep = parse_udp_uri(c.uri);
        ASSERT_FALSE(ep.has_value());
        EXPECT_EQ(ep.error().message, c.why);
        EXPECT_EQ(ep.error().kind, common::SetupError::Kind::invalid);
    }
}

TEST(SourceKinds, FindTheKindByItsSchemeAndCheckTheUri) {
    const auto found = find_source_kind("udp://127.0.0.1:10110");
    ASSERT_TRUE(found) << setup_message(found);
    const SourceKind* udp = *found;
    EXPECT_EQ(udp->scheme(), "udp");
    EXPECT_EQ(setup_message(find_source_kind("udp://127.0.0.1")), "missing :PORT after the host");
    EXPECT_EQ(setup_message(find_source_kind("tcp://127.0.0.1:1")),
              "unsupported scheme 'tcp' (sources are udp://HOST:PORT, can://IFNAME, "
              "candump:PATH[?speed=X|max][&loop=N|i], file:PATH[?speed=X|max][&rate=N][&loop=N|i], "
              "modbus-tcp://HOST[:PORT][?unit=ID&map=NAME&interval_ms=MS], "
              "modbus-rtu:DEVICE[?baud=B&parity=N|E|O&unit=ID&map=NAME&interval_ms=MS], "
              "dis://HOST[:PORT][?exercise=N], signalk://HOST[:PORT], signalks://HOST[:PORT])");
    EXPECT_EQ(
        setup_message(find_source_kind("127.0.0.1:10110")),
        "expected a URI (udp://HOST:PORT, can://IFNAME, candump:PATH[?speed=X|max][&loop=N|i], "
        "file:PATH[?speed=X|max][&rate=N][&loop=N|i], "
        "modbus-tcp://HOST[:PORT][?unit=ID&map=NAME&interval_ms=MS], "
        "modbus-rtu:DEVICE[?baud=B&parity=N|E|O&unit=ID&map=NAME&interval_ms=MS], "
        "dis://HOST[:PORT][?exercise=N], signalk://HOST[:PORT], signalks://HOST[:PORT])");
    // Its defaults, without a table.
    const auto options = udp->read_options(SourceSetting{"udp://127.0.0.1:10110"});
    ASSERT_TRUE(options) << setup_message(options);
    ASSERT_NE(*options, nullptr);
}

}  // namespace
}  // namespace wake::ingest
