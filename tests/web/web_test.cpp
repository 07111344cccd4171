// The web port (src/web/web_output.hpp) against a real waked: the page and nothing outside its
// assets, Host and Origin refusals, the births stream over WebSocket byte for byte as the
// stream port sends it, the JSON API, fifty WebSocket clients and a stalled one beside the
// tick, and garbage on the socket counted and survived.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"
#include "stream/stream_client.hpp"
#include "stream/wire.hpp"
#include "wake/v1/stream.pb.h"
#include "waked_harness.hpp"
#include "ws_client.hpp"
#include "ws_messages.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using nlohmann::json;
using wake::testing::Process;
using wake::testing::WakedProcess;
using wake::testing::WsClient;

const std::string waked_bin = WAKED_BIN;
const std::string sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;

const std::string origin = "\n[origin]\nlat = 51.95\nlon = 4.05\n";

// waked with a web port on an ephemeral loopback port; `top` and `table` go into its file.
WakedProcess start_web(const std::string& top, const std::string& table) {
    const std::string config = "log_interval_s = 0.5\n" + top +
                               "outputs = [\"http://127.0.0.1:0\"]\n" + origin +
                               "\n[output.\"http://127.0.0.1:0\"]\n" + table + "\n";
    return wake::testing::start_waked_in(wake::testing::make_waked_dir(), waked_bin, config,
                                         {"udp://127.0.0.1:0"});
}

struct Web {
    explicit Web(const std::string& top = {}, const std::string& table = {})
        : w(start_web(top, table)) {
        std::smatch m;
        const std::regex web{R"(http://127\.0\.0\.1:(\d+))"};
        if (std::regex_search(w.outputs, m, web))
            port = static_cast<std::uint16_t>(std::stoi(m[1]));
        if (port == 0) {
            std::ifstream log{w.dir / "stderr.log"};
            ADD_FAILURE() << "waked did not start with a web port: "
                          << std::string{std::istreambuf_iterator<char>{log}, {}};
        }
    }
    WakedProcess w;
    std::uint16_t port = 0;
};

// wake-bridge-sim playing the harbour scenario in real time as UDP to `port`.
std::unique_ptr<Process> start_sim(std::uint16_t port) {
    auto p = std::make_unique<Process>(
        std::vector<std::string>{sim_bin, "--scenario",
                                 source_dir + "/config/scenarios/harbour.toml", "--udp",
                                 "127.0.0.1:" + std::to_string(port)},
        "/dev/null", wake::testing::Read::stderr_lines);
    const auto line = p->read_line(10s);
    EXPECT_TRUE(line && line->starts_with("wake-bridge-sim sending to")) << line.value_or("none");
    return p;
}

struct Reply {
    int status = 0;
    std::map<std::string, std::string> headers;  // names lower-cased
    std::string body;
};

// One request on a connection of its own, raw (so that tests choose every header), read to
// the end (the port answers one request a connection).
Reply request(std::uint16_t port, const std::string& text) {
    Reply r;
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        return r;
    }
    timeval tv{5, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    (void)::send(fd, text.data(), text.size(), MSG_NOSIGNAL);
    std::string all;
    char buf[65536];
    for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;)
        all.append(buf, static_cast<std::size_t>(n));
    ::close(fd);
    const std::size_t end = all.find("\r\n\r\n");
    if (all.rfind("HTTP/1.1 ", 0) != 0 || end == std::string::npos) return r;
    r.status = std::stoi(all.substr(9, 3));
    std::size_t at = all.find("\r\n") + 2;
    while (at < end) {
        const std::size_t eol = all.find("\r\n", at);
        const std::string line = all.substr(at, eol - at);
        const std::size_t colon = line.find(':');
        std::string name = line.substr(0, colon);
        for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        r.headers[name] = line.substr(line.find_first_not_of(' ', colon + 1));
        at = eol + 2;
    }
    r.body = all.substr(end + 4);
    return r;
}

Reply get(std::uint16_t port, const std::string& path, const std::string& extra = {}) {
    return request(port, "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                             "\r\n" + extra + "\r\n");
}

WsClient::Options ws_options(std::string origin_header = {}, std::string host = {},
                             std::string path = "/stream") {
    WsClient::Options o;
    o.path = std::move(path);
    o.host = std::move(host);
    o.origin = std::move(origin_header);
    return o;
}

// A births subscription at the DDS output's and wake-view's quantum.
std::string births_subscribe() {
    wake::v1::ClientMessage m;
    wake::v1::Subscribe& s = *m.mutable_subscribe();
    s.set_mode(wake::v1::MODE_BIRTHS);
    s.set_encoding(wake::v1::ENCODING_INT16);
    s.set_resolution_m(0.05F);
    s.set_include_particles(true);
    return wake::stream::serialize_delimited(m);
}

// A WebSocket births client: each message's delimited ServerMessages, serialized again (so
// that they compare as bytes with the TCP port's).
struct WsBirths {
    explicit WsBirths(std::uint16_t port) {
        int status = 0;
        ws = WsClient::connect(port, {}, 5s, status);
        EXPECT_TRUE(ws) << "handshake status " << status;
        if (ws) {
            EXPECT_TRUE(ws->send(births_subscribe()));
        }
    }
    // The next ServerMessage; false if none came in `timeout`.
    bool read(wake::v1::ServerMessage& out, Clock::duration timeout) {
        const auto until = Clock::now() + timeout;
        while (pending.empty()) {
            if (!ws) return false;
            const auto payload = ws->receive(std::max(
                0ms, std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now())));
            if (!payload) return false;
            ++messages;
            // A message ends where its last delimited message does: nothing left over.
            EXPECT_TRUE(wake::testing::delimited_bodies(*payload, pending));
        }
        const bool parsed = out.ParseFromString(pending.front());
        pending.erase(pending.begin());
        return parsed;
    }
    std::unique_ptr<WsClient> ws;
    std::vector<std::string> pending;
    std::uint64_t messages = 0;
};

TEST(Web, ServesThePageAndNothingOutsideItsAssets) {
    Web web;
    ASSERT_NE(web.port, 0);
    Reply page = get(web.port, "/");
    ASSERT_EQ(page.status, 200);
    EXPECT_EQ(page.headers["content-type"], "text/html; charset=utf-8");
    EXPECT_NE(page.headers["content-security-policy"].find("default-src 'self'"),
              std::string::npos);
    // The page names its script and style, and both are served.
    std::smatch m;
    const std::regex script{R"re(src="/?(assets/[^"]+\.js)")re"};
    ASSERT_TRUE(std::regex_search(page.body, m, script)) << page.body;
    Reply js = get(web.port, "/" + m[1].str());
    EXPECT_EQ(js.status, 200);
    EXPECT_EQ(js.headers["content-type"], "text/javascript; charset=utf-8");
    EXPECT_GT(js.body.size(), 1000U);
    // A view in the query is the same page.
    EXPECT_EQ(get(web.port, "/?camera=follow:244789000").body, page.body);
    // Nothing else: not a file beside them, not the file system, not another method.
    for (const char* path : {"/assets/", "/assets/nope.js", "/../../etc/passwd", "/index.html/",
                             "/%2e%2e/etc/passwd", "/api", "/api/nope", "/stream"}) {
        EXPECT_EQ(get(web.port, path).status, 404) << path;
    }
    Reply post = request(web.port,
                         "POST / HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                         "Content-Length: 0\r\n\r\n");
    EXPECT_EQ(post.status, 405);
    EXPECT_EQ(post.headers["allow"], "GET, HEAD");
    Reply head = request(web.port, "HEAD / HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n");
    EXPECT_EQ(head.status, 200);
    EXPECT_TRUE(head.body.empty());
    const std::string metrics = wake::testing::http_get(web.w.metrics_port, "/metrics");
    EXPECT_GE(wake::testing::metric(metrics, "wake_web_requests_total{status=\"404\"}"), 8.0);
    EXPECT_GE(wake::testing::metric(metrics, "wake_web_requests_total{status=\"405\"}"), 1.0);
}

TEST(Web, RefusesForeignOriginsAndHostNames) {
    Web web{"",
            "allowed_origins = [\"http://instructor.example:8080\"]\n"
            "allowed_hosts = [\"bridge.example\"]\n"};
    ASSERT_NE(web.port, 0);
    const std::string port = std::to_string(web.port);
    int status = 0;
    // A page of another site may not open the stream nor read the API.
    EXPECT_FALSE(WsClient::connect(web.port, ws_options("http://evil.example"), 5s, status));
    EXPECT_EQ(status, 403);
    EXPECT_EQ(get(web.port, "/api/fleet", "Origin: http://evil.example\r\n").status, 403);
    // Its own page may, and so may an allowed origin, and a client with no Origin (a script).
    EXPECT_TRUE(WsClient::connect(web.port, ws_options("http://127.0.0.1:" + port), 5s, status));
    // The same page behind a proxy that adds TLS.
    EXPECT_TRUE(WsClient::connect(web.port, ws_options("https://127.0.0.1:" + port), 5s, status));
    EXPECT_TRUE(
        WsClient::connect(web.port, ws_options("http://instructor.example:8080"), 5s, status));
    EXPECT_TRUE(WsClient::connect(web.port, {}, 5s, status));
    // A name that is not the host's (DNS rebinding: the attacker's name, pointed at loopback)
    // is refused whatever the Origin, page and API alike; an allowed name is served.
    EXPECT_FALSE(WsClient::connect(
        web.port, ws_options("http://rebind.example:" + port, "rebind.example"), 5s, status));
    EXPECT_EQ(status, 421);
    EXPECT_EQ(
        request(web.port, "GET /api/sources HTTP/1.1\r\nHost: rebind.example:" + port + "\r\n\r\n")
            .status,
        421);
    EXPECT_EQ(
        request(web.port, "GET / HTTP/1.1\r\nHost: bridge.example:" + port + "\r\n\r\n").status,
        200);
    EXPECT_TRUE(WsClient::connect(
        web.port, ws_options("http://bridge.example:" + port, "bridge.example"), 5s, status));
    // Another path is no stream.
    EXPECT_FALSE(WsClient::connect(web.port, ws_options({}, {}, "/other"), 5s, status));
    EXPECT_EQ(status, 404);
    const std::string metrics = wake::testing::http_get(web.w.metrics_port, "/metrics");
    EXPECT_GE(wake::testing::metric(metrics, "wake_web_requests_total{status=\"403\"}"), 2.0);
    EXPECT_GE(wake::testing::metric(metrics, "wake_web_requests_total{status=\"421\"}"), 2.0);
}

TEST(Web, TheWebSocketCarriesTheBirthsStreamTheTcpPortSends) {
    Web web;
    ASSERT_NE(web.port, 0);
    const auto sim = start_sim(web.w.source_port);
    WsBirths ws{web.port};
    asio::io_context io;
    wake::stream::StreamClient tcp{io};
    ASSERT_FALSE(tcp.connect(
        asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), web.w.stream_port}, 5s));
    wake::v1::Subscribe s;
    s.set_mode(wake::v1::MODE_BIRTHS);
    s.set_encoding(wake::v1::ENCODING_INT16);
    s.set_resolution_m(0.05F);
    s.set_include_particles(true);
    ASSERT_FALSE(tcp.subscribe(s, 5s));
    // Each side's births frames by tick (live sets aside: each client gets its own when it
    // joins), and their FleetStates.
    std::map<std::uint64_t, std::string> ws_births, tcp_births, ws_fleet, tcp_fleet;
    std::uint64_t ws_last = 0, ws_gaps = 0, vessels = 0;
    const auto until = Clock::now() + 4s;
    while (Clock::now() < until) {
        wake::v1::ServerMessage m;
        if (ws.read(m, 1s)) {
            if (m.has_fleet()) {
                ws_fleet[m.fleet().tick()] = m.fleet().SerializeAsString();
                vessels = static_cast<std::uint64_t>(m.fleet().vessels_size());
            } else if (m.has_births() && !m.births().live_set()) {
                if (ws_last != 0 && m.births().tick() != ws_last + 1) ++ws_gaps;
                ws_last = m.births().tick();
                ws_births[m.births().tick()] = m.births().SerializeAsString();
            }
        }
        while (tcp.read(m, 0ms) == std::error_code{}) {
            if (m.has_fleet()) tcp_fleet[m.fleet().tick()] = m.fleet().SerializeAsString();
            if (m.has_births() && !m.births().live_set()) {
                tcp_births[m.births().tick()] = m.births().SerializeAsString();
            }
        }
    }
    EXPECT_GE(vessels, 3U);
    EXPECT_EQ(ws_gaps, 0U);
    std::size_t common = 0, births_with_particles = 0;
    for (const auto& [tick, bytes] : ws_births) {
        const auto t = tcp_births.find(tick);
        if (t == tcp_births.end()) continue;
        ++common;
        EXPECT_EQ(bytes, t->second) << "births of tick " << tick;
        EXPECT_EQ(ws_fleet[tick], tcp_fleet[tick]) << "fleet of tick " << tick;
        wake::v1::BirthsFrame f;
        ASSERT_TRUE(f.ParseFromString(bytes));
        if (f.vessels_size() > 0) ++births_with_particles;
    }
    // Three seconds and more of ticks at 60 Hz, seen alike on both ports.
    EXPECT_GE(common, 150U);
    EXPECT_GE(births_with_particles, 100U);
    // A WebSocket message holds whole messages: a tick's FleetState as soon as it is out, its
    // births when they are made (or both at once for a client that was behind).
    EXPECT_LE(ws.messages, 2 * ws_births.size() + 4);
}

TEST(Web, TheApiGivesTheFleetTheSourcesAndTheMetricsAsJson) {
    Web web;
    ASSERT_NE(web.port, 0);
    const auto sim = start_sim(web.w.source_port);
    // The harbour's vessels, once heard.
    json fleet;
    for (const auto until = Clock::now() + 10s; Clock::now() < until;) {
        Reply r = get(web.port, "/api/fleet");
        ASSERT_EQ(r.status, 200);
        EXPECT_EQ(r.headers["content-type"], "application/json");
        fleet = json::parse(r.body);
        if (fleet["fleet"].contains("vessels") && fleet["fleet"]["vessels"].size() >= 3) break;
    }
    ASSERT_TRUE(fleet["fleet"].contains("vessels")) << fleet.dump();
    EXPECT_GE(fleet["fleet"]["vessels"].size(), 3U);
    bool named = false;
    for (const json& v : fleet["fleet"]["vessels"]) {
        EXPECT_TRUE(v.contains("key"));
        if (v.value("name", "") == "SMIT HUNTER") named = true;
    }
    EXPECT_TRUE(named) << fleet.dump();
    const json sources = json::parse(get(web.port, "/api/sources").body);
    ASSERT_EQ(sources["sources"].size(), 1U) << sources.dump();
    const json& src = sources["sources"][0];
    EXPECT_EQ(src["uri"], "udp://127.0.0.1:" + std::to_string(web.w.source_port));
    EXPECT_EQ(src["up"], true);
    EXPECT_GT(src["metrics"]["wake_source_bytes_total"].get<double>(), 0.0);
    const json metrics = json::parse(get(web.port, "/api/metrics").body);
    // A histogram, its buckets, sum and count under the one family.
    double ticks = 0.0;
    for (const json& f : metrics["families"]) {
        if (f["name"] != "wake_tick_duration_seconds") continue;
        EXPECT_EQ(f["type"], "histogram");
        for (const json& sample : f["samples"]) {
            if (sample["name"] == "wake_tick_duration_seconds_count") ticks = sample["value"];
        }
    }
    EXPECT_GT(ticks, 0.0) << "no ticks counted in /api/metrics";
}

TEST(Web, FiftyWebSocketClientsAndAStalledOneLeaveTheTickAlone) {
    // Fifty tabs on one machine: the per-address cap raised for them.
    Web web{
        "stream_max_clients = 128\nstream_max_clients_per_address = 64\n"
        "stream_max_unsubscribed = 64\n"
        "stream_send_buffer_bytes = 4096\n"};
    ASSERT_NE(web.port, 0);
    const auto sim = start_sim(web.w.source_port);
    std::vector<std::unique_ptr<WsBirths>> clients;
    for (int i = 0; i < 50; ++i) clients.push_back(std::make_unique<WsBirths>(web.port));
    // One more subscribes and never reads.
    WsBirths stalled{web.port};
    const std::string before = wake::testing::http_get(web.w.metrics_port, "/metrics");
    std::vector<std::uint64_t> frames(clients.size(), 0);
    for (const auto until = Clock::now() + 4s; Clock::now() < until;) {
        for (std::size_t i = 0; i < clients.size(); ++i) {
            wake::v1::ServerMessage m;
            while (clients[i]->read(m, 0ms)) frames[i] += m.has_births() ? 1 : 0;
        }
    }
    const std::string after = wake::testing::http_get(web.w.metrics_port, "/metrics");
    for (std::size_t i = 0; i < clients.size(); ++i) EXPECT_GE(frames[i], 100U) << "client " << i;
    EXPECT_EQ(wake::testing::metric(after, "wake_web_clients "), 51.0);
    // The tick kept its pace: no tick skipped for overrunning while they were served.
    const double skipped = wake::testing::metric(after, "wake_ticks_skipped_total") -
                           wake::testing::metric(before, "wake_ticks_skipped_total");
    EXPECT_LE(skipped, 5.0);
    // The stalled client loses ticks (counted), then is closed for stalling, once its socket's
    // buffers are full; nobody else is.
    clients.clear();
    double stalled_closed = 0.0, dropped = 0.0;
    for (const auto until = Clock::now() + 30s; stalled_closed == 0.0 && Clock::now() < until;) {
        const std::string m = wake::testing::http_get(web.w.metrics_port, "/metrics");
        stalled_closed =
            wake::testing::metric(m, "wake_web_disconnects_total{reason=\"write_stalled\"}");
        dropped = wake::testing::metric(m, "wake_web_frames_dropped_total");
        if (stalled_closed == 0.0) std::this_thread::sleep_for(100ms);  // polling a counter
    }
    EXPECT_EQ(stalled_closed, 1.0);
    EXPECT_GT(dropped, 0.0);
    EXPECT_EQ(wake::testing::metric(after, "wake_web_disconnects_total{reason=\"write_stalled\"}"),
              0.0);
}

TEST(Web, GarbageOnTheSocketIsCountedAndSurvived) {
    Web web;
    ASSERT_NE(web.port, 0);
    // Not HTTP at all; a request line of megabytes; a frame of the WebSocket unmasked (a
    // client must mask); a message over the size limit; a Subscribe that is no protobuf.
    EXPECT_EQ(request(web.port, std::string(100, '\x01') + "\r\n\r\n").status, 400);
    Reply huge = request(web.port, "GET /" + std::string(1 << 20, 'a') + " HTTP/1.1\r\n\r\n");
    EXPECT_NE(huge.status, 200);
    int status = 0;
    auto unmasked = WsClient::connect(web.port, {}, 5s, status);
    ASSERT_TRUE(unmasked);
    unmasked->send_raw(std::string{"\x82\x02hi", 4});
    EXPECT_FALSE(unmasked->receive(2s));
    EXPECT_TRUE(unmasked->closed());
    auto oversize = WsClient::connect(web.port, {}, 5s, status);
    ASSERT_TRUE(oversize);
    oversize->send(std::string(200 * 1024, 'x'));
    EXPECT_FALSE(oversize->receive(2s));
    EXPECT_TRUE(oversize->closed());
    auto bad = WsClient::connect(web.port, {}, 5s, status);
    ASSERT_TRUE(bad);
    bad->send(std::string{"\x05\xff\xff\xff\xff\xff", 6});
    EXPECT_FALSE(bad->receive(2s));
    EXPECT_TRUE(bad->closed());
    // Pings by the megabyte, their pongs never read: what waked holds for them stays bounded
    // (it stops reading the socket), and the client is closed once it stops reading at all.
    const auto rss_kb = [&] {
        std::ifstream proc_status{"/proc/" + std::to_string(web.w.proc->pid()) + "/status"};
        std::string line;
        while (std::getline(proc_status, line)) {
            if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6));
        }
        return std::nan("");
    };
    auto pinger = WsClient::connect(web.port, {}, 5s, status);
    ASSERT_TRUE(pinger);
    const double rss_before = rss_kb();
    // A masked ping of 125 bytes (RFC 6455, 5.5.2), a thousand to a write.
    std::string ping{"\x89\xfd\x01\x02\x03\x04", 6};
    ping += std::string(125, 'p');
    std::string pings;
    for (int i = 0; i < 1000; ++i) pings += ping;
    std::size_t sent = 0;
    for (int i = 0; i < 400 && pinger->send_raw_for(pings, 200ms); ++i) sent += pings.size();
    const double rss_after = rss_kb();
    EXPECT_LT(rss_after - rss_before, 8.0 * 1024) << "kB grown after " << sent << " bytes of pings";
    pinger.reset();
    // The daemon goes on: a new client is served the stream.
    const auto sim = start_sim(web.w.source_port);
    WsBirths good{web.port};
    wake::v1::ServerMessage m;
    bool births = false;
    for (const auto until = Clock::now() + 5s; !births && Clock::now() < until;) {
        if (good.read(m, 1s)) births = m.has_births();
    }
    EXPECT_TRUE(births);
    const std::string metrics = wake::testing::http_get(web.w.metrics_port, "/metrics");
    EXPECT_GE(wake::testing::metric(metrics, "wake_web_disconnects_total{reason=\"unparseable\"}"),
              1.0);
}

}  // namespace
