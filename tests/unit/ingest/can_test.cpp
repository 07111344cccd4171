// The SocketCAN parts that need no bus: can:// URIs, the kernel filters for the decoded PGNs,
// interface names. (The socket itself, the source and its reconnecting are tested on a bus:
// tests/vcan; the log pacing in log_pacer_test.cpp.)
#include <gtest/gtest.h>

#include <linux/can.h>

#include "codec/n2k.hpp"
#include "ingest/can_socket.hpp"
#include "ingest/can_source.hpp"
#include "ingest/source_kind.hpp"
#include "setup_message.hpp"

namespace {

using namespace wake::ingest;
using wake::testing::setup_message;
namespace n2k = wake::codec::n2k;

TEST(CanUri, NamesAnInterfaceAndNothingElse) {
    EXPECT_EQ(parse_can_uri("can://vcan0").value_or(""), "vcan0");
    EXPECT_EQ(parse_can_uri("can://can-usb.1").value_or(""), "can-usb.1");
    EXPECT_EQ(setup_message(parse_can_uri("can://vcan0:1")),
              "expected can://IFNAME (an interface, no port)");
    EXPECT_EQ(setup_message(parse_can_uri("can://vcan0?x=1")),
              "unexpected query after the interface");
    EXPECT_EQ(setup_message(parse_can_uri("can:vcan0")), "expected can://IFNAME");
    EXPECT_EQ(setup_message(parse_can_uri("can://averyveryverylongname")),
              "interface 'averyveryverylongname' is not a network interface name (1 to 15 "
              "characters, no '/' or ':')");
    // Through the table of kinds, as the configuration reaches it.
    const auto kind = find_source_kind("can://can0");
    ASSERT_TRUE(kind) << setup_message(kind);
    EXPECT_EQ((*kind)->scheme(), "can");
}

TEST(CanSocket, InterfaceNamesAreTheKernelsOwn) {
    EXPECT_TRUE(can::valid_interface_name("can0"));
    EXPECT_TRUE(can::valid_interface_name("123456789012345"));
    EXPECT_FALSE(can::valid_interface_name("1234567890123456"));  // IFNAMSIZ is 16 with the NUL
    EXPECT_FALSE(can::valid_interface_name(""));
    EXPECT_FALSE(can::valid_interface_name(".."));
    EXPECT_FALSE(can::valid_interface_name("a/b"));
    EXPECT_FALSE(can::valid_interface_name("a:b"));
    EXPECT_FALSE(can::valid_interface_name("a b"));
}

/// Whether the kernel's filter list passes a frame with this id (its flags included), as
/// can(7) says a raw socket applies it.
bool passes(const std::vector<can::Filter>& filters, std::uint32_t id) {
    for (const auto& f : filters) {
        if ((id & f.mask) == (f.id & f.mask)) return true;
    }
    return false;
}

TEST(CanSocket, KernelFiltersPassTheDecodedPgnsFromAnySenderAndNothingElse) {
    const auto filters = can::n2k_filters(n2k::decoded_pgns());
    ASSERT_EQ(filters.size(), n2k::decoded_pgns().size());
    for (const std::uint32_t pgn : n2k::decoded_pgns()) {
        for (const int source : {0, 35, 254}) {
            for (const int priority : {0, 2, 7}) {
                const std::uint32_t id =
                    n2k::make_can_id(n2k::CanId{static_cast<std::uint8_t>(priority), pgn,
                                                static_cast<std::uint8_t>(source), 255});
                EXPECT_TRUE(passes(filters, id | CAN_EFF_FLAG)) << pgn;
                EXPECT_FALSE(passes(filters, id | CAN_EFF_FLAG | CAN_RTR_FLAG)) << pgn;
                EXPECT_FALSE(passes(filters, id & CAN_SFF_MASK)) << "standard id " << pgn;
            }
        }
    }
    // Neighbours and the bus's other traffic (ISO address claim, product information).
    for (const std::uint32_t pgn : {127249U, 127252U, 129024U, 60928U, 126996U, 130306U}) {
        const std::uint32_t id = n2k::make_can_id(n2k::CanId{6, pgn, 1, 255});
        EXPECT_FALSE(passes(filters, id | CAN_EFF_FLAG)) << pgn;
    }
    // A PDU1 PGN passes to any destination.
    const std::uint32_t pdu1 = 59904;  // ISO Request
    const auto one = can::n2k_filters(std::vector<std::uint32_t>{pdu1});
    EXPECT_TRUE(passes(one, n2k::make_can_id(n2k::CanId{6, pdu1, 1, 40}) | CAN_EFF_FLAG));
    EXPECT_TRUE(passes(one, n2k::make_can_id(n2k::CanId{6, pdu1, 1, 255}) | CAN_EFF_FLAG));
}

}  // namespace
