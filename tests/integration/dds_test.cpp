// waked's dds:// output and source with real processes on loopback (docs/daemon.md,
// "Distribution"): a reader of the domain rebuilds exactly the particles the TCP births stream
// carries; a late joiner sees the fleet at once; a stalled reader loses births, never the
// daemon's tick; a standby takes over when its primary is killed; two shards make one fleet.
//
// Each test runs its own processes in a partition of its own (and a domain picked from the
// PID), so that tests running side by side never read each other's samples.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/dds_feed.hpp"
#include "dds/dds_uri.hpp"
#include "dds/participant.hpp"
#include "frame_compare.hpp"
#include "process.hpp"
#include "stream/client/live_set.hpp"
#include "stream/stream_client.hpp"
#include "wake/v1/stream.pb.h"
#include "wake/v1/wake.h"
#include "waked_harness.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using wake::testing::Process;
using wake::testing::WakedProcess;
namespace fdds = eprosima::fastdds::dds;
namespace msgs = wake_msgs::msg::dds_;

const std::string waked_bin = WAKED_BIN;
const std::string sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;

// A domain and partitions of this test process's own.
std::uint32_t domain() {
    return 20 + static_cast<std::uint32_t>(::getpid()) % 150;
}
std::string partition(const std::string& what) {
    return what + "-" + std::to_string(::getpid());
}
std::string dds_uri(const std::string& what) {
    return "dds://" + std::to_string(domain()) + "?partition=" + partition(what);
}

const std::string origin = "\n[origin]\nlat = 51.95\nlon = 4.05\n";

// waked with `sources`, publishing into `out` with the output table's `keys`.
WakedProcess start_publisher(const std::vector<std::string>& sources, const std::string& out,
                             const std::string& keys = {}) {
    const std::string config = "log_interval_s = 0.5\noutputs = [\"" + out + "\"]\n" + origin +
                               "\n[output.\"" + out + "\"]\n" + keys + "\n";
    WakedProcess w =
        wake::testing::start_waked_in(wake::testing::make_waked_dir(), waked_bin, config, sources);
    if (w.stream_port == 0) {
        std::ifstream log{w.dir / "stderr.log"};
        ADD_FAILURE() << "waked did not start: "
                      << std::string{std::istreambuf_iterator<char>{log}, {}};
    }
    return w;
}

// wake-bridge-sim playing `scenario` in real time, as UDP to `port` or ShipState_ into `dds`.
std::unique_ptr<Process> start_sim(const std::string& scenario, std::uint16_t port,
                                   const std::string& dds = {}) {
    std::vector<std::string> argv{sim_bin, "--scenario",
                                  source_dir + "/config/scenarios/" + scenario};
    if (dds.empty()) {
        argv.insert(argv.end(), {"--udp", "127.0.0.1:" + std::to_string(port)});
    } else {
        argv.insert(argv.end(), {"--dds", dds});
    }
    auto p = std::make_unique<Process>(argv, "/dev/null", wake::testing::Read::stderr_lines);
    // Its line saying where it sends: from then on it steps.
    const auto line = p->read_line(10s);
    EXPECT_TRUE(line && line->starts_with("wake-bridge-sim sending to")) << line.value_or("none");
    return p;
}

// A DDS feed and the live set it keeps, as a render client holds them.
struct FeedClient {
    explicit FeedClient(const std::string& uri) {
        auto parsed = wake::dds::parse_dds_uri(uri);
        EXPECT_TRUE(parsed) << uri;
        auto opened = wake::dds::DdsFeed::open(*parsed);
        EXPECT_TRUE(opened) << (opened ? "" : opened.error().message);
        if (opened) feed = std::move(*opened);
    }
    // One message; false if none came in `timeout`.
    bool read(Clock::duration timeout) {
        wake::v1::ServerMessage m;
        if (feed->read(m, timeout)) return false;
        if (m.has_fleet()) {
            fleet = m.fleet();
            live.take(m.fleet());
        } else if (m.has_births()) {
            if (frames == 0) first_births = m.births();
            live.take(m.births());
            ++frames;
        }
        return true;
    }
    std::unique_ptr<wake::dds::DdsFeed> feed;
    wake::client::LiveSet live;
    wake::v1::FleetState fleet;
    wake::v1::BirthsFrame first_births;
    std::uint64_t frames = 0;
};

// A births-mode TCP client at the same quantum the DDS output uses (0.05 m).
struct TcpBirthsClient {
    explicit TcpBirthsClient(std::uint16_t port) : client(io) {
        EXPECT_FALSE(
            client.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), port}, 5s));
        wake::v1::Subscribe s;
        s.set_mode(wake::v1::MODE_BIRTHS);
        s.set_encoding(wake::v1::ENCODING_INT16);
        s.set_resolution_m(0.05F);
        EXPECT_FALSE(client.subscribe(s, 5s));
    }
    bool read(Clock::duration timeout) {
        wake::v1::ServerMessage m;
        if (client.read(m, timeout)) return false;
        if (m.has_fleet()) {
            fleet = m.fleet();
            live.take(m.fleet());
        }
        if (m.has_births()) {
            if (live.take(m.births()) == wake::client::LiveSet::Outcome::out_of_step) ++out_of_step;
            if (frames > 0 && m.births().tick() != last_tick + 1) ++gaps;
            last_tick = m.births().tick();
            ++frames;
        }
        return true;
    }
    asio::io_context io;
    wake::stream::StreamClient client;
    wake::client::LiveSet live;
    wake::v1::FleetState fleet;
    std::uint64_t frames = 0;
    std::uint64_t last_tick = 0;
    std::uint64_t gaps = 0;
    std::uint64_t out_of_step = 0;
};

// Where `a`'s vessels are differs from `b`'s (position, heading, speed, size, flags: what
// changes from tick to tick), vessel by vessel by key, or is the same: empty.
std::string pose_difference(const wake::v1::FleetState& a, const wake::v1::FleetState& b) {
    std::map<std::string, const wake::v1::FleetState_Vessel*> by;
    for (const auto& v : b.vessels()) by[v.key()] = &v;
    if (by.size() != static_cast<std::size_t>(a.vessels_size())) return "vessel counts differ";
    for (const auto& v : a.vessels()) {
        const auto it = by.find(v.key());
        if (it == by.end()) return v.key() + " missing";
        wake::v1::FleetState_Vessel x = v;
        wake::v1::FleetState_Vessel y = *it->second;
        x.clear_sources();
        y.clear_sources();
        if (x.SerializeAsString() != y.SerializeAsString()) {
            return v.key() + ": " + x.ShortDebugString() + " against " + y.ShortDebugString();
        }
    }
    return {};
}

// `f` with its vessels in key order (the feed lists them so; the stream in the fleet's order).
wake::v1::ParticleFrame by_key(wake::v1::ParticleFrame f) {
    auto* v = f.mutable_vessels();
    std::sort(v->begin(), v->end(), [](const auto& a, const auto& b) { return a.key() < b.key(); });
    return f;
}

std::size_t particles(const wake::v1::ParticleFrame& f) {
    std::size_t n = 0;
    for (const auto& v : f.vessels()) {
        for (const auto& r : v.runs()) n += r.count();
    }
    return n;
}

// A raw Fast DDS reader of rt/wake/fleet (no feed): who wrote what, by clock.
class FleetReader {
public:
    FleetReader(const std::string& uri, bool exclusive) {
        participant_ =
            std::move(*wake::dds::Participant::open(*wake::dds::parse_dds_uri(uri), "test"));
        auto& p = *participant_;
        reader_ = p.subscriber().create_datareader(
            &p.topic(wake::dds::Channel::fleet),
            p.reader_qos(wake::dds::Channel::fleet, {.exclusive = exclusive}));
    }
    // The samples that came within `timeout` of the first (none: empty).
    std::vector<msgs::FleetState_> take(Clock::duration timeout) {
        std::vector<msgs::FleetState_> out;
        (void)reader_->wait_for_unread_message(
            eprosima::fastrtps::Duration_t{std::chrono::duration<double>(timeout).count()});
        msgs::FleetState_ s;
        fdds::SampleInfo info;
        while (reader_->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) out.push_back(s);
        }
        return out;
    }

    // Writers matched now.
    [[nodiscard]] int matched() const {
        fdds::SubscriptionMatchedStatus st;
        (void)reader_->get_subscription_matched_status(st);
        return st.current_count;
    }

private:
    std::unique_ptr<wake::dds::Participant> participant_;
    fdds::DataReader* reader_ = nullptr;
};

// Reads `feed` until it has matched `publishers` waked and then `frames` more frames: a reader
// takes an exclusive vessel from the strongest writer it has discovered, so until discovery is
// done (a second or so on a busy machine) it may hear a weaker one.
void settle(FeedClient& feed, int publishers, std::uint64_t frames) {
    const auto deadline = Clock::now() + 20s;
    while (feed.feed->matched_publishers() < publishers && Clock::now() < deadline) {
        ASSERT_TRUE(feed.read(10s));
    }
    ASSERT_GE(feed.feed->matched_publishers(), publishers);
    const std::uint64_t until = feed.frames + frames;
    while (feed.frames < until) ASSERT_TRUE(feed.read(10s));
}

// The feed rebuilds, tick for tick, exactly the particles a births client of the TCP stream
// rebuilds: the same launch states, quantized alike, the same runs. A births sample lost on the
// way (best-effort) makes a vessel differ until its next live set, so what is asked for is a
// run of ticks equal throughout, with a wake on every vessel.
TEST(Dds, FeedRebuildsExactlyWhatTheTcpBirthsStreamCarries) {
    const std::string out = dds_uri("exact");
    // Parts of 1 kB at most: the harbour's tick in several Births_ samples, put together again.
    WakedProcess w = start_publisher({"udp://127.0.0.1:0"}, out,
                                     "live_set_period_s = 0.5\nbirths_part_bytes = 1000\n");
    ASSERT_NE(w.stream_port, 0);
    const auto sim = start_sim("harbour.toml", w.source_port);
    TcpBirthsClient tcp{w.stream_port};
    FeedClient dds{out};
    ASSERT_NE(dds.feed, nullptr);

    int equal_run = 0;
    int best_run = 0;
    std::size_t compared_particles = 0;
    std::string last_difference;
    const auto deadline = Clock::now() + 40s;
    while (Clock::now() < deadline && equal_run < 60) {
        // Whichever is behind reads; at a common tick, both frames are compared. The feed's
        // ticks are the wall clock's: waked's own plus its clock's offset.
        const std::vector<std::uint64_t> clocks = dds.feed->clocks();
        const std::int64_t offset = clocks.size() == 1 ? *dds.feed->clock_offset(clocks[0]) : 0;
        const auto dds_tick = static_cast<std::int64_t>(dds.live.tick()) - offset;
        const auto tcp_tick = static_cast<std::int64_t>(tcp.live.tick());
        const bool tcp_behind =
            tcp.frames == 0 || (dds.frames > 0 && clocks.size() == 1 && tcp_tick < dds_tick);
        ASSERT_TRUE(tcp_behind ? tcp.read(5s) : dds.read(5s)) << (tcp_behind ? "tcp" : "dds");
        if (tcp.frames == 0 || dds.frames == 0 || dds.feed->clocks().size() != 1) continue;
        if (static_cast<std::int64_t>(tcp.live.tick()) !=
                static_cast<std::int64_t>(dds.live.tick()) - offset ||
            tcp.fleet.tick() != tcp.live.tick() || dds.fleet.tick() != dds.live.tick()) {
            continue;  // not the same tick, or a FleetState ahead of its births
        }
        wake::v1::ParticleFrame a;
        wake::v1::ParticleFrame b;
        tcp.live.frame(a);
        dds.live.frame(b);
        a = by_key(a);
        b = by_key(b);
        const auto same = wake::testing::same_particles(b, a, 0.0F);
        // Where the vessels are at that tick: the records' fields, moved by the tick's
        // Births_ entries, exactly as the stream's FleetState has them.
        const std::string poses = pose_difference(dds.fleet, tcp.fleet);
        bool wakes_everywhere = a.vessels_size() == 3;
        for (const auto& v : a.vessels()) wakes_everywhere = wakes_everywhere && v.runs_size() > 0;
        if (same && poses.empty() && wakes_everywhere) {
            ++equal_run;
            compared_particles = particles(a);
        } else {
            if (!same) last_difference = same.message();
            if (!poses.empty()) last_difference = "poses: " + poses;
            equal_run = 0;
        }
        best_run = std::max(best_run, equal_run);
    }
    EXPECT_GE(best_run, 60) << "longest run of equal ticks " << best_run
                            << "; last difference: " << last_difference;
    EXPECT_GT(compared_particles, 1000U);
    EXPECT_EQ(tcp.out_of_step, 0U);
    const auto& st = dds.feed->stats();
    EXPECT_GT(st.births_parts, st.ticks + st.ticks / 2) << "the ticks came in one part each";
    std::printf(
        "dds: equal for %d ticks at %zu particles; births %llu, late %llu, lost %llu, "
        "live sets %llu\n",
        best_run, compared_particles, static_cast<unsigned long long>(st.births_samples),
        static_cast<unsigned long long>(st.births_late),
        static_cast<unsigned long long>(st.births_lost),
        static_cast<unsigned long long>(st.live_sets));
}

// A reader that joins a domain where waked has published for a while gets every vessel and its
// wake in its first frame: FleetState_ and LiveSet_ are transient-local.
TEST(Dds, LateJoinerSeesTheFleetAndItsWakesAtOnce) {
    const std::string out = dds_uri("late");
    WakedProcess w = start_publisher({"udp://127.0.0.1:0"}, out, "live_set_period_s = 1.0\n");
    ASSERT_NE(w.stream_port, 0);
    const auto sim = start_sim("harbour.toml", w.source_port);
    // Until the TCP stream shows wakes on all three (the publisher has had them for a while).
    TcpBirthsClient tcp{w.stream_port};
    const auto deadline = Clock::now() + 30s;
    std::size_t tcp_live = 0;
    while (Clock::now() < deadline) {
        ASSERT_TRUE(tcp.read(5s));
        bool all = tcp.live.vessels().size() == 3;
        for (const auto& v : tcp.live.vessels()) all = all && v.live() > 500;
        if (all && tcp.frames > 120) {
            tcp_live = tcp.live.live();
            break;
        }
    }
    ASSERT_GT(tcp_live, 0U) << "the publisher never had wakes on all three";

    FeedClient late{out};
    const auto joined = Clock::now();
    while (late.frames == 0) ASSERT_TRUE(late.read(10s)) << "no frame for the late joiner";
    const double waited_s = std::chrono::duration<double>(Clock::now() - joined).count();
    EXPECT_EQ(late.fleet.vessels_size(), 3);
    EXPECT_TRUE(late.first_births.live_set()) << "the first frame is a live-set snapshot";
    std::set<std::string> with_wake;
    for (const auto& v : late.live.vessels()) {
        if (v.live() > 100) with_wake.insert(v.key);
    }
    EXPECT_EQ(with_wake.size(), 3U) << "vessels with a wake in the first frame";
    std::printf("late joiner: first frame after %.3f s, %zu particles (publisher %zu)\n", waited_s,
                late.live.live(), tcp_live);
}

// What a tick costs the domain: a vessel's record only when it changes (here: when the
// bridge simulator's sentences or reports about it come) and once a fleet period, not every
// tick; the tick's births and poses in one Births_ sample where they fit its part size (the
// harbour's three vessels bear about 20 kB a tick), not one a vessel.
TEST(Dds, RecordsFollowChangesAndATickIsOnePart) {
    const std::string out = dds_uri("rates");
    WakedProcess w = start_publisher({"udp://127.0.0.1:0"}, out,
                                     "fleet_period_s = 1.0\nbirths_part_bytes = 60000\n");
    ASSERT_NE(w.stream_port, 0);
    const auto sim = start_sim("harbour.toml", w.source_port);
    FeedClient feed{out};  // a births reader, so that Births_ are written
    settle(feed, 1, 120);
    const auto sample = [&] {
        const std::string m = wake::testing::http_get(w.metrics_port, "/metrics");
        const std::string of = "wake_dds_samples_written_total{output=\"" + out + "\",topic=";
        return std::array<double, 3>{wake::testing::metric(m, "wake_tick_duration_seconds_count"),
                                     wake::testing::metric(m, of + "\"rt/wake/fleet\"}"),
                                     wake::testing::metric(m, of + "\"rt/wake/births\"}")};
    };
    const auto before = sample();
    for (int i = 0; i < 180; ++i) ASSERT_TRUE(feed.read(5s));  // 90 ticks: fleet and births
    const auto after = sample();
    const double ticks = after[0] - before[0];
    const double records = after[1] - before[1];
    const double parts = after[2] - before[2];
    const double seconds = ticks / 60.0;
    ASSERT_GT(ticks, 60.0);
    EXPECT_GE(records, 3.0 * std::floor(seconds)) << "each vessel at least once a fleet period";
    EXPECT_LT(records, 3.0 * ticks / 4.0) << "records every tick, or nearly";
    EXPECT_NEAR(parts, ticks, 2.0) << "one part a tick";
    std::printf("%.0f ticks: %.0f records (%.2f a vessel a second), %.0f Births_ parts\n", ticks,
                records, records / 3.0 / seconds, parts);
}

// A reader that stops reading loses births, and the daemon's tick goes on: a TCP births client
// gets every tick meanwhile, and the reader, reading again, is whole after the next live sets.
TEST(Dds, StalledReaderLosesBirthsNeverTheTick) {
    const std::string out = dds_uri("stall");
    WakedProcess w = start_publisher({"udp://127.0.0.1:0"}, out, "live_set_period_s = 0.5\n");
    ASSERT_NE(w.stream_port, 0);
    const auto sim = start_sim("harbour.toml", w.source_port);
    FeedClient dds{out};
    while (dds.frames < 30) ASSERT_TRUE(dds.read(10s));
    // The stall: 3 s of ticks the feed does not read, timed by the TCP client's frames.
    TcpBirthsClient tcp{w.stream_port};
    while (tcp.frames < 180) ASSERT_TRUE(tcp.read(5s));
    EXPECT_EQ(tcp.gaps, 0U) << "the daemon skipped ticks while a DDS reader stalled";
    EXPECT_EQ(tcp.out_of_step, 0U);
    const std::uint64_t frames_before = dds.frames;
    while (dds.frames < frames_before + 60) ASSERT_TRUE(dds.read(10s));
    EXPECT_GT(dds.feed->stats().births_lost, 0U) << "the stalled reader lost nothing?";
    // Whole again: vessels with their wakes.
    std::size_t with_wake = 0;
    for (const auto& v : dds.live.vessels()) with_wake += v.live() > 100 ? 1 : 0;
    EXPECT_EQ(with_wake, 3U);
    const std::string metrics = wake::testing::http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(wake::testing::metric(metrics, "wake_dds_ticks_dropped_total{"), 0.0);
}

// Hot standby: two waked fed the same ShipState_ publish with EXCLUSIVE ownership; a reader gets
// the stronger's samples alone, and when it is killed (-9), the standby's, within a few leases.
TEST(Dds, StandbyTakesOverWhenThePrimaryIsKilled) {
    const std::string in = dds_uri("standby-in");
    // A lease of 1 s, writers and readers (a reader's must be at least the writers'): on a
    // loaded machine a primary whose writer thread stalls for longer than 0.25 s is taken for
    // dead, rightly, and the standby's samples would come before the kill.
    const std::string out = dds_uri("standby-out") + "&lease=1";
    const std::string lease = "liveliness_lease_s = 1\n";
    const std::string table = lease + "live_set_period_s = 1\n";
    WakedProcess primary = start_publisher({in}, out, "ownership_strength = 10\n" + table);
    ASSERT_NE(primary.stream_port, 0);
    const auto sim = start_sim("harbour.toml", 0, in);
    FleetReader reader{out, true};
    // The primary's clock: the first that comes.
    std::uint64_t primary_clock = 0;
    const auto deadline = Clock::now() + 20s;
    while (primary_clock == 0 && Clock::now() < deadline) {
        for (const auto& s : reader.take(1s)) primary_clock = s.clock_id();
    }
    ASSERT_NE(primary_clock, 0U) << "no FleetState_ from the primary";
    WakedProcess standby = start_publisher({in}, out, "ownership_strength = 5\n" + table);
    ASSERT_NE(standby.stream_port, 0);
    // The standby publishes too (its writers' counts move), yet the reader hears the primary
    // alone.
    double written = 0.0;
    while (written < 6.0 && Clock::now() < deadline + 10s) {
        const std::string m = wake::testing::http_get(standby.metrics_port, "/metrics");
        written = wake::testing::metric(
            m, "wake_dds_samples_written_total{output=\"" + out + "\",topic=\"rt/wake/fleet\"}");
        for (const auto& s : reader.take(100ms)) {
            ASSERT_EQ(s.clock_id(), primary_clock) << "a weaker writer's sample got through";
        }
    }
    ASSERT_GE(written, 6.0) << "the standby never published";
    for (int i = 0; i < 10; ++i) {
        for (const auto& s : reader.take(100ms)) ASSERT_EQ(s.clock_id(), primary_clock);
    }
    FeedClient feed{out};
    settle(feed, 2, 30);
    const std::uint64_t fleet_before = feed.feed->stats().fleet_samples;

    primary.proc->signal(SIGKILL);
    const auto killed = Clock::now();
    std::uint64_t standby_clock = 0;
    std::set<std::string> keys;
    while (Clock::now() < killed + 10s && keys.size() < 3) {
        for (const auto& s : reader.take(50ms)) {
            if (s.clock_id() == primary_clock) continue;
            if (standby_clock == 0) {
                standby_clock = s.clock_id();
                std::printf("standby: first sample %.3f s after kill -9\n",
                            std::chrono::duration<double>(Clock::now() - killed).count());
            }
            keys.insert(s.key());
        }
    }
    EXPECT_NE(standby_clock, 0U) << "the standby never took over";
    EXPECT_EQ(keys.size(), 3U) << "vessels taken over";
    // The feed follows without being told: its frames go on, on what only the standby writes
    // now (FleetStates of the three for a second; the frames alone would not say it, since the
    // feed fills the gap's ticks at once when the standby's clock comes in).
    const auto until = Clock::now() + 20s;
    while (feed.feed->stats().fleet_samples < fleet_before + 180 && Clock::now() < until) {
        ASSERT_TRUE(feed.read(10s)) << "the feed stopped";
    }
    EXPECT_GE(feed.feed->stats().fleet_samples, fleet_before + 180);
    EXPECT_EQ(feed.fleet.vessels_size(), 3);
    // Every wake whole again by the standby's live sets (one a vessel each second here): the
    // primary's particles, on a clock of its own that may have run behind the wall's, can look
    // older on the standby's than they were.
    const auto wakes = [&] {
        std::size_t n = 0;
        for (const auto& v : feed.live.vessels()) n += v.live() > 100 ? 1 : 0;
        return n;
    };
    while (wakes() < 3 && Clock::now() < until) ASSERT_TRUE(feed.read(10s));
    std::string live;
    for (const auto& v : feed.live.vessels()) live += " " + v.key + "=" + std::to_string(v.live());
    const auto& st = feed.feed->stats();
    EXPECT_EQ(wakes(), 3U) << "live particles:" << live << "; births " << st.births_samples
                           << ", stale " << st.births_stale << ", late " << st.births_late
                           << ", live sets " << st.live_sets << ", foreign " << st.foreign_samples
                           << ", clocks " << st.clocks << "; set at tick " << feed.live.tick()
                           << " in step " << feed.live.in_step() << ", out of step "
                           << feed.live.stats().out_of_step << ", bad "
                           << feed.live.stats().bad_messages << ", resyncs "
                           << feed.live.stats().resyncs << ", vessel sets "
                           << feed.live.stats().vessel_sets << ", error "
                           << wake::client::births_error_name(feed.live.last_error());
}

// Shards: two waked with sources of their own publish into one domain and partition; a reader
// sees one fleet, the union of both, and a vessel both hear (here: the harbour's three, played
// to both) comes from the stronger alone.
TEST(Dds, TwoShardsMakeOneFleet) {
    const std::string in_a = dds_uri("shard-a");
    const std::string in_b = dds_uri("shard-b");
    const std::string out = dds_uri("shards");
    WakedProcess a = start_publisher({in_a}, out, "ownership_strength = 10\nshard = \"a\"\n");
    WakedProcess b = start_publisher({in_b}, out, "ownership_strength = 5\nshard = \"b\"\n");
    ASSERT_NE(a.stream_port, 0);
    ASSERT_NE(b.stream_port, 0);
    const auto harbour_a = start_sim("harbour.toml", 0, in_a);
    const auto turn_b = start_sim("turn.toml", 0, in_b);
    const auto harbour_b = start_sim("harbour.toml", 0, in_b);
    FleetReader reader{out, true};
    std::map<std::string, std::set<std::uint64_t>> clocks;
    const auto deadline = Clock::now() + 30s;
    while (Clock::now() < deadline && clocks.size() < 4) {
        for (const auto& s : reader.take(200ms)) clocks[s.key()].insert(s.clock_id());
    }
    ASSERT_EQ(clocks.size(), 4U) << "container, ferry, tug and turner";
    ASSERT_EQ(clocks["turner"].size(), 1U);
    const std::uint64_t b_clock = *clocks["turner"].begin();
    // A second look, once the reader has found both writers and taken what it had: the shared
    // vessels come from A alone.
    while (reader.matched() < 2 && Clock::now() < deadline) (void)reader.take(100ms);
    ASSERT_EQ(reader.matched(), 2);
    for (int i = 0; i < 5; ++i) (void)reader.take(100ms);
    clocks.clear();
    for (int i = 0; i < 20; ++i) {
        for (const auto& s : reader.take(100ms)) clocks[s.key()].insert(s.clock_id());
    }
    for (const char* key : {"container", "ferry", "tug"}) {
        ASSERT_EQ(clocks[key].size(), 1U) << key;
        EXPECT_NE(*clocks[key].begin(), b_clock) << key << " came from the weaker shard";
    }
    FeedClient feed{out};
    settle(feed, 2, 60);
    EXPECT_EQ(feed.fleet.vessels_size(), 4);
    EXPECT_EQ(feed.feed->stats().clocks, 2U);
    // Every vessel's wake, the turner's from B's births, the others' from A's alone.
    std::set<std::string> with_wake;
    for (const auto& v : feed.live.vessels()) {
        if (v.live() > 0) with_wake.insert(v.key);
    }
    EXPECT_EQ(with_wake, (std::set<std::string>{"container", "ferry", "tug", "turner"}));
    EXPECT_GT(feed.feed->stats().other_shard, 0U) << "B's births of A's vessels were taken";
}

}  // namespace
