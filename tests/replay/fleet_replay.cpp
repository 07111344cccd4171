// Replaying a log through waked; see fleet_replay.hpp.
#include "fleet_replay.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>

#include "model/vessel_class.hpp"
#include "process.hpp"
#include "stream/stream_client.hpp"
#include "waked_harness.hpp"

namespace wake::replay {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Lines per batch between two waits on wake_datagrams_total. Loopback UDP drops nothing while
// the receive buffer has room; 20 datagrams of at most ~100 bytes take under 20 KiB of
// Linux's default 208 KiB buffer, even at the kernel's per-datagram overhead.
constexpr std::size_t batch_lines = 20;
constexpr auto batch_deadline = 10s;
constexpr auto fleet_deadline = 5s;

// Every class waked has built in: stale at once so that nothing is dead-reckoned after an
// observation, never removed during a replay, and one particle per store, as a stale vessel
// emits none and a replay of hundreds of AIS vessels should not allocate tens of megabytes
// each.
std::string replay_classes() {
    std::string out;
    for (const model::VesselClass& c : model::builtin_vessel_classes()) {
        out += "[class." + c.name + "]\nstale_after_s = 0\nremove_after_s = 86400\n" +
               "ship_wave = { capacity = 1 }\nbow = { capacity = 1 }\nstern = { capacity = 1 }\n";
    }
    return out;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::string config_text(const ReplayReference& ref) {
    std::ostringstream c;
    c.precision(10);
    c << "# Written by the fleet replay for " << ref.log_name << "\n";
    c << "log_interval_s = 60\n";
    if (ref.origin_lat_deg && ref.origin_lon_deg) {
        c << "[origin]\nlat = " << *ref.origin_lat_deg << "\nlon = " << *ref.origin_lon_deg << "\n";
    }
    c << replay_classes();
    return c.str();
}

/// waked with `config`, its source, stream and metrics on ephemeral loopback ports. Not the
/// integration tests' start_waked(), which writes its own origin (51.95 N 4.05 E): vessels
/// farther than world_radius_km (100) from the origin are tracked but not modelled, and the
/// local frame stops being a good picture of the sea long before that, so each reference fixes
/// an origin near its log's area.
testing::WakedProcess start(const std::string& waked_bin, const std::string& config) {
    return testing::start_waked_with_config(waked_bin, config);
}

/// GET /metrics over HTTP/1.0 on loopback; the body, or nothing if the server did not answer
/// within a second.
std::optional<std::string> scrape(std::uint16_t port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd < 0) return std::nullopt;
    timeval timeout{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::string response;
    if (::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0) {
        const std::string request = "GET /metrics HTTP/1.0\r\n\r\n";
        if (::send(fd, request.data(), request.size(), MSG_NOSIGNAL) ==
            static_cast<ssize_t>(request.size())) {
            char chunk[8192];
            for (;;) {
                const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
                if (n <= 0) {
                    if (n < 0) response.clear();  // timed out: a half body is no body
                    break;
                }
                response.append(chunk, static_cast<std::size_t>(n));
            }
        }
    }
    ::close(fd);
    const auto body = response.find("\r\n\r\n");
    if (response.rfind("HTTP/1.", 0) != 0 || body == std::string::npos) return std::nullopt;
    return response.substr(body + 4);
}

/// The datagram counter of the (only) source.
std::optional<double> datagrams(const std::string& body) {
    return metric_value(body, "wake_datagrams_total{");
}

/// Waits, scraping /metrics, until waked has counted `sent` datagrams and its tick has taken
/// every observation they carried (the source receives on a thread of its own and queues them
/// for the tick: counted is not yet tracked until wake_source_queue_depth is back to 0, and
/// waked counts a datagram only once its observations are queued). The last body, or nothing
/// by the deadline.
std::optional<std::string> wait_counted(std::uint16_t metrics_port, std::size_t sent,
                                        std::string& last) {
    const auto deadline = Clock::now() + batch_deadline;
    while (Clock::now() < deadline) {
        if (const auto body = scrape(metrics_port)) {
            last = *body;
            const auto n = datagrams(*body);
            const auto waiting = metric_value(*body, "wake_source_queue_depth{");
            if (n && *n >= static_cast<double>(sent) && waiting.value_or(0.0) == 0.0) return body;
        }
    }
    return std::nullopt;
}

std::string fixed(double value, int decimals) {
    const double scale = std::pow(10.0, decimals);
    double rounded = std::round(value * scale) / scale;
    if (rounded == 0.0) rounded = 0.0;  // no "-0.00"
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, rounded);
    return text;
}

std::string fixed_or_null(const std::optional<double>& value, int decimals) {
    return value ? fixed(*value, decimals) : "null";
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (ch == '"' || ch == '\\') {
            out += '\\';
            out += ch;
        } else if (c < 0x20 || c == 0x7f) {
            char esc[8];
            std::snprintf(esc, sizeof esc, "\\u%04x", c);
            out += esc;
        } else {
            out += ch;
        }
    }
    return out + "\"";
}

}  // namespace

std::optional<ReplayReference> read_reference(const fs::path& ref, const fs::path& corpora_dir,
                                              std::string& error) {
    std::ifstream in{ref};
    if (!in) {
        error = ref.string() + ": cannot read";
        return std::nullopt;
    }
    ReplayReference r;
    r.file = ref;
    std::size_t line_no = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_no;
        line = trim(line);
        if (line.empty() || line[0] == '#') continue;
        const auto eq = line.find('=');
        const std::string where = ref.string() + ":" + std::to_string(line_no) + ": ";
        if (eq == std::string::npos) {
            error = where + "expected KEY = VALUE";
            return std::nullopt;
        }
        const std::string key = trim(line.substr(0, eq));
        const std::string value = trim(line.substr(eq + 1));
        if (key == "log") {
            r.log_name = value;
            // `./NAME`: a log of this tree's own, beside the reference; otherwise a peer's, in
            // the corpora folder.
            r.log = value.rfind("./", 0) == 0 ? ref.parent_path() / value.substr(2)
                                              : corpora_dir / value;
        } else if (key == "origin") {
            double lat = 0.0;
            double lon = 0.0;
            char comma = 0;
            std::istringstream v{value};
            if (!(v >> lat >> comma >> lon) || comma != ',' || std::abs(lat) > 89.0 ||
                std::abs(lon) > 180.0) {
                error = where + "origin: expected LAT, LON in degrees";
                return std::nullopt;
            }
            r.origin_lat_deg = lat;
            r.origin_lon_deg = lon;
        } else if (key == "source") {
            if (value == "udp") {
                r.feed = ReplayReference::Feed::udp;
            } else if (value == "file") {
                r.feed = ReplayReference::Feed::file;
            } else if (value == "candump") {
                r.feed = ReplayReference::Feed::candump;
            } else {
                error = where + "source: expected udp, file or candump";
                return std::nullopt;
            }
        } else {
            error = where + key + ": unknown key (log, origin, source)";
            return std::nullopt;
        }
    }
    if (r.log_name.empty()) {
        error = ref.string() + ": no `log = PATH`";
        return std::nullopt;
    }
    return r;
}

namespace {

/// The fleet once every vessel of wake_vessels is in a FleetState, into `result`; then waked
/// stopped by SIGTERM. False, and result.error said, if not.
bool take_fleet(testing::WakedProcess& w, const std::string& log_hint, ReplayResult& result);

/// waked with `config` and `uri` as its only source, stream and metrics on ephemeral loopback
/// ports; false if it printed no readiness line. `log_hint` names its stderr for messages.
bool start_with_source(const std::string& waked_bin, const std::string& config,
                       const std::string& uri, testing::WakedProcess& w, std::string& log_hint,
                       std::string* bound = nullptr) {
    w.dir = fs::temp_directory_path() /
            ("waked-replay-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
    fs::create_directories(w.dir);
    std::ofstream{w.dir / "waked.toml"} << config;
    w.proc = std::make_unique<testing::Process>(
        std::vector<std::string>{waked_bin, "--config", (w.dir / "waked.toml").string(), "--source",
                                 uri, "--stream", "tcp://127.0.0.1:0", "--metrics",
                                 "http://127.0.0.1:0"},
        (w.dir / "stderr.log").string());
    w.keep_dir = true;  // until it has all gone right
    log_hint = " (waked's stderr: " + (w.dir / "stderr.log").string() + ")";
    const auto line = w.proc->read_line(30s);
    std::smatch m;
    const std::regex ready{R"(^waked ready stream=tcp://127\.0\.0\.1:(\d+) sources=(\S+) )"
                           R"(metrics=http://127\.0\.0\.1:(\d+)$)"};
    if (!line || !std::regex_match(*line, m, ready)) return false;
    w.stream_port = static_cast<std::uint16_t>(std::stoi(m[1]));
    w.metrics_port = static_cast<std::uint16_t>(std::stoi(m[3]));
    if (bound != nullptr) *bound = m[2];
    return true;
}

/// waked reading the log itself: `SCHEME:LOG?speed=max` as its only source.
ReplayResult replay_through_log_source(const std::string& waked_bin, const ReplayReference& ref) {
    ReplayResult result;
    if (!fs::exists(ref.log)) {
        result.error = ref.log.string() + ": cannot read";
        return result;
    }
    const std::string scheme = ref.feed == ReplayReference::Feed::candump ? "candump" : "file";
    const std::string uri = scheme + ":" + ref.log.string() + "?speed=max";
    testing::WakedProcess w;
    std::string log_hint;
    if (!start_with_source(waked_bin, config_text(ref), uri, w, log_hint)) {
        result.error = "waked printed no readiness line" + log_hint;
        return result;
    }
    // The source stops at the end of the file; what it queued is tracked once its queue is
    // empty (the tick takes a queue whole, in order, between scrapes).
    const auto deadline = Clock::now() + 30s;
    std::string body;
    bool done = false;
    while (!done && Clock::now() < deadline) {
        if (const auto b = scrape(w.metrics_port)) {
            body = *b;
            done = metric_value(body, "wake_source_up{") == std::optional<double>{0.0} &&
                   metric_value(body, "wake_source_queue_depth{") == std::optional<double>{0.0};
        }
    }
    if (!done) {
        result.error = "the source did not reach the end of the log within 30 s" + log_hint;
        return result;
    }
    if (body.find("reason=\"end of file (1 play)\"") == std::string::npos) {
        result.error = "the source stopped other than at the end of its file" + log_hint;
        return result;
    }
    result.lines_sent =
        static_cast<std::size_t>(metric_value(body, "wake_lines_total{").value_or(0));
    result.metrics = body;
    if (!take_fleet(w, log_hint, result)) return result;
    // The particles, under the log clock: deterministic, so they can be a golden. The built-in
    // classes (the fleet run's are made not to emit), and the run ends at the log's end.
    std::ostringstream clock_config;
    clock_config.precision(10);
    clock_config << "log_interval_s = 60\n";
    if (ref.origin_lat_deg && ref.origin_lon_deg) {
        clock_config << "[origin]\nlat = " << *ref.origin_lat_deg
                     << "\nlon = " << *ref.origin_lon_deg << "\n";
    }
    std::ofstream{w.dir / "clock.toml"} << clock_config.str();
    testing::Process clock{{waked_bin, "--config", (w.dir / "clock.toml").string(), "--source", uri,
                            "--clock", "log", "--report-every-ticks", std::to_string(report_ticks),
                            "--stream", "tcp://127.0.0.1:0", "--metrics", ""},
                           (w.dir / "clock.log").string()};
    const std::string clock_hint = " (waked's stderr: " + (w.dir / "clock.log").string() + ")";
    const auto ready = clock.read_line(30s);
    if (!ready || ready->rfind("waked ready ", 0) != 0) {
        result.error = "waked under the log clock printed no readiness line" + clock_hint;
        return result;
    }
    while (const auto line = clock.read_line(60s)) result.particle_reports.push_back(*line);
    const auto status = clock.wait_exit(10s);
    if (!status || !WIFEXITED(*status) || WEXITSTATUS(*status) != 0 ||
        result.particle_reports.empty()) {
        result.error = "waked under the log clock did not run to the log's end" + clock_hint;
        return result;
    }
    w.keep_dir = false;
    return result;
}

}  // namespace

ReplayResult replay_through_live_source(const std::string& waked_bin, const ReplayReference& ref,
                                        const LiveSource& source) {
    ReplayResult result;
    testing::WakedProcess w;
    std::string log_hint;
    // The source's table needs it among the configuration's sources.
    const std::string config =
        "sources = [\"" + source.uri + "\"]\n" + config_text(ref) + source.table;
    std::string bound;
    if (!start_with_source(waked_bin, config, source.uri, w, log_hint, &bound)) {
        std::ifstream err{w.dir / "stderr.log"};
        result.error = "waked printed no readiness line; it said: " +
                       std::string{std::istreambuf_iterator<char>{err}, {}};
        return result;
    }
    if (std::string why = source.play(bound); !why.empty()) {
        result.error = "the player failed: " + why;
        return result;
    }
    const auto deadline = Clock::now() + source.deadline;
    std::string body;
    bool done = false;
    while (!done && Clock::now() < deadline) {
        if (const auto b = scrape(w.metrics_port)) {
            body = *b;
            done = metric_value(body, "wake_lines_total{").value_or(0.0) >=
                       static_cast<double>(source.expected_lines) &&
                   metric_value(body, "wake_source_queue_depth{") == std::optional<double>{0.0};
        }
    }
    if (!done) {
        result.error = "waked counted " +
                       fixed(metric_value(body, "wake_lines_total{").value_or(0.0), 0) + " of " +
                       std::to_string(source.expected_lines) + " lines" + log_hint;
        return result;
    }
    result.lines_sent =
        static_cast<std::size_t>(metric_value(body, "wake_lines_total{").value_or(0));
    result.metrics = body;
    if (!take_fleet(w, log_hint, result)) return result;
    w.keep_dir = false;
    return result;
}

ReplayResult replay_through_waked(const std::string& waked_bin, const ReplayReference& ref) {
    if (ref.feed != ReplayReference::Feed::udp) return replay_through_log_source(waked_bin, ref);
    ReplayResult result;
    std::vector<std::string> lines;
    {
        std::ifstream in{ref.log};
        if (!in) {
            result.error = ref.log.string() + ": cannot read";
            return result;
        }
        for (std::string line; std::getline(in, line);) {
            while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
            if (line.empty() || line[0] == '#') continue;
            lines.push_back(line + "\r\n");
        }
    }

    testing::WakedProcess w = start(waked_bin, config_text(ref));
    w.keep_dir = true;  // until it has all gone right
    const std::string log_hint = " (waked's stderr: " + (w.dir / "stderr.log").string() + ")";
    if (w.stream_port == 0) {
        result.error = "waked printed no readiness line" + log_hint;
        return result;
    }

    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(w.source_port);
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    std::string body;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& d = lines[i];
        if (::sendto(fd, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&to), sizeof to) !=
            static_cast<ssize_t>(d.size())) {
            result.error = "sendto failed on line " + std::to_string(i + 1) + " of those sent";
            ::close(fd);
            return result;
        }
        ++result.lines_sent;
        if (result.lines_sent % batch_lines == 0 || i + 1 == lines.size()) {
            std::string last;
            const auto counted = wait_counted(w.metrics_port, result.lines_sent, last);
            if (!counted) {
                const auto n = datagrams(last);
                result.error = "waked counted " + (n ? fixed(*n, 0) : std::string{"no"}) +
                               " datagrams of " + std::to_string(result.lines_sent) +
                               " sent within " + std::to_string(batch_deadline.count()) + " s" +
                               log_hint;
                ::close(fd);
                return result;
            }
            body = *counted;
        }
    }
    ::close(fd);
    if (lines.empty()) {
        const auto scraped = scrape(w.metrics_port);
        if (!scraped) {
            result.error = "no answer from /metrics" + log_hint;
            return result;
        }
        body = *scraped;
    }
    result.metrics = body;

    if (!take_fleet(w, log_hint, result)) return result;
    w.keep_dir = false;
    return result;
}

namespace {

bool take_fleet(testing::WakedProcess& w, const std::string& log_hint, ReplayResult& result) {
    const std::string& body = result.metrics;
    // Every vessel the tracker made is in the fleet once the FleetState has as many as
    // wake_vessels says; the subscription only lets FleetStates through (no particles).
    const auto vessels = metric_value(body, "wake_vessels ");
    if (!vessels) {
        result.error = "no wake_vessels in /metrics";
        return false;
    }
    asio::io_context io;
    stream::StreamClient client{io};
    if (client.connect(asio::ip::tcp::endpoint{asio::ip::address_v4::loopback(), w.stream_port},
                       fleet_deadline)) {
        result.error = "cannot connect to the stream" + log_hint;
        return false;
    }
    wake::v1::Subscribe subscribe;
    subscribe.set_include_particles(false);
    if (client.subscribe(subscribe, fleet_deadline)) {
        result.error = "cannot subscribe" + log_hint;
        return false;
    }
    bool got = false;
    const auto deadline = Clock::now() + fleet_deadline;
    wake::v1::ServerMessage m;
    while (!got && Clock::now() < deadline) {
        if (client.read(m, 500ms)) continue;
        if (m.has_fleet() && static_cast<double>(m.fleet().vessels_size()) == *vessels) {
            result.fleet = m.fleet();
            got = true;
        }
    }
    client.close();
    if (!got) {
        result.error = "no FleetState with all " + fixed(*vessels, 0) + " vessels" + log_hint;
        return false;
    }

    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(5s);
    if (!status || !WIFEXITED(*status) || WEXITSTATUS(*status) != 0) {
        result.error = "waked did not exit cleanly on SIGTERM" + log_hint;
        return false;
    }
    return true;
}

}  // namespace

std::string fleet_chk(const ReplayReference& ref, const ReplayResult& result) {
    std::ostringstream out;
    out << "# waked's fleet after " << ref.log_name << " (" << ref.file.filename().string()
        << "): " << result.lines_sent
        << (ref.feed == ReplayReference::Feed::udp
                ? " lines sent, one datagram each\n"
                : std::string{" lines read by its "} +
                      (ref.feed == ReplayReference::Feed::candump ? "candump:" : "file:") +
                      " source at speed=max\n");
    std::vector<const Vessel*> vessels;
    for (const Vessel& v : result.fleet.vessels()) vessels.push_back(&v);
    std::sort(vessels.begin(), vessels.end(),
              [](const Vessel* a, const Vessel* b) { return a->key() < b->key(); });
    for (const Vessel* v : vessels) {
        out << "{\"key\":" << json_string(v->key()) << ",\"mmsi\":" << v->mmsi()
            << ",\"name\":" << json_string(v->name())
            << ",\"lat\":" << fixed_or_null(lat_deg_of(*v), 7)
            << ",\"lon\":" << fixed_or_null(lon_deg_of(*v), 7)
            << ",\"heading\":" << fixed_or_null(heading_deg_of(*v), 2)
            << ",\"speed\":" << fixed_or_null(speed_kn_of(*v), 2)
            << ",\"length\":" << fixed(v->length_m(), 1) << ",\"beam\":" << fixed(v->beam_m(), 1)
            << ",\"stale\":" << (v->stale() ? "true" : "false")
            << ",\"emitting\":" << (v->emitting() ? "true" : "false") << "}\n";
    }
    // The counters, family by family in this order, samples sorted within each.
    const char* families[] = {"wake_datagrams_total", "wake_source_kernel_drops_total",
                              "wake_lines_total",     "wake_sentences_total",
                              "wake_rejects_total",   "wake_ais_reassembly_drops_total",
                              "wake_vessels",         "wake_vessels_beyond_radius"};
    const std::regex source_label{R"(source="[^"]*")"};
    std::map<std::string, std::vector<std::string>> samples;
    std::istringstream in{result.metrics};
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        for (const char* f : families) {
            const std::string name = f;
            if (line.rfind(name, 0) == 0 &&
                (line.size() > name.size() &&
                 (line[name.size()] == '{' || line[name.size()] == ' '))) {
                samples[name].push_back(
                    std::regex_replace(line, source_label, "source=\"replay\""));
            }
        }
    }
    for (const char* f : families) {
        auto& s = samples[f];
        std::sort(s.begin(), s.end());
        for (const std::string& line : s) out << line << "\n";
    }
    if (!result.particle_reports.empty()) {
        out << "# live particles per vessel and emitter under waked's log clock (--clock log, "
               "built-in classes, seed 1), every "
            << report_ticks << " ticks and at the log's end\n";
        for (const std::string& line : result.particle_reports) out << line << "\n";
    }
    return out.str();
}

const Vessel* find_vessel(const wake::v1::FleetState& fleet, const std::string& key) {
    for (const Vessel& v : fleet.vessels()) {
        if (v.key() == key) return &v;
    }
    return nullptr;
}

std::optional<double> metric_value(const std::string& body, const std::string& prefix) {
    std::istringstream in{body};
    for (std::string line; std::getline(in, line);) {
        if (line.rfind(prefix, 0) != 0) continue;
        const auto space = line.rfind(' ');
        if (space == std::string::npos) return std::nullopt;
        try {
            return std::stod(line.substr(space + 1));
        } catch (const std::exception&) {
            return std::nullopt;
        }
    }
    return std::nullopt;
}

}  // namespace wake::replay
