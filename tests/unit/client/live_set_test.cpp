// The client library alone (this executable links wake::client and nothing of the server):
// decoding births by hand-built messages, the live set as BirthsSync's keeper (births added,
// deaths retired, vessels and emitters dropped, live sets taken, refused births kept out), the
// evaluator's formula and the frame pairer in births mode. Which frames apply is
// births_sync_test's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "births_messages.hpp"
#include "stream/client/births.hpp"
#include "stream/client/frame_pairer.hpp"
#include "stream/client/live_set.hpp"
#include "stream/client/positions.hpp"
#include "stream/client/varint.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::client {
namespace {

constexpr double step_s = testing::births_step_s;
using testing::add_run;
using testing::births_frame;
using testing::fleet_of;
using testing::Launch;

Launch at(float x, std::uint32_t life) {
    return {x, 0.0F, 0.0F, 1.0F, 0.0F, 0.0F, 0.0F, life};
}

TEST(ClientEvaluator, PlacesAParticleByTheWiresFormula) {
    Particle p{10.0F, -5.0F, 0.5F, 2.0F, -1.0F, 3.0F, -9.81F, 100, 200};
    const float step = static_cast<float>(step_s);
    for (std::uint64_t tick : {100ULL, 101ULL, 130ULL, 199ULL}) {
        SCOPED_TRACE(tick);
        const Position q = position_at(p, tick, step);
        const float t = static_cast<float>(tick - 100) * step;
        EXPECT_EQ(q.x, 10.0F + 2.0F * t);
        EXPECT_EQ(q.y, -5.0F + -1.0F * t);
        EXPECT_EQ(q.z, std::max(0.0F, 0.5F + (3.0F + 0.5F * -9.81F * t) * t));
    }
    EXPECT_EQ(position_at(p, 190, step).z, 0.0F) << "below the surface: on it";
    EXPECT_TRUE(p.alive(100));
    EXPECT_TRUE(p.alive(199));
    EXPECT_FALSE(p.alive(200));
    EXPECT_FALSE(p.alive(99));
}

TEST(ClientLiveSet, AddsBirthsRetiresTheDeadAndFollowsTheFleet) {
    LiveSet set;
    set.take(fleet_of(10, {"a", "b"}));
    v1::BirthsFrame snap = births_frame(10, true);
    auto& a = *snap.add_vessels();
    a.set_key("a");
    a.set_live_set(true);
    add_run(a, v1::EMITTER_SHIP_WAVE, 2, {at(1.0F, 3), at(2.0F, 5)}, true);  // born 8: die 11, 13
    add_run(a, v1::EMITTER_STERN, 0, {at(3.0F, 100)}, true);
    ASSERT_EQ(set.take(snap), LiveSet::Outcome::resynced);
    EXPECT_TRUE(set.in_step());
    EXPECT_EQ(set.live(), 3U);
    ASSERT_NE(set.find("a"), nullptr);
    EXPECT_EQ(set.find("a")->particles[0].front().birth_tick, 8U);
    EXPECT_EQ(set.find("a")->particles[0].front().death_tick, 11U);

    // Tick 11: the first ship-wave particle is gone, "b" has two births.
    set.take(fleet_of(11, {"a", "b"}));
    v1::BirthsFrame t11 = births_frame(11, false);
    auto& b = *t11.add_vessels();
    b.set_key("b");
    add_run(b, v1::EMITTER_BOW, 0, {at(5.0F, 2), at(6.0F, 1)}, false);
    ASSERT_EQ(set.take(t11), LiveSet::Outcome::applied);
    EXPECT_EQ(set.find("a")->particles[0].size(), 1U);
    EXPECT_EQ(set.find("b")->particles[1].size(), 2U);
    EXPECT_EQ(set.stats().births, 2U);

    // Tick 12: "b"'s one-tick particle (born 11, life 1) and nothing else died; "a" gone.
    set.take(fleet_of(12, {"b"}));
    EXPECT_EQ(set.find("a"), nullptr);
    EXPECT_EQ(set.stats().vessels_dropped, 1U);
    ASSERT_EQ(set.take(births_frame(12, false)), LiveSet::Outcome::applied);
    ASSERT_EQ(set.find("b")->particles[1].size(), 1U);
    EXPECT_EQ(set.find("b")->particles[1].front().x0, 5.0F);
    EXPECT_EQ(set.tick(), 12U);
}

TEST(ClientLiveSet, AVesselsLiveSetWithoutAnEmitterEmptiesItAndALeaverComesBackEmpty) {
    LiveSet set;
    set.take(fleet_of(1, {"a"}));
    v1::BirthsFrame t1 = births_frame(1, true);
    auto& a = *t1.add_vessels();
    a.set_key("a");
    a.set_live_set(true);
    add_run(a, v1::EMITTER_SHIP_WAVE, 0, {at(1.0F, 100)}, true);
    add_run(a, v1::EMITTER_STERN, 0, {at(2.0F, 100)}, true);
    ASSERT_EQ(set.take(t1), LiveSet::Outcome::resynced);
    // Tick 2: "a"'s live set has only a bow particle: its ship-wave and stern particles go.
    v1::BirthsFrame t2 = births_frame(2, false);
    auto& a2 = *t2.add_vessels();
    a2.set_key("a");
    a2.set_live_set(true);
    add_run(a2, v1::EMITTER_BOW, 0, {at(3.0F, 100)}, true);
    ASSERT_EQ(set.take(t2), LiveSet::Outcome::applied);
    ASSERT_NE(set.find("a"), nullptr);
    EXPECT_TRUE(set.find("a")->particles[0].empty());
    EXPECT_EQ(set.find("a")->particles[1].size(), 1U);
    EXPECT_TRUE(set.find("a")->particles[2].empty());
    // "a" leaves the FleetState and is listed again: it has nothing until its births.
    set.take(fleet_of(3, {}));
    EXPECT_EQ(set.find("a"), nullptr);
    ASSERT_EQ(set.take(births_frame(3, false)), LiveSet::Outcome::applied);
    set.take(fleet_of(4, {"a"}));
    ASSERT_NE(set.find("a"), nullptr);
    EXPECT_EQ(set.live(), 0U);
    EXPECT_EQ(set.stats().vessels_dropped, 1U);
}

TEST(ClientLiveSet, RefusedBirthsNeverReachTheSet) {
    LiveSet set;
    set.take(fleet_of(5, {"a"}));
    v1::BirthsFrame early = births_frame(5, false);
    add_run(*early.add_vessels(), v1::EMITTER_BOW, 0, {at(1.0F, 50)}, false);
    early.mutable_vessels(0)->set_key("a");
    EXPECT_EQ(set.take(early), LiveSet::Outcome::out_of_step) << "nothing to build on yet";
    EXPECT_EQ(set.live(), 0U);
    ASSERT_EQ(set.take(births_frame(6, true)), LiveSet::Outcome::resynced);
    v1::BirthsFrame t8 = early;
    t8.set_tick(8);
    EXPECT_EQ(set.take(t8), LiveSet::Outcome::out_of_step) << "tick 7 lost";
    EXPECT_EQ(set.live(), 0U) << "births of a lost base were applied";
    EXPECT_EQ(set.tick(), 6U);
    EXPECT_FALSE(set.in_step());
    EXPECT_EQ(set.stats().out_of_step, 2U);
    EXPECT_EQ(set.stats().resyncs, 1U);
}

TEST(ClientLiveSet, AVesselsLiveSetReplacesItsParticlesAndAResyncForgetsEveryone) {
    LiveSet set;
    set.take(fleet_of(1, {"a", "b"}));
    v1::BirthsFrame t1 = births_frame(1, true);
    for (const char* key : {"a", "b"}) {
        auto& v = *t1.add_vessels();
        v.set_key(key);
        v.set_live_set(true);
        add_run(v, v1::EMITTER_STERN, 0, {at(1.0F, 100), at(2.0F, 100)}, true);
    }
    ASSERT_EQ(set.take(t1), LiveSet::Outcome::resynced);
    EXPECT_EQ(set.live(), 4U);
    // Tick 2: "a" was refitted and keeps one particle; "b" has a birth.
    v1::BirthsFrame t2 = births_frame(2, false);
    auto& a = *t2.add_vessels();
    a.set_key("a");
    a.set_live_set(true);
    add_run(a, v1::EMITTER_STERN, 1, {at(2.0F, 100)}, true);
    auto& b = *t2.add_vessels();
    b.set_key("b");
    add_run(b, v1::EMITTER_STERN, 0, {at(3.0F, 100)}, false);
    ASSERT_EQ(set.take(t2), LiveSet::Outcome::applied);
    EXPECT_EQ(set.find("a")->live(), 1U);
    EXPECT_EQ(set.find("b")->live(), 3U);
    EXPECT_EQ(set.stats().vessel_sets, 3U);
    // A snapshot listing only "b": "a" has nothing left.
    v1::BirthsFrame t3 = births_frame(3, true);
    auto& b3 = *t3.add_vessels();
    b3.set_key("b");
    b3.set_live_set(true);
    b3.set_encoding(v1::BIRTH_ENCODING_FLOAT32);
    ASSERT_EQ(set.take(t3), LiveSet::Outcome::resynced);
    EXPECT_EQ(set.live(), 0U);
}

TEST(ClientLiveSet, TheFrameHasTheServersLayout) {
    LiveSet set;
    set.take(fleet_of(20, {"z", "a"}));
    v1::BirthsFrame t = births_frame(20, true);
    auto& a = *t.add_vessels();
    a.set_key("a");
    a.set_live_set(true);
    add_run(a, v1::EMITTER_SHIP_WAVE, 3, {at(1.0F, 10), at(2.0F, 10)}, true);
    add_run(a, v1::EMITTER_SHIP_WAVE, 1, {at(3.0F, 10)}, true);
    add_run(a, v1::EMITTER_STERN, 0, {{4.0F, 0.0F, 1.0F, 0.0F, 0.0F, 0.0F, -1.0F, 10}}, true);
    ASSERT_EQ(set.take(t), LiveSet::Outcome::resynced);
    v1::ParticleFrame f;
    set.frame(f);
    EXPECT_EQ(f.tick(), 20U);
    ASSERT_EQ(f.vessels_size(), 2) << "every vessel of the FleetState, in its order";
    EXPECT_EQ(f.vessels(0).key(), "z");
    EXPECT_EQ(f.vessels(0).runs_size(), 0);
    const auto& v = f.vessels(1);
    ASSERT_EQ(v.runs_size(), 3);
    EXPECT_EQ(v.runs(0).count(), 2U);
    EXPECT_EQ(v.runs(0).age_s(), static_cast<float>(3 * step_s));
    EXPECT_EQ(v.runs(1).count(), 1U);
    EXPECT_EQ(v.runs(2).emitter(), v1::EMITTER_STERN);
    std::vector<float> xyz;
    ASSERT_EQ(decode_positions(v, xyz), PositionsError::none);
    ASSERT_EQ(xyz.size(), 12U);
    const float dt = static_cast<float>(step_s);
    EXPECT_EQ(xyz[0], 1.0F + 1.0F * (3.0F * dt));
    EXPECT_EQ(xyz[6], 3.0F + 1.0F * dt);
    EXPECT_EQ(xyz[11], 1.0F) << "the stern particle born this tick is at its launch height";
}

struct BadCase {
    const char* legend;
    void (*spoil)(v1::BirthsFrame_VesselBirths&);
    BirthsError expected;
};
const BadCase bad_cases[] = {
    {"unknown encoding", [](auto& v) { v.set_encoding(static_cast<v1::BirthEncoding>(7)); },
     BirthsError::unknown_encoding},
    {"quantized without a resolution",
     [](auto& v) {
         v.set_encoding(v1::BIRTH_ENCODING_QUANTIZED);
         v.set_resolution_m(0.0F);
     },
     BirthsError::bad_resolution},
    {"run lists of two lengths", [](auto& v) { v.add_run_counts(1); }, BirthsError::bad_runs},
    {"an empty run", [](auto& v) { v.set_run_counts(0, 0); }, BirthsError::bad_runs},
    {"an unknown emitter", [](auto& v) { v.set_run_emitters(0, static_cast<v1::Emitter>(3)); },
     BirthsError::bad_runs},
    {"born before tick 0", [](auto& v) { v.add_run_ages(1000001); }, BirthsError::bad_runs},
    {"a million particles in 58 bytes", [](auto& v) { v.set_run_counts(0, 1000000); },
     BirthsError::bad_runs},
    {"cut inside a particle",
     [](auto& v) { v.mutable_particles()->resize(v.particles().size() - 3); },
     BirthsError::truncated},
    {"a byte left over", [](auto& v) { v.mutable_particles()->push_back('\0'); },
     BirthsError::trailing_bytes},
    {"a life of 0 ticks", [](auto& v) { (*v.mutable_particles())[0] = 0; }, BirthsError::bad_value},
};

TEST(ClientBirths, RejectsInconsistentBirthsWithTheirReason) {
    for (const BadCase& c : bad_cases) {
        SCOPED_TRACE(c.legend);
        v1::BirthsFrame_VesselBirths v;
        add_run(v, v1::EMITTER_BOW, 0, {at(1.0F, 4), at(2.0F, 4)}, false);
        c.spoil(v);
        std::vector<Particle> ps{Particle{}};
        std::vector<BirthRun> runs;
        EXPECT_EQ(decode_births(v, 1000000, step_s, ps, runs), c.expected)
            << births_error_name(c.expected);
        EXPECT_EQ(ps.size(), 1U) << "a failed decode leaves the output as it was";
        EXPECT_TRUE(runs.empty());
    }
}

TEST(ClientBirths, AnUndecodableVesselPutsTheSetOutOfStep) {
    FramePairer pairer;
    v1::ServerMessage fleet;
    *fleet.mutable_fleet() = fleet_of(3, {"a"});
    EXPECT_FALSE(pairer.take(fleet));
    v1::ServerMessage births;
    *births.mutable_births() = births_frame(3, true);
    auto& a = *births.mutable_births()->add_vessels();
    a.set_key("a");
    a.set_live_set(true);
    add_run(a, v1::EMITTER_BOW, 0, {at(1.0F, 4)}, true);
    EXPECT_TRUE(pairer.take(births)) << "a live set makes a frame";
    EXPECT_EQ(pairer.particles().tick(), 3U);
    EXPECT_EQ(pairer.frames(), 1U);

    *births.mutable_births() = births_frame(4, false);
    auto& bad = *births.mutable_births()->add_vessels();
    bad.set_key("a");
    add_run(bad, v1::EMITTER_BOW, 0, {at(1.0F, 4)}, false);
    bad.mutable_particles()->push_back('\x01');
    EXPECT_FALSE(pairer.take(births));
    EXPECT_EQ(pairer.last_births(), LiveSet::Outcome::bad_message);
    EXPECT_EQ(pairer.live_set().last_error(), BirthsError::trailing_bytes);
    EXPECT_FALSE(pairer.live_set().in_step());
}

}  // namespace
}  // namespace wake::client
