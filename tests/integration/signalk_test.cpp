// waked's signalk:// source against the real Signal K server (signalk-server 2.23.0 from npm,
// started by tests/interop/signalk/signalk_server.mjs with an NMEA 0183 UDP input): the same
// datagrams go to the server's input and to a second waked's udp:// source, and the two waked
// must track the same fleet (positions within 1 m, headings within 0.1°, the same names and
// sizes), for wake-bridge-sim's harbour and for real devices' logs in ../shared/corpora; the
// server restarted under it; a server that wants an access token; signalks:// against the server
// with TLS on (its own self-signed certificate, trusted or not). All on loopback.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "fleet_watch.hpp"
#include "process.hpp"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using wake::testing::FleetWatch;
using wake::testing::http_get;
using wake::testing::metres_between;
using wake::testing::metric;
using wake::testing::Process;
using Clock = std::chrono::steady_clock;

const std::string waked_bin = WAKED_BIN;
const std::string bridge_sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;
const std::string node_bin = WAKE_NODE;
const std::string peers = WAKE_NPM_PEERS;
const std::string launcher = source_dir + "/tests/interop/signalk/signalk_server.mjs";
const std::string corpora = source_dir + "/../shared/corpora";

fs::path make_dir(const std::string& tag) {
    const fs::path d =
        fs::temp_directory_path() / ("wake-signalk-" + tag + "-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

/// signalk_server.mjs running, and where. Going out of scope it stops the launcher as
/// stop_server does, so that a test ended early by a failed ASSERT leaves no server running (the
/// Process alone would SIGKILL the launcher, which then cannot stop the server below it).
struct Server {
    std::unique_ptr<Process> proc;
    std::uint16_t http = 0;   ///< without --tls
    std::uint16_t https = 0;  ///< with --tls
    std::string ca_file;      ///< with --tls: the server's certificate, to trust
    std::uint16_t udp = 0;
    pid_t server_pid = 0;  ///< the node running signalk-server, below the launcher
    std::string token;

    Server() = default;
    Server(Server&&) noexcept = default;
    Server& operator=(Server&&) noexcept = default;
    ~Server() {
        if (!proc) return;
        proc->signal(SIGTERM);
        (void)proc->wait_exit(20s);
    }
};

Server start_server(const fs::path& dir, std::vector<std::string> args = {}) {
    std::vector<std::string> argv{node_bin, launcher};
    argv.insert(argv.end(), args.begin(), args.end());
    Server s;
    s.proc = std::make_unique<Process>(argv, (dir / "signalk.log").string(),
                                       wake::testing::Read::stdout_lines,
                                       std::vector<std::string>{"WAKE_NPM_PEERS=" + peers});
    const auto line = s.proc->read_line(90s);
    static const std::regex ready{
        R"(^signalk ready (?:http=127\.0\.0\.1:(\d+)|https=127\.0\.0\.1:(\d+) ca=(\S+)) )"
        R"(udp=(\d+) pid=\d+ server_pid=(\d+) self=\S+(?: token=(\S+))?$)"};
    std::smatch m;
    if (line && std::regex_match(*line, m, ready)) {
        if (m[1].matched) s.http = static_cast<std::uint16_t>(std::stoi(m[1]));
        if (m[2].matched) s.https = static_cast<std::uint16_t>(std::stoi(m[2]));
        s.ca_file = m[3];
        s.udp = static_cast<std::uint16_t>(std::stoi(m[4]));
        s.server_pid = static_cast<pid_t>(std::stoi(m[5]));
        s.token = m[6];
    }
    return s;
}

void stop_server(Server& s) {
    s.proc->signal(SIGTERM);
    (void)s.proc->wait_exit(20s);
}

/// A UDP socket that sends each datagram to every one of `ports` on loopback.
class Tee {
public:
    explicit Tee(std::vector<std::uint16_t> ports) : ports_(std::move(ports)) {
        fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    }
    ~Tee() { ::close(fd_); }
    Tee(const Tee&) = delete;
    Tee& operator=(const Tee&) = delete;
    void send(std::string_view datagram) const {
        for (const std::uint16_t p : ports_) {
            sockaddr_in to{};
            to.sin_family = AF_INET;
            to.sin_port = htons(p);
            to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            (void)::sendto(fd_, datagram.data(), datagram.size(), 0,
                           reinterpret_cast<const sockaddr*>(&to), sizeof to);
        }
    }

private:
    std::vector<std::uint16_t> ports_;
    int fd_ = -1;
};

/// wake-bridge-sim's harbour for `seconds`, sent to a socket of this test's and passed on, each
/// datagram at once, to every port of `tee`.
void relay_bridge_sim(const fs::path& dir, const Tee& tee, int seconds) {
    const int in = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(in, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ASSERT_EQ(::getsockname(in, reinterpret_cast<sockaddr*>(&a), &len), 0);
    Process sim{{bridge_sim_bin, "--scenario", source_dir + "/config/scenarios/harbour.toml",
                 "--udp", "127.0.0.1:" + std::to_string(ntohs(a.sin_port)), "--seconds",
                 std::to_string(seconds), "--static-interval", "2"},
                (dir / "bridge-sim.out").string(),
                wake::testing::Read::stderr_lines};
    char buf[65536];
    for (;;) {
        pollfd p{in, POLLIN, 0};
        if (::poll(&p, 1, 200) <= 0) {
            if (sim.wait_exit(5ms)) break;
            continue;
        }
        const ssize_t n = ::recv(in, buf, sizeof buf, 0);
        if (n > 0) tee.send({buf, static_cast<std::size_t>(n)});
    }
    ::close(in);
}

/// The lines of a device log (comments and blank lines left out), each sent as a datagram to
/// every port of `tee`, `gap` apart.
void relay_log(const std::string& file, const Tee& tee, std::chrono::microseconds gap) {
    std::ifstream in{file};
    ASSERT_TRUE(in) << file;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        tee.send(line + "\r\n");
        std::this_thread::sleep_for(gap);
    }
}

/// Waits until the source's line count has not moved for `quiet` (the server has passed on what
/// it had), within `timeout`.
bool settled(std::uint16_t metrics_port, std::chrono::milliseconds quiet,
             std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    double last = -1.0;
    auto since = Clock::now();
    while (Clock::now() < deadline) {
        const std::string body = http_get(metrics_port, "/metrics");
        const double lines = metric(body, "wake_lines_total{");
        if (lines != last) {
            last = lines;
            since = Clock::now();
        } else if (Clock::now() - since >= quiet && lines > 0 &&
                   metric(body, "wake_source_queue_depth{") == 0.0) {
            return true;
        }
    }
    return false;
}

double angle_between(double a, double b) {
    const double d = std::fmod(std::fabs(a - b), 360.0);
    return d > 180.0 ? 360.0 - d : d;
}

/// The latest FleetState of each, read one right after the other.
std::pair<wake::v1::FleetState, wake::v1::FleetState> latest(FleetWatch& a, FleetWatch& b) {
    a.drain();
    b.drain();
    const auto fa = a.until([](const wake::v1::FleetState&) { return true; }, 2s);
    const auto fb = b.until([](const wake::v1::FleetState&) { return true; }, 2s);
    EXPECT_TRUE(fa && fb);
    return {fa.value_or(wake::v1::FleetState{}), fb.value_or(wake::v1::FleetState{})};
}

/// Every vessel `direct` tracks is tracked through Signal K the same: key, name, size, and
/// (where it has one) position and heading; not the own ship's name, which a Signal K server
/// takes from its own settings and NMEA 0183 does not carry.
void expect_same_fleet(const wake::v1::FleetState& signalk, const wake::v1::FleetState& direct,
                       std::size_t at_least) {
    EXPECT_GE(direct.vessels_size(), static_cast<int>(at_least));
    for (const auto& d : direct.vessels()) {
        SCOPED_TRACE("vessel " + d.key() + " " + d.name());
        const auto* s = wake::testing::find(signalk, d.key());
        ASSERT_NE(s, nullptr) << "not tracked through Signal K";
        if (d.key() != "own") {
            EXPECT_EQ(s->name(), d.name());
        }
        EXPECT_EQ(s->mmsi(), d.mmsi());
        EXPECT_DOUBLE_EQ(s->length_m(), d.length_m());
        EXPECT_DOUBLE_EQ(s->beam_m(), d.beam_m());
        EXPECT_EQ(s->has_lat_deg(), d.has_lat_deg());
        if (d.has_lat_deg() && s->has_lat_deg()) {
            EXPECT_LT(metres_between(s->lat_deg(), s->lon_deg(), d.lat_deg(), d.lon_deg()), 1.0);
        }
        EXPECT_EQ(s->has_heading_deg(), d.has_heading_deg());
        if (d.has_heading_deg() && s->has_heading_deg()) {
            EXPECT_LT(angle_between(s->heading_deg(), d.heading_deg()), 0.1);
        }
        if (d.has_speed_kn() && s->has_speed_kn()) {
            EXPECT_NEAR(s->speed_kn(), d.speed_kn(), 0.05);
        }
    }
}

const std::string config = "log_interval_s = 0.5\n[origin]\nlat = 51.95\nlon = 4.05\n";

/// waked on a signalk:// source (signalks:// with `tls`) with `table` as its keys.
wake::testing::WakedProcess start_signalk_waked(std::uint16_t http, const std::string& table = {},
                                                const std::string& origin = config,
                                                bool tls = false) {
    const std::string uri =
        std::string{tls ? "signalks" : "signalk"} + "://127.0.0.1:" + std::to_string(http);
    return wake::testing::start_waked_with_config(
        waked_bin, "sources = [\"" + uri + "\"]\n" + origin + "[source.\"" + uri + "\"]\n" + table,
        uri);
}

TEST(SignalKInterop, TracksTheHarbourAsItsDatagramsDo) {
    const fs::path dir = make_dir("harbour");
    Server server = start_server(dir);
    ASSERT_NE(server.http, 0) << "signalk_server.mjs did not start; see " << dir / "signalk.log";
    auto via = start_signalk_waked(server.http);
    ASSERT_NE(via.stream_port, 0);
    auto direct = wake::testing::start_waked_with_config(waked_bin, config);
    ASSERT_NE(direct.source_port, 0);
    FleetWatch a{via.stream_port};
    FleetWatch b{direct.stream_port};
    const Tee tee{{server.udp, direct.source_port}};
    relay_bridge_sim(dir, tee, 6);
    ASSERT_TRUE(settled(via.metrics_port, 500ms, 10s));
    const auto [signalk, udp] = latest(a, b);
    // The own ship and the two AIS targets, with their static reports' names and sizes.
    expect_same_fleet(signalk, udp, 3);
    const std::string label = "{source=\"signalk://127.0.0.1:" + std::to_string(server.http) + "\"";
    const std::string body = http_get(via.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_source_up" + label + "}"), 1.0);
    EXPECT_GT(metric(body, "wake_sentences_total" + label + ",sentence=\"delta\"}"), 100.0);
    EXPECT_EQ(wake::testing::metric_sum(body, "wake_rejects_total" + label), 0.0);
    stop_server(server);
    fs::remove_all(dir);
}

TEST(SignalKInterop, TracksRealDevicesLogsAsTheirDatagramsDo) {
    // A Saab R4 AIS transponder with its GNSS (its own ship's !AIVDO as MMSI 244121341, which
    // the server is told is its self), and a live AIS receiver's static reports.
    const fs::path dir = make_dir("logs");
    Server server = start_server(dir, {"--mmsi", "244121341"});
    ASSERT_NE(server.http, 0) << "see " << dir / "signalk.log";
    const std::string origin = "log_interval_s = 0.5\n[origin]\nlat = 50.21\nlon = -8.11\n";
    auto via = start_signalk_waked(server.http, {}, origin);
    ASSERT_NE(via.stream_port, 0);
    auto direct = wake::testing::start_waked_with_config(waked_bin, origin);
    ASSERT_NE(direct.source_port, 0);
    FleetWatch a{via.stream_port};
    FleetWatch b{direct.stream_port};
    const Tee tee{{server.udp, direct.source_port}};
    relay_log(corpora + "/gpsd-daemon/saab-r4.log", tee, 2ms);
    relay_log(corpora + "/gpsd-daemon/ais-raw-messages.log", tee, 2ms);
    ASSERT_TRUE(settled(via.metrics_port, 800ms, 15s));
    const auto [signalk, udp] = latest(a, b);
    expect_same_fleet(signalk, udp, 5);
    stop_server(server);
    fs::remove_all(dir);
}

TEST(SignalKFaults, SurvivesTheServerRestarting) {
    const fs::path dir = make_dir("restart");
    Server server = start_server(dir);
    ASSERT_NE(server.http, 0);
    const std::uint16_t http = server.http;
    const std::uint16_t udp = server.udp;
    auto w = start_signalk_waked(http, "reconnect_first_ms = 100\nreconnect_max_ms = 500\n");
    ASSERT_NE(w.stream_port, 0);
    const std::string uri = "signalk://127.0.0.1:" + std::to_string(http);
    const auto state = [&](const std::string& s) {
        return metric(http_get(w.metrics_port, "/metrics"),
                      "wake_source_state{source=\"" + uri + "\",state=\"" + s + "\"");
    };
    FleetWatch watch{w.stream_port};
    const Tee tee{{udp}};
    relay_log(corpora + "/gpsd-daemon/saab-r4.log", tee, 1ms);
    ASSERT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "own");
            return v != nullptr && v->has_lat_deg();
        },
        15s));
    EXPECT_EQ(state("live"), 1.0);

    stop_server(server);
    const auto deadline = Clock::now() + 10s;
    while (Clock::now() < deadline && state("reconnecting") != 1.0) {
    }
    EXPECT_EQ(state("reconnecting"), 1.0) << "the source did not notice the server go";
    // waked still serves its stream meanwhile.
    EXPECT_TRUE(watch.until([](const wake::v1::FleetState&) { return true; }, 2s));

    // The same ports again: the source finds it on its own.
    Server again = start_server(dir, {"--http-port", std::to_string(http), "--udp-port",
                                      std::to_string(udp), "--mmsi", "244660001"});
    ASSERT_EQ(again.http, http) << "see " << dir / "signalk.log";
    const auto back = Clock::now() + 15s;
    while (Clock::now() < back && state("live") != 1.0) {
    }
    EXPECT_EQ(state("live"), 1.0);
    const std::string body = http_get(w.metrics_port, "/metrics");
    EXPECT_GE(metric(body, "wake_source_reconnects_total{source=\"" + uri + "\"}"), 1.0);
    // What the restarted server hears is tracked: a target only this log has.
    relay_log(corpora + "/gpsd-daemon/ais-raw-messages.log", tee, 1ms);
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            for (const auto& v : f.vessels()) {
                if (v.key() != "own" && !v.name().empty()) return true;
            }
            return false;
        },
        15s));
    stop_server(again);
    fs::remove_all(dir);
}

TEST(SignalKFaults, AServerThatStopsAnsweringIsGivenUpAndFoundAgain) {
    // A server whose machine hangs keeps its socket open and says nothing: the source pings it
    // after keepalive_ms of silence and gives up after as long again.
    const fs::path dir = make_dir("silent");
    Server server = start_server(dir);
    ASSERT_NE(server.http, 0);
    ASSERT_GT(server.server_pid, 0);
    auto w = start_signalk_waked(
        server.http, "keepalive_ms = 300\nreconnect_first_ms = 100\nreconnect_max_ms = 200\n");
    ASSERT_NE(w.stream_port, 0);
    const std::string label = "{source=\"signalk://127.0.0.1:" + std::to_string(server.http) + "\"";
    const auto body = [&] { return http_get(w.metrics_port, "/metrics"); };
    auto deadline = Clock::now() + 15s;
    while (Clock::now() < deadline && metric(body(), "wake_source_up" + label + "}") != 1.0) {
    }
    ASSERT_EQ(metric(body(), "wake_source_up" + label + "}"), 1.0);
    // Quiet for longer than a keep-alive: a ping answered keeps it live.
    std::this_thread::sleep_for(1s);  // the silence under test, not a wait for an event
    EXPECT_EQ(metric(body(), "wake_source_up" + label + "}"), 1.0);
    ::kill(server.server_pid, SIGSTOP);
    deadline = Clock::now() + 10s;
    bool given_up = false;
    while (Clock::now() < deadline && !given_up) {
        given_up = body().find(
                       "state=\"reconnecting\",reason=\"nothing from the server for "
                       "0.6 s\"} 1") != std::string::npos;
    }
    EXPECT_TRUE(given_up) << body();
    ::kill(server.server_pid, SIGCONT);
    deadline = Clock::now() + 15s;
    while (Clock::now() < deadline && metric(body(), "wake_source_up" + label + "}") != 1.0) {
    }
    EXPECT_EQ(metric(body(), "wake_source_up" + label + "}"), 1.0);
    EXPECT_GE(metric(body(), "wake_source_reconnects_total" + label + "}"), 1.0);
    stop_server(server);
    fs::remove_all(dir);
}

TEST(SignalKSecurity, AServerThatWantsATokenGetsTheConfiguredOne) {
    const fs::path dir = make_dir("token");
    Server server = start_server(dir, {"--token-required"});
    ASSERT_NE(server.http, 0);
    ASSERT_FALSE(server.token.empty());
    const std::string uri = "signalk://127.0.0.1:" + std::to_string(server.http);
    // Without it: refused, and the reason says so.
    {
        auto w = start_signalk_waked(server.http, "reconnect_first_ms = 100\n");
        ASSERT_NE(w.stream_port, 0);
        const auto deadline = Clock::now() + 10s;
        bool refused = false;
        while (Clock::now() < deadline && !refused) {
            const std::string body = http_get(w.metrics_port, "/metrics");
            refused = body.find("state=\"reconnecting\",reason=\"GET http://127.0.0.1:" +
                                std::to_string(server.http) + "/signalk/v1/api/: HTTP 401\"} 1") !=
                      std::string::npos;
        }
        EXPECT_TRUE(refused);
    }
    // With it, from a file as a deployment keeps it.
    const fs::path token_file = dir / "token";
    std::ofstream{token_file} << server.token << '\n';
    auto w = start_signalk_waked(server.http, "token_file = \"" + token_file.string() + "\"\n");
    ASSERT_NE(w.stream_port, 0);
    const Tee tee{{server.udp}};
    FleetWatch watch{w.stream_port};
    relay_log(corpora + "/gpsd-daemon/saab-r4.log", tee, 1ms);
    EXPECT_TRUE(watch.until(
        [](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, "own");
            return v != nullptr && v->has_lat_deg();
        },
        15s));
    EXPECT_EQ(
        metric(http_get(w.metrics_port, "/metrics"), "wake_source_up{source=\"" + uri + "\"}"),
        1.0);
    stop_server(server);
    fs::remove_all(dir);
}

/// The reason of the source's state once it is `state` and its reason is no longer the first
/// attempt's "connecting", within `timeout`; empty if it did not get there.
std::string state_reason(std::uint16_t metrics_port, const std::string& uri,
                         const std::string& state, std::chrono::milliseconds timeout) {
    const std::string prefix =
        "wake_source_state{source=\"" + uri + "\",state=\"" + state + "\",reason=\"";
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
        std::istringstream body{http_get(metrics_port, "/metrics")};
        std::string line;
        while (std::getline(body, line)) {
            if (line.rfind(prefix, 0) != 0 || !line.ends_with("\"} 1")) continue;
            std::string reason = line.substr(prefix.size(), line.size() - prefix.size() - 4);
            if (reason != "connecting") return reason;
        }
    }
    return {};
}

/// Whether `watch` sees the own ship with a position within `timeout`.
bool tracks_own_ship(FleetWatch& watch, std::chrono::milliseconds timeout) {
    return watch
        .until(
            [](const wake::v1::FleetState& f) {
                const auto* v = wake::testing::find(f, "own");
                return v != nullptr && v->has_lat_deg();
            },
            timeout)
        .has_value();
}

/// A self-signed certificate of the same names as the server's, from a key of its own: a CA
/// that did not sign the server's certificate.
fs::path another_ca(const fs::path& dir) {
    // Process spawns a path, not a name to look up.
    fs::path bin;
    std::istringstream path{std::getenv("PATH") != nullptr ? std::getenv("PATH") : "/usr/bin"};
    for (std::string d; bin.empty() && std::getline(path, d, ':');) {
        if (!d.empty() && ::access((fs::path{d} / "openssl").c_str(), X_OK) == 0) {
            bin = fs::path{d} / "openssl";
        }
    }
    if (bin.empty()) return {};
    const fs::path cert = dir / "other-ca.pem";
    Process openssl{
        {bin.string(), "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2", "-subj",
         "/CN=wake-test", "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost", "-keyout",
         (dir / "other-ca-key.pem").string(), "-out", cert.string()},
        (dir / "openssl.log").string()};
    const auto status = openssl.wait_exit(30s);
    return status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0 ? cert : fs::path{};
}

TEST(SignalKTls, TracksThroughTlsWithTheServersCertificate) {
    // signalks:// with the server's certificate as ca_file and tls_verify on (its default): the
    // GETs over HTTPS, the stream over the wss:// URL the endpoints document names, and the
    // same own ship as a udp:// waked fed the same datagrams.
    const fs::path dir = make_dir("tls");
    Server server = start_server(dir, {"--tls", "--mmsi", "244121341"});
    ASSERT_NE(server.https, 0) << "see " << dir / "signalk.log";
    ASSERT_EQ(server.http, 0);
    ASSERT_TRUE(fs::exists(server.ca_file)) << server.ca_file;
    const std::string uri = "signalks://127.0.0.1:" + std::to_string(server.https);
    const std::string origin = "log_interval_s = 0.5\n[origin]\nlat = 50.21\nlon = -8.11\n";
    auto via =
        start_signalk_waked(server.https, "ca_file = \"" + server.ca_file + "\"\n", origin, true);
    ASSERT_NE(via.stream_port, 0);
    auto direct = wake::testing::start_waked_with_config(waked_bin, origin);
    ASSERT_NE(direct.source_port, 0);
    FleetWatch a{via.stream_port};
    FleetWatch b{direct.stream_port};
    const auto deadline = Clock::now() + 15s;
    while (Clock::now() < deadline && metric(http_get(via.metrics_port, "/metrics"),
                                             "wake_source_up{source=\"" + uri + "\"}") != 1.0) {
    }
    ASSERT_EQ(
        metric(http_get(via.metrics_port, "/metrics"), "wake_source_up{source=\"" + uri + "\"}"),
        1.0)
        << "not live: " << state_reason(via.metrics_port, uri, "reconnecting", 0ms);
    const Tee tee{{server.udp, direct.source_port}};
    relay_log(corpora + "/gpsd-daemon/saab-r4.log", tee, 2ms);
    ASSERT_TRUE(settled(via.metrics_port, 800ms, 15s));
    EXPECT_TRUE(tracks_own_ship(a, 2s));
    const auto [signalk, udp] = latest(a, b);
    expect_same_fleet(signalk, udp, 1);
    const std::string label = "{source=\"" + uri + "\"";
    const std::string body = http_get(via.metrics_port, "/metrics");
    EXPECT_EQ(metric(body, "wake_source_up" + label + "}"), 1.0);
    EXPECT_EQ(metric(body, "wake_source_state" + label + ",state=\"live\""), 1.0);
    EXPECT_GT(metric(body, "wake_sentences_total" + label + ",sentence=\"delta\"}"), 10.0);
    EXPECT_EQ(wake::testing::metric_sum(body, "wake_rejects_total" + label), 0.0);
    EXPECT_EQ(metric(body, "wake_source_reconnects_total" + label + "}"), 0.0);
    stop_server(server);
    fs::remove_all(dir);
}

TEST(SignalKTls, ACertificateNotTrustedIsRefused) {
    // The server's self-signed certificate, trusted by neither the system's CAs nor a ca_file of
    // another key: no connection, a reason that names the certificate, nothing tracked.
    const fs::path dir = make_dir("tls-untrusted");
    Server server = start_server(dir, {"--tls"});
    ASSERT_NE(server.https, 0) << "see " << dir / "signalk.log";
    const fs::path other = another_ca(dir);
    ASSERT_FALSE(other.empty()) << "see " << dir / "openssl.log";
    const std::string uri = "signalks://127.0.0.1:" + std::to_string(server.https);
    const std::string retry = "reconnect_first_ms = 100\nreconnect_max_ms = 300\n";
    auto none = start_signalk_waked(server.https, retry, config, true);
    auto wrong = start_signalk_waked(server.https, retry + "ca_file = \"" + other.string() + "\"\n",
                                     config, true);
    ASSERT_NE(none.stream_port, 0);
    ASSERT_NE(wrong.stream_port, 0);
    FleetWatch watch_none{none.stream_port};
    FleetWatch watch_wrong{wrong.stream_port};
    const Tee tee{{server.udp}};
    relay_log(corpora + "/gpsd-daemon/saab-r4.log", tee, 1ms);
    for (auto* w : {&none, &wrong}) {
        SCOPED_TRACE(w == &none ? "without ca_file" : "with another CA as ca_file");
        const std::string reason = state_reason(w->metrics_port, uri, "reconnecting", 10s);
        EXPECT_TRUE(reason.starts_with("GET https://127.0.0.1:" + std::to_string(server.https) +
                                       "/signalk: "))
            << reason;
        EXPECT_NE(reason.find("certificate"), std::string::npos) << reason;
        const std::string label = "{source=\"" + uri + "\"";
        const std::string body = http_get(w->metrics_port, "/metrics");
        EXPECT_EQ(metric(body, "wake_source_up" + label + "}"), 0.0);
        EXPECT_EQ(metric(body, "wake_lines_total" + label + "}"), 0.0);
    }
    EXPECT_FALSE(tracks_own_ship(watch_none, 1s));
    EXPECT_FALSE(tracks_own_ship(watch_wrong, 1s));
    stop_server(server);
    fs::remove_all(dir);
}

TEST(SignalKTls, ACertificateForAnotherNameIsRefusedUnlessTlsVerifyIsOff) {
    // A certificate trusted (ca_file) but naming another host: refused by the host-name check.
    // tls_verify = false, which exists for a test's own self-signed server like this one, checks
    // neither the certificate nor its name, and the source connects (HTTPS and wss://).
    const fs::path dir = make_dir("tls-name");
    Server server = start_server(dir, {"--tls", "--tls-names", "DNS:elsewhere.invalid"});
    ASSERT_NE(server.https, 0) << "see " << dir / "signalk.log";
    const std::string uri = "signalks://127.0.0.1:" + std::to_string(server.https);
    const std::string label = "{source=\"" + uri + "\"";
    auto named = start_signalk_waked(
        server.https, "reconnect_first_ms = 100\nca_file = \"" + server.ca_file + "\"\n", config,
        true);
    auto unchecked = start_signalk_waked(server.https, "tls_verify = false\n", config, true);
    ASSERT_NE(named.stream_port, 0);
    ASSERT_NE(unchecked.stream_port, 0);
    FleetWatch watch_named{named.stream_port};
    FleetWatch watch_unchecked{unchecked.stream_port};
    const auto deadline = Clock::now() + 15s;
    while (Clock::now() < deadline && metric(http_get(unchecked.metrics_port, "/metrics"),
                                             "wake_source_up" + label + "}") != 1.0) {
    }
    ASSERT_EQ(metric(http_get(unchecked.metrics_port, "/metrics"), "wake_source_up" + label + "}"),
              1.0)
        << "tls_verify = false: not live: "
        << state_reason(unchecked.metrics_port, uri, "reconnecting", 0ms);
    const Tee tee{{server.udp}};
    relay_log(corpora + "/gpsd-daemon/saab-r4.log", tee, 1ms);
    EXPECT_TRUE(tracks_own_ship(watch_unchecked, 15s));
    EXPECT_EQ(wake::testing::metric_sum(http_get(unchecked.metrics_port, "/metrics"),
                                        "wake_rejects_total" + label),
              0.0);

    const std::string reason = state_reason(named.metrics_port, uri, "reconnecting", 10s);
    EXPECT_TRUE(
        reason.starts_with("GET https://127.0.0.1:" + std::to_string(server.https) + "/signalk: "))
        << reason;
    EXPECT_NE(reason.find("certificate"), std::string::npos) << reason;
    EXPECT_EQ(metric(http_get(named.metrics_port, "/metrics"), "wake_source_up" + label + "}"),
              0.0);
    EXPECT_FALSE(tracks_own_ship(watch_named, 1s));
    stop_server(server);
    fs::remove_all(dir);
}

}  // namespace
