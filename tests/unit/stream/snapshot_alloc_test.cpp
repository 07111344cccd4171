// Filling a snapshot every tick allocates nothing once its buffers have grown to the fleet.
// Global operator new is replaced (counting_new.hpp) to count every heap allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "model/fleet.hpp"
#include "model/geo_frame.hpp"
#include "model/vessel_class.hpp"
#include "stream/encoder.hpp"
#include "stream/snapshot.hpp"

#include "counting_new.hpp"

using wake::testing::allocations;

namespace wake::stream {
namespace {

void keep_alive(model::Fleet& fleet, std::string_view key) {
    model::VesselObservation obs;
    obs.time_s = fleet.time_s();
    fleet.observe(key, obs);
}

TEST(StreamSnapshotAllocation, RefillAfterWarmUpAllocatesNothing) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 3};
    const char* keys[] = {"ferry", "tug"};
    for (int i = 0; i < 2; ++i) {
        model::VesselObservation obs;
        obs.east_m = 400.0 * i;
        obs.north_m = 0.0;
        obs.heading_rad = 1.0 + i;
        obs.speed_mps = (12.0 + 6.0 * i) * model::knot_mps;
        obs.rate_of_turn_radps = 0.01;
        fleet.observe(keys[i], obs);
    }
    const model::GeoFrame frame{50.8, -1.1};
    Snapshot snap;
    // Warm-up past the longest particle life (stern, 8 s): the stores are in steady state.
    for (int t = 0; t < 9 * 60; ++t) {
        for (const char* k : keys) keep_alive(fleet, k);
        fleet.tick();
        fill_snapshot(fleet, &frame, snap);
    }
    std::uint64_t during = 0;
    for (int t = 0; t < 120; ++t) {
        for (const char* k : keys) keep_alive(fleet, k);
        fleet.tick();
        const std::uint64_t before = allocations.load();
        fill_snapshot(fleet, &frame, snap);
        during += allocations.load() - before;
    }
    EXPECT_EQ(during, 0U);
    EXPECT_GT(snap.particle_count(), 10000U);
}

// The daemon's fill: FleetState parts with what the tracker knows (names and sources longer
// than a string holds in place), then births and their per-vessel BirthsFrame parts in two
// layouts. Once warm, a tick of it allocates nothing either.
TEST(StreamSnapshotAllocation, ABirthsFillWithNamesAndSourcesAllocatesNothingOnceWarm) {
    const std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    model::Fleet fleet{classes, 4};
    const char* keys[] = {"ferry", "tug", "still"};
    for (int i = 0; i < 3; ++i) {
        model::VesselObservation obs;
        obs.east_m = 400.0 * i;
        obs.north_m = 0.0;
        obs.heading_rad = 1.0 + i;
        obs.speed_mps = (i == 2 ? 0.0 : 12.0 + 6.0 * i) * model::knot_mps;
        obs.rate_of_turn_radps = 0.01;
        fleet.observe(keys[i], obs);
    }
    const model::GeoFrame frame{50.8, -1.1};
    const std::vector<std::string> known = {"udp://127.0.0.1:10110",
                                            "candump:///var/log/nmea2000/bus.log"};
    const VesselAnnotator annotate = [&known](std::size_t i, SnapshotVessel& v) {
        v.mmsi = 244'000'000U + static_cast<std::uint32_t>(i);
        v.name = i == 1 ? "A NAME LONGER THAN FIFTEEN" : "";
        if (i == 2) {
            v.sources.clear();
            return;
        }
        v.sources = known;  // as the daemon copies the tracker's
    };
    SnapshotContent content;
    content.positions = false;
    content.births = true;
    content.births_encodings = {births_encoding({Encoding::float32, 0.0F}),
                                births_encoding({Encoding::int16, 0.01F})};
    Snapshot snap;
    std::uint64_t during = 0;
    std::size_t births = 0;
    std::size_t sources = 0;
    for (int t = 0; t < 9 * 60 + 120; ++t) {
        for (const char* k : keys) keep_alive(fleet, k);
        fleet.tick();
        SnapshotContent c = content;  // what the server hands over each tick, made before
        const std::uint64_t before = allocations.load();
        fill_fleet(fleet, &frame, snap, nullptr, annotate, /*fleet_parts=*/true);
        fill_wakes(fleet, snap, std::move(c));
        if (t >= 9 * 60) {
            during += allocations.load() - before;
            for (const SnapshotVessel& v : snap.vessels()) {
                births += v.births.particles.size();
                sources += v.sources.size();
                EXPECT_EQ(v.births_parts.size(), 2U);
                EXPECT_FALSE(v.fleet_part.empty());
            }
        }
    }
    EXPECT_EQ(during, 0U);
    EXPECT_GT(births, 1000U);
    EXPECT_EQ(sources, 2U * 2U * 120U) << "the still vessel's slot emptied each tick";
}

}  // namespace
}  // namespace wake::stream
