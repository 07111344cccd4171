// waked's DDS topics against a second vendor, Cyclone DDS, over loopback: Cyclone decodes the
// bytes Fast DDS writes (the same samples as a Fast DDS reader, field by field), waked tracks a
// vessel Cyclone writes, and rogue writers (another struct under ShipState_'s type name,
// impossible values, garbage births) are counted while the daemon and a DdsFeed reader go on.
//
// Each test joins DDS domains and a partition derived from its PID (ctest runs every test in a
// process of its own, two at a time), so that tests running side by side never see each
// other's samples. Every wait is for a line or a counter, with a generous deadline.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"
#include "waked_harness.hpp"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using wake::testing::Process;
using Clock = std::chrono::steady_clock;

// Two domains a test (its source's and its output's) out of 100..219 (RTPS 2.2 §9.6.1.1 ends
// at 232), and a partition of its own.
struct Domains {
    int source = 0;
    int output = 0;
    std::string partition;
};

Domains domains_of_this_test() {
    const int pid = static_cast<int>(::getpid());
    return {100 + (pid % 60) * 2, 101 + (pid % 60) * 2, "interop-" + std::to_string(pid)};
}

std::string dds_uri(int domain, const std::string& partition) {
    return "dds://" + std::to_string(domain) + "?partition=" + partition;
}

// Cyclone's tools join loopback alone when CYCLONEDDS_URI is empty (cyclone_common.c).
const std::vector<std::string> cyclone_env{"CYCLONEDDS_URI="};

// waked with `config` (outputs in it) and `sources`, and its readiness line, which ends in
// ` outputs=…` with outputs and so is not read_ready()'s.
struct Waked {
    wake::testing::WakedProcess w;
    bool ready = false;
};

Waked start_waked(const std::string& config, const std::vector<std::string>& sources) {
    Waked d{
        wake::testing::spawn_waked_in(
            wake::testing::make_waked_dir(), WAKED_BIN,
            "log_interval_s = 0.5\n" + config + "\n[origin]\nlat = 51.95\nlon = 4.05\n", sources),
        false};
    const auto line = d.w.proc->read_line(30s);
    const std::regex ready{R"(^waked ready stream=tcp://127\.0\.0\.1:(\d+) sources=\S+ )"
                           R"(metrics=http://127\.0\.0\.1:(\d+)( outputs=\S+)?$)"};
    std::smatch m;
    if (line && std::regex_match(*line, m, ready)) {
        d.w.stream_port = static_cast<std::uint16_t>(std::stoi(m[1]));
        d.w.metrics_port = static_cast<std::uint16_t>(std::stoi(m[2]));
        d.ready = true;
    }
    d.w.keep_dir = !d.ready;
    return d;
}

// A tool's next JSON line within `timeout`, or nothing (a line that is not JSON: null).
std::optional<json> next_json(Process& p, std::chrono::milliseconds timeout) {
    const auto line = p.read_line(timeout);
    if (!line) return std::nullopt;
    return json::parse(*line, nullptr, false);
}

// The first line of a tool: {"ready":…}.
bool read_ready_line(Process& p) {
    const auto j = next_json(p, 30s);
    return j && j->is_object() && j->contains("ready");
}

// Whether `p` still runs: reaped if it ended (Process::running() knows only of a reaped end).
bool alive(Process& p) {
    return !p.wait_exit(1ms);
}

// Stops a tool by its PID and checks that it ended of itself, not by a fault.
void stop(Process& p, const char* what) {
    p.signal(SIGTERM);
    const auto status = p.wait_exit(10s);
    ASSERT_TRUE(status) << what << " did not stop";
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0)
        << what << " ended with status " << *status;
}

// The vessel ids of the harbour scenario (config/scenarios/harbour.toml): the keys waked
// tracks them by.
std::set<std::string> harbour_keys() {
    std::ifstream in{std::string{WAKE_SOURCE_DIR} + "/config/scenarios/harbour.toml"};
    const std::regex id{R"re(^id = "([^"]+)")re"};
    std::set<std::string> keys;
    std::string line;
    std::smatch m;
    while (std::getline(in, line)) {
        if (std::regex_search(line, m, id)) keys.insert(m[1]);
    }
    return keys;
}

using SampleId = std::tuple<std::string, std::string, std::uint64_t>;  // topic, key, tick

// What one reader printed, by (topic, key, tick): the first of each.
struct Seen {
    std::map<SampleId, json> samples;
    bool add(const json& j) {
        if (!j.is_object() || !j.contains("topic")) return false;
        return samples.emplace(SampleId{j["topic"], j["key"], j["tick"].get<std::uint64_t>()}, j)
            .second;
    }
};

TEST(DdsInterop, CycloneReadsWhatFastDdsReadersRead) {
    const Domains d = domains_of_this_test();
    const std::string out = dds_uri(d.output, d.partition);
    Waked waked = start_waked("outputs = [\"" + out + "\"]\n", {dds_uri(d.source, d.partition)});
    ASSERT_TRUE(waked.ready) << "see " << waked.w.dir / "stderr.log";
    Process sim{{WAKE_BRIDGE_SIM_BIN, "--scenario",
                 std::string{WAKE_SOURCE_DIR} + "/config/scenarios/harbour.toml", "--dds",
                 dds_uri(d.source, d.partition)},
                (waked.w.dir / "sim.log").string()};
    Process cyclone{{WAKE_CYCLONE_TAP_BIN, "--domain", std::to_string(d.output), "--partition",
                     d.partition, "--seconds", "120"},
                    (waked.w.dir / "cyclone.log").string(),
                    wake::testing::Read::stdout_lines,
                    cyclone_env};
    Process fast{{WAKE_DDS_DUMP_BIN, out, "--seconds", "120"}, (waked.w.dir / "dump.log").string()};
    ASSERT_TRUE(read_ready_line(cyclone));
    ASSERT_TRUE(read_ready_line(fast));

    // Both read side by side until enough samples are common to both: births with particles,
    // every vessel's FleetState_, a live set.
    const std::set<std::string> vessels = harbour_keys();
    ASSERT_EQ(vessels.size(), 3u);
    Seen by_cyclone;
    Seen by_fast;
    std::set<std::string> fleet_keys_common;
    int births_with_particles = 0;
    int live_sets = 0;
    int compared = 0;
    std::vector<std::string> differences;
    auto take = [&](Seen& mine, const Seen& other, const json& j) {
        if (!mine.add(j)) return;
        const SampleId id{j["topic"], j["key"], j["tick"].get<std::uint64_t>()};
        const auto it = other.samples.find(id);
        if (it == other.samples.end()) return;
        ++compared;
        if (it->second != j && differences.size() < 5) {
            differences.push_back("Cyclone: " + by_cyclone.samples.at(id).dump() +
                                  "\nFast DDS: " + by_fast.samples.at(id).dump());
        }
        const std::string& topic = std::get<0>(id);
        if (topic == "rt/wake/fleet") fleet_keys_common.insert(std::get<1>(id));
        if (topic == "rt/wake/births" && j["particles_bytes"].get<std::uint64_t>() > 0) {
            ++births_with_particles;
        }
        if (topic == "rt/wake/live_set") ++live_sets;
    };
    const auto deadline = Clock::now() + 60s;
    bool enough = false;
    while (!enough && Clock::now() < deadline) {
        if (auto j = next_json(cyclone, 5ms)) take(by_cyclone, by_fast, *j);
        if (auto j = next_json(fast, 5ms)) take(by_fast, by_cyclone, *j);
        enough = births_with_particles >= 30 && live_sets >= 1 && fleet_keys_common == vessels;
    }
    stop(cyclone, "wake-cyclone-tap");
    stop(fast, "wake-dds-dump");
    EXPECT_TRUE(enough) << births_with_particles << " common births with particles, " << live_sets
                        << " common live sets, " << fleet_keys_common.size()
                        << " vessels' FleetState_ common of " << vessels.size() << "; "
                        << by_cyclone.samples.size() << " samples by Cyclone, "
                        << by_fast.samples.size() << " by Fast DDS";
    EXPECT_TRUE(differences.empty())
        << differences.size() << " of " << compared << " common samples differ, first:\n"
        << (differences.empty() ? "" : differences.front());
    EXPECT_TRUE(alive(*waked.w.proc));
    if (HasFailure()) waked.w.keep_dir = true;
}

// wake-cyclone-pub's command line for the well-formed vessel both tests publish: 51.951 N
// 4.052 E, 45°, 8 kn, 50 × 10 m, 20 samples a second; `extra` options after it.
std::vector<std::string> good_vessel_pub(int domain, const std::string& partition,
                                         const std::string& key,
                                         const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{WAKE_CYCLONE_PUB_BIN,
                                  "--domain",
                                  std::to_string(domain),
                                  "--partition",
                                  partition,
                                  "--key",
                                  key,
                                  "--lat",
                                  "51.951",
                                  "--lon",
                                  "4.052",
                                  "--heading",
                                  "45",
                                  "--speed",
                                  "8",
                                  "--length",
                                  "50",
                                  "--beam",
                                  "10",
                                  "--rate-hz",
                                  "20"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
}

// A vessel of wake-tap's JSON frame (tools/wake-tap/tap.cpp) by key, or null.
json vessel_in(const json& frame, const std::string& key) {
    if (!frame.is_object() || !frame.contains("vessels")) return nullptr;
    for (const json& v : frame["vessels"]) {
        if (v["key"] == key) return v;
    }
    return nullptr;
}

// One frame of waked's TCP stream as wake-tap --json prints it.
json stream_frame(std::uint16_t stream_port) {
    Process tap{{WAKE_TAP_BIN, "tcp://127.0.0.1:" + std::to_string(stream_port), "--json",
                 "--frames", "1"}};
    auto j = next_json(tap, 20s);
    (void)tap.wait_exit(10s);
    return j ? *j : json{};
}

// Polls waked's tracked vessels (its stream) until `key` is there with a position.
json wait_tracked(std::uint16_t stream_port, const std::string& key) {
    const auto deadline = Clock::now() + 30s;
    while (Clock::now() < deadline) {
        json v = vessel_in(stream_frame(stream_port), key);
        if (v.is_object() && v["has_position"] == true) return v;
    }
    return nullptr;
}

TEST(DdsInterop, WakedTracksACycloneShipStatePublisher) {
    const Domains d = domains_of_this_test();
    Waked waked = start_waked("", {dds_uri(d.source, d.partition)});
    ASSERT_TRUE(waked.ready) << "see " << waked.w.dir / "stderr.log";
    Process pub{good_vessel_pub(d.source, d.partition, "cyclone:1",
                                {"--mmsi", "244000001", "--name", "CYCLONE"}),
                (waked.w.dir / "pub.log").string(), wake::testing::Read::stdout_lines, cyclone_env};
    ASSERT_TRUE(read_ready_line(pub)) << "see " << waked.w.dir / "pub.log";
    const json v = wait_tracked(waked.w.stream_port, "cyclone:1");
    ASSERT_TRUE(v.is_object()) << "waked never tracked the Cyclone DDS publisher's vessel";
    EXPECT_EQ(v["mmsi"], 244000001);
    EXPECT_EQ(v["name"], "CYCLONE");
    // Dead-reckoned from the last sample at 8 kn: metres, 1e-4° is 11 m.
    EXPECT_NEAR(v["lat"].get<double>(), 51.951, 1e-4);
    EXPECT_NEAR(v["lon"].get<double>(), 4.052, 1e-4);
    EXPECT_NEAR(v["heading_deg"].get<double>(), 45.0, 1e-6);
    EXPECT_NEAR(v["speed_kn"].get<double>(), 8.0, 1e-6);
    EXPECT_NEAR(v["length_m"].get<double>(), 50.0, 1e-6);
    EXPECT_NEAR(v["beam_m"].get<double>(), 10.0, 1e-6);
    const std::string body = wake::testing::http_get(waked.w.metrics_port, "/metrics");
    EXPECT_GT(wake::testing::metric(body, "wake_sentences_total{source=\"" +
                                              dds_uri(d.source, d.partition) +
                                              "\",sentence=\"ShipState\"}"),
              0.0);
    stop(pub, "wake-cyclone-pub");
    if (HasFailure()) waked.w.keep_dir = true;
}

// A waked counter's sample (`family{source="…",reason="…"}`), 0 while it is absent (a reason
// is exported once counted) or waked does not answer.
double counter(std::uint16_t metrics_port, const std::string& match) {
    try {
        const double v =
            wake::testing::metric(wake::testing::http_get(metrics_port, "/metrics"), match);
        return std::isnan(v) ? 0.0 : v;
    } catch (const std::system_error&) {
        return 0.0;
    }
}

// Polls `match` until it reaches `at_least`, waked ends or 30 s pass; its last value.
double wait_counter(Waked& waked, const std::string& match, double at_least) {
    const auto deadline = Clock::now() + 30s;
    double v = counter(waked.w.metrics_port, match);
    while (v < at_least && Clock::now() < deadline && alive(*waked.w.proc)) {
        v = counter(waked.w.metrics_port, match);
    }
    return v;
}

TEST(DdsInterop, RogueSamplesAreCountedAndSurvived) {
    const Domains d = domains_of_this_test();
    const std::string in = dds_uri(d.source, d.partition);
    const std::string out = dds_uri(d.output, d.partition);
    Waked waked = start_waked("outputs = [\"" + out + "\"]\n", {in});
    ASSERT_TRUE(waked.ready) << "see " << waked.w.dir / "stderr.log";
    const std::uint16_t metrics = waked.w.metrics_port;
    const auto& dir = waked.w.dir;
    auto cyclone = [&](std::vector<std::string> argv, const char* log) {
        return std::make_unique<Process>(std::move(argv), (dir / log).string(),
                                         wake::testing::Read::stdout_lines, cyclone_env);
    };
    const std::string domain = std::to_string(d.source);
    auto good = cyclone(good_vessel_pub(d.source, d.partition, "good:1"), "good.log");
    ASSERT_TRUE(read_ready_line(*good));
    ASSERT_TRUE(wait_tracked(waked.w.stream_port, "good:1").is_object());

    // Another struct under ShipState_'s name, two ways (rogue.idl): a key length past the
    // sample's end, then a well-formed key and a boolean byte that is neither 0 nor 1 (Fast
    // CDR's BadParamException). Each is written until its rejects are counted: it reached the
    // Fast DDS reader.
    const std::string bad_record =
        "wake_rejects_total{source=\"" + in + "\",reason=\"bad_record\"}";
    for (const auto& variant : std::vector<std::vector<std::string>>{
             {"--word", "0xfffffff0"}, {"--word", "4", "--junk-bytes", "16"}}) {
        const double before = counter(metrics, bad_record);
        std::vector<std::string> argv{WAKE_CYCLONE_ROGUE_BIN,
                                      "--domain",
                                      domain,
                                      "--partition",
                                      d.partition,
                                      "--rate-hz",
                                      "50"};
        argv.insert(argv.end(), variant.begin(), variant.end());
        auto rogue = cyclone(argv, "rogue.log");
        ASSERT_TRUE(read_ready_line(*rogue));
        EXPECT_GE(wait_counter(waked, bad_record, before + 10.0), before + 10.0)
            << "rogue " << variant[1] << " not counted as bad_record";
        stop(*rogue, "wake-cyclone-rogue");
        ASSERT_TRUE(alive(*waked.w.proc)) << "waked ended on rogue " << variant[1];
    }

    // Well-formed samples of impossible content: an over-long key (string_too_long, 64 bytes
    // at most: codec::max_name_bytes) and values the tracker drops field by field.
    auto long_key =
        cyclone({WAKE_CYCLONE_PUB_BIN, "--domain", domain, "--partition", d.partition, "--key",
                 std::string(80, 'k'), "--lat", "51.95", "--lon", "4.05", "--rate-hz", "50"},
                "long_key.log");
    auto impossible = cyclone(
        {WAKE_CYCLONE_PUB_BIN, "--domain", domain, "--partition", d.partition, "--key", "nan:1",
         "--lat", "nan", "--lon", "4.05", "--heading", "400", "--speed", "8", "--rate-hz", "50"},
        "impossible.log");
    ASSERT_TRUE(read_ready_line(*long_key));
    ASSERT_TRUE(read_ready_line(*impossible));
    EXPECT_GE(
        wait_counter(waked, "wake_rejects_total{source=\"" + in + "\",reason=\"string_too_long\"}",
                     10.0),
        10.0);
    EXPECT_GE(wait_counter(waked,
                           "wake_fields_dropped_total{source=\"tracker\",field=\"position\","
                           "reason=\"out_of_range\"}",
                           10.0),
              10.0);
    EXPECT_GE(wait_counter(waked,
                           "wake_fields_dropped_total{source=\"tracker\",field=\"heading_true\","
                           "reason=\"out_of_range\"}",
                           10.0),
              10.0);
    stop(*long_key, "wake-cyclone-pub");
    stop(*impossible, "wake-cyclone-pub");
    ASSERT_TRUE(alive(*waked.w.proc));
    const json still = wait_tracked(waked.w.stream_port, "good:1");
    ASSERT_TRUE(still.is_object());
    EXPECT_NEAR(still["lat"].get<double>(), 51.951, 1e-4);
    EXPECT_FALSE(still["stale"].get<bool>());

    // Garbage births in the output's domain beside waked's: a DdsFeed reader refuses them as
    // bad samples and goes on with waked's vessel. 480 frames: 8 s of waked's 60 Hz ticks.
    Process feed{{WAKE_TAP_BIN, out, "--json", "--frames", "480", "--dds-stats"},
                 (dir / "feed.log").string()};
    ASSERT_TRUE(next_json(feed, 30s)) << "no frame from " << out;
    auto births =
        cyclone({WAKE_CYCLONE_PUB_BIN, "--domain", std::to_string(d.output), "--partition",
                 d.partition, "--births", "--key", "rogue:1", "--rate-hz", "100"},
                "births.log");
    ASSERT_TRUE(read_ready_line(*births));
    int frames_after = 0;
    int with_good = 0;
    while (auto j = next_json(feed, 20s)) {
        ++frames_after;
        if (vessel_in(*j, "good:1").is_object()) ++with_good;
    }
    stop(*births, "wake-cyclone-pub --births");
    const auto status = feed.wait_exit(10s);
    ASSERT_TRUE(status);
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0) << "see " << dir / "feed.log";
    EXPECT_GE(frames_after, 30);
    EXPECT_EQ(with_good, frames_after) << "frames without waked's vessel";
    std::ifstream log{dir / "feed.log"};
    std::stringstream text;
    text << log.rdbuf();
    std::smatch m;
    const std::string s = text.str();
    ASSERT_TRUE(std::regex_search(s, m, std::regex{R"(bad_samples=(\d+))"})) << s;
    EXPECT_GT(std::stoull(m[1]), 0u) << "the rogue births never reached the feed: " << s;
    EXPECT_TRUE(alive(*waked.w.proc));
    good->signal(SIGTERM);
    if (HasFailure()) waked.w.keep_dir = true;
}

}  // namespace
