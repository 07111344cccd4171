// Fleet tracking: identity, merging by source priority, impossible values rejected by reason,
// sizes and antenna offsets from AIS, the known-vessel table, and the bound on vessels.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "track/tracker.hpp"

namespace wake::track {
namespace {

using codec::Identity;
using codec::Observation;

struct Rig {
    std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 1};
    Tracker tracker{fleet, model::Geodetic{51.95, 4.05, 0.0}, TrackerConfig{}};
    SourceInfo gps{"udp://127.0.0.1:10110", 10, "own"};
    SourceInfo backup{"udp://127.0.0.1:10111", 1, "own"};
};

Observation own() {
    Observation o;
    o.identity = Identity::own_ship;
    return o;
}

Observation ais(std::uint32_t mmsi) {
    Observation o;
    o.identity = Identity::mmsi;
    o.mmsi = mmsi;
    return o;
}

TEST(Tracker, KeysOwnShipBySourceAndAisByMmsi) {
    Rig r;
    Observation h = own();
    h.heading_true_deg = 10.0;
    EXPECT_FALSE(r.tracker.ingest(h, r.gps, 0.0));
    Observation tagged = own();
    tagged.tag_source = "GP0001";
    tagged.heading_true_deg = 20.0;
    EXPECT_FALSE(r.tracker.ingest(tagged, r.gps, 0.0));
    Observation a = ais(244123000);
    a.lat_deg = 51.95;
    a.lon_deg = 4.05;
    EXPECT_FALSE(r.tracker.ingest(a, r.gps, 0.0));
    EXPECT_NE(r.tracker.find("own"), nullptr);
    EXPECT_NE(r.tracker.find("own/GP0001"), nullptr);
    EXPECT_NE(r.tracker.find("244123000"), nullptr);
    EXPECT_EQ(r.fleet.vessels().size(), 3U);
}

struct RejectCase {
    const char* legend;
    Observation obs;
    RejectReason expected;
};

TEST(Tracker, RejectsImpossibleValuesByReason) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const auto with = [](auto set) {
        Observation o = own();
        set(o);
        return o;
    };
    const RejectCase cases[] = {
        {"NaN heading", with([&](Observation& o) { o.heading_true_deg = nan; }),
         RejectReason::non_finite},
        {"infinite latitude", with([&](Observation& o) {
             o.lat_deg = inf;
             o.lon_deg = 0.0;
         }),
         RejectReason::non_finite},
        {"negative SOG", with([](Observation& o) { o.sog_kn = -0.1; }),
         RejectReason::speed_out_of_range},
        {"STW over 80 kn", with([](Observation& o) { o.stw_kn = 80.5; }),
         RejectReason::speed_out_of_range},
        {"heading 360", with([](Observation& o) { o.heading_true_deg = 360.0; }),
         RejectReason::heading_out_of_range},
        {"COG negative", with([](Observation& o) { o.cog_true_deg = -1.0; }),
         RejectReason::heading_out_of_range},
        {"latitude 91", with([](Observation& o) {
             o.lat_deg = 91.0;
             o.lon_deg = 0.0;
         }),
         RejectReason::position_off_globe},
        {"longitude -181", with([](Observation& o) {
             o.lat_deg = 0.0;
             o.lon_deg = -181.0;
         }),
         RejectReason::position_off_globe},
        {"latitude without longitude", with([](Observation& o) { o.lat_deg = 10.0; }),
         RejectReason::position_off_globe},
        {"ROT 1000°/min", with([](Observation& o) { o.rot_deg_per_min = 1000.0; }),
         RejectReason::rot_out_of_range},
        {"negative dimension", with([](Observation& o) { o.to_bow_m = -3.0; }),
         RejectReason::size_out_of_range},
        {"AIS MMSI 0", ais(0), RejectReason::no_identity},
    };
    Rig r;
    for (const RejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto got = r.tracker.ingest(c.obs, r.gps, 0.0);
        ASSERT_TRUE(got.has_value());
        EXPECT_EQ(*got, c.expected);
    }
    std::uint64_t total = 0;
    for (const auto n : r.tracker.rejects()) total += n;
    EXPECT_EQ(total, std::size(cases));
    EXPECT_EQ(r.tracker.rejects()[static_cast<std::size_t>(RejectReason::non_finite)], 2U);
    EXPECT_TRUE(r.tracker.size() == 0) << "a rejected observation created a vessel";
}

// Each case above carried one field, so nothing was left of it. Beside a fix, an impossible
// value costs only itself: the fix and the other fields are merged, the field counted.
TEST(Tracker, AnImpossibleFieldBesideAFixDropsItselfAndIsCounted) {
    using codec::DroppedField;
    struct Case {
        const char* legend;
        void (*set)(Observation&);
        DroppedField dropped;
    };
    const Case cases[] = {
        {"SOG 120 kn", [](Observation& o) { o.sog_kn = 120.0; }, DroppedField::sog},
        {"STW negative", [](Observation& o) { o.stw_kn = -2.0; }, DroppedField::stw},
        {"heading 400", [](Observation& o) { o.heading_true_deg = 400.0; },
         DroppedField::heading_true},
        {"COG NaN", [](Observation& o) { o.cog_true_deg = std::nan(""); }, DroppedField::cog},
        {"ROT 1000°/min", [](Observation& o) { o.rot_deg_per_min = 1000.0; },
         DroppedField::rate_of_turn},
        {"bow 5000 m",
         [](Observation& o) {
             o.to_bow_m = 5000.0;
             o.to_stern_m = 20.0;
             o.to_port_m = 5.0;
             o.to_starboard_m = 5.0;
         },
         DroppedField::dimensions},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Rig r;
        Observation o = ais(244000010);
        o.lat_deg = 51.95;
        o.lon_deg = 4.05;
        o.heading_true_deg = 90.0;
        o.sog_kn = 10.0;
        c.set(o);
        EXPECT_FALSE(r.tracker.ingest(o, r.gps, 0.0).has_value());
        const model::Vessel& v = r.fleet.find("244000010")->vessel();
        EXPECT_TRUE(v.has_position());
        EXPECT_EQ(r.tracker.field_drops()[static_cast<std::size_t>(c.dropped)], 1U);
        std::uint64_t rejected = 0;
        for (const auto n : r.tracker.rejects()) rejected += n;
        EXPECT_EQ(rejected, 0U);
        if (c.dropped != DroppedField::heading_true) {
            EXPECT_NEAR(
                Tracker::true_heading_deg(*r.tracker.find("244000010"), v.pose().heading_rad), 90.0,
                1e-9);
        }
    }
    // A position off the globe beside a heading: the heading is kept, no position invented.
    Rig r;
    Observation o = ais(244000011);
    o.lat_deg = 91.0;
    o.lon_deg = 4.05;
    o.heading_true_deg = 45.0;
    EXPECT_FALSE(r.tracker.ingest(o, r.gps, 0.0).has_value());
    EXPECT_FALSE(r.fleet.find("244000011")->vessel().has_position());
    EXPECT_TRUE(r.fleet.find("244000011")->vessel().has_heading());
    EXPECT_EQ(r.tracker.field_drops()[static_cast<std::size_t>(DroppedField::position)], 1U);
}

TEST(Tracker, HigherPriorityWinsLowerTakesOverAfterTheHold) {
    Rig r;
    Observation a = own();
    a.heading_true_deg = 90.0;
    r.tracker.ingest(a, r.gps, 0.0);
    Observation b = own();
    b.heading_true_deg = 45.0;
    r.tracker.ingest(b, r.backup, 1.0);  // within the 5 s hold: ignored
    const auto heading = [&] {
        return r.fleet.find("own")->vessel().pose().heading_rad / model::deg_to_rad;
    };
    EXPECT_NEAR(heading(), 90.0, 1e-9);
    r.tracker.ingest(b, r.backup, 6.5);  // the GPS has been silent 6.5 s
    EXPECT_NEAR(heading(), 45.0, 1e-9);
    r.tracker.ingest(a, r.gps, 7.0);  // and it takes the field back at once
    EXPECT_NEAR(heading(), 90.0, 1e-9);
}

TEST(Tracker, SpeedThroughWaterOutranksSpeedOverGround) {
    Rig r;
    Observation sog = own();
    sog.sog_kn = 10.0;
    r.tracker.ingest(sog, r.gps, 0.0);
    const auto speed_kn = [&] {
        return r.fleet.find("own")->vessel().speed_mps() / model::knot_mps;
    };
    EXPECT_NEAR(speed_kn(), 10.0, 1e-9);
    Observation stw = own();
    stw.stw_kn = 9.0;
    r.tracker.ingest(stw, r.gps, 1.0);
    r.tracker.ingest(sog, r.gps, 2.0);
    EXPECT_NEAR(speed_kn(), 9.0, 1e-9) << "SOG replaced a fresh STW";
    r.tracker.ingest(sog, r.gps, 10.0);
    EXPECT_NEAR(speed_kn(), 10.0, 1e-9) << "SOG did not stand in once STW fell silent";
}

TEST(Tracker, HeadingFromMagneticWithVariationAndFromCogUntilAHeadingIsHeard) {
    Rig r;
    Observation cog = own();
    cog.cog_true_deg = 100.0;
    r.tracker.ingest(cog, r.gps, 0.0);
    const auto heading = [&] {
        return r.fleet.find("own")->vessel().pose().heading_rad / model::deg_to_rad;
    };
    EXPECT_NEAR(heading(), 100.0, 1e-9);
    Observation hdg = own();
    hdg.heading_magnetic_deg = 355.0;
    hdg.magnetic_variation_deg = 10.0;  // east
    r.tracker.ingest(hdg, r.gps, 1.0);
    EXPECT_NEAR(heading(), 5.0, 1e-9);
    r.tracker.ingest(cog, r.gps, 2.0);
    EXPECT_NEAR(heading(), 5.0, 1e-9) << "COG overrode a real heading";
}

TEST(Tracker, AisDimensionsGiveSizeAndPutTheHullCentreOffTheAntenna) {
    Rig r;
    Observation st = ais(244000001);
    st.name = "LONG SHIP";
    st.ship_type = 70;
    st.to_bow_m = 150.0;  // antenna 50 m aft of the centre of a 200 m hull
    st.to_stern_m = 50.0;
    st.to_port_m = 10.0;  // and 6 m to port of the centre line of a 32 m beam
    st.to_starboard_m = 22.0;
    r.tracker.ingest(st, r.gps, 0.0);
    Observation pos = ais(244000001);
    pos.lat_deg = 51.95;
    pos.lon_deg = 4.05;  // the origin
    pos.heading_true_deg = 0.0;
    r.tracker.ingest(pos, r.gps, 0.5);
    const model::Vessel& v = r.fleet.find("244000001")->vessel();
    EXPECT_DOUBLE_EQ(v.hull().length_m, 200.0);
    EXPECT_DOUBLE_EQ(v.hull().beam_m, 32.0);
    EXPECT_EQ(v.vessel_class().name, "container");
    // Heading north: the centre is 50 m north of the antenna and 6 m east of it.
    EXPECT_NEAR(v.pose().north_m, 50.0, 1e-6);
    EXPECT_NEAR(v.pose().east_m, 6.0, 1e-6);
    EXPECT_EQ(r.tracker.find("244000001")->name, "LONG SHIP");
}

TEST(Tracker, StaticDataAfterTheFixMovesTheHullCentreAtOnce) {
    // The other order: a position first, its type 5 later (and no position after it). The
    // centre must not wait at the antenna for the next fix.
    Rig r;
    Observation pos = ais(244000001);
    pos.lat_deg = 51.95;
    pos.lon_deg = 4.05;  // the origin
    pos.heading_true_deg = 0.0;
    r.tracker.ingest(pos, r.gps, 0.0);
    Observation st = ais(244000001);
    st.to_bow_m = 150.0;
    st.to_stern_m = 50.0;
    st.to_port_m = 10.0;
    st.to_starboard_m = 22.0;
    r.tracker.ingest(st, r.gps, 0.5);
    const model::Vessel& v = r.fleet.find("244000001")->vessel();
    EXPECT_NEAR(v.pose().north_m, 50.0, 1e-6);
    EXPECT_NEAR(v.pose().east_m, 6.0, 1e-6);
    // A second report of the same dimensions changes nothing.
    r.tracker.ingest(st, r.gps, 1.0);
    EXPECT_NEAR(v.pose().north_m, 50.0, 1e-6);
    EXPECT_NEAR(v.pose().east_m, 6.0, 1e-6);
    const GeoPose g = r.tracker.geodetic(*r.tracker.find("244000001"), v.pose());
    EXPECT_GT(g.lat_deg, 51.95) << "the hull centre's lat/lon, 50 m north of the antenna";
}

// An AIS vessel whose static data puts the antenna 19 m from the bow and 5 m from starboard
// of a 20 m × 18 m hull (9 m aft of the centre and 4 m to starboard of it: 9.8 m off), but
// whose reports say
// heading and course "not available": there is no direction to apply the offset in, so the
// reported place stands (position_is_antenna) until a heading or course is heard, in whatever
// order the three messages come.
TEST(TrackerAntenna, NoHeadingNoCourseKeepsTheReportedPositionUntilOneIsHeard) {
    Observation st = ais(244000002);
    st.to_bow_m = 19.0;
    st.to_stern_m = 1.0;
    st.to_port_m = 13.0;
    st.to_starboard_m = 5.0;
    Observation pos = ais(244000002);
    pos.lat_deg = 51.95;
    pos.lon_deg = 4.05;  // the origin
    pos.sog_kn = 6.0;    // moving, but which way?
    Observation heading = ais(244000002);
    heading.heading_true_deg = 90.0;  // east: the centre is 9 m east and 4 m north of it
    Observation course = ais(244000002);
    course.cog_true_deg = 90.0;
    struct Case {
        const char* legend;
        std::vector<const Observation*> order;
        bool heard_direction;  // the last one gave a heading or course
    };
    const Case cases[] = {
        {"static, fix", {&st, &pos}, false},
        {"fix, static", {&pos, &st}, false},
        {"static, fix, heading", {&st, &pos, &heading}, true},
        {"fix, static, heading", {&pos, &st, &heading}, true},
        {"fix, heading, static", {&pos, &heading, &st}, true},
        {"heading, fix, static", {&heading, &pos, &st}, true},
        {"static, heading, fix", {&st, &heading, &pos}, true},
        {"static, fix, course", {&st, &pos, &course}, true},
        {"fix, static, course", {&pos, &st, &course}, true},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Rig r;
        double t = 0.0;
        for (const Observation* o : c.order) {
            ASSERT_FALSE(r.tracker.ingest(*o, r.gps, t).has_value());
            r.fleet.tick();
            t = r.fleet.time_s();
        }
        // Many ticks later: a vessel with no direction is not dead-reckoned either.
        for (int k = 0; k < 60; ++k) r.fleet.tick();
        const TrackedVessel& tv = *r.tracker.find("244000002");
        const model::Vessel& v = r.fleet.find("244000002")->vessel();
        EXPECT_EQ(tv.position_is_antenna, !c.heard_direction);
        if (!c.heard_direction) {
            EXPECT_FALSE(v.has_heading());
            EXPECT_NEAR(v.pose().east_m, 0.0, 1e-9);
            EXPECT_NEAR(v.pose().north_m, 0.0, 1e-9);
            const GeoPose g = r.tracker.geodetic(tv, v.pose());
            EXPECT_DOUBLE_EQ(g.lat_deg, 51.95) << "streamed where it reported";
            EXPECT_DOUBLE_EQ(g.lon_deg, 4.05);
        } else {
            // Heading east at 6 kn for the ticks since the direction was heard, from 9 m east
            // and 4 m north of the antenna.
            EXPECT_NEAR(v.pose().north_m, 4.0, 1e-6);
            EXPECT_GT(v.pose().east_m, 9.0);
            EXPECT_LT(v.pose().east_m, 9.0 + 6.0 * model::knot_mps * r.fleet.time_s());
        }
    }
}

TEST(TrackerAntenna, TheOffsetIsAppliedExactlyOnceWhenTheCourseComesAfter) {
    Rig r;
    Observation st = ais(244000003);
    st.to_bow_m = 19.0;
    st.to_stern_m = 1.0;
    st.to_port_m = 13.0;
    st.to_starboard_m = 5.0;
    Observation pos = ais(244000003);
    pos.lat_deg = 51.95;
    pos.lon_deg = 4.05;
    r.tracker.ingest(pos, r.gps, 0.0);
    r.tracker.ingest(st, r.gps, 0.1);
    Observation course = ais(244000003);
    course.cog_true_deg = 0.0;  // north: the centre 9 m north and 4 m west of the antenna
    r.tracker.ingest(course, r.gps, 0.2);
    r.tracker.ingest(course, r.gps, 0.3);  // again: nothing moves twice
    const model::Vessel& v = r.fleet.find("244000003")->vessel();
    EXPECT_NEAR(v.pose().north_m, 9.0, 1e-9);
    EXPECT_NEAR(v.pose().east_m, -4.0, 1e-9);
    // The next fix, with its course, places the centre from the new antenna position.
    pos.lat_deg = 51.95 + 100.0 / 111250.0;
    pos.cog_true_deg = 0.0;
    r.tracker.ingest(pos, r.gps, 0.4);
    EXPECT_FALSE(r.tracker.find("244000003")->position_is_antenna);
    EXPECT_NEAR(v.pose().east_m, -4.0, 1e-3);
    EXPECT_NEAR(v.pose().north_m, 109.0, 0.5);
}

TEST(Tracker, KnownVesselTableGivesSizeAndClass) {
    Rig r;
    TrackerConfig cfg;
    cfg.known.push_back({"", 0, "SMIT HUNTER", 32.0, 11.0, "tug"});
    cfg.known.push_back({"", 244999000, "", 140.0, 22.0, "ferry"});
    r.tracker.reconfigure(cfg);
    Observation byname = ais(244000002);
    byname.name = "SMIT HUNTER";
    r.tracker.ingest(byname, r.gps, 0.0);
    Observation bymmsi = ais(244999000);
    bymmsi.sog_kn = 5.0;
    r.tracker.ingest(bymmsi, r.gps, 0.0);
    EXPECT_EQ(r.fleet.find("244000002")->vessel().vessel_class().name, "tug");
    EXPECT_DOUBLE_EQ(r.fleet.find("244000002")->vessel().hull().length_m, 32.0);
    EXPECT_EQ(r.fleet.find("244999000")->vessel().vessel_class().name, "ferry");
    EXPECT_DOUBLE_EQ(r.fleet.find("244999000")->vessel().hull().beam_m, 22.0);
    // Bridge Command sends no static data: the own ship keeps the default class and size.
    Observation o = own();
    o.sog_kn = 3.0;
    r.tracker.ingest(o, r.gps, 0.0);
    EXPECT_EQ(r.fleet.find("own")->vessel().vessel_class().name, "default");
}

TEST(Tracker, AFloodOfNewcomersEvictsTheStalestAndStaysBounded) {
    Rig r;
    TrackerConfig cfg;
    cfg.max_vessels = 64;
    r.tracker.reconfigure(cfg);
    Observation keep = ais(111111111);
    keep.sog_kn = 10.0;
    for (std::uint32_t i = 0; i < 1000; ++i) {
        Observation o = ais(200000000 + i);
        o.lat_deg = 51.9;
        o.lon_deg = 4.0;
        r.tracker.ingest(o, r.gps, static_cast<double>(i));
        r.tracker.ingest(keep, r.gps, static_cast<double>(i));  // heard from all along
        ASSERT_LE(r.tracker.size(), 64U);
        ASSERT_LE(r.fleet.vessels().size(), 64U);
    }
    EXPECT_NE(r.tracker.find("111111111"), nullptr) << "a live vessel was evicted";
    EXPECT_NE(r.tracker.find("200000999"), nullptr);
    EXPECT_EQ(r.tracker.find("200000000"), nullptr);
    EXPECT_EQ(r.tracker.evictions(), 1000U + 1U - 64U);
}

// What the daemon copies into each tick's FleetState only when it changed: a vessel's labels
// revision moves with its name and sources, and with nothing else, and no two vessels share one.
TEST(Tracker, ALabelsRevisionMovesWithTheNameAndSourcesOnly) {
    Rig r;
    Observation a = ais(244000001);
    a.lat_deg = 51.95;
    a.lon_deg = 4.05;
    ASSERT_FALSE(r.tracker.ingest(a, r.gps, 0.0));
    ASSERT_FALSE(r.tracker.ingest(ais(244000002), r.gps, 0.0));
    const TrackedVessel* t = r.tracker.find("244000001");
    const TrackedVessel* other = r.tracker.find("244000002");
    ASSERT_NE(t, nullptr);
    ASSERT_NE(other, nullptr);
    const std::uint64_t first = t->labels_revision;
    EXPECT_NE(first, 0U);
    EXPECT_NE(first, other->labels_revision);
    a.sog_kn = 7.0;
    a.heading_true_deg = 30.0;
    ASSERT_FALSE(r.tracker.ingest(a, r.gps, 1.0));  // a position report: same labels
    EXPECT_EQ(t->labels_revision, first);
    Observation named = ais(244000001);
    named.name = "NORDIC STAR";
    ASSERT_FALSE(r.tracker.ingest(named, r.gps, 2.0));
    const std::uint64_t after_name = t->labels_revision;
    EXPECT_NE(after_name, first);
    EXPECT_EQ(t->name, "NORDIC STAR");
    ASSERT_FALSE(r.tracker.ingest(named, r.gps, 3.0));  // the same name again
    EXPECT_EQ(t->labels_revision, after_name);
    ASSERT_FALSE(r.tracker.ingest(a, r.backup, 4.0));  // a second source
    EXPECT_NE(t->labels_revision, after_name);
    EXPECT_EQ(t->sources.size(), 2U);
    EXPECT_NE(t->labels_revision, other->labels_revision);
}

TEST(Tracker, ForgetsVesselsTheModelDropped) {
    Rig r;
    Observation o = ais(244000003);
    o.sog_kn = 4.0;
    r.tracker.ingest(o, r.gps, 0.0);
    const double remove_after = r.classes.front().remove_after_s;
    while (r.fleet.time_s() <= remove_after + 0.1) r.fleet.tick();
    r.tracker.prune();
    EXPECT_EQ(r.tracker.find("244000003"), nullptr);
}

}  // namespace
}  // namespace wake::track

namespace wake::track {
namespace {

TEST(Tracker, TheFirstPositionHeardBecomesTheOriginWhenNoneIsConfigured) {
    std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 1};
    Tracker tracker{fleet, std::nullopt, TrackerConfig{}};
    EXPECT_EQ(tracker.frame(), nullptr);
    Observation o;
    o.lat_deg = 50.0;
    o.lon_deg = -1.0;
    o.heading_true_deg = 0.0;
    tracker.ingest(o, SourceInfo{"udp://x", 0, "own"}, 0.0);
    ASSERT_NE(tracker.frame(), nullptr);
    EXPECT_DOUBLE_EQ(tracker.frame()->origin().lat_deg, 50.0);
    EXPECT_NEAR(fleet.find("own")->vessel().pose().east_m, 0.0, 1e-9);
}

}  // namespace
}  // namespace wake::track

#include <GeographicLib/Geodesic.hpp>

namespace wake::track {
namespace {

// The geodetic side of the tracker: fixes far from the origin, headings turned by the meridian
// convergence, what is unknown kept unknown, and who is never evicted.

struct FarCase {
    const char* legend;
    double lat_deg, lon_deg;
};

TEST(TrackerGeodetic, AFixComesBackExactlyHoweverFarFromTheOrigin) {
    // The tangent plane dropped its up component, so the round trip through it was off by
    // about d³/2R²: 1.9 m at 53 km, 4.2 m at 70 km, 3.8 km at 680 km.
    const FarCase cases[] = {
        {"at the origin", 51.95, 4.05},
        {"53 km east", 51.95, 4.82},
        {"70 km north-east", 52.40, 4.78},
        {"680 km south-west", 47.5, -3.2},
        {"the other side of the world (a worldwide AIS feed)", -33.86, 151.21},
        {"near the pole", 89.5, 60.0},
    };
    for (const FarCase& c : cases) {
        SCOPED_TRACE(c.legend);
        Rig r;
        Observation o = ais(244000001);
        o.lat_deg = c.lat_deg;
        o.lon_deg = c.lon_deg;
        o.heading_true_deg = 30.0;
        ASSERT_FALSE(r.tracker.ingest(o, r.gps, 0.0));
        const TrackedVessel* t = r.tracker.find("244000001");
        ASSERT_NE(t, nullptr);
        const model::Vessel& v = r.fleet.find("244000001")->vessel();
        const GeoPose g = r.tracker.geodetic(*t, v.pose());
        EXPECT_NEAR(g.lat_deg, c.lat_deg, 1e-9);
        EXPECT_NEAR(g.lon_deg, c.lon_deg, 1e-9);
        EXPECT_NEAR(g.heading_true_deg, 30.0, 1e-9) << "the true heading, not the plane's";
    }
}

TEST(TrackerGeodetic, HeadingsTurnWithTheMeridianConvergence) {
    // 680 km from the origin's meridian true north is several degrees off the plane's north: a
    // wake drawn along the raw true heading would be turned by as much.
    Rig r;
    Observation o = ais(244000002);
    o.lat_deg = 51.95;
    o.lon_deg = 14.0;  // 680 km east of the origin at 4.05 E
    o.heading_true_deg = 0.0;
    r.tracker.ingest(o, r.gps, 0.0);
    const model::Vessel& v = r.fleet.find("244000002")->vessel();
    // A point a kilometre due north of the fix, placed in the plane, lies along the model's
    // heading.
    const model::Enu here = r.tracker.frame()->to_enu({51.95, 14.0, 0.0});
    const model::Enu north = r.tracker.frame()->to_enu({51.95 + 1000.0 / 111'250.0, 14.0, 0.0});
    const double bearing = std::atan2(north.east_m - here.east_m, north.north_m - here.north_m);
    // To 1e-4 rad: the kilometre chord and the plane bend the finite difference that much.
    EXPECT_NEAR(model::wrap_two_pi(v.pose().heading_rad), model::wrap_two_pi(bearing), 1e-4);
    EXPECT_GT(std::abs(bearing), 4.0 * model::deg_to_rad) << "the case must be far enough out";
}

TEST(TrackerGeodetic, DeadReckoningMovesTheFixAlongTheGeodesic) {
    Rig r;
    Observation o = ais(244000003);
    o.lat_deg = 47.5;  // 680 km out
    o.lon_deg = -3.2;
    o.heading_true_deg = 45.0;
    o.stw_kn = 12.0;
    r.tracker.ingest(o, r.gps, 0.0);
    for (int i = 0; i < 300; ++i) r.fleet.tick();  // 5 s: 30.9 m at 12 kn
    const model::Vessel& v = r.fleet.find("244000003")->vessel();
    const GeoPose g = r.tracker.geodetic(*r.tracker.find("244000003"), v.pose());
    double lat = 0.0;
    double lon = 0.0;
    GeographicLib::Geodesic::WGS84().Direct(47.5, -3.2, 45.0, 12.0 * model::knot_mps * 5.0, lat,
                                            lon);
    const double dn = (g.lat_deg - lat) * 111'200.0;
    const double de = (g.lon_deg - lon) * 111'200.0 * std::cos(47.5 * model::deg_to_rad);
    EXPECT_LT(std::hypot(de, dn), 0.01) << "within a centimetre of the geodesic";
    EXPECT_NEAR(g.heading_true_deg, 45.0, 1e-6);
}

TEST(TrackerGeodetic, BeyondTheWorldRadiusAVesselIsTrackedButMakesNoWake) {
    Rig r;
    TrackerConfig cfg;
    cfg.world_radius_m = 100'000.0;
    r.tracker.reconfigure(cfg);
    for (const auto& [mmsi, lon] : {std::pair{244000004U, 4.5}, std::pair{244000005U, 6.0}}) {
        Observation o = ais(mmsi);
        o.lat_deg = 51.95;
        o.lon_deg = lon;  // 31 km and 134 km east
        o.heading_true_deg = 90.0;
        o.sog_kn = 15.0;
        r.tracker.ingest(o, r.gps, 0.0);
    }
    r.fleet.tick();
    EXPECT_TRUE(r.fleet.find("244000004")->vessel().emitting(r.fleet.time_s()));
    const model::WakeVessel* far = r.fleet.find("244000005");
    ASSERT_NE(far, nullptr) << "still tracked";
    EXPECT_FALSE(far->vessel().emitting(r.fleet.time_s()));
    EXPECT_EQ(far->live_particles(), 0U);
    EXPECT_EQ(r.tracker.beyond_radius(), 1U);
}

TEST(TrackerPresence, StaticDataAloneGivesNoPositionAndNoWake) {
    // ais-raw-messages.log: an MMSI heard only through type 5 was streamed at the world origin
    // with heading 0, often on top of the own ship.
    Rig r;
    Observation s = ais(244000006);
    s.name = "PASSENGER 107";
    s.ship_type = 60;
    s.to_bow_m = 80.0;
    s.to_stern_m = 27.0;
    s.to_port_m = 8.0;
    s.to_starboard_m = 8.0;
    ASSERT_FALSE(r.tracker.ingest(s, r.gps, 0.0));
    for (int i = 0; i < 10; ++i) r.fleet.tick();
    const model::WakeVessel* v = r.fleet.find("244000006");
    ASSERT_NE(v, nullptr);
    EXPECT_FALSE(v->vessel().has_position());
    EXPECT_FALSE(v->vessel().has_heading());
    EXPECT_FALSE(v->vessel().emitting(r.fleet.time_s()));
    EXPECT_EQ(v->live_particles(), 0U);
    EXPECT_FALSE(r.tracker.find("244000006")->has_position);
}

TEST(TrackerPresence, NoWakeFromAnUnknownHeadingAndCourseStandsInForIt) {
    Rig r;
    Observation p = own();
    p.lat_deg = 51.95;
    p.lon_deg = 4.05;
    p.stw_kn = 12.0;  // fast enough for a wake, but which way?
    r.tracker.ingest(p, r.gps, 0.0);
    r.fleet.tick();
    const model::Vessel& v = r.fleet.find("own")->vessel();
    EXPECT_TRUE(v.has_position());
    EXPECT_FALSE(v.has_heading());
    EXPECT_FALSE(v.emitting(r.fleet.time_s()));
    Observation cog = own();
    cog.cog_true_deg = 270.0;
    r.tracker.ingest(cog, r.gps, r.fleet.time_s());
    r.fleet.tick();
    EXPECT_TRUE(v.has_heading());
    EXPECT_TRUE(v.emitting(r.fleet.time_s()));
    EXPECT_NEAR(Tracker::true_heading_deg(*r.tracker.find("own"), v.pose().heading_rad), 270.0,
                1e-9);
}

TEST(TrackerEviction, AFloodNeverEvictsTheOwnShipOrAConfiguredVessel) {
    // A 20,000-MMSI AIS flood once evicted the own ship.
    Rig r;
    // Tracking is the subject, not particles: small stores keep 20,000 newcomers quick under
    // the sanitizers too.
    for (model::VesselClass& c : r.classes) {
        c.ship_wave.capacity = 16;
        c.bow.capacity = 16;
        c.stern.capacity = 16;
    }
    TrackerConfig cfg;
    cfg.max_vessels = 64;
    cfg.known.push_back({"", 244123000, "", 200.0, 32.0, "container"});
    r.tracker.reconfigure(cfg);
    Observation mine = own();
    mine.lat_deg = 51.95;
    mine.lon_deg = 4.05;
    r.tracker.ingest(mine, r.gps, 0.0);
    Observation known = ais(244123000);
    known.lat_deg = 51.96;
    known.lon_deg = 4.06;
    r.tracker.ingest(known, r.gps, 0.0);
    for (std::uint32_t i = 0; i < 20000; ++i) {
        Observation o = ais(300000000 + i);
        o.lat_deg = 51.9;
        o.lon_deg = 4.0;
        r.tracker.ingest(o, r.gps, 1.0 + i * 1e-3);
        ASSERT_LE(r.tracker.size(), 64U);
    }
    EXPECT_NE(r.tracker.find("own"), nullptr) << "the own ship was evicted";
    EXPECT_NE(r.tracker.find("244123000"), nullptr) << "a configured vessel was evicted";
    EXPECT_NE(r.tracker.find("300019999"), nullptr);
    EXPECT_EQ(r.tracker.evictions(), 20000U - 62U);
}

TEST(TrackerEviction, WhenEveryVesselIsPinnedANewcomerIsRefusedAndCounted) {
    Rig r;
    TrackerConfig cfg;
    cfg.max_vessels = 2;
    r.tracker.reconfigure(cfg);
    SourceInfo second{"udp://127.0.0.1:10112", 0, "own2"};
    Observation h = own();
    h.heading_true_deg = 5.0;
    r.tracker.ingest(h, r.gps, 0.0);
    r.tracker.ingest(h, second, 0.0);
    EXPECT_EQ(r.tracker.ingest(ais(244000007), r.gps, 1.0), RejectReason::fleet_full);
    EXPECT_EQ(r.tracker.rejects()[static_cast<std::size_t>(RejectReason::fleet_full)], 1U);
    EXPECT_EQ(r.tracker.size(), 2U);
}

TEST(TrackerKnown, TheOwnShipIsSizedByKeyAndItsSourcesClass) {
    // NMEA carries no size: the demo's 200 m container ship was drawn 100 × 16 m.
    Rig r;
    TrackerConfig cfg;
    cfg.known.push_back({"own", 0, "", 200.0, 32.0, "container"});
    r.tracker.reconfigure(cfg);
    Observation h = own();
    h.heading_true_deg = 90.0;
    r.tracker.ingest(h, r.gps, 0.0);
    const model::Vessel& v = r.fleet.find("own")->vessel();
    EXPECT_EQ(v.hull().length_m, 200.0);
    EXPECT_EQ(v.hull().beam_m, 32.0);
    EXPECT_EQ(v.vessel_class().name, "container");

    SourceInfo tugs{"udp://127.0.0.1:10113", 0, "tug-bridge", "tug"};
    r.tracker.ingest(h, tugs, 0.0);
    const model::Vessel& t = r.fleet.find("tug-bridge")->vessel();
    EXPECT_EQ(t.vessel_class().name, "tug") << "the source names its own ship's class";
    EXPECT_EQ(t.hull().length_m, t.vessel_class().default_length_m);
}

}  // namespace
}  // namespace wake::track
