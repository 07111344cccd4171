// The viewer's births feed without a GL context: births appended once with their vessel's slot
// and generation, generations moving on when a vessel's particles are replaced or it leaves,
// the live counts per emitter, and what it draws of client::BirthsSync's verdicts.
#include <gtest/gtest.h>

#include <algorithm>

#include "births_messages.hpp"
#include "render/births_feed.hpp"

namespace wake::render {
namespace {

using testing::add_run;
using testing::births_frame;
using testing::fleet_of;
using testing::Launch;

Launch at(float x, std::uint32_t life) {
    return {x, 1.0F, 0.5F, 2.0F, 0.0F, 1.0F, -9.8F, life};
}

/// Whether `p` is drawn with the feed's generations as they are (the shaders' test).
bool drawn(const BirthsFeed& feed, const GpuParticle& p) {
    const std::uint32_t slot = p.vessel >> 16U;
    return slot < feed.generations().size() && feed.generations()[slot] == (p.vessel & 0xFFFFU);
}

TEST(RenderBirthsFeed, AppendsEachBirthOnceWithItsVesselAndLife) {
    BirthsFeed feed;
    feed.take(fleet_of(10, {"a", "b"}));
    v1::BirthsFrame snap = births_frame(10, true);
    auto* a = snap.add_vessels();
    a->set_key("a");
    a->set_live_set(true);
    add_run(*a, v1::EMITTER_SHIP_WAVE, 4, {at(1.0F, 30), at(2.0F, 30)}, true);
    add_run(*a, v1::EMITTER_BOW, 0, {at(3.0F, 5)}, true);
    ASSERT_EQ(feed.take(snap), BirthsFeed::Outcome::resynced);
    EXPECT_TRUE(feed.in_step());
    ASSERT_EQ(feed.pending().size(), 3U);
    const GpuParticle first = feed.pending()[0];
    EXPECT_EQ(first.x0, 1.0F);
    EXPECT_EQ(first.vz, 1.0F);
    EXPECT_EQ(first.az, -9.8F);
    EXPECT_EQ(first.birth_tick, 6U);
    EXPECT_EQ(first.death_tick, 36U);
    EXPECT_EQ(first.emitter, 0U);
    EXPECT_EQ(feed.pending()[2].emitter, 1U);
    EXPECT_EQ(feed.pending()[2].death_tick, 15U);
    EXPECT_TRUE(drawn(feed, first));
    EXPECT_EQ(feed.live()[0], 2U);
    EXPECT_EQ(feed.live()[1], 1U);
    feed.pending().clear();

    // The next tick's births: appended, and nothing else is.
    feed.take(fleet_of(11, {"a", "b"}));
    v1::BirthsFrame t11 = births_frame(11, false);
    auto* b = t11.add_vessels();
    b->set_key("b");
    add_run(*b, v1::EMITTER_STERN, 0, {at(7.0F, 4)}, false);
    ASSERT_EQ(feed.take(t11), BirthsFeed::Outcome::applied);
    ASSERT_EQ(feed.pending().size(), 1U);
    EXPECT_EQ(feed.pending()[0].birth_tick, 11U);
    EXPECT_EQ(feed.pending()[0].emitter, 2U);
    EXPECT_NE(feed.pending()[0].vessel >> 16U, first.vessel >> 16U) << "a slot of its own";
    EXPECT_EQ(feed.stats().births, 4U);
    EXPECT_EQ(feed.stats().births_by_emitter[2], 1U);

    // Deaths come off the live counts at their ticks: the bow particle at 15, b's at 15.
    for (std::uint64_t t = 12; t <= 15; ++t) {
        feed.take(fleet_of(t, {"a", "b"}));
        ASSERT_EQ(feed.take(births_frame(t, false)), BirthsFeed::Outcome::applied);
    }
    EXPECT_EQ(feed.live()[0], 2U);
    EXPECT_EQ(feed.live()[1], 0U);
    EXPECT_EQ(feed.live()[2], 0U);
}

TEST(RenderBirthsFeed, AVesselsLiveSetOrDepartureStopsItsOlderParticlesAtOnce) {
    BirthsFeed feed;
    feed.take(fleet_of(1, {"a", "b"}));
    v1::BirthsFrame snap = births_frame(1, true);
    for (const char* key : {"a", "b"}) {
        auto* v = snap.add_vessels();
        v->set_key(key);
        v->set_live_set(true);
        add_run(*v, v1::EMITTER_SHIP_WAVE, 0, {at(1.0F, 600)}, true);
    }
    ASSERT_EQ(feed.take(snap), BirthsFeed::Outcome::resynced);
    const std::vector<GpuParticle> before = feed.pending();
    feed.pending().clear();
    ASSERT_EQ(before.size(), 2U);
    EXPECT_TRUE(drawn(feed, before[0]));
    EXPECT_TRUE(drawn(feed, before[1]));

    // a is refitted: its live set comes whole; its old particle is no longer drawn, b's is.
    feed.take(fleet_of(2, {"a", "b"}));
    v1::BirthsFrame t2 = births_frame(2, false);
    auto* a = t2.add_vessels();
    a->set_key("a");
    a->set_live_set(true);
    add_run(*a, v1::EMITTER_SHIP_WAVE, 1, {at(5.0F, 600)}, true);
    ASSERT_EQ(feed.take(t2), BirthsFeed::Outcome::applied);
    ASSERT_EQ(feed.pending().size(), 1U);
    EXPECT_FALSE(drawn(feed, before[0])) << "a's particle from before its live set";
    EXPECT_TRUE(drawn(feed, before[1]));
    EXPECT_TRUE(drawn(feed, feed.pending()[0]));
    EXPECT_EQ(feed.stats().vessel_sets, 1U);

    // b leaves the FleetState: its particle goes, and a newcomer reusing its slot does not
    // bring it back.
    feed.take(fleet_of(3, {"a"}));
    EXPECT_FALSE(drawn(feed, before[1]));
    feed.take(fleet_of(4, {"a", "c"}));
    ASSERT_NE(feed.find("c"), nullptr);
    EXPECT_EQ(feed.find("c")->slot, before[1].vessel >> 16U) << "the free slot, reused";
    EXPECT_FALSE(drawn(feed, before[1]));
    EXPECT_EQ(feed.find("b"), nullptr);
}

// Which frames apply is client::BirthsSync's (tests/unit/client/births_sync_test.cpp); here,
// what the feed makes of its verdicts: nothing drawn from a refused frame, everything drawn
// before a snapshot gone, its counts, its clock, and a new connection.
TEST(RenderBirthsFeed, DrawsWhatTheClientLibrarysSyncAppliesAndNothingElse) {
    BirthsFeed feed;
    feed.take(fleet_of(5, {"a"}));
    v1::BirthsFrame early = births_frame(5, false);
    add_run(*early.add_vessels(), v1::EMITTER_BOW, 0, {at(1.0F, 9)}, false);
    early.mutable_vessels(0)->set_key("a");
    early.set_step_s(0.5);
    EXPECT_EQ(feed.take(early), BirthsFeed::Outcome::out_of_step) << "no snapshot yet";
    EXPECT_TRUE(feed.pending().empty());
    EXPECT_EQ(feed.step_s(), 1.0 / 60.0) << "a refused frame's step";
    EXPECT_EQ(feed.tick(), 5U) << "the FleetState's";

    v1::BirthsFrame snap = births_frame(6, true);
    auto* a = snap.add_vessels();
    a->set_key("a");
    a->set_live_set(true);
    add_run(*a, v1::EMITTER_BOW, 0, {at(2.0F, 9)}, true);
    ASSERT_EQ(feed.take(snap), BirthsFeed::Outcome::resynced);
    ASSERT_EQ(feed.pending().size(), 1U);
    const GpuParticle old = feed.pending()[0];
    feed.pending().clear();
    EXPECT_TRUE(drawn(feed, old));
    EXPECT_EQ(feed.time_s(), snap.time_s());
    // Tick 7 is lost: 8 draws nothing, nor anything until the next snapshot.
    v1::BirthsFrame t8 = early;
    t8.set_tick(8);
    EXPECT_EQ(feed.take(t8), BirthsFeed::Outcome::out_of_step);
    EXPECT_EQ(feed.take(births_frame(9, false)), BirthsFeed::Outcome::out_of_step);
    EXPECT_FALSE(feed.in_step());
    EXPECT_TRUE(feed.pending().empty());
    EXPECT_EQ(feed.live()[1], 1U) << "refused frames move no clock on";
    // The snapshot after the gap replaces everything: the particle from before is not drawn.
    ASSERT_EQ(feed.take(births_frame(10, true)), BirthsFeed::Outcome::resynced);
    EXPECT_FALSE(drawn(feed, old));
    EXPECT_EQ(feed.live()[1], 0U);

    // An undecodable vessel: the vessels before it in the frame are drawn, it is not.
    feed.take(fleet_of(11, {"a", "b"}));
    v1::BirthsFrame t11 = births_frame(11, false);
    for (const char* key : {"a", "b"}) {
        auto* v = t11.add_vessels();
        v->set_key(key);
        add_run(*v, v1::EMITTER_STERN, 0, {at(4.0F, 9)}, false);
    }
    t11.mutable_vessels(1)->mutable_particles()->pop_back();  // b's last float cut short
    EXPECT_EQ(feed.take(t11), BirthsFeed::Outcome::bad_message);
    EXPECT_EQ(feed.last_error(), client::BirthsError::truncated);
    EXPECT_FALSE(feed.in_step());
    ASSERT_EQ(feed.pending().size(), 1U);
    EXPECT_EQ(feed.pending()[0].vessel >> 16U, feed.find("a")->slot);
    feed.pending().clear();

    // The sync's counts, as the feed reports them: every particle appended, live sets'
    // included; single vessels' sets outside snapshots only.
    EXPECT_EQ(feed.stats().out_of_step, 3U);
    EXPECT_EQ(feed.stats().bad_messages, 1U);
    EXPECT_EQ(feed.stats().resyncs, 2U);
    EXPECT_EQ(feed.stats().births, 2U);
    EXPECT_EQ(feed.stats().births_by_emitter[1], 1U);
    EXPECT_EQ(feed.stats().births_by_emitter[2], 1U);
    EXPECT_EQ(feed.stats().vessel_sets, 0U);

    // A new connection: everything drawn goes, and its births wait for its first snapshot.
    feed.take(fleet_of(12, {"a"}));
    ASSERT_EQ(feed.take(snap), BirthsFeed::Outcome::resynced) << "tick 6 again, a snapshot";
    const GpuParticle before_reset = feed.pending()[0];
    feed.pending().clear();
    feed.reset();
    EXPECT_FALSE(drawn(feed, before_reset));
    EXPECT_FALSE(feed.in_step());
    EXPECT_EQ(feed.take(births_frame(7, false)), BirthsFeed::Outcome::out_of_step)
        << "the tick after the old connection's last";
    EXPECT_TRUE(feed.vessels().empty());
}

TEST(RenderBirthsFeed, LabelsAreTheNameThenTheMmsiThenTheKey) {
    ViewVessel v;
    v.key = "244000001";
    EXPECT_EQ(v.label(), "244000001");
    v.mmsi = 244000001;
    v.key = "own";
    EXPECT_EQ(v.label(), "244000001");
    v.name = "NORDIC STAR";
    EXPECT_EQ(v.label(), "NORDIC STAR");
}

}  // namespace
}  // namespace wake::render
