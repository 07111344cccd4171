// Snapshot → wire: FLOAT32 and INT16 round trips, runs, resolution clamping, the vessel
// filter, the per-tick frame cache, and what a particle costs on the wire.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <limits>
#include <random>

#include "stream/encoder.hpp"
#include "stream/round.hpp"
#include "stream/wire.hpp"
#include "stream_test_support.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {
namespace {

using testing::SyntheticWake;

void expect_runs_equal(const SnapshotVessel& v, const v1::ParticleFrame_VesselParticles& w) {
    ASSERT_EQ(static_cast<std::size_t>(w.runs_size()), v.runs.size());
    for (std::size_t i = 0; i < v.runs.size(); ++i) {
        const auto& r = w.runs(static_cast<int>(i));
        EXPECT_EQ(static_cast<int>(r.emitter()), static_cast<int>(v.runs[i].emitter)) << i;
        EXPECT_EQ(r.count(), v.runs[i].count) << i;
        EXPECT_EQ(r.age_s(), v.runs[i].age_s) << i;
    }
}

// The quantizers' rounding is nearbyint's, value for value: ties to even, either sign, near
// and past 2^51 and 2^52 where it hands over, and what is not finite.
TEST(StreamEncoder, RoundToEvenIsNearbyint) {
    const auto same = [](double v) {
        const double want = std::nearbyint(v);
        const double got = round_to_even(v);
        return (std::isnan(want) && std::isnan(got)) || got == want;
    };
    constexpr double two51 = 2251799813685248.0;
    for (const double v : {0.5,
                           1.5,
                           2.5,
                           -0.5,
                           -1.5,
                           -2.5,
                           0.49999999999999994,
                           -0.0,
                           0.0,
                           1e-300,
                           two51 - 0.5,
                           two51 - 1.5,
                           -(two51 - 0.5),
                           two51,
                           two51 + 0.5,
                           two51 + 1.5,
                           -(two51 + 0.5),
                           2.0 * two51,
                           2.0 * two51 + 1.0,
                           3.0 * two51 + 2.0,
                           1e300,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
        EXPECT_TRUE(same(v)) << v;
    }
    std::mt19937_64 rng{42};
    std::uniform_real_distribution<double> small{-70000.0, 70000.0};
    std::uniform_int_distribution<std::int64_t> ties{-(std::int64_t{1} << 40),
                                                     std::int64_t{1} << 40};
    std::uniform_int_distribution<int> exponent{-60, 60};
    int wrong = 0;
    for (int k = 0; k < 200000; ++k) {
        const double tie = static_cast<double>(ties(rng)) + 0.5;
        const double any = std::ldexp(small(rng), exponent(rng));
        wrong += same(small(rng)) ? 0 : 1;
        wrong += same(tie) ? 0 : 1;
        wrong += same(any) ? 0 : 1;
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(round_to_even(2.5), 2.0);
    EXPECT_EQ(round_to_even(-3.5), -4.0);
}

TEST(StreamEncoder, Float32RoundTripIsExact) {
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 1000;
    w.bow = 300;
    w.stern = 200;
    const SnapshotVessel& v = testing::add_vessel(snap, "a", w);
    v1::ParticleFrame_VesselParticles out;
    encode_particles(v, {Encoding::float32, 0.05F}, out);
    EXPECT_EQ(out.key(), "a");
    EXPECT_EQ(out.encoding(), v1::ENCODING_FLOAT32);
    EXPECT_EQ(out.positions().size(), v.particle_count() * 12);
    expect_runs_equal(v, out);
    std::vector<float> xyz;
    ASSERT_EQ(decode_positions(out, xyz), PositionsError::none);
    EXPECT_EQ(xyz, v.xyz);
}

// Fuzzing found memcpy called with null pointers here (UBSan: "null pointer passed as
// argument 2, which is declared to never be null"): an empty positions string or xyz vector
// may have a null data(). Only the dev preset's UBSan sees it; the results are checked in
// every build.
TEST(StreamEncoder, Float32OfNoParticlesEncodesAndDecodesToNothing) {
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 0;
    w.bow = 0;
    w.stern = 0;
    const SnapshotVessel& v = testing::add_vessel(snap, "empty", w);
    ASSERT_EQ(v.particle_count(), 0U);
    v1::ParticleFrame_VesselParticles out;
    encode_particles(v, {Encoding::float32, 0.05F}, out);
    EXPECT_TRUE(out.positions().empty());
    std::vector<float> xyz{1.0F};
    EXPECT_EQ(decode_positions(out, xyz), PositionsError::none);
    EXPECT_TRUE(xyz.empty());
}

// What a server sent wake-tap: size prefix 04, then a ServerMessage whose ParticleFrame holds
// one vessel with every field at its default (FLOAT32, no runs, no positions).
// tests/fuzz/regressions/server_message/float32-vessel-without-particles replays it too.
TEST(StreamEncoder, TheFuzzersEmptyFloat32VesselDecodes) {
    const std::uint8_t bytes[] = {0x04, 0x12, 0x02, 0x1a, 0x00};
    FrameReader r{max_server_message_bytes};
    const auto space = r.prepare(sizeof bytes);
    std::copy(std::begin(bytes), std::end(bytes), space.begin());
    r.commit(sizeof bytes);
    const FrameReader::Next n = r.next();
    ASSERT_EQ(n.status, FrameReader::Status::message);
    v1::ServerMessage msg;
    ASSERT_TRUE(msg.ParseFromArray(n.body.data(), static_cast<int>(n.body.size())));
    ASSERT_TRUE(msg.has_particles());
    ASSERT_EQ(msg.particles().vessels_size(), 1);
    std::vector<float> xyz;
    EXPECT_EQ(decode_positions(msg.particles().vessels(0), xyz), PositionsError::none);
    EXPECT_TRUE(xyz.empty());
}

TEST(StreamEncoder, RunCountsBeyondThePositionBytesAreRejectedBeforeAnyAllocation) {
    struct Case {
        const char* legend;
        v1::Encoding encoding;
        int runs;
        std::uint32_t count;
        std::size_t positions_bytes;
    };
    const Case cases[] = {
        {"FLOAT32, 4e9 particles in 12 bytes", v1::ENCODING_FLOAT32, 1, 4000000000U, 12},
        {"FLOAT32, 1000 runs of 4e9", v1::ENCODING_FLOAT32, 1000, 4000000000U, 12},
        {"INT16, 4e9 particles in 9 bytes", v1::ENCODING_INT16, 1, 4000000000U, 9},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        v1::ParticleFrame_VesselParticles in;
        in.set_encoding(c.encoding);
        in.set_resolution_m(0.05F);
        in.mutable_positions()->resize(c.positions_bytes);
        for (int i = 0; i < c.runs; ++i) in.add_runs()->set_count(c.count);
        std::vector<float> xyz;
        EXPECT_EQ(decode_positions(in, xyz), PositionsError::size_mismatch);
        EXPECT_TRUE(xyz.empty());
        EXPECT_EQ(xyz.capacity(), 0U);
    }
}

struct Int16Case {
    const char* legend;
    double extent_m;       // horizontal spread of the particles
    float requested_m;     // subscribed resolution
    float expected_min_m;  // resolution at least this
    float expected_max_m;  // and at most this
};

TEST(StreamEncoder, Int16RoundTripIsWithinHalfAQuantum) {
    const Int16Case cases[] = {
        {"600 m wake at 5 cm: fits as asked", 600.0, 0.05F, 0.05F, 0.05F},
        {"20 m of bow spray at 1 mm: fits as asked", 20.0, 0.001F, 0.001F, 0.001F},
        {"100 m at 1 mm: raised to fit ±32767", 100.0, 0.001F, 0.0015F, 0.00154F},
        {"4 km of wake at 5 cm: raised to about 6.1 cm", 4000.0, 0.05F, 0.061F, 0.0611F},
        {"a vessel 3 km from the origin, 300 m wake: the origin absorbs the offset", 300.0, 0.01F,
         0.01F, 0.01F},
    };
    for (const Int16Case& c : cases) {
        SCOPED_TRACE(c.legend);
        Snapshot snap;
        SyntheticWake w;
        w.ship_wave = 3000;
        w.bow = 500;
        w.stern = 700;
        w.extent_m = c.extent_m;
        w.centre_east_m = 3000.0;
        const SnapshotVessel& v = testing::add_vessel(snap, "b", w);
        for (const Encoding e : {Encoding::int16, Encoding::int16_delta}) {
            SCOPED_TRACE(e == Encoding::int16 ? "INT16" : "INT16_DELTA");
            v1::ParticleFrame_VesselParticles out;
            encode_particles(v, {e, c.requested_m}, out);
            if (e == Encoding::int16) {
                EXPECT_EQ(out.encoding(), v1::ENCODING_INT16);
                EXPECT_EQ(out.positions().size(), v.particle_count() * 6);
            } else {
                EXPECT_EQ(out.encoding(), v1::ENCODING_INT16_DELTA);
                // 1 to 3 varint bytes per delta-coded value.
                EXPECT_GE(out.positions().size(), v.particle_count() * 3);
                EXPECT_LE(out.positions().size(), v.particle_count() * 9);
            }
            EXPECT_GE(out.resolution_m(), c.expected_min_m);
            EXPECT_LE(out.resolution_m(), c.expected_max_m);
            expect_runs_equal(v, out);
            std::vector<float> xyz;
            ASSERT_EQ(decode_positions(out, xyz), PositionsError::none);
            ASSERT_EQ(xyz.size(), v.xyz.size());
            // Half a quantum, plus the float rounding of a position a few kilometres out.
            const double tolerance = 0.5 * static_cast<double>(out.resolution_m()) +
                                     1e-3 * static_cast<double>(out.resolution_m()) + 5e-4;
            double worst = 0.0;
            for (std::size_t i = 0; i < xyz.size(); ++i) {
                worst = std::max(worst, std::abs(static_cast<double>(xyz[i]) - v.xyz[i]));
            }
            EXPECT_LE(worst, tolerance);
        }
    }
}

TEST(StreamEncoder, Int16OfNoParticlesOrOneIsExactEnough) {
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 0;
    w.bow = 0;
    w.stern = 1;
    testing::add_vessel(snap, "one", w);
    w.stern = 0;
    testing::add_vessel(snap, "none", w);
    for (const SnapshotVessel* v : {&snap.vessels()[0], &snap.vessels()[1]}) {
        SCOPED_TRACE(v->key);
        v1::ParticleFrame_VesselParticles out;
        encode_particles(*v, {Encoding::int16, 0.05F}, out);
        EXPECT_EQ(out.resolution_m(), 0.05F);
        std::vector<float> xyz;
        ASSERT_EQ(decode_positions(out, xyz), PositionsError::none);
        ASSERT_EQ(xyz.size(), v->xyz.size());
        for (std::size_t i = 0; i < xyz.size(); ++i) EXPECT_NEAR(xyz[i], v->xyz[i], 1e-3);
    }
}

struct ClampCase {
    const char* legend;
    float requested_m;
    float expected_m;
};

TEST(StreamEncoder, ResolutionIsClampedToASaneRange) {
    const ClampCase cases[] = {
        {"absent (0): the default", 0.0F, 0.05F},
        {"negative: the default", -1.0F, 0.05F},
        {"NaN: the default", std::numeric_limits<float>::quiet_NaN(), 0.05F},
        {"0.1 mm: raised to 1 mm", 0.0001F, 0.001F},
        {"2 cm: a step, as asked", 0.02F, 0.02F},
        {"1 mm: a step, as asked", 0.001F, 0.001F},
        {"1.1 mm: up to the next step, 2 mm", 0.0011F, 0.002F},
        {"3 cm: up to 5 cm", 0.03F, 0.05F},
        {"5.1 cm: up to 10 cm", 0.051F, 0.1F},
        {"30 cm: up to 50 cm", 0.3F, 0.5F},
        {"5 m: lowered to 1 m", 5.0F, 1.0F},
        {"infinite: lowered to 1 m", std::numeric_limits<float>::infinity(), 1.0F},
    };
    for (const ClampCase& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(clamp_resolution_m(c.requested_m), c.expected_m);
    }
}

TEST(StreamEncoder, ACrowdOfResolutionsSharesTheSteps) {
    // 64 subscribers each asking for a different quantum once cost one encoding each, and a
    // 54 ms tick; rounded to the 1-2-5 steps they share at most ten.
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 300;
    w.bow = 50;
    w.stern = 50;
    testing::add_vessel(snap, "v", w);
    FrameEncoder enc;
    enc.begin_tick(snap);
    for (int i = 0; i < 64; ++i) {
        const float requested_m = 0.001F + 0.0155F * static_cast<float>(i);
        (void)enc.particle_frame({}, {Encoding::int16_delta, requested_m});
    }
    EXPECT_LE(enc.messages_encoded(), 10U);
    EXPECT_GE(enc.messages_encoded(), 5U) << "the steps between 1 mm and 1 m are all in use";
}

struct FilterCase {
    const char* legend;
    std::vector<std::string> keys;
    std::string_view key;
    bool admitted;
};

TEST(StreamEncoder, VesselFilterAdmitsOnlyListedKeys) {
    const FilterCase cases[] = {
        {"empty filter admits all", {}, "anything", true},
        {"listed key", {"tug", "ferry"}, "ferry", true},
        {"unlisted key", {"tug", "ferry"}, "tanker", false},
        {"prefix of a listed key", {"ferry"}, "fer", false},
        {"duplicates collapse", {"a", "a", "b"}, "b", true},
    };
    for (const FilterCase& c : cases) {
        SCOPED_TRACE(c.legend);
        EXPECT_EQ(VesselFilter{c.keys}.admits(c.key), c.admitted);
    }
    EXPECT_EQ(VesselFilter({"b", "a", "b"}), VesselFilter({"a", "b"}));
}

TEST(StreamEncoder, FleetStateCarriesEveryFieldOfAdmittedVessels) {
    Snapshot snap;
    snap.time_s = 12.5;
    snap.tick = 750;
    snap.origin_lat_deg = 50.8;
    snap.origin_lon_deg = -1.1;
    SyntheticWake w;
    w.ship_wave = w.bow = w.stern = 10;
    testing::add_vessel(snap, "a", w);
    SnapshotVessel& b = testing::add_vessel(snap, "bb", w);
    b.stale = true;
    b.sources = {"bridge-udp", "ais"};
    testing::add_vessel(snap, "ccc", w);
    v1::FleetState out;
    encode_fleet_state(snap, VesselFilter{{"ccc", "bb"}}, out);
    EXPECT_EQ(out.time_s(), 12.5);
    EXPECT_EQ(out.tick(), 750U);
    EXPECT_EQ(out.origin_lat_deg(), 50.8);
    EXPECT_EQ(out.origin_lon_deg(), -1.1);
    ASSERT_EQ(out.vessels_size(), 2);
    const auto& v = out.vessels(0);  // snapshot order, not filter order
    EXPECT_EQ(v.key(), "bb");
    EXPECT_EQ(v.mmsi(), 235000002U);
    EXPECT_EQ(v.name(), "Vessel bb");
    EXPECT_EQ(v.lat_deg(), 50.8);
    EXPECT_EQ(v.lon_deg(), -1.1);
    EXPECT_EQ(v.east_m(), 1000.0);
    EXPECT_EQ(v.north_m(), -500.0);
    EXPECT_EQ(v.heading_deg(), 90.0);
    EXPECT_EQ(v.speed_kn(), 15.0);
    EXPECT_EQ(v.length_m(), 120.0);
    EXPECT_EQ(v.beam_m(), 20.0);
    EXPECT_EQ(v.age_s(), 0.25);
    EXPECT_TRUE(v.stale());
    ASSERT_EQ(v.sources_size(), 2);
    EXPECT_EQ(v.sources(1), "ais");
    EXPECT_EQ(out.vessels(1).key(), "ccc");
}

TEST(StreamEncoder, FrameBytesAreDelimitedServerMessages) {
    Snapshot snap;
    snap.tick = 9;
    SyntheticWake w;
    w.ship_wave = 2000;
    testing::add_vessel(snap, "a", w);
    FrameEncoder enc;
    enc.begin_tick(snap);
    const SharedBytes fleet = enc.fleet_state({});
    const SharedBytes particles = enc.particle_frame({}, {Encoding::int16, 0.05F});
    for (const auto& [bytes, is_fleet] : {std::pair{fleet, true}, std::pair{particles, false}}) {
        SCOPED_TRACE(is_fleet ? "fleet" : "particles");
        FrameReader r{max_server_message_bytes};
        const auto space = r.prepare(bytes->size());
        std::copy(bytes->begin(), bytes->end(), space.begin());
        r.commit(bytes->size());
        const FrameReader::Next n = r.next();
        ASSERT_EQ(n.status, FrameReader::Status::message);
        EXPECT_EQ(r.buffered(), 0U);  // exactly one message
        v1::ServerMessage msg;
        ASSERT_TRUE(msg.ParseFromArray(n.body.data(), static_cast<int>(n.body.size())));
        if (is_fleet) {
            ASSERT_TRUE(msg.has_fleet());
            EXPECT_EQ(msg.fleet().tick(), 9U);
        } else {
            ASSERT_TRUE(msg.has_particles());
            EXPECT_EQ(msg.particles().tick(), 9U);
            ASSERT_EQ(msg.particles().vessels_size(), 1);
            EXPECT_EQ(msg.particles().vessels(0).encoding(), v1::ENCODING_INT16);
        }
    }
}

TEST(StreamEncoder, EncodesEachDistinctRequestOncePerTick) {
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 500;
    testing::add_vessel(snap, "a", w);
    testing::add_vessel(snap, "b", w);
    FrameEncoder enc;
    enc.begin_tick(snap);
    const VesselFilter all;
    const VesselFilter only_a{{"a"}};
    const SharedBytes f1 = enc.fleet_state(all);
    EXPECT_EQ(enc.fleet_state(VesselFilter{}), f1) << "same request, same bytes";
    EXPECT_NE(enc.fleet_state(only_a), f1) << "another filter, another message";
    const SharedBytes p1 = enc.particle_frame(all, {Encoding::int16, 0.05F});
    EXPECT_EQ(enc.particle_frame(all, {Encoding::int16, 0.05F}), p1);
    EXPECT_EQ(enc.particle_frame(all, {Encoding::int16, 0.0F}), p1) << "0 is the default 0.05";
    EXPECT_NE(enc.particle_frame(all, {Encoding::int16, 0.02F}), p1);
    const SharedBytes p2 = enc.particle_frame(all, {Encoding::float32, 0.05F});
    EXPECT_EQ(enc.particle_frame(all, {Encoding::float32, 0.5F}), p2)
        << "FLOAT32 ignores the resolution";
    EXPECT_EQ(enc.messages_encoded(), 5U);
    EXPECT_LT(p1->size(), p2->size());

    snap.tick = 1;
    enc.begin_tick(snap);
    EXPECT_NE(enc.fleet_state(all), f1) << "a new tick encodes afresh";
    EXPECT_EQ(enc.messages_encoded(), 6U);
    EXPECT_EQ(f1.use_count(), 1) << "the old tick's bytes now belong to their holders";
}

struct DecodeRejectCase {
    const char* legend;
    v1::Encoding encoding;
    float resolution_m;
    std::size_t positions_bytes;
    PositionsError expected;
};

TEST(StreamEncoder, Int16VarintsRunningPastTheEndAreRejected) {
    v1::ParticleFrame_VesselParticles in;
    in.set_encoding(v1::ENCODING_INT16_DELTA);
    in.set_resolution_m(0.05F);
    in.mutable_positions()->assign(30, '\x80');  // continuation bits, never an end
    in.add_runs()->set_count(10);
    std::vector<float> xyz;
    EXPECT_EQ(decode_positions(in, xyz), PositionsError::size_mismatch);
    EXPECT_TRUE(xyz.empty());
}

TEST(StreamEncoder, DecodeRejectsInconsistentPositions) {
    const DecodeRejectCase cases[] = {
        {"FLOAT32 one byte short", v1::ENCODING_FLOAT32, 0.0F, 10 * 12 - 1,
         PositionsError::size_mismatch},
        {"INT16_DELTA over 3 bytes a value", v1::ENCODING_INT16_DELTA, 0.05F, 10 * 9 + 1,
         PositionsError::size_mismatch},
        {"INT16_DELTA under a byte a value", v1::ENCODING_INT16_DELTA, 0.05F, 10 * 3 - 1,
         PositionsError::size_mismatch},
        {"INT16_DELTA with bytes left after the last value", v1::ENCODING_INT16_DELTA, 0.05F,
         10 * 3 + 1, PositionsError::size_mismatch},
        {"INT16_DELTA without a resolution", v1::ENCODING_INT16_DELTA, 0.0F, 10 * 3,
         PositionsError::bad_resolution},
        {"INT16 with a negative resolution", v1::ENCODING_INT16, -0.05F, 10 * 6,
         PositionsError::bad_resolution},
        {"INT16 one byte short of 6 a particle", v1::ENCODING_INT16, 0.05F, 10 * 6 - 1,
         PositionsError::size_mismatch},
        {"INT16 given INT16_DELTA's 3 bytes a particle", v1::ENCODING_INT16, 0.05F, 10 * 3,
         PositionsError::size_mismatch},
        {"an encoding from the future", static_cast<v1::Encoding>(9), 0.05F, 10 * 3,
         PositionsError::unknown_encoding},
        {"consistent INT16_DELTA: 30 zero deltas", v1::ENCODING_INT16_DELTA, 0.05F, 10 * 3,
         PositionsError::none},
        {"consistent INT16: 30 zeros", v1::ENCODING_INT16, 0.05F, 10 * 6, PositionsError::none},
    };
    for (const DecodeRejectCase& c : cases) {
        SCOPED_TRACE(c.legend);
        v1::ParticleFrame_VesselParticles in;
        in.set_encoding(c.encoding);
        in.set_resolution_m(c.resolution_m);
        in.mutable_positions()->resize(c.positions_bytes);
        auto* run = in.add_runs();
        run->set_count(4);
        run = in.add_runs();
        run->set_count(6);
        std::vector<float> xyz;
        EXPECT_STREQ(positions_error_name(decode_positions(in, xyz)),
                     positions_error_name(c.expected));
    }
}

TEST(StreamEncoder, AVesselWithoutParticlesDecodesToNone) {
    // Found by fuzzing the client: the ServerMessage `12 02 1a 00` (after its size prefix 04),
    // particles { vessels { } }, a FLOAT32 vessel with no particles, made decode_positions
    // hand memcpy a null pointer. Every encoding must decode it to nothing, and an empty
    // vessel must encode as well.
    const std::string bytes{"\x12\x02\x1a\x00", 4};
    v1::ServerMessage msg;
    ASSERT_TRUE(msg.ParseFromString(bytes));
    ASSERT_EQ(msg.particles().vessels_size(), 1);
    std::vector<float> xyz{1.0F};
    EXPECT_EQ(decode_positions(msg.particles().vessels(0), xyz), PositionsError::none);
    EXPECT_TRUE(xyz.empty());
    for (const Encoding e : {Encoding::float32, Encoding::int16, Encoding::int16_delta}) {
        SnapshotVessel empty;
        empty.key = "empty";
        v1::ParticleFrame_VesselParticles out;
        encode_particles(empty, {e, 0.05F}, out);
        EXPECT_TRUE(out.positions().empty());
        EXPECT_EQ(decode_positions(out, xyz), PositionsError::none);
        EXPECT_TRUE(xyz.empty());
    }
}

TEST(StreamEncoder, FleetStateLeavesOutWhatIsNotKnown) {
    // A vessel heard only through AIS static data, and one with a position but no heading or
    // speed yet: absent fields, never 0 (which would read as "at the origin, heading north").
    Snapshot snap;
    const SyntheticWake none{.ship_wave = 0, .bow = 0, .stern = 0};
    SnapshotVessel& ghost = testing::add_vessel(snap, "static-only", none);
    ghost.has_position = false;
    ghost.has_heading = false;
    ghost.has_speed = false;
    SnapshotVessel& placed = testing::add_vessel(snap, "no-heading", none);
    placed.has_heading = false;
    placed.has_speed = false;
    v1::FleetState out;
    encode_fleet_state(snap, {}, out);
    ASSERT_EQ(out.vessels_size(), 2);
    const auto& g = out.vessels(0);
    EXPECT_FALSE(g.has_lat_deg() || g.has_lon_deg() || g.has_east_m() || g.has_north_m());
    EXPECT_FALSE(g.has_heading_deg() || g.has_speed_kn());
    EXPECT_EQ(g.name(), "Vessel static-only") << "what is known is still sent";
    const auto& p = out.vessels(1);
    EXPECT_TRUE(p.has_lat_deg() && p.has_lon_deg() && p.has_east_m() && p.has_north_m());
    EXPECT_FALSE(p.has_heading_deg());
    EXPECT_FALSE(p.has_speed_kn());
}

TEST(StreamEncoder, BytesPerParticleOnA50000ParticleVessel) {
    // 60 Hz batches: 250 ship-wave, 67 bow and 25 stern particles a tick, as a vessel at its
    // reference speed spawns them, spread over a 600 m box.
    Snapshot snap;
    const SnapshotVessel& v = testing::add_vessel(snap, "container-ship", SyntheticWake{});
    ASSERT_EQ(v.particle_count(), 50000U);
    FrameEncoder enc;
    enc.begin_tick(snap);
    const double int16 =
        static_cast<double>(enc.particle_frame({}, {Encoding::int16_delta, 0.05F})->size()) /
        50000.0;
    const double int16_fixed =
        static_cast<double>(enc.particle_frame({}, {Encoding::int16, 0.05F})->size()) / 50000.0;
    const double float32 =
        static_cast<double>(enc.particle_frame({}, {Encoding::float32, 0.0F})->size()) / 50000.0;
    std::cout << "bytes per particle, 50000 particles in " << v.runs.size() << " runs: int16 "
              << int16 << ", float32 " << float32 << '\n';
    RecordProperty("int16_bytes_per_particle", std::to_string(int16));
    RecordProperty("float32_bytes_per_particle", std::to_string(float32));
    // Delta-coded int16 positions (a run's particles lie close together) plus the runs (about
    // 11 bytes each) and the vessel header: within the 6-byte target, even on this synthetic
    // wake spread uniformly over its box.
    EXPECT_GE(int16, 3.0);
    EXPECT_LE(int16, 6.0);
    // Fixed triplets: exactly 6 bytes a particle, plus the same runs and header.
    EXPECT_GE(int16_fixed, 6.0);
    EXPECT_LE(int16_fixed, 6.25);
    EXPECT_GE(float32, 12.0);
    EXPECT_LE(float32, 12.25);
}

}  // namespace
}  // namespace wake::stream
