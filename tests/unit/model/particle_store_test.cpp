// The births-only store: particles keep their launch state and death tick, retire() drops
// them on their death tick, chunks go back to the fleet's pool, and a full store or pool
// refuses births and counts them.
#include <gtest/gtest.h>

#include <vector>

#include "model/particle_store.hpp"

namespace wake::model {
namespace {

Particle floating(std::uint32_t birth, std::uint32_t death, float x0 = 0.0F) {
    return {x0, 0.0F, 1.0F, 1.0F, 0.0F, 0.0F, 0.0F, birth, death};
}

TEST(ParticleStore, LiveCountFollowsBirthsAndDeathsWithoutLookingAtParticles) {
    ParticlePool pool{1 << 16};
    ParticleStore store{pool, 64, 600};
    for (std::uint32_t i = 0; i < 100; ++i) ASSERT_TRUE(store.spawn(floating(0, 1 + i % 10)));
    EXPECT_EQ(store.live(), 100U);
    for (std::uint32_t t = 1; t <= 10; ++t) {
        store.retire(t);
        EXPECT_EQ(store.live(), 100U - 10U * t) << t;
        std::uint32_t seen = 0;
        store.for_each_live(t, [&](const Particle& p) {
            EXPECT_GT(p.death_tick, t);
            ++seen;
        });
        EXPECT_EQ(seen, store.live());
    }
    EXPECT_EQ(store.chunks_held(), 0U) << "every particle dead: the chunk went back";
    EXPECT_EQ(pool.chunks_in_use(), 0U);
}

TEST(ParticleStore, ChunksGoBackOnlyWhenAllTheirParticlesAreDead) {
    ParticlePool pool{8 * ParticlePool::chunk_particles};
    ParticleStore store{pool, 8, 600};
    // One long-lived particle, then a chunk and a half of short-lived ones.
    ASSERT_TRUE(store.spawn(floating(0, 500)));
    for (std::uint32_t i = 0; i < ParticlePool::chunk_particles * 3 / 2; ++i) {
        ASSERT_TRUE(store.spawn(floating(0, 2)));
    }
    EXPECT_EQ(store.chunks_held(), 2U);
    store.retire(2);
    EXPECT_EQ(store.live(), 1U);
    EXPECT_EQ(store.chunks_held(), 2U) << "the first chunk holds the long-lived one";
    store.retire(500);
    EXPECT_EQ(store.live(), 0U);
    EXPECT_EQ(store.chunks_held(), 0U);
}

TEST(ParticleStore, AFullPoolRefusesBirthsAndCountsThem) {
    ParticlePool pool{2 * ParticlePool::chunk_particles};
    ParticleStore a{pool, 8, 600};
    ParticleStore b{pool, 8, 600};
    std::uint32_t made = 0;
    for (std::uint32_t i = 0; i < 3 * ParticlePool::chunk_particles; ++i) {
        made += a.spawn(floating(0, 100)) ? 1U : 0U;
    }
    EXPECT_EQ(made, 2 * ParticlePool::chunk_particles);
    EXPECT_EQ(a.refused(), ParticlePool::chunk_particles);
    EXPECT_FALSE(b.spawn(floating(0, 100))) << "the pool is shared";
    EXPECT_EQ(b.refused(), 1U);
    a.retire(100);
    EXPECT_TRUE(b.spawn(floating(100, 200))) << "room again once a's chunks went back";
}

TEST(ParticleStore, AStoreRingHoldsAtMostItsChunks) {
    ParticlePool pool{16 * ParticlePool::chunk_particles};
    ParticleStore store{pool, 2, 600};
    std::uint32_t made = 0;
    for (std::uint32_t i = 0; i < 3 * ParticlePool::chunk_particles; ++i) {
        made += store.spawn(floating(0, 100)) ? 1U : 0U;
    }
    EXPECT_EQ(made, 2 * ParticlePool::chunk_particles);
    EXPECT_EQ(store.refused(), ParticlePool::chunk_particles);
    EXPECT_EQ(store.live(), made) << "nothing accepted is lost";
}

TEST(ParticleStore, BirthsOfATickAcrossChunksTheNewestAndOlderOnes) {
    // 100 births a tick: a tick's births straddle chunks of 256 every few ticks.
    ParticlePool pool{1 << 16};
    ParticleStore store{pool, 64, 600};
    for (std::uint32_t t = 0; t < 10; ++t) {
        store.retire(t);
        for (std::uint32_t i = 0; i < 100; ++i) {
            ASSERT_TRUE(store.spawn(floating(t, t + 50, float(t * 1000 + i))));
        }
    }
    const auto births_at = [&](std::uint32_t tick) {
        std::vector<float> xs;
        store.for_each_birth(tick, [&](const Particle& p) { xs.push_back(p.x0); });
        return xs;
    };
    for (const std::uint32_t tick : {9U, 7U, 2U, 0U}) {  // the newest, then older ticks
        std::vector<float> expected;
        for (std::uint32_t i = 0; i < 100; ++i) expected.push_back(float(tick * 1000 + i));
        EXPECT_EQ(births_at(tick), expected) << "tick " << tick;
    }
    EXPECT_TRUE(births_at(10).empty()) << "no births at a tick not yet spawned";
    // A tick with no births after some: the newest births are not this tick's.
    store.retire(10);
    EXPECT_TRUE(births_at(10).empty());
}

TEST(ParticleStore, BirthsOfATickAndMovingIntoAnotherStore) {
    ParticlePool pool{1 << 16};
    ParticleStore store{pool, 8, 600};
    for (std::uint32_t t = 0; t < 5; ++t) {
        store.retire(t);
        for (std::uint32_t i = 0; i < 3; ++i)
            ASSERT_TRUE(store.spawn(floating(t, t + 3, float(t))));
    }
    std::vector<float> born;
    store.for_each_birth(4, [&](const Particle& p) { born.push_back(p.x0); });
    EXPECT_EQ(born, (std::vector<float>{4.0F, 4.0F, 4.0F}));
    ParticleStore bigger{pool, 32, 600};
    store.move_into(bigger, 4);
    EXPECT_EQ(store.live(), 0U);
    EXPECT_EQ(store.chunks_held(), 0U);
    std::vector<std::uint32_t> births;
    bigger.for_each_live(4, [&](const Particle& p) { births.push_back(p.birth_tick); });
    // Alive at tick 4: born at 2, 3 and 4 (death birth + 3), in birth order.
    EXPECT_EQ(births, (std::vector<std::uint32_t>{2, 2, 2, 3, 3, 3, 4, 4, 4}));
    EXPECT_EQ(bigger.live(), 9U);
    bigger.retire(5);
    EXPECT_EQ(bigger.live(), 6U);
}

TEST(ParticleStore, ThePoolReusesTheChunkFreedLast) {
    ParticlePool pool{4 * ParticlePool::chunk_particles};
    ParticleStore store{pool, 4, 600};
    ASSERT_TRUE(store.spawn(floating(0, 1)));
    store.retire(1);
    ASSERT_TRUE(store.spawn(floating(1, 2)));
    EXPECT_EQ(pool.chunks_in_use(), 1U);
    EXPECT_EQ(pool.budget_particles(), 4U * ParticlePool::chunk_particles);
}

}  // namespace
}  // namespace wake::model
