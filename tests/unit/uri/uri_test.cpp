// URIs split for every scheme the configuration names: authorities with and without ports,
// IPv6 in brackets, interface names, paths with queries; and the errors.
#include <gtest/gtest.h>

#include "uri/uri.hpp"

namespace wake::uri {
namespace {

TEST(Uri, SplitsAnAuthorityWithAPort) {
    const Parsed p = parse("udp://127.0.0.1:10110");
    ASSERT_TRUE(p.uri) << p.error;
    EXPECT_EQ(p.uri->scheme, "udp");
    EXPECT_TRUE(p.uri->has_authority);
    EXPECT_EQ(p.uri->host, "127.0.0.1");
    EXPECT_FALSE(p.uri->bracketed);
    ASSERT_TRUE(p.uri->port);
    EXPECT_EQ(*p.uri->port, 10110);
    EXPECT_EQ(p.uri->path, "");
    EXPECT_EQ(check_port(*p.uri, 1), "");
}

TEST(Uri, TakesIpv6InBracketsAndTheSchemeInLowerCase) {
    const Parsed p = parse("UDP://[ff02::1]:0");
    ASSERT_TRUE(p.uri) << p.error;
    EXPECT_EQ(p.uri->scheme, "udp");
    EXPECT_EQ(p.uri->host, "ff02::1");
    EXPECT_TRUE(p.uri->bracketed);
    EXPECT_EQ(p.uri->port, std::optional<std::uint16_t>{0});
    EXPECT_EQ(check_port(*p.uri, 0), "");
    EXPECT_EQ(check_port(*p.uri, 1), "port '0' out of 1..65535");
}

TEST(Uri, TakesAnInterfaceNameWithoutAPort) {
    const Parsed p = parse("can://vcan0");
    ASSERT_TRUE(p.uri) << p.error;
    EXPECT_EQ(p.uri->host, "vcan0");
    EXPECT_FALSE(p.uri->has_port);
    EXPECT_EQ(check_port(*p.uri, 1), "missing :PORT after the host");
}

TEST(Uri, TakesAPathWithAQuery) {
    const Parsed p = parse("candump:../logs/bus one.log?speed=max&loop=2&speed=4");
    ASSERT_TRUE(p.uri) << p.error;
    EXPECT_EQ(p.uri->scheme, "candump");
    EXPECT_FALSE(p.uri->has_authority);
    EXPECT_EQ(p.uri->path, "../logs/bus one.log");
    ASSERT_EQ(p.uri->query.size(), 3U);
    EXPECT_EQ(p.uri->param("loop"), std::optional<std::string_view>{"2"});
    EXPECT_EQ(p.uri->param("speed"), std::optional<std::string_view>{"4"});  // the last given
    EXPECT_FALSE(p.uri->param("rate"));
    const Parsed flag = parse("file:/var/log/nmea.txt?loop");
    ASSERT_TRUE(flag.uri) << flag.error;
    EXPECT_EQ(flag.uri->path, "/var/log/nmea.txt");
    EXPECT_EQ(flag.uri->param("loop"), std::optional<std::string_view>{""});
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
        const Parsed p = parse(c.text);
        EXPECT_FALSE(p.uri);
        EXPECT_EQ(p.error, c.error);
    }
}

TEST(Uri, ChecksPortsAgainstTheirRange) {
    const auto port_error = [](const char* text, unsigned lowest) {
        const Parsed p = parse(text);
        EXPECT_TRUE(p.uri) << p.error;
        return p.uri ? check_port(*p.uri, lowest) : std::string{"unparsed"};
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
