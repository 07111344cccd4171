// waked end to end: the real daemon on ephemeral loopback ports, started and stopped by PID,
// fed over UDP, read through the stream client and the metrics endpoint.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>

#include <asio/connect.hpp>
#include <asio/ip/udp.hpp>
#include <asio/read.hpp>
#include <asio/write.hpp>

#include "ais_flood.hpp"
#include "codec/ship_state_datagram.hpp"
#include "config/loaders.hpp"
#include "fleet_watch.hpp"
#include "frame_compare.hpp"
#include "model/scenario.hpp"
#include "process.hpp"
#include "stream/client/frame_pairer.hpp"
#include "stream/client/positions.hpp"
#include "stream/stream_client.hpp"
#include "stream/wire.hpp"
#include "wake/v1/ship_state.pb.h"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using wake::testing::Process;

const std::string waked_bin = WAKED_BIN;
const std::string bridge_sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;

using wake::testing::nmea_sentence;
const auto sentence = nmea_sentence;
const auto own_ship = wake::testing::own_ship_datagram;

void udp_send(std::uint16_t port, const std::string& datagram) {
    (void)wake::testing::UdpSender{port}.send(datagram);
}

using wake::testing::http_get;
using wake::testing::metric;

using Waked = wake::testing::WakedProcess;

Waked start_waked(const std::string& extra_config = {}) {
    return wake::testing::start_waked(waked_bin, extra_config);
}

using wake::testing::find;
using Client = wake::testing::FleetWatch;

TEST(Waked, PrintsReadinessAndStopsCleanlyOnSigterm) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0) << "no readiness line";
    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(1s);
    ASSERT_TRUE(status.has_value()) << "still running 1 s after SIGTERM";
    EXPECT_TRUE(WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 0);
    EXPECT_NE(::kill(w.proc->pid(), 0), 0) << "a process is left behind";
}

TEST(Waked, AHeadingChangeShowsWithinTwoTicks) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    udp_send(w.source_port, own_ship(90.0, 10.0));
    ASSERT_TRUE(client.until(
        [](const auto& f) {
            const auto* v = find(f, "own");
            return v != nullptr && std::abs(v->heading_deg() - 90.0) < 0.01;
        },
        5s));
    for (int attempt = 0; attempt < 3; ++attempt) {
        // Caught up, then the send right as a fresh tick arrives: the daemon is at `before`.
        client.drain();
        const auto fresh = client.until([](const auto&) { return true; }, 2s);
        ASSERT_TRUE(fresh.has_value());
        const std::uint64_t before = fresh->tick();
        const double heading = attempt % 2 == 0 ? 180.0 : 90.0;
        udp_send(w.source_port, own_ship(heading, 10.0));
        const auto seen = client.until(
            [&](const auto& f) {
                const auto* v = find(f, "own");
                return v != nullptr && std::abs(v->heading_deg() - heading) < 0.01;
            },
            5s);
        ASSERT_TRUE(seen.has_value());
        EXPECT_LE(seen->tick() - before, 2U)
            << "heading shown at tick " << seen->tick() << ", sent after tick " << before;
    }
}

TEST(Waked, MalformedInputIsCountedAndIgnored) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    udp_send(w.source_port, own_ship(45.0, 8.0));
    ASSERT_TRUE(client.until([](const auto& f) { return find(f, "own") != nullptr; }, 5s));
    const std::string bad_checksum = "$HEHDT,300.0,T*00\r\n";
    const std::string overlong = sentence("HEHDT," + std::string(140, '1') + ",T");
    const char raw[] = {'\x00', '\xff', '\x13', '\x37', 'g',  'a', 'r',
                        'b',    'a',    'g',    'e',    '\r', '\n'};
    const std::string binary{raw, sizeof raw};
    const std::string impossible = sentence("HEHDT,400.0,T");
    for (int i = 0; i < 5; ++i) {
        udp_send(w.source_port, bad_checksum);
        udp_send(w.source_port, overlong);
        udp_send(w.source_port, binary);
        udp_send(w.source_port, impossible);
    }
    udp_send(w.source_port, own_ship(45.0, 8.0));  // a good one after them
    std::string body;
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
        body = http_get(w.metrics_port, "/metrics");
        if (metric(body, "reason=\"bad_checksum\"") >= 5 &&
            metric(body, "wake_datagrams_total") >= 22)
            break;
    }
    EXPECT_EQ(metric(body, "reason=\"bad_checksum\""), 5.0) << body;
    EXPECT_EQ(metric(body, "reason=\"too_long\""), 5.0) << body;
    EXPECT_GE(metric(body, "reason=\"no_start\""), 5.0) << body;
    EXPECT_EQ(metric(body, "reason=\"out_of_range\""), 5.0) << body;
    const auto f = client.until([](const auto& fs) { return find(fs, "own") != nullptr; }, 2s);
    ASSERT_TRUE(f.has_value());
    EXPECT_NEAR(find(*f, "own")->heading_deg(), 45.0, 0.01) << "bad input changed the state";
    EXPECT_TRUE(w.proc->running());
    // One summary line per source every log_interval_s (0.5 s here), not one per datagram.
    const auto read_log = [&] {
        std::ifstream log{w.dir / "stderr.log"};
        return std::string{std::istreambuf_iterator<char>{log}, {}};
    };
    const auto log_deadline = std::chrono::steady_clock::now() + 5s;
    while (read_log().find("rejected since start") == std::string::npos &&
           std::chrono::steady_clock::now() < log_deadline) {
        client.drain();  // waiting on the stream rather than sleeping
    }
    client.drain();
    w.proc->signal(SIGTERM);
    ASSERT_TRUE(w.proc->wait_exit(2s));
    const std::string text = read_log();
    std::size_t lines = 0;
    for (std::size_t p = text.find("rejected since start"); p != std::string::npos;
         p = text.find("rejected since start", p + 1)) {
        ++lines;
    }
    EXPECT_GE(lines, 1U) << text;
    EXPECT_LE(lines, 3U) << text;
}

TEST(Waked, AStalledSubscriberDoesNotDelayAFastOne) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    udp_send(w.source_port, own_ship(0.0, 15.0));
    // The stalled one asks for every particle and never reads, through a small window.
    Client stalled{w.stream_port, /*particles=*/true, /*rcvbuf=*/4096};
    Client fast{w.stream_port};
    ASSERT_TRUE(fast.until([](const auto& f) { return find(f, "own") != nullptr; }, 5s));
    std::uint64_t last = fast.drain();
    int consecutive = 0;
    int gaps = 0;
    for (int i = 0; i < 180; ++i) {
        udp_send(w.source_port, own_ship(0.0, 15.0));  // keep the ship live and emitting
        wake::v1::ServerMessage m;
        ASSERT_FALSE(fast.c->read(m, 2s));
        if (!m.has_fleet()) continue;
        if (m.fleet().tick() == last + 1) {
            ++consecutive;
        } else {
            ++gaps;
        }
        last = m.fleet().tick();
    }
    // Gaps can come from the daemon skipping an overrun tick on a loaded machine; what the
    // stalled client must not cause is frames dropped for the fast one.
    EXPECT_GT(consecutive, 150) << gaps << " gaps";
    const std::string body = http_get(w.metrics_port, "/metrics");
    const auto dropped_for = [&](const std::string& client_id) {
        std::istringstream in{body};
        std::string line;
        while (std::getline(in, line)) {
            if (line.rfind("wake_stream_frames_total{", 0) == 0 &&
                line.find("client=\"" + client_id + "\"") != std::string::npos &&
                line.find("outcome=\"dropped\"") != std::string::npos) {
                return std::stod(line.substr(line.rfind(' ') + 1));
            }
        }
        return -1.0;
    };
    EXPECT_GT(dropped_for("1"), 0.0) << body;  // the stalled one, connected first
    EXPECT_EQ(dropped_for("2"), 0.0) << body;
}

TEST(Waked, SighupReloadsAndKeepsClients) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    udp_send(w.source_port, own_ship(10.0, 5.0));
    ASSERT_TRUE(client.until([](const auto& f) { return find(f, "own") != nullptr; }, 5s));
    w.proc->signal(SIGHUP);
    std::string body;
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline) {
        body = http_get(w.metrics_port, "/metrics");
        if (metric(body, "wake_config_reloads_total") >= 1.0) break;
    }
    EXPECT_EQ(metric(body, "wake_config_reloads_total"), 1.0);
    const std::uint64_t before = client.drain();
    const auto after = client.until([&](const auto& f) { return f.tick() > before + 30; }, 5s);
    EXPECT_TRUE(after.has_value()) << "the client stopped receiving after SIGHUP";
    EXPECT_TRUE(w.proc->running());
    EXPECT_EQ(metric(body, "wake_stream_clients"), 1.0);
}

TEST(Waked, FailedSighupReloadsAreCountedByReasonAndKeepTheRunningConfiguration) {
    Waked w = start_waked();
    ASSERT_NE(w.metrics_port, 0);
    const auto cfg = w.dir / "waked.toml";
    const auto failures = [&](const std::string& body, const std::string& reason) {
        return metric(body, "wake_config_reload_failures_total{reason=\"" + reason + "\"}");
    };
    // Each SIGHUP below is waited for through the metric it must move: the next one is only
    // sent when the daemon has answered the last.
    const auto reload = [&](const std::string& reason, double expected) {
        w.proc->signal(SIGHUP);
        std::string body;
        const auto deadline = std::chrono::steady_clock::now() + 5s;
        while (std::chrono::steady_clock::now() < deadline) {
            body = http_get(w.metrics_port, "/metrics");
            if (reason.empty() ? metric(body, "wake_config_reloads_total") >= expected
                               : failures(body, reason) >= expected) {
                break;
            }
        }
        return body;
    };
    struct Case {
        const char* legend;
        const char* reason;
        std::string text;  // the file's new contents; empty: the file removed
    };
    const Case cases[] = {
        {"a value out of range", "invalid", "tick_hz = 0\n"},
        {"not TOML", "syntax", "tick_hz = = 60\n"},
        {"the file gone", "unreadable", ""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        if (c.text.empty()) {
            std::filesystem::remove(cfg);
        } else {
            std::ofstream{cfg} << c.text;
        }
        const std::string body = reload(c.reason, 1.0);
        EXPECT_EQ(failures(body, c.reason), 1.0) << body;
        EXPECT_EQ(metric(body, "wake_config_reloads_total"), 0.0) << body;
        EXPECT_TRUE(w.proc->running());
    }
    std::ofstream{cfg} << "tick_hz = 60\n";
    const std::string body = reload("", 1.0);
    EXPECT_EQ(metric(body, "wake_config_reloads_total"), 1.0) << body;
    for (const char* reason : {"invalid", "syntax", "unreadable"}) {
        EXPECT_EQ(failures(body, reason), 1.0) << reason << "\n" << body;
    }
    EXPECT_EQ(failures(body, "no_file"), 0.0) << body;
}

TEST(Waked, TracksTheBridgeSimulatorsFleetWithinAMetreAndDrawsWakesBehindIt) {
    // The simulator sends its 100 datagrams at once (--speedup 0): more than the kernel's
    // default receive queue holds on loopback (about 46) if waked is slow to read, as a debug
    // build on a loaded machine is. A daemon fed in bursts gets a larger queue.
    Waked w = start_waked(  // origin: the harbour scenario's
        "sources = [\"udp://127.0.0.1:0\"]\n"
        "[source.\"udp://127.0.0.1:0\"]\nreceive_buffer_bytes = 4194304\n");
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port, /*particles=*/true};
    // 5 s of the harbour scenario at 10 Hz, sent as fast as it can go: steps t = 0 … 4.9 s.
    Process sim{
        {bridge_sim_bin, "--scenario", source_dir + "/config/scenarios/harbour.toml", "--udp",
         "127.0.0.1:" + std::to_string(w.source_port), "--seconds", "5", "--speedup", "0"},
        (w.dir / "bridge-sim.log").string()};
    const auto sim_status = sim.wait_exit(20s);
    ASSERT_TRUE(sim_status.has_value());
    ASSERT_EQ(WEXITSTATUS(*sim_status), 0);

    const auto classes = wake::model::builtin_vessel_classes();
    const auto loaded =
        wake::config::load_scenario(source_dir + "/config/scenarios/harbour.toml", classes);
    ASSERT_TRUE(loaded) << loaded.error().message;
    const wake::model::Scenario& sc = *loaded;
    wake::model::ScenarioPlayer player{sc};
    for (int k = 0; k < 49; ++k) player.step(0.1);  // the last step sent: t = 4.9 s
    ASSERT_NEAR(player.time_s(), 4.9, 1e-9);

    // Every vessel's last report is in once the tick has taken all 100 datagrams (the source's
    // thread may still be reading them when the simulator exits) and each key has been seen
    // for a few ticks.
    ASSERT_TRUE(wake::testing::wait_taken(w.metrics_port, 100, 10s));
    client.drain();
    wake::v1::ServerMessage m;
    std::optional<wake::v1::FleetState> fleet;
    std::optional<wake::v1::ParticleFrame> particles;
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (std::chrono::steady_clock::now() < deadline && !(fleet && particles)) {
        if (client.c->read(m, 500ms)) continue;
        if (m.has_fleet() && m.fleet().vessels_size() == 3) fleet = m.fleet();
        if (m.has_particles() && fleet && m.particles().tick() == fleet->tick())
            particles = m.particles();
    }
    ASSERT_TRUE(fleet.has_value());
    ASSERT_TRUE(particles.has_value());
    for (std::size_t i = 0; i < sc.vessels.size(); ++i) {
        const auto& sv = sc.vessels[i];
        const std::string key = i == 0 ? "own" : std::to_string(sv.mmsi);
        SCOPED_TRACE(key);
        const auto* v = find(*fleet, key);
        ASSERT_NE(v, nullptr);
        // The truth of the last report, carried on by dead reckoning for the report's age.
        const wake::model::TruthState& t = player.truth(i);
        const double e = t.east_m + t.speed_mps * v->age_s() * std::sin(t.heading_rad);
        const double n = t.north_m + t.speed_mps * v->age_s() * std::cos(t.heading_rad);
        EXPECT_LT(std::hypot(v->east_m() - e, v->north_m() - n), 1.0)
            << "at " << v->east_m() << "," << v->north_m() << ", expected " << e << "," << n;
        EXPECT_NEAR(v->heading_deg(), sv.heading_deg, 0.6);
        EXPECT_NEAR(v->speed_kn(), sv.speed_kn, 0.1);

        // The wake: ship-wave and stern particles lie behind the vessel's centre.
        const wake::v1::ParticleFrame::VesselParticles* vp = nullptr;
        for (const auto& p : particles->vessels()) {
            if (p.key() == key) vp = &p;
        }
        ASSERT_NE(vp, nullptr);
        ASSERT_EQ(vp->encoding(), wake::v1::ENCODING_FLOAT32);
        const std::string& bytes = vp->positions();
        std::size_t index = 0;
        double aft_sum = 0.0;
        std::size_t aft_count = 0;
        const double h = v->heading_deg() * M_PI / 180.0;
        for (const auto& run : vp->runs()) {
            for (std::uint32_t j = 0; j < run.count(); ++j, ++index) {
                if (run.emitter() == wake::v1::EMITTER_BOW) continue;
                float xy[2];
                std::memcpy(xy, bytes.data() + index * 12, sizeof xy);
                const double forward =
                    (xy[0] - v->east_m()) * std::sin(h) + (xy[1] - v->north_m()) * std::cos(h);
                aft_sum += -forward;
                ++aft_count;
            }
        }
        ASSERT_GT(aft_count, 200U);
        EXPECT_GT(aft_sum / static_cast<double>(aft_count), 0.0) << "wake not behind the vessel";
    }
}

// The other two datagram formats: IEC 61162-450 (the tag block's source joins the own ship's
// key) and our protobuf ShipState (keyed as the sender says, sizes included).
TEST(Waked, AcceptsIec61162450AndShipStateDatagrams) {
    struct Case {
        const char* format;
        std::vector<std::string> keys;
    };
    const Case cases[] = {
        {"iec61162-450", {"own/WAKESIM", "244456000", "244789000"}},
        {"proto", {"container", "ferry", "tug"}},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.format);
        Waked w = start_waked();
        ASSERT_NE(w.stream_port, 0);
        Client client{w.stream_port};
        Process sim{{bridge_sim_bin, "--scenario", source_dir + "/config/scenarios/harbour.toml",
                     "--udp", "127.0.0.1:" + std::to_string(w.source_port), "--seconds", "2",
                     "--speedup", "0", "--format", c.format},
                    (w.dir / "bridge-sim.log").string()};
        const auto st = sim.wait_exit(20s);
        ASSERT_TRUE(st.has_value());
        ASSERT_EQ(WEXITSTATUS(*st), 0);
        const auto f = client.until(
            [&](const auto& fs) {
                for (const auto& k : c.keys) {
                    if (find(fs, k) == nullptr) return false;
                }
                return true;
            },
            5s);
        ASSERT_TRUE(f.has_value()) << "not every vessel arrived";
        EXPECT_EQ(f->vessels_size(), 3);
        if (std::string{c.format} == "proto") {
            EXPECT_DOUBLE_EQ(find(*f, "container")->length_m(), 200.0);
            EXPECT_DOUBLE_EQ(find(*f, "ferry")->beam_m(), 14.0);
        }
        const std::string body = http_get(w.metrics_port, "/metrics");
        EXPECT_TRUE(std::isnan(metric(body, "wake_rejects_total{"))) << body;
    }
}

// A port already taken is a start-up error for every listener: status 2, a line naming the URI
// and why, no readiness line. It used to be, for metrics, a fallback to 0.0.0.0 on a random
// port (`waked ready ... metrics=http://0.0.0.0:45297`).
TEST(Waked, APortInUseExitsTwoNamingIt) {
    struct Case {
        const char* legend;
        const char* option;  // the waked option given the taken port
        const char* scheme;
        bool udp;
    };
    const Case cases[] = {
        {"stream port taken", "--stream", "tcp", false},
        {"metrics port taken", "--metrics", "http", false},
        {"source port taken", "--source", "udp", true},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        asio::io_context io;
        // Held by this test for the whole case: a listening TCP socket or a bound UDP one.
        asio::ip::tcp::acceptor tcp{io};
        asio::ip::udp::socket udp{io};
        std::uint16_t port = 0;
        if (c.udp) {
            udp.open(asio::ip::udp::v4());
            udp.bind({asio::ip::address_v4::loopback(), 0});
            port = udp.local_endpoint().port();
        } else {
            tcp.open(asio::ip::tcp::v4());
            tcp.bind({asio::ip::address_v4::loopback(), 0});
            tcp.listen();
            port = tcp.local_endpoint().port();
        }
        const std::string uri = std::string{c.scheme} + "://127.0.0.1:" + std::to_string(port);
        std::vector<std::string> argv = {
            waked_bin,   "--config",           "/dev/null", "--stream",         "tcp://127.0.0.1:0",
            "--metrics", "http://127.0.0.1:0", "--source",  "udp://127.0.0.1:0"};
        for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
            if (argv[i] == c.option) argv[i + 1] = uri;
        }
        const fs::path dir =
            fs::temp_directory_path() / ("waked-port-" + std::to_string(::getpid()));
        fs::create_directories(dir);
        Process p{argv, (dir / "err.log").string()};
        const auto line = p.read_line(10s);
        EXPECT_FALSE(line.has_value()) << "printed: " << *line;
        const auto status = p.wait_exit(10s);
        ASSERT_TRUE(status.has_value());
        ASSERT_TRUE(WIFEXITED(*status));
        EXPECT_EQ(WEXITSTATUS(*status), 2);
        std::ifstream err{dir / "err.log"};
        const std::string text{std::istreambuf_iterator<char>{err}, {}};
        EXPECT_NE(text.find("cannot start"), std::string::npos) << text;
        // A source is opened (a socket, a bus, a file); the stream and the metrics listen.
        const std::string how = c.udp ? ": cannot open: " : ": cannot listen: ";
        EXPECT_NE(text.find(uri + how + "Address already in use"), std::string::npos) << text;
        fs::remove_all(dir);
    }
}

// libprotobuf writes an ERROR line for every string that is not UTF-8, and the stream server a
// line per client: 300 clients sending such a Subscribe must leave a few lines, counted.
TEST(Waked, InvalidUtf8SubscribesAreGarbageAndTheLogStaysBounded) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    // ClientMessage{subscribe: Subscribe{vessel_keys: "\xFF\xFEkey"}}, delimited.
    const std::string bad = std::string{"\x09\x0A\x07\x0A\x05\xFF\xFEkey", 10};
    constexpr int clients = 300;
    for (int i = 0; i < clients; ++i) {
        asio::io_context io;
        asio::ip::tcp::socket s{io};
        s.connect({asio::ip::address_v4::loopback(), w.stream_port});
        asio::write(s, asio::buffer(bad));
        char byte = 0;
        std::error_code ec;
        s.read_some(asio::buffer(&byte, 1), ec);  // the server closes it
        EXPECT_TRUE(ec == asio::error::eof || ec == asio::error::connection_reset) << ec.message();
    }
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_stream_disconnects_total{reason=\"unparseable\"}"), clients)
        << body;
    EXPECT_GE(metric(body, "wake_protobuf_log_messages_total"), clients);
    EXPECT_GT(metric(body, "wake_protobuf_log_suppressed_total"), 0.0);
    w.proc->signal(SIGTERM);
    ASSERT_TRUE(w.proc->wait_exit(10s).has_value());
    std::ifstream err{w.dir / "stderr.log"};
    std::size_t lines = 0;
    for (std::string line; std::getline(err, line);) ++lines;
    // One a client would be 600 stream lines and 300 of libprotobuf.
    EXPECT_LT(lines, 100U);
}

// The issue's example: with 300 idle connections held, the 65th connection on was refused and
// a real wake-tap got "Connection reset by peer". Now idle connections only evict each other.
TEST(Waked, AWakeTapIsServedWhileThreeHundredIdleConnectionsAreHeld) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    asio::io_context io;
    std::vector<std::unique_ptr<asio::ip::tcp::socket>> idle;
    for (int i = 0; i < 300; ++i) {
        idle.push_back(std::make_unique<asio::ip::tcp::socket>(io));
        idle.back()->connect({asio::ip::address_v4::loopback(), w.stream_port});
    }
    // Until waked has taken them all: all but the last few evicted, none refused.
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    double evicted = 0;
    while (std::chrono::steady_clock::now() < deadline && evicted < 300 - 16) {
        evicted = metric(http_get(w.metrics_port, "/metrics"),
                         "wake_stream_disconnects_total{reason=\"evicted_unsubscribed\"}");
    }
    ASSERT_GE(evicted, 300 - 16);
    Process tap{{WAKE_TAP_BIN, "tcp://127.0.0.1:" + std::to_string(w.stream_port), "--frames", "3",
                 "--timeout", "10"},
                (w.dir / "tap.log").string()};
    const auto status = tap.wait_exit(20s);
    ASSERT_TRUE(status.has_value());
    std::ifstream log{w.dir / "tap.log"};
    const std::string text{std::istreambuf_iterator<char>{log}, {}};
    EXPECT_EQ(WEXITSTATUS(*status), 0) << text;
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_stream_disconnects_total{reason=\"too_many_clients\"}"), 0.0);
    EXPECT_EQ(metric(body, "wake_stream_disconnects_total{reason=\"too_many_from_address\"}"), 0.0);
}

/// waked on the configuration `text` exits 2 having written the file's name and `error`, no more.
void expect_refused(const fs::path& dir, const std::string& text, const std::string& error) {
    const wake::testing::ConfigRun r = wake::testing::run_waked_on_config(waked_bin, dir, text);
    ASSERT_TRUE(r.status.has_value());
    EXPECT_EQ(WEXITSTATUS(*r.status), 2);
    EXPECT_EQ(r.stderr_text, (dir / "bad.toml").string() + error);
}

// Each source kind reads its own keys of [source."URI"]; the daemon its common ones; a key
// nobody reads, a value of the wrong type or a URI no kind takes is named with its line.
TEST(Waked, SourceTablesAreReadByTheirKindAndTheDaemon) {
    const fs::path dir = fs::temp_directory_path() / ("waked-src-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    struct Case {
        const char* text;
        const char* error;
    };
    const Case cases[] = {
        {"sources = [\"udp://127.0.0.1:0\"]\n[source.\"udp://127.0.0.1:0\"]\n"
         "require_checksum = \"yes\"\n",
         ":3: source.\"udp://127.0.0.1:0\".require_checksum: expected true or false\n"},
        {"sources = [\"udp://127.0.0.1:0\"]\n[source.\"udp://127.0.0.1:0\"]\npriority = 5\n"
         "baud = 4800\n",
         ":4: source.\"udp://127.0.0.1:0\".baud: unknown key\n"},
        {"sources = [\n  \"udp://127.0.0.1:0\",\n  \"serial:/dev/ttyUSB0\",\n]\n",
         ":3: sources: \"serial:/dev/ttyUSB0\": unsupported scheme 'serial' (sources are "
         "udp://HOST:PORT, can://IFNAME, candump:PATH[?speed=X|max][&loop=N|i], "
         "file:PATH[?speed=X|max][&rate=N][&loop=N|i], "
         "modbus-tcp://HOST[:PORT][?unit=ID&map=NAME&interval_ms=MS], "
         "modbus-rtu:DEVICE[?baud=B&parity=N|E|O&unit=ID&map=NAME&interval_ms=MS], "
         "dis://HOST[:PORT][?exercise=N], signalk://HOST[:PORT], signalks://HOST[:PORT], "
         "dds://DOMAIN[?partition=NAME])\n"},
        {"sources = [\"udp://127.0.0.1\"]\n",
         ":1: sources: \"udp://127.0.0.1\": missing :PORT after the host\n"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        expect_refused(dir, c.text, c.error);
    }
    // On the command line, likewise, without a file to name.
    Process p{{waked_bin, "--config", "/dev/null", "--source", "can0"}, (dir / "err.log").string()};
    const auto status = p.wait_exit(5s);
    ASSERT_TRUE(status.has_value());
    EXPECT_EQ(WEXITSTATUS(*status), 2);
    std::ifstream err{dir / "err.log"};
    const std::string text{std::istreambuf_iterator<char>{err}, {}};
    EXPECT_EQ(text,
              "--source: can0: expected a URI (udp://HOST:PORT, can://IFNAME, "
              "candump:PATH[?speed=X|max][&loop=N|i], file:PATH[?speed=X|max][&rate=N][&loop=N|i], "
              "modbus-tcp://HOST[:PORT][?unit=ID&map=NAME&interval_ms=MS], "
              "modbus-rtu:DEVICE[?baud=B&parity=N|E|O&unit=ID&map=NAME&interval_ms=MS], "
              "dis://HOST[:PORT][?exercise=N], signalk://HOST[:PORT], signalks://HOST[:PORT], "
              "dds://DOMAIN[?partition=NAME])\n");
    fs::remove_all(dir);
}

TEST(Waked, EachSourcesStateIsExported) {
    Waked w = start_waked("");
    ASSERT_NE(w.stream_port, 0);
    const std::string body = http_get(w.metrics_port, "/metrics");
    const std::string source = "source=\"udp://127.0.0.1:" + std::to_string(w.source_port) + "\"";
    EXPECT_EQ(metric(body, "wake_source_up{" + source + "}"), 1.0) << body;
    EXPECT_EQ(metric(body, "wake_source_state{" + source + ",state=\"live\"}"), 1.0) << body;
    EXPECT_EQ(metric(body, "wake_source_state{" + source + ",state=\"failed\"}"), 0.0) << body;
    EXPECT_EQ(metric(body, "wake_source_reconnects_total{" + source + "}"), 0.0) << body;
}

TEST(Waked, ConfigErrorsExitTwoBeforeAnySocketOpens) {
    const fs::path dir = fs::temp_directory_path() / ("waked-bad-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream{dir / "bad.toml"} << "tick_hz = 60\nmax_vessels = -3\n";
    Process p{{waked_bin, "--config", (dir / "bad.toml").string()}, (dir / "err.log").string()};
    const auto status = p.wait_exit(5s);
    ASSERT_TRUE(status.has_value());
    EXPECT_EQ(WEXITSTATUS(*status), 2);
    std::ifstream err{dir / "err.log"};
    std::string text{std::istreambuf_iterator<char>{err}, {}};
    EXPECT_EQ(text,
              (dir / "bad.toml").string() + ":2: max_vessels: value -3 outside [1, 100000]\n");
    fs::remove_all(dir);
}

// Refusals say what is wrong in the file's own terms: an MMSI of 0 is refused as a value (AIS's
// "none", never a vessel's), and numbers print as they were written, with the real bounds.
TEST(Waked, ConfigRefusalsPrintTheValueAndTheBoundsAsWritten) {
    const fs::path dir = fs::temp_directory_path() / ("waked-msg-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    struct Case {
        const char* legend;
        const char* text;
        const char* error;
    };
    const Case cases[] = {
        {"mmsi 0", "[[vessel]]\nmmsi = 0\nlength_m = 20\n",
         ":2: vessel[0].mmsi: value 0 outside [1, 999999999]\n"},
        {"ten digits", "[[vessel]]\nmmsi = 1000000000\nlength_m = 20\n",
         ":2: vessel[0].mmsi: value 1000000000 outside [1, 999999999]\n"},
        {"not an integer", "[[vessel]]\nmmsi = 2.5e8\n",
         ":2: vessel[0].mmsi: expected an integer\n"},
        {"nothing to know it by", "tick_hz = 60\n[[vessel]]\nlength_m = 20\n",
         ":2: vessel[0].mmsi: a vessel needs a key, an mmsi or a name\n"},
        {"a large whole number", "world_radius_km = 30000000\n",
         ":1: world_radius_km: value 30000000 outside [1, 20000]\n"},
        {"a fraction", "log_interval_s = 0.0625\n",
         ":1: log_interval_s: value 0.0625 outside [0.1, 3600]\n"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        expect_refused(dir, c.text, c.error);
    }
    fs::remove_all(dir);
}

}  // namespace

namespace {

/// The metrics body once `pred(body)` holds, or the last one read by the deadline.
template <class Pred>
std::string metrics_when(std::uint16_t port, Pred pred, std::chrono::milliseconds timeout) {
    std::string body;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        body = http_get(port, "/metrics");
        if (pred(body)) break;
    }
    return body;
}

TEST(Waked, RealDevicesSentencesAreAcceptedAsGpsdAcceptsThem) {
    // From gpsd's regression logs (../shared/corpora/gpsd-daemon/) and gpsd's AIS sample: each
    // of these was refused (too_long, bad_field, too_few_fields, fragment_out_of_order).
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    const std::string lines[] = {
        // Trimble RTK (nmea-rtk.log): 90 and 87 characters. 7,000 km from the origin.
        "$GNGGA,132819.60,4134.49795459,N,09345.03431408,W,2,10,0.9,278.161,M,-31.442,M,6.6,"
        "0133*6A\r\n",
        "$GNRMC,132819.60,A,4134.49795459,N,09345.03431408,W,0.148,124.888,180320,11.5985,E,"
        "D*3F\r\n",
        // Saab R4 (saab-r4.log): GGA of 13 fields, RMC with the mode where E/W belongs.
        "$GPGGA,130711,5012.790800,N,00806.879600,W,2,,,,,,,*6A\r\n",
        "$GPRMC,130711.00,A,5012.790800,N,00806.879600,W,0.5,3.0,010611,,A*6A\r\n",
        // Motorola T805 (motorola-t805.log) and an empty variation with a direction.
        "$GPRMC,212614.879,A,4839.9488,N,00214.8863,E,0.56,344.41,181207,0,A*77\r\n",
        "$GPRMC,105029.80,A,5612.9978,N,00306.7359,W,0.174,318.057,081009,,W,A*14\r\n",
        // An 86-character AIS first fragment and its second: a type 5, static data only.
        "!AIVDM,2,1,0,A,56K2=I02ADS``C;W3J0PuE8Tr0pvs>222222221@6`8376630:2T81SP`3iQ`888,0*51\r\n",
        "!AIVDM,2,2,0,A,8888880,2*24\r\n",
    };
    for (const std::string& line : lines) udp_send(w.source_port, line);
    // The RTK fix again, last, so that it is the own ship's position.
    udp_send(w.source_port, lines[1]);
    const std::string body = metrics_when(
        w.metrics_port, [](const std::string& b) { return metric(b, "wake_lines_total") >= 9; },
        5s);
    EXPECT_EQ(metric(body, "wake_lines_total"), 9.0) << body;
    EXPECT_TRUE(std::isnan(metric(body, "wake_rejects_total"))) << "nothing rejected:\n" << body;
    EXPECT_EQ(metric(body, "wake_ais_fragments_buffered_total"), 1.0) << body;
    // Every line is decoded, rejected or buffered: 8 observations, 0 rejects, 1 fragment.
    EXPECT_EQ(metric(body, "sentence=\"RMC\"") + metric(body, "sentence=\"GGA\"") +
                  metric(body, "sentence=\"VDM:5\""),
              8.0)
        << body;

    const auto f = client.until(
        [](const auto& fs) {
            const auto* own = find(fs, "own");
            return own != nullptr && own->has_lat_deg() && own->lat_deg() < 45.0 &&
                   find(fs, "431000932") != nullptr;
        },
        5s);
    ASSERT_TRUE(f.has_value());
    const auto* own = find(*f, "own");
    // The RTK fix exactly, 7,000 km out (the plane's round trip was thousands of km off
    // there), moved only by 0.148 kn of dead reckoning since: well under 1e-6°.
    EXPECT_NEAR(own->lat_deg(), 41.0 + 34.49795459 / 60.0, 1e-6);
    EXPECT_NEAR(own->lon_deg(), -(93.0 + 45.03431408 / 60.0), 1e-6);
    EXPECT_NEAR(own->heading_deg(), 124.888, 1e-6) << "course over ground stands in";
    EXPECT_FALSE(own->emitting()) << "beyond world_radius_km: tracked, not emitting";
    const auto* ship = find(*f, "431000932");
    EXPECT_EQ(ship->name(), "HOURIN NO.3");
    EXPECT_FALSE(ship->has_lat_deg() || ship->has_lon_deg()) << "a ghost at the origin";
    EXPECT_FALSE(ship->has_heading_deg());
    EXPECT_FALSE(ship->has_speed_kn());
    EXPECT_FALSE(ship->emitting());
    EXPECT_EQ(ship->length_m(), 61.0) << "to_bow 53 + to_stern 8";
    // Sources and metrics name the port the source is bound to, not the configured :0.
    ASSERT_EQ(own->sources_size(), 1);
    EXPECT_EQ(own->sources(0), "udp://127.0.0.1:" + std::to_string(w.source_port));
    EXPECT_NE(body.find("source=\"udp://127.0.0.1:" + std::to_string(w.source_port) + "\""),
              std::string::npos);
    EXPECT_EQ(body.find("udp://127.0.0.1:0\""), std::string::npos) << body;
}

// A survey receiver writes its RMC's magnetic variation as 999.9 ("unknown"): waked keeps the
// fix, speed and course, as gpsd does, and counts only the variation as dropped.
/// What a waked that was sent `rmc` alone says: its metrics once the field drop `dropped` is
/// counted, and the own ship once it has a position (none if it never has).
struct RmcOutcome {
    std::string body;
    std::optional<wake::v1::FleetState> fleet;
};
RmcOutcome send_rmc(const std::string& rmc, const std::string& dropped) {
    Waked w = start_waked();
    EXPECT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    udp_send(w.source_port, rmc);
    RmcOutcome r;
    r.body = metrics_when(
        w.metrics_port, [&](const std::string& b) { return metric(b, dropped) >= 1; }, 5s);
    r.fleet = client.until(
        [](const auto& fs) {
            const auto* own = find(fs, "own");
            return own != nullptr && own->has_lat_deg();
        },
        5s);
    return r;
}

TEST(Waked, AnRmcWithVariation999point9KeepsItsFixAndCountsTheField) {
    const std::string dropped = "field=\"magnetic_variation\",reason=\"sentinel\"";
    const RmcOutcome r = send_rmc(
        "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,999.9,E*7A\r\n", dropped);
    EXPECT_EQ(metric(r.body, dropped), 1.0) << r.body;
    EXPECT_TRUE(std::isnan(metric(r.body, "wake_rejects_total"))) << "nothing rejected:\n"
                                                                  << r.body;
    EXPECT_EQ(metric(r.body, "sentence=\"RMC\""), 1.0) << r.body;
    ASSERT_TRUE(r.fleet.has_value()) << "the receiver's own ship has no position";
    const auto* own = find(*r.fleet, "own");
    EXPECT_NEAR(own->lat_deg(), 48.0 + 7.038 / 60.0, 1e-4);
    EXPECT_NEAR(own->speed_kn(), 22.4, 1e-6);
}

// The same receiver's SOG as 999.9: in range for the decoder, beyond the model's 80 kn. The
// tracker drops the speed, counted, and keeps the fix and course instead of the whole RMC.
TEST(Waked, AnRmcWithSpeed999point9KeepsItsFixAndCountsTheSpeed) {
    const std::string dropped = "source=\"tracker\",field=\"sog\",reason=\"out_of_range\"";
    const RmcOutcome r = send_rmc(
        "$GPRMC,123519,A,4807.038,N,01131.000,E,999.9,084.4,230394,003.1,W*6E\r\n", dropped);
    EXPECT_EQ(metric(r.body, dropped), 1.0) << r.body;
    EXPECT_TRUE(std::isnan(metric(r.body, "wake_rejects_total"))) << "nothing rejected:\n"
                                                                  << r.body;
    ASSERT_TRUE(r.fleet.has_value()) << "the receiver's own ship has no position";
    const auto* own = find(*r.fleet, "own");
    EXPECT_NEAR(own->lat_deg(), 48.0 + 7.038 / 60.0, 1e-4);
    EXPECT_FALSE(own->has_speed_kn()) << own->speed_kn();
}

// A vessel's name and sources go into each tick's FleetState only when they changed: a name
// heard after the vessel was tracked (a type 5 after its position reports) still shows.
TEST(Waked, ANameHeardLaterShowsInTheFleetState) {
    Waked w = start_waked();
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    udp_send(w.source_port, wake::testing::flood_report(431000932, 0));
    const auto unnamed = client.until(
        [](const auto& fs) {
            const auto* v = find(fs, "431000932");
            return v != nullptr && v->has_lat_deg();
        },
        5s);
    ASSERT_TRUE(unnamed.has_value());
    EXPECT_EQ(find(*unnamed, "431000932")->name(), "");
    ASSERT_EQ(find(*unnamed, "431000932")->sources_size(), 1);
    // Ticks go by with it unnamed, then its static data (gpsd's sample, as above).
    ASSERT_TRUE(client.until([&](const auto& fs) { return fs.tick() > unnamed->tick() + 5; }, 5s));
    udp_send(w.source_port,
             "!AIVDM,2,1,0,A,56K2=I02ADS``C;W3J0PuE8Tr0pvs>222222221@6`8376630:2T81SP`3iQ`888,0*51"
             "\r\n");
    udp_send(w.source_port, "!AIVDM,2,2,0,A,8888880,2*24\r\n");
    const auto named = client.until(
        [](const auto& fs) {
            const auto* v = find(fs, "431000932");
            return v != nullptr && v->name() == "HOURIN NO.3";
        },
        5s);
    ASSERT_TRUE(named.has_value());
    EXPECT_EQ(find(*named, "431000932")->sources(0),
              "udp://127.0.0.1:" + std::to_string(w.source_port));
    // And it stays named in the ticks after.
    const auto later =
        client.until([&](const auto& fs) { return fs.tick() > named->tick() + 3; }, 5s);
    ASSERT_TRUE(later.has_value());
    ASSERT_NE(find(*later, "431000932"), nullptr);
    EXPECT_EQ(find(*later, "431000932")->name(), "HOURIN NO.3");
}

TEST(Waked, TheOwnShipTakesItsSizeFromTheTableByKey) {
    // The demo's 200 m container ship was drawn as a 100 × 16 m default: NMEA carries no size.
    Waked w = start_waked(
        "[[vessel]]\nkey = \"own\"\nlength_m = 200\nbeam_m = 32\nclass = \"container\"\n");
    ASSERT_NE(w.stream_port, 0);
    Client client{w.stream_port};
    udp_send(w.source_port, own_ship(90.0, 18.0));
    const auto f = client.until([](const auto& fs) { return find(fs, "own") != nullptr; }, 5s);
    ASSERT_TRUE(f.has_value());
    EXPECT_EQ(find(*f, "own")->length_m(), 200.0);
    EXPECT_EQ(find(*f, "own")->beam_m(), 32.0);
    EXPECT_TRUE(find(*f, "own")->emitting());
}

}  // namespace

namespace {

TEST(Waked, DatagramsTheKernelDropsAreCounted) {
    // A blind flood once lost 47,519 of 158,493 valid updates in the kernel's receive queue
    // and nothing showed it. Stopped (SIGSTOP), waked cannot read: with a small queue the
    // kernel must drop, and SO_RXQ_OVFL tells waked how many once it reads again.
    Waked w = start_waked(
        "sources = [\"udp://127.0.0.1:0\"]\n"
        "[source.\"udp://127.0.0.1:0\"]\nreceive_buffer_bytes = 4096\n");
    ASSERT_NE(w.stream_port, 0);
    w.proc->signal(SIGSTOP);
    constexpr int sent = 2000;
    for (int i = 0; i < sent; ++i) udp_send(w.source_port, own_ship(45.0, 8.0));
    w.proc->signal(SIGCONT);
    // A datagram queued after the drops carries their count; the first ones may find the
    // queue still full, so keep offering one until the count shows.
    int extra = 0;
    const std::string body = metrics_when(
        w.metrics_port,
        [&](const std::string& b) {
            if (metric(b, "wake_source_kernel_drops_total") > 0.0) return true;
            udp_send(w.source_port, own_ship(45.0, 8.0));
            ++extra;
            return false;
        },
        10s);
    const double drops = metric(body, "wake_source_kernel_drops_total");
    const double received = metric(body, "wake_datagrams_total");
    EXPECT_GT(drops, 0.0) << body;
    EXPECT_LE(drops, static_cast<double>(sent + extra)) << body;
    EXPECT_GT(received, 0.0) << body;
    EXPECT_TRUE(w.proc->running());
}

}  // namespace

namespace {

TEST(Waked, TheStreamLimitsComeFromTheConfiguration) {
    // stream_subscribe_timeout_s: a connection that never subscribes is closed after it.
    Waked w = start_waked("stream_subscribe_timeout_s = 0.3\n");
    ASSERT_NE(w.stream_port, 0);
    asio::io_context io;
    wake::stream::StreamClient silent{io};
    ASSERT_FALSE(silent.connect(
        asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port}, 5s));
    // Within 3 s: the configured 0.3 s, not the default 5 s, closed it.
    wake::v1::ServerMessage m;
    const std::error_code ec = silent.read(m, 3s);
    EXPECT_EQ(ec, asio::error::eof) << ec.message();
    const std::string body = metrics_when(
        w.metrics_port,
        [](const std::string& b) {
            return metric(b, "wake_stream_disconnects_total{reason=\"subscribe_timeout\"") >= 1.0;
        },
        5s);
    EXPECT_EQ(metric(body, "wake_stream_disconnects_total{reason=\"subscribe_timeout\""), 1.0)
        << body;
}

}  // namespace

namespace {

TEST(Waked, RefusedBirthsAreCountedPerEmitterAndLoggedOncePerVessel) {
    // 64 ship-wave slots (3 chunks: 768) cannot hold a 10 kn wake: the store refuses births.
    Waked w = start_waked("[class.default.ship_wave]\ncapacity = 64\n");
    ASSERT_NE(w.stream_port, 0);
    const std::string recycled = "wake_births_refused_total{emitter=\"ship_wave\"}";
    std::string body = metrics_when(
        w.metrics_port,
        [&](const std::string& b) {
            if (metric(b, recycled) > 0.0) return true;
            udp_send(w.source_port, own_ship(45.0, 10.0));
            return false;
        },
        10s);
    ASSERT_GT(metric(body, recycled), 0.0) << body;
    EXPECT_EQ(metric(body, "wake_births_refused_total{emitter=\"bow\"}"), 0.0) << body;
    EXPECT_EQ(metric(body, "wake_particle_budget"), 16.0 * 1024 * 1024) << body;
    EXPECT_GT(metric(body, "wake_particle_slots_in_use"), 0.0) << body;
    // Two summaries after it began (each bad datagram makes the next summary say so): the
    // vessel's recycling is said once, not in each.
    const auto read_log = [&] {
        std::ifstream log{w.dir / "stderr.log"};
        return std::string{std::istreambuf_iterator<char>{log}, {}};
    };
    const auto wait_for = [&](const std::string& text) {
        const auto deadline = std::chrono::steady_clock::now() + 10s;
        while (std::chrono::steady_clock::now() < deadline) {
            if (read_log().find(text) != std::string::npos) return true;
            (void)http_get(w.metrics_port, "/metrics");  // a bounded wait on the daemon
        }
        return false;
    };
    udp_send(w.source_port, "$HEHDT,300.0,T*00\r\n");
    ASSERT_TRUE(wait_for("1 rejected since start"));
    udp_send(w.source_port, "$HEHDT,300.0,T*00\r\n");
    ASSERT_TRUE(wait_for("2 rejected since start"));
    const std::string log = read_log();
    const std::string line = "vessel own: its ship_wave store (768 particles at most)";
    const auto first = log.find(line);
    ASSERT_NE(first, std::string::npos) << log;
    EXPECT_EQ(log.find(line, first + 1), std::string::npos) << "said more than once:\n" << log;
}

}  // namespace

namespace {

TEST(Waked, TheBudgetsAndThreadsAreConfiguredAndExported) {
    Waked w = start_waked("threads = 2\nparticle_budget = 200000\nbirths_budget_per_s = 100000\n");
    ASSERT_NE(w.stream_port, 0);
    const std::string body = metrics_when(
        w.metrics_port,
        [&](const std::string& b) {
            if (metric(b, "wake_particle_slots_in_use") > 0.0) return true;
            udp_send(w.source_port, own_ship(45.0, 12.0));
            return false;
        },
        10s);
    EXPECT_EQ(metric(body, "wake_tick_threads"), 2.0) << body;
    // Every tick is timed twice: how late it began, and how long it took.
    EXPECT_GE(metric(body, "wake_tick_start_delay_seconds_count"), 1.0) << body;
    EXPECT_EQ(metric(body, "wake_tick_start_delay_seconds_count"),
              metric(body, "wake_tick_duration_seconds_count"))
        << body;
    EXPECT_EQ(metric(body, "wake_tick_start_delay_seconds_bucket{le=\"+Inf\"}"),
              metric(body, "wake_tick_start_delay_seconds_count"))
        << body;
    // Rounded up to whole chunks of 256 particles.
    EXPECT_EQ(metric(body, "wake_particle_budget"), 782.0 * 256.0) << body;
    EXPECT_EQ(metric(body, "wake_births_budget_per_second"), 100000.0) << body;
    EXPECT_LE(metric(body, "wake_particle_slots_in_use"), metric(body, "wake_particle_budget"));
    // The own ship is never thinned, whatever the budgets.
    EXPECT_EQ(metric(body, "wake_births_thinned_total"), 0.0) << body;
}

TEST(Waked, EachObservationTakenIsTimedToTheStream) {
    Waked w = start_waked("");
    ASSERT_NE(w.stream_port, 0);
    const std::string body = metrics_when(
        w.metrics_port,
        [&](const std::string& b) {
            if (metric(b, "wake_tick_observations_taken_total") >= 5.0) return true;
            udp_send(w.source_port, own_ship(45.0, 12.0));
            return false;
        },
        10s);
    const double taken = metric(body, "wake_tick_observations_taken_total");
    ASSERT_GE(taken, 5.0) << body;
    // One figure for every observation a tick took, from its queue to that tick's FleetState
    // (the scrape is answered between ticks, so the two counts agree).
    EXPECT_EQ(metric(body, "wake_observation_to_stream_seconds_count"), taken) << body;
    EXPECT_EQ(metric(body, "wake_observation_to_stream_seconds_bucket{le=\"+Inf\"}"), taken)
        << body;
    EXPECT_GT(metric(body, "wake_observation_to_stream_seconds_sum"), 0.0) << body;
    EXPECT_LE(metric(body, "wake_observation_to_stream_seconds_bucket{le=\"0.001\"}"),
              metric(body, "wake_observation_to_stream_seconds_bucket{le=\"0.033\"}"))
        << body;
}

TEST(Waked, ThreadsAutoIsAccepted) {
    Waked w = start_waked("threads = \"auto\"\n");
    ASSERT_NE(w.stream_port, 0);
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_GE(metric(body, "wake_tick_threads"), 1.0) << body;
}

}  // namespace

namespace {

// Resident memory of a process, bytes (VmRSS in /proc/PID/status).
double rss_bytes(pid_t pid) {
    std::ifstream status{"/proc/" + std::to_string(pid) + "/status"};
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmRSS:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
    }
    return std::nan("");
}

TEST(Waked, AFloodOfMovingVesselsStaysWithinTheParticleBudget) {
    // 1,500 moving vessels, each wanting ~90,000 particle slots; a budget of 2 M (72 MB).
    Waked w = start_waked("particle_budget = 2000000\nmax_vessels = 2000\n");
    ASSERT_NE(w.stream_port, 0);
    const double rss_at_start = rss_bytes(w.proc->pid());
    constexpr int vessels = 1500;
    double most_slots = 0.0;
    double most_rss = 0.0;
    int full_rounds = 0;  // rounds since the budget was mostly in use
    const auto send_round = [&] {
        std::string datagram;
        for (int i = 0; i < vessels; ++i) {
            datagram += wake::testing::flood_report(
                wake::testing::flood_first_mmsi + static_cast<std::uint32_t>(i),
                static_cast<std::size_t>(i));
            if (i % 20 == 19) {
                udp_send(w.source_port, datagram);
                datagram.clear();
            }
        }
    };
    // Rounds of reports until the wakes have filled the budget and stayed there a while.
    const std::string body = metrics_when(
        w.metrics_port,
        [&](const std::string& b) {
            send_round();
            const double slots = metric(b, "wake_particle_slots_in_use");
            most_slots = std::max(most_slots, slots);
            most_rss = std::max(most_rss, rss_bytes(w.proc->pid()));
            if (slots > 0.4 * metric(b, "wake_particle_budget")) ++full_rounds;
            return full_rounds >= 10 && metric(b, "wake_vessels") >= vessels;
        },
        30s);
    ASSERT_GE(metric(body, "wake_vessels"), vessels) << body;
    const double budget = metric(body, "wake_particle_budget");
    EXPECT_GT(most_slots, 0.4 * budget) << "the flood did not fill the budget: " << body;
    EXPECT_LE(most_slots, budget) << body;
    EXPECT_GT(metric(body, "wake_births_thinned_total"), 0.0) << body;
    // The budget's slots (36 bytes each), a fixed cost per vessel (its track, store rings,
    // tracker entry: well under 64 KiB), and 64 MiB for the rest.
    EXPECT_LE(most_rss, rss_at_start + 36.0 * budget + vessels * 65536.0 + 64.0 * 1048576.0)
        << "RSS " << most_rss / 1048576.0 << " MiB from " << rss_at_start / 1048576.0;
}

}  // namespace

// Births mode end to end: the real daemon fed ShipState datagrams, one client rebuilding every
// frame from births, another receiving full frames, compared at the ticks both have.
namespace {

/// One ShipState datagram ("WKS1" and one record) for vessel `key`; fields left unset stay
/// the vessel's as last heard.
std::string ship_state(const std::string& key, std::optional<double> east_m,
                       std::optional<double> north_m, double heading_deg, double speed_kn,
                       double turn_deg_s = 0.0) {
    wake::v1::ShipState s;
    s.set_key(key);
    if (east_m && north_m) {
        // The origin is 51.95 N 4.05 E; near it a metre is these degrees.
        s.set_lat_deg(51.95 + *north_m / 111250.0);
        s.set_lon_deg(4.05 + *east_m / (111250.0 * std::cos(51.95 * M_PI / 180.0)));
    }
    s.set_heading_deg(heading_deg);
    s.set_speed_kn(speed_kn);
    s.set_rate_of_turn_deg_min(turn_deg_s * 60.0);
    std::string datagram{wake::codec::ship_state_magic};
    wake::stream::append_delimited(datagram, s);
    return datagram;
}

/// A stream client and the frames it paired, either mode; the last `keep` kept by tick.
struct PairingClient {
    asio::io_context io;
    std::unique_ptr<wake::stream::StreamClient> c;
    wake::client::FramePairer pairer;
    std::map<std::uint64_t, wake::v1::ParticleFrame> frames;
    std::map<std::uint64_t, wake::v1::FleetState> fleets;
    std::size_t keep = 90;
    // Births mode: ticks of births frames seen, and those that followed a gap.
    std::uint64_t last_births_tick = 0;
    std::uint64_t gaps = 0;
    std::uint64_t gaps_without_live_set = 0;

    PairingClient(std::uint16_t port, const wake::v1::Subscribe& sub, int rcvbuf = 0) {
        wake::stream::StreamClientOptions o;
        o.receive_buffer_bytes = rcvbuf;
        c = std::make_unique<wake::stream::StreamClient>(io, o);
        EXPECT_FALSE(
            c->connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), port}, 5s));
        EXPECT_FALSE(c->subscribe(sub, 5s));
    }
    /// Reads what arrives within `wait` of each message.
    void drain(std::chrono::milliseconds wait = 5ms) {
        wake::v1::ServerMessage m;
        while (!c->read(m, wait)) {
            if (m.has_births()) {
                const wake::v1::BirthsFrame& b = m.births();
                if (last_births_tick != 0 && b.tick() != last_births_tick + 1) {
                    ++gaps;
                    if (!b.live_set()) ++gaps_without_live_set;
                }
                last_births_tick = b.tick();
            }
            if (!pairer.take(m)) continue;
            frames[pairer.particles().tick()] = pairer.particles();
            fleets[pairer.particles().tick()] = pairer.fleet();
            while (frames.size() > keep) frames.erase(frames.begin());
            while (fleets.size() > keep) fleets.erase(fleets.begin());
        }
    }
};

wake::v1::Subscribe frames_subscription(double rate_hz) {
    wake::v1::Subscribe s;
    s.set_encoding(wake::v1::ENCODING_FLOAT32);
    s.set_include_particles(true);
    s.set_max_rate_hz(rate_hz);
    return s;
}

wake::v1::Subscribe births_subscription() {
    wake::v1::Subscribe s;
    s.set_mode(wake::v1::MODE_BIRTHS);
    s.set_encoding(wake::v1::ENCODING_INT16);
    s.set_resolution_m(0.05F);
    s.set_include_particles(true);
    return s;
}

using wake::testing::same_particles;

/// Compares every tick both clients hold and has not been compared; returns how many.
int compare_common(PairingClient& births, PairingClient& frames, std::uint64_t& compared_to) {
    int n = 0;
    for (const auto& [tick, frame] : frames.frames) {
        if (tick <= compared_to) continue;
        const auto it = births.frames.find(tick);
        if (it == births.frames.end()) continue;
        // Within the births quantum (0.05 m) against exact FLOAT32 frames, and float32 rounding.
        EXPECT_TRUE(same_particles(it->second, frame, 0.051F));
        compared_to = tick;
        ++n;
    }
    return n;
}

TEST(WakedBirths, RebuiltFramesAreTheFullFramesThroughTurnsNewStaleAndSqueezedVessels) {
    // A particle budget the three wakes cannot all have (level of detail thins them); the
    // default class stale after 1 s and removed after 2.5 s so that both happen in the run.
    Waked w = start_waked(
        "particle_budget = 60000\n"
        "[class.default]\nstale_after_s = 1.0\nremove_after_s = 2.5\n");
    ASSERT_NE(w.stream_port, 0);
    PairingClient births{w.stream_port, births_subscription()};
    PairingClient frames{w.stream_port, frames_subscription(10.0)};
    const auto start = std::chrono::steady_clock::now();
    const auto seconds = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    auto next_send = start;
    bool placed = false;
    bool c_placed = false;
    std::uint64_t compared_to = 0;
    int comparisons = 0;
    bool saw_b_stale = false;
    bool saw_b_gone = false;
    bool saw_c = false;
    bool saw_turn = false;
    while (seconds() < 7.0) {
        const double t = seconds();
        if (std::chrono::steady_clock::now() >= next_send) {
            next_send += 100ms;
            // "a": east at 12 kn, turning to port at 3°/s from 1 s to 4 s, 16 kn from 2.5 s.
            const bool turning = t >= 1.0 && t < 4.0;
            const double a_heading = 90.0 - 3.0 * (std::clamp(t, 1.0, 4.0) - 1.0);
            const double a_kn = t >= 2.5 ? 16.0 : 12.0;
            udp_send(w.source_port,
                     ship_state("a", placed ? std::nullopt : std::optional{0.0}, std::optional{0.0},
                                a_heading, a_kn, turning ? -3.0 : 0.0));
            // "b": heard for the first second only; stale, then removed.
            if (t < 1.0) {
                udp_send(w.source_port,
                         ship_state("b", placed ? std::nullopt : std::optional{400.0},
                                    std::optional{300.0}, 0.0, 10.0));
            }
            // "c": from 2 s.
            if (t >= 2.0) {
                udp_send(w.source_port,
                         ship_state("c", c_placed ? std::nullopt : std::optional{-300.0},
                                    std::optional{200.0}, 45.0, 14.0));
                c_placed = true;
            }
            placed = true;
        }
        births.drain();
        frames.drain();
        comparisons += compare_common(births, frames, compared_to);
        for (const auto& [tick, fleet] : frames.fleets) {
            bool has_b = false;
            for (const auto& v : fleet.vessels()) {
                if (v.key() == "b") {
                    has_b = true;
                    saw_b_stale = saw_b_stale || v.stale();
                }
                saw_c = saw_c || v.key() == "c";
                if (v.key() == "a" && v.has_heading_deg() && v.heading_deg() < 85.0) {
                    saw_turn = true;
                }
            }
            saw_b_gone = saw_b_gone || (saw_b_stale && !has_b);
        }
    }
    EXPECT_GE(comparisons, 20) << "too few ticks compared";
    EXPECT_TRUE(saw_turn);
    EXPECT_TRUE(saw_b_stale);
    EXPECT_TRUE(saw_b_gone);
    EXPECT_TRUE(saw_c);
    const wake::client::LiveSet::Stats& st = births.pairer.live_set().stats();
    EXPECT_EQ(st.bad_messages, 0U);
    EXPECT_EQ(st.out_of_step, 0U) << "births without the ticks they build on";
    EXPECT_EQ(births.gaps_without_live_set, 0U);
    EXPECT_GE(st.vessel_sets, 3U) << "a and b to start, c arriving";
    EXPECT_EQ(st.vessels_dropped, 1U) << "b";
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_GT(metric(body, "wake_births_thinned_total"), 0.0) << "the budget never squeezed";
    EXPECT_GE(metric(body, "wake_stream_live_sets_total"), 1.0) << body;
}

TEST(WakedBirths, AStalledBirthsClientLosesWholeTicksThenStartsAgainFromALiveSet) {
    // Small socket buffers and queue budget, so that a client that stops reading fills them
    // within a second; a long stall timeout, so that it is not closed for it.
    Waked w = start_waked(
        "stream_max_queued_bytes = 65536\n"
        "stream_send_buffer_bytes = 8192\n"
        "stream_write_stall_timeout_s = 60\n");
    ASSERT_NE(w.stream_port, 0);
    PairingClient births{w.stream_port, births_subscription(), 4096};
    PairingClient frames{w.stream_port, frames_subscription(10.0)};
    auto next_send = std::chrono::steady_clock::now();
    bool placed = false;
    const auto feed = [&] {
        if (std::chrono::steady_clock::now() < next_send) return;
        next_send += 100ms;
        udp_send(w.source_port, ship_state("a", placed ? std::nullopt : std::optional{0.0},
                                           std::optional{0.0}, 60.0, 14.0));
        placed = true;
    };
    std::uint64_t compared_to = 0;
    const auto compare_for = [&](int at_least, std::chrono::seconds limit) {
        int n = 0;
        const auto deadline = std::chrono::steady_clock::now() + limit;
        while (n < at_least && std::chrono::steady_clock::now() < deadline) {
            feed();
            births.drain();
            frames.drain();
            n += compare_common(births, frames, compared_to);
        }
        return n;
    };
    ASSERT_GE(compare_for(3, 10s), 3) << "no common ticks before the stall";
    // One live set to start (more if a loaded machine made this reader fall behind already).
    const std::uint64_t resyncs_before = births.pairer.live_set().stats().resyncs;
    ASSERT_GE(resyncs_before, 1U);

    // The births client stops reading until the server has dropped ticks for it.
    std::string body;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < deadline) {
        feed();
        frames.drain();
        body = http_get(w.metrics_port, "/metrics");
        if (metric(body, "wake_stream_frames_dropped_total") > 0.0) break;
    }
    ASSERT_GT(metric(body, "wake_stream_frames_dropped_total"), 0.0) << body;

    // It reads again: lost ticks, then a live set, and its frames are the full frames again.
    const auto back = std::chrono::steady_clock::now() + 10s;
    while (births.pairer.live_set().stats().resyncs <= resyncs_before &&
           std::chrono::steady_clock::now() < back) {
        feed();
        births.drain();
        frames.drain();
    }
    const wake::client::LiveSet::Stats& st = births.pairer.live_set().stats();
    ASSERT_GT(st.resyncs, resyncs_before) << "no live set after the lost ticks";
    EXPECT_GE(births.gaps, 1U) << "no ticks were lost";
    EXPECT_EQ(births.gaps_without_live_set, 0U) << "births after a gap without a live set";
    EXPECT_EQ(st.out_of_step, 0U);
    EXPECT_EQ(st.bad_messages, 0U);
    EXPECT_GE(compare_for(3, 10s), 3) << "no common ticks after the resync";
    body = http_get(w.metrics_port, "/metrics");
    EXPECT_GE(metric(body, "wake_stream_live_sets_total"), 2.0) << body;
}

}  // namespace

namespace {

// candump logs as a source: canboat's real capture of an NMEA 2000 bus (../shared/corpora/
// canboat/candumpSample3.txt), played by waked itself.
const std::string canboat_sample3 =
    std::string{WAKE_SOURCE_DIR} + "/../shared/corpora/canboat/candumpSample3.txt";

struct LogWaked {
    std::unique_ptr<Process> proc;
    std::uint16_t stream_port = 0;
    std::uint16_t metrics_port = 0;
    fs::path dir;
    ~LogWaked() {
        proc.reset();
        std::error_code ignored;
        fs::remove_all(dir, ignored);
    }
};

std::unique_ptr<LogWaked> start_log(const std::string& uri, const std::string& extra_config = {}) {
    auto w = std::make_unique<LogWaked>();
    w->dir = fs::temp_directory_path() /
             ("waked-candump-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
    fs::create_directories(w->dir);
    std::ofstream{w->dir / "waked.toml"} << "log_interval_s = 0.5\n"
                                         << extra_config << "\n[origin]\nlat = 46.0\nlon = -1.3\n";
    w->proc = std::make_unique<Process>(
        std::vector<std::string>{waked_bin, "--config", (w->dir / "waked.toml").string(),
                                 "--source", uri, "--stream", "tcp://127.0.0.1:0", "--metrics",
                                 "http://127.0.0.1:0"},
        (w->dir / "stderr.log").string());
    const auto line = w->proc->read_line(10s);
    std::smatch m;
    const std::regex ready{R"(^waked ready stream=tcp://127\.0\.0\.1:(\d+) sources=(\S+) )"
                           R"(metrics=http://127\.0\.0\.1:(\d+)$)"};
    if (line && std::regex_match(*line, m, ready)) {
        EXPECT_EQ(m[2].str(), uri);
        w->stream_port = static_cast<std::uint16_t>(std::stoi(m[1]));
        w->metrics_port = static_cast<std::uint16_t>(std::stoi(m[3]));
    }
    return w;
}

/// /metrics once the log source `uri` has stopped, checked to have stopped at the end of its
/// file after `plays` ("2 plays").
std::string metrics_at_end(const LogWaked& w, const std::string& uri, const std::string& plays) {
    const std::string label = "source=\"" + uri + "\"";
    const std::string body = metrics_when(
        w.metrics_port,
        [&](const std::string& b) { return metric(b, "wake_source_up{" + label + "}") == 0.0; },
        10s);
    EXPECT_EQ(metric(body, "wake_source_state{" + label +
                               ",state=\"stopped\",reason=\"end of file (" + plays + ")\"}"),
              1.0)
        << body;
    return body;
}

TEST(WakedCandump, AnNmea2000LogGivesTheOwnShipAndTheAisFleet) {
    // Twenty times its own pace, round and round: about a second a play.
    const std::string uri = "candump:" + canboat_sample3 + "?speed=20&loop=i";
    const auto w = start_log(uri);
    ASSERT_NE(w->stream_port, 0);
    Client client{w->stream_port};
    // canboatjs reads this log's 129025 as 46.0008433 N 1.3214066 W, and its 129794 as
    // 229569000 NAVIOS TAURUS, 225 by 32 m.
    const auto fleet = client.until(
        [](const auto& fs) {
            const auto* own = find(fs, "own");
            const auto* cargo = find(fs, "229569000");
            return own != nullptr && own->has_lat_deg() && cargo != nullptr &&
                   cargo->name() == "NAVIOS TAURUS";
        },
        10s);
    ASSERT_TRUE(fleet.has_value());
    const auto* own = find(*fleet, "own");
    EXPECT_NEAR(own->lat_deg(), 46.0008433, 1e-3);
    EXPECT_NEAR(own->lon_deg(), -1.3214066, 1e-3);
    EXPECT_EQ(own->sources(0), uri);
    const auto* cargo = find(*fleet, "229569000");
    EXPECT_EQ(cargo->mmsi(), 229569000U);
    EXPECT_DOUBLE_EQ(cargo->length_m(), 225.0);
    EXPECT_DOUBLE_EQ(cargo->beam_m(), 32.0);
    // Class A and B position reports of other vessels too (250428000, 227421910).
    EXPECT_NE(find(*fleet, "250428000"), nullptr);
    EXPECT_NE(find(*fleet, "227421910"), nullptr);
    const std::string body = http_get(w->metrics_port, "/metrics");
    const std::string label = "source=\"" + uri + "\"";
    EXPECT_EQ(metric(body, "wake_source_up{" + label + "}"), 1.0) << body;
    EXPECT_GT(metric(body, "wake_sentences_total{" + label + ",sentence=\"127250\"}"), 0.0);
    // The bus's other PGNs (ISO requests, proprietary, engine, ...) are counted, not decoded.
    EXPECT_GT(metric(body, "wake_rejects_total{" + label + ",reason=\"unsupported_pgn\"}"), 0.0);
}

TEST(WakedCandump, EachSenderIsAnOwnShipOfItsOwnWhenAsked) {
    // canboat's bus: heading and rate of turn from address 204, position and course from 43,
    // speed through water from 116 (0x74).
    const std::string uri = "candump:" + canboat_sample3 + "?speed=20&loop=i";
    const auto w = start_log(
        uri, "sources = [\"" + uri + "\"]\n[source.\"" + uri + "\"]\nown_key_by_address = true\n");
    ASSERT_NE(w->stream_port, 0);
    Client client{w->stream_port};
    const auto fleet = client.until(
        [](const auto& fs) {
            return find(fs, "own/204") != nullptr && find(fs, "own/43") != nullptr &&
                   find(fs, "own/116") != nullptr && find(fs, "229569000") != nullptr;
        },
        10s);
    ASSERT_TRUE(fleet.has_value());
    EXPECT_EQ(find(*fleet, "own"), nullptr);
    EXPECT_TRUE(find(*fleet, "own/43")->has_lat_deg());
    EXPECT_NEAR(find(*fleet, "own/43")->lat_deg(), 46.0008433, 1e-3);
}

TEST(WakedCandump, TheEndOfTheLogStopsTheSourceAndNotTheDaemon) {
    const std::string uri = "candump:" + canboat_sample3 + "?speed=max&loop=2";
    const auto w = start_log(uri);
    ASSERT_NE(w->metrics_port, 0);
    const std::string label = "source=\"" + uri + "\"";
    const std::string body = metrics_at_end(*w, uri, "2 plays");
    // Every one of its 2,368 frames, twice, each decoded, refused or waiting in a fast packet.
    EXPECT_EQ(metric(body, "wake_lines_total{" + label + "}"), 2.0 * 2368.0) << body;
    // Each is an observation, a reject, or a fast-packet frame waiting for the rest of its
    // packet: counted as that, not as an AIS fragment.
    const double frames = metric(body, "wake_n2k_fast_packet_frames_buffered_total{" + label + "}");
    EXPECT_GT(frames, 0.0) << body;
    EXPECT_EQ(metric(body, "wake_ais_fragments_buffered_total{" + label + "}"), 0.0) << body;
    EXPECT_EQ(wake::testing::metric_sum(body, "wake_sentences_total{" + label) +
                  wake::testing::metric_sum(body, "wake_rejects_total{" + label) + frames,
              2.0 * 2368.0)
        << body;
    // What it queued reaches the tracker with the ticks after.
    const std::string tracked = metrics_when(
        w->metrics_port, [&](const std::string& b) { return metric(b, "wake_vessels") > 3.0; }, 5s);
    EXPECT_GT(metric(tracked, "wake_vessels"), 3.0) << tracked;
    // Still running: it answers, and its ticks go on.
    const double ticks = metric(body, "wake_tick_duration_seconds_count");
    const std::string later = metrics_when(
        w->metrics_port,
        [&](const std::string& b) {
            return metric(b, "wake_tick_duration_seconds_count") > ticks + 5;
        },
        5s);
    EXPECT_GT(metric(later, "wake_tick_duration_seconds_count"), ticks + 5) << later;
}

// A bus's PGNs that waked does not decode are traffic, not faults: counted, and summarised at
// info, not as a warning (the log's only rejects are unsupported_pgn).
TEST(WakedCandump, PgnsNotDecodedAreSummarisedWithoutAWarning) {
    const std::string uri = "candump:" + canboat_sample3 + "?speed=max";
    const auto w = start_log(uri);
    ASSERT_NE(w->metrics_port, 0);
    (void)metrics_at_end(*w, uri, "1 play");
    const auto read_log = [&] {
        std::ifstream in{w->dir / "stderr.log"};
        return std::string{std::istreambuf_iterator<char>{in}, {}};
    };
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (read_log().find("1686 rejected since start") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
        (void)http_get(w->metrics_port, "/metrics");  // paces the loop; the summary is due in 0.5 s
    }
    const std::string text = read_log();
    const auto at = text.find("1686 rejected since start");
    ASSERT_NE(at, std::string::npos) << text;
    const std::string line =
        text.substr(text.rfind('\n', at) + 1, text.find('\n', at) - text.rfind('\n', at) - 1);
    EXPECT_NE(line.find("[info]"), std::string::npos) << line;
    EXPECT_NE(line.find("unsupported_pgn=1686"), std::string::npos) << line;
    EXPECT_EQ(text.find("[warning]"), std::string::npos) << text;
}

/// A candump log in the temporary folder: a 129025 position (46.0000241 N, 1.3214066 W) at each
/// stamp, or the line as given where it does not start with a digit.
fs::path candump_log(const std::string& name, const std::vector<std::string>& stamps) {
    const fs::path p =
        fs::temp_directory_path() / ("waked-" + name + "-" + std::to_string(::getpid()) + ".log");
    std::ofstream out{p};
    for (const std::string& s : stamps) out << "(" << s << ") can0 09F8012B#F12B6B1B8E5E36FF\n";
    return p;
}

// A stamp 1.5e9 s after the one before once left the source live and silent half-way, for 47
// years. The jump is counted and costs no time: the log plays to its end in its 1.6 s.
TEST(WakedCandump, APacedLogWithAJumpPlaysToItsEndInItsOwnTime) {
    const fs::path log = candump_log(
        "jump", {"1000.0", "1000.4", "1000.8", "1500001000.8", "1500001001.2", "1500001001.6"});
    const std::string uri = "candump:" + log.string();
    const auto started = std::chrono::steady_clock::now();
    const auto w = start_log(uri);
    ASSERT_NE(w->metrics_port, 0);
    const std::string label = "source=\"" + uri + "\"";
    const std::string body = metrics_at_end(*w, uri, "1 play");
    const double took_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_EQ(metric(body, "wake_lines_total{" + label + "}"), 6.0) << body;
    EXPECT_EQ(metric(body, "wake_sentences_total{" + label + ",sentence=\"129025\"}"), 6.0);
    EXPECT_EQ(metric(body, "wake_log_clock_jumps_total{" + label + ",direction=\"forward\"}"), 1.0)
        << body;
    EXPECT_EQ(metric(body, "wake_log_clock_jumps_total{" + label + ",direction=\"backward\"}"),
              0.0);
    EXPECT_GE(took_s, 1.5);  // paced, not played at once (the upper bound: metrics_at_end's)
    fs::remove(log);
}

TEST(WakedCandump, BadCandumpUrisAndMissingLogsStopItAtStart) {
    struct Case {
        std::string uri;
        std::string error;
    };
    const Case cases[] = {
        {"candump:" + canboat_sample3 + "?speed=0",
         "--source: candump:" + canboat_sample3 +
             "?speed=0: speed '0' is not a number above 0 or max\n"},
        {"candump:x.log?rate=2",
         "--source: candump:x.log?rate=2: unknown option 'rate' (speed, loop)\n"},
        {"candump:/nonexistent/bus.log", ""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.uri);
        const fs::path err = fs::temp_directory_path() / ("waked-cd-" + std::to_string(::getpid()));
        Process p{{waked_bin, "--config", "/dev/null", "--source", c.uri, "--stream",
                   "tcp://127.0.0.1:0", "--metrics", ""},
                  err.string()};
        const auto status = p.wait_exit(10s);
        ASSERT_TRUE(status.has_value());
        EXPECT_EQ(WEXITSTATUS(*status), 2);
        std::ifstream in{err};
        const std::string text{std::istreambuf_iterator<char>{in}, {}};
        if (c.error.empty()) {
            EXPECT_NE(text.find(c.uri + ": cannot open: No such file or directory"),
                      std::string::npos)
                << text;
        } else {
            EXPECT_EQ(text, c.error);
        }
        fs::remove(err);
    }
}

}  // namespace

namespace {

// NMEA 0183 / AIS logs as a source: gpsd's capture of a Saab R4 AIS transponder with its GNSS
// (../shared/corpora/gpsd-daemon/saab-r4.log: 122 sentences over 11 s of GGA/RMC/ZDA times).
const std::string saab_r4 =
    std::string{WAKE_SOURCE_DIR} + "/../shared/corpora/gpsd-daemon/saab-r4.log";

TEST(WakedFile, ANmeaLogPlaysAtItsSentencesTimesOrAsFastAsItReads) {
    {
        // At its own pace it is still playing once it has begun: its last sentence is 11 s on.
        const std::string uri = "file:" + saab_r4;
        const auto w = start_log(uri);
        ASSERT_NE(w->metrics_port, 0);
        const std::string label = "source=\"" + uri + "\"";
        const std::string body = metrics_when(
            w->metrics_port,
            [&](const std::string& b) { return metric(b, "wake_lines_total{" + label + "}") > 0; },
            10s);
        EXPECT_GT(metric(body, "wake_lines_total{" + label + "}"), 0.0) << body;
        EXPECT_LT(metric(body, "wake_lines_total{" + label + "}"), 122.0) << body;
        EXPECT_EQ(metric(body, "wake_source_up{" + label + "}"), 1.0) << body;
    }
    // As fast as it reads, three times.
    const std::string uri = "file:" + saab_r4 + "?speed=max&loop=3";
    const auto w = start_log(uri);
    ASSERT_NE(w->stream_port, 0);
    Client client{w->stream_port};
    const std::string label = "source=\"" + uri + "\"";
    const std::string body = metrics_at_end(*w, uri, "3 plays");
    // Comments and the blank line are not lines; every sentence is, three times.
    EXPECT_EQ(metric(body, "wake_lines_total{" + label + "}"), 3.0 * 122.0) << body;
    // Its GGA: 5012.7908 N 00806.8796 W.
    const auto fleet = client.until(
        [](const auto& fs) {
            const auto* own = find(fs, "own");
            return own != nullptr && own->has_lat_deg();
        },
        5s);
    ASSERT_TRUE(fleet.has_value());
    EXPECT_NEAR(find(*fleet, "own")->lat_deg(), 50.21318, 1e-3);
    EXPECT_NEAR(find(*fleet, "own")->lon_deg(), -8.11466, 1e-3);
}

}  // namespace

namespace {

/// waked under its log clock over `uri` with `config`: the report lines it printed after its
/// readiness line, and its exit status (-1 if it did not end by itself).
std::pair<std::vector<std::string>, int> run_log_clock(const std::string& uri,
                                                       const std::string& config,
                                                       const std::string& every = "120",
                                                       std::string* stderr_text = nullptr) {
    const fs::path dir = fs::temp_directory_path() / ("waked-clock-" + std::to_string(::getpid()) +
                                                      "-" + std::to_string(std::rand()));
    fs::create_directories(dir);
    std::ofstream{dir / "waked.toml"} << config << "\n[origin]\nlat = 46.0\nlon = -1.3\n";
    Process p{
        {waked_bin, "--config", (dir / "waked.toml").string(), "--source", uri, "--clock", "log",
         "--report-every-ticks", every, "--stream", "tcp://127.0.0.1:0", "--metrics", ""},
        (dir / "stderr.log").string()};
    std::vector<std::string> lines;
    const auto ready = p.read_line(10s);
    EXPECT_TRUE(ready && ready->rfind("waked ready ", 0) == 0);
    while (const auto line = p.read_line(30s)) lines.push_back(*line);
    const auto status = p.wait_exit(10s);
    if (stderr_text != nullptr) {
        std::ifstream in{dir / "stderr.log"};
        *stderr_text = std::string{std::istreambuf_iterator<char>{in}, {}};
    }
    fs::remove_all(dir);
    return {lines, status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1};
}

// The log clock: the simulation follows canboat's 17 s candump capture a tick at a time as fast
// as it computes, and waked ends at the log's end. The particles at every reported tick are the
// same on every run and with one worker thread or two (the model's own guarantee, through the
// whole daemon), and they are there: the moving AIS vessel has a wake.
TEST(WakedLogClock, TheSameLogGivesTheSameParticlesAtTheSameTicks) {
    const auto [one, status_one] = run_log_clock("candump:" + canboat_sample3, "threads = 1");
    const auto [two, status_two] = run_log_clock("candump:" + canboat_sample3, "threads = 2");
    const auto [again, status_again] = run_log_clock("candump:" + canboat_sample3, "threads = 2");
    EXPECT_EQ(status_one, 0);
    EXPECT_EQ(status_two, 0);
    ASSERT_EQ(one.size(), 9U);  // ticks 120 … 960, then the end at 1045
    EXPECT_EQ(one.front().rfind("{\"tick\":120,\"vessels\":[", 0), 0U) << one.front();
    EXPECT_EQ(one.back().rfind("{\"tick\":1045,", 0), 0U) << one.back();
    EXPECT_EQ(one, two);
    EXPECT_EQ(two, again);
    // 305882000 makes 9.5 kn in the log: its ship waves are alive by tick 600.
    const std::string& at600 = one[4];
    ASSERT_EQ(at600.rfind("{\"tick\":600,", 0), 0U) << at600;
    const std::string wave = "{\"key\":\"305882000\",\"ship_wave\":";
    const auto at = at600.find(wave);
    ASSERT_NE(at, std::string::npos) << at600;
    EXPECT_GT(std::stoi(at600.substr(at + wave.size())), 1000) << at600;
}

/// waked under its log clock over the candump log `log` (removed after): it ended by itself
/// within 120 ticks (two seconds of the log's clock), reported its own ship at the end, and
/// said `said_line` on stderr.
void expect_log_clock_ends(const fs::path& log, const std::string& said_line) {
    std::string said;
    const auto [lines, status] = run_log_clock("candump:" + log.string(), "", "600", &said);
    fs::remove(log);
    EXPECT_EQ(status, 0) << said;
    ASSERT_EQ(lines.size(), 1U);  // the report at the end
    const std::string& end = lines.back();
    ASSERT_EQ(end.rfind("{\"tick\":", 0), 0U) << end;
    EXPECT_LT(std::stoi(end.substr(8)), 120) << end;
    EXPECT_NE(end.find("{\"key\":\"own\""), std::string::npos) << end;
    EXPECT_NE(said.find(said_line), std::string::npos) << said;
}

// `(inf)` once made the log clock tick without end (3.4 million ticks in 5 s at 100 % CPU), and
// `(10000000000.0)` meant 1e10 s of ticks: both are bad lines, counted and skipped, and the
// log's second of positions around them ends the run at about 60 ticks, its own ship tracked.
TEST(WakedLogClock, StampsOfInfinityOrTheYear2286AreBadLinesAndTheClockEnds) {
    expect_log_clock_ends(
        candump_log("clock-bad", {"1502984866.0", "1502984866.25", "inf", "1502984866.5",
                                  "10000000000.0", "1502984866.75", "1502984867.0"}),
        "2 rejected since start (2 new): out_of_range=1, bad_frame=1");
}

// A log whose clock jumps 1.5e9 s forward, then 1e9 s back, under the log clock: each jump
// counted and said, the log's 1.5 s of its own time ticked through, not 47 years.
TEST(WakedLogClock, AJumpInTheLogsClockCostsNoTicks) {
    expect_log_clock_ends(candump_log("clock-jump", {"1000.0", "1000.5", "1500001000.5",
                                                     "1500001001.0", "500001001.0", "500001001.5"}),
                          "2 log clock jumps since start (2 new; forward=1, backward=1)");
}

TEST(WakedLogClock, NeedsEverySourceToBeALog) {
    const fs::path err =
        fs::temp_directory_path() / ("waked-clock-err-" + std::to_string(::getpid()));
    Process p{{waked_bin, "--config", "/dev/null", "--source", "udp://127.0.0.1:0", "--clock",
               "log", "--stream", "tcp://127.0.0.1:0", "--metrics", ""},
              err.string()};
    const auto status = p.wait_exit(10s);
    ASSERT_TRUE(status && WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 2);
    std::ifstream in{err};
    const std::string text{std::istreambuf_iterator<char>{in}, {}};
    EXPECT_NE(text.find("cannot start: clock = \"log\": source udp://127.0.0.1:0 is not a log "
                        "(the log clock needs every source a candump: or file: log)"),
              std::string::npos)
        << text;
    fs::remove(err);
}

}  // namespace

namespace {

/// The scheduling policy of each of a process's threads, by thread name (proc(5): the 41st
/// field of /proc/PID/task/TID/stat; 0 SCHED_OTHER, 1 SCHED_FIFO).
std::multimap<std::string, int> thread_policies(pid_t pid) {
    std::multimap<std::string, int> out;
    for (const auto& task : fs::directory_iterator{"/proc/" + std::to_string(pid) + "/task"}) {
        std::ifstream stat{task.path() / "stat"};
        const std::string text{std::istreambuf_iterator<char>{stat}, {}};
        const auto open = text.find('(');
        const auto close = text.rfind(')');
        if (open == std::string::npos || close == std::string::npos) continue;
        std::istringstream rest{text.substr(close + 2)};
        std::string field;
        // Fields from the 3rd (state) on; the policy is the 41st.
        for (int i = 3; i <= 41 && rest >> field; ++i) {
        }
        out.emplace(text.substr(open + 1, close - open - 1), std::stoi(field));
    }
    return out;
}

// realtime_priority: the tick's thread, its worker and the receive thread run SCHED_FIFO where
// the process may (this test runs as root in CI and here); the full frames' thread does not.
// Without the right to, waked says so and runs on.
TEST(WakedScheduling, RealtimePriorityPutsTheTickUnderSchedFifoWherePermitted) {
    auto w = wake::testing::start_waked(waked_bin, "threads = 2\nrealtime_priority = 5\n");
    ASSERT_NE(w.metrics_port, 0);
    const auto read_log = [&] {
        std::ifstream in{w.dir / "stderr.log"};
        return std::string{std::istreambuf_iterator<char>{in}, {}};
    };
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (read_log().find("realtime_priority = 5: ") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
        (void)http_get(w.metrics_port, "/metrics");  // paces the loop: the first tick says it
    }
    const std::string log = read_log();
    if (::geteuid() != 0) {
        EXPECT_NE(log.find("SCHED_FIFO refused"), std::string::npos) << log;
        return;
    }
    EXPECT_NE(log.find("realtime_priority = 5: the tick, its 1 workers and 1 receive threads run "
                       "SCHED_FIFO"),
              std::string::npos)
        << log;
    const auto policies = thread_policies(w.proc->pid());
    int fifo = 0;
    for (const auto& [name, policy] : policies) {
        if (name == "waked" || name == "waked-rx0") fifo += policy == 1 ? 1 : 0;
        if (name == "wake-frames") {
            EXPECT_EQ(policy, 0) << name;
        }
    }
    EXPECT_EQ(fifo, 3);  // the tick's thread, its worker, the receive thread
}

}  // namespace
