// FrameBuild: a full frame of one tick gathered over later ticks is byte for byte the frame the
// encoder makes at that tick, while the fleet goes on (particles die, chunks go back, vessels
// leave), because the pool keeps every chunk given back until the build is whole.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <vector>

#include "model/fleet.hpp"
#include "model/vessel_class.hpp"
#include "stream/encoder.hpp"
#include "stream/frame_build.hpp"
#include "stream/snapshot.hpp"
#include "stream_test_support.hpp"

namespace wake::stream {
namespace {

using testing::pose;

class Serial final : public model::Parallel {
public:
    void for_each(std::size_t n, const std::function<void(std::size_t)>& fn) override {
        ++calls;
        for (std::size_t i = 0; i < n; ++i) fn(i);
    }
    int calls = 0;
};

TEST(FrameBuild, AFrameBuiltOverLaterTicksIsTheFrameOfItsTickByteForByte) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 7};
    fleet.vessel("a", "default").vessel().observe(pose(0.0, 0.0, 0.0, 90.0, 12.0));
    fleet.vessel("b", "tug").vessel().observe(pose(0.0, 300.0, 200.0, 0.0, 9.0));
    fleet.vessel("c", "default").vessel().observe(pose(0.0, -300.0, 100.0, 45.0, 15.0));
    for (int k = 0; k < 240; ++k) fleet.tick();  // 4 s: full wakes, spray dying every tick

    Snapshot snap;
    fill_snapshot(fleet, nullptr, snap);
    FrameEncoder encoder;
    encoder.begin_tick(snap);
    const ParticleEncoding int16{Encoding::int16, 0.05F};
    const ParticleEncoding float32{Encoding::float32, 0.05F};
    const std::string all_int16 = *encoder.particle_frame(VesselFilter{}, int16);
    const std::string b_float32 = *encoder.particle_frame(VesselFilter{{"b"}}, float32);
    const std::string all_delta =
        *encoder.particle_frame(VesselFilter{}, {Encoding::int16_delta, 0.05F});
    ASSERT_GT(snap.particle_count(), 10'000U);

    FrameBuild build;
    build.start(fleet, {{VesselFilter{}, int16},
                        {VesselFilter{{"b"}}, float32},
                        {VesselFilter{}, {Encoding::int16_delta, 0.05F}}});
    EXPECT_EQ(build.tick(), fleet.tick_count());
    // One small batch per tick while the fleet goes on: a vessel leaves, the others keep
    // emitting, and most particles of the frame's tick die and their chunks go back.
    Serial serial;
    bool whole = false;
    int ticks = 0;
    while (!whole) {
        if (ticks == 1) {
            ASSERT_TRUE(fleet.remove("b"));
        }
        for (int k = 0; k < 40; ++k) fleet.tick();
        ++ticks;
        if (ticks > 1) {
            EXPECT_GT(fleet.pool().chunks_held_back(), 0U)
                << "chunks given back wait for the build";
        }
        whole = build.step(&serial, std::chrono::steady_clock::duration::zero(), 1);
        ASSERT_LT(ticks, 10);
    }
    EXPECT_EQ(ticks, 4) << "one vessel a step, then the frames put together";
    EXPECT_EQ(build.steps_taken(), 4U);
    EXPECT_EQ(fleet.pool().chunks_held_back(), 0U) << "given back once the build is whole";
    ASSERT_EQ(build.results().size(), 3U);
    EXPECT_TRUE(*build.results()[0] == all_int16);
    EXPECT_TRUE(*build.results()[1] == b_float32);
    EXPECT_TRUE(*build.results()[2] == all_delta);
    EXPECT_EQ(build.particles(), snap.particle_count());
    EXPECT_FALSE(build.active());
}

TEST(FrameBuild, OnItsOwnThreadAFrameIsTheFrameOfItsTickWhileTheFleetGoesOn) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 11};
    fleet.vessel("a", "default").vessel().observe(pose(0.0, 0.0, 0.0, 90.0, 12.0));
    fleet.vessel("b", "tug").vessel().observe(pose(0.0, 300.0, 200.0, 0.0, 9.0));
    fleet.vessel("c", "default").vessel().observe(pose(0.0, -300.0, 100.0, 45.0, 15.0));
    for (int k = 0; k < 240; ++k) fleet.tick();
    Snapshot snap;
    fill_snapshot(fleet, nullptr, snap);
    constexpr std::uint64_t thread_particles = 1'000;
    ASSERT_GT(snap.particle_count(), thread_particles)
        << "a frame the thread builds, not one made at once";
    FrameEncoder encoder;
    encoder.begin_tick(snap);
    const ParticleEncoding int16{Encoding::int16, 0.05F};
    const ParticleEncoding float32{Encoding::float32, 0.05F};
    const std::string all_int16 = *encoder.particle_frame(VesselFilter{}, int16);
    const std::string a_float32 = *encoder.particle_frame(VesselFilter{{"a"}}, float32);

    FrameBuild build{FrameBuild::on_a_thread, thread_particles};
    for (int round = 0; round < 2; ++round) {
        SCOPED_TRACE(round);
        if (round == 1) {
            // A second build on the same thread, of a later tick.
            for (int k = 0; k < 30; ++k) fleet.tick();
            fill_snapshot(fleet, nullptr, snap);
            encoder.begin_tick(snap);
        }
        const std::string want_all = round == 0 ? all_int16 : *encoder.particle_frame({}, int16);
        const std::string want_a =
            round == 0 ? a_float32 : *encoder.particle_frame(VesselFilter{{"a"}}, float32);
        build.start(fleet, {{VesselFilter{}, int16}, {VesselFilter{{"a"}}, float32}});
        EXPECT_TRUE(build.on_its_thread());
        // The fleet goes on (and a vessel leaves) while the thread reads the frame's slots,
        // for as long as the thread takes or a few ticks, then waits for it.
        int ticks = 0;
        std::uint32_t steps = 1;
        for (; !build.step(nullptr, {}); ++steps) {
            if (ticks == 5) {
                build.wait();
                continue;
            }
            fleet.tick();
            if (++ticks == 1 && round == 0) {
                ASSERT_TRUE(fleet.remove("b"));
            }
        }
        EXPECT_FALSE(build.active());
        EXPECT_EQ(fleet.pool().chunks_held_back(), 0U) << "given back once the build is whole";
        ASSERT_EQ(build.results().size(), 2U);
        EXPECT_TRUE(*build.results()[0] == want_all);
        EXPECT_TRUE(*build.results()[1] == want_a);
        EXPECT_EQ(build.steps_taken(), steps);
    }
    // Cancelled while the thread may be at it: the pool is given back all the same.
    build.start(fleet, {{VesselFilter{}, int16}});
    fleet.tick();
    build.cancel();
    EXPECT_FALSE(build.active());
    EXPECT_EQ(fleet.pool().chunks_held_back(), 0U);
}

TEST(FrameBuild, OnAThreadASmallFrameIsMadeAtOnce) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 3};
    fleet.vessel("a", "tug").vessel().observe(pose(0.0, 0.0, 0.0, 90.0, 6.0));
    for (int k = 0; k < 60; ++k) fleet.tick();
    Snapshot snap;
    fill_snapshot(fleet, nullptr, snap);
    ASSERT_GT(snap.particle_count(), 0U);
    ASSERT_LE(snap.particle_count(), FrameBuild::default_thread_particles);
    FrameEncoder encoder;
    encoder.begin_tick(snap);
    const ParticleEncoding float32{Encoding::float32, 0.05F};
    FrameBuild build{FrameBuild::on_a_thread};
    build.start(fleet, {{VesselFilter{}, float32}});
    EXPECT_FALSE(build.on_its_thread());
    EXPECT_TRUE(build.step(nullptr, std::chrono::seconds(10)));
    EXPECT_TRUE(*build.results()[0] == *encoder.particle_frame(VesselFilter{}, float32));
}

TEST(FrameBuild, AWholeFrameInOneStepAndACancelledBuildGivesThePoolBack) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 3};
    fleet.vessel("a", "default").vessel().observe(pose(0.0, 0.0, 0.0, 90.0, 12.0));
    for (int k = 0; k < 120; ++k) fleet.tick();
    Snapshot snap;
    fill_snapshot(fleet, nullptr, snap);
    FrameEncoder encoder;
    encoder.begin_tick(snap);
    const ParticleEncoding float32{Encoding::float32, 0.05F};
    FrameBuild build;
    build.start(fleet, {{VesselFilter{}, float32}});
    EXPECT_TRUE(build.step(nullptr, std::chrono::seconds(10)));
    EXPECT_EQ(build.steps_taken(), 1U);
    EXPECT_TRUE(*build.results()[0] == *encoder.particle_frame(VesselFilter{}, float32));

    build.start(fleet, {{VesselFilter{}, float32}});
    for (int k = 0; k < 120; ++k) fleet.tick();
    EXPECT_GT(fleet.pool().chunks_held_back(), 0U);
    build.cancel();
    EXPECT_EQ(fleet.pool().chunks_held_back(), 0U);
    EXPECT_FALSE(build.active());
}

}  // namespace
}  // namespace wake::stream

namespace wake::stream {
namespace {

TEST(BirthsParts, BirthsFramesPutTogetherFromTheFillsPartsAreTheSerialEncodersBytes) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 11};
    fleet.vessel("a", "default").vessel().observe(pose(0.0, 0.0, 0.0, 90.0, 12.0));
    fleet.vessel("b", "tug").vessel().observe(pose(0.0, 300.0, 200.0, 0.0, 9.0));
    const ParticleEncoding float32 = births_encoding({Encoding::float32, 0.05F});
    const ParticleEncoding quantized = births_encoding({Encoding::int16_delta, 0.05F});
    SnapshotContent with_parts;
    with_parts.positions = false;
    with_parts.births = true;
    with_parts.births_encodings = {float32, quantized};
    SnapshotContent serial = with_parts;
    serial.births_encodings.clear();
    Snapshot parts_snap;
    Snapshot serial_snap;
    Serial threads;
    int compared = 0;
    for (int k = 0; k < 200; ++k) {
        if (k == 100) fleet.vessel("c", "default").vessel().observe(pose(1.6, -200, 0, 45, 15));
        fleet.tick();
        fill_fleet(fleet, nullptr, parts_snap);
        fill_wakes(fleet, parts_snap, with_parts, &threads);
        fill_snapshot(fleet, nullptr, serial_snap, serial);
        if (k % 20 != 0 && k != 101) continue;  // 101: c continues from its live set
        FrameEncoder a;
        FrameEncoder b;
        a.begin_tick(parts_snap);
        b.begin_tick(serial_snap);
        for (const ParticleEncoding enc : {float32, quantized}) {
            for (const VesselFilter& f : {VesselFilter{}, VesselFilter{{"b", "c"}}}) {
                EXPECT_TRUE(*a.births_frame(f, enc, false) == *b.births_frame(f, enc, false))
                    << "tick " << k;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 4 * 11);  // ticks 0, 20, … 180 and 101
}

TEST(FleetParts, FleetStatesPutTogetherFromTheFillsPartsAreTheSerialEncodersBytes) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 5};
    fleet.vessel("a", "default").vessel().observe(pose(0.0, 0.0, 0.0, 90.0, 12.0));
    fleet.vessel("b", "tug").vessel().observe(pose(0.0, 300.0, 200.0, 0.0, 9.0));
    fleet.vessel("c", "default");  // no position or heading yet: their fields absent
    for (int k = 0; k < 30; ++k) fleet.tick();
    Serial threads;
    const auto annotate = [](std::size_t i, SnapshotVessel& v) {
        v.mmsi = 244'000'000U + static_cast<std::uint32_t>(i);
        v.name = "VESSEL " + std::to_string(i);
        v.sources = {"udp://127.0.0.1:10110", "can://vcan0"};
    };
    Snapshot parts;
    Snapshot serial;
    fill_fleet(fleet, nullptr, parts, &threads, annotate, true);
    fill_fleet(fleet, nullptr, serial, nullptr, annotate, false);
    EXPECT_TRUE(parts.has_fleet_parts);
    EXPECT_FALSE(serial.has_fleet_parts);
    for (Snapshot* s : {&parts, &serial}) {
        s->origin_lat_deg = 51.95;
        s->origin_lon_deg = 4.05;
    }
    FrameEncoder a;
    FrameEncoder b;
    a.begin_tick(parts);
    b.begin_tick(serial);
    for (const VesselFilter& f : {VesselFilter{}, VesselFilter{{"c", "a"}}, VesselFilter{{"z"}}}) {
        EXPECT_TRUE(*a.fleet_state(f) == *b.fleet_state(f));
    }
    EXPECT_GT(a.fleet_state(VesselFilter{})->size(), 3U * 40U) << "three vessels, named";
}

}  // namespace
}  // namespace wake::stream
