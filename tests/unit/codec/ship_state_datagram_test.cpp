// ShipState datagrams: records decoded into observations, malformed ones rejected as
// bad_record without taking the good ones before them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "codec/ship_state_datagram.hpp"
#include "common/varint.hpp"
#include "wake/v1/ship_state.pb.h"

namespace wake::codec {
namespace {

std::string record(const v1::ShipState& s) {
    const std::string body = s.SerializeAsString();
    std::string out;
    common::put_varint(out, body.size());
    return out + body;
}

const std::string magic{ship_state_magic};

std::vector<Result<Observation>> decode(const std::string& datagram) {
    std::vector<Result<Observation>> out;
    decode_ship_state_datagram(datagram,
                               [&](Result<Observation>&& r) { out.push_back(std::move(r)); });
    return out;
}

TEST(ShipStateDatagram, MagicIsTheSchemas) {
    EXPECT_EQ(ship_state_magic, "WKS1") << "proto/wake/v1/ship_state.proto";
}

TEST(ShipStateDatagram, DecodesEveryRecord) {
    v1::ShipState a;
    a.set_key("sim-1");
    a.set_lat_deg(51.9);
    a.set_lon_deg(4.1);
    a.set_heading_deg(123.0);
    a.set_speed_kn(11.5);
    a.set_length_m(80.0);
    a.set_beam_m(12.0);
    v1::ShipState b;
    b.set_mmsi(244000123);
    b.set_sog_kn(3.0);
    const std::string datagram = magic + record(a) + record(b);
    ASSERT_TRUE(is_ship_state_datagram(datagram));
    const auto got = decode(datagram);
    ASSERT_EQ(got.size(), 2U);
    ASSERT_TRUE(got[0].has_value());
    EXPECT_EQ(*got[0]->vessel_key, "sim-1");
    EXPECT_DOUBLE_EQ(*got[0]->heading_true_deg, 123.0);
    EXPECT_DOUBLE_EQ(*got[0]->stw_kn, 11.5);
    EXPECT_DOUBLE_EQ(*got[0]->to_bow_m + *got[0]->to_stern_m, 80.0);
    EXPECT_DOUBLE_EQ(*got[0]->to_port_m, 6.0);
    ASSERT_TRUE(got[1].has_value());
    EXPECT_EQ(got[1]->identity, Identity::mmsi);
    EXPECT_EQ(got[1]->mmsi, 244000123U);
    EXPECT_FALSE(got[1]->heading_true_deg.has_value()) << "absent fields stay absent";
}

TEST(ShipStateDatagram, RejectsMalformedRecords) {
    v1::ShipState a;
    a.set_key("ok");
    const std::string good = record(a);
    struct Case {
        const char* legend;
        std::string datagram;
        std::size_t good_before;
    };
    const Case cases[] = {
        {"length past the end", magic + good + std::string{"\x20\x01\x02", 3}, 1},
        {"unterminated varint", magic + std::string(6, '\xff'), 0},
        {"not protobuf", magic + std::string{"\x03\xff\xff\xff", 4}, 0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto got = decode(c.datagram);
        ASSERT_EQ(got.size(), c.good_before + 1);
        for (std::size_t i = 0; i < c.good_before; ++i) EXPECT_TRUE(got[i].has_value());
        ASSERT_FALSE(got.back().has_value());
        EXPECT_EQ(got.back().error(), Error::bad_record);
    }
    EXPECT_FALSE(is_ship_state_datagram("$GPHDT,1.0,T\r\n"));
    EXPECT_FALSE(is_ship_state_datagram("WKS"));
}

TEST(ShipStateDatagram, KeysAndNamesAreBounded) {
    // 512 records with 32 KB keys and names once made every FleetState 32.8 MB.
    const std::string at_limit(max_name_bytes, 'k');
    v1::ShipState ok;
    ok.set_key(at_limit);
    ok.set_name(at_limit);
    v1::ShipState long_key;
    long_key.set_key(std::string(32 * 1024, 'k'));
    v1::ShipState long_name;
    long_name.set_key("x");
    long_name.set_name(at_limit + "n");
    const auto got = decode(magic + record(long_key) + record(ok) + record(long_name));
    ASSERT_EQ(got.size(), 3U) << "a refused record does not end the datagram";
    ASSERT_FALSE(got[0].has_value());
    EXPECT_EQ(got[0].error(), Error::string_too_long);
    ASSERT_TRUE(got[1].has_value());
    EXPECT_EQ(*got[1]->vessel_key, at_limit);
    ASSERT_FALSE(got[2].has_value());
    EXPECT_EQ(got[2].error(), Error::string_too_long);
}

TEST(ShipStateDatagram, AStringThatIsNotUtf8IsABadRecord) {
    // proto3 strings must be UTF-8; libprotobuf refuses the record (and logs, which the
    // daemon's log handler bounds).
    v1::ShipState s;
    s.set_key("ok");
    std::string body = record(s);
    body.back() = '\xff';  // "o\xff": not UTF-8
    const auto got = decode(magic + body);
    ASSERT_EQ(got.size(), 1U);
    ASSERT_FALSE(got[0].has_value());
    EXPECT_EQ(got[0].error(), Error::bad_record);
}

}  // namespace
}  // namespace wake::codec
