// dds:// URIs (src/dds/dds_uri.hpp): what each key sets, and the exact refusal of each bad one.
#include <gtest/gtest.h>

#include <string>

#include "dds/dds_uri.hpp"

namespace {

using wake::dds::parse_dds_uri;

TEST(DdsUri, KeysSetWhatTheySay) {
    auto u = parse_dds_uri("dds://7");
    ASSERT_TRUE(u);
    EXPECT_EQ(u->domain, 7U);
    EXPECT_TRUE(u->partition.empty());
    EXPECT_TRUE(u->loopback_only());
    EXPECT_TRUE(u->multicast.empty()) << "no multicast on loopback";
    EXPECT_DOUBLE_EQ(u->lease_s, 0.25);

    u = parse_dds_uri(
        "dds://"
        "232?partition=bridge1&interface=10.0.0.1&interface=10.0.1.1&peer=10.0.0.9&lease=1.5");
    ASSERT_TRUE(u);
    EXPECT_EQ(u->domain, 232U);
    EXPECT_EQ(u->partition, "bridge1");
    EXPECT_EQ(u->interfaces, (std::vector<std::string>{"10.0.0.1", "10.0.1.1"}));
    EXPECT_EQ(u->peers, (std::vector<std::string>{"10.0.0.9"}));
    EXPECT_EQ(u->multicast, "239.255.0.1") << "a named interface: births by multicast";
    EXPECT_DOUBLE_EQ(u->lease_s, 1.5);

    u = parse_dds_uri("dds://0?interface=10.0.0.1&multicast=off");
    ASSERT_TRUE(u);
    EXPECT_TRUE(u->multicast.empty());
    u = parse_dds_uri("dds://0?multicast=239.1.2.3");
    ASSERT_TRUE(u);
    EXPECT_EQ(u->multicast, "239.1.2.3");
    EXPECT_EQ(wake::dds::user_multicast_port(1), 7651U);
}

TEST(DdsUri, BadOnesAreRefusedWithTheReason) {
    struct Case {
        const char* legend;
        const char* uri;
        const char* message;
    };
    const std::string form = "dds://DOMAIN[?partition=NAME&interface=ADDR&peer=ADDR]: ";
    const Case cases[] = {
        {"another scheme", "tcp://127.0.0.1:1", "not a dds:// URI"},
        {"no domain", "dds://", "missing host"},
        {"a port", "dds://1:7400", "a domain has no port"},
        {"not a number", "dds://x", "domain 'x' is not a number 0..232"},
        {"past RTPS's ports", "dds://233", "domain '233' is not a number 0..232"},
        {"a partition pattern", "dds://1?partition=a*",
         "partition 'a*' must be a plain name of 1 to 255 characters"},
        {"an empty partition",
         "dds://1?partition=", "partition '' must be a plain name of 1 to 255 characters"},
        {"a host name", "dds://1?interface=eth0", "interface 'eth0' is not an IPv4 address"},
        {"a bad peer", "dds://1?peer=::1", "peer '::1' is not an IPv4 address"},
        {"a unicast group", "dds://1?multicast=10.0.0.1",
         "multicast '10.0.0.1' is neither off nor an IPv4 multicast group (224.0.0.0/4)"},
        {"a zero lease", "dds://1?lease=0", "lease '0' is not 0.01..3600 seconds"},
        {"an unknown key", "dds://1?qos=fast",
         "unknown key 'qos' (partition, interface, peer, multicast, lease)"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto u = parse_dds_uri(c.uri);
        ASSERT_FALSE(u);
        EXPECT_EQ(u.error().message, form + c.message);
    }
}

}  // namespace
