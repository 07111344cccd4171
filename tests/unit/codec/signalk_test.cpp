// Signal K JSON: messages in the shapes signalk-server 2.23 sends, read into observations that
// match what waked's own decoders make of the same NMEA 0183 and AIS; unit conversions against
// hand numbers; and hostile JSON (depth, size, types), each with its exact reasons.
//
// The deltas' values are @signalk/nmea0183-signalk 3.20's output for the sentences named
// beside each (the AIS ones are ais_test.cpp's, so that the two routes can be compared); the
// envelope is what signalk-server adds (a context, "$source", a timestamp) and the form it
// sends a subscriber, one value per delta (streambundle.js toDelta).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "codec/decoder.hpp"
#include "codec/signalk.hpp"

namespace wake::codec::signalk {
namespace {

constexpr std::string_view self_mmsi = "vessels.urn:mrn:imo:mmsi:211457160";
constexpr double deg = std::numbers::pi / 180.0;
constexpr double kn = 1852.0 / 3600.0;

/// A delta of one update from an NMEA 0183 source, as signalk-server relays it.
std::string delta(std::string_view context, std::string_view values) {
    std::string out = "{";
    if (!context.empty()) out += R"("context":")" + std::string{context} + R"(",)";
    out += R"("updates":[{"source":{"sentence":"X","talker":"II","type":"NMEA0183",)"
           R"("label":"nmea"},"$source":"nmea.II","timestamp":"2025-06-01T12:00:00.000Z",)"
           R"("values":)";
    out += values;
    out += "}]}";
    return out;
}

std::string value(std::string_view path, std::string_view v) {
    return R"([{"path":")" + std::string{path} + R"(","value":)" + std::string{v} + "}]";
}

std::vector<std::string> reasons(const Outcome& o) {
    std::vector<std::string> out;
    for (const Error e : o.rejects) out.emplace_back(error_name(e));
    return out;
}

// --- The hello and the endpoints document -------------------------------------------------

TEST(SignalKHello, SetsTheSelf) {
    // signalk-server 2.23 index.js getHello, sent first on every WebSocket connection.
    Parser p;
    std::optional<Hello> hello;
    const Outcome o = p.parse_message(
        R"({"name":"signalk-server","version":"2.23.0",)"
        R"("self":"vessels.urn:mrn:signalk:uuid:c0d79334-4e25-4245-8892-54e8ccc8021d",)"
        R"("roles":["master","main"],"timestamp":"2025-06-01T12:00:00.000Z"})",
        &hello);
    EXPECT_TRUE(o.observations.empty());
    EXPECT_TRUE(o.rejects.empty());
    ASSERT_TRUE(hello.has_value());
    EXPECT_EQ(hello->self_context,
              "vessels.urn:mrn:signalk:uuid:c0d79334-4e25-4245-8892-54e8ccc8021d");
    EXPECT_EQ(hello->name, "signalk-server");
    EXPECT_EQ(hello->version, "2.23.0");
    EXPECT_EQ(p.self(), hello->self_context);
}

TEST(SignalKHello, SelfNotAStringIsRejected) {
    Parser p;
    const Outcome o = p.parse_message(R"({"version":"1.7.0","roles":["main"],"self":7})");
    EXPECT_EQ(reasons(o), std::vector<std::string>{"bad_delta"});
    EXPECT_TRUE(p.self().empty());
}

TEST(SignalKEndpoints, ReadsSignalKServers) {
    // signalk-server 2.23 interfaces/rest.js, GET /signalk.
    const auto e = parse_endpoints(R"({"endpoints":{"v1":{"version":"2.23.0",)"
                                   R"("signalk-http":"http://localhost:3000/signalk/v1/api/",)"
                                   R"("signalk-ws":"ws://localhost:3000/signalk/v1/stream",)"
                                   R"("signalk-tcp":"tcp://localhost:8375"}},)"
                                   R"("server":{"id":"signalk-server-node","version":"2.23.0"}})");
    ASSERT_TRUE(e.has_value()) << error_name(e.error());
    EXPECT_EQ(e->http_url, "http://localhost:3000/signalk/v1/api/");
    EXPECT_EQ(e->ws_url, "ws://localhost:3000/signalk/v1/stream");
    EXPECT_EQ(e->server_id, "signalk-server-node");
    EXPECT_EQ(e->server_version, "2.23.0");
    EXPECT_EQ(e->api_version, "2.23.0");
}

TEST(SignalKEndpoints, RejectsWhatIsNotOne) {
    struct Case {
        const char* legend;
        std::string json;
        Error expected;
    };
    const Case cases[] = {
        {"not JSON", "<html>", Error::bad_json},
        {"no endpoints", R"({"server":{"id":"x"}})", Error::bad_delta},
        {"no v1", R"({"endpoints":{"v2":{}}})", Error::bad_delta},
        {"v1 without a URL", R"({"endpoints":{"v1":{"version":"1.0.0"}}})", Error::bad_delta},
        {"a URL not a string", R"({"endpoints":{"v1":{"signalk-ws":5}}})", Error::bad_delta},
        {"a URL of 3000 bytes",
         R"({"endpoints":{"v1":{"signalk-ws":"ws://)" + std::string(3000, 'a') + R"("}}})",
         Error::string_too_long},
        {"an array", "[]", Error::bad_delta},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto e = parse_endpoints(c.json);
        ASSERT_FALSE(e.has_value());
        EXPECT_EQ(error_name(e.error()), error_name(c.expected));
    }
}

// --- Own-ship deltas -----------------------------------------------------------------------

TEST(SignalKDelta, OwnShipSentencesAsTheServerConvertsThem) {
    struct Case {
        const char* legend;
        std::string values;
        std::optional<double> Observation::*field;
        double expected;
    };
    const Case cases[] = {
        {"$IIHDT,123.4,T", value("navigation.headingTrue", "2.1537362974527645"),
         &Observation::heading_true_deg, 123.4},
        {"$IIROT,-12.5,A: to port", value("navigation.rateOfTurn", "-0.00363610260915175"),
         &Observation::rot_deg_per_min, -12.5},
        {"$IIROT,30.0,A: to starboard", value("navigation.rateOfTurn", "0.0087266462619642"),
         &Observation::rot_deg_per_min, 30.0},
        {"$IIVHW,,T,,M,6.5,N,12.0,K", value("navigation.speedThroughWater", "3.3438897360076223"),
         &Observation::stw_kn, 6.5},
        {"VHW's magnetic heading 350.0", value("navigation.headingMagnetic", "6.1086523819801535"),
         &Observation::heading_magnetic_deg, 350.0},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Parser p;
        const Outcome o = p.parse_message(delta("", c.values));
        ASSERT_EQ(o.observations.size(), 1U);
        EXPECT_TRUE(o.rejects.empty());
        const Observation& ob = o.observations[0];
        EXPECT_EQ(ob.identity, Identity::own_ship);
        EXPECT_EQ(ob.talker, "SK");
        EXPECT_EQ(ob.sentence, "delta");
        ASSERT_TRUE((ob.*c.field).has_value());
        // nmea0183-utilities converts with 0.0174532925 rad/° and 1.943844 kn/(m/s), each
        // rounded: 2.5e-7 of the value off the exact factors.
        EXPECT_NEAR(*(ob.*c.field), c.expected, 1e-5);
    }
}

TEST(SignalKDelta, RmcAndVtg) {
    // $GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A
    Parser p;
    const Outcome rmc = p.parse_message(delta(
        "vessels.self",
        R"([{"path":"navigation.position","value":{"latitude":48.1173,"longitude":11.516666666666667}},)"
        R"({"path":"navigation.courseOverGroundTrue","value":1.473057889019557},)"
        R"({"path":"navigation.speedOverGround","value":11.523558474857035},)"
        R"({"path":"navigation.magneticVariation","value":-0.054105206824178034},)"
        R"({"path":"navigation.magneticVariationAgeOfService","value":764426119},)"
        R"({"path":"navigation.datetime","value":"1994-03-23T12:35:19.000Z"}])"));
    ASSERT_EQ(rmc.observations.size(), 1U) << "one update, one observation";
    EXPECT_TRUE(rmc.rejects.empty()) << "paths not read are not rejects";
    const Observation& o = rmc.observations[0];
    EXPECT_EQ(o.identity, Identity::own_ship);
    EXPECT_DOUBLE_EQ(*o.lat_deg, 48.1173);
    EXPECT_DOUBLE_EQ(*o.lon_deg, 11.516666666666667);
    EXPECT_NEAR(*o.cog_true_deg, 84.4, 1e-6);
    EXPECT_NEAR(*o.sog_kn, 22.4, 1e-5);
    EXPECT_NEAR(*o.magnetic_variation_deg, -3.1, 1e-6) << "west negative";

    // $GPVTG,054.7,T,034.4,M,005.5,N,010.2,K*48: the hook takes the km/h field.
    const Outcome vtg = p.parse_message(
        delta("", R"([{"path":"navigation.courseOverGroundMagnetic","value":0.6003932628231369},)"
                  R"({"path":"navigation.courseOverGroundTrue","value":0.9546951010588834},)"
                  R"({"path":"navigation.speedOverGround","value":2.833333333333333}])"));
    ASSERT_EQ(vtg.observations.size(), 1U);
    EXPECT_NEAR(*vtg.observations[0].cog_true_deg, 54.7, 1e-6);
    EXPECT_NEAR(*vtg.observations[0].sog_kn, 10.2 / 1.852, 1e-9);
}

TEST(SignalKDelta, RmcWithoutAFixIsNoDataNotAReject) {
    // $GPRMC,123519,V,,,,,,,230394,,*33: the hook writes null for each empty field.
    Parser p;
    const Outcome o = p.parse_message(
        delta("", R"([{"path":"navigation.position","value":null},)"
                  R"({"path":"navigation.courseOverGroundTrue","value":null},)"
                  R"({"path":"navigation.speedOverGround","value":null},)"
                  R"({"path":"navigation.magneticVariation","value":null},)"
                  R"({"path":"navigation.datetime","value":"1994-03-23T12:35:19.000Z"}])"));
    EXPECT_TRUE(o.observations.empty());
    EXPECT_TRUE(o.rejects.empty());
}

TEST(SignalKDelta, ContextsAndIdentities) {
    struct Case {
        const char* legend;
        std::string context;
        std::string self;
        Identity identity;
        std::uint32_t mmsi;
        std::optional<std::string> key;
    };
    const std::string uuid = "urn:mrn:signalk:uuid:c0d79334-4e25-4245-8892-54e8ccc8021d";
    const Case cases[] = {
        {"no context: the self", "", "", Identity::own_ship, 0, std::nullopt},
        {"vessels.self", "vessels.self", "", Identity::own_ship, 0, std::nullopt},
        {"the self's MMSI context", std::string{self_mmsi}, std::string{self_mmsi},
         Identity::own_ship, 211457160, std::nullopt},
        {"vessels.self, the self known by MMSI", "vessels.self", std::string{self_mmsi},
         Identity::own_ship, 211457160, std::nullopt},
        {"the self's UUID context", "vessels." + uuid, "vessels." + uuid, Identity::own_ship, 0,
         std::nullopt},
        {"an AIS target", "vessels.urn:mrn:imo:mmsi:351759000", std::string{self_mmsi},
         Identity::mmsi, 351759000, std::nullopt},
        {"an MMSI with leading zeros (a coast station's)", "vessels.urn:mrn:imo:mmsi:002442000", "",
         Identity::mmsi, 2442000, std::nullopt},
        {"another vessel by UUID", "vessels." + uuid, "", Identity::own_ship, 0, "signalk:" + uuid},
        {"an MMSI URN of 8 digits: a key", "vessels.urn:mrn:imo:mmsi:35175900", "",
         Identity::own_ship, 0, std::string{"signalk:urn:mrn:imo:mmsi:35175900"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Parser p;
        p.set_self(c.self);
        const Outcome o = p.parse_message(delta(c.context, value("navigation.headingTrue", "1.0")));
        ASSERT_EQ(o.observations.size(), 1U) << testing::PrintToString(reasons(o));
        const Observation& ob = o.observations[0];
        EXPECT_EQ(ob.identity, c.identity);
        EXPECT_EQ(ob.mmsi, c.mmsi);
        EXPECT_EQ(ob.vessel_key, c.key);
    }
}

TEST(SignalKDelta, ContextsRefused) {
    struct Case {
        const char* legend;
        std::string context;
        Error expected;
    };
    const Case cases[] = {
        {"an AtoN (AIS type 21)", "atons.urn:mrn:imo:mmsi:992351234", Error::unsupported_context},
        {"an aircraft (AIS type 9)", "aircraft.urn:mrn:imo:mmsi:111232506",
         Error::unsupported_context},
        {"a SART", "sar.urn:mrn:imo:mmsi:970012345", Error::unsupported_context},
        {"a base station", "shore.basestations.urn:mrn:imo:mmsi:002442000",
         Error::unsupported_context},
        {"vessels. and nothing", "vessels.", Error::bad_delta},
        {"an id of 65 bytes", "vessels." + std::string(65, 'x'), Error::string_too_long},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Parser p;
        const std::string two_updates =
            R"({"context":")" + c.context +
            R"(","updates":[{"values":[{"path":"navigation.headingTrue","value":1}]},)"
            R"({"values":[{"path":"navigation.headingTrue","value":1}]}]})";
        const Outcome o = p.parse_message(two_updates);
        EXPECT_TRUE(o.observations.empty());
        EXPECT_EQ(reasons(o), std::vector<std::string>{std::string{error_name(c.expected)}})
            << "one reject for the message";
    }
}

// --- AIS through Signal K against waked's own AIS decoding --------------------------------

Observation decode_ais(std::initializer_list<std::string_view> lines) {
    Decoder d;
    std::optional<Observation> last;
    for (const std::string_view line : lines) {
        auto r = d.decode_line(line, 0.0);
        EXPECT_TRUE(r.has_value()) << line;
        if (r && r->has_value()) last = **r;
    }
    EXPECT_TRUE(last.has_value());
    return last.value_or(Observation{});
}

void expect_same_hull(const Observation& sk, const Observation& ais) {
    ASSERT_TRUE(sk.to_bow_m && sk.to_stern_m && sk.to_port_m && sk.to_starboard_m);
    EXPECT_EQ(*sk.to_bow_m, *ais.to_bow_m);
    EXPECT_EQ(*sk.to_stern_m, *ais.to_stern_m);
    EXPECT_EQ(*sk.to_port_m, *ais.to_port_m);
    EXPECT_EQ(*sk.to_starboard_m, *ais.to_starboard_m);
}

// ais_test.cpp's type 5 (gpsd sample.aivdm [124..125]) as nmea0183-signalk writes it.
constexpr std::string_view type5_values =
    R"([{"path":"","value":{"mmsi":"351759000"}},{"path":"","value":{"name":"EVER DIADEM"}},)"
    R"({"path":"design.length","value":{"overall":295}},{"path":"design.beam","value":32},)"
    R"({"path":"design.draft","value":{"current":12.2}},)"
    R"({"path":"sensors.ais.fromBow","value":225},{"path":"sensors.ais.fromCenter","value":-15},)"
    R"({"path":"navigation.destination.commonName","value":"NEW YORK"},)"
    R"({"path":"navigation.destination.eta","value":"2027-05-15T14:00:00.000Z"},)"
    R"({"path":"","value":{"communication":{"callsignVhf":"3FOF8"}}},)"
    R"({"path":"sensors.ais.class","value":"A"},)"
    R"({"path":"","value":{"registrations":{"imo":"IMO 9134270"}}},)"
    R"({"path":"design.aisShipType","value":{"id":70,"name":"Cargo ship"}}])";
constexpr std::string_view type5_context = "vessels.urn:mrn:imo:mmsi:351759000";

TEST(SignalKAis, Type5InOneDeltaMatchesTheAisDecoder) {
    const Observation ais =
        decode_ais({"!AIVDM,2,1,1,A,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,"
                    "0*1C",
                    "!AIVDM,2,2,1,A,88888888880,2*25"});
    Parser p;
    const Outcome o = p.parse_message(delta(type5_context, type5_values));
    ASSERT_EQ(o.observations.size(), 1U);
    EXPECT_TRUE(o.rejects.empty()) << testing::PrintToString(reasons(o));
    const Observation& sk = o.observations[0];
    EXPECT_EQ(sk.identity, Identity::mmsi);
    EXPECT_EQ(sk.mmsi, ais.mmsi);
    EXPECT_EQ(sk.name, ais.name);
    EXPECT_EQ(sk.callsign, ais.callsign);
    EXPECT_EQ(sk.ship_type, ais.ship_type);
    EXPECT_EQ(sk.draught_m, ais.draught_m);
    expect_same_hull(sk, ais);
    EXPECT_EQ(*sk.to_bow_m, 225.0);
    EXPECT_EQ(*sk.to_port_m, 1.0);
}

TEST(SignalKAis, Type5OneValuePerDeltaAsASubscriberGetsIt) {
    // With a subscription, signalk-server sends every value in a delta of its own, in the
    // order the converter wrote them: the hull is whole once its four parts have come.
    const Observation ais =
        decode_ais({"!AIVDM,2,1,1,A,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,"
                    "0*1C",
                    "!AIVDM,2,2,1,A,88888888880,2*25"});
    const nlohmann::json values = nlohmann::json::parse(type5_values);
    Parser p;
    std::size_t observations = 0;
    std::optional<Observation> last_hull;
    for (const auto& v : values) {
        const Outcome o = p.parse_message(delta(type5_context, "[" + v.dump() + "]"));
        EXPECT_TRUE(o.rejects.empty()) << v.dump();
        observations += o.observations.size();
        for (const Observation& ob : o.observations) {
            if (ob.to_bow_m) last_hull = ob;
        }
    }
    // name, beam (length known), fromBow, fromCenter, callsign, ship type, draught: the mmsi
    // the context already gives and the paths not read count nothing.
    EXPECT_EQ(observations, 7U);
    ASSERT_TRUE(last_hull.has_value());
    expect_same_hull(*last_hull, ais);
}

TEST(SignalKAis, Type24BWithoutFromBowMatchesTheAisDecoder) {
    // ais_test.cpp's type 24A/B (gpsd sample.aivdm [904], [910]): A is 0, so the converter
    // leaves sensors.ais.fromBow out.
    const Observation ais = decode_ais({"!AIVDM,1,1,,A,H42O55lti4hhhilD3nink000?050,0*40"});
    Parser p;
    const Outcome a = p.parse_message(delta(
        "vessels.urn:mrn:imo:mmsi:271041815",
        R"([{"path":"","value":{"mmsi":"271041815"}},{"path":"","value":{"name":"PROGUY"}}])"));
    ASSERT_EQ(a.observations.size(), 1U);
    EXPECT_EQ(a.observations[0].name, "PROGUY");
    const Outcome b = p.parse_message(
        delta("vessels.urn:mrn:imo:mmsi:271041815",
              R"([{"path":"","value":{"mmsi":"271041815"}},)"
              R"({"path":"design.length","value":{"overall":15}},{"path":"design.beam","value":5},)"
              R"({"path":"sensors.ais.fromCenter","value":-2.5},)"
              R"({"path":"","value":{"communication":{"callsignVhf":"TC6163"}}},)"
              R"({"path":"design.aisShipType","value":{"id":60,"name":"Passenger ship"}}])"));
    ASSERT_EQ(b.observations.size(), 1U);
    const Observation& sk = b.observations[0];
    EXPECT_EQ(sk.callsign, "TC6163");
    EXPECT_EQ(sk.ship_type, 60U);
    expect_same_hull(sk, ais);
    EXPECT_EQ(*sk.to_bow_m, 0.0);
}

TEST(SignalKAis, PositionReportsMatchTheAisDecoder) {
    struct Case {
        const char* legend;
        std::string_view line;
        std::string context;
        std::string values;
    };
    const Case cases[] = {
        {"type 1 (gpsd sample.aivdm [10])", "!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A",
         "vessels.urn:mrn:imo:mmsi:371798000",
         R"([{"path":"","value":{"mmsi":"371798000"}},)"
         R"({"path":"navigation.speedOverGround","value":6.3276682696759625},)"
         R"({"path":"navigation.courseOverGroundTrue","value":3.909537525359961},)"
         R"({"path":"navigation.headingTrue","value":3.7524578926446055},)"
         R"({"path":"navigation.state","value":"motoring"},)"
         R"({"path":"sensors.ais.class","value":"A"},)"
         R"({"path":"navigation.specialManeuver","value":"not available"},)"
         R"({"path":"navigation.position","value":{"longitude":-123.39538333333333,)"
         R"("latitude":48.38163333333333}}])"},
        {"type 18 (gpsd sample.aivdm [709])", "!AIVDM,1,1,,A,B52K>;h00Fc>jpUlNV@ikwpUoP06,0*4C",
         "vessels.urn:mrn:imo:mmsi:338087471",
         R"([{"path":"","value":{"mmsi":"338087471"}},)"
         R"({"path":"navigation.speedOverGround","value":0.051444457477040344},)"
         R"({"path":"navigation.courseOverGroundTrue","value":1.3892820849047003},)"
         R"({"path":"sensors.ais.class","value":"B"},)"
         R"({"path":"navigation.position","value":{"longitude":-74.07213166666666,)"
         R"("latitude":40.68454}}])"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const Observation ais = decode_ais({c.line});
        Parser p;
        const Outcome o = p.parse_message(delta(c.context, c.values));
        ASSERT_EQ(o.observations.size(), 1U);
        const Observation& sk = o.observations[0];
        EXPECT_EQ(sk.mmsi, ais.mmsi);
        EXPECT_NEAR(*sk.lat_deg, *ais.lat_deg, 1e-9);
        EXPECT_NEAR(*sk.lon_deg, *ais.lon_deg, 1e-9);
        EXPECT_NEAR(*sk.sog_kn, *ais.sog_kn, 1e-5);
        EXPECT_NEAR(*sk.cog_true_deg, *ais.cog_true_deg, 1e-6);
        EXPECT_EQ(sk.heading_true_deg.has_value(), ais.heading_true_deg.has_value());
        if (ais.heading_true_deg) {
            EXPECT_NEAR(*sk.heading_true_deg, *ais.heading_true_deg, 1e-6);
        }
    }
}

// --- Hull dimensions from other senders ----------------------------------------------------

TEST(SignalKHull, OwnShipFromTheServersSettings) {
    // signalk-server keeps its vessel's size and GNSS antenna (serverroutes.js vessel
    // settings) as design.length, design.beam, sensors.gps.fromBow and .fromCenter: the
    // spec's sign, positive to port.
    Parser p;
    p.set_self(std::string{self_mmsi});
    const Outcome o = p.parse_message(delta(
        self_mmsi, R"([{"path":"design.length","value":{"overall":12}},)"
                   R"({"path":"design.beam","value":4},{"path":"sensors.gps.fromBow","value":3},)"
                   R"({"path":"sensors.gps.fromCenter","value":0.5}])"));
    ASSERT_EQ(o.observations.size(), 1U);
    const Observation& ob = o.observations[0];
    EXPECT_EQ(ob.identity, Identity::own_ship);
    EXPECT_EQ(*ob.to_bow_m, 3.0);
    EXPECT_EQ(*ob.to_stern_m, 9.0);
    EXPECT_EQ(*ob.to_port_m, 1.5);
    EXPECT_EQ(*ob.to_starboard_m, 2.5);
}

TEST(SignalKHull, LengthAndBeamAloneCentreTheAntenna) {
    Parser p;
    const Outcome length =
        p.parse_message(delta("vessels.urn:mrn:imo:mmsi:244000123",
                              value("design.length", R"({"overall":80,"waterline":76})")));
    EXPECT_TRUE(length.observations.empty()) << "half a hull says nothing yet";
    EXPECT_TRUE(length.rejects.empty());
    const Outcome beam =
        p.parse_message(delta("vessels.urn:mrn:imo:mmsi:244000123", value("design.beam", "12")));
    ASSERT_EQ(beam.observations.size(), 1U);
    const Observation& ob = beam.observations[0];
    EXPECT_EQ(*ob.to_bow_m, 40.0);
    EXPECT_EQ(*ob.to_stern_m, 40.0);
    EXPECT_EQ(*ob.to_port_m, 6.0);
    EXPECT_EQ(*ob.to_starboard_m, 6.0);
}

TEST(SignalKHull, AnAntennaOutsideItsHullDropsTheDimensions) {
    Parser p;
    const Outcome o = p.parse_message(delta(
        "vessels.urn:mrn:imo:mmsi:244000123",
        R"([{"path":"design.length","value":{"overall":20}},{"path":"design.beam","value":6},)"
        R"({"path":"sensors.ais.fromBow","value":25},{"path":"sensors.ais.fromCenter","value":1}])"));
    ASSERT_EQ(o.observations.size(), 1U);
    EXPECT_FALSE(o.observations[0].to_bow_m.has_value());
    EXPECT_TRUE(o.observations[0].dropped.contains(DroppedField::dimensions));
}

// --- Conversions and ranges ----------------------------------------------------------------

TEST(SignalKDelta, EveryFieldDroppedInOneUpdateIsNamed) {
    // One update of eight unbelievable values: each dropped, and each named for the counts
    // (more than an NMEA 0183 sentence ever drops).
    const std::string values =
        R"([{"path":"navigation.position","value":{"latitude":200,"longitude":4}},)"
        R"({"path":"navigation.headingTrue","value":7},)"
        R"({"path":"navigation.headingMagnetic","value":7},)"
        R"({"path":"navigation.magneticVariation","value":4},)"
        R"({"path":"navigation.courseOverGroundTrue","value":1e300},)"
        R"({"path":"navigation.speedOverGround","value":-1},)"
        R"({"path":"navigation.speedThroughWater","value":1e308},)"
        R"({"path":"navigation.rateOfTurn","value":1e308}])";
    Parser p;
    const Outcome o = p.parse_message(delta("", values));
    EXPECT_TRUE(o.rejects.empty());
    ASSERT_EQ(o.observations.size(), 1U);
    const Observation& ob = o.observations[0];
    EXPECT_EQ(ob.dropped.size(), 8U);
    for (const DroppedField f :
         {DroppedField::position, DroppedField::heading_true, DroppedField::heading_magnetic,
          DroppedField::magnetic_variation, DroppedField::cog, DroppedField::sog, DroppedField::stw,
          DroppedField::rate_of_turn}) {
        EXPECT_TRUE(ob.dropped.contains(f)) << dropped_field_name(f);
    }
    EXPECT_FALSE(ob.lat_deg || ob.heading_true_deg || ob.heading_magnetic_deg || ob.sog_kn ||
                 ob.stw_kn || ob.cog_true_deg || ob.rot_deg_per_min || ob.magnetic_variation_deg);
}

TEST(SignalKDelta, AnglesWrapAndRangesDrop) {
    struct Case {
        const char* legend;
        std::string path;
        std::string v;
        std::optional<double> Observation::*field;
        std::optional<double> expected;
        std::optional<DroppedField> dropped;
    };
    const Case cases[] = {
        {"heading 2π is north", "navigation.headingTrue", "6.283185307179586",
         &Observation::heading_true_deg, 0.0, std::nullopt},
        {"heading -0.1 rad", "navigation.headingTrue", "-0.1", &Observation::heading_true_deg,
         360.0 - 0.1 / deg, std::nullopt},
        {"heading 7 rad: beyond a turn", "navigation.headingTrue", "7",
         &Observation::heading_true_deg, std::nullopt, DroppedField::heading_true},
        {"COG 1e300 rad", "navigation.courseOverGroundTrue", "1e300", &Observation::cog_true_deg,
         std::nullopt, DroppedField::cog},
        {"SOG 5 m/s", "navigation.speedOverGround", "5", &Observation::sog_kn, 5.0 / kn,
         std::nullopt},
        {"SOG -1 m/s", "navigation.speedOverGround", "-1", &Observation::sog_kn, std::nullopt,
         DroppedField::sog},
        {"STW 1e308 m/s overflows knots", "navigation.speedThroughWater", "1e308",
         &Observation::stw_kn, std::nullopt, DroppedField::stw},
        {"variation 0.1 rad east", "navigation.magneticVariation", "0.1",
         &Observation::magnetic_variation_deg, 0.1 / deg, std::nullopt},
        {"variation 4 rad", "navigation.magneticVariation", "4",
         &Observation::magnetic_variation_deg, std::nullopt, DroppedField::magnetic_variation},
        {"ROT 1 rad/s, the tracker's to judge", "navigation.rateOfTurn", "1",
         &Observation::rot_deg_per_min, 60.0 / deg, std::nullopt},
        {"ROT 1e308 rad/s overflows", "navigation.rateOfTurn", "1e308",
         &Observation::rot_deg_per_min, std::nullopt, DroppedField::rate_of_turn},
        {"an integer", "navigation.headingTrue", "3", &Observation::heading_true_deg, 3.0 / deg,
         std::nullopt},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Parser p;
        const Outcome o = p.parse_message(delta("", value(c.path, c.v)));
        EXPECT_TRUE(o.rejects.empty());
        ASSERT_EQ(o.observations.size(), 1U) << "a drop is handed on, to be counted";
        const Observation& ob = o.observations[0];
        EXPECT_EQ((ob.*c.field).has_value(), c.expected.has_value());
        if (c.expected) {
            EXPECT_NEAR(*(ob.*c.field), *c.expected, 1e-9);
        }
        if (c.dropped) {
            EXPECT_TRUE(ob.dropped.contains(*c.dropped));
        } else {
            EXPECT_TRUE(ob.dropped.empty());
        }
    }
}

TEST(SignalKDelta, PositionOffTheGlobeDrops) {
    Parser p;
    const Outcome o = p.parse_message(
        delta("", value("navigation.position", R"({"latitude":200,"longitude":4.1})")));
    EXPECT_TRUE(o.rejects.empty());
    ASSERT_EQ(o.observations.size(), 1U);
    EXPECT_FALSE(o.observations[0].lat_deg.has_value());
    EXPECT_TRUE(o.observations[0].dropped.contains(DroppedField::position));
}

TEST(SignalKDelta, NamesAndStaticData) {
    Parser p;
    p.set_self("vessels.urn:mrn:signalk:uuid:c0d79334-4e25-4245-8892-54e8ccc8021d");
    // Path "" with the self's name and mmsi, and the paths spelt out as some senders do.
    const Outcome o = p.parse_message(
        delta("vessels.self", R"([{"path":"","value":{"name":"Wakey","mmsi":"211457160"}},)"
                              R"({"path":"communication.callsignVhf","value":"DA1234"},)"
                              R"({"path":"design.draft","value":{"maximum":2.1}}])"));
    ASSERT_EQ(o.observations.size(), 1U);
    const Observation& ob = o.observations[0];
    EXPECT_EQ(ob.identity, Identity::own_ship);
    EXPECT_EQ(ob.mmsi, 211457160U) << "the self's MMSI from its value";
    EXPECT_EQ(ob.name, "Wakey");
    EXPECT_EQ(ob.callsign, "DA1234");
    EXPECT_EQ(ob.draught_m, 2.1);
    const Outcome spelt = p.parse_message(
        delta("", R"([{"path":"name","value":"Wakey"},{"path":"mmsi","value":"211457160"}])"));
    ASSERT_EQ(spelt.observations.size(), 1U);
    EXPECT_EQ(spelt.observations[0].name, "Wakey");
    EXPECT_EQ(spelt.observations[0].mmsi, 211457160U);
}

// --- Bad input -----------------------------------------------------------------------------

struct RejectCase {
    const char* legend;
    std::string text;
    std::vector<std::string> rejects;
    std::size_t observations;
};

TEST(SignalKDelta, RejectsWithExactReasons) {
    const std::string heading = R"({"path":"navigation.headingTrue","value":1})";
    const RejectCase cases[] = {
        {"not JSON", "{\"updates\":", {"bad_json"}, 0},
        {"text", "hello", {"bad_json"}, 0},
        {"empty", "", {"bad_json"}, 0},
        {"two documents", "{}{}", {"bad_json"}, 0},
        {"a number at the top", "42", {"bad_delta"}, 0},
        {"a string at the top (a server's error text)",
         "\"Only 'instant' policies\"",
         {"bad_delta"},
         0},
        {"an array at the top", "[1,2]", {"bad_delta"}, 0},
        {"updates not an array", R"({"updates":{"values":[]}})", {"bad_delta"}, 0},
        {"an update not an object", R"({"updates":[3]})", {"bad_delta"}, 0},
        {"values not an array", R"({"updates":[{"values":{}}]})", {"bad_delta"}, 0},
        {"a value not an object",
         R"({"updates":[{"values":[7,)" + heading + "]}]}",
         {"bad_delta"},
         1},
        {"no path", R"({"updates":[{"values":[{"value":1}]}]})", {"bad_delta"}, 0},
        {"a path not a string",
         R"({"updates":[{"values":[{"path":1,"value":1}]}]})",
         {"bad_delta"},
         0},
        {"no value",
         R"({"updates":[{"values":[{"path":"navigation.headingTrue"}]}]})",
         {"bad_delta"},
         0},
        {"a context not a string", R"({"context":5,"updates":[]})", {"bad_delta"}, 0},
        {"position as a string",
         delta("", value("navigation.position", R"("52.1N 4.3E")")),
         {"bad_delta"},
         0},
        {"position without longitude",
         delta("", value("navigation.position", R"({"latitude":52.1})")),
         {"bad_delta"},
         0},
        {"heading as an object",
         delta("", value("navigation.headingTrue", R"({"value":1})")),
         {"bad_delta"},
         0},
        {"heading as \"NaN\"",
         delta("", value("navigation.headingTrue", R"("NaN")")),
         {"bad_delta"},
         0},
        {"heading as a bare NaN",
         delta("", value("navigation.headingTrue", "NaN")),
         {"bad_json"},
         0},
        {"heading true (a boolean)",
         delta("", value("navigation.headingTrue", "true")),
         {"bad_delta"},
         0},
        {"1e400: nlohmann refuses a number that overflows a double",
         delta("", value("navigation.headingTrue", "1e400")),
         {"bad_json"},
         0},
        {"a wrong value beside a good one",
         delta("", R"([{"path":"navigation.speedOverGround","value":"fast"},)" + heading + "]"),
         {"bad_delta"},
         1},
        {"a name of 65 bytes",
         delta("", value("", R"({"name":")" + std::string(65, 'N') + R"("})")),
         {"string_too_long"},
         0},
        {"a name not a string", delta("", value("", R"({"name":5})")), {"bad_delta"}, 0},
        {"path \"\" not an object", delta("", value("", "5")), {"bad_delta"}, 0},
        {"an mmsi of letters", delta("", value("", R"({"mmsi":"ABC"})")), {"bad_delta"}, 0},
        {"an AIS ship type 300",
         delta("", value("design.aisShipType", R"({"id":300})")),
         {"bad_delta"},
         0},
        {"a beam as a string", delta("", value("design.beam", R"("12 m")")), {"bad_delta"}, 0},
        {"a non-UTF-8 string", delta("", value("", "{\"name\":\"\xff\xfe\"}")), {"bad_json"}, 0},
        {"a lone surrogate escape", delta("", value("", R"({"name":"\ud800"})")), {"bad_json"}, 0},
        // What the server sends that is no delta and no fault: nothing at all.
        {"a meta-only update (ws.js sendMetaData)",
         R"({"context":"vessels.self","updates":[{"meta":[{"path":"navigation.headingTrue",)"
         R"("value":{"units":"rad"}}]}]})",
         {},
         0},
        {"an answer to a request",
         R"({"requestId":"1","state":"COMPLETED","statusCode":200})",
         {},
         0},
        {"an unread path", delta("", value("environment.wind.speedApparent", "3.2")), {}, 0},
        {"the mmsi of an AIS target's own context",
         delta("vessels.urn:mrn:imo:mmsi:351759000", value("", R"({"mmsi":"351759000"})")),
         {},
         0},
        {"an empty name", delta("", value("name", R"("")")), {}, 0},
    };
    for (const RejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        Parser p;
        const Outcome o = p.parse_message(c.text);
        EXPECT_EQ(reasons(o), c.rejects);
        EXPECT_EQ(o.observations.size(), c.observations);
    }
}

TEST(SignalKBounds, LongArraysAreCutWithOneReject) {
    std::string updates = R"({"updates":[)";
    for (int i = 0; i < 10'000; ++i) {
        if (i > 0) updates += ',';
        updates += R"({"values":[{"path":"navigation.headingTrue","value":1}]})";
    }
    updates += "]}";
    Parser p;
    const Outcome u = p.parse_message(updates);
    EXPECT_EQ(u.observations.size(), Limits{}.max_updates);
    EXPECT_EQ(reasons(u), std::vector<std::string>{"bad_delta"});

    std::string values = "[";
    for (int i = 0; i < 10'000; ++i) {
        if (i > 0) values += ',';
        values += R"({"path":"navigation.headingTrue","value":1})";
    }
    values += "]";
    const Outcome v = p.parse_message(delta("", values));
    EXPECT_EQ(v.observations.size(), 1U) << "one update, one observation";
    EXPECT_EQ(reasons(v), std::vector<std::string>{"bad_delta"});
}

TEST(SignalKBounds, MessageLength) {
    Parser p;
    const std::string base = delta("", value("navigation.headingTrue", "1"));
    const std::size_t limit = Limits{}.max_message_bytes;
    std::string exact = base;
    exact.insert(exact.size() - 1, std::string(limit - base.size(), ' '));  // JSON whitespace
    ASSERT_EQ(exact.size(), limit);
    const Outcome ok = p.parse_message(exact);
    EXPECT_EQ(ok.observations.size(), 1U);
    EXPECT_TRUE(ok.rejects.empty());
    const Outcome over = p.parse_message(exact + " ");
    EXPECT_TRUE(over.observations.empty());
    EXPECT_EQ(reasons(over), std::vector<std::string>{"too_long"});
}

TEST(SignalKBounds, DepthIsBoundedWithoutRecursion) {
    Parser p;
    for (const char open : {'[', '{'}) {
        SCOPED_TRACE(open);
        std::string deep;
        for (int i = 0; i < 100'000; ++i) deep += open == '[' ? "[" : R"({"a":)";
        const Outcome o = p.parse_message(deep);
        EXPECT_EQ(reasons(o), std::vector<std::string>{"bad_json"});
    }
    // max_depth containers parse; one more does not.
    const auto nested = [](std::size_t depth) {
        std::string s = R"({"updates":[{"values":[{"path":"x","value":)";
        const std::size_t used = 5;  // object, updates, update, values, value element
        for (std::size_t i = used; i < depth; ++i) s += '[';
        s += '1';
        for (std::size_t i = used; i < depth; ++i) s += ']';
        return s + "}]}]}";
    };
    const std::size_t max = Limits{}.max_depth;
    EXPECT_TRUE(p.parse_message(nested(max)).rejects.empty());
    EXPECT_EQ(reasons(p.parse_message(nested(max + 1))), std::vector<std::string>{"bad_json"});
}

// --- The full model ------------------------------------------------------------------------

// GET /signalk/v1/api/ of signalk-server 2.x (FullSignalK: "self" is "vessels.<id>", each leaf
// {"value", "$source", "timestamp"}, path "" merged into the vessel), cut to what matters.
constexpr std::string_view full_model = R"({
  "version": "2.23.0",
  "self": "vessels.urn:mrn:imo:mmsi:211457160",
  "vessels": {
    "urn:mrn:imo:mmsi:211457160": {
      "mmsi": "211457160", "name": "Wakey",
      "navigation": {
        "position": {"value": {"longitude": 9.95, "latitude": 53.54},
                     "$source": "gps.GP", "timestamp": "2025-06-01T12:00:00.000Z"},
        "headingTrue": {"value": 1.5707963267948966, "$source": "nmea.HE",
                        "timestamp": "2025-06-01T12:00:00.000Z",
                        "values": {"nmea.HE": {"value": 1.5707963267948966}}},
        "speedThroughWater": {"meta": {"units": "m/s"}}
      },
      "design": {"length": {"value": {"overall": 12}}, "beam": {"value": 4}}
    },
    "urn:mrn:imo:mmsi:351759000": {
      "mmsi": "351759000", "name": "EVER DIADEM",
      "communication": {"callsignVhf": "3FOF8"},
      "design": {"length": {"value": {"overall": 295}}, "beam": {"value": 32},
                 "aisShipType": {"value": {"id": 70, "name": "Cargo ship"}}},
      "sensors": {"ais": {"fromBow": {"value": 225}, "fromCenter": {"value": -15},
                          "class": {"value": "A"}}},
      "navigation": {"speedOverGround": {"value": 6.3276682696759625}}
    }
  },
  "atons": {"urn:mrn:imo:mmsi:992351234": {"name": "BUOY"}},
  "sources": {"gps": {"label": "gps"}}
})";

TEST(SignalKModel, OneObservationPerVessel) {
    Parser p;
    const Outcome o = p.parse_full_model(full_model);
    EXPECT_TRUE(o.rejects.empty()) << testing::PrintToString(reasons(o));
    EXPECT_EQ(p.self(), self_mmsi);
    ASSERT_EQ(o.observations.size(), 2U);
    const Observation* own = nullptr;
    const Observation* other = nullptr;
    for (const Observation& ob : o.observations) {
        (ob.identity == Identity::own_ship ? own : other) = &ob;
        EXPECT_EQ(ob.sentence, "model");
        EXPECT_EQ(ob.talker, "SK");
    }
    ASSERT_NE(own, nullptr);
    ASSERT_NE(other, nullptr);
    EXPECT_EQ(own->mmsi, 211457160U);
    EXPECT_EQ(own->name, "Wakey");
    EXPECT_DOUBLE_EQ(*own->lat_deg, 53.54);
    EXPECT_NEAR(*own->heading_true_deg, 90.0, 1e-9);
    EXPECT_FALSE(own->stw_kn.has_value()) << "a leaf with meta alone";
    EXPECT_EQ(*own->to_bow_m, 6.0);
    EXPECT_EQ(*own->to_port_m, 2.0);
    EXPECT_EQ(other->mmsi, 351759000U);
    EXPECT_EQ(other->callsign, "3FOF8");
    EXPECT_EQ(other->ship_type, 70U);
    EXPECT_EQ(*other->to_bow_m, 225.0);
    EXPECT_EQ(*other->to_stern_m, 70.0);
    EXPECT_EQ(*other->to_port_m, 1.0);
    EXPECT_EQ(*other->to_starboard_m, 31.0);
}

TEST(SignalKModel, TheVesselsObjectAlone) {
    // GET /signalk/v1/api/vessels
    const nlohmann::json doc = nlohmann::json::parse(full_model);
    Parser p;
    p.set_self(std::string{self_mmsi});
    const Outcome o = p.parse_full_model(doc["vessels"].dump());
    EXPECT_TRUE(o.rejects.empty());
    EXPECT_EQ(o.observations.size(), 2U);
}

TEST(SignalKModel, Rejects) {
    Limits small;
    small.max_vessels = 2;
    const RejectCase cases[] = {
        {"not JSON", "{", {"bad_json"}, 0},
        {"an array", "[]", {"bad_delta"}, 0},
        {"vessels not an object", R"({"self":"vessels.x","vessels":[]})", {"bad_delta"}, 0},
        {"a vessel not an object",
         R"({"vessels":{"urn:mrn:imo:mmsi:351759000":5}})",
         {"bad_delta"},
         0},
        {"a leaf not an object",
         R"({"vessels":{"urn:mrn:imo:mmsi:351759000":{"navigation":{"headingTrue":1}}}})",
         {"bad_delta"},
         0},
        {"three vessels, two allowed",
         R"({"vessels":{"urn:mrn:imo:mmsi:351759001":{"name":"A"},)"
         R"("urn:mrn:imo:mmsi:351759002":{"name":"B"},"urn:mrn:imo:mmsi:351759003":{"name":"C"}}})",
         {"bad_delta"},
         2},
        {"a model without vessels", R"({"version":"1.0.0","self":"vessels.x"})", {}, 0},
    };
    for (const RejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        Parser p{small};
        const Outcome o = p.parse_full_model(c.text);
        EXPECT_EQ(reasons(o), c.rejects);
        EXPECT_EQ(o.observations.size(), c.observations);
    }
    Parser p;
    std::string big(Limits{}.max_document_bytes + 1, ' ');
    EXPECT_EQ(reasons(p.parse_full_model(big)), std::vector<std::string>{"too_long"});
}

TEST(SignalKModel, BareSelfGetsItsPrefix) {
    // The specification's older full models give "self" as the bare id.
    Parser p;
    const Outcome o = p.parse_full_model(R"({"version":"1.0.0","self":"urn:mrn:imo:mmsi:211457160",
        "vessels":{"urn:mrn:imo:mmsi:211457160":{"navigation":{"headingTrue":{"value":0}}}}})");
    EXPECT_EQ(p.self(), self_mmsi);
    ASSERT_EQ(o.observations.size(), 1U);
    EXPECT_EQ(o.observations[0].identity, Identity::own_ship);
}

// --- The subscription ----------------------------------------------------------------------

TEST(SignalKSubscription, EveryPathInstantOnAllVessels) {
    const nlohmann::json msg = nlohmann::json::parse(subscribe_message());
    EXPECT_EQ(msg["context"], "vessels.*");
    const auto paths = subscribed_paths();
    ASSERT_EQ(msg["subscribe"].size(), paths.size());
    for (std::size_t i = 0; i < paths.size(); ++i) {
        EXPECT_EQ(msg["subscribe"][i]["path"], paths[i]);
        EXPECT_EQ(msg["subscribe"][i]["policy"], "instant");
        EXPECT_FALSE(msg["subscribe"][i].contains("minPeriod"));
    }
}

TEST(SignalKSubscription, EverySubscribedPathIsRead) {
    // A value of the right shape for each: each is used (an observation, or a hull part
    // remembered), none ignored.
    for (const std::string_view path : subscribed_paths()) {
        SCOPED_TRACE(std::string{path});
        std::string v = "0.5";
        if (path.empty()) v = R"({"name":"X"})";
        if (path == "navigation.position") v = R"({"latitude":1,"longitude":2})";
        if (path == "design.length") v = R"({"overall":10})";
        if (path == "design.draft") v = R"({"current":1})";
        if (path == "design.aisShipType") v = R"({"id":70})";
        if (path == "communication.callsignVhf") v = R"("ABCD")";
        Parser p;
        // Length and beam first, so that each hull part makes the four distances.
        (void)p.parse_message(delta("", R"([{"path":"design.length","value":{"overall":20}},)"
                                        R"({"path":"design.beam","value":4}])"));
        const Outcome o = p.parse_message(delta("", value(path, v)));
        EXPECT_TRUE(o.rejects.empty());
        EXPECT_EQ(o.observations.size(), 1U);
    }
}

}  // namespace
}  // namespace wake::codec::signalk
