// Births mode from the server's side: the births encoding against the decoder (every position
// a client evaluates within the quantum, FLOAT32 exact), continuity from one fill to the next,
// the encoder's per-tick cache, and the server over loopback with a real model fleet: births
// clients rebuild exactly the full frames a frames client gets at the same ticks, through turns,
// a speed change, a new vessel, a stale and a removed one, a refit and a particle budget
// squeeze; a stalled births client loses whole ticks and starts again from a live set.
#include <gtest/gtest.h>

#include <map>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "frame_compare.hpp"
#include "model/fleet.hpp"
#include "model/vessel_class.hpp"
#include "stream/births_encoder.hpp"
#include "stream/client/births.hpp"
#include "stream/client/frame_pairer.hpp"
#include "stream/stream_client.hpp"
#include "stream/stream_server.hpp"
#include "stream_test_support.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {
namespace {

using namespace std::chrono_literals;
constexpr auto timeout = 5s;

/// Built-in classes, with the default one going stale after 1 s and removed after 2 s so that
/// a test sees both within a few seconds.
std::vector<model::VesselClass> quick_classes() {
    std::vector<model::VesselClass> classes = model::builtin_vessel_classes();
    for (model::VesselClass& c : classes) {
        c.stale_after_s = 1.0;
        c.remove_after_s = 2.0;
    }
    return classes;
}

using testing::pose;

model::VesselObservation motion(double t, double kn, double turn_deg_s) {
    model::VesselObservation o;
    o.time_s = t;
    o.speed_mps = kn * model::knot_mps;
    o.rate_of_turn_radps = turn_deg_s * model::deg_to_rad;
    return o;
}

model::VesselObservation keep_alive(double t) {
    model::VesselObservation o;
    o.time_s = t;
    return o;
}

/// The scenario every fleet test here plays, tick by tick: "a" sails east at 12 kn, turns to
/// port at 3°/s from 1 s, speeds up to 16 kn at 2 s and is measured shorter at 3.3 s (its
/// stores are refitted); "b" is heard until 1 s (stale from 2 s, removed from 3 s); "c" appears
/// at 1.5 s.
void script(model::Fleet& fleet, int k) {
    const double t = fleet.time_s();
    if (k == 0) {
        fleet.vessel("a", "default").vessel().observe(pose(t, 0.0, 0.0, 90.0, 12.0));
        fleet.vessel("b", "tug").vessel().observe(pose(t, 400.0, 300.0, 0.0, 9.0));
    }
    if (k == 60) fleet.observe("a", motion(t, 12.0, -3.0));
    if (k == 120) fleet.observe("a", motion(t, 16.0, -3.0));
    if (k == 200) {
        model::VesselObservation shorter = keep_alive(t);
        shorter.length_m = 30.0;
        shorter.beam_m = 8.0;
        fleet.observe("a", shorter);
    }
    if (k == 90) fleet.vessel("c", "ferry").vessel().observe(pose(t, -300.0, 200.0, 45.0, 14.0));
    fleet.observe("a", keep_alive(t));
    if (k < 60) fleet.observe("b", keep_alive(t));
    if (k > 90) fleet.observe("c", keep_alive(t));
}

/// The same tick, and every particle of `got` within `tol` metres of `want`'s, on every axis,
/// vessel by vessel with the same runs: the reconstruction is the frame, particle for particle.
::testing::AssertionResult same_frame(const v1::ParticleFrame& got, const v1::ParticleFrame& want,
                                      float tol) {
    if (got.tick() != want.tick()) {
        return ::testing::AssertionFailure() << "tick " << got.tick() << " vs " << want.tick();
    }
    return wake::testing::same_particles(got, want, tol);
}

/// The model's own frame of `fleet` at its tick, as the server's FLOAT32 ParticleFrame.
v1::ParticleFrame truth(const model::Fleet& fleet) {
    Snapshot snap;
    fill_snapshot(fleet, nullptr, snap);
    v1::ParticleFrame f;
    encode_particle_frame(snap, {}, {Encoding::float32, 0.0F}, f);
    return f;
}

// --- the encoding ---------------------------------------------------------------------------

struct RoundTrip {
    const char* legend;
    ParticleEncoding enc;
    bool live_set;
};

TEST(StreamBirths, EveryPositionAClientEvaluatesIsWithinTheQuantum) {
    const std::vector<model::VesselClass> classes = quick_classes();
    for (const RoundTrip& c : {RoundTrip{"births, 0.05 m", {Encoding::int16, 0.05F}, false},
                               RoundTrip{"live set, 0.05 m", {Encoding::int16, 0.05F}, true},
                               RoundTrip{"live set, 0.001 m", {Encoding::int16, 0.001F}, true},
                               RoundTrip{"live set, 1 m", {Encoding::int16_delta, 1.0F}, true},
                               RoundTrip{"live set, float32", {Encoding::float32, 0.0F}, true}}) {
        SCOPED_TRACE(c.legend);
        model::Fleet fleet{classes, 5};
        for (int k = 0; k < 150; ++k) {
            script(fleet, k);
            fleet.tick();
        }
        const model::WakeVessel& a = *fleet.find("a");
        const std::uint32_t tick = fleet.tick_count();
        LaunchSet set;
        if (c.live_set) {
            fill_live(a, tick, set);
        } else {
            fill_births(a, tick, set);
        }
        ASSERT_GT(set.particles.size(), 50U);
        v1::BirthsFrame_VesselBirths wire;
        encode_vessel_births("a", set, tick, fleet.clock().dt_s(), c.live_set, c.enc, wire);
        std::vector<client::Particle> got;
        std::vector<client::BirthRun> runs;
        ASSERT_EQ(client::decode_births(wire, tick, fleet.clock().dt_s(), got, runs),
                  client::BirthsError::none);
        ASSERT_EQ(got.size(), set.particles.size());
        const float res =
            c.enc.encoding == Encoding::float32 ? 0.0F : clamp_resolution_m(c.enc.resolution_m);
        const auto dt = static_cast<float>(fleet.clock().dt_s());
        double worst = 0.0;
        for (std::size_t i = 0; i < got.size(); ++i) {
            const model::Particle& p = set.particles[i];
            ASSERT_EQ(got[i].birth_tick, p.birth_tick);
            ASSERT_EQ(got[i].death_tick, p.death_tick);
            ASSERT_EQ(got[i].az, p.az) << "az is sent exactly";
            for (std::uint32_t k = p.birth_tick; k < p.death_tick; ++k) {
                const model::Particle::Position m = p.at(k, dt);
                const client::Position q = client::position_at(got[i], k, dt);
                for (const double d : {q.x - m.x, q.y - m.y, q.z - m.z}) {
                    worst = std::max(worst, std::fabs(d));
                }
            }
        }
        // Within the quantum, plus float32 rounding at a few hundred metres from the origin.
        EXPECT_LE(worst, res + 1e-4) << "worst axis error " << worst;
        if (c.enc.encoding == Encoding::float32) {
            EXPECT_EQ(worst, 0.0);
        }
        // Runs: one per emitter for births, one per emitter and birth tick for a live set.
        std::uint64_t in_runs = 0;
        for (const client::BirthRun& r : runs) in_runs += r.count;
        EXPECT_EQ(in_runs, got.size());
        if (!c.live_set) {
            EXPECT_LE(runs.size(), 3U);
        }
    }
}

TEST(StreamBirths, ABirthCostsAboutTenBytesQuantized) {
    const std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 5};
    for (int k = 0; k < 100; ++k) {
        script(fleet, k);
        fleet.tick();
    }
    LaunchSet set;
    fill_births(*fleet.find("a"), fleet.tick_count(), set);
    v1::BirthsFrame_VesselBirths q;
    encode_vessel_births("a", set, fleet.tick_count(), fleet.clock().dt_s(), false,
                         {Encoding::int16, 0.05F}, q);
    v1::BirthsFrame_VesselBirths f;
    encode_vessel_births("a", set, fleet.tick_count(), fleet.clock().dt_s(), false,
                         {Encoding::float32, 0.0F}, f);
    const double n = static_cast<double>(set.particles.size());
    ASSERT_GT(n, 100.0);
    EXPECT_LT(static_cast<double>(q.particles().size()) / n, 12.0);
    EXPECT_GE(static_cast<double>(f.particles().size()) / n, 25.0);
    EXPECT_LT(static_cast<double>(f.particles().size()) / n, 27.0);
    EXPECT_EQ(q.run_ages_size(), 0) << "births need no ages";
}

TEST(StreamBirths, BirthsContinueOnlyFromTheTickBeforeWithTheSameStores) {
    const std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 5};
    Snapshot snap;
    SnapshotContent births;
    births.positions = false;
    births.births = true;
    const auto step = [&](int k, bool fill) {
        script(fleet, k);
        fleet.tick();
        if (fill) fill_snapshot(fleet, nullptr, snap, births);
    };
    const auto continues = [&](const char* key) {
        for (const SnapshotVessel& v : snap.vessels()) {
            if (v.key == key) return v.births_continue;
        }
        ADD_FAILURE() << key << " not in the snapshot";
        return false;
    };
    step(0, true);
    EXPECT_FALSE(continues("a")) << "new to the stream";
    EXPECT_TRUE(snap.vessels()[0].has_live);
    for (int k = 1; k < 10; ++k) step(k, true);
    EXPECT_TRUE(continues("a"));
    EXPECT_FALSE(snap.vessels()[0].has_live) << "live sets only where needed";
    step(10, false);
    step(11, true);
    EXPECT_FALSE(continues("a")) << "a tick went unfilled";
    for (int k = 12; k < 200; ++k) step(k, true);
    EXPECT_TRUE(continues("a"));
    step(200, true);  // the length arrives before the tick, which refits the stores
    EXPECT_FALSE(continues("a")) << "refitted stores";
    step(201, true);
    EXPECT_TRUE(continues("a"));
    // Removed and created again under its key between two fills.
    ASSERT_TRUE(fleet.remove("a"));
    fleet.vessel("a", "default").vessel().observe(pose(fleet.time_s(), 0.0, 0.0, 90.0, 12.0));
    step(203, true);
    EXPECT_FALSE(continues("a")) << "a new vessel under the old key";
    step(204, true);
    EXPECT_TRUE(continues("a"));
}

// Live sets in turn (SnapshotContent::live_set_every): each vessel's once every `every` ticks,
// the vessels spread over the period by key, and each encoded whole beside its births where
// the fill is asked for live parts.
TEST(StreamBirths, LiveSetsInTurnComeOncePerPeriodPerVessel) {
    constexpr std::uint32_t every = 7;
    std::map<std::uint64_t, int> due;  // tick mod every → keys due then
    for (int k = 0; k < 70; ++k) {
        const std::string key = "mmsi:" + std::to_string(244000000 + k);
        int turns = 0;
        for (std::uint64_t tick = 1000; tick < 1000 + 3 * every; ++tick) {
            if (live_set_turn(key, tick, every)) {
                ++turns;
                ++due[tick % every];
            }
        }
        EXPECT_EQ(turns, 3) << key << ": once in each of three periods";
    }
    EXPECT_EQ(due.size(), every) << "the keys' turns spread over the whole period";
    EXPECT_FALSE(live_set_turn("a", 0, 0)) << "0: none";

    const std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 5};
    Snapshot snap;
    SnapshotContent content;
    content.positions = false;
    content.births = true;
    content.births_encodings = {births_encoding({Encoding::int16, 0.05F})};
    content.live_set_every = every;
    content.live_parts = true;
    int live_ticks = 0;
    for (int k = 0; k < 40; ++k) {
        script(fleet, k);
        fleet.tick();
        fill_snapshot(fleet, nullptr, snap, content);
        const SnapshotVessel& a = snap.vessels()[0];
        ASSERT_EQ(a.key, "a");
        ASSERT_EQ(a.live_parts.size(), 1U);
        const bool turn = live_set_turn("a", snap.tick, every);
        if (k > 0 && a.births_continue) {
            EXPECT_EQ(a.has_live, turn) << "tick " << snap.tick;
        }
        EXPECT_EQ(a.live_parts[0].empty(), !a.has_live);
        if (a.has_live && a.births_continue) {
            ++live_ticks;
            v1::BirthsFrame whole;
            ASSERT_TRUE(whole.ParseFromString(a.live_parts[0]));
            ASSERT_EQ(whole.vessels_size(), 1);
            EXPECT_TRUE(whole.vessels(0).live_set());
            std::uint32_t n = 0;
            for (const std::uint32_t c : whole.vessels(0).run_counts()) n += c;
            EXPECT_EQ(n, a.live.particles.size()) << "the whole live set";
        }
    }
    EXPECT_GE(live_ticks, 4) << "40 ticks hold five or six turns";
}

TEST(StreamBirths, ARecreatedVesselIsSentWhole) {
    const std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 5};
    Snapshot snap;
    SnapshotContent births;
    births.births = true;
    for (int k = 0; k < 30; ++k) {
        script(fleet, k);
        fleet.tick();
        fill_snapshot(fleet, nullptr, snap, births);
    }
    ASSERT_TRUE(fleet.remove("a"));
    fleet.vessel("a", "default").vessel().observe(pose(fleet.time_s(), 50.0, 0.0, 90.0, 12.0));
    fleet.observe("a", keep_alive(fleet.time_s()));
    fleet.tick();
    fill_snapshot(fleet, nullptr, snap, births);
    const SnapshotVessel* a = nullptr;
    for (const SnapshotVessel& v : snap.vessels()) {
        if (v.key == "a") a = &v;
    }
    ASSERT_NE(a, nullptr);
    EXPECT_FALSE(a->births_continue) << "its store counts started again";
    ASSERT_TRUE(a->has_live);
    v1::BirthsFrame f;
    encode_births_frame(snap, {}, {Encoding::int16, 0.05F}, false, f);
    bool whole = false;
    for (const auto& v : f.vessels()) {
        if (v.key() == "a") whole = v.live_set();
    }
    EXPECT_TRUE(whole);
}

TEST(StreamBirths, EachDistinctBirthsSubscriptionIsEncodedOncePerTick) {
    const std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 5};
    Snapshot snap;
    SnapshotContent all;
    all.births = true;
    all.live_sets = true;
    for (int k = 0; k < 20; ++k) {
        script(fleet, k);
        fleet.tick();
    }
    fill_snapshot(fleet, nullptr, snap, all);
    FrameEncoder enc;
    enc.begin_tick(snap);
    const SharedBytes q1 = enc.births_frame({}, {Encoding::int16, 0.05F}, false);
    const SharedBytes q2 = enc.births_frame({}, {Encoding::int16_delta, 0.04F}, false);
    EXPECT_EQ(q1, q2) << "INT16 and INT16_DELTA at one step share a quantized frame";
    const SharedBytes live = enc.births_frame({}, {Encoding::int16, 0.05F}, true);
    EXPECT_NE(live, q1);
    EXPECT_GT(live->size(), q1->size());
    const SharedBytes f32 = enc.births_frame({}, {Encoding::float32, 0.3F}, false);
    EXPECT_EQ(f32, enc.births_frame({}, {Encoding::float32, 0.0F}, false));
    EXPECT_NE(f32, enc.births_frame(VesselFilter{{"b"}}, {Encoding::float32, 0.0F}, false));
    EXPECT_EQ(enc.messages_encoded(), 4U);
}

// --- the server ---------------------------------------------------------------------------

struct Server {
    explicit Server(StreamServerOptions options = {})
        : server(io.get_executor(), {asio::ip::address_v4::loopback(), 0}, options) {
        EXPECT_FALSE(server.start());
    }
    std::unique_ptr<StreamClient> subscribed(const v1::Subscribe& sub,
                                             StreamClientOptions options = {}) {
        auto c = std::make_unique<StreamClient>(io, options);
        EXPECT_FALSE(c->connect(server.local_endpoint(), timeout));
        const std::size_t before = subscribed_count();
        EXPECT_FALSE(c->subscribe(sub, timeout));
        EXPECT_TRUE(testing::run_until(io, [&] { return subscribed_count() > before; }));
        return c;
    }
    /// Runs the handlers that are ready (the server's writes), without waiting.
    void poll() {
        if (io.stopped()) io.restart();
        io.poll();
    }
    std::size_t subscribed_count() const {
        std::size_t n = 0;
        for (const ClientStats& s : server.client_stats()) n += s.subscribed ? 1 : 0;
        return n;
    }
    asio::io_context io;
    StreamServer server;
};

v1::Subscribe births_subscription(v1::Encoding encoding, float resolution_m = 0.0F) {
    v1::Subscribe s;
    s.set_mode(v1::MODE_BIRTHS);
    s.set_encoding(encoding);
    if (resolution_m > 0.0F) s.set_resolution_m(resolution_m);
    s.set_include_particles(true);
    return s;
}

/// Reads `c` into `pairer` until it holds a frame of `tick`; false on an error or a later tick.
bool read_frame(StreamClient& c, client::FramePairer& pairer, std::uint64_t tick) {
    v1::ServerMessage m;
    for (;;) {
        if (const std::error_code ec = c.read(m, timeout)) {
            ADD_FAILURE() << "read: " << ec.message();
            return false;
        }
        if (!pairer.take(m)) continue;
        if (pairer.particles().tick() == tick) return true;
        if (pairer.particles().tick() > tick) {
            ADD_FAILURE() << "tick " << tick << " skipped";
            return false;
        }
    }
}

TEST(StreamBirths, ClientsRebuildTheFullFramesThroughTurnsNewStaleAndRefittedVessels) {
    const std::vector<model::VesselClass> classes = quick_classes();
    // A budget the three wakes cannot all have: the model thins them (level of detail).
    model::Fleet fleet{classes, 9, {}, 40U * 1024U};
    Server s;
    auto frames = s.subscribed([] {
        v1::Subscribe f;
        f.set_encoding(v1::ENCODING_FLOAT32);
        f.set_include_particles(true);
        return f;
    }());
    auto quantized = s.subscribed(births_subscription(v1::ENCODING_INT16, 0.05F));
    auto exact = s.subscribed(births_subscription(v1::ENCODING_FLOAT32));
    client::FramePairer frames_pairer;
    client::FramePairer quantized_pairer;
    client::FramePairer exact_pairer;
    Snapshot snap;
    bool saw_b_stale = false;
    bool saw_b_gone = false;
    bool saw_c = false;
    for (int k = 0; k < 260; ++k) {
        script(fleet, k);
        fleet.tick();
        fill_snapshot(fleet, nullptr, snap, s.server.content_needed());
        s.server.publish(snap);
        const std::uint64_t tick = fleet.tick_count();
        ASSERT_TRUE(read_frame(*frames, frames_pairer, tick));
        ASSERT_TRUE(read_frame(*quantized, quantized_pairer, tick));
        ASSERT_TRUE(read_frame(*exact, exact_pairer, tick));
        ASSERT_TRUE(same_frame(exact_pairer.particles(), frames_pairer.particles(), 1e-3F));
        ASSERT_TRUE(same_frame(quantized_pairer.particles(), frames_pairer.particles(), 0.051F));
        for (const auto& v : frames_pairer.fleet().vessels()) {
            saw_b_stale = saw_b_stale || (v.key() == "b" && v.stale());
            saw_c = saw_c || v.key() == "c";
        }
        saw_b_gone = saw_b_gone || (saw_b_stale && frames_pairer.fleet().vessels_size() == 2);
    }
    EXPECT_TRUE(saw_b_stale);
    EXPECT_TRUE(saw_b_gone);
    EXPECT_TRUE(saw_c);
    EXPECT_GT(fleet.thinned(), 0U) << "the budget did not squeeze";
    for (const client::FramePairer* p : {&quantized_pairer, &exact_pairer}) {
        const client::LiveSet::Stats& st = p->live_set().stats();
        EXPECT_EQ(st.resyncs, 1U) << "one live set to start, none after";
        EXPECT_EQ(st.out_of_step, 0U);
        EXPECT_EQ(st.bad_messages, 0U);
        EXPECT_GE(st.vessel_sets, 4U) << "a and b to start, c arriving and a's refit";
        EXPECT_EQ(st.vessels_dropped, 1U) << "b";
        EXPECT_GT(st.births, 10000U);
    }
    EXPECT_EQ(s.server.stats().frames_dropped, 0U);
    EXPECT_EQ(s.server.stats().live_sets_sent, 2U);
}

TEST(StreamBirths, AStalledBirthsClientLosesWholeTicksThenStartsAgainFromALiveSet) {
    const std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 9};
    StreamServerOptions options;
    options.max_queued_bytes = 64U * 1024U;
    options.send_buffer_bytes = 4096;
    Server s{options};
    StreamClientOptions small;
    small.receive_buffer_bytes = 4096;
    auto stalled = s.subscribed(births_subscription(v1::ENCODING_INT16), small);
    client::FramePairer pairer;
    Snapshot snap;
    const auto tick = [&](int k) {
        script(fleet, k);
        fleet.tick();
        fill_snapshot(fleet, nullptr, snap, s.server.content_needed());
        s.server.publish(snap);
    };
    int k = 0;
    for (; k < 30; ++k) {
        tick(k);
        ASSERT_TRUE(read_frame(*stalled, pairer, fleet.tick_count()));
    }
    ASSERT_TRUE(same_frame(pairer.particles(), truth(fleet), 0.051F));
    // It stops reading; the server goes on writing what the kernel takes, and drops.
    const auto dropped = [&] { return s.server.client_stats().at(0).frames_dropped; };
    for (; k < 600 && dropped() == 0; ++k) {
        tick(k);
        s.poll();
    }
    ASSERT_GT(dropped(), 0U) << "the stall never filled the budget";
    EXPECT_EQ(s.server.client_stats().at(0).live_sets_sent, 1U)
        << "no live set is queued behind a write that does not move";
    // It reads again, as a client does: whatever arrives, while the ticks go on, until it is
    // back in step; then every tick.
    const auto drain = [&] {
        v1::ServerMessage m;
        while (!stalled->read(m, 20ms)) (void)pairer.take(m);
    };
    for (int more = 0; more < 120 && pairer.live_set().stats().resyncs < 2; ++more, ++k) {
        tick(k);
        drain();
    }
    const client::LiveSet::Stats& st = pairer.live_set().stats();
    ASSERT_EQ(st.resyncs, 2U) << "no live set after the lost ticks";
    EXPECT_EQ(st.out_of_step, 0U) << "births arrived without the ticks they build on";
    EXPECT_EQ(st.bad_messages, 0U);
    EXPECT_EQ(s.server.client_stats().at(0).live_sets_sent, 2U);
    for (int more = 0; more < 10; ++more, ++k) {
        tick(k);
        ASSERT_TRUE(read_frame(*stalled, pairer, fleet.tick_count()));
        ASSERT_TRUE(same_frame(pairer.particles(), truth(fleet), 0.051F));
    }
    EXPECT_TRUE(pairer.live_set().in_step());
    EXPECT_EQ(st.out_of_step, 0U);
}

/// The script's fleet published tick by tick to a server with `resubscribe_interval`, and a
/// births client of every vessel subscribed to it.
struct ResubscribeRig {
    explicit ResubscribeRig(std::chrono::milliseconds interval) : s{options(interval)} {
        only_a.add_vessel_keys("a");
        c = s.subscribed(every);
    }
    static StreamServerOptions options(std::chrono::milliseconds interval) {
        StreamServerOptions o;
        o.resubscribe_interval = interval;
        return o;
    }
    void tick() {
        script(fleet, k++);
        fleet.tick();
        fill_snapshot(fleet, nullptr, snap, s.server.content_needed());
        s.server.publish(snap);
    }
    std::vector<model::VesselClass> classes = quick_classes();
    model::Fleet fleet{classes, 9};
    Server s;
    const v1::Subscribe every = births_subscription(v1::ENCODING_INT16);
    v1::Subscribe only_a = every;
    std::unique_ptr<StreamClient> c;
    client::FramePairer pairer;
    Snapshot snap;
    int k = 0;
};

// A births client that re-subscribes over and over (the same Subscribe, or two in turn) costs
// the server one live set per resubscribe_interval, not one per Subscribe: it goes on getting
// the subscription in force, in step, and a change waits for its turn.
TEST(StreamBirths, ReSubscribingCostsALiveSetAtMostOncePerInterval) {
    ResubscribeRig rig{std::chrono::hours{1}};  // nothing deferred comes due here
    model::Fleet& fleet = rig.fleet;
    Server& s = rig.s;
    const v1::Subscribe& every = rig.every;
    const v1::Subscribe& only_a = rig.only_a;
    client::FramePairer& pairer = rig.pairer;
    const int& k = rig.k;
    StreamClient* c = rig.c.get();
    const auto tick = [&] { rig.tick(); };
    const auto resubscribes = [&] {
        std::uint64_t n = 0;
        for (const std::uint64_t r : s.server.stats().resubscribes) n += r;
        return n;
    };
    for (int i = 0; i < 10; ++i) {
        tick();
        ASSERT_TRUE(read_frame(*c, pairer, fleet.tick_count()));
    }
    // Three Subscribes a tick, as a client sending one every 5 ms at 60 Hz: the same one, then
    // a change, then the one in force again.
    for (int i = 0; i < 40; ++i) {
        for (const v1::Subscribe* sub :
             std::array<const v1::Subscribe*, 3>{&every, &only_a, &every}) {
            const std::uint64_t before = resubscribes();
            ASSERT_FALSE(c->subscribe(*sub, timeout));
            ASSERT_TRUE(testing::run_until(s.io, [&] { return resubscribes() > before; }));
        }
        tick();
        ASSERT_TRUE(read_frame(*c, pairer, fleet.tick_count()));
        ASSERT_TRUE(same_frame(pairer.particles(), truth(fleet), 0.051F)) << "tick " << k;
    }
    const StreamServerStats st = s.server.stats();
    EXPECT_EQ(st.resubscribes_for(ResubscribeOutcome::unchanged), 80U);
    EXPECT_EQ(st.resubscribes_for(ResubscribeOutcome::deferred), 40U);
    EXPECT_EQ(st.resubscribes_for(ResubscribeOutcome::applied), 0U);
    EXPECT_EQ(st.live_sets_sent, 1U) << "only the first subscription's";
    EXPECT_EQ(pairer.live_set().stats().resyncs, 1U);
    EXPECT_EQ(pairer.live_set().stats().out_of_step, 0U);
    // A change left waiting stays waiting within the interval: the client still gets every
    // vessel.
    ASSERT_FALSE(c->subscribe(only_a, timeout));
    ASSERT_TRUE(testing::run_until(s.io, [&] { return resubscribes() == 121U; }));
    tick();
    ASSERT_TRUE(read_frame(*c, pairer, fleet.tick_count()));
    EXPECT_EQ(pairer.particles().vessels_size(), truth(fleet).vessels_size());
    EXPECT_GT(truth(fleet).vessels_size(), 1);
}

TEST(StreamBirths, AChangeLeftWaitingTakesEffectWhenItsIntervalIsUp) {
    const auto interval = std::chrono::milliseconds{200};
    ResubscribeRig rig{interval};
    const auto subscribed_at = std::chrono::steady_clock::now();
    model::Fleet& fleet = rig.fleet;
    Server& s = rig.s;
    const v1::Subscribe& only_a = rig.only_a;
    client::FramePairer& pairer = rig.pairer;
    StreamClient* c = rig.c.get();
    const auto tick = [&] { rig.tick(); };
    tick();
    ASSERT_TRUE(read_frame(*c, pairer, fleet.tick_count()));
    ASSERT_FALSE(c->subscribe(only_a, timeout));
    ASSERT_TRUE(testing::run_until(s.io, [&] {
        return s.server.stats().resubscribes_for(ResubscribeOutcome::deferred) == 1U;
    }));
    // Ticks go on until the change is in force: the vessels the frames carry say which.
    bool switched = false;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!switched && std::chrono::steady_clock::now() < deadline) {
        tick();
        ASSERT_TRUE(read_frame(*c, pairer, fleet.tick_count()));
        switched = pairer.particles().vessels_size() == 1;
        if (!switched) {
            EXPECT_GT(pairer.particles().vessels_size(), 1);
        }
    }
    ASSERT_TRUE(switched);
    EXPECT_GE(std::chrono::steady_clock::now() - subscribed_at, interval)
        << "the change came before its interval was up";
    EXPECT_EQ(pairer.particles().vessels(0).key(), "a");
    EXPECT_EQ(s.server.stats().live_sets_sent, 2U);
    EXPECT_EQ(pairer.live_set().stats().resyncs, 2U);
    EXPECT_EQ(pairer.live_set().stats().out_of_step, 0U);
}

TEST(StreamBirths, TheByteBudgetBoundsWhatEachClientHasQueued) {
    const std::vector<model::VesselClass> classes = quick_classes();
    // Frames of about 100 kB: a few fit the budget (one alone is always taken, whatever its
    // size).
    model::Fleet fleet{classes, 9, {}, 8U * 1024U};
    StreamServerOptions options;
    options.max_queued_frames = 1000;  // only the bytes bound the frames client here
    options.max_queued_bytes = 200U * 1024U;
    options.send_buffer_bytes = 4096;
    Server s{options};
    StreamClientOptions small;
    small.receive_buffer_bytes = 4096;
    auto frames = s.subscribed(
        [] {
            v1::Subscribe f;
            f.set_encoding(v1::ENCODING_FLOAT32);
            f.set_include_particles(true);
            return f;
        }(),
        small);
    auto births = s.subscribed(births_subscription(v1::ENCODING_INT16), small);
    Snapshot snap;
    std::size_t most_frames_queued = 0;
    std::size_t most_births_queued = 0;
    for (int k = 0; k < 240; ++k) {  // neither client reads
        script(fleet, k);
        fleet.tick();
        fill_snapshot(fleet, nullptr, snap, s.server.content_needed());
        s.server.publish(snap);
        s.poll();
        const auto st = s.server.client_stats();
        most_frames_queued = std::max(most_frames_queued, st.at(0).queued_bytes);
        most_births_queued = std::max(most_births_queued, st.at(1).queued_bytes);
    }
    const auto st = s.server.client_stats();
    EXPECT_GT(st.at(0).frames_dropped, 0U);
    EXPECT_GT(st.at(1).frames_dropped, 0U);
    EXPECT_LE(most_frames_queued, options.max_queued_bytes);
    EXPECT_LE(most_births_queued, options.max_queued_bytes);
    EXPECT_GT(most_frames_queued, options.max_queued_bytes / 2) << "the budget was not reached";
    EXPECT_EQ(s.server.stats().frames_dropped, st.at(0).frames_dropped + st.at(1).frames_dropped);
}

TEST(StreamBirths, ASubscribeNamesBirthsModeAndAnUnknownModeIsGarbage) {
    Server s;
    auto c = s.subscribed(births_subscription(v1::ENCODING_INT16_DELTA, 0.02F));
    const ClientStats st = s.server.client_stats().at(0);
    EXPECT_TRUE(st.births);
    StreamClient bad{s.io};
    ASSERT_FALSE(bad.connect(s.server.local_endpoint(), timeout));
    v1::Subscribe sub = births_subscription(v1::ENCODING_INT16);
    sub.set_mode(static_cast<v1::Mode>(5));
    ASSERT_FALSE(bad.subscribe(sub, timeout));
    v1::ServerMessage m;
    EXPECT_EQ(bad.read(m, timeout), asio::error::eof);
    EXPECT_EQ(s.server.stats().disconnects_for(DisconnectReason::bad_subscribe), 1U);
}

}  // namespace
}  // namespace wake::stream
