// host:port text (common/host_port.hpp): IPv6 in brackets, everything else as it is.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "common/host_port.hpp"

namespace wake::common {
namespace {

struct Case {
    const char* legend;
    std::string_view host;
    std::uint16_t port;
    std::string_view expected;
};
constexpr Case cases[] = {
    {"IPv4", "127.0.0.1", 10110, "127.0.0.1:10110"},
    {"IPv4 any, port 0", "0.0.0.0", 0, "0.0.0.0:0"},
    {"IPv4 multicast, largest port", "239.192.0.1", 65535, "239.192.0.1:65535"},
    {"IPv6 loopback", "::1", 10110, "[::1]:10110"},
    {"IPv6 any", "::", 9000, "[::]:9000"},
    {"IPv6 with a scope", "fe80::1%eth0", 60001, "[fe80::1%eth0]:60001"},
    {"IPv4-mapped IPv6", "::ffff:192.0.2.1", 80, "[::ffff:192.0.2.1]:80"},
    {"a name", "localhost", 10110, "localhost:10110"},
    {"an empty host", "", 1, ":1"},
};

TEST(HostPort, BracketsIpv6Only) {
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(host_port(c.host, c.port), c.expected);
    }
}

}  // namespace
}  // namespace wake::common
