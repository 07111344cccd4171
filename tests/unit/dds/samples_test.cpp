// DDS samples ↔ the stream's messages (src/dds/samples.hpp): presence flags become optional
// fields, births keep their bytes and gain ages when handed over late, and what a rogue writer
// could send is refused by reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dds/samples.hpp"
#include "wake/v1/ship_state.pb.h"
#include "wake/v1/stream.pb.h"
#include "wake/v1/wake.h"

namespace {

namespace msgs = wake_msgs::msg::dds_;
using wake::dds::SampleError;

msgs::FleetState_ good_fleet() {
    msgs::FleetState_ s;
    s.key("mmsi:244123000");
    s.step_s(1.0 / 60.0);
    s.mmsi(244123000);
    s.name("NORTHERN CONCORD");
    s.has_position(true);
    s.lat_deg(51.95);
    s.lon_deg(4.04);
    s.east_m(-500.0);
    s.north_m(60.0);
    s.has_heading(false);
    s.heading_deg(123.0);  // not known: must not be sent
    s.has_speed(true);
    s.speed_kn(18.0);
    s.length_m(200.0);
    s.beam_m(32.0);
    s.sources({"udp://127.0.0.1:10110"});
    return s;
}

TEST(DdsSamples, FleetStateKeepsPresence) {
    wake::v1::FleetState_Vessel v;
    ASSERT_EQ(wake::dds::to_vessel(good_fleet(), v), SampleError::none);
    EXPECT_EQ(v.key(), "mmsi:244123000");
    EXPECT_EQ(v.name(), "NORTHERN CONCORD");
    EXPECT_TRUE(v.has_lat_deg());
    EXPECT_DOUBLE_EQ(v.east_m(), -500.0);
    EXPECT_FALSE(v.has_heading_deg()) << "an unknown heading is not 123";
    EXPECT_TRUE(v.has_speed_kn());
    EXPECT_EQ(v.sources_size(), 1);
}

TEST(DdsSamples, RogueFleetStatesAreRefusedByReason) {
    struct Case {
        const char* legend;
        void (*spoil)(msgs::FleetState_&);
        SampleError error;
    };
    const Case cases[] = {
        {"no key", [](msgs::FleetState_& s) { s.key(""); }, SampleError::bad_key},
        {"a key past 256 bytes", [](msgs::FleetState_& s) { s.key(std::string(300, 'k')); },
         SampleError::bad_key},
        {"a name past 256 bytes", [](msgs::FleetState_& s) { s.name(std::string(257, 'n')); },
         SampleError::bad_text},
        {"65 sources", [](msgs::FleetState_& s) { s.sources(std::vector<std::string>(65, "x")); },
         SampleError::bad_text},
        {"NaN east",
         [](msgs::FleetState_& s) { s.east_m(std::numeric_limits<double>::quiet_NaN()); },
         SampleError::bad_number},
        {"infinite age",
         [](msgs::FleetState_& s) { s.age_s(std::numeric_limits<double>::infinity()); },
         SampleError::bad_number},
        {"a step of 0", [](msgs::FleetState_& s) { s.step_s(0.0); }, SampleError::bad_number},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        msgs::FleetState_ s = good_fleet();
        c.spoil(s);
        wake::v1::FleetState_Vessel v;
        EXPECT_EQ(wake::dds::to_vessel(s, v), c.error);
    }
}

wake::v1::BirthsFrame_VesselBirths some_births() {
    wake::v1::BirthsFrame_VesselBirths vb;
    vb.set_key("own");
    vb.set_encoding(wake::v1::BIRTH_ENCODING_QUANTIZED);
    vb.set_resolution_m(0.05F);
    vb.add_run_emitters(wake::v1::EMITTER_SHIP_WAVE);
    vb.add_run_emitters(wake::v1::EMITTER_STERN);
    vb.add_run_counts(3);
    vb.add_run_counts(2);
    vb.set_particles(std::string{"\x01\x02\x03\xff\x00", 5});
    return vb;
}

TEST(DdsSamples, BirthsKeepTheirBytesAndAgeWhenLate) {
    msgs::VesselBirths_ b;
    wake::dds::from_vessel_births(some_births(), b);
    b.key("own");
    wake::v1::BirthsFrame_VesselBirths back;
    ASSERT_EQ(wake::dds::to_vessel_births(b, 0, back), SampleError::none);
    EXPECT_EQ(back.key(), "own");
    EXPECT_EQ(back.particles(), some_births().particles());
    EXPECT_EQ(back.run_counts_size(), 2);
    EXPECT_EQ(back.run_emitters(1), wake::v1::EMITTER_STERN);
    EXPECT_EQ(back.run_ages_size(), 0) << "born at the frame's tick";
    EXPECT_FALSE(back.live_set());
    // Handed over three ticks late: every run was born three ticks before the frame.
    ASSERT_EQ(wake::dds::to_vessel_births(b, 3, back), SampleError::none);
    ASSERT_EQ(back.run_ages_size(), 2);
    EXPECT_EQ(back.run_ages(0), 3U);
    EXPECT_EQ(back.run_ages(1), 3U);
}

// An entry's pose replaces every field of the vessel that changes from tick to tick, presence
// included, and leaves its labels (key, MMSI, name, sources) alone.
TEST(DdsSamples, AnEntrysPoseIsWhereTheVesselWas) {
    wake::v1::FleetState_Vessel v;
    v.set_key("mmsi:244123000");
    v.set_mmsi(244123000);
    v.set_name("ALPHA");
    v.add_sources("udp://127.0.0.1:10110");
    v.set_lat_deg(1.0);
    v.set_lon_deg(2.0);
    v.set_east_m(3.0);
    v.set_north_m(4.0);
    v.set_heading_deg(10.0);
    v.set_speed_kn(5.0);
    msgs::VesselBirths_ e;
    e.key("mmsi:244123000");
    e.has_position(true);
    e.lat_deg(51.95);
    e.lon_deg(4.05);
    e.east_m(-12.5);
    e.north_m(40.25);
    e.has_heading(false);
    e.heading_deg(99.0);
    e.has_speed(true);
    e.speed_kn(11.5);
    e.length_m(120.0);
    e.beam_m(18.0);
    e.age_s(0.75);
    e.stale(true);
    e.emitting(true);
    e.position_is_antenna(true);
    wake::dds::pose_into(e, v);
    EXPECT_EQ(v.key(), "mmsi:244123000");
    EXPECT_EQ(v.mmsi(), 244123000U);
    EXPECT_EQ(v.name(), "ALPHA");
    ASSERT_EQ(v.sources_size(), 1);
    EXPECT_EQ(v.lat_deg(), 51.95);
    EXPECT_EQ(v.lon_deg(), 4.05);
    EXPECT_EQ(v.east_m(), -12.5);
    EXPECT_EQ(v.north_m(), 40.25);
    EXPECT_FALSE(v.has_heading_deg()) << "a heading no longer known is absent";
    EXPECT_EQ(v.speed_kn(), 11.5);
    EXPECT_EQ(v.length_m(), 120.0);
    EXPECT_EQ(v.beam_m(), 18.0);
    EXPECT_EQ(v.age_s(), 0.75);
    EXPECT_TRUE(v.stale());
    EXPECT_TRUE(v.emitting());
    EXPECT_TRUE(v.position_is_antenna());
    e.has_position(false);
    wake::dds::pose_into(e, v);
    EXPECT_FALSE(v.has_lat_deg());
    EXPECT_FALSE(v.has_east_m());
}

TEST(DdsSamples, LiveSetsAgeEveryRun) {
    wake::v1::BirthsFrame_VesselBirths vb = some_births();
    vb.add_run_ages(10);
    vb.add_run_ages(4);
    msgs::LiveSet_ l;
    wake::dds::from_vessel_births(vb, l);
    l.key("own");
    l.step_s(1.0 / 60.0);
    wake::v1::BirthsFrame_VesselBirths back;
    ASSERT_EQ(wake::dds::to_vessel_births(l, 5, back), SampleError::none);
    EXPECT_TRUE(back.live_set());
    ASSERT_EQ(back.run_ages_size(), 2);
    EXPECT_EQ(back.run_ages(0), 15U);
    EXPECT_EQ(back.run_ages(1), 9U);
}

TEST(DdsSamples, RogueBirthsAreRefusedByReason) {
    msgs::VesselBirths_ b;
    wake::dds::from_vessel_births(some_births(), b);
    b.key("own");
    wake::v1::BirthsFrame_VesselBirths out;
    msgs::VesselBirths_ spoilt = b;
    spoilt.key("");
    EXPECT_EQ(wake::dds::to_vessel_births(spoilt, 0, out), SampleError::bad_key);
    spoilt = b;
    spoilt.east_m(std::numeric_limits<double>::infinity());
    EXPECT_EQ(wake::dds::to_vessel_births(spoilt, 0, out), SampleError::bad_number);
    spoilt = b;
    spoilt.resolution_m(std::numeric_limits<float>::quiet_NaN());
    EXPECT_EQ(wake::dds::to_vessel_births(spoilt, 0, out), SampleError::bad_number);
    spoilt = b;
    spoilt.run_counts(std::vector<std::uint32_t>(wake::dds::max_runs + 1, 1));
    EXPECT_EQ(wake::dds::to_vessel_births(spoilt, 0, out), SampleError::too_large);

    // The tick's own fields.
    msgs::Births_ tick;
    tick.step_s(1.0 / 60.0);
    tick.parts(2);
    tick.part(1);
    tick.vessels().push_back(b);
    EXPECT_EQ(wake::dds::check_births(tick), SampleError::none);
    msgs::Births_ bad = tick;
    bad.step_s(-1.0);
    EXPECT_EQ(wake::dds::check_births(bad), SampleError::bad_number);
    bad = tick;
    bad.part(2);
    EXPECT_EQ(wake::dds::check_births(bad), SampleError::bad_number) << "part 2 of 2";
    bad = tick;
    bad.parts(0);
    bad.part(0);
    EXPECT_EQ(wake::dds::check_births(bad), SampleError::bad_number) << "a tick of no parts";
    bad = tick;
    bad.origin_lat_deg(std::numeric_limits<double>::quiet_NaN());
    EXPECT_EQ(wake::dds::check_births(bad), SampleError::bad_number);
    bad = tick;
    bad.shard(std::string(wake::dds::max_text_bytes + 1, 's'));
    EXPECT_EQ(wake::dds::check_births(bad), SampleError::bad_key);
}

TEST(DdsSamples, ShipStateKeepsPresence) {
    msgs::ShipState_ s;
    s.key("host:1");
    s.has_position(true);
    s.lat_deg(51.9);
    s.lon_deg(4.1);
    s.has_heading(true);
    s.heading_deg(270.0);
    s.has_speed(false);
    s.speed_kn(99.0);
    s.has_size(true);
    s.length_m(120.0);
    s.beam_m(20.0);
    wake::v1::ShipState p;
    wake::dds::to_ship_state(s, p);
    EXPECT_EQ(p.key(), "host:1");
    EXPECT_TRUE(p.has_lat_deg());
    EXPECT_DOUBLE_EQ(p.heading_deg(), 270.0);
    EXPECT_FALSE(p.has_speed_kn()) << "absent leaves the vessel's speed alone";
    EXPECT_FALSE(p.has_mmsi());
    EXPECT_DOUBLE_EQ(p.length_m(), 120.0);
}

}  // namespace
