// The stream server over loopback, on an ephemeral port, with server and clients on one
// in-process io_context: subscriptions, fan-out, slow clients, garbage, filters and rates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "stream/stream_client.hpp"
#include "stream/stream_server.hpp"
#include "stream_test_support.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {
namespace {

using namespace std::chrono_literals;
using testing::SyntheticWake;

constexpr auto timeout = 5s;

struct Logged {
    LogLevel level;
    std::string line;
};

// A started server on 127.0.0.1:0, its log kept.
struct Fixture {
    explicit Fixture(StreamServerOptions options = {})
        : server(io.get_executor(), {asio::ip::address_v4::loopback(), 0}, options,
                 [this](LogLevel level, std::string_view line) {
                     log.push_back({level, std::string{line}});
                 }) {
        const std::error_code ec = server.start();
        EXPECT_FALSE(ec) << ec.message();
    }

    /// A client connected and subscribed, the server having taken the subscription.
    std::unique_ptr<StreamClient> subscribed(const v1::Subscribe& sub,
                                             StreamClientOptions options = {}) {
        auto c = std::make_unique<StreamClient>(io, options);
        EXPECT_FALSE(c->connect(server.local_endpoint(), timeout));
        const std::size_t before = subscribed_count();
        EXPECT_FALSE(c->subscribe(sub, timeout));
        EXPECT_TRUE(testing::run_until(io, [&] { return subscribed_count() > before; }));
        return c;
    }

    std::size_t subscribed_count() const {
        const auto all = server.client_stats();
        return static_cast<std::size_t>(std::count_if(
            all.begin(), all.end(), [](const ClientStats& s) { return s.subscribed; }));
    }

    bool logged(std::string_view part) const {
        return std::any_of(log.begin(), log.end(),
                           [&](const Logged& l) { return l.line.find(part) != std::string::npos; });
    }

    asio::io_context io;
    std::vector<Logged> log;
    StreamServer server;
};

v1::Subscribe subscription(v1::Encoding encoding = v1::ENCODING_FLOAT32, bool particles = true,
                           double max_rate_hz = 0.0) {
    v1::Subscribe s;
    s.set_encoding(encoding);
    s.set_include_particles(particles);
    s.set_max_rate_hz(max_rate_hz);
    return s;
}

Snapshot small_snapshot(std::initializer_list<const char*> keys = {"a"}) {
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 100;
    w.bow = 20;
    w.stern = 30;
    for (const char* k : keys) testing::add_vessel(snap, k, w);
    return snap;
}

void set_tick(Snapshot& snap, std::uint64_t tick) {
    snap.tick = tick;
    snap.time_s = static_cast<double>(tick) / 60.0;
}

// Reads messages until the ParticleFrame of `tick` (or the FleetState of `tick`, without
// particles). Returns the number of whole frames read, that one included; -1 on error.
int read_through(StreamClient& c, std::uint64_t tick, bool particles = true) {
    v1::ServerMessage msg;
    int frames = 0;
    for (;;) {
        const std::error_code ec = c.read(msg, timeout);
        if (ec) {
            ADD_FAILURE() << "read: " << ec.message();
            return -1;
        }
        const bool ends_frame = particles ? msg.has_particles() : msg.has_fleet();
        if (!particles && msg.has_particles()) {
            ADD_FAILURE() << "a ParticleFrame without include_particles";
            return -1;
        }
        if (!ends_frame) continue;
        ++frames;
        const std::uint64_t got = particles ? msg.particles().tick() : msg.fleet().tick();
        if (got == tick) return frames;
        if (got > tick) {
            ADD_FAILURE() << "tick " << tick << " skipped, got " << got;
            return -1;
        }
    }
}

TEST(StreamServer, AFleetStateGoesOutBeforeItsTicksParticlesAreMade) {
    Fixture f;
    auto c = f.subscribed(subscription(v1::ENCODING_INT16));
    auto fleet_only = f.subscribed(subscription(v1::ENCODING_INT16, false));
    Snapshot snap = small_snapshot({"a", "b"});
    set_tick(snap, 0);
    const SnapshotContent need = f.server.publish_fleet(snap);
    EXPECT_TRUE(need.positions) << "a frames client with particles takes this tick";
    EXPECT_FALSE(need.births);
    v1::ServerMessage msg;
    ASSERT_FALSE(c->read(msg, timeout));
    ASSERT_TRUE(msg.has_fleet()) << "the FleetState, before the tick's second half";
    EXPECT_EQ(msg.fleet().vessels_size(), 2);
    ASSERT_FALSE(fleet_only->read(msg, timeout));
    ASSERT_TRUE(msg.has_fleet());
    EXPECT_EQ(c->read(msg, 50ms), asio::error::timed_out) << "no particles until they are made";
    f.server.publish_particles(snap);
    ASSERT_FALSE(c->read(msg, timeout));
    ASSERT_TRUE(msg.has_particles());
    EXPECT_EQ(msg.particles().tick(), 0U);
    EXPECT_EQ(msg.particles().vessels_size(), 2);

    // Ticks published while the socket's write is still in flight queue whole, each with its
    // particles attached to the FleetState queued in its first half.
    for (std::uint64_t tick = 1; tick <= 3; ++tick) {
        set_tick(snap, tick);
        (void)f.server.publish_fleet(snap);
        f.server.publish_particles(snap);
    }
    for (std::uint64_t tick = 1; tick <= 3; ++tick) {
        ASSERT_FALSE(c->read(msg, timeout));
        ASSERT_TRUE(msg.has_fleet()) << "tick " << tick;
        EXPECT_EQ(msg.fleet().tick(), tick);
        ASSERT_FALSE(c->read(msg, timeout));
        ASSERT_TRUE(msg.has_particles()) << "tick " << tick;
        EXPECT_EQ(msg.particles().tick(), tick);
        std::uint32_t n = 0;
        for (const auto& v : msg.particles().vessels()) {
            for (const auto& r : v.runs()) n += r.count();
        }
        EXPECT_EQ(n, 2U * 150U);
    }
    const StreamServerStats stats = f.server.stats();
    EXPECT_EQ(stats.frames_dropped, 0U);
}

TEST(StreamServer, SubscribersOfEveryEncodingAllReceiveEveryTick) {
    Fixture f;
    auto float32 = f.subscribed(subscription(v1::ENCODING_FLOAT32));
    auto int16 = f.subscribed(subscription(v1::ENCODING_INT16));
    auto int16_delta = f.subscribed(subscription(v1::ENCODING_INT16_DELTA));
    Snapshot snap = small_snapshot({"a", "b"});
    for (std::uint64_t tick = 0; tick < 5; ++tick) {
        set_tick(snap, tick);
        f.server.publish(snap);
        const std::pair<StreamClient*, v1::Encoding> clients[] = {
            {float32.get(), v1::ENCODING_FLOAT32},
            {int16.get(), v1::ENCODING_INT16},
            {int16_delta.get(), v1::ENCODING_INT16_DELTA}};
        for (const auto& [c, encoding] : clients) {
            v1::ServerMessage fleet;
            ASSERT_FALSE(c->read(fleet, timeout));
            ASSERT_TRUE(fleet.has_fleet());
            EXPECT_EQ(fleet.fleet().tick(), tick);
            EXPECT_EQ(fleet.fleet().vessels_size(), 2);
            v1::ServerMessage particles;
            ASSERT_FALSE(c->read(particles, timeout));
            ASSERT_TRUE(particles.has_particles()) << "FleetState, then ParticleFrame";
            EXPECT_EQ(particles.particles().tick(), tick);
            ASSERT_EQ(particles.particles().vessels_size(), 2);
            EXPECT_EQ(particles.particles().vessels(1).encoding(), encoding);
            std::vector<float> xyz;
            EXPECT_EQ(decode_positions(particles.particles().vessels(1), xyz),
                      PositionsError::none);
            EXPECT_EQ(xyz.size(), snap.vessels()[1].xyz.size());
        }
    }
    const StreamServerStats s = f.server.stats();
    EXPECT_EQ(s.ticks_published, 5U);
    EXPECT_EQ(s.frames_sent, 15U);
    EXPECT_EQ(s.frames_dropped, 0U);
    // Per tick: one FleetState shared by all, one ParticleFrame per encoding.
    EXPECT_EQ(s.messages_encoded, 20U);
    EXPECT_EQ(s.clients_connected, 3U);
    for (const ClientStats& c : f.server.client_stats()) {
        EXPECT_EQ(c.frames_sent, 5U);
        EXPECT_GT(c.bytes_sent, 0U);
    }
}

TEST(StreamServer, SendsNothingBeforeASubscribe) {
    Fixture f;
    StreamClient c{f.io};
    ASSERT_FALSE(c.connect(f.server.local_endpoint(), timeout));
    ASSERT_TRUE(testing::run_until(f.io, [&] { return f.server.client_count() == 1; }));
    Snapshot snap = small_snapshot();
    f.server.publish(snap);
    const ClientStats before = f.server.client_stats().at(0);
    EXPECT_FALSE(before.subscribed);
    EXPECT_FALSE(before.writing);
    EXPECT_EQ(before.frames_sent + before.frames_dropped + before.queued_frames, 0U);
    v1::ServerMessage msg;
    EXPECT_EQ(c.read(msg, 50ms), asio::error::timed_out);

    ASSERT_FALSE(c.subscribe(subscription(), timeout));
    ASSERT_TRUE(testing::run_until(f.io, [&] { return f.subscribed_count() == 1; }));
    set_tick(snap, 1);
    f.server.publish(snap);
    EXPECT_EQ(read_through(c, 1), 1);
}

TEST(StreamServer, AStalledClientLosesWholeFramesWhileAFastOneGetsEvery) {
    StreamServerOptions options;
    options.max_queued_frames = 4;
    options.send_buffer_bytes = 65536;  // the kernel cannot hide the stall: 3 MB are sent
    Fixture f{options};
    StreamClientOptions small;
    small.receive_buffer_bytes = 4096;
    auto stalled = f.subscribed(subscription(), small);
    auto fast = f.subscribed(subscription());

    // 8,000 FLOAT32 particles: about 100 kB a frame, far beyond both socket buffers.
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 6000;
    w.bow = 1000;
    w.stern = 1000;
    testing::add_vessel(snap, "a", w);
    constexpr std::uint64_t ticks = 30;
    for (std::uint64_t tick = 0; tick < ticks; ++tick) {
        set_tick(snap, tick);
        f.server.publish(snap);  // never waits on the stalled client
        ASSERT_EQ(read_through(*fast, tick), 1) << "the fast client misses nothing";
    }
    const auto all = f.server.client_stats();
    ASSERT_EQ(all.size(), 2U);
    const ClientStats& s = all[0];
    const ClientStats& q = all[1];
    EXPECT_EQ(q.frames_sent, ticks);
    EXPECT_EQ(q.frames_dropped, 0U);
    EXPECT_GT(s.frames_dropped, 0U);
    EXPECT_LE(s.queued_frames, options.max_queued_frames);
    EXPECT_EQ(s.frames_sent + s.frames_dropped + s.queued_frames + (s.writing ? 1U : 0U), ticks);
    EXPECT_EQ(f.server.stats().frames_dropped, s.frames_dropped);

    // Once it reads, what it gets is whole frames, in order: the one stuck in the socket and
    // the newest queued (the oldest were dropped), each a FleetState with its ParticleFrame.
    const std::uint64_t expected = ticks - s.frames_dropped;
    std::uint64_t last_tick = 0;
    for (std::uint64_t i = 0; i < expected; ++i) {
        SCOPED_TRACE("frame " + std::to_string(i));
        v1::ServerMessage fleet;
        v1::ServerMessage particles;
        ASSERT_FALSE(stalled->read(fleet, timeout));
        ASSERT_FALSE(stalled->read(particles, timeout));
        ASSERT_TRUE(fleet.has_fleet());
        ASSERT_TRUE(particles.has_particles());
        EXPECT_EQ(fleet.fleet().tick(), particles.particles().tick());
        if (i > 0) {
            EXPECT_GT(particles.particles().tick(), last_tick);
        }
        last_tick = particles.particles().tick();
        std::vector<float> xyz;
        EXPECT_EQ(decode_positions(particles.particles().vessels(0), xyz), PositionsError::none);
    }
    EXPECT_EQ(last_tick, ticks - 1) << "the newest tick survives";
    EXPECT_TRUE(f.logged("reads too slowly: dropped"));
}

struct GarbageCase {
    const char* legend;
    std::string bytes;
    DisconnectReason reason;
};

std::string raw(std::initializer_list<unsigned> b) {
    std::string s;
    for (unsigned c : b) s.push_back(static_cast<char>(c));
    return s;
}

std::string delimited_subscribe(const v1::Subscribe& s) {
    v1::ClientMessage m;
    *m.mutable_subscribe() = s;
    return serialize_delimited(m);
}

TEST(StreamServer, DisconnectsAClientSendingGarbageAndCountsTheReason) {
    v1::Subscribe unknown_encoding = subscription();
    unknown_encoding.set_encoding(static_cast<v1::Encoding>(7));
    const v1::Subscribe negative_rate = subscription(v1::ENCODING_FLOAT32, true, -1.0);
    v1::Subscribe nan_resolution = subscription(v1::ENCODING_INT16);
    nan_resolution.set_resolution_m(std::numeric_limits<float>::quiet_NaN());
    // proto3 strings must be UTF-8: libprotobuf's parse fails on it (and logs a line, which
    // waked's handler rate-limits: tests/unit/daemon/protobuf_log_test.cpp).
    v1::Subscribe not_utf8 = subscription();
    not_utf8.add_vessel_keys("\xFF\xFEkey");
    const GarbageCase cases[] = {
        {"size varint of six bytes", raw({0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}),
         DisconnectReason::bad_varint},
        {"size of 64 KiB + 1", raw({0x81, 0x80, 0x04}), DisconnectReason::oversize},
        {"4 GiB announced", raw({0x80, 0x80, 0x80, 0x80, 0x10}), DisconnectReason::oversize},
        {"body that is no protobuf", raw({0x03, 0xFF, 0xFF, 0xFF}), DisconnectReason::unparseable},
        {"empty ClientMessage", raw({0x00}), DisconnectReason::unknown_message},
        {"only an unknown field 15", raw({0x02, 0x78, 0x01}), DisconnectReason::unknown_message},
        {"Subscribe with encoding 7", delimited_subscribe(unknown_encoding),
         DisconnectReason::bad_subscribe},
        {"Subscribe with max_rate_hz -1", delimited_subscribe(negative_rate),
         DisconnectReason::bad_subscribe},
        {"Subscribe with a NaN resolution", delimited_subscribe(nan_resolution),
         DisconnectReason::bad_subscribe},
        {"a good Subscribe, then garbage", delimited_subscribe(subscription()) + raw({0x01, 0xFF}),
         DisconnectReason::unparseable},
        {"Subscribe with a vessel key that is not UTF-8", delimited_subscribe(not_utf8),
         DisconnectReason::unparseable},
    };
    Fixture f;
    auto good = f.subscribed(subscription());
    Snapshot snap = small_snapshot();
    std::uint64_t tick = 0;
    for (const GarbageCase& c : cases) {
        SCOPED_TRACE(c.legend);
        const std::uint64_t before = f.server.stats().disconnects_for(c.reason);
        StreamClient bad{f.io};
        ASSERT_FALSE(bad.connect(f.server.local_endpoint(), timeout));
        ASSERT_FALSE(bad.send_raw(c.bytes, timeout));
        v1::ServerMessage msg;
        const std::error_code ec = bad.read(msg, timeout);
        EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset) << ec.message();
        ASSERT_TRUE(testing::run_until(
            f.io, [&] { return f.server.stats().disconnects_for(c.reason) == before + 1; }));
        EXPECT_TRUE(f.logged(std::string{"disconnected: "} + disconnect_reason_name(c.reason)));
        EXPECT_EQ(f.server.client_count(), 1U) << "only the good client is left";
        // The good client is not disturbed.
        set_tick(snap, ++tick);
        f.server.publish(snap);
        EXPECT_EQ(read_through(*good, tick), 1);
    }
    const StreamServerStats s = f.server.stats();
    EXPECT_EQ(s.disconnects_for(DisconnectReason::oversize), 2U);
    EXPECT_EQ(s.disconnects_for(DisconnectReason::bad_subscribe), 3U);
    EXPECT_EQ(s.clients_accepted, 1U + std::size(cases));
    const auto warn = std::count_if(f.log.begin(), f.log.end(), [](const Logged& l) {
        return l.level == LogLevel::warn && l.line.find("disconnected") != std::string::npos;
    });
    EXPECT_EQ(static_cast<std::size_t>(warn), std::size(cases)) << "one line per client";
}

TEST(StreamServer, TheFilterSendsOnlyTheNamedVessels) {
    Fixture f;
    v1::Subscribe sub = subscription(v1::ENCODING_INT16);
    sub.add_vessel_keys("c");
    sub.add_vessel_keys("a");
    sub.add_vessel_keys("not-yet-here");
    auto c = f.subscribed(sub);
    Snapshot snap = small_snapshot({"a", "b", "c"});
    f.server.publish(snap);
    v1::ServerMessage fleet;
    v1::ServerMessage particles;
    ASSERT_FALSE(c->read(fleet, timeout));
    ASSERT_FALSE(c->read(particles, timeout));
    ASSERT_EQ(fleet.fleet().vessels_size(), 2);
    EXPECT_EQ(fleet.fleet().vessels(0).key(), "a");
    EXPECT_EQ(fleet.fleet().vessels(1).key(), "c");
    ASSERT_EQ(particles.particles().vessels_size(), 2);
    EXPECT_EQ(particles.particles().vessels(0).key(), "a");
    EXPECT_EQ(particles.particles().vessels(1).key(), "c");

    // A vessel named before it existed is sent once it appears.
    SyntheticWake w;
    w.ship_wave = 5;
    testing::add_vessel(snap, "not-yet-here", w);
    set_tick(snap, 1);
    f.server.publish(snap);
    ASSERT_FALSE(c->read(fleet, timeout));
    EXPECT_EQ(fleet.fleet().vessels_size(), 3);
}

TEST(StreamServer, WithoutParticlesOnlyFleetStateIsSent) {
    Fixture f;
    auto c = f.subscribed(subscription(v1::ENCODING_FLOAT32, false));
    Snapshot snap = small_snapshot();
    for (std::uint64_t tick = 0; tick < 3; ++tick) {
        set_tick(snap, tick);
        f.server.publish(snap);
        EXPECT_EQ(read_through(*c, tick, false), 1);
    }
    EXPECT_EQ(f.server.stats().messages_encoded, 3U) << "no ParticleFrame was encoded";
}

struct RateCase {
    const char* legend;
    double max_rate_hz;
    int expected_frames;  // in one second of 60 Hz ticks
};

TEST(StreamServer, MaxRateLimitsFramesPerSecondOfSimulationTime) {
    const RateCase cases[] = {
        {"0: every tick", 0.0, 60},
        {"10 Hz: every sixth tick", 10.0, 10},
        {"30 Hz: every other tick", 30.0, 30},
        {"25 Hz does not divide 60 Hz, yet averages 25", 25.0, 25},
        {"above the tick rate: every tick", 120.0, 60},
        {"1 Hz: the first tick only", 1.0, 1},
    };
    StreamServerOptions options;
    options.max_queued_frames = 1000;  // read only at the end: nothing may be dropped
    Fixture f{options};
    std::vector<std::unique_ptr<StreamClient>> clients;
    for (const RateCase& c : cases) {
        clients.push_back(f.subscribed(subscription(v1::ENCODING_INT16, true, c.max_rate_hz)));
    }
    Snapshot snap = small_snapshot();
    for (std::uint64_t tick = 0; tick < 60; ++tick) {
        set_tick(snap, tick);
        f.server.publish(snap);
    }
    // A tick far later, due for every rate, closes each client's count.
    constexpr std::uint64_t marker = 6000;
    set_tick(snap, marker);
    f.server.publish(snap);
    for (std::size_t i = 0; i < std::size(cases); ++i) {
        SCOPED_TRACE(cases[i].legend);
        EXPECT_EQ(read_through(*clients[i], marker) - 1, cases[i].expected_frames);
        const ClientStats s = f.server.client_stats().at(i);
        EXPECT_EQ(s.frames_skipped, static_cast<std::uint64_t>(60 - cases[i].expected_frames));
        EXPECT_EQ(s.frames_dropped, 0U);
    }
}

TEST(StreamServer, AResubscribeReplacesTheSubscription) {
    Fixture f;
    auto c = f.subscribed(subscription(v1::ENCODING_FLOAT32));
    v1::Subscribe only_b = subscription(v1::ENCODING_INT16);
    only_b.add_vessel_keys("b");
    ASSERT_FALSE(c->subscribe(only_b, timeout));
    ASSERT_TRUE(testing::run_until(f.io, [&] { return f.logged("subscribed: 1 vessel(s)"); }));
    Snapshot snap = small_snapshot({"a", "b"});
    f.server.publish(snap);
    v1::ServerMessage fleet;
    v1::ServerMessage particles;
    ASSERT_FALSE(c->read(fleet, timeout));
    ASSERT_FALSE(c->read(particles, timeout));
    ASSERT_EQ(particles.particles().vessels_size(), 1);
    EXPECT_EQ(particles.particles().vessels(0).key(), "b");
    EXPECT_EQ(particles.particles().vessels(0).encoding(), v1::ENCODING_INT16);
    EXPECT_EQ(particles.particles().vessels(0).resolution_m(), 0.05F);
}

TEST(StreamServer, StartFailsWhenThePortIsTaken) {
    Fixture f;
    StreamServer second{f.io.get_executor(), f.server.local_endpoint()};
    const std::error_code ec = second.start();
    EXPECT_EQ(ec, asio::error::address_in_use) << ec.message();
    EXPECT_EQ(second.local_endpoint(), asio::ip::tcp::endpoint{});
}

TEST(StreamServer, ConnectionsBeyondMaxClientsAreRefusedAndCounted) {
    StreamServerOptions options;
    options.max_clients = 1;
    Fixture f{options};
    auto first = f.subscribed(subscription());
    StreamClient second{f.io};
    ASSERT_FALSE(second.connect(f.server.local_endpoint(), timeout));
    v1::ServerMessage msg;
    const std::error_code ec = second.read(msg, timeout);
    EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset) << ec.message();
    EXPECT_EQ(f.server.stats().disconnects_for(DisconnectReason::too_many_clients), 1U);
    EXPECT_EQ(f.server.client_count(), 1U);
}

// A raw TCP connection that never sends anything: what the 300 idle connections were.
struct IdleConnection {
    explicit IdleConnection(asio::io_context& io, const asio::ip::tcp::endpoint& to) : socket(io) {
        socket.connect(to);
    }
    /// True once the server has closed it (EOF or reset); runs `io` meanwhile.
    bool closed_by_server(asio::io_context& io) {
        bool done = false;
        bool closed = false;
        char byte = 0;
        socket.async_read_some(asio::buffer(&byte, 1), [&](std::error_code ec, std::size_t) {
            done = true;
            closed = ec == asio::error::eof || ec == asio::error::connection_reset;
        });
        testing::run_until(io, [&] { return done; });
        if (!done) {
            socket.cancel();
            testing::run_until(io, [&] { return done; });
        }
        return closed;
    }
    asio::ip::tcp::socket socket;
};

TEST(StreamServer, AConnectionThatNeverSubscribesIsClosedAtTheDeadline) {
    StreamServerOptions options;
    options.subscribe_timeout = 100ms;
    Fixture f{options};
    IdleConnection idle{f.io, f.server.local_endpoint()};
    auto real = f.subscribed(subscription());
    EXPECT_TRUE(idle.closed_by_server(f.io));
    ASSERT_TRUE(testing::run_until(f.io, [&] {
        return f.server.stats().disconnects_for(DisconnectReason::subscribe_timeout) == 1;
    }));
    EXPECT_EQ(f.server.client_count(), 1U) << "the subscribed client stays";
    Snapshot snap = small_snapshot();
    set_tick(snap, 1);
    f.server.publish(snap);
    EXPECT_EQ(read_through(*real, 1), 1);
    EXPECT_TRUE(f.logged("disconnected: subscribe_timeout"));
}

TEST(StreamServer, ASubscriberThatStopsReadingIsCutAfterTheWriteStallTimeout) {
    StreamServerOptions options;
    options.send_buffer_bytes = 65536;
    options.write_stall_timeout = 200ms;
    Fixture f{options};
    StreamClientOptions small;
    small.receive_buffer_bytes = 4096;
    auto stalled = f.subscribed(subscription(), small);
    auto fast = f.subscribed(subscription());
    Snapshot snap;
    SyntheticWake w;
    w.ship_wave = 6000;  // about 100 kB a frame: the stalled client's buffers fill at once
    testing::add_vessel(snap, "a", w);
    std::uint64_t tick = 0;
    // The fast client reads every tick meanwhile: it is never cut.
    ASSERT_TRUE(testing::run_until(
        f.io,
        [&] {
            set_tick(snap, ++tick);
            f.server.publish(snap);
            if (read_through(*fast, tick) != 1) return true;
            return f.server.stats().disconnects_for(DisconnectReason::write_stalled) == 1;
        },
        10s));
    EXPECT_EQ(f.server.stats().disconnects_for(DisconnectReason::write_stalled), 1U);
    ASSERT_EQ(f.server.client_count(), 1U);
    EXPECT_EQ(f.server.client_stats().at(0).id, 2U) << "the fast client is the one left";
    EXPECT_TRUE(f.logged("disconnected: write_stalled"));
}

// The example: with 300 idle connections held (the 65th on used to be refused), a
// real client still connects, subscribes and gets frames.
TEST(StreamServer, IdleConnectionsCannotLockARealClientOut) {
    Fixture f;  // the defaults
    std::vector<std::unique_ptr<IdleConnection>> idle;
    for (int i = 0; i < 300; ++i) {
        idle.push_back(std::make_unique<IdleConnection>(f.io, f.server.local_endpoint()));
    }
    ASSERT_TRUE(testing::run_until(f.io, [&] { return f.server.stats().clients_accepted == 300; }));
    const StreamServerOptions defaults;
    EXPECT_LE(f.server.client_count(), defaults.max_unsubscribed_clients);
    EXPECT_EQ(f.server.stats().disconnects_for(DisconnectReason::evicted_unsubscribed),
              300U - f.server.client_count());
    auto real = f.subscribed(subscription());
    Snapshot snap = small_snapshot();
    set_tick(snap, 1);
    f.server.publish(snap);
    EXPECT_EQ(read_through(*real, 1), 1);
    EXPECT_EQ(f.server.stats().disconnects_for(DisconnectReason::too_many_clients), 0U);
    // One line per event would be 600 or more; the rest are counted.
    EXPECT_LE(f.log.size(), 60U);
    EXPECT_GT(f.server.stats().log_lines_suppressed, 0U);
}

struct AdmissionCase {
    const char* legend;
    std::size_t max_clients;
    std::size_t max_unsubscribed;
    std::size_t max_per_address;
    std::size_t subscribed;                   // connected first
    std::size_t idle;                         // connected next, never subscribing
    std::optional<DisconnectReason> counted;  // what the next connection causes
    bool admitted;                            // whether that connection is kept
};

TEST(StreamServer, UnsubscribedConnectionsMakeRoomAndSubscribedOnesKeepTheirSlots) {
    const AdmissionCase cases[] = {
        {"room for everyone", 8, 8, 8, 1, 1, std::nullopt, true},
        {"per-address cap, all subscribed: refused", 8, 8, 2, 2, 0,
         DisconnectReason::too_many_from_address, false},
        {"per-address cap with an idle one: it is evicted", 8, 8, 2, 1, 1,
         DisconnectReason::evicted_unsubscribed, true},
        {"unsubscribed share full: the oldest idle one is evicted", 8, 2, 8, 1, 2,
         DisconnectReason::evicted_unsubscribed, true},
        {"every slot subscribed: refused", 3, 3, 8, 3, 0, DisconnectReason::too_many_clients,
         false},
        {"every slot taken, one idle: it makes room", 3, 3, 8, 2, 1,
         DisconnectReason::evicted_unsubscribed, true},
    };
    for (const AdmissionCase& c : cases) {
        SCOPED_TRACE(c.legend);
        StreamServerOptions options;
        options.max_clients = c.max_clients;
        options.max_unsubscribed_clients = c.max_unsubscribed;
        options.max_clients_per_address = c.max_per_address;
        Fixture f{options};
        std::vector<std::unique_ptr<StreamClient>> subscribers;
        for (std::size_t i = 0; i < c.subscribed; ++i) {
            subscribers.push_back(f.subscribed(subscription()));
        }
        std::vector<std::unique_ptr<IdleConnection>> idle;
        for (std::size_t i = 0; i < c.idle; ++i) {
            idle.push_back(std::make_unique<IdleConnection>(f.io, f.server.local_endpoint()));
        }
        ASSERT_TRUE(testing::run_until(
            f.io, [&] { return f.server.client_count() == c.subscribed + c.idle; }));
        const std::uint64_t oldest_idle_id = c.subscribed + 1;

        StreamClient next{f.io};
        ASSERT_FALSE(next.connect(f.server.local_endpoint(), timeout));
        ASSERT_TRUE(testing::run_until(f.io, [&] {
            const StreamServerStats st = f.server.stats();
            return st.clients_accepted + st.disconnects_for(DisconnectReason::too_many_clients) +
                       st.disconnects_for(DisconnectReason::too_many_from_address) ==
                   c.subscribed + c.idle + 1;
        }));
        const StreamServerStats st = f.server.stats();
        std::uint64_t total = 0;
        for (const std::uint64_t n : st.disconnects) total += n;
        if (c.counted) {
            EXPECT_EQ(st.disconnects_for(*c.counted), 1U);
            EXPECT_EQ(total, 1U);
        } else {
            EXPECT_EQ(total, 0U);
        }
        if (c.counted == DisconnectReason::evicted_unsubscribed) {
            EXPECT_TRUE(idle.front()->closed_by_server(f.io)) << "the oldest idle one goes";
            for (const ClientStats& cs : f.server.client_stats()) {
                EXPECT_NE(cs.id, oldest_idle_id);
            }
        }
        EXPECT_EQ(f.subscribed_count(), c.subscribed) << "no subscriber ever makes room";
        if (c.admitted) {
            ASSERT_FALSE(next.subscribe(subscription(), timeout));
            EXPECT_TRUE(
                testing::run_until(f.io, [&] { return f.subscribed_count() == c.subscribed + 1; }));
        } else {
            v1::ServerMessage msg;
            const std::error_code ec = next.read(msg, timeout);
            EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset)
                << ec.message();
        }
    }
}

TEST(StreamServer, StopClosesEveryClientAndCountsIt) {
    Fixture f;
    auto a = f.subscribed(subscription());
    auto b = f.subscribed(subscription());
    Snapshot snap = small_snapshot();
    f.server.publish(snap);  // a write may be in flight when it stops
    f.server.stop();
    for (StreamClient* c : {a.get(), b.get()}) {
        v1::ServerMessage msg;
        std::error_code ec;
        while (!ec) ec = c->read(msg, timeout);  // what was written before the stop, then EOF
        EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset) << ec.message();
    }
    EXPECT_EQ(f.server.stats().disconnects_for(DisconnectReason::server_stopped), 2U);
    EXPECT_EQ(f.server.client_count(), 0U);
    f.server.publish(snap);  // harmless after stop
}

TEST(StreamServer, DestroyedWithHandlersPendingLeavesThemNothingToDo) {
    asio::io_context io;
    auto server = std::make_unique<StreamServer>(
        io.get_executor(), asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), 0});
    ASSERT_FALSE(server->start());
    StreamClient c{io};
    ASSERT_FALSE(c.connect(server->local_endpoint(), timeout));
    ASSERT_FALSE(c.subscribe(subscription(), timeout));
    ASSERT_TRUE(testing::run_until(io, [&] { return server->client_count() == 1; }));
    server.reset();
    io.restart();
    io.run_for(50ms);  // the aborted accept and read run here
    v1::ServerMessage msg;
    const std::error_code ec = c.read(msg, timeout);
    EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset) << ec.message();
}

}  // namespace
}  // namespace wake::stream
