// wake-view against the real waked (label render, under tests/render/xvfb.sh): a ship heading
// east at 12 kn, fed as a bridge simulator feeds the daemon; once three seconds of its wake are
// in the stream, wake-view draws a top view headless and writes a PNG. The wake's pixels lie
// astern of the hull (west), none ahead of the bow, and the hull is where the FleetState puts
// it. A wrong URI or no daemon: wake-view says so and exits 1 instead of hanging.
#include <gtest/gtest.h>

#include <asio/io_context.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "golden.hpp"
#include "stream/stream_client.hpp"
#include "stream/stream_uri.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"

namespace wake::testing {
namespace {

using namespace std::chrono_literals;

struct Picture {
    int width = 0;
    int height = 0;
    std::vector<unsigned char> rgb;
};

Picture load(const std::string& path) {
    Picture p;
    int channels = 0;
    unsigned char* data = stbi_load(path.c_str(), &p.width, &p.height, &channels, 3);
    if (data == nullptr) return p;
    p.rgb.assign(data, data + static_cast<std::size_t>(p.width) * p.height * 3);
    stbi_image_free(data);
    return p;
}

/// wake-view with `args`. In a sanitizer build its exit would report the 112 bytes Mesa's
/// driver leaves when GLFW unloads it (from a module LeakSanitizer cannot name), so leak
/// checking is off for wake-view alone; the render library's own allocations are checked by
/// render_gl_test and render_scene_test.
std::unique_ptr<Process> start_view(std::vector<std::string> args, const std::string& log) {
    args.insert(args.begin(), WAKE_VIEW_BIN);
    ::setenv("LSAN_OPTIONS", "detect_leaks=0", 1);
    auto p = std::make_unique<Process>(args, log);
    ::unsetenv("LSAN_OPTIONS");
    return p;
}

/// Waits on the stream until its tick is `ticks` past the first one seen.
bool wait_ticks(std::uint16_t port, std::uint64_t ticks) {
    asio::io_context io;
    stream::StreamClient client{io};
    const auto uri = stream::parse_stream_uri("tcp://127.0.0.1:" + std::to_string(port));
    if (!uri || client.connect(*uri, 2s)) return false;
    v1::Subscribe s;
    s.set_include_particles(false);
    s.set_max_rate_hz(0.0);
    if (client.subscribe(s, 2s)) return false;
    std::optional<std::uint64_t> first;
    v1::ServerMessage m;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (std::chrono::steady_clock::now() < deadline) {
        if (client.read(m, 2s)) return false;
        if (!m.has_fleet() || m.fleet().vessels_size() == 0) continue;
        if (!first) first = m.fleet().tick();
        if (m.fleet().tick() >= *first + ticks) return true;
    }
    return false;
}

/// A top view of a ship heading east: its hull (red pixels) and its wake's bright pixels astern
/// (west) of it, hardly any ahead of the bow.
void expect_wake_astern(const std::string& png) {
    const Picture p = load(png);
    ASSERT_EQ(p.width, 640);
    ASSERT_EQ(p.height, 480);
    // The hull: red pixels; its extent along x gives stern and bow (the ship heads east).
    int hull = 0;
    int hull_lo = p.width;
    int hull_hi = -1;
    for (int y = 0; y < p.height; ++y) {
        for (int x = 0; x < p.width; ++x) {
            const unsigned char* c = &p.rgb[(static_cast<std::size_t>(y) * p.width + x) * 3];
            if (c[0] > 110 && c[0] > 2 * c[1]) {
                ++hull;
                hull_lo = std::min(hull_lo, x);
                hull_hi = std::max(hull_hi, x);
            }
        }
    }
    ASSERT_GT(hull, 100) << "no hull in " << png;
    int astern = 0;
    int ahead = 0;
    const int margin = (hull_hi - hull_lo) / 5;
    for (int y = 0; y < p.height; ++y) {
        for (int x = 0; x < p.width; ++x) {
            const unsigned char* c = &p.rgb[(static_cast<std::size_t>(y) * p.width + x) * 3];
            const bool white = c[0] + c[1] + c[2] > 3 * 150 && std::abs(c[0] - c[2]) < 60;
            if (!white) continue;
            if (x < hull_lo) ++astern;
            if (x > hull_hi + margin) ++ahead;
        }
    }
    EXPECT_GT(astern, 500) << png;
    EXPECT_LT(ahead, astern / 100 + 5) << png;
}

TEST(WakeView, ATopViewShowsTheWakeAsternOfTheShip) {
    WakedProcess w = start_waked(WAKED_BIN);
    ASSERT_NE(w.stream_port, 0) << "waked did not start";
    UdpSender feed{w.source_port};
    ASSERT_TRUE(feed.send(own_ship_datagram(90.0, 12.0)));
    ASSERT_TRUE(wait_ticks(w.stream_port, 180));
    const std::string png = (w.dir / "top.png").string();
    auto started = start_view({"tcp://127.0.0.1:" + std::to_string(w.stream_port), "--screenshot",
                               png, "--after-frames", "3", "--camera", "top", "--top-half-m", "120",
                               "--size", "640x480", "--no-hud", "--timeout", "20"},
                              (w.dir / "view.log").string());
    Process& view = *started;
    std::optional<std::string> said;
    while ((said = view.read_line(60s)) && !said->starts_with("wake-view: wrote ")) {
    }
    const auto status = view.wait_exit(30s);
    ASSERT_TRUE(status.has_value()) << "wake-view did not exit";
    ASSERT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0)
        << (said ? *said : std::string{"(nothing on stdout)"});
    ASSERT_TRUE(said.has_value());
    expect_wake_astern(png);
    if (::testing::Test::HasFailure()) w.keep_dir = true;
}

/// The next line of `p` that starts with `prefix`, within `timeout`.
std::optional<std::string> line_starting(Process& p, const std::string& prefix,
                                         std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        const auto line = p.read_line(left);
        if (!line) return std::nullopt;
        if (line->starts_with(prefix)) return line;
    }
    return std::nullopt;
}

/// waked on a given stream port (the one a viewer is connecting to), and its source's port.
std::uint16_t start_on(std::unique_ptr<Process>& proc, const std::filesystem::path& dir,
                       std::uint16_t stream_port) {
    proc = std::make_unique<Process>(
        std::vector<std::string>{WAKED_BIN, "--config", (dir / "waked.toml").string(), "--source",
                                 "udp://127.0.0.1:0", "--stream",
                                 "tcp://127.0.0.1:" + std::to_string(stream_port), "--metrics",
                                 "http://127.0.0.1:0"},
        (dir / "again.log").string());
    const auto line = proc->read_line(10s);
    if (!line) return 0;
    const auto at = line->find("sources=udp://127.0.0.1:");
    if (at == std::string::npos) return 0;
    return static_cast<std::uint16_t>(std::stoi(line->substr(at + 24)));
}

/// `w` fed an own ship heading east at 12 kn, and a wake-view window on its stream.
std::unique_ptr<Process> view_of_a_ship(WakedProcess& w) {
    UdpSender{w.source_port}.send(own_ship_datagram(90.0, 12.0));
    return start_view({"tcp://127.0.0.1:" + std::to_string(w.stream_port), "--size", "320x240"},
                      (w.dir / "view.log").string());
}

// A viewer left running while the daemon restarts: it says it lost the stream, connects again
// by itself and shows the fleet of the new daemon; SIGTERM ends it cleanly.
TEST(WakeView, ItKeepsRunningThroughADaemonRestartAndShowsTheFleetAgain) {
    WakedProcess w = start_waked(WAKED_BIN);
    ASSERT_NE(w.stream_port, 0);
    auto started = view_of_a_ship(w);
    Process& view = *started;
    ASSERT_TRUE(line_starting(view, "wake-view: connected to", 20s));
    ASSERT_TRUE(line_starting(view, "wake-view: fleet of 1 vessels", 20s));
    const std::uint16_t port = w.stream_port;
    w.proc->signal(SIGTERM);
    ASSERT_TRUE(w.proc->wait_exit(10s).has_value());
    ASSERT_TRUE(line_starting(view, "wake-view: connecting", 20s)) << "the loss not said";
    EXPECT_TRUE(view.running());
    std::unique_ptr<Process> again;
    const std::uint16_t source = start_on(again, w.dir, port);
    ASSERT_NE(source, 0) << "waked did not start again on port " << port;
    UdpSender{source}.send(own_ship_datagram(180.0, 8.0));
    ASSERT_TRUE(line_starting(view, "wake-view: connected to", 20s));
    ASSERT_TRUE(line_starting(view, "wake-view: fleet of 1 vessels", 20s));
    view.signal(SIGTERM);
    const auto status = view.wait_exit(10s);
    ASSERT_TRUE(status.has_value());
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
    if (::testing::Test::HasFailure()) w.keep_dir = true;
}

// waked --view: the same renderer on the daemon's own ticks, in-process (no socket between
// them), headless here: its picture shows the wake astern, and the daemon goes on serving
// after the view has written it.
TEST(WakedView, TheDaemonsOwnViewDrawsItsTicks) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("waked-view-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream{dir / "waked.toml"} << "[origin]\nlat = 51.95\nlon = 4.05\n";
    const std::string png = (dir / "view.png").string();
    ::setenv("LSAN_OPTIONS", "detect_leaks=0", 1);  // Mesa's driver at exit (start_view)
    Process waked{{WAKED_BIN, "--config", (dir / "waked.toml").string(), "--source",
                   "udp://127.0.0.1:0", "--stream", "tcp://127.0.0.1:0", "--metrics", "",
                   "--view-screenshot", png, "--view-camera", "top", "--view-size", "640x480",
                   "--view-after-frames", "90", "--view-no-hud"},
                  (dir / "stderr.log").string()};
    ::unsetenv("LSAN_OPTIONS");
    const auto ready = waked.read_line(10s);
    ASSERT_TRUE(ready && ready->starts_with("waked ready ")) << (ready ? *ready : "nothing");
    const auto at = ready->find("sources=udp://127.0.0.1:");
    ASSERT_NE(at, std::string::npos);
    UdpSender{static_cast<std::uint16_t>(std::stoi(ready->substr(at + 24)))}.send(
        own_ship_datagram(90.0, 12.0));
    const auto wrote = line_starting(waked, "waked view: wrote ", 60s);
    ASSERT_TRUE(wrote.has_value()) << "see " << dir / "stderr.log";
    EXPECT_TRUE(waked.running()) << "the daemon goes on after its view's picture";
    expect_wake_astern(png);
    waked.signal(SIGTERM);
    const auto status = waked.wait_exit(10s);
    ASSERT_TRUE(status.has_value());
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

/// Runs xdotool (Debian's xdotool, which tools/wake.sh installs) on the test's X server.
int xdotool(const std::vector<std::string>& args) {
    std::vector<std::string> argv{"/usr/bin/xdotool"};
    argv.insert(argv.end(), args.begin(), args.end());
    Process p{argv, "/dev/null"};
    const auto status = p.wait_exit(10s);
    return status && WIFEXITED(*status) ? WEXITSTATUS(*status) : -1;
}

// The keys, pressed as a user would (XTEST through xdotool, on the test's own X server): the
// cameras change and say so, and Q quits.
TEST(WakeView, TheKeysChangeTheCameraAndQQuits) {
    ASSERT_TRUE(std::filesystem::exists("/usr/bin/xdotool"))
        << "xdotool is not installed (Debian: xdotool; tools/wake.sh installs it)";
    WakedProcess w = start_waked(WAKED_BIN);
    ASSERT_NE(w.stream_port, 0);
    auto started = view_of_a_ship(w);
    Process& view = *started;
    ASSERT_TRUE(line_starting(view, "wake-view: fleet of 1 vessels", 20s));
    // No window manager here: the window is given the input focus, then the keys go to it.
    ASSERT_EQ(xdotool({"search", "--sync", "--name", "^wake-view$", "windowfocus", "--sync"}), 0);
    const std::pair<const char*, const char*> presses[] = {
        {"2", "wake-view: camera orbit"},
        {"3", "wake-view: camera follow, chase: own"},
        {"c", "wake-view: camera follow, bridge wing: own"},
        {"1", "wake-view: camera top"},
    };
    for (const auto& [key, said] : presses) {
        SCOPED_TRACE(key);
        ASSERT_EQ(xdotool({"key", key}), 0);
        EXPECT_TRUE(line_starting(view, said, 10s));
    }
    ASSERT_EQ(xdotool({"key", "q"}), 0);
    const auto status = view.wait_exit(10s);
    ASSERT_TRUE(status.has_value()) << "Q did not quit";
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
    if (::testing::Test::HasFailure()) w.keep_dir = true;
}

// The mouse as a user moves it: in the orbit camera a drag of 100 pixels to the right turns
// it by 30° (0.3° a pixel), a notch of the wheel brings it 15 % nearer.
TEST(WakeView, DraggingTurnsTheOrbitAndTheWheelZooms) {
    ASSERT_TRUE(std::filesystem::exists("/usr/bin/xdotool"))
        << "xdotool is not installed (Debian: xdotool; tools/wake.sh installs it)";
    WakedProcess w = start_waked(WAKED_BIN);
    ASSERT_NE(w.stream_port, 0);
    UdpSender{w.source_port}.send(own_ship_datagram(90.0, 12.0));
    // No HUD: nothing under the pointer takes the mouse.
    auto started = start_view({"tcp://127.0.0.1:" + std::to_string(w.stream_port), "--size",
                               "320x240", "--camera", "orbit", "--no-hud"},
                              (w.dir / "view.log").string());
    Process& view = *started;
    ASSERT_TRUE(line_starting(view, "wake-view: fleet of 1 vessels", 20s));
    ASSERT_EQ(xdotool({"search", "--sync", "--name", "^wake-view$", "windowfocus", "--sync"}), 0);
    ASSERT_EQ(
        xdotool({"search", "--name", "^wake-view$", "mousemove", "--window", "%1", "100", "120",
                 "mousedown", "1", "mousemove", "--window", "%1", "200", "120", "mouseup", "1"}),
        0);
    EXPECT_TRUE(line_starting(view, "wake-view: camera orbit, yaw 230°, pitch 30°, 600 m", 10s));
    ASSERT_EQ(xdotool({"click", "4"}), 0);
    EXPECT_TRUE(line_starting(view, "wake-view: camera orbit, yaw 230°, pitch 30°, 510 m", 10s));
    view.signal(SIGTERM);
    ASSERT_TRUE(view.wait_exit(10s).has_value());
    if (::testing::Test::HasFailure()) w.keep_dir = true;
}

// A recorded births stream (tests/render/golden/README.md) played back headless: the picture
// of its last tick, the same on every run, against its golden. And a recording cut short is
// refused, saying where.
TEST(WakeView, ARecordedStreamPlaysBackToItsGoldenImage) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("wake-view-replay-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string png = (dir / "replay.png").string();
    const std::string recording = render::testing::golden_path("harbour-births.wake").string();
    auto started =
        start_view({"file:" + recording, "--screenshot", png, "--camera", "top", "--top-half-m",
                    "160", "--size", "640x480", "--no-hud", "--after-frames", "2"},
                   (dir / "view.log").string());
    const auto status = started->wait_exit(60s);
    ASSERT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
    const Picture p = load(png);
    ASSERT_EQ(p.width, 640);
    EXPECT_TRUE(
        render::testing::matches_golden(p.rgb, p.width, p.height, "harbour-replay-top.png"));

    // The same recording without its last 100 bytes.
    std::ifstream in{recording, std::ios::binary};
    std::string bytes{std::istreambuf_iterator<char>{in}, std::istreambuf_iterator<char>{}};
    bytes.resize(bytes.size() - 100);
    const auto cut = dir / "cut.wake";
    std::ofstream{cut, std::ios::binary} << bytes;
    auto refused =
        start_view({"file:" + cut.string(), "--screenshot", png}, (dir / "cut.log").string());
    const auto cut_status = refused->wait_exit(20s);
    ASSERT_TRUE(cut_status.has_value());
    EXPECT_EQ(WEXITSTATUS(*cut_status), 2);
    std::ifstream log{dir / "cut.log"};
    const std::string said{std::istreambuf_iterator<char>{log}, std::istreambuf_iterator<char>{}};
    EXPECT_NE(said.find("ends inside message"), std::string::npos) << said;
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
}

TEST(WakeView, NoDaemonIsSaidAndTheScreenshotGivesUp) {
    // A port nothing listens on: one the kernel gave a socket that is closed again.
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len), 0);
    ::close(fd);
    const std::string port = std::to_string(ntohs(a.sin_port));
    const std::string dir = std::filesystem::temp_directory_path() / "wake-view-nodaemon.png";
    auto started = start_view(
        {"tcp://127.0.0.1:" + port, "--screenshot", dir, "--timeout", "1", "--size", "64x64"},
        "/dev/null");
    Process& view = *started;
    const auto status = view.wait_exit(20s);
    ASSERT_TRUE(status.has_value());
    EXPECT_TRUE(WIFEXITED(*status));
    EXPECT_EQ(WEXITSTATUS(*status), 1);
    EXPECT_FALSE(std::filesystem::exists(dir));
}

TEST(WakeView, BadArgumentsExitTwo) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--camera", "sideways"}, {"--size", "12"}, {"not-a-uri"}}) {
        auto started = start_view(args, "/dev/null");
        Process& view = *started;
        const auto status = view.wait_exit(10s);
        ASSERT_TRUE(status.has_value());
        EXPECT_EQ(WEXITSTATUS(*status), 2) << args[0];
    }
}

}  // namespace
}  // namespace wake::testing
