// Determinism: fixed-step clock and seeded per-vessel RNG; the same scenario and seed give
// bit-identical particle buffers, another seed different ones.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <string>
#include <thread>

#include <cstring>
#include <vector>

#include "model/scenario.hpp"
#include "test_support.hpp"

namespace wake::model {
namespace {

Scenario two_ships() {
    Scenario sc;
    sc.name = "two";
    sc.origin_lat_deg = 51.9;
    sc.origin_lon_deg = 4.1;
    sc.vessels.push_back({"a", "A", "container", 0, 0, 0, 51.9, 4.1, 30, 16});
    sc.vessels.push_back({"b", "B", "tug", 0, 0, 0, 51.901, 4.101, 200, 8});
    Manoeuvre m;
    m.at_s = 2.0;
    m.vessel = "b";
    m.turn_to_deg = 260;
    m.rate_deg_s = 5;
    sc.manoeuvres.push_back(m);
    return sc;
}

// Every live particle's launch state and current position, flattened, vessel by vessel.
std::vector<float> buffers(std::uint64_t seed) {
    const std::vector<VesselClass> classes = builtin_vessel_classes();
    const Scenario sc = two_ships();
    Fleet fleet{classes, seed};
    ScenarioPlayer player{sc};
    for (const auto& v : sc.vessels) fleet.vessel(v.id, v.vessel_class);
    for (int k = 0; k < 300; ++k) {
        for (std::size_t i = 0; i < sc.vessels.size(); ++i) {
            const TruthState& t = player.truth(i);
            VesselObservation obs;
            obs.time_s = fleet.time_s();
            obs.east_m = t.east_m;
            obs.north_m = t.north_m;
            obs.heading_rad = t.heading_rad;
            obs.speed_mps = t.speed_mps;
            obs.rate_of_turn_radps = t.rate_of_turn_radps;
            fleet.observe(sc.vessels[i].id, obs);
        }
        player.step(fleet.clock().dt_s());
        fleet.tick();
    }
    std::vector<float> out;
    for (const auto& wv : fleet.vessels()) {
        for (int e = 0; e < emitter_count; ++e) {
            const ParticleStore& s = wv->store(static_cast<Emitter>(e));
            const std::uint32_t tick = fleet.tick_count();
            const auto dt = static_cast<float>(fleet.clock().dt_s());
            s.for_each_live(tick, [&](const Particle& p) {
                const Particle::Position at = p.at(tick, dt);
                for (const float a : {p.x0, p.y0, p.z0, p.vx, p.vy, p.vz, p.az, at.x, at.y, at.z}) {
                    out.push_back(a);
                }
                out.push_back(static_cast<float>(p.birth_tick));
                out.push_back(static_cast<float>(p.death_tick));
            });
        }
    }
    return out;
}

TEST(Determinism, SameSeedGivesBitIdenticalBuffers) {
    const std::vector<float> first = buffers(1234);
    const std::vector<float> second = buffers(1234);
    ASSERT_GT(first.size(), 10000U);
    ASSERT_EQ(first.size(), second.size());
    EXPECT_EQ(std::memcmp(first.data(), second.data(), first.size() * sizeof(float)), 0);
}

TEST(Determinism, AnotherSeedGivesOtherBuffers) {
    const std::vector<float> first = buffers(1234);
    const std::vector<float> other = buffers(1235);
    ASSERT_GT(other.size(), 10000U);
    const bool same = first.size() == other.size() &&
                      std::memcmp(first.data(), other.data(), first.size() * sizeof(float)) == 0;
    EXPECT_FALSE(same);
}

// Every live particle's launch state and death tick, flattened, vessel by vessel.
std::vector<float> launch_states(const Fleet& fleet) {
    std::vector<float> out;
    for (const auto& wv : fleet.vessels()) {
        for (int e = 0; e < emitter_count; ++e) {
            wv->store(static_cast<Emitter>(e))
                .for_each_live(fleet.tick_count(), [&](const Particle& p) {
                    for (const float a : {p.x0, p.y0, p.z0, p.vx, p.vy, p.vz, p.az}) {
                        out.push_back(a);
                    }
                    out.push_back(static_cast<float>(p.death_tick));
                });
        }
    }
    return out;
}

// Runs each call's indices on two threads, split odd and even.
class TwoThreads final : public Parallel {
public:
    void for_each(std::size_t n, const std::function<void(std::size_t)>& fn) override {
        std::thread odd{[&] {
            for (std::size_t i = 1; i < n; i += 2) fn(i);
        }};
        for (std::size_t i = 0; i < n; i += 2) fn(i);
        odd.join();
    }
};

TEST(Determinism, TwoThreadsGiveTheSameBitsAsOne) {
    const std::vector<VesselClass> classes = builtin_vessel_classes();
    const auto run = [&](Parallel* parallel) {
        Fleet fleet{classes, 41};
        for (int i = 0; i < 12; ++i) {
            testing::drive(fleet, "v" + std::to_string(i), 400.0 * i, -300.0 * i, 30.0 * i, 6.0 + i,
                           i % 3 == 0 ? 2.0 : 0.0);
        }
        for (int k = 0; k < 180; ++k) {
            for (int i = 0; i < 12; ++i) testing::keep_alive(fleet, "v" + std::to_string(i));
            fleet.tick(parallel);
        }
        return launch_states(fleet);
    };
    const std::vector<float> one = run(nullptr);
    TwoThreads two;
    const std::vector<float> both = run(&two);
    ASSERT_GT(one.size(), 100000U);
    ASSERT_EQ(one.size(), both.size());
    EXPECT_EQ(std::memcmp(one.data(), both.data(), one.size() * sizeof(float)), 0);
}

TEST(Determinism, AStepInPartsWithFollowUpsPerVesselIsTheSameStep) {
    // begin_step, move_poses and emit, with a follow-up right after each vessel's part on the
    // thread that did it, give the bits tick() gives; each follow-up runs once per vessel, and
    // sees that vessel's pose moved on and its births of the tick made.
    const std::vector<VesselClass> classes = builtin_vessel_classes();
    const auto run = [&](bool in_parts) {
        Fleet fleet{classes, 43};
        for (int i = 0; i < 8; ++i) {
            testing::drive(fleet, "v" + std::to_string(i), 300.0 * i, 200.0 * i, 40.0 * i, 7.0 + i,
                           i % 2 == 0 ? 3.0 : 0.0);
        }
        TwoThreads two;
        for (int k = 0; k < 120; ++k) {
            for (int i = 0; i < 8; ++i) testing::keep_alive(fleet, "v" + std::to_string(i));
            if (!in_parts) {
                fleet.tick(&two);
                continue;
            }
            fleet.begin_step();
            const std::size_t n = fleet.vessels().size();
            std::vector<std::atomic<int>> moved(n);
            std::vector<std::atomic<int>> emitted(n);
            std::vector<double> east_before(n);
            std::vector<std::uint64_t> spawned_before(n);
            for (std::size_t i = 0; i < n; ++i) {
                east_before[i] = fleet.vessels()[i]->vessel().pose().east_m;
                spawned_before[i] = fleet.vessels()[i]->store(Emitter::bow).spawned();
            }
            fleet.move_poses(&two, [&](std::size_t i) {
                moved[i].fetch_add(1);
                EXPECT_NE(fleet.vessels()[i]->vessel().pose().east_m, east_before[i]) << i;
            });
            fleet.emit(&two, [&](std::size_t i) {
                emitted[i].fetch_add(1);
                EXPECT_GT(fleet.vessels()[i]->store(Emitter::bow).spawned(), spawned_before[i])
                    << i;
            });
            for (std::size_t i = 0; i < n; ++i) {
                EXPECT_EQ(moved[i].load(), 1) << i;
                EXPECT_EQ(emitted[i].load(), 1) << i;
            }
        }
        return launch_states(fleet);
    };
    const std::vector<float> whole = run(false);
    const std::vector<float> parts = run(true);
    ASSERT_GT(whole.size(), 10000U);
    ASSERT_EQ(whole.size(), parts.size());
    EXPECT_EQ(std::memcmp(whole.data(), parts.data(), whole.size() * sizeof(float)), 0);
}

TEST(Determinism, VesselsHaveIndependentStreams) {
    // Adding a vessel must not change another's particles: each draws from its own RNG.
    const std::vector<VesselClass> classes = builtin_vessel_classes();
    const auto run = [&](bool with_other) {
        Fleet fleet{classes, 99};
        testing::drive(fleet, "a", 0, 0, 0, 12);
        if (with_other) testing::drive(fleet, "z", 500, 500, 90, 12);
        for (int k = 0; k < 120; ++k) {
            testing::keep_alive(fleet, "a");
            if (with_other) testing::keep_alive(fleet, "z");
            fleet.tick();
        }
        std::vector<float> xs;
        const ParticleStore& s = fleet.find("a")->store(Emitter::ship_wave);
        s.for_each_live(fleet.tick_count(), [&](const Particle& p) { xs.push_back(p.x0); });
        return xs;
    };
    EXPECT_EQ(run(false), run(true));
}

}  // namespace
}  // namespace wake::model
