// waked's signalk:// source against a hostile Signal K server (tests/interop/signalk/
// hostile_server.mjs): deltas of the wrong types and shapes, oversized arrays, deep nesting, text
// that is not JSON, invalid UTF-8, a context that is no vessel, a single 100 MiB message, an
// endpoints document that is garbage, a full model that answers 500 or is 50 MiB. Each bad thing
// must be counted by its reason (the counting rules of src/codec/signalk.hpp), the daemon keep
// running and serving, its memory stay bounded, and what it had accepted stay tracked.
//
// The server holds its answers until the test has measured waked's resident memory (--hold),
// so that the growth measured is what the hostile input cost.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/types.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "fleet_watch.hpp"
#include "process.hpp"
#include "waked_harness.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using json = nlohmann::json;
using wake::testing::FleetWatch;
using wake::testing::http_get;
using wake::testing::metres_between;
using wake::testing::metric;
using wake::testing::Process;

const std::string waked_bin = WAKED_BIN;
const std::string source_dir = WAKE_SOURCE_DIR;
const std::string node_bin = WAKE_NODE;
const std::string hostile_server = source_dir + "/tests/interop/signalk/hostile_server.mjs";
const std::string peers = WAKE_NPM_PEERS;

/// The vessel of the hostile server's full model, as waked keys it (its MMSI).
const std::string vessel_key = "244000001";
/// The bound on waked's growth in resident memory while it is attacked.
constexpr double max_growth_bytes = 64.0 * 1024 * 1024;

fs::path make_dir(const std::string& tag) {
    const fs::path d = fs::temp_directory_path() /
                       ("wake-signalk-hostile-" + tag + "-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}

/// The body of an HTTP/1.0 answer (http_get gives it with its status line and headers).
std::string body_of(const std::string& answer) {
    const std::size_t at = answer.find("\r\n\r\n");
    return at == std::string::npos ? std::string{} : answer.substr(at + 4);
}

/// One hostile_server.mjs, held (--hold) until go() and play().
struct Hostile {
    std::unique_ptr<Process> proc;
    std::uint16_t port = 0;
    fs::path log;

    Hostile(const std::string& script, const fs::path& dir)
        : log(dir / ("hostile-" + script + ".log")) {
        proc = std::make_unique<Process>(
            std::vector<std::string>{node_bin, hostile_server, "--script", script, "--hold"},
            log.string(), wake::testing::Read::stdout_lines,
            std::vector<std::string>{"WAKE_NPM_PEERS=" + peers});
        const auto line = proc->read_line(30s);
        static const std::regex ready{
            R"(^signalk-hostile ready http=127\.0\.0\.1:(\d+) pid=(\d+)$)"};
        std::smatch m;
        if (line && std::regex_match(*line, m, ready)) {
            port = static_cast<std::uint16_t>(std::stoi(m[1]));
        }
    }
    Hostile(const Hostile&) = delete;
    Hostile& operator=(const Hostile&) = delete;
    ~Hostile() {
        proc->signal(SIGTERM);
        (void)proc->wait_exit(5s);  // else Process's destructor kills it
    }

    [[nodiscard]] std::string uri() const { return "signalk://127.0.0.1:" + std::to_string(port); }
    [[nodiscard]] std::string label() const { return "source=\"" + uri() + "\""; }
    /// Opens its HTTP answers.
    void go() const { (void)http_get(port, "/hostile/go"); }
    /// Lets each stream connection's script go on past the hello.
    void play() const { (void)http_get(port, "/hostile/play"); }
    [[nodiscard]] json stats() const {
        return json::parse(body_of(http_get(port, "/hostile/stats")), nullptr, false);
    }
};

/// A source's table, with the reconnection quick enough for a test.
std::string source_table(const std::string& uri) {
    return "[source.\"" + uri + "\"]\nreconnect_first_ms = 100\nreconnect_max_ms = 400\n";
}

/// waked reading `servers`, each with source_table's keys.
wake::testing::WakedProcess start_signalk_waked(const std::vector<const Hostile*>& servers) {
    std::string list, tables;
    std::vector<std::string> uris;
    for (const Hostile* h : servers) {
        list += (list.empty() ? "\"" : ", \"") + h->uri() + "\"";
        tables += source_table(h->uri());
        uris.push_back(h->uri());
    }
    // Top-level keys before the tables; a source's table needs it in the file's sources.
    return wake::testing::start_waked_with_sources(waked_bin,
                                                   "log_interval_s = 0.5\nsources = [" + list +
                                                       "]\n\n[origin]\nlat = 51.95\nlon = 4.05\n" +
                                                       tables,
                                                   uris);
}

using wake::testing::Memory;
using wake::testing::memory_of;

std::string mib(double bytes) {
    std::ostringstream s;
    s.precision(1);
    s << std::fixed << bytes / (1024.0 * 1024.0) << " MiB";
    return s.str();
}

/// Records waked's memory before and after as the test's properties (`prefix` before each
/// name), and expects neither what it holds nor its peak to have grown past max_growth_bytes:
/// the peak too, since input buffered whole and freed would pass the first.
void expect_memory_bounded(const std::string& prefix, const Memory& before, const Memory& after,
                           const std::string& peak_note = {}) {
    ::testing::Test::RecordProperty(prefix + "rss_before_bytes", std::to_string(before.rss));
    ::testing::Test::RecordProperty(prefix + "rss_after_bytes", std::to_string(after.rss));
    ::testing::Test::RecordProperty(prefix + "rss_peak_bytes", std::to_string(after.peak));
    EXPECT_LT(after.rss - before.rss, max_growth_bytes);
    EXPECT_LT(after.peak - before.rss, max_growth_bytes) << peak_note;
}

/// A counter that may not be exposed yet (wake_rejects_total shows only reasons seen): 0 then.
double count(const std::string& body, const std::string& match) {
    const double v = metric(body, match);
    return std::isnan(v) ? 0.0 : v;
}
double rejects(const std::string& body, const Hostile& h, const std::string& reason) {
    return count(body, "wake_rejects_total{" + h.label() + ",reason=\"" + reason + "\"}");
}

/// The reason of a source's state when it is `state` ("reconnecting"), or nothing.
std::optional<std::string> state_reason(const std::string& body, const Hostile& h,
                                        const std::string& state) {
    const std::string prefix =
        "wake_source_state{" + h.label() + ",state=\"" + state + "\",reason=\"";
    std::istringstream in{body};
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(prefix, 0) != 0) continue;
        const std::size_t end = line.rfind("\"} ");
        if (end == std::string::npos || end < prefix.size()) continue;
        if (std::stod(line.substr(end + 3)) != 1.0) continue;
        return line.substr(prefix.size(), end - prefix.size());
    }
    return std::nullopt;
}

/// The samples of one source in a /metrics body, for a failure's message.
std::string samples_of(const std::string& body, const Hostile& h) {
    std::istringstream in{body};
    std::string line, out;
    while (std::getline(in, line)) {
        if (line.find(h.label()) != std::string::npos) out += line + "\n";
    }
    return out;
}

std::string metrics_of(const wake::testing::WakedProcess& w) {
    return http_get(w.metrics_port, "/metrics");
}

/// Polls /metrics until `done(body)` or the deadline; the last body read.
std::string wait_metrics(const wake::testing::WakedProcess& w,
                         const std::function<bool(const std::string&)>& done,
                         std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::string body;
    do {
        body = metrics_of(w);
        if (done(body)) break;
        std::this_thread::sleep_for(20ms);  // polling a counter: nothing to wait on
    } while (std::chrono::steady_clock::now() < deadline);
    return body;
}

bool still_running(wake::testing::WakedProcess& w) {
    return !w.proc->wait_exit(0ms).has_value();
}

/// One FleetState of waked's stream with the vessel where `near` says; the vessel, or none.
std::optional<wake::v1::FleetState::Vessel> vessel_where(
    FleetWatch& watch, const std::function<bool(const wake::v1::FleetState::Vessel&)>& near,
    std::chrono::milliseconds timeout) {
    const auto fleet = watch.until(
        [&](const wake::v1::FleetState& f) {
            const auto* v = wake::testing::find(f, vessel_key);
            return v != nullptr && near(*v);
        },
        timeout);
    if (!fleet) return std::nullopt;
    return *wake::testing::find(*fleet, vessel_key);
}

TEST(SignalKHostile, BadDeltasAreCountedAndTheGoodOnesKept) {
    const fs::path dir = make_dir("deltas");
    Hostile h{"deltas", dir};
    ASSERT_NE(h.port, 0) << "hostile_server.mjs did not start; see " << h.log;
    auto w = start_signalk_waked({&h});
    ASSERT_NE(w.stream_port, 0) << "no readiness line; see " << w.dir / "stderr.log";
    w.keep_dir = true;
    const Memory before = memory_of(w.proc->pid());
    h.go();
    FleetWatch watch{w.stream_port};

    // The full model: the vessel, its name and place.
    const auto first = vessel_where(
        watch,
        [](const auto& v) {
            return v.name() == "GOOD" &&
                   metres_between(v.lat_deg(), v.lon_deg(), 51.95, 4.05) < 100;
        },
        10s);
    ASSERT_TRUE(first) << "the full model's vessel was not tracked";
    std::string body = wait_metrics(
        w, [&](const std::string& b) { return count(b, "wake_source_up{" + h.label() + "}") == 1; },
        10s);
    ASSERT_EQ(count(body, "wake_source_up{" + h.label() + "}"), 1.0);
    const Memory live = memory_of(w.proc->pid());

    // The bad sequence, then the last good delta: once the vessel is there, every message
    // before it has been read and counted (one connection reads in order).
    h.play();
    const auto last = vessel_where(
        watch,
        [](const auto& v) { return metres_between(v.lat_deg(), v.lon_deg(), 51.96, 4.06) < 100; },
        30s);
    ASSERT_TRUE(last) << "the last good delta was not tracked; see " << h.log;
    EXPECT_EQ(last->name(), "GOOD") << "the delta of invalid UTF-8 renamed it";
    body = metrics_of(w);
    const Memory after = memory_of(w.proc->pid());

    // The codec's rules (src/codec/signalk.hpp parse_message):
    // - a value that cannot be read is one bad_delta: position-string, heading-object,
    //   missing-value (3); "updates" not an array: one bad_delta for the message (1);
    // - values-100000: the first max_values (256) are read, each {} has no "path" (256), and
    //   the rest are one more for the update (1);
    // - updates-10000: the first max_updates (64) are read, each one observation, and the rest
    //   one bad_delta for the message (1);
    // - nesting-100000 (deeper than max_depth), not-json, utf8-binary (nlohmann refuses the
    //   bytes FF FE in a string): bad_json each (3);
    // - aircraft-context: unsupported_context (1);
    // - latitude-200 and speed-negative are kept as observations with a field dropped.
    EXPECT_EQ(rejects(body, h, "bad_delta"), 3.0 + 1.0 + 256.0 + 1.0 + 1.0) << samples_of(body, h);
    EXPECT_EQ(rejects(body, h, "bad_json"), 3.0);
    EXPECT_EQ(rejects(body, h, "unsupported_context"), 1.0);
    EXPECT_EQ(rejects(body, h, "too_long"), 0.0);
    EXPECT_EQ(count(body, "wake_fields_dropped_total{" + h.label() +
                              ",field=\"position\",reason=\"out_of_range\"}"),
              1.0);
    EXPECT_EQ(count(body, "wake_fields_dropped_total{" + h.label() +
                              ",field=\"sog\",reason=\"out_of_range\"}"),
              1.0);
    // Observations: the model's one; good-first, latitude-200, speed-negative, 64 of
    // updates-10000, good-final. Messages and documents ("datagrams"): the model, the hello and
    // the 14 of the script. Lines: observations and rejects.
    const double observations = 1 + 1 + 1 + 1 + 64 + 1;
    const double all_rejects = 262 + 3 + 1;
    EXPECT_EQ(count(body, "wake_datagrams_total{" + h.label() + "}"), 16.0);
    EXPECT_EQ(count(body, "wake_lines_total{" + h.label() + "}"), observations + all_rejects);
    EXPECT_EQ(wake::testing::metric_sum(body, "wake_sentences_total{" + h.label()), observations);
    EXPECT_EQ(count(body, "wake_source_up{" + h.label() + "}"), 1.0);
    EXPECT_EQ(count(body, "wake_source_reconnects_total{" + h.label() + "}"), 0.0);
    EXPECT_EQ(count(body, "wake_source_thread_exceptions_total{" + h.label() + "}"), 0.0);

    const json stats = h.stats();
    ASSERT_EQ(stats["connections"].size(), 1U) << stats.dump();
    const json& conn = stats["connections"][0];
    EXPECT_TRUE(conn["done"].get<bool>());
    EXPECT_EQ(conn["query"], "?subscribe=none");
    EXPECT_NE(conn["subscription"].get<std::string>().find("\"vessels.*\""), std::string::npos);
    EXPECT_EQ(stats["model_requests"], 1);

    EXPECT_TRUE(still_running(w));
    std::cout << "waked RSS: " << mib(before.rss) << " before, " << mib(live.rss)
              << " with the model, " << mib(after.rss) << " after the bad sequence; peak "
              << mib(after.peak) << "\n";
    expect_memory_bounded("", before, after);
    if (!HasFailure()) {
        w.keep_dir = false;
        fs::remove_all(dir);
    }
}

/// The first stream connection of `script` sends one message of 100 MiB, the later ones good
/// deltas from 51.97 N: waked refuses the message by its header (websocketpp closes the
/// connection with 1009), counts it as too long, and reconnects, without holding the message.
void refuses_100_mib_and_reconnects(const std::string& script) {
    SCOPED_TRACE(script);
    const fs::path dir = make_dir(script);
    Hostile h{script, dir};
    ASSERT_NE(h.port, 0) << "hostile_server.mjs did not start; see " << h.log;
    auto w = start_signalk_waked({&h});
    ASSERT_NE(w.stream_port, 0) << "no readiness line; see " << w.dir / "stderr.log";
    w.keep_dir = true;
    const Memory before = memory_of(w.proc->pid());
    h.go();
    FleetWatch watch{w.stream_port};
    ASSERT_TRUE(vessel_where(
        watch, [](const auto& v) { return v.name() == "GOOD"; }, 10s));
    std::string body = wait_metrics(
        w, [&](const std::string& b) { return count(b, "wake_source_up{" + h.label() + "}") == 1; },
        10s);
    ASSERT_EQ(count(body, "wake_source_up{" + h.label() + "}"), 1.0);

    h.play();
    const auto after_reconnect = vessel_where(
        watch, [](const auto& v) { return v.lat_deg() > 51.9695 && v.lat_deg() < 51.99; }, 60s);
    ASSERT_TRUE(after_reconnect) << "no good delta after the reconnection; see " << h.log;
    EXPECT_EQ(after_reconnect->name(), "GOOD");
    body = wait_metrics(
        w, [&](const std::string& b) { return count(b, "wake_source_up{" + h.label() + "}") == 1; },
        10s);
    const Memory after = memory_of(w.proc->pid());
    EXPECT_GE(rejects(body, h, "too_long"), 1.0) << samples_of(body, h);
    EXPECT_GE(count(body, "wake_source_reconnects_total{" + h.label() + "}"), 1.0);
    EXPECT_EQ(count(body, "wake_source_up{" + h.label() + "}"), 1.0);
    EXPECT_EQ(rejects(body, h, "bad_json"), 0.0);
    EXPECT_EQ(rejects(body, h, "bad_delta"), 0.0);

    const json stats = h.stats();
    ASSERT_GE(stats["connections"].size(), 2U) << stats.dump();
    EXPECT_EQ(stats["connections"][0]["play"], script);
    EXPECT_FALSE(stats["connections"][0]["done"].get<bool>()) << "all 100 MiB were taken";
    EXPECT_EQ(stats["connections"][1]["play"], "good");

    EXPECT_TRUE(still_running(w));
    std::cout << script << ": waked RSS " << mib(before.rss) << " before, " << mib(after.rss)
              << " after the 100 MiB message; peak " << mib(after.peak) << "; "
              << stats["connections"].size() << " connections, the first closed with "
              << stats["connections"][0]["closed"].dump() << "\n";
    expect_memory_bounded(script + "_", before, after, "the 100 MiB message was buffered");
    if (!::testing::Test::HasFailure()) {
        w.keep_dir = false;
        fs::remove_all(dir);
    }
}

TEST(SignalKHostile, A100MegabyteMessageIsRefusedAndTheSourceReconnects) {
    // One text frame of 100 MiB, then the same as 100 frames of 1 MiB (a continuation's size
    // is checked against what came before it).
    refuses_100_mib_and_reconnects("huge");
    refuses_100_mib_and_reconnects("huge-fragments");
}

TEST(SignalKHostile, AnInvalidUtf8TextFrameIsCountedAndTheSourceReconnects) {
    // RFC 6455 §8.1: a text frame that is not UTF-8 fails the connection (websocketpp closes it
    // with 1007). It is bad input like the same bytes in a binary frame (bad_json there: JSON
    // text is UTF-8, RFC 8259 §8.1), so it is counted as one.
    const fs::path dir = make_dir("utf8-text");
    Hostile h{"utf8-text", dir};
    ASSERT_NE(h.port, 0) << "hostile_server.mjs did not start; see " << h.log;
    auto w = start_signalk_waked({&h});
    ASSERT_NE(w.stream_port, 0) << "no readiness line; see " << w.dir / "stderr.log";
    w.keep_dir = true;
    h.go();
    h.play();
    FleetWatch watch{w.stream_port};
    const auto after_reconnect = vessel_where(
        watch, [](const auto& v) { return v.lat_deg() > 51.9695 && v.lat_deg() < 51.99; }, 30s);
    ASSERT_TRUE(after_reconnect) << "no good delta after the reconnection; see " << h.log;
    EXPECT_EQ(after_reconnect->name(), "GOOD");
    const std::string body = metrics_of(w);
    const json stats = h.stats();
    ASSERT_GE(stats["connections"].size(), 2U) << stats.dump();
    EXPECT_EQ(stats["connections"][0]["closed"], 1007);
    EXPECT_GE(count(body, "wake_source_reconnects_total{" + h.label() + "}"), 1.0);
    EXPECT_GE(rejects(body, h, "bad_json"), 1.0) << "the frame that ended the connection counts "
                                                    "nothing: "
                                                 << samples_of(body, h);
    if (!HasFailure()) {
        w.keep_dir = false;
        fs::remove_all(dir);
    }
}

TEST(SignalKHostile, ABrokenServerIsRetriedWithBackoff) {
    const fs::path dir = make_dir("broken");
    // Three servers, three sources of one waked: one server's trouble is not the others'.
    Hostile endpoints{"bad-endpoints", dir};
    Hostile failing{"http-500", dir};
    Hostile huge{"huge-model", dir};
    ASSERT_NE(endpoints.port, 0) << "hostile_server.mjs did not start; see " << endpoints.log;
    ASSERT_NE(failing.port, 0) << "hostile_server.mjs did not start; see " << failing.log;
    ASSERT_NE(huge.port, 0) << "hostile_server.mjs did not start; see " << huge.log;
    auto w = start_signalk_waked({&endpoints, &failing, &huge});
    ASSERT_NE(w.stream_port, 0) << "no readiness line; see " << w.dir / "stderr.log";
    w.keep_dir = true;
    const Memory before = memory_of(w.proc->pid());
    for (const Hostile* h : {&endpoints, &failing, &huge}) h->go();

    // Every reason each source's state gives while it retries, until each has been refused a
    // few times.
    std::set<std::string> endpoints_reasons, failing_reasons, huge_reasons;
    std::string body;
    json endpoints_stats, failing_stats, huge_stats;
    const auto deadline = std::chrono::steady_clock::now() + 60s;
    while (std::chrono::steady_clock::now() < deadline) {
        body = metrics_of(w);
        for (auto [h, seen] :
             {std::pair{&endpoints, &endpoints_reasons}, std::pair{&failing, &failing_reasons},
              std::pair{&huge, &huge_reasons}}) {
            if (const auto why = state_reason(body, *h, "reconnecting")) seen->insert(*why);
        }
        endpoints_stats = endpoints.stats();
        failing_stats = failing.stats();
        huge_stats = huge.stats();
        if (endpoints_stats["signalk_requests"].size() >= 8 &&
            failing_stats["model_requests"].get<int>() >= 3 &&
            huge_stats["model_requests"].get<int>() >= 3) {
            break;
        }
        std::this_thread::sleep_for(10ms);  // polling a state: nothing to wait on
    }

    // The endpoints document: text that is not JSON, then JSON without endpoints.v1, in turn;
    // each refusal one reject, and the reason says which.
    const auto requests_then = endpoints_stats["signalk_requests"].size();
    ASSERT_GE(requests_then, 8U) << endpoints_stats.dump();
    EXPECT_TRUE(endpoints_reasons.contains("GET /signalk: not an endpoints document (bad_json)"))
        << ::testing::PrintToString(endpoints_reasons);
    EXPECT_TRUE(endpoints_reasons.contains("GET /signalk: not an endpoints document (bad_delta)"))
        << ::testing::PrintToString(endpoints_reasons);
    {
        // Counted are the answers read: at least every one before the last request seen, at
        // most every one seen after.
        const json s0 = endpoints.stats();
        const std::string b = metrics_of(w);
        const json s1 = endpoints.stats();
        const auto n0 = s0["signalk_requests"].size() - 1;
        const auto n1 = s1["signalk_requests"].size();
        const double bad_json = rejects(b, endpoints, "bad_json");
        const double bad_delta = rejects(b, endpoints, "bad_delta");
        // Odd answers are not JSON, even ones lack endpoints.v1.
        EXPECT_GE(bad_json, static_cast<double>((n0 + 1) / 2)) << samples_of(b, endpoints);
        EXPECT_LE(bad_json, static_cast<double>((n1 + 1) / 2));
        EXPECT_GE(bad_delta, static_cast<double>(n0 / 2));
        EXPECT_LE(bad_delta, static_cast<double>(n1 / 2));
        EXPECT_EQ(count(b, "wake_lines_total{" + endpoints.label() + "}"), bad_json + bad_delta);
    }
    // Backoff: the wait before attempt k+1 is reconnect_first_ms doubled k times, at most
    // reconnect_max_ms (100, 200, 400, 400, ...). A timer never fires early, so each gap between
    // two requests is at least that; past the cap it no longer doubles (uncapped, the seventh
    // would be 6.4 s).
    const json& at = endpoints_stats["signalk_requests"];
    std::cout << "GET /signalk at (ms): " << at.dump() << "\n";
    for (std::size_t k = 0; k + 1 < at.size(); ++k) {
        const double gap_ms = at[k + 1].get<double>() - at[k].get<double>();
        const double backoff_ms = std::min(100.0 * std::pow(2.0, static_cast<double>(k)), 400.0);
        EXPECT_GE(gap_ms, backoff_ms - 2.0) << "gap " << k << " of " << at.dump();
        if (k >= 5) {
            EXPECT_LT(gap_ms, 4 * 400.0) << "gap " << k << " of " << at.dump();
        }
    }
    EXPECT_EQ(endpoints_stats["model_requests"], 0);
    EXPECT_TRUE(endpoints_stats["connections"].empty());

    // HTTP 500 for the full model: a fault, not bad input; retried, never on to the stream.
    const std::string failing_why =
        "GET http://127.0.0.1:" + std::to_string(failing.port) + "/signalk/v1/api/: HTTP 500";
    EXPECT_TRUE(failing_reasons.contains(failing_why)) << ::testing::PrintToString(failing_reasons);
    EXPECT_GE(failing_stats["model_requests"].get<int>(), 3);
    EXPECT_TRUE(failing_stats["connections"].empty());

    // 50 MiB of full model: cut at max_document_bytes (16 MiB), refused, retried; counted as
    // too long, as the codec counts a document over the bound.
    const std::string huge_why = "GET http://127.0.0.1:" + std::to_string(huge.port) +
                                 "/signalk/v1/api/: longer than 16777216 bytes";
    EXPECT_TRUE(huge_reasons.contains(huge_why)) << ::testing::PrintToString(huge_reasons);
    EXPECT_GE(huge_stats["model_requests"].get<int>(), 3);
    EXPECT_TRUE(huge_stats["connections"].empty());
    body = metrics_of(w);
    EXPECT_GE(rejects(body, huge, "too_long"), 1.0) << "a refused 50 MiB model counts nothing";
    std::cout << "50 MiB model: "
              << huge_stats["model_bytes_sent"].get<double>() /
                     huge_stats["model_requests"].get<double>() / (1 << 20)
              << " MiB written per request before waked went away, " << huge_stats["model_requests"]
              << " requests\n";

    for (const Hostile* h : {&endpoints, &failing, &huge}) {
        EXPECT_EQ(count(body, "wake_source_up{" + h->label() + "}"), 0.0) << h->uri();
        EXPECT_EQ(count(body, "wake_source_state{" + h->label() + ",state=\"reconnecting\""), 1.0)
            << h->uri();
    }
    // And waked serves its stream meanwhile.
    EXPECT_TRUE(still_running(w));
    FleetWatch watch{w.stream_port};
    EXPECT_TRUE(watch.until([](const wake::v1::FleetState&) { return true; }, 5s));
    const Memory after = memory_of(w.proc->pid());
    std::cout << "waked RSS: " << mib(before.rss) << " before, " << mib(after.rss)
              << " after; peak " << mib(after.peak) << "\n";
    expect_memory_bounded("", before, after);
    if (!HasFailure()) {
        w.keep_dir = false;
        fs::remove_all(dir);
    }
}

}  // namespace
