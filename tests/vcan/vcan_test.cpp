// The CAN paths on a real kernel bus: waked's can:// source, wake-replay and can-utils, on
// virtual CAN interfaces (label `vcan`).
//
// They need vcan0 up and the right to make and break interfaces: tests/vcan/run.sh gives them
// that, in a network namespace of their own where the kernel has CAN, or in the VM of
// tools/vcan-vm where it has none. Without vcan0 every test here fails at once, saying so: they
// never pass by skipping.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "codec/candump.hpp"
#include "codec/n2k.hpp"
#include "fleet_replay.hpp"
#include "ingest/can_socket.hpp"
#include "process.hpp"
#include "stream/stream_client.hpp"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
namespace can = wake::ingest::can;
namespace n2k = wake::codec::n2k;
using wake::testing::Process;
using namespace std::chrono_literals;
using SteadyClock = std::chrono::steady_clock;

const std::string corpora = WAKE_CORPORA_DIR;

/// A scratch folder of the test's own, removed at the end.
struct Scratch {
    fs::path dir = fs::temp_directory_path() /
                   ("vcan-test-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() { fs::remove_all(dir); }
    [[nodiscard]] std::string path(const std::string& name) const { return (dir / name).string(); }
};

/// The full path of a program on PATH (or in /usr/sbin, /sbin: ip), as Process spawns without a
/// search; the name as given if none is found, so the failure names it.
std::string tool(const std::string& name) {
    std::string path = ::getenv("PATH") != nullptr ? ::getenv("PATH") : "";
    path += ":/usr/sbin:/sbin:/usr/bin:/bin";
    std::istringstream dirs{path};
    for (std::string dir; std::getline(dirs, dir, ':');) {
        if (!dir.empty() && ::access((dir + "/" + name).c_str(), X_OK) == 0)
            return dir + "/" + name;
    }
    return name;
}

/// Runs a command to its end: its exit status, or -1 if it did not end within `timeout`.
int run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout = 60s,
        const std::string& stderr_file = {}) {
    Process p{argv, stderr_file};
    const auto status = p.wait_exit(timeout);
    if (!status || !WIFEXITED(*status)) return -1;
    return WEXITSTATUS(*status);
}

bool ip_link(const std::vector<std::string>& args) {
    std::vector<std::string> argv{tool("ip"), "link"};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv, 10s) == 0;
}

std::string read_file(const std::string& path) {
    std::ifstream in{path};
    return {std::istreambuf_iterator<char>{in}, {}};
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in{text};
    for (std::string line; std::getline(in, line);) {
        if (!line.empty()) out.push_back(line);
    }
    return out;
}

/// A frame as candump writes it without its stamp and interface: `ID#DATA`.
std::string frame_text(const n2k::CanFrame& f) {
    const std::string line = wake::codec::candump::format_log_line(0.0, "x", f);
    return line.substr(line.rfind(' ') + 1);
}

/// The frames of a candump log, in order, as frame_text gives them.
std::vector<std::string> frames_of(const std::string& text) {
    std::vector<std::string> out;
    for (const std::string& line : lines_of(text)) {
        const auto parsed = wake::codec::candump::parse_line(line);
        if (parsed && *parsed) out.push_back(frame_text((*parsed)->frame));
    }
    return out;
}

/// `frames` written as a `candump -l` log on `interface`, 1 ms apart from t = 1 s.
std::string stamped_log(const std::vector<n2k::CanFrame>& frames, const std::string& interface,
                        double spacing_s = 0.001) {
    std::string out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        out += wake::codec::candump::format_log_line(1.0 + spacing_s * static_cast<double>(i),
                                                     interface, frames[i]) +
               "\n";
    }
    return out;
}

/// Every frame of a log in any of candump's forms.
std::vector<n2k::CanFrame> read_frames(const std::string& path) {
    std::vector<n2k::CanFrame> out;
    for (const std::string& line : lines_of(read_file(path))) {
        const auto parsed = wake::codec::candump::parse_line(line);
        if (parsed && *parsed) out.push_back((*parsed)->frame);
    }
    return out;
}

/// Waits until `candump` (started on `interface`, printing to its stdout) is receiving: probes
/// sent from this process until one shows, then a last probe that ends the probing, so that
/// every line after it is traffic.
::testing::AssertionResult wait_for_candump(Process& candump, const std::string& interface) {
    can::Socket probe;
    if (const auto ec = probe.open(interface, {}); ec) {
        return ::testing::AssertionFailure() << "cannot open " << interface << ": " << ec.message();
    }
    n2k::CanFrame f;
    f.id = 0x7FE;
    f.length = 1;
    const auto deadline = SteadyClock::now() + 30s;
    bool seen = false;
    while (!seen && SteadyClock::now() < deadline) {
        if (probe.send(f)) return ::testing::AssertionFailure() << "probe not sent";
        seen = candump.read_line(50ms).has_value();
    }
    if (!seen) return ::testing::AssertionFailure() << "candump printed no probe within 30 s";
    f.id = 0x7FF;  // the last probe
    if (probe.send(f)) return ::testing::AssertionFailure() << "last probe not sent";
    while (const auto line = candump.read_line(10s)) {
        if (line->find(" 7FF#") != std::string::npos) return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "candump printed no last probe";
}

std::string metrics(const wake::testing::WakedProcess& w) {
    return wake::testing::http_get(w.metrics_port, "/metrics");
}

/// Scrapes /metrics until `done` holds; the last body, or nothing by the deadline.
template <class Done>
std::optional<std::string> wait_metrics(const wake::testing::WakedProcess& w, Done done,
                                        std::chrono::seconds timeout = 30s) {
    const auto deadline = SteadyClock::now() + timeout;
    while (SteadyClock::now() < deadline) {
        std::string body = metrics(w);
        if (done(body)) return body;
    }
    return std::nullopt;
}

bool has(const std::string& body, const std::string& text) {
    return body.find(text) != std::string::npos;
}

class Vcan : public ::testing::Test {
protected:
    void SetUp() override {
        bool up = false;
        ASSERT_FALSE(can::interface_up("vcan0", up))
            << "no vcan0 here: run the vcan tests through tests/vcan/run.sh (ctest -L vcan does)";
        ASSERT_TRUE(up) << "vcan0 is down";
    }
};

// A log played by wake-replay comes back from the bus frame for frame, as can-utils' candump
// and wake-replay --record both record it: extended and standard ids, remote requests with and
// without a length, an empty frame, an error frame and CAN FD frames, in order.
TEST_F(Vcan, AReplayedLogComesBackFrameForFrame) {
    Scratch s;
    std::vector<n2k::CanFrame> frames = read_frames(corpora + "/canboat/candump-fast.txt");
    const auto actisense = read_frames(corpora + "/canboat/actisense-522.candump.log");
    frames.insert(frames.end(), actisense.begin(), actisense.end());
    const std::string extra =
        "(1.0) can0 123#DEADBEEF\n(1.0) can0 7FF#R\n(1.0) can0 1ABCDEF0#R3\n(1.0) can0 0AB#\n"
        "(1.0) can0 20000080#0000000000000000\n(1.0) can0 123##1" +
        std::string(24, 'A') + "\n(1.0) can0 18FF0001##0" + std::string(128, '5') + "\n";
    for (const std::string& line : lines_of(extra)) {
        frames.push_back((*wake::codec::candump::parse_line(line))->frame);
    }
    std::ofstream{s.path("played.log")} << stamped_log(frames, "can0");

    // candump: every data frame and every class of error frame (its filter syntax).
    Process candump{{tool("candump"), "-L", "vcan0,0:0,#FFFFFFFF"}, s.path("candump.err")};
    ASSERT_TRUE(wait_for_candump(candump, "vcan0"));
    Process recorder{{WAKE_REPLAY_BIN, "--record", "can://vcan0", "--out", s.path("recorded.log")},
                     s.path("recorder.err")};
    const auto ready = recorder.read_line(30s);
    ASSERT_TRUE(ready) << read_file(s.path("recorder.err"));
    EXPECT_EQ(*ready, "wake-replay recording can://vcan0 to " + s.path("recorded.log"));

    ASSERT_EQ(run({WAKE_REPLAY_BIN, s.path("played.log"), "--to", "can://vcan0", "--speed", "2"},
                  60s, s.path("replay.err")),
              0)
        << read_file(s.path("replay.err"));
    const std::string summary = read_file(s.path("replay.err"));
    EXPECT_TRUE(has(summary, std::to_string(frames.size()) + " frames in ")) << summary;
    EXPECT_TRUE(has(summary, std::to_string(frames.size()) + " sent, 0 rejected")) << summary;

    std::vector<std::string> dumped;
    while (dumped.size() < frames.size()) {
        const auto line = candump.read_line(30s);
        if (!line) break;
        dumped.push_back(*line);
    }
    // As the bus gives them back: Linux marks every CAN FD frame it delivers with CANFD_FDF
    // (0x04 in its flags, include/uapi/linux/can.h), and candump prints the flags it gets.
    std::vector<std::string> expected;
    for (n2k::CanFrame f : frames) {
        if (f.fd) f.fd_flags |= 0x04;
        expected.push_back(frame_text(f));
    }
    // The first difference, legibly (gtest prints only the heads of long vectors).
    const auto first_difference = [&](const std::vector<std::string>& got) {
        const std::size_t n = std::min(got.size(), expected.size());
        for (std::size_t i = 0; i < n; ++i) {
            if (got[i] != expected[i]) {
                return "frame " + std::to_string(i) + ": got " + got[i] + ", sent " + expected[i];
            }
        }
        return "got " + std::to_string(got.size()) + " frames, sent " +
               std::to_string(expected.size());
    };
    std::string dumped_text;
    for (const auto& l : dumped) dumped_text += l + "\n";
    const auto by_candump = frames_of(dumped_text);
    EXPECT_EQ(by_candump, expected) << first_difference(by_candump);
    // Each line as candump -L writes it: `(stamp) vcan0 FRAME`.
    ASSERT_FALSE(dumped.empty());
    EXPECT_EQ(dumped.front().substr(dumped.front().find(')') + 1), " vcan0 " + expected.front());

    // The recorder has them too; it writes each drain of the socket at once.
    const auto deadline = SteadyClock::now() + 30s;
    while (frames_of(read_file(s.path("recorded.log"))).size() < frames.size() &&
           SteadyClock::now() < deadline) {
        (void)recorder.read_line(50ms);
    }
    const auto by_recorder = frames_of(read_file(s.path("recorded.log")));
    EXPECT_EQ(by_recorder, expected) << first_difference(by_recorder);
    // Its lines are candump's own, stamps aside: the same frames written the same way.
    for (const std::string& line : lines_of(read_file(s.path("recorded.log")))) {
        ASSERT_TRUE(wake::codec::candump::parse_line(line).has_value()) << line;
    }
    recorder.signal(SIGTERM);
    const auto status = recorder.wait_exit(10s);
    ASSERT_TRUE(status && WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 0);
    EXPECT_TRUE(has(read_file(s.path("recorder.err")),
                    std::to_string(frames.size() + 0) + " frames recorded from vcan0"))
        << read_file(s.path("recorder.err"));
    candump.signal(SIGTERM);
}

// canboat's candumpSample3 (an NMEA 2000 bus with AIS) played onto vcan0 by can-utils'
// canplayer and by wake-replay: waked on can://vcan0 tracks the same fleet from both, and the
// same as its candump: source does from the file (the golden of tests/replay/canboat).
TEST_F(Vcan, CanplayerAndWakeReplayGiveTheSameFleet) {
    Scratch s;
    const std::vector<n2k::CanFrame> frames = read_frames(corpora + "/canboat/candumpSample3.txt");
    ASSERT_GT(frames.size(), 2000U);
    // canplayer reads only the stamped form; 1 ms apart is a busy bus, well within what waked
    // takes in.
    std::ofstream{s.path("sample3.log")} << stamped_log(frames, "can0");
    std::string error;
    const auto ref = wake::replay::read_reference(
        std::string{WAKE_REPLAY_DIR} + "/canboat/candumpSample3.ref", corpora, error);
    ASSERT_TRUE(ref) << error;

    const auto fleet_with = [&](std::vector<std::string> player) {
        wake::replay::LiveSource source;
        source.uri = "can://vcan0";
        // Every frame counted, so that waiting for all of them is exact.
        source.table = "\n[source.\"can://vcan0\"]\nkernel_filter = false\n";
        source.expected_lines = frames.size();
        source.play = [&, player](const std::string& /*bound*/) {
            return run(player, 120s, s.path("player.err")) == 0
                       ? std::string{}
                       : player.front() + " failed: " + read_file(s.path("player.err"));
        };
        const auto r = wake::replay::replay_through_live_source(WAKED_BIN, *ref, source);
        EXPECT_EQ(r.error, "");
        return lines_of(wake::replay::fleet_chk(*ref, r));
    };
    const auto vessels = [](const std::vector<std::string>& chk) {
        std::vector<std::string> out;
        for (const auto& l : chk) {
            if (l.rfind("{\"key\"", 0) == 0) out.push_back(l);
        }
        return out;
    };
    const auto by_replay =
        fleet_with({WAKE_REPLAY_BIN, s.path("sample3.log"), "--to", "can://vcan0", "-q"});
    const auto by_canplayer =
        fleet_with({tool("canplayer"), "-I", s.path("sample3.log"), "vcan0=can0"});
    ASSERT_FALSE(vessels(by_replay).empty());
    EXPECT_EQ(vessels(by_replay), vessels(by_canplayer));
    const auto golden =
        lines_of(read_file(std::string{WAKE_REPLAY_DIR} + "/canboat/candumpSample3.log.chk"));
    EXPECT_EQ(vessels(by_replay), vessels(golden));
    // And the counts of what was decoded and rejected, line for line (the header differs).
    EXPECT_EQ(std::vector(by_replay.begin() + 1, by_replay.end()),
              std::vector(by_canplayer.begin() + 1, by_canplayer.end()));
}

/// An NMEA 2000 129025 Position Rapid Update from `source`: latitude and longitude in 1e-7
/// degrees, little-endian int32 each (canboat.json, PGN 129025 "Latitude", "Longitude").
n2k::CanFrame position_frame(std::uint8_t source, double lat_deg, double lon_deg) {
    n2k::CanFrame f;
    f.extended = true;
    f.id = n2k::make_can_id(n2k::CanId{2, 129025, source, 255});
    f.length = 8;
    const auto put = [&](std::size_t at, double deg) {
        const auto v = static_cast<std::int32_t>(std::llround(deg * 1e7));
        for (int i = 0; i < 4; ++i) {
            f.data[at + static_cast<std::size_t>(i)] =
                static_cast<std::uint8_t>(static_cast<std::uint32_t>(v) >> (8 * i));
        }
    };
    put(0, lat_deg);
    put(4, lon_deg);
    return f;
}

/// A FleetState with every vessel waked tracks now (as many as wake_vessels says).
std::optional<wake::v1::FleetState> fleet_of(const wake::testing::WakedProcess& w) {
    const double vessels = wake::testing::metric(metrics(w), "wake_vessels ");
    asio::io_context io;
    wake::stream::StreamClient client{io};
    if (client.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port},
                       10s)) {
        return std::nullopt;
    }
    wake::v1::Subscribe subscribe;
    subscribe.set_include_particles(false);
    if (client.subscribe(subscribe, 10s)) return std::nullopt;
    const auto deadline = SteadyClock::now() + 30s;
    wake::v1::ServerMessage m;
    while (SteadyClock::now() < deadline) {
        if (client.read(m, 500ms)) continue;
        if (m.has_fleet() && static_cast<double>(m.fleet().vessels_size()) == vessels) {
            return m.fleet();
        }
    }
    return std::nullopt;
}

// The interface going down mid-run does not end the source: it says why it is reconnecting,
// and when the interface is up again it is live again, counts the reconnect and tracks what
// comes next. An interface that does not exist yet at start-up is the same.
TEST_F(Vcan, TheSourceSurvivesItsInterfaceGoingDownAndComingBack) {
    auto w = wake::testing::start_waked_with_config(
        WAKED_BIN, "log_interval_s = 0.5\n[origin]\nlat = 46.0\nlon = -1.3\n", "can://vcan0");
    ASSERT_NE(w.metrics_port, 0) << read_file((w.dir / "stderr.log").string());
    can::Socket bus;
    ASSERT_FALSE(bus.open("vcan0", {}));
    ASSERT_FALSE(bus.send(position_frame(1, 46.01, -1.31)));
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return wake::testing::metric(b, "wake_sentences_total{") >= 1.0;
    }));

    ASSERT_TRUE(ip_link({"set", "vcan0", "down"}));
    const auto down = wait_metrics(w, [](const std::string& b) {
        return has(b, "state=\"reconnecting\",reason=\"interface vcan0 is down\"} 1");
    });
    ASSERT_TRUE(down) << metrics(w);
    EXPECT_EQ(wake::testing::metric(*down, "wake_source_up{"), 0.0);
    ASSERT_TRUE(ip_link({"set", "vcan0", "up"}));
    const auto back = wait_metrics(w, [](const std::string& b) {
        return has(b, "wake_source_state{source=\"can://vcan0\",state=\"live\"} 1");
    });
    ASSERT_TRUE(back) << metrics(w);
    EXPECT_EQ(wake::testing::metric(*back, "wake_source_reconnects_total{"), 1.0);
    EXPECT_EQ(wake::testing::metric(*back, "wake_source_up{"), 1.0);

    // What the bus carries now is tracked: the own ship moves to the new position.
    can::Socket again;
    ASSERT_FALSE(again.open("vcan0", {}));
    ASSERT_FALSE(again.send(position_frame(1, 46.02, -1.32)));
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return wake::testing::metric(b, "wake_sentences_total{") >= 2.0 &&
               wake::testing::metric(b, "wake_source_queue_depth{") == 0.0;
    }));
    const auto fleet = fleet_of(w);
    ASSERT_TRUE(fleet);
    const auto* own = wake::replay::find_vessel(*fleet, "own");
    ASSERT_NE(own, nullptr);
    EXPECT_NEAR(own->lat_deg(), 46.02, 1e-6);
    EXPECT_NEAR(own->lon_deg(), -1.32, 1e-6);
    // The interface went away and came back: the same.
    ASSERT_TRUE(ip_link({"delete", "vcan0"}));
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return has(b, "reason=\"no interface vcan0\"} 1");
    })) << metrics(w);
    ASSERT_TRUE(ip_link({"add", "dev", "vcan0", "type", "vcan"}));
    ASSERT_TRUE(ip_link({"set", "vcan0", "up"}));
    const auto recreated = wait_metrics(w, [](const std::string& b) {
        return has(b, "wake_source_state{source=\"can://vcan0\",state=\"live\"} 1");
    });
    ASSERT_TRUE(recreated) << metrics(w);
    EXPECT_EQ(wake::testing::metric(*recreated, "wake_source_reconnects_total{"), 2.0);
    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(10s);
    ASSERT_TRUE(status && WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 0);
}

TEST_F(Vcan, AnInterfaceThatComesLaterIsPickedUp) {
    ip_link({"delete", "vcan7"});  // left by an earlier run, if any
    auto w = wake::testing::start_waked_with_config(
        WAKED_BIN, "log_interval_s = 0.5\n[origin]\nlat = 46.0\nlon = -1.3\n", "can://vcan7");
    ASSERT_NE(w.metrics_port, 0) << read_file((w.dir / "stderr.log").string());
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return has(b, "state=\"reconnecting\",reason=\"no interface vcan7\"} 1");
    })) << metrics(w);
    ASSERT_TRUE(ip_link({"add", "dev", "vcan7", "type", "vcan"}));
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return has(b, "reason=\"interface vcan7 is down\"} 1");
    })) << metrics(w);
    ASSERT_TRUE(ip_link({"set", "vcan7", "up"}));
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return has(b, "wake_source_state{source=\"can://vcan7\",state=\"live\"} 1");
    })) << metrics(w);
    can::Socket bus;
    ASSERT_FALSE(bus.open("vcan7", {}));
    ASSERT_FALSE(bus.send(position_frame(3, 46.03, -1.33)));
    ASSERT_TRUE(wait_metrics(w, [](const std::string& b) {
        return wake::testing::metric(b, "wake_sentences_total{") >= 1.0;
    })) << metrics(w);
    EXPECT_TRUE(ip_link({"delete", "vcan7"}));
}

/// The payload of the first whole 129029 GNSS Position Data fast packet with a fix in a log.
std::vector<std::uint8_t> first_gnss_packet(const std::string& path) {
    n2k::FastPacketAssembler assembler;
    for (const auto& f : read_frames(path)) {
        if (!f.extended || n2k::parse_can_id(f.id).pgn != 129029) continue;
        const auto r =
            assembler.add(n2k::parse_can_id(f.id), std::span{f.data.data(), f.length}, 0.0);
        if (!r || !*r) continue;
        std::vector<std::uint8_t> payload((*r)->begin(), (*r)->end());
        if (n2k::decode_pgn(n2k::parse_can_id(f.id), payload)) return payload;
    }
    return {};
}

/// `payload` as the frames of one fast packet from `source` with sequence counter `sequence`:
/// frame 0 carries the counter and frame index, the length and 6 bytes, each later one 7 (the
/// fast-packet protocol of NMEA 2000, as canboat documents it), padded with 0xFF.
std::vector<n2k::CanFrame> fast_packet(std::uint32_t pgn, std::uint8_t source,
                                       const std::vector<std::uint8_t>& payload,
                                       std::uint8_t sequence) {
    std::vector<n2k::CanFrame> out;
    std::size_t at = 0;
    for (std::uint8_t index = 0; at < payload.size(); ++index) {
        n2k::CanFrame f;
        f.extended = true;
        f.id = n2k::make_can_id(n2k::CanId{3, pgn, source, 255});
        f.length = 8;
        f.data.fill(0xFF);
        f.data[0] = static_cast<std::uint8_t>(sequence << 5 | index);
        std::size_t k = 1;
        if (index == 0) f.data[k++] = static_cast<std::uint8_t>(payload.size());
        for (; k < 8 && at < payload.size(); ++k) f.data[k] = payload[at++];
        out.push_back(f);
    }
    return out;
}

// One 129029 GNSS fast packet from each of two senders, their frames interleaved on the bus:
// waked (own_key_by_address) reassembles both and tracks each sender's own ship where its own
// packet puts it.
TEST_F(Vcan, AFastPacketInterleavedFromTwoSendersIsReassembledForBoth) {
    std::vector<std::uint8_t> a = first_gnss_packet(corpora + "/canboat/candumpSample1.txt");
    ASSERT_GE(a.size(), 43U);  // 43 bytes and 4 a reference station
    // The second sender 0.01° further north: latitude is bytes 7-14, int64 in 1e-16 degrees.
    std::vector<std::uint8_t> b = a;
    std::int64_t lat = 0;
    for (int i = 7; i >= 0; --i) lat = lat << 8 | b[7 + static_cast<std::size_t>(i)];
    const double lat_a = static_cast<double>(lat) * 1e-16;
    lat += static_cast<std::int64_t>(0.01 * 1e16);
    for (int i = 0; i < 8; ++i) {
        b[7 + static_cast<std::size_t>(i)] =
            static_cast<std::uint8_t>(static_cast<std::uint64_t>(lat) >> (8 * i));
    }
    const auto fa = fast_packet(129029, 10, a, 1);
    const auto fb = fast_packet(129029, 20, b, 6);
    ASSERT_EQ(fa.size(), (a.size() + 1 + 6) / 7);
    ASSERT_EQ(fb.size(), fa.size());
    auto w = wake::testing::start_waked_with_config(
        WAKED_BIN,
        "sources = [\"can://vcan0\"]\nlog_interval_s = 0.5\n[origin]\nlat = 42.49\nlon = "
        "-71.58\n[source.\"can://vcan0\"]\nown_key_by_address = true\n",
        "can://vcan0");
    ASSERT_NE(w.metrics_port, 0) << read_file((w.dir / "stderr.log").string());
    can::Socket bus;
    ASSERT_FALSE(bus.open("vcan0", {}));
    for (std::size_t i = 0; i < fa.size(); ++i) {
        ASSERT_FALSE(bus.send(fa[i]));
        ASSERT_FALSE(bus.send(fb[i]));
    }
    const auto body = wait_metrics(w, [](const std::string& m) {
        return wake::testing::metric(m, "sentence=\"129029\"") >= 2.0 &&
               wake::testing::metric(m, "wake_source_queue_depth{") == 0.0;
    });
    ASSERT_TRUE(body) << metrics(w);
    EXPECT_FALSE(wake::testing::metric(*body, "reason=\"fast_packet_lost\"") > 0.0) << *body;
    const auto fleet = fleet_of(w);
    ASSERT_TRUE(fleet);
    const auto* one = wake::replay::find_vessel(*fleet, "own/10");
    const auto* two = wake::replay::find_vessel(*fleet, "own/20");
    ASSERT_NE(one, nullptr);
    ASSERT_NE(two, nullptr);
    EXPECT_NEAR(one->lat_deg(), lat_a, 1e-7);
    EXPECT_NEAR(two->lat_deg(), lat_a + 0.01, 1e-7);
    EXPECT_NEAR(one->lon_deg(), two->lon_deg(), 1e-9);
}

// wake-bridge-sim's harbour scenario as NMEA 2000 on vcan0: waked on can://vcan0 tracks the own
// ship and both AIS vessels, with their names and sizes, exactly where its candump: source puts
// them from the same run written as a log.
TEST_F(Vcan, WakedTracksTheShipsTheBridgeSimulatorPutsOnTheBus) {
    Scratch s;
    const std::vector<std::string> sim{
        WAKE_BRIDGE_SIM_BIN, "--scenario",
        std::string{WAKE_SOURCE_DIR} + "/config/scenarios/harbour.toml", "--seconds", "5"};
    std::vector<std::string> to_log = sim;
    to_log.insert(to_log.end(), {"--candump", s.path("harbour.log")});
    ASSERT_EQ(run(to_log, 60s, s.path("sim.err")), 0) << read_file(s.path("sim.err"));
    const std::size_t frames = read_frames(s.path("harbour.log")).size();
    ASSERT_GT(frames, 100U);

    wake::replay::ReplayReference ref;
    ref.feed = wake::replay::ReplayReference::Feed::candump;
    ref.log = s.path("harbour.log");
    ref.log_name = "harbour.log";
    ref.origin_lat_deg = 51.95;
    ref.origin_lon_deg = 4.05;
    const auto from_log = wake::replay::replay_through_waked(WAKED_BIN, ref);
    ASSERT_EQ(from_log.error, "");

    wake::replay::LiveSource bus;
    bus.uri = "can://vcan0";
    bus.expected_lines = frames;
    bus.play = [&](const std::string& /*bound*/) {
        std::vector<std::string> to_bus = sim;
        to_bus.insert(to_bus.end(), {"--can", "can://vcan0", "--speedup", "5"});
        return run(to_bus, 120s, s.path("sim.err")) == 0 ? std::string{}
                                                         : read_file(s.path("sim.err"));
    };
    const auto live = wake::replay::replay_through_live_source(WAKED_BIN, ref, bus);
    ASSERT_EQ(live.error, "");
    ASSERT_EQ(live.fleet.vessels_size(), 3);
    const auto* own = wake::replay::find_vessel(live.fleet, "own");
    const auto* ferry = wake::replay::find_vessel(live.fleet, "244456000");
    ASSERT_NE(own, nullptr);
    ASSERT_NE(ferry, nullptr);
    EXPECT_EQ(ferry->name(), "MAASSLUIS");
    const auto vessel_lines = [](const std::string& chk) {
        std::vector<std::string> out;
        for (const auto& l : lines_of(chk)) {
            if (l.rfind("{\"key\"", 0) == 0) out.push_back(l);
        }
        return out;
    };
    EXPECT_EQ(vessel_lines(wake::replay::fleet_chk(ref, live)),
              vessel_lines(wake::replay::fleet_chk(ref, from_log)));
}

}  // namespace
