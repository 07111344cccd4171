// A busy port's AIS feed for the end-to-end benchmarks (fleet_bench.cpp, dds_bench.cpp): a fleet
// of moving Class A vessels played to waked over UDP as an AIS receiver on the bridge network
// would pass them on, a probe vessel whose heading changes are timed to the first FleetState
// that shows them, and the births clients that read the stream over TCP.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>

#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "ais_flood.hpp"
#include "codec/ais_writer.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::bench {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

inline constexpr double origin_lat = 51.95;
inline constexpr double origin_lon = 4.05;
inline constexpr double metres_per_deg_lat = 111'320.0;

/// One vessel of the fleet as the sender moves it.
struct Ship {
    std::uint32_t mmsi = 0;
    int ship_type = 70;
    int length_m = 100;
    int beam_m = 16;
    double lat = 0.0;
    double lon = 0.0;
    double heading = 0.0;
    double speed_kn = 10.0;
    double turn_deg_s = 0.0;
};

/// A port's mix: many small craft, tugs and workboats, cargo ships, a few large ones, on a
/// 500 m grid around the origin. Sizes, speeds and turns are drawn from a fixed seed, so every
/// run plays the same fleet. The first is the probe: a 150 m cargo ship at 12 kn, heading 90°.
inline std::vector<Ship> make_fleet(std::size_t n) {
    std::mt19937 rng{20081};
    std::uniform_real_distribution<double> u{0.0, 1.0};
    std::vector<Ship> fleet(n);
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    for (std::size_t i = 0; i < n; ++i) {
        Ship& s = fleet[i];
        s.mmsi = wake::testing::flood_first_mmsi + 7'000'000 + static_cast<std::uint32_t>(i);
        const double kind = u(rng);
        if (i == 0 || (kind >= 0.40 && kind < 0.80)) {  // cargo, 80-200 m
            s.ship_type = 70;
            s.length_m = i == 0 ? 150 : 80 + static_cast<int>(120 * u(rng));
            s.beam_m = s.length_m / 7;
            s.speed_kn = i == 0 ? 12.0 : 10.0 + 6.0 * u(rng);
        } else if (kind < 0.25) {  // pleasure craft and fishing, 8-25 m
            s.ship_type = kind < 0.15 ? 37 : 30;
            s.length_m = 8 + static_cast<int>(17 * u(rng));
            s.beam_m = std::max(3, s.length_m / 3);
            s.speed_kn = 6.0 + 14.0 * u(rng);
        } else if (kind < 0.40) {  // tugs, 25-35 m
            s.ship_type = 52;
            s.length_m = 25 + static_cast<int>(10 * u(rng));
            s.beam_m = 10;
            s.speed_kn = 8.0 + 4.0 * u(rng);
        } else {  // tankers and ferries, 200-300 m
            s.ship_type = kind < 0.9 ? 80 : 60;
            s.length_m = 200 + static_cast<int>(100 * u(rng));
            s.beam_m = s.length_m / 6;
            s.speed_kn = 12.0 + 6.0 * u(rng);
        }
        const auto row = static_cast<double>(i / side);
        const auto column = static_cast<double>(i % side);
        const double half = static_cast<double>(side) / 2.0;
        s.lat = origin_lat + (row - half) * 500.0 / metres_per_deg_lat;
        s.lon = origin_lon + (column - half) * 500.0 /
                                 (metres_per_deg_lat * std::cos(origin_lat * M_PI / 180.0));
        s.heading = i == 0 ? 90.0 : std::floor(360.0 * u(rng));
        // A fifth of them turning, up to 1°/s either way.
        s.turn_deg_s = i != 0 && u(rng) < 0.2 ? (u(rng) - 0.5) * 2.0 : 0.0;
    }
    return fleet;
}

inline void advance(Ship& s, double dt) {
    const double v = s.speed_kn * 1852.0 / 3600.0;
    const double h = s.heading * M_PI / 180.0;
    s.lat += v * std::cos(h) * dt / metres_per_deg_lat;
    s.lon += v * std::sin(h) * dt / (metres_per_deg_lat * std::cos(s.lat * M_PI / 180.0));
    s.heading = std::fmod(s.heading + s.turn_deg_s * dt + 360.0, 360.0);
}

inline std::string position_report(const Ship& s) {
    codec::ais::AisPosition p;
    p.mmsi = s.mmsi;
    p.lat_deg = s.lat;
    p.lon_deg = s.lon;
    p.sog_kn = s.speed_kn;
    p.heading_deg = std::round(s.heading);
    if (p.heading_deg >= 360.0) p.heading_deg -= 360.0;
    p.cog_deg = p.heading_deg;
    p.rate_deg_min = s.turn_deg_s * 60.0;
    return codec::ais::write_ais_type1(p, 'A');
}

inline std::string static_report(const Ship& s, int sequence) {
    codec::ais::AisStatic st;
    st.mmsi = s.mmsi;
    st.name = "FLEET " + std::to_string(s.mmsi % 10'000);
    st.callsign = "F" + std::to_string(s.mmsi % 100'000);
    st.ship_type = s.ship_type;
    st.to_bow_m = s.length_m / 2;
    st.to_stern_m = s.length_m - s.length_m / 2;
    st.to_port_m = s.beam_m / 2;
    st.to_starboard_m = s.beam_m - s.beam_m / 2;
    std::string datagram;
    for (const std::string& line : codec::ais::write_ais_type5(st, sequence % 10, 'A')) {
        datagram += line;
    }
    return datagram;
}

/// The loopback ports the feed goes to, each datagram to every one of them (two waked on the
/// same feed, a hot standby); changeable while the feed plays, as waked processes come and go.
class FeedTargets {
public:
    FeedTargets() : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {}
    explicit FeedTargets(std::uint16_t port) : FeedTargets() { set({port}); }
    ~FeedTargets() { ::close(fd_); }
    FeedTargets(const FeedTargets&) = delete;
    FeedTargets& operator=(const FeedTargets&) = delete;

    void set(const std::vector<std::uint16_t>& ports) {
        const std::lock_guard lock{mutex_};
        to_.clear();
        for (const std::uint16_t port : ports) {
            sockaddr_in a{};
            a.sin_family = AF_INET;
            a.sin_port = htons(port);
            a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            to_.push_back(a);
        }
    }
    /// False if the kernel refused it at the first port (loopback drops a datagram silently
    /// when the receiver's queue is full, so true does not mean received).
    bool send(const std::string& datagram) {
        const std::lock_guard lock{mutex_};
        bool first = true;
        bool ok = false;
        for (const sockaddr_in& a : to_) {
            const bool sent = ::sendto(fd_, datagram.data(), datagram.size(), 0,
                                       reinterpret_cast<const sockaddr*>(&a), sizeof a) >= 0;
            if (first) ok = sent;
            first = false;
        }
        return ok;
    }

private:
    int fd_;
    std::mutex mutex_;
    std::vector<sockaddr_in> to_;
};

/// The probe vessel's heading changes and when each was sent, and, for each of `watchers`
/// readers (the TCP stream's, a DDS reader's), the latency from the report's sendto() to the
/// first FleetState showing its heading (within 1°, the meridian convergence apart).
class Probe {
public:
    explicit Probe(std::size_t watchers) : watchers_(watchers) {}

    /// Latencies are kept only while this is set.
    std::atomic<bool> measuring{false};

    /// The sender, right before the report's sendto(): the heading it carries.
    void sent(double heading_deg) {
        const std::lock_guard lock{mutex_};
        heading_deg_ = heading_deg;
        sent_at_ = Clock::now();
        for (Watcher& w : watchers_) {
            if (w.pending && measuring.load()) ++w.missed;  // superseded before it was seen
            w.pending = true;
        }
    }
    /// A reader saw the probe vessel with `heading_deg` at `at`.
    void seen(std::size_t watcher, double heading_deg, Clock::time_point at) {
        const std::lock_guard lock{mutex_};
        Watcher& w = watchers_[watcher];
        if (!w.pending || std::abs(heading_deg - heading_deg_) >= 1.0) return;
        w.pending = false;
        if (measuring.load()) {
            w.latencies_ms.push_back(
                std::chrono::duration<double, std::milli>(at - sent_at_).count());
        }
    }
    [[nodiscard]] std::vector<double> latencies_ms(std::size_t watcher) {
        const std::lock_guard lock{mutex_};
        return watchers_[watcher].latencies_ms;
    }
    [[nodiscard]] std::uint64_t missed(std::size_t watcher) {
        const std::lock_guard lock{mutex_};
        return watchers_[watcher].missed;
    }

private:
    struct Watcher {
        bool pending = false;
        std::vector<double> latencies_ms;
        std::uint64_t missed = 0;
    };
    std::mutex mutex_;
    double heading_deg_ = -1.0;
    Clock::time_point sent_at_{};
    std::vector<Watcher> watchers_;
};

/// The probe's client: subscribed to the vessel `key`'s FleetState alone, every tick, on the
/// stream at loopback `port`; every heading it shows goes to `probe` as `watcher`'s, until
/// `stop`. False if it could not subscribe.
inline bool read_probe(std::uint16_t port, const std::string& key, Probe& probe,
                       std::size_t watcher, const std::atomic<bool>& stop) {
    using namespace std::chrono_literals;
    asio::io_context io;
    stream::StreamClient c{io};
    v1::Subscribe sub;
    sub.add_vessel_keys(key);
    sub.set_max_rate_hz(0.0);
    if (c.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), port}, 30s) ||
        c.subscribe(sub, 30s)) {
        return false;
    }
    v1::ServerMessage m;
    while (!stop.load(std::memory_order_relaxed)) {
        if (c.read(m, 200ms) || !m.has_fleet()) continue;
        const auto now = Clock::now();
        for (const auto& v : m.fleet().vessels()) {
            if (v.key() == key && v.has_heading_deg()) probe.seen(watcher, v.heading_deg(), now);
        }
    }
    return true;
}

/// Plays `fleet` until `stop`: message 5 of each vessel over the first second (all at once
/// with `burst`: an AIS receiver passing on the picture it holds), then a message 1 from each
/// every second, spread evenly over the second; between them the probe (fleet[0]) `probe_hz`
/// times a second at random intervals about the mean (a fixed one that divides the tick's
/// period would meet every tick at the same phase), its heading alternating between 90° and
/// 110°. `sent` counts the position reports the kernel took.
inline void play_feed(std::vector<Ship>& fleet, FeedTargets& to, double probe_hz, bool burst,
                      Probe& probe, std::atomic<std::uint64_t>& sent,
                      const std::atomic<bool>& stop) {
    const auto t0 = Clock::now();
    const auto slot = std::chrono::duration<double>(1.0 / static_cast<double>(fleet.size()));
    for (std::size_t i = 0; i < fleet.size(); ++i) {
        if (!burst) {
            std::this_thread::sleep_until(t0 +
                                          std::chrono::duration_cast<Clock::duration>(slot * i));
        }
        to.send(static_report(fleet[i], static_cast<int>(i)));
    }
    const auto probe_period = std::chrono::duration<double>(1.0 / probe_hz);
    std::mt19937 jitter_rng{7};
    std::uniform_real_distribution<double> jitter{0.0, 1.0};
    auto next_probe = Clock::now();
    std::uint64_t second = 0;
    while (!stop.load(std::memory_order_relaxed)) {
        const auto start = t0 + std::chrono::seconds(second + 1);
        for (std::size_t i = 1; i < fleet.size() && !stop.load(); ++i) {
            const auto at = start + std::chrono::duration_cast<Clock::duration>(slot * i);
            while (next_probe <= at) {
                std::this_thread::sleep_until(next_probe);
                Ship& p = fleet[0];
                advance(p, probe_period.count());
                p.heading = p.heading == 90.0 ? 110.0 : 90.0;
                const std::string d = position_report(p);
                probe.sent(p.heading);
                if (to.send(d)) sent.fetch_add(1, std::memory_order_relaxed);
                next_probe += std::chrono::duration_cast<Clock::duration>(
                    probe_period * (0.5 + jitter(jitter_rng)));
            }
            std::this_thread::sleep_until(at);
            advance(fleet[i], 1.0);
            if (to.send(position_report(fleet[i]))) sent.fetch_add(1, std::memory_order_relaxed);
        }
        ++second;
    }
}

/// SCHED_FIFO 50 for the calling thread where permitted (root): the instrument (a probe's
/// reader, the sender that stamps each probe report) above everything else, so that a latency
/// measured is waked's, not this process's own wait for a core beside the load it makes.
inline bool make_realtime() {
    sched_param param{};
    param.sched_priority = 50;
    return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

/// Render clients run on machines of their own; in a benchmark they share waked's cores, so
/// they take what waked leaves (nice 19): one that cannot keep up loses ticks, and those are
/// counted.
inline void make_background() {
    (void)::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 19);
}

/// A stream client reading on its own thread until told to stop.
struct ClientCounts {
    std::atomic<std::uint64_t> messages{0};
    std::atomic<std::uint64_t> frames{0};     ///< ParticleFrames or BirthsFrames
    std::atomic<std::uint64_t> live_sets{0};  ///< births: frames carrying the live set
    std::atomic<std::uint64_t> tick_gaps{0};  ///< births: ticks missing between frames
    std::atomic<std::uint64_t> particles{0};  ///< particles or births received
    std::atomic<std::uint64_t> bytes{0};
    std::atomic<bool> subscribed{false};
    std::atomic<bool> failed{false};
};

/// Counts one ServerMessage a client read: a frame, its particles or births, a births tick lost
/// since `last_tick` (`any`: a frame came before).
inline void count_message(const v1::ServerMessage& m, ClientCounts& counts,
                          std::uint64_t& last_tick, bool& any) {
    ++counts.messages;
    if (m.has_particles()) {
        ++counts.frames;
        std::uint64_t n = 0;
        for (const auto& v : m.particles().vessels()) {
            for (const auto& r : v.runs()) n += r.count();
        }
        counts.particles += n;
    } else if (m.has_births()) {
        ++counts.frames;
        const auto& b = m.births();
        if (b.live_set()) {
            ++counts.live_sets;
        } else if (any && b.tick() != last_tick + 1) {
            counts.tick_gaps += b.tick() - last_tick - 1;
        }
        any = true;
        last_tick = b.tick();
        std::uint64_t n = 0;
        for (const auto& v : b.vessels()) {
            for (const std::uint32_t r : v.run_counts()) n += r;
        }
        counts.particles += n;
    }
}

/// Subscribes with `sub` to the stream on loopback `port` and reads (at nice 19) until `stop`,
/// counting into `counts`.
inline void read_stream(std::uint16_t port, const v1::Subscribe& sub, ClientCounts& counts,
                        const std::atomic<bool>& stop) {
    using namespace std::chrono_literals;
    make_background();
    asio::io_context io;
    stream::StreamClientOptions options;
    options.receive_buffer_bytes = 8 << 20;
    stream::StreamClient c{io, options};
    if (c.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), port}, 30s) ||
        c.subscribe(sub, 30s)) {
        counts.failed = true;
        return;
    }
    counts.subscribed = true;
    v1::ServerMessage m;
    std::uint64_t last_tick = 0;
    bool any = false;
    while (!stop.load(std::memory_order_relaxed)) {
        const std::error_code ec = c.read(m, 200ms);
        if (ec == asio::error::timed_out) continue;
        if (ec) {
            counts.failed = true;
            return;
        }
        counts.bytes = c.bytes_received();
        count_message(m, counts, last_tick, any);
    }
}

}  // namespace wake::bench
