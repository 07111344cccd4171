// URIs split for every scheme the configuration names: authorities with and without ports,
// IPv6 in brackets, interface names, paths with queries; and the errors.
#include <gtest/gtest.h>

#include "uri/uri.hpp"

#include "setup_message.hpp"

namespace wake::uri {
namespace {

using wake::testing::setup_message;

TEST(Uri, SplitsAnAuthorityWithAPort) {
    const auto p = parse("udp://127.0.0.1:10110");
    ASSERT_TRUE(p) << setup_message(p);
    EXPECT_EQ(p->scheme, "udp");
    EXPECT_TRUE(p->has_authority);
    EXPECT_EQ(p->host, "127.0.0.1");
    EXPECT_FALSE(p->bracketed);
    ASSERT_TRUE(p->port);
    EXPECT_EQ(*p->port, 10110);
    EXPECT_EQ(p->path, "");
    EXPECT_EQ(setup_message(check_port(*p, 1)), "");
}

TEST(Uri, TakesIpv6InBracketsAndTheSchemeInLowerCase) {
    const auto p = parse("UDP://[ff02::1]:0");
    ASSERT_TRUE(p) << setup_message(p);
    EXPECT_EQ(p->scheme, "udp");
    EXPECT_EQ(p->host, "ff02::1");
    EXPECT_TRUE(p->bracketed);
    EXPECT_EQ(p->port, std::optional<std::uint16_t>{0});
    EXPECT_EQ(setup_message(check_port(*p, 0)), "");
    EXPECT_EQ(setup_message(check_port(*p, 1)), "port '0' out of 1..65535");
}

TEST(Uri, TakesAnInterfaceNameWithoutAPort) {
    const auto p = parse("can://vcan0");
    ASSERT_TRUE(p) << setup_message(p);
    EXPECT_EQ(p->host, "vcan0");
    EXPECT_FALSE(p->has_port);
    EXPECT_EQ(setup_message(check_port(*p, 1)), "missing :PORT after the host");
}

TEST(Uri, TakesAPathWithAQuery) {
    const auto p = parse("candump:../logs/bus one.log?speed=max&loop=2&speed=4");
    ASSERT_TRUE(p) << setup_message(p);
    EXPECT_EQ(p->scheme, "candump");
    EXPECT_FALSE(p->has_authority);
    EXPECT_EQ(p->path, "../logs/bus one.log");
    ASSERT_EQ(p->query.size(), 3U);
    EXPECT_EQ(p->param("loop"), std::optional<std::string_view>{"2"});
    EXPECT_EQ(p->param("speed"), std::optional<std::string_view>{"4"});  // the last given
    EXPECT_FALSE(p->param("rate"));
    const auto flag = parse("file:/var/log/nmea.txt?loop");
    ASSERT_TRUE(flag) << setup_message(flag);
    EXPECT_EQ(flag->path, "/var/log/nmea.txt");
    EXPECT_EQ(flag->param("loop"), std::optional<std::string_view>{""});
}

TEST(Uri, SaysWhatIsWrong) {
    struct Case {
        const char* text;
        const char* error;
    };
    const Case cases[] = {
        {"", "expected SCHEME:…, got ''"},
        {"10110", "expected SCHEME:…, got '10110'"},
        {"1udp://x:1", "scheme '1udp' is not a URI scheme"},
        {"udp://", "missing host"},
        {"udp://:5", "missing host"},
        {"udp://::1:5", "IPv6 host '::1' must be in brackets: udp://[::1]:PORT"},
        {"udp://[::1:5", "missing ']' after IPv6 host"},
        {"udp://[::1]x", "unexpected 'x' after the host"},
        {"udp://h:1/x", "unexpected path '/x' after the port"},
        {"can://vcan0/x", "unexpected path '/x' after the host"},
        {"file:", "missing path after 'file:'"},
        {"file:x?=1", "empty key in query '=1'"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const auto p = parse(c.text);
        ASSERT_FALSE(p);
        EXPECT_EQ(p.error().message, c.error);
        EXPECT_EQ(p.error().kind, common::SetupError::Kind::invalid);
    }
}

TEST(Uri, ChecksPortsAgainstTheirRange) {
    const auto port_error = [](const char* text, unsigned lowest) {
        const auto p = parse(text);
        EXPECT_TRUE(p) << setup_message(p);
        return p ? setup_message(check_port(*p, lowest)) : std::string{"unparsed"};
    };
    EXPECT_EQ(port_error("udp://h:65535", 1), "");
    EXPECT_EQ(port_error("udp://h:65536", 0), "port '65536' out of 0..65535");
    EXPECT_EQ(port_error("udp://h:99999999999999999999", 0),
              "port '99999999999999999999' out of 0..65535");
    EXPECT_EQ(port_error("udp://h:http", 1), "port 'http' is not a number 1..65535");
    EXPECT_EQ(port_error("udp://h:-1", 1), "port '-1' is not a number 1..65535");
    EXPECT_EQ(port_error("udp://h:", 1), "missing port");
}

TEST(Uri, FindsTheSchemeOfText) {
    EXPECT_EQ(scheme_of("candump:x.log"), "candump");
    EXPECT_EQ(scheme_of("modbus-tcp://127.0.0.1:502"), "modbus-tcp");
    EXPECT_EQ(scheme_of("127.0.0.1:502"), "");
    EXPECT_EQ(scheme_of("x.log"), "");
}

}  // namespace
}  // namespace wake::uri
