// Filling a snapshot every tick allocates nothing once its buffers have grown to the fleet.
// Global operator new is replaced (counting_new.hpp) to count every heap allocation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "model/fleet.hpp"
#include "model/geo_frame.hpp"
#include "model/vessel_class.hpp"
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

}  // namespace
}  // namespace wake::stream
