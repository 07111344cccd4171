// waked as systemd runs it (packaging/systemd/waked.service), without systemd: the test plays
// the service manager. It binds the datagram socket that systemd would pass in NOTIFY_SOCKET
// and reads what sd_notify sends (READY=1 after the readiness line, RELOADING=1 then READY=1
// around SIGHUP, STOPPING=1 on SIGTERM), and it sets JOURNAL_STREAM to the device and inode of
// the file it gives waked as stderr, as systemd does for the journal's stream, to see each log
// line carry its syslog priority and no timestamp.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/ip/tcp.hpp>
#include <asio/write.hpp>

#include "waked_harness.hpp"

namespace wake::testing {
namespace {

using namespace std::chrono_literals;

/// The service manager's end of NOTIFY_SOCKET: an AF_UNIX datagram socket bound at a path.
class NotifySocket {
public:
    explicit NotifySocket(const std::filesystem::path& path) : path_(path.string()) {
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un addr{};
        addr.sun_family = AF_UNIX;
        if (fd_ < 0 || path_.size() >= sizeof addr.sun_path) return;
        std::memcpy(addr.sun_path, path_.c_str(), path_.size() + 1);
        if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
            ::close(fd_);
            fd_ = -1;
        }
    }
    ~NotifySocket() {
        if (fd_ >= 0) ::close(fd_);
    }
    NotifySocket(const NotifySocket&) = delete;
    NotifySocket& operator=(const NotifySocket&) = delete;

    [[nodiscard]] bool bound() const noexcept { return fd_ >= 0; }
    [[nodiscard]] std::string env() const { return "NOTIFY_SOCKET=" + path_; }

    /// The next datagram, or nothing by the deadline (0: only one already queued).
    std::optional<std::string> receive(std::chrono::milliseconds timeout) const {
        pollfd p{fd_, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
        char buf[4096];
        const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
        if (n < 0) return std::nullopt;
        return std::string(buf, static_cast<std::size_t>(n));
    }

private:
    std::string path_;
    int fd_ = -1;
};

/// Whether a notification holds `assignment` as one of its lines.
bool has_line(const std::string& message, const std::string& assignment) {
    std::istringstream in{message};
    std::string line;
    while (std::getline(in, line)) {
        if (line == assignment) return true;
    }
    return false;
}

/// The value of `NAME=` in a notification; empty if absent.
std::string value_of(const std::string& message, const std::string& name) {
    std::istringstream in{message};
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(name + "=", 0) == 0) return line.substr(name.size() + 1);
    }
    return {};
}

/// JOURNAL_STREAM for a file as systemd writes it for its stream: DEVICE:INODE in decimal.
std::string journal_stream_of(const std::filesystem::path& file, std::uint64_t inode_offset = 0) {
    struct stat st {};
    if (::stat(file.c_str(), &st) != 0) return "JOURNAL_STREAM=";
    return "JOURNAL_STREAM=" + std::to_string(static_cast<std::uint64_t>(st.st_dev)) + ":" +
           std::to_string(static_cast<std::uint64_t>(st.st_ino) + inode_offset);
}

std::vector<std::string> read_lines(const std::filesystem::path& file) {
    std::ifstream in{file};
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

bool any_line_is(const std::vector<std::string>& lines, const std::regex& pattern) {
    for (const std::string& l : lines) {
        if (std::regex_match(l, pattern)) return true;
    }
    return false;
}

std::string joined(const std::vector<std::string>& lines) {
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    return out;
}

/// Stops `w` with SIGTERM, expects the exit status 0 that should end it, and returns the lines
/// of its stderr.log.
std::vector<std::string> stop_and_read_stderr(WakedProcess& w) {
    w.proc->signal(SIGTERM);
    const auto status = w.proc->wait_exit(10s);
    EXPECT_TRUE(status && WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
    return read_lines(w.dir / "stderr.log");
}

/// Expects every one of `lines` to match `pattern`, naming each that does not.
void expect_every_line(const std::vector<std::string>& lines, const std::regex& pattern) {
    EXPECT_FALSE(lines.empty());
    for (const std::string& l : lines) {
        SCOPED_TRACE(l);
        EXPECT_TRUE(std::regex_match(l, pattern));
    }
}

constexpr const char* config = "log_interval_s = 0.5\n[origin]\nlat = 51.95\nlon = 4.05\n";
// Breaks the file at line 1 for a reload (or a start) to fail on.
constexpr const char* broken_config = "tick_hz = \"fast\"\n";

TEST(WakedService, NotifiesReadyReloadingAndStoppingAsTypeNotifyWants) {
    const auto dir = make_waked_dir();
    NotifySocket manager{dir / "notify"};
    ASSERT_TRUE(manager.bound());
    WakedProcess w = spawn_waked_in(dir, WAKED_BIN, config, {"udp://127.0.0.1:0"}, {manager.env()});
    w.keep_dir = true;

    // READY=1 comes once the readiness line is out (so it is there to read at once), with the
    // same line as its status.
    const auto ready = manager.receive(30s);
    ASSERT_TRUE(ready) << "no READY=1; see " << w.dir / "stderr.log";
    EXPECT_TRUE(has_line(*ready, "READY=1")) << *ready;
    ASSERT_TRUE(read_ready(w, 0ms)) << "READY=1 before the readiness line";
    EXPECT_EQ(
        value_of(*ready, "STATUS")
            .rfind("waked ready stream=tcp://127.0.0.1:" + std::to_string(w.stream_port) + " ", 0),
        0U)
        << *ready;

    // A reload, good: RELOADING=1 with the monotonic time systemd 253 wants, then READY=1.
    w.proc->signal(SIGHUP);
    const auto reloading = manager.receive(10s);
    ASSERT_TRUE(reloading) << "no RELOADING=1";
    EXPECT_TRUE(has_line(*reloading, "RELOADING=1")) << *reloading;
    EXPECT_TRUE(std::regex_match(value_of(*reloading, "MONOTONIC_USEC"), std::regex{"[1-9][0-9]*"}))
        << *reloading;
    const auto reloaded = manager.receive(10s);
    ASSERT_TRUE(reloaded) << "no READY=1 after the reload";
    EXPECT_TRUE(has_line(*reloaded, "READY=1")) << *reloaded;
    EXPECT_NE(value_of(*reloaded, "STATUS").find("SIGHUP: reloaded "), std::string::npos)
        << *reloaded;

    // A reload that fails keeps the running configuration: ready again all the same.
    std::ofstream{w.dir / "waked.toml"} << broken_config;
    w.proc->signal(SIGHUP);
    const auto reloading_again = manager.receive(10s);
    ASSERT_TRUE(reloading_again);
    EXPECT_TRUE(has_line(*reloading_again, "RELOADING=1")) << *reloading_again;
    const auto kept = manager.receive(10s);
    ASSERT_TRUE(kept);
    EXPECT_TRUE(has_line(*kept, "READY=1")) << *kept;
    EXPECT_NE(value_of(*kept, "STATUS").find("SIGHUP: reload failed, running configuration kept: "),
              std::string::npos)
        << *kept;

    w.proc->signal(SIGTERM);
    const auto stopping = manager.receive(10s);
    ASSERT_TRUE(stopping) << "no STOPPING=1";
    EXPECT_TRUE(has_line(*stopping, "STOPPING=1")) << *stopping;
    const auto status = w.proc->wait_exit(10s);
    ASSERT_TRUE(status);
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 0);
    // Gone: anything else it sent would be queued by now.
    EXPECT_FALSE(manager.receive(0ms));
    w.keep_dir = ::testing::Test::HasFailure();
}

TEST(WakedService, NeverNotifiesReadyWhenItCannotStart) {
    const auto dir = make_waked_dir();
    NotifySocket manager{dir / "notify"};
    ASSERT_TRUE(manager.bound());
    WakedProcess w = start_waked_in(dir, WAKED_BIN, broken_config, {}, {manager.env()});
    w.keep_dir = true;
    EXPECT_EQ(w.stream_port, 0);
    const auto status = w.proc->wait_exit(10s);
    ASSERT_TRUE(status);
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2);
    // systemd takes an exit before READY=1 as a failed start: nothing may say otherwise.
    EXPECT_FALSE(manager.receive(0ms));
    w.keep_dir = ::testing::Test::HasFailure();
}

/// Sends bytes no client message starts with (a size varint of more than 5 bytes), which the
/// stream logs as a warning when it closes the connection.
void send_garbage(std::uint16_t stream_port) {
    asio::io_context io;
    asio::ip::tcp::socket s{io};
    s.connect({asio::ip::address_v4::loopback(), stream_port});
    const std::string garbage(8, '\xFF');
    asio::write(s, asio::buffer(garbage));
    std::error_code ec;
    char buf[64];
    while (!ec) (void)s.read_some(asio::buffer(buf), ec);  // until the server closes it
}

TEST(WakedService, LinesCarryTheirSyslogPriorityAndNoTimestampWhenStderrIsTheJournal) {
    const auto dir = make_waked_dir();
    const auto stderr_file = dir / "stderr.log";
    std::ofstream{stderr_file}.close();  // the inode JOURNAL_STREAM names; waked's open keeps it
    NotifySocket manager{dir / "notify"};
    ASSERT_TRUE(manager.bound());
    WakedProcess w = start_waked_in(dir, WAKED_BIN, config, {"udp://127.0.0.1:0"},
                                    {manager.env(), journal_stream_of(stderr_file)});
    w.keep_dir = true;
    ASSERT_NE(w.stream_port, 0) << "no readiness line; see " << stderr_file;
    ASSERT_TRUE(manager.receive(10s));  // READY=1

    // A warning: a client sending garbage.
    send_garbage(w.stream_port);
    // An info line (a reload) and an error (a reload that fails); READY=1 follows each once its
    // line is written.
    w.proc->signal(SIGHUP);
    ASSERT_TRUE(manager.receive(10s));
    ASSERT_TRUE(manager.receive(10s));
    std::ofstream{w.dir / "waked.toml"} << broken_config;
    w.proc->signal(SIGHUP);
    ASSERT_TRUE(manager.receive(10s));
    ASSERT_TRUE(manager.receive(10s));
    const std::vector<std::string> lines = stop_and_read_stderr(w);
    // A priority and the message at once: no "[2026-…] [waked] [info]" of spdlog's.
    expect_every_line(lines, std::regex{R"(<[2-7]>[^<\[ ].*)"});
    const std::string all = joined(lines);
    EXPECT_TRUE(
        any_line_is(lines, std::regex{R"(<4>stream: client 1 \(.*\) disconnected: bad_varint.*)"}))
        << all;
    EXPECT_TRUE(any_line_is(lines, std::regex{R"(<6>SIGHUP: reloaded .*waked\.toml .*)"})) << all;
    EXPECT_TRUE(any_line_is(lines, std::regex{R"(<3>SIGHUP: .*waked\.toml:1.*tick_hz.*)"})) << all;
    EXPECT_TRUE(any_line_is(lines, std::regex{R"(<6>signal 15: stopping)"})) << all;
    EXPECT_TRUE(any_line_is(lines, std::regex{R"(<6>stopped)"})) << all;
    w.keep_dir = ::testing::Test::HasFailure();
}

TEST(WakedService, ConfigurationErrorsAtStartCarryTheErrorPriorityInTheJournal) {
    const auto dir = make_waked_dir();
    const auto stderr_file = dir / "stderr.log";
    std::ofstream{stderr_file}.close();
    WakedProcess w =
        start_waked_in(dir, WAKED_BIN, broken_config, {}, {journal_stream_of(stderr_file)});
    w.keep_dir = true;
    const auto status = w.proc->wait_exit(10s);
    ASSERT_TRUE(status);
    EXPECT_TRUE(WIFEXITED(*status) && WEXITSTATUS(*status) == 2);
    const std::vector<std::string> lines = read_lines(stderr_file);
    ASSERT_EQ(lines.size(), 1U) << joined(lines);
    EXPECT_TRUE(std::regex_match(lines[0], std::regex{R"(<3>.*waked\.toml:1: tick_hz: .*)"}))
        << lines[0];
    w.keep_dir = ::testing::Test::HasFailure();
}

TEST(WakedService, KeepsItsOwnFormatWhereJournalStreamNamesAnotherFile) {
    // stderr redirected to a file by whoever started waked inside a unit: JOURNAL_STREAM is
    // inherited but names the journal's socket, not this file.
    const auto dir = make_waked_dir();
    const auto stderr_file = dir / "stderr.log";
    std::ofstream{stderr_file}.close();
    WakedProcess w = start_waked_in(dir, WAKED_BIN, config, {"udp://127.0.0.1:0"},
                                    {journal_stream_of(stderr_file, 1)});
    w.keep_dir = true;
    ASSERT_NE(w.stream_port, 0) << "no readiness line; see " << stderr_file;
    const std::vector<std::string> lines = stop_and_read_stderr(w);
    expect_every_line(
        lines, std::regex{R"(\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[waked\] \[\w+\] .*)"});
    EXPECT_TRUE(any_line_is(lines, std::regex{R"(.*\[info\] stopped)"})) << joined(lines);
    w.keep_dir = ::testing::Test::HasFailure();
}

}  // namespace
}  // namespace wake::testing
