// The queues between the receive threads and the tick: order kept within a source and across
// sources, the bound enforced with drops counted, what arrives during a drain left for the
// next, and a real UDP source on its own ReceiveThread feeding one.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "ingest/observation_queue.hpp"
#include "ingest/receive_thread.hpp"
#include "ingest/udp_source.hpp"

namespace wake::ingest {
namespace {

/// An observation that says which it is by its MMSI.
codec::Observation numbered(std::uint32_t n) {
    codec::Observation o;
    o.identity = codec::Identity::mmsi;
    o.mmsi = n;
    o.sentence = "VDM:1";
    return o;
}

struct Taken {
    std::uint32_t mmsi;
    std::size_t queue;
};

/// Everything drain_in_order hands on, with no stop.
std::vector<Taken> drain_all(std::span<ObservationQueue* const> queues, std::uint64_t before) {
    std::vector<Taken> out;
    (void)drain_in_order(
        queues, before,
        [&](const QueuedObservation& q, std::size_t i) {
            out.push_back({q.observation.mmsi, i});
        },
        [] { return false; });
    return out;
}

TEST(ObservationQueue, KeepsTheOrderOfOneSource) {
    std::atomic<std::uint64_t> sequence{0};
    ObservationQueue q{100, sequence};
    for (std::uint32_t i = 1; i <= 50; ++i) ASSERT_TRUE(q.push(numbered(i)));
    EXPECT_EQ(q.depth(), 50U);
    ObservationQueue* const queues[] = {&q};
    const std::vector<Taken> taken = drain_all(queues, next_sequence(sequence));
    ASSERT_EQ(taken.size(), 50U);
    for (std::uint32_t i = 0; i < 50; ++i) EXPECT_EQ(taken[i].mmsi, i + 1);
    EXPECT_EQ(q.depth(), 0U);
    EXPECT_EQ(q.drops(), 0U);
}

TEST(ObservationQueue, EnforcesItsBoundAndCountsWhatItDrops) {
    struct Case {
        const char* legend;
        std::size_t limit;
        std::uint32_t pushed;
        std::uint32_t accepted;  // the first ones: what does not fit is the newest
    };
    const Case cases[] = {
        {"well under the limit", 8, 3, 3}, {"exactly the limit", 8, 8, 8},
        {"two over the limit", 8, 10, 8},  {"a limit of one", 1, 5, 1},
        {"a limit of 0 is one", 0, 5, 1},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        std::atomic<std::uint64_t> sequence{0};
        ObservationQueue q{c.limit, sequence};
        std::uint32_t accepted = 0;
        for (std::uint32_t i = 1; i <= c.pushed; ++i) accepted += q.push(numbered(i)) ? 1U : 0U;
        EXPECT_EQ(accepted, c.accepted);
        EXPECT_EQ(q.depth(), c.accepted);
        EXPECT_EQ(q.drops(), c.pushed - c.accepted);
        ObservationQueue* const queues[] = {&q};
        const std::vector<Taken> taken = drain_all(queues, next_sequence(sequence));
        ASSERT_EQ(taken.size(), c.accepted);
        for (std::uint32_t i = 0; i < c.accepted; ++i) EXPECT_EQ(taken[i].mmsi, i + 1);
        // Room again once taken; the drops stay counted.
        EXPECT_TRUE(q.push(numbered(99)));
        EXPECT_EQ(q.drops(), c.pushed - c.accepted);
    }
}

TEST(ObservationQueue, TakesSourcesInTheOrderTheyArrived) {
    std::atomic<std::uint64_t> sequence{0};
    ObservationQueue a{100, sequence};
    ObservationQueue b{100, sequence};
    ObservationQueue c{100, sequence};
    ObservationQueue* const queues[] = {&a, &b, &c};
    // Arrivals: a1 b2 b3 c4 a5 c6 c7 b8 a9, the number being the arrival order.
    const std::vector<std::pair<std::size_t, std::uint32_t>> arrivals = {
        {0, 1}, {1, 2}, {1, 3}, {2, 4}, {0, 5}, {2, 6}, {2, 7}, {1, 8}, {0, 9}};
    for (const auto& [queue, n] : arrivals) ASSERT_TRUE(queues[queue]->push(numbered(n)));
    const std::vector<Taken> taken = drain_all(queues, next_sequence(sequence));
    ASSERT_EQ(taken.size(), arrivals.size());
    for (std::size_t i = 0; i < arrivals.size(); ++i) {
        EXPECT_EQ(taken[i].mmsi, arrivals[i].second) << "at " << i;
        EXPECT_EQ(taken[i].queue, arrivals[i].first) << "at " << i;
    }
}

TEST(ObservationQueue, WhatArrivesAfterTheDrainBeganWaitsForTheNext) {
    std::atomic<std::uint64_t> sequence{0};
    ObservationQueue a{100, sequence};
    ObservationQueue b{100, sequence};
    ObservationQueue* const queues[] = {&a, &b};
    ASSERT_TRUE(a.push(numbered(1)));
    ASSERT_TRUE(b.push(numbered(2)));
    const std::uint64_t before = next_sequence(sequence);  // the tick begins here
    ASSERT_TRUE(b.push(numbered(3)));
    ASSERT_TRUE(a.push(numbered(4)));
    std::vector<Taken> taken = drain_all(queues, before);
    ASSERT_EQ(taken.size(), 2U);
    EXPECT_EQ(taken[0].mmsi, 1U);
    EXPECT_EQ(taken[1].mmsi, 2U);
    EXPECT_EQ(a.depth() + b.depth(), 2U) << "the later two are kept";
    taken = drain_all(queues, next_sequence(sequence));
    ASSERT_EQ(taken.size(), 2U);
    EXPECT_EQ(taken[0].mmsi, 3U);
    EXPECT_EQ(taken[1].mmsi, 4U);
}

TEST(ObservationQueue, ADrainStoppedEarlyLeavesTheRestInOrder) {
    std::atomic<std::uint64_t> sequence{0};
    ObservationQueue a{100, sequence};
    ObservationQueue b{100, sequence};
    ObservationQueue* const queues[] = {&a, &b};
    for (std::uint32_t i = 1; i <= 20; ++i) ASSERT_TRUE((i % 3 == 0 ? b : a).push(numbered(i)));
    std::vector<std::uint32_t> seen;
    const auto sink = [&](const QueuedObservation& q, std::size_t) {
        seen.push_back(q.observation.mmsi);
    };
    // Asked every 4: stops after 8, then after 16, then the 4 left.
    int asked = 0;
    const auto stop_twice = [&] { return ++asked <= 2; };
    const std::uint64_t before = next_sequence(sequence);
    EXPECT_EQ(drain_in_order(queues, before, sink, stop_twice, 4), 4U);
    EXPECT_EQ(drain_in_order(queues, before, sink, stop_twice, 4), 4U);
    EXPECT_EQ(a.depth() + b.depth(), 12U);
    EXPECT_EQ(drain_in_order(queues, before, sink, stop_twice, 4), 12U);
    ASSERT_EQ(seen.size(), 20U);
    for (std::uint32_t i = 0; i < 20; ++i) EXPECT_EQ(seen[i], i + 1);
}

TEST(ObservationQueue, AReceiverThreadAndTheTickShareItWithoutLossOrDisorder) {
    // One producer as fast as it can, one consumer draining meanwhile: every observation is
    // either taken, in order, or counted as dropped.
    struct Case {
        const char* legend;
        std::size_t limit;
    };
    const Case cases[] = {{"room for all", 1U << 20U}, {"a small bound", 64}};
    constexpr std::uint32_t count = 200'000;
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        std::atomic<std::uint64_t> sequence{0};
        ObservationQueue q{c.limit, sequence};
        ObservationQueue* const queues[] = {&q};
        std::atomic<bool> done{false};
        std::thread producer{[&] {
            for (std::uint32_t i = 1; i <= count; ++i) (void)q.push(numbered(i));
            done = true;
        }};
        std::uint64_t taken = 0;
        std::uint32_t last = 0;
        bool ordered = true;
        const auto sink = [&](const QueuedObservation& o, std::size_t) {
            ordered = ordered && o.observation.mmsi > last;
            last = o.observation.mmsi;
            ++taken;
        };
        for (;;) {
            const bool finished = done.load();
            (void)drain_in_order(queues, next_sequence(sequence), sink, [] { return false; });
            if (finished && q.depth() == 0) break;
        }
        producer.join();
        EXPECT_TRUE(ordered);
        EXPECT_EQ(taken + q.drops(), count);
        if (c.limit >= count) {
            EXPECT_EQ(q.drops(), 0U);
        }
    }
}

TEST(ReceiveThread, AUdpSourceOnItsOwnThreadFillsItsQueue) {
    std::atomic<std::uint64_t> sequence{0};
    ObservationQueue queue{1000, sequence};
    ReceiveThread thread{"test-rx"};
    UdpSourceOptions options;
    options.uri = "udp://127.0.0.1:0";
    UdpSource source{options, thread.executor(),
                     [&](codec::Observation&& obs, double) { (void)queue.push(std::move(obs)); },
                     [] { return 0.0; }};
    ASSERT_TRUE(source.start());
    thread.start();
    const std::string uri = source.bound_uri();
    const auto port = static_cast<std::uint16_t>(std::stoi(uri.substr(uri.rfind(':') + 1)));
    ASSERT_NE(port, 0);

    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    // Three own-ship headings and a bad checksum, one a datagram.
    const std::string datagrams[] = {"$HEHDT,10.0,T*1E\r\n", "$HEHDT,20.0,T*1D\r\n",
                                     "$HEHDT,30.0,T*00\r\n", "$HEHDT,30.0,T*1C\r\n"};
    for (const std::string& d : datagrams) {
        ::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    ::close(fd);
    // The counters are read from this thread while the source counts on its own.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (source.stats().datagrams < 4 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::yield();
    }
    const SourceStats stats = source.stats();
    EXPECT_EQ(stats.datagrams, 4U);
    EXPECT_EQ(stats.lines, 4U);
    EXPECT_EQ(stats.observations, 3U);
    EXPECT_EQ(stats.rejects[static_cast<std::size_t>(codec::Error::bad_checksum)], 1U);
    EXPECT_EQ(stats.by_sentence.at("HDT"), 3U);

    thread.stop();
    source.stop();
    ObservationQueue* const queues[] = {&queue};
    std::vector<double> headings;
    (void)drain_in_order(
        queues, next_sequence(sequence),
        [&](const QueuedObservation& q, std::size_t) {
            headings.push_back(q.observation.heading_true_deg.value_or(-1.0));
        },
        [] { return false; });
    EXPECT_EQ(headings, (std::vector<double>{10.0, 20.0, 30.0}))
        << "in the order sent, the bad one left out";
}

}  // namespace
}  // namespace wake::ingest
