// What the waked integration tests and the benchmarks share: starting the real daemon on
// ephemeral loopback ports and reading its readiness line, the own-ship NMEA 0183 they feed it,
// and reading its metrics.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/write.hpp>

#include "codec/framing.hpp"
#include "process.hpp"

namespace wake::testing {

/// `$body*hh` with its checksum (XOR of the characters between `$` and `*`) and CRLF.
inline std::string nmea_sentence(const std::string& body) {
    const unsigned c = codec::nmea::checksum(body);
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02X", c);
    return "$" + body + "*" + hex + "\r\n";
}

/// One own-ship datagram: position (GGA), true heading (HDT), speed through water (VHW) and
/// rate of turn (ROT), at the origin both tests and benchmark configure.
inline std::string own_ship_datagram(double heading_deg, double speed_kn) {
    char hdt[64];
    std::snprintf(hdt, sizeof hdt, "HEHDT,%.1f,T", heading_deg);
    char vhw[96];
    std::snprintf(vhw, sizeof vhw, "VDVHW,%.1f,T,,M,%.1f,N,%.1f,K", heading_deg, speed_kn,
                  speed_kn * 1.852);
    return nmea_sentence("GPGGA,120000.00,5157.0000,N,00403.0000,E,1,08,0.9,1.0,M,47.0,M,,") +
           nmea_sentence(hdt) + nmea_sentence(vhw) + nmea_sentence("TIROT,0.0,A");
}

/// Metres between two nearby fixes (an equirectangular approximation, ample over metres).
inline double metres_between(double lat1, double lon1, double lat2, double lon2) {
    constexpr double m_per_deg = 111'320.0;
    const double dn = (lat2 - lat1) * m_per_deg;
    const double de = (lon2 - lon1) * m_per_deg * std::cos(lat1 * M_PI / 180.0);
    return std::hypot(dn, de);
}

/// Resident memory and its peak (VmRSS, VmHWM of /proc/PID/status), in bytes.
struct Memory {
    double rss = 0, peak = 0;
};
inline Memory memory_of(pid_t pid) {
    std::ifstream in{"/proc/" + std::to_string(pid) + "/status"};
    Memory m;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream fields{line};
        std::string name;
        double kb = 0;
        fields >> name >> kb;
        if (name == "VmRSS:") m.rss = kb * 1024;
        if (name == "VmHWM:") m.peak = kb * 1024;
    }
    return m;
}

/// The body of `GET path` (HTTP/1.0, status line and headers included) from a loopback port.
inline std::string http_get(std::uint16_t port, const std::string& path) {
    asio::io_context io;
    asio::ip::tcp::socket s{io};
    s.connect({asio::ip::address_v4::loopback(), port});
    const std::string req = "GET " + path + " HTTP/1.0\r\n\r\n";
    asio::write(s, asio::buffer(req));
    std::string out;
    std::error_code ec;
    char buf[8192];
    for (;;) {
        const std::size_t n = s.read_some(asio::buffer(buf), ec);
        out.append(buf, n);
        if (ec) break;
    }
    return out;
}

/// A metric's value from a /metrics body: the first sample whose name and labels contain
/// `match`; NaN if none.
inline double metric(const std::string& body, const std::string& match) {
    std::istringstream in{body};
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (line.rfind(match, 0) == 0 ||
            (line.find(match) != std::string::npos && line.find('{') < line.find(match))) {
            return std::stod(line.substr(line.rfind(' ') + 1));
        }
    }
    return std::nan("");
}

/// The sum of every sample in a /metrics body whose line begins with `prefix`
/// ("wake_modbus_polls_total{": that family over all its sources); 0 if none.
inline double metric_sum(const std::string& body, const std::string& prefix) {
    std::istringstream in{body};
    std::string line;
    double sum = 0.0;
    while (std::getline(in, line)) {
        if (line.rfind(prefix, 0) == 0) sum += std::stod(line.substr(line.rfind(' ') + 1));
    }
    return sum;
}

/// Reads /metrics until waked has counted `datagrams` datagrams on its (first) source and its
/// tick has taken every observation they carried: each source receives on a thread of its own
/// and queues what it decodes for the next tick, so a datagram counted is tracked only once
/// wake_source_queue_depth is back to 0 (metrics are served between ticks, and a datagram is
/// counted once its observations are queued). False by the deadline.
inline bool wait_taken(std::uint16_t metrics_port, double datagrams,
                       std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        const std::string body = http_get(metrics_port, "/metrics");
        if (metric(body, "wake_datagrams_total{") >= datagrams &&
            metric(body, "wake_source_queue_depth{") == 0.0) {
            return true;
        }
    }
    return false;
}

/// A running waked and where it listens; ports stay 0 if no readiness line came. Going out of
/// scope it stops the process (Process: by PID) and removes `dir`, unless told to keep it.
struct WakedProcess {
    std::unique_ptr<Process> proc;
    std::uint16_t stream_port = 0;
    std::uint16_t source_port = 0;
    std::uint16_t metrics_port = 0;
    std::string outputs;        ///< the readiness line's outputs= (comma-separated URIs)
    std::string sources;        ///< the readiness line's sources= (comma-separated, as bound)
    std::filesystem::path dir;  ///< its configuration and stderr.log
    bool keep_dir = false;      ///< set where something went wrong, to look at the log after

    WakedProcess() = default;
    WakedProcess(WakedProcess&& o) noexcept
        : proc(std::move(o.proc)),
          stream_port(o.stream_port),
          source_port(o.source_port),
          metrics_port(o.metrics_port),
          outputs(std::move(o.outputs)),
          sources(std::move(o.sources)),
          dir(std::move(o.dir)),
          keep_dir(o.keep_dir) {
        o.dir.clear();
    }
    WakedProcess& operator=(WakedProcess&&) = delete;
    WakedProcess(const WakedProcess&) = delete;
    WakedProcess& operator=(const WakedProcess&) = delete;
    ~WakedProcess() {
        proc.reset();
        if (keep_dir || dir.empty()) return;
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
    }
};

/// A fresh directory for one waked's configuration and stderr.log (WakedProcess::dir).
inline std::filesystem::path make_waked_dir() {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("waked-" + std::to_string(::getpid()) + "-" + std::to_string(std::rand()));
    std::filesystem::create_directories(dir);
    return dir;
}

/// Starts `waked_bin` in `dir` (make_waked_dir) with the configuration `config` (written there
/// as given), `sources` on the command line (source_port is the first udp:// one's), stream and
/// metrics on ephemeral loopback ports, and `env` ("NAME=VALUE" each) on top of this process's
/// environment; read_ready() reads its readiness line.
inline WakedProcess spawn_waked_in(const std::filesystem::path& dir, const std::string& waked_bin,
                                   const std::string& config,
                                   const std::vector<std::string>& sources,
                                   const std::vector<std::string>& env = {}) {
    WakedProcess w;
    w.dir = dir;
    const auto cfg = w.dir / "waked.toml";
    std::ofstream{cfg} << config;
    std::vector<std::string> argv{waked_bin, "--config", cfg.string()};
    for (const std::string& s : sources) {
        argv.emplace_back("--source");
        argv.push_back(s);
    }
    for (const char* a : {"--stream", "tcp://127.0.0.1:0", "--metrics", "http://127.0.0.1:0"}) {
        argv.emplace_back(a);
    }
    w.proc =
        std::make_unique<Process>(argv, (w.dir / "stderr.log").string(), Read::stdout_lines, env);
    return w;
}

/// Reads the readiness line of a waked spawn_waked_in started, within `timeout`, into its
/// ports; false (and the ports left 0) if none came or it was not one.
inline bool read_ready(WakedProcess& w, std::chrono::milliseconds timeout) {
    const auto line = w.proc->read_line(timeout);
    if (!line) return false;
    const std::regex ready{R"(^waked ready stream=tcp://127\.0\.0\.1:(\d+) sources=(\S+) )"
                           R"(metrics=http://127\.0\.0\.1:(\d+)(?: outputs=(\S+))?$)"};
    const std::regex udp{R"((?:^|,)udp://127\.0\.0\.1:(\d+)(?:,|$))"};
    std::smatch m;
    if (!std::regex_match(*line, m, ready)) return false;
    w.stream_port = static_cast<std::uint16_t>(std::stoi(m[1]));
    w.metrics_port = static_cast<std::uint16_t>(std::stoi(m[3]));
    w.outputs = m[4];
    w.sources = m[2];
    const std::string bound = m[2];
    std::smatch p;
    if (std::regex_search(bound, p, udp)) {
        w.source_port = static_cast<std::uint16_t>(std::stoi(p[1]));
    }
    return true;
}

/// spawn_waked_in, then its readiness line.
inline WakedProcess start_waked_in(const std::filesystem::path& dir, const std::string& waked_bin,
                                   const std::string& config,
                                   const std::vector<std::string>& sources,
                                   const std::vector<std::string>& env = {}) {
    using namespace std::chrono_literals;
    WakedProcess w = spawn_waked_in(dir, waked_bin, config, sources, env);
    // Slow machines (an emulated VM runs the CAN tests) take a while to start it.
    (void)read_ready(w, 30s);
    return w;
}

/// start_waked_in a directory of its own.
inline WakedProcess start_waked_with_sources(const std::string& waked_bin,
                                             const std::string& config,
                                             const std::vector<std::string>& sources) {
    return start_waked_in(make_waked_dir(), waked_bin, config, sources);
}

/// Starts `waked_bin` with the configuration `config` and one source (UDP on an ephemeral
/// loopback port unless `source` says otherwise); see start_waked_with_sources.
inline WakedProcess start_waked_with_config(const std::string& waked_bin, const std::string& config,
                                            const std::string& source = "udp://127.0.0.1:0") {
    return start_waked_with_sources(waked_bin, config, {source});
}

/// How waked ended on a configuration file: its exit status (none if it still ran after 5 s)
/// and what it wrote on stderr.
struct ConfigRun {
    std::optional<int> status;
    std::string stderr_text;
};

/// Runs `waked_bin --config DIR/bad.toml` with `text` as that file, until it exits (a bad
/// configuration stops it before anything opens).
inline ConfigRun run_waked_on_config(const std::string& waked_bin, const std::filesystem::path& dir,
                                     const std::string& text) {
    using namespace std::chrono_literals;
    std::ofstream{dir / "bad.toml"} << text;
    Process p{{waked_bin, "--config", (dir / "bad.toml").string()}, (dir / "err.log").string()};
    ConfigRun r;
    r.status = p.wait_exit(5s);
    std::ifstream err{dir / "err.log"};
    r.stderr_text.assign(std::istreambuf_iterator<char>{err}, {});
    return r;
}

/// start_waked_with_config with `extra_config` and the origin at 51.95 N 4.05 E.
inline WakedProcess start_waked(const std::string& waked_bin,
                                const std::string& extra_config = {}) {
    // The extra configuration first, so that it may set top-level keys as well as tables.
    return start_waked_with_config(waked_bin, "log_interval_s = 0.5\n" + extra_config +
                                                  "\n[origin]\nlat = 51.95\nlon = 4.05\n");
}

/// Datagrams to one loopback port through one socket (a flood sends thousands a second).
class UdpSender {
public:
    explicit UdpSender(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
        to_.sin_family = AF_INET;
        to_.sin_port = htons(port);
        to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    }
    ~UdpSender() { ::close(fd_); }
    UdpSender(const UdpSender&) = delete;
    UdpSender& operator=(const UdpSender&) = delete;
    /// False if the kernel refused it (loopback drops a datagram silently when the receiver's
    /// queue is full, so true does not mean received).
    bool send(const std::string& datagram) const {
        return ::sendto(fd_, datagram.data(), datagram.size(), 0,
                        reinterpret_cast<const sockaddr*>(&to_), sizeof to_) >= 0;
    }

private:
    int fd_;
    sockaddr_in to_{};
};

}  // namespace wake::testing
