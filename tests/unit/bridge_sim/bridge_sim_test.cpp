// BridgeSim on the harbour scenario: own-ship sentences match the player's truth, AIS carries
// every other vessel, static reports come on schedule, the IEC 61162-450 and ShipState
// framings are right, and a real run over loopback UDP delivers what a step produces.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <map>
#include <string>

#include "bridge_sim.hpp"
#include "bridge_sim_support.hpp"
#include "codec/framing.hpp"
#include "codec/ship_state_datagram.hpp"
#include "proto_writer.hpp"
#include "sentence_reader.hpp"
#include "udp_sender.hpp"

#include "wake/v1/ship_state.pb.h"

namespace bs = wake::bridge_sim;
namespace rd = wake::bridge_sim::test;

namespace {

std::map<std::string, int> count_by_kind(const std::vector<std::string>& lines) {
    std::map<std::string, int> n;
    for (const std::string& line : lines) {
        std::string kind = rd::address_of(line);
        if (kind == "AIVDM") {
            const std::vector<std::string> f = rd::fields_of(rd::strip_tag_block(line));
            if (f.at(2) != "1") continue;  // count a multi-fragment message once
            kind += std::to_string(rd::ais_type_of(line));
        }
        ++n[kind];
    }
    return n;
}

}  // namespace

TEST(BridgeSimStep, OwnShipSentencesFollowTheTruth) {
    bs::BridgeSimOptions o;
    o.own_id = "ferry";  // the one that turns
    rd::Harbour h{o};
    ASSERT_EQ(h.sim.own_index(), 1U);
    h.advance(100);  // t = 10 s: mid-turn (3 °/s from 8 s)

    const wake::model::Geodetic g = h.position(1);
    const double heading_deg = h.heading_deg(1);
    for (const std::string& s : h.sim.own_ship_sentences(h.player)) {
        const std::vector<std::string> f = rd::fields_of(s);
        SCOPED_TRACE(f.at(0));
        EXPECT_TRUE(rd::checksum_ok(s));
        EXPECT_LE(s.size(), wake::codec::nmea::standard_sentence_length);
        if (f[0] == "GPRMC") {
            EXPECT_NEAR(rd::degrees_of(f.at(3), f.at(4)), g.lat_deg, 1e-6);
            EXPECT_NEAR(rd::degrees_of(f.at(5), f.at(6)), g.lon_deg, 1e-6);
            EXPECT_NEAR(std::stod(f.at(7)), 12.0, 0.005);
        } else if (f[0] == "GPGGA") {
            EXPECT_NEAR(rd::degrees_of(f.at(2), f.at(3)), g.lat_deg, 1e-6);
            EXPECT_NEAR(rd::degrees_of(f.at(4), f.at(5)), g.lon_deg, 1e-6);
        } else if (f[0] == "HEHDT") {
            EXPECT_NEAR(std::stod(f.at(1)), heading_deg, 0.05);
        } else if (f[0] == "TIROT") {
            EXPECT_DOUBLE_EQ(std::stod(f.at(1)), 180.0);
        } else if (f[0] == "VDVHW") {
            EXPECT_NEAR(std::stod(f.at(5)), 12.0, 0.005);
        } else {
            EXPECT_EQ(f[0], "GPVTG");
        }
    }
}

TEST(BridgeSimStep, AisCarriesEveryOtherVessel) {
    bs::BridgeSimOptions o;
    o.own_id = "container";
    rd::Harbour h{o};
    h.advance(100);  // t = 10 s
    std::map<std::uint64_t, rd::Payload> by_mmsi;
    for (const std::string& s : h.sim.ais_sentences(h.player, false)) {
        EXPECT_TRUE(rd::checksum_ok(s));
        const rd::Payload p = rd::payload_of({s});
        ASSERT_EQ(p.u(0, 6), 1U);
        by_mmsi.emplace(p.u(8, 30), p);
    }
    ASSERT_EQ(by_mmsi.size(), 2U);
    ASSERT_EQ(by_mmsi.count(244123000U), 0U);  // the own ship is not in AIS
    const rd::Payload& ferry = by_mmsi.at(244456000U);
    const wake::model::Geodetic g = h.position(1);
    EXPECT_NEAR(static_cast<double>(ferry.s(89, 27)) / 600000.0, g.lat_deg, 1e-6);
    EXPECT_NEAR(static_cast<double>(ferry.s(61, 28)) / 600000.0, g.lon_deg, 1e-6);
    EXPECT_EQ(ferry.s(42, 8), wake::codec::ais::ais_rot(180.0));
    EXPECT_EQ(ferry.u(50, 10), 120U);
    EXPECT_EQ(ferry.u(137, 6), 10U);  // 00:00:10 UTC
    const rd::Payload& tug = by_mmsi.at(244789000U);
    EXPECT_EQ(tug.s(42, 8), 0);
    EXPECT_EQ(tug.u(128, 9), 45U);
}

TEST(BridgeSimStep, StaticReportsEverySixSeconds) {
    bs::BridgeSimOptions o;
    rd::Harbour h{o};
    std::vector<std::string> fragments;
    for (int k = 0; k < 130; ++k) {  // t = 0 … 12.9 s: static reports at 0, 6 and 12 s
        for (const std::string& line : rd::sentences_of(h.sim.datagrams(h.player))) {
            if (rd::fields_of(line).at(1) == "2") fragments.push_back(line);
        }
        h.player.step(0.1);
    }
    ASSERT_EQ(fragments.size(), 3U * 2U * 2U);  // 3 times, 2 vessels, 2 fragments
    for (std::size_t i = 0; i < fragments.size(); i += 2) {
        const std::vector<std::string> first = rd::fields_of(fragments[i]);
        const std::vector<std::string> second = rd::fields_of(fragments[i + 1]);
        EXPECT_EQ(first.at(2), "1");
        EXPECT_EQ(second.at(2), "2");
        EXPECT_EQ(first.at(3), second.at(3));
        EXPECT_EQ(first.at(3), std::to_string(i / 2 % 10));  // sequence ids 0, 1, 2, …
        EXPECT_EQ(first.at(4), "A");
    }
    // The ferry: 60 m × 14 m, antenna at the hull centre.
    const rd::Payload ferry = rd::payload_of({fragments[0], fragments[1]});
    EXPECT_EQ(ferry.u(8, 30), 244456000U);
    EXPECT_EQ(ferry.text(112, 20), "MAASSLUIS");
    EXPECT_EQ(ferry.u(232, 8), 60U);
    EXPECT_EQ(ferry.u(240, 9), 30U);
    EXPECT_EQ(ferry.u(249, 9), 30U);
    EXPECT_EQ(ferry.u(258, 6), 7U);
    EXPECT_EQ(ferry.u(264, 6), 7U);
}

TEST(BridgeSimStep, ClassBSendsMessages18And24) {
    bs::BridgeSimOptions o;
    o.ais_class = bs::AisClass::b;
    rd::Harbour h{o};
    const std::map<std::string, int> n = count_by_kind(rd::sentences_of(h.sim.datagrams(h.player)));
    EXPECT_EQ(n.at("AIVDM18"), 2);
    EXPECT_EQ(n.at("AIVDM24"), 4);  // parts A and B for each
    EXPECT_EQ(n.count("AIVDM1"), 0U);
    EXPECT_EQ(n.count("AIVDM5"), 0U);
}

TEST(BridgeSimStep, Iec61162FramingAndTagBlocks) {
    bs::BridgeSimOptions o;
    o.format = bs::Format::iec61162_450;
    rd::Harbour h{o};
    h.advance(15);  // t = 1.5 s
    const std::vector<std::string> datagrams = h.sim.datagrams(h.player);
    ASSERT_FALSE(datagrams.empty());
    for (const std::string& d : datagrams) {
        EXPECT_EQ(std::string_view(d).substr(0, 6), rd::udpbc);
        EXPECT_LE(d.size(), bs::default_max_datagram_bytes);
    }
    for (const std::string& line : rd::sentences_of(datagrams)) {
        ASSERT_EQ(line.front(), '\\');
        const std::size_t close = line.find('\\', 1);
        ASSERT_NE(close, std::string::npos);
        const std::string tag = line.substr(1, close - 1);
        const std::size_t star = tag.rfind('*');
        ASSERT_NE(star, std::string::npos);
        EXPECT_EQ(tag.substr(0, star), "s:WAKESIM,c:1767225601");
        unsigned sum = 0;
        for (std::size_t i = 0; i < star; ++i) sum ^= static_cast<unsigned char>(tag[i]);
        EXPECT_EQ(std::stoul(tag.substr(star + 1), nullptr, 16), sum);
        EXPECT_TRUE(rd::checksum_ok(line.substr(close + 1)));
    }
}

TEST(BridgeSimStep, DatagramsStayUnderTheLimit) {
    bs::BridgeSimOptions o;
    o.max_datagram_bytes = 200;
    o.faults.dup = 1.0;
    rd::Harbour h{o};
    const std::vector<std::string> datagrams = h.sim.datagrams(h.player);
    EXPECT_GT(datagrams.size(), 4U);
    for (const std::string& d : datagrams) EXPECT_LE(d.size(), 200U);
    for (const std::string& line : rd::sentences_of(datagrams)) EXPECT_TRUE(rd::checksum_ok(line));
}

TEST(BridgeSimStep, ScenariosWithoutTheOwnShipAreRefusedWithTheReason) {
    struct Case {
        const char* legend;
        bool empty_scenario;
        const char* own_id;
        const char* error;
    };
    const Case cases[] = {
        {"no vessel with that id", false, "nobody", "no vessel with id 'nobody' in the scenario"},
        {"no vessels at all", true, "", "the scenario has no vessels"},
        {"no vessels, an own id given", true, "ferry", "the scenario has no vessels"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const wake::model::Scenario scenario =
            c.empty_scenario ? wake::model::Scenario{} : rd::load_harbour();
        bs::BridgeSimOptions o;
        o.own_id = c.own_id;
        const auto sim = bs::BridgeSim::create(scenario, wake::model::builtin_vessel_classes(), o);
        ASSERT_FALSE(sim.has_value());
        EXPECT_EQ(sim.error().message, c.error);
        EXPECT_EQ(sim.error().kind, wake::common::SetupError::Kind::invalid);
    }
}

TEST(BridgeSimStep, MadeUpMmsiForAVesselWithout) {
    wake::model::Scenario scenario = rd::load_harbour();
    scenario.vessels[2].mmsi = 0;
    const bs::BridgeSim sim = rd::create_sim(scenario, {});
    EXPECT_EQ(sim.vessels()[2].mmsi, bs::made_up_mmsi("tug"));
}

TEST(BridgeSimStep, ProtoRecords) {
    bs::BridgeSimOptions o;
    o.format = bs::Format::proto;
    rd::Harbour h{o};
    const std::vector<std::string> datagrams = h.sim.datagrams(h.player);
    ASSERT_EQ(datagrams.size(), 1U);
    std::string_view d = datagrams[0];
    ASSERT_EQ(d.substr(0, 4), wake::codec::ship_state_magic);
    d.remove_prefix(4);
    std::vector<wake::v1::ShipState> states;
    while (!d.empty()) {
        // One-byte varints: every record here is under 128 bytes.
        const auto size = static_cast<unsigned char>(d[0]);
        ASSERT_LT(size, 0x80U);
        wake::v1::ShipState s;
        ASSERT_TRUE(s.ParseFromArray(d.data() + 1, size));
        states.push_back(s);
        d.remove_prefix(1U + size);
    }
    ASSERT_EQ(states.size(), 3U);
    EXPECT_EQ(states[0].key(), "container");
    EXPECT_EQ(states[0].mmsi(), 244123000U);
    EXPECT_NEAR(states[0].lat_deg(), 51.950539, 1e-9);
    EXPECT_NEAR(states[0].lon_deg(), 4.042421, 1e-9);
    EXPECT_NEAR(states[0].heading_deg(), 90.0, 1e-9);
    EXPECT_NEAR(states[0].speed_kn(), 18.0, 1e-9);
    EXPECT_DOUBLE_EQ(states[0].length_m(), 200.0);
    EXPECT_DOUBLE_EQ(states[0].unix_time_s(), bs::default_start_unix_s);
}

TEST(BridgeSimUdp, EndpointsParseOrSayWhyNot) {
    struct Case {
        const char* legend;
        const char* text;
        const char* error;  ///< empty: parsed
        std::uint32_t address_host_order;
        std::uint16_t port;
    };
    const Case cases[] = {
        {"loopback literal", "127.0.0.1:10110", "", 0x7F000001U, 10110},
        {"localhost is loopback", "localhost:1", "", 0x7F000001U, 1},
        {"a multicast group", "239.192.0.1:60001", "", 0xEFC00001U, 60001},
        {"the highest port", "10.0.0.2:65535", "", 0x0A000002U, 65535},
        {"no port", "127.0.0.1", "expected HOST:PORT, got '127.0.0.1'", 0, 0},
        {"no host", ":10110", "expected HOST:PORT, got ':10110'", 0, 0},
        {"empty", "", "expected HOST:PORT, got ''", 0, 0},
        {"port 0", "127.0.0.1:0", "port must be 1..65535, got '0'", 0, 0},
        {"port past 16 bits", "127.0.0.1:65536", "port must be 1..65535, got '65536'", 0, 0},
        {"port with junk", "127.0.0.1:80x", "port must be 1..65535, got '80x'", 0, 0},
        {"empty port", "127.0.0.1:", "port must be 1..65535, got ''", 0, 0},
        {"a name other than localhost", "bridge:10110",
         "host must be an IPv4 address or localhost, got 'bridge'", 0, 0},
        {"IPv6 literal", "::1:10110", "host must be an IPv4 address or localhost, got '::1'", 0, 0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto to = bs::parse_endpoint(c.text);
        if (*c.error != '\0') {
            ASSERT_FALSE(to.has_value());
            EXPECT_EQ(to.error().message, c.error);
            EXPECT_EQ(to.error().kind, wake::common::SetupError::Kind::invalid);
            // The sender refuses it with the same words, before any socket is made.
            const auto sender = bs::UdpSender::open(c.text);
            ASSERT_FALSE(sender.has_value());
            EXPECT_EQ(sender.error().message, c.error);
            continue;
        }
        ASSERT_TRUE(to.has_value()) << to.error().message;
        EXPECT_EQ(to->sin_family, AF_INET);
        EXPECT_EQ(ntohl(to->sin_addr.s_addr), c.address_host_order);
        EXPECT_EQ(ntohs(to->sin_port), c.port);
    }
}

TEST(BridgeSimLoopback, HarbourTwoSecondsOverUdp) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    ASSERT_GE(fd, 0);
    const int rcvbuf = 4 << 20;
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0);
    socklen_t len = sizeof addr;
    ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len), 0);
    const std::string endpoint = "127.0.0.1:" + std::to_string(ntohs(addr.sin_port));

    auto sender = bs::UdpSender::open(endpoint);
    ASSERT_TRUE(sender) << sender.error().message;
    rd::Harbour h{bs::BridgeSimOptions{}};
    const std::atomic<bool> stop{false};
    bs::RunSinks sinks;
    sinks.datagrams = [&](std::string_view d) { return sender->send(d); };
    const bs::RunStats stats = bs::run_bridge_sim(h.player, h.sim, {10.0, 0.0, 2.0}, sinks, stop);
    EXPECT_EQ(stats.steps, 20U);
    EXPECT_EQ(stats.send_failures, 0U);
    EXPECT_NEAR(h.player.time_s(), 2.0, 1e-9);

    std::vector<std::string> received;
    char buffer[65536];
    while (true) {
        const ssize_t n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
        if (n < 0) break;
        received.emplace_back(buffer, static_cast<std::size_t>(n));
    }
    ::close(fd);
    EXPECT_EQ(received.size(), stats.datagrams);

    const std::vector<std::string> lines = rd::sentences_of(received);
    for (const std::string& line : lines) {
        EXPECT_TRUE(rd::checksum_ok(line)) << line;
        EXPECT_LE(line.size(), wake::codec::nmea::standard_sentence_length);
    }
    const std::map<std::string, int> n = count_by_kind(lines);
    const std::map<std::string, int> expected = {
        {"GPRMC", 20}, {"GPGGA", 20}, {"GPVTG", 20},  {"HEHDT", 20},
        {"TIROT", 20}, {"VDVHW", 20}, {"AIVDM1", 40},  // 2 vessels × 20 steps
        {"AIVDM5", 2},                                 // 2 vessels, once at t = 0
    };
    EXPECT_EQ(n, expected);
}

TEST(BridgeSimStep, MadeUpMmsiIsStableAndUnallocated) {
    const std::uint32_t a = bs::made_up_mmsi("tug");
    EXPECT_EQ(a, bs::made_up_mmsi("tug"));
    EXPECT_NE(a, bs::made_up_mmsi("ferry"));
    EXPECT_EQ(a / 1000000U, 200U);  // MID 200, a 9-digit ship station number
}
