// wake-replay: its parts (reading lines, interface assignments, datagrams, the summary) and the
// tool itself playing an NMEA log to waked over UDP. Its CAN paths are tested on a bus, in
// tests/vcan.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fleet_replay.hpp"
#include "process.hpp"
#include "replay.hpp"

namespace {

namespace fs = std::filesystem;
namespace rt = wake::replay_tool;
using namespace std::chrono_literals;

fs::path scratch_file(const std::string& name, const std::string& text) {
    const fs::path p =
        fs::temp_directory_path() / ("wake-replay-test-" + std::to_string(::getpid()) + "-" + name);
    std::ofstream{p, std::ios::binary} << text;
    return p;
}

TEST(ReplayLineReader, ReadsLfAndCrlfLinesALastLineWithoutNewlineAndCutsEndlessOnes) {
    const std::string long_line(3'000'000, 'x');  // longer than one block (1 MiB)
    const fs::path p = scratch_file("lines", "a\r\nbb\n\n" + long_line + "\nlast");
    auto opened = rt::LineReader::open(p.string());
    ASSERT_TRUE(opened) << opened.error().message;
    rt::LineReader& in = *opened;
    EXPECT_EQ(in.size(), fs::file_size(p));
    std::vector<std::string> got;
    std::string_view line;
    while (in.next(line)) got.emplace_back(line);
    EXPECT_FALSE(in.error());
    EXPECT_EQ(got,
              (std::vector<std::string>{"a", "bb", "", long_line.substr(0, 1U << 20U), "last"}));
    EXPECT_EQ(in.position(), in.size());
    ASSERT_TRUE(in.rewind());
    ASSERT_TRUE(in.next(line));
    EXPECT_EQ(line, "a");
    fs::remove(p);
}

TEST(ReplayLineReader, AFileThatCannotBeOpenedIsRefusedNamingIt) {
    struct Case {
        const char* legend;
        const char* path;
    };
    const Case cases[] = {
        {"no such file", "/nonexistent/log"},
        {"an empty name", ""},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        const auto in = rt::LineReader::open(c.path);
        ASSERT_FALSE(in.has_value());
        EXPECT_EQ(in.error().message, std::string{"cannot read "} + c.path);
        EXPECT_EQ(in.error().kind, wake::common::SetupError::Kind::unreadable);
    }
}

TEST(ReplayInterfaceMap, SendsAllToOneOrEachToItsOwnOrAsAssigned) {
    rt::InterfaceMap all;
    all.send_all_to("vcan0");
    EXPECT_EQ(all.target("can1"), std::optional<std::string_view>{"vcan0"});
    EXPECT_EQ(all.target(""), std::optional<std::string_view>{"vcan0"});

    const rt::InterfaceMap own;  // the log's own interfaces, as canplayer without assignments
    EXPECT_EQ(own.target("can1"), std::optional<std::string_view>{"can1"});
    EXPECT_EQ(own.target(""), std::nullopt);  // candump's old form names none

    rt::InterfaceMap assigned;
    ASSERT_TRUE(assigned.add_assignment("vcan0=can0"));
    ASSERT_TRUE(assigned.add_assignment("vcan1=can1"));
    EXPECT_EQ(assigned.target("can0"), std::optional<std::string_view>{"vcan0"});
    EXPECT_EQ(assigned.target("can1"), std::optional<std::string_view>{"vcan1"});
    EXPECT_EQ(assigned.target("can2"), std::nullopt);  // not assigned: skipped
    EXPECT_EQ(assigned.targets(), (std::vector<std::string>{"vcan0", "vcan1"}));
    const auto message = [&](std::string_view text) {
        const auto added = assigned.add_assignment(text);
        return added ? std::string{"accepted"} : added.error().message;
    };
    EXPECT_EQ(message("vcan2=can0"), "interface can0 is assigned twice");
    EXPECT_EQ(message("vcan0"), "expected TARGET=SOURCE (vcan0=can0), got 'vcan0'");
    EXPECT_EQ(message("a/b=can3"), "'a/b' is not an interface name");
}

TEST(ReplayDatagrams, SentencesGoTogetherUpToTheLimitWithCrlfAfterEach) {
    rt::DatagramBatcher b{40};
    EXPECT_TRUE(b.empty());
    b.add("$GPRMC,1*00");
    ASSERT_TRUE(b.fits("$GPHDT,2*00"));
    b.add("$GPHDT,2*00");
    EXPECT_EQ(b.bytes(), "$GPRMC,1*00\r\n$GPHDT,2*00\r\n");
    EXPECT_EQ(b.lines(), 2U);
    EXPECT_FALSE(b.fits("$GPVTG,3333333*00"));  // 26 + 17 + 2 > 40
    b.clear();
    EXPECT_TRUE(b.fits(std::string(100, 'x')));  // an empty datagram takes any one line
}

TEST(ReplaySummary, SaysWhatWasSentAndWhatWasRejectedByReason) {
    rt::Summary s;
    s.frames = 10;
    s.sent = 7;
    s.seconds = 2.0;
    s.reject(wake::codec::Error::bad_frame);
    s.reject(wake::codec::Error::bad_frame);
    s.reject(wake::codec::Error::unsupported_pgn);
    EXPECT_EQ(rt::summary_line(s, "sent"),
              "wake-replay: 10 frames in 2.00 s (5/s), 7 sent, 3 rejected (bad_frame 2, "
              "unsupported_pgn 1)");
    s.datagrams = 2;
    s.skipped = 1;
    EXPECT_EQ(rt::summary_line(s, "sent"),
              "wake-replay: 10 frames in 2.00 s (5/s), 7 sent in 2 datagrams, 1 skipped "
              "(interface not assigned), 3 rejected (bad_frame 2, unsupported_pgn 1)");
    s.clock_jumps_forward = 1;
    EXPECT_EQ(rt::summary_line(s, "sent"),
              "wake-replay: 10 frames in 2.00 s (5/s), 7 sent in 2 datagrams, 1 skipped "
              "(interface not assigned), 3 rejected (bad_frame 2, unsupported_pgn 1), 1 clock "
              "jump (forward 1, backward 0)");
    s.clock_jumps_backward = 2;
    EXPECT_NE(rt::summary_line(s, "sent").find(", 3 clock jumps (forward 1, backward 2)"),
              std::string::npos);
    EXPECT_EQ(rt::progress_line(50, 200, 12, 3.4, 8), "[##......]  25%  12 frames  3/s");
    EXPECT_EQ(rt::progress_line(50, 0, 12, 3.4, 8), "12 frames  3/s");
}

std::string read_text(const fs::path& p) {
    std::ifstream in{p};
    return {std::istreambuf_iterator<char>{in}, {}};
}

// gpsd's saab-r4 capture played by wake-replay over UDP, several sentences a datagram: waked
// tracks the fleet of its golden (the same log sent a line a datagram by the fleet replay).
TEST(WakeReplay, AnNmeaLogOverUdpGivesWakedTheFleetOfItsGolden) {
    const std::string replay_dir = WAKE_REPLAY_DIR;
    std::string error;
    const auto ref = wake::replay::read_reference(replay_dir + "/gpsd-daemon/saab-r4.ref",
                                                  WAKE_CORPORA_DIR, error);
    ASSERT_TRUE(ref) << error;
    const fs::path err = scratch_file("udp.err", "");
    wake::replay::LiveSource source;
    source.uri = "udp://127.0.0.1:0";
    source.expected_lines = 122;  // the log's lines but its comments and a blank one
    source.play = [&](const std::string& bound) {
        wake::testing::Process p{
            {WAKE_REPLAY_BIN, ref->log.string(), "--to", bound, "--speed", "max"}, err.string()};
        const auto status = p.wait_exit(60s);
        return status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0 ? std::string{}
                                                                         : read_text(err);
    };
    const auto r = wake::replay::replay_through_live_source(WAKED_BIN, *ref, source);
    ASSERT_EQ(r.error, "");
    const auto vessels = [](const std::string& chk) {
        std::vector<std::string> out;
        std::istringstream in{chk};
        for (std::string l; std::getline(in, l);) {
            if (l.rfind("{\"key\"", 0) == 0) out.push_back(l);
        }
        return out;
    };
    EXPECT_EQ(vessels(wake::replay::fleet_chk(*ref, r)),
              vessels(read_text(replay_dir + "/gpsd-daemon/saab-r4.log.chk")));
    // Its summary: every line sent, in fewer datagrams than lines.
    const std::string summary = read_text(err);
    EXPECT_NE(summary.find("122 frames in "), std::string::npos) << summary;
    EXPECT_NE(summary.find(", 122 sent in "), std::string::npos) << summary;
    const auto in = summary.find(" sent in ");
    ASSERT_NE(in, std::string::npos);
    EXPECT_LT(std::stoi(summary.substr(in + 9)), 122) << summary;
    fs::remove(err);
}

// --decode prints what wake-decode prints for the same log, whether at the log's own pace or
// as fast as it reads, and sums it up.
TEST(WakeReplay, DecodesALogAsWakeDecodeDoes) {
    const std::string corpora = WAKE_CORPORA_DIR;
    const auto output_of = [](std::vector<std::string> args, const fs::path& out) {
        wake::testing::Process p{args, out.string() + ".err"};
        std::string text;
        while (const auto line = p.read_line(30s)) text += *line + "\n";
        const auto status = p.wait_exit(30s);
        EXPECT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << args[1];
        return text;
    };
    const fs::path out = scratch_file("decode", "");
    for (const auto& [log, speed] : std::vector<std::pair<std::string, std::string>>{
             {corpora + "/canboat/candumpSample3.txt", "max"},
             {corpora + "/canboat/candump-fast.txt", "4"},  // stamped: paced, 0.3 s
             {corpora + "/gpsd-daemon/saab-r4.log", "max"},
             {corpora + "/gpsd/sample.aivdm", "max"}}) {
        SCOPED_TRACE(log);
        const std::string replayed =
            output_of({WAKE_REPLAY_BIN, log, "--decode", "--speed", speed}, out);
        EXPECT_FALSE(replayed.empty());
        EXPECT_EQ(replayed, output_of({WAKE_DECODE_BIN, log}, out));
    }
    fs::remove(out);
    fs::remove(out.string() + ".err");
    // Its summary: canboat's sample, every frame decoded or refused, by reason.
    wake::testing::Process p{
        {WAKE_REPLAY_BIN, corpora + "/canboat/candumpSample3.txt", "--decode", "--speed", "max"},
        out.string()};
    while (p.read_line(30s)) {
    }
    ASSERT_TRUE(p.wait_exit(30s));
    const std::string said = read_text(out);
    EXPECT_NE(said.find("wake-replay: 2368 frames in "), std::string::npos) << said;
    EXPECT_NE(said.find(", 629 printed, 629 decoded, 1686 rejected (unsupported_pgn 1686)"),
              std::string::npos)
        << said;
    fs::remove(out);
}

// A candump log whose clock jumps 1.5e9 s half-way, played at its own pace: wake-replay waits
// out the log's 1.6 s, not the jump's 47 years (nor plays it at once), and says the jump.
TEST(WakeReplay, APacedLogWithAJumpPlaysToItsEndInItsOwnTime) {
    std::string log;
    for (const char* stamp :
         {"1000.0", "1000.4", "1000.8", "1500001000.8", "1500001001.2", "1500001001.6"}) {
        log += std::string{"("} + stamp + ") can0 09F8012B#F12B6B1B8E5E36FF\n";
    }
    const fs::path p = scratch_file("jump.log", log);
    const fs::path err = scratch_file("jump.err", "");
    const auto started = std::chrono::steady_clock::now();
    wake::testing::Process replay{{WAKE_REPLAY_BIN, p.string(), "--decode", "--speed", "1"},
                                  err.string()};
    int printed = 0;
    while (replay.read_line(30s)) ++printed;
    const auto status = replay.wait_exit(30s);
    const double took_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ASSERT_TRUE(status && WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 0);
    EXPECT_EQ(printed, 6);
    EXPECT_GE(took_s, 1.5);
    const std::string said = read_text(err);
    EXPECT_NE(said.find(", 6 printed, 6 decoded, 0 rejected, 1 clock jump (forward 1, backward 0)"),
              std::string::npos)
        << said;
    fs::remove(p);
    fs::remove(err);
}

TEST(WakeReplay, ABadCommandLineIsRefusedWithItsReason) {
    const fs::path err = scratch_file("cli.err", "");
    const auto refused = [&](std::vector<std::string> args) {
        args.insert(args.begin(), WAKE_REPLAY_BIN);
        wake::testing::Process p{args, err.string()};
        const auto status = p.wait_exit(10s);
        EXPECT_TRUE(status && WIFEXITED(*status));
        return std::pair{status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1, read_text(err)};
    };
    const std::string log = std::string{WAKE_CORPORA_DIR} + "/gpsd-daemon/saab-r4.log";
    EXPECT_EQ(refused({log, "--to", "tcp://127.0.0.1:1"}),
              std::pair(2, std::string{"wake-replay: --to: expected can://IF, can or "
                                       "udp://HOST:PORT (see --help)\n"}));
    EXPECT_EQ(refused({log, "--to", "udp://127.0.0.1:1", "--map", "vcan0=can0"}),
              std::pair(2, std::string{"wake-replay: --map is for --to can (see --help)\n"}));
    EXPECT_EQ(refused({log, "--to", "udp://127.0.0.1:1", "--loop", "0"}),
              std::pair(2, std::string{"wake-replay: --loop: expected a count from 1, or i (see "
                                       "--help)\n"}));
    EXPECT_EQ(refused({log, "--to", "can://a/b"}).first, 2);
    EXPECT_EQ(refused({"/nonexistent.log", "--to", "udp://127.0.0.1:1"}),
              std::pair(1, std::string{"wake-replay: cannot read /nonexistent.log\n"}));
    EXPECT_EQ(refused({"--record", "can://vcan0"}),
              std::pair(2, std::string{"wake-replay: --record needs --out FILE (- for stdout) "
                                       "(see --help)\n"}));
    fs::remove(err);
}

}  // namespace
