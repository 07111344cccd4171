// A stream client for the integration tests: subscribes to a running waked and reads its
// FleetState messages until one satisfies a test's condition.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>

#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::testing {

using namespace std::chrono_literals;

struct FleetWatch {
    asio::io_context io;
    std::unique_ptr<wake::stream::StreamClient> c;
    explicit FleetWatch(std::uint16_t port, bool particles = false, int rcvbuf = 0) {
        wake::stream::StreamClientOptions o;
        o.receive_buffer_bytes = rcvbuf;
        c = std::make_unique<wake::stream::StreamClient>(io, o);
        EXPECT_FALSE(
            c->connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), port}, 5s));
        wake::v1::Subscribe sub;
        sub.set_include_particles(particles);
        EXPECT_FALSE(c->subscribe(sub, 5s));
    }
    /// Reads until a FleetState satisfies `pred` or the deadline; returns it.
    template <class Pred>
    std::optional<wake::v1::FleetState> until(Pred pred, std::chrono::milliseconds timeout) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        wake::v1::ServerMessage m;
        while (std::chrono::steady_clock::now() < deadline) {
            if (c->read(m, 200ms)) continue;
            if (m.has_fleet() && pred(m.fleet())) return m.fleet();
        }
        return std::nullopt;
    }
    /// Reads everything already queued: caught up when nothing arrives for 10 ms (ticks come
    /// every 16.7 ms). The tick of the last FleetState seen.
    std::uint64_t drain() {
        std::uint64_t tick = 0;
        wake::v1::ServerMessage m;
        const auto deadline = std::chrono::steady_clock::now() + 3s;
        while (std::chrono::steady_clock::now() < deadline && !c->read(m, 10ms)) {
            if (m.has_fleet()) tick = m.fleet().tick();
        }
        return tick;
    }
};

/// The vessel `key` of a FleetState, or null.
inline const wake::v1::FleetState::Vessel* find(const wake::v1::FleetState& f,
                                                const std::string& key) {
    for (const auto& v : f.vessels()) {
        if (v.key() == key) return &v;
    }
    return nullptr;
}

}  // namespace wake::testing
