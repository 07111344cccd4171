// wake-bridge-sim as a Modbus gateway, end to end: the real binary serving a hermetic scenario
// over loopback TCP (port 0, the bound port read from its readiness line) and over a socat pty
// pair (the pty names read from socat's own lines), read by mbpoll, a Modbus master written
// apart from this code. The registers are checked against values worked out here from the
// scenario (and, for the floats, laid out by Python's struct), the faults by what mbpoll sees
// and by the simulator's summary line; its start-up refusals, the other outputs' beside the
// Modbus ones. No sleeps: every wait is for a line, a reply or an exit.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "modbus_faults.hpp"
#include "process.hpp"
#include "pty_pair.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using wake::testing::Process;
using wake::testing::Read;

const std::string bridge_sim_bin = WAKE_BRIDGE_SIM_BIN;
const std::string mbpoll_bin = WAKE_MBPOLL;
const std::string socat_bin = WAKE_SOCAT;

// Two vessels that keep their course and speed, so that every register but the own ship's
// position holds one value for the whole run: the own ship at 12.3 kn on 123.45°, and a
// second vessel lying still on 271.5° (its position exact too).
constexpr const char* scenario_toml = R"(name = "modbus"
[origin]
lat = 51.95
lon = 4.05

[[vessel]]
id = "own"
name = "WAKE TEST"
mmsi = 244000001
length_m = 80
beam_m = 12.5
lat = 51.95
lon = 4.05
heading_deg = 123.45
speed_kn = 12.3

[[vessel]]
id = "still"
name = "STILL WATER"
mmsi = 244000002
length_m = 30
beam_m = 10
lat = 51.9512345
lon = 4.0412345
heading_deg = 271.5
speed_kn = 0
)";

// f32 in each word order. The own ship's heading and COG (123.45° = 0x42F6E666 as an IEEE 754
// single) and its SOG and STW (12.3 kn = 0x4144CCCD), its length in an input register (80 m =
// 0x42A00000), the still vessel's heading (271.5° = 0x4387C000): Python's
// struct.pack('>f', v).hex().
constexpr const char* floats_toml = R"(
[modbus.map.floats]
table = "holding"

[[modbus.map.floats.vessel]]
valid = { table = "coils", address = 0 }
heading_true = { address = 0, type = "f32", word_order = "ABCD" }
cog = { address = 2, type = "f32", word_order = "CDAB" }
sog = { address = 4, type = "f32", word_order = "BADC" }
stw = { address = 6, type = "f32", word_order = "DCBA" }
length = { address = 0, table = "input", type = "f32", word_order = "ABCD" }

[[modbus.map.floats.vessel]]
key = "still"
valid = { table = "coils", address = 1 }
heading_true = { address = 8, type = "f32", word_order = "CDAB" }
)";

/// A directory of this test's own, removed at the end.
class TempDir {
public:
    TempDir() {
        path_ =
            fs::temp_directory_path() / ("wake-bridge-sim-modbus-" + std::to_string(::getpid()) +
                                         "-" + std::to_string(counter_++));
        fs::create_directories(path_);
        std::ofstream{path_ / "scenario.toml"} << scenario_toml;
        std::ofstream{path_ / "maps.toml"} << floats_toml;
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
    }
    [[nodiscard]] std::string file(const std::string& name) const {
        return (path_ / name).string();
    }

private:
    fs::path path_;
    static inline int counter_ = 0;
};

/// The simulator started on the hermetic scenario, its readiness line read.
struct Sim {
    std::unique_ptr<Process> process;
    std::string ready;
    std::uint16_t port = 0;  ///< the Modbus TCP port bound, if any

    /// SIGTERM, then its summary line (the last line of its stderr) once it has exited 0.
    std::string stop() {
        process->signal(SIGTERM);
        std::string last;
        while (const auto line = process->read_line(10s)) last = *line;
        const auto status = process->wait_exit(10s);
        EXPECT_TRUE(status.has_value());
        if (status) {
            EXPECT_TRUE(WIFEXITED(*status));
            EXPECT_EQ(WEXITSTATUS(*status), 0);
        }
        return last;
    }
};

Sim start_sim(const TempDir& dir, std::vector<std::string> args) {
    std::vector<std::string> argv{bridge_sim_bin, "--scenario", dir.file("scenario.toml")};
    argv.insert(argv.end(), args.begin(), args.end());
    Sim s;
    s.process = std::make_unique<Process>(argv, std::string{}, Read::stderr_lines);
    const auto line = s.process->read_line(10s);
    EXPECT_TRUE(line.has_value()) << "no readiness line";
    if (!line) return s;
    s.ready = *line;
    std::smatch m;
    if (std::regex_search(s.ready, m, std::regex{R"( modbus-tcp://127\.0\.0\.1:(\d+) )"})) {
        s.port = static_cast<std::uint16_t>(std::stoi(m[1]));
    }
    return s;
}

/// A counter of the summary line ("modbus_tcp_requests"), or -1 if it has none.
long counter(const std::string& summary, const std::string& name) {
    std::smatch m;
    if (!std::regex_search(summary, m, std::regex{" " + name + "=(\\d+)"})) return -1;
    return std::stol(m[1]);
}

struct Output {
    int status = -1;
    std::string output;  // stdout and stderr
};

/// mbpoll with `args`, polling once; everything it prints.
Output mbpoll(const std::vector<std::string>& args) {
    std::string cmd = "'" + mbpoll_bin + "' -1";
    for (const std::string& a : args) cmd += " '" + a + "'";
    cmd += " 2>&1";
    Output r;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) return r;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
    r.status = ::pclose(p);
    return r;
}

/// mbpoll over TCP on `port`: `-a 1 -0` (PDU addresses) plus `args`.
Output mbpoll_tcp(std::uint16_t port, const std::vector<std::string>& args) {
    std::vector<std::string> all{"-m", "tcp", "-p", std::to_string(port), "-a", "1", "-0"};
    all.insert(all.end(), args.begin(), args.end());
    all.push_back("127.0.0.1");
    return mbpoll(all);
}

/// mbpoll over RTU on the pty `device` as slave `unit` at the simulator's defaults (19,200
/// bit/s, even parity), waiting 0.5 s for a reply: `-0` (PDU addresses) plus `args`.
Output mbpoll_rtu(const std::string& device, const char* unit,
                  const std::vector<std::string>& args) {
    std::vector<std::string> all{"-m", "rtu",  "-a", unit,  "-b", "19200",
                                 "-P", "even", "-o", "0.5", "-0"};
    all.insert(all.end(), args.begin(), args.end());
    all.push_back(device);
    return mbpoll(all);
}

/// The values mbpoll printed, in order (`[12]: 	0x3039` gives "0x3039").
std::vector<std::string> values_of(const Output& r) {
    std::vector<std::string> out;
    const std::regex value{R"(^\[(\d+)\]:\s+(\S+))"};
    std::size_t at = 0;
    while (at < r.output.size()) {
        const std::size_t nl = r.output.find('\n', at);
        const std::string line = r.output.substr(at, nl == std::string::npos ? nl : nl - at);
        at = nl == std::string::npos ? r.output.size() : nl + 1;
        std::smatch m;
        if (std::regex_search(line, m, value)) out.push_back(m[2]);
    }
    return out;
}

/// `count` holding registers from `address` in hex.
std::vector<std::string> hex_registers(std::uint16_t port, int address, int count,
                                       const char* type = "4:hex") {
    const Output r =
        mbpoll_tcp(port, {"-t", type, "-r", std::to_string(address), "-c", std::to_string(count)});
    EXPECT_EQ(r.status, 0) << r.output;
    return values_of(r);
}

std::vector<long> numbers(const std::vector<std::string>& texts) {
    std::vector<long> out;
    for (const std::string& t : texts) out.push_back(std::stol(t, nullptr, 0));
    return out;
}

/// The ASCII of registers given in hex, the first character in the high byte.
std::string text_of(const std::vector<std::string>& hex) {
    std::string s;
    for (const long w : numbers(hex)) {
        s.push_back(static_cast<char>(w >> 8));
        s.push_back(static_cast<char>(w & 0xFF));
    }
    return s;
}

void expect_tools() {
    ASSERT_TRUE(fs::exists(mbpoll_bin)) << "mbpoll not found (tools/wake.sh installs it)";
    ASSERT_TRUE(fs::exists(socat_bin)) << "socat not found (tools/wake.sh installs it)";
}

}  // namespace

TEST(BridgeSimModbus, ServesTheDefaultMapOverTcp) {
    expect_tools();
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0"});
    ASSERT_NE(sim.port, 0) << sim.ready;
    EXPECT_NE(sim.ready.find(" modbus-map=default modbus-served=2 "), std::string::npos)
        << sim.ready;

    // Coils 0..3: the own ship's block and the still vessel's (modbus-1) valid, the two others
    // empty.
    const Output coils = mbpoll_tcp(sim.port, {"-t", "0", "-r", "0", "-c", "4"});
    ASSERT_EQ(coils.status, 0) << coils.output;
    EXPECT_EQ(values_of(coils), (std::vector<std::string>{"1", "1", "0", "0"}));

    // The own ship (registers 0..24). Its position moves (12.3 kn is about 6 m/s): within
    // 0.01° of where it started. The rest holds still.
    const Output position = mbpoll_tcp(sim.port, {"-t", "4:int", "-B", "-r", "0", "-c", "2"});
    ASSERT_EQ(position.status, 0) << position.output;
    const std::vector<long> latlon = numbers(values_of(position));
    ASSERT_EQ(latlon.size(), 2U) << position.output;
    EXPECT_NEAR(static_cast<double>(latlon[0]) * 1e-7, 51.95, 0.01);
    EXPECT_NEAR(static_cast<double>(latlon[1]) * 1e-7, 4.05, 0.01);
    // Heading, magnetic heading, variation, COG (0.01°), SOG, STW (0.01 kn), rate of turn
    // (0.1 deg/min), length, beam (0.1 m).
    EXPECT_EQ(numbers(hex_registers(sim.port, 4, 9)),
              (std::vector<long>{12345, 12345, 0, 12345, 1230, 1230, 0, 800, 125}));
    const Output mmsi = mbpoll_tcp(sim.port, {"-t", "4:int", "-B", "-r", "13", "-c", "1"});
    EXPECT_EQ(values_of(mmsi), (std::vector<std::string>{"244000001"})) << mmsi.output;
    EXPECT_EQ(text_of(hex_registers(sim.port, 15, 10)), "WAKE TEST           ");

    // The still vessel (25..49): its position exact to the register's 1e-7°.
    const Output still = mbpoll_tcp(sim.port, {"-t", "4:int", "-B", "-r", "25", "-c", "2"});
    const std::vector<long> still_latlon = numbers(values_of(still));
    ASSERT_EQ(still_latlon.size(), 2U) << still.output;
    EXPECT_LE(std::labs(still_latlon[0] - 519512345), 1);
    EXPECT_LE(std::labs(still_latlon[1] - 40412345), 1);
    EXPECT_EQ(numbers(hex_registers(sim.port, 29, 9)),
              (std::vector<long>{27150, 27150, 0, 27150, 0, 0, 0, 300, 100}));
    EXPECT_EQ(text_of(hex_registers(sim.port, 40, 10)), "STILL WATER         ");

    // modbus-2 (50..74) has no vessel: the not-available sentinels, the name blank.
    EXPECT_EQ(hex_registers(sim.port, 50, 25),
              (std::vector<std::string>{"0x7FFF", "0xFFFF", "0x7FFF", "0xFFFF", "0xFFFF",
                                        "0xFFFF", "0x7FFF", "0xFFFF", "0xFFFF", "0xFFFF",
                                        "0x7FFF", "0xFFFF", "0xFFFF", "0x0000", "0x0000",
                                        "0x2020", "0x2020", "0x2020", "0x2020", "0x2020",
                                        "0x2020", "0x2020", "0x2020", "0x2020", "0x2020"}));

    // Past the map's last register: libmodbus's exception 2, illegal data address.
    const Output past = mbpoll_tcp(sim.port, {"-t", "4", "-r", "100", "-c", "1"});
    EXPECT_NE(past.output.find("Illegal data address"), std::string::npos) << past.output;
    // A write is refused: the registers are the simulator's.
    const Output written = mbpoll({"-m", "tcp", "-p", std::to_string(sim.port), "-a", "1", "-0",
                                   "-t", "4", "-r", "4", "127.0.0.1", "1"});
    EXPECT_NE(written.output.find("Illegal function"), std::string::npos) << written.output;

    const std::string summary = sim.stop();
    // One connection and one request for each mbpoll above.
    EXPECT_EQ(counter(summary, "modbus_tcp_requests"), 11) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_replies"), 11) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_clients"), 11) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_silent"), 0) << summary;
}

TEST(BridgeSimModbus, ServesFloatsInEveryWordOrderFromAMapsFile) {
    expect_tools();
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0", "--modbus-maps", dir.file("maps.toml"),
                              "--modbus-map", "floats"});
    ASSERT_NE(sim.port, 0) << sim.ready;
    EXPECT_NE(sim.ready.find(" modbus-map=floats modbus-served=2 "), std::string::npos)
        << sim.ready;
    // mbpoll decodes ABCD (-B) and CDAB (its default) itself.
    const Output abcd = mbpoll_tcp(sim.port, {"-t", "4:float", "-B", "-r", "0", "-c", "1"});
    ASSERT_EQ(values_of(abcd).size(), 1U) << abcd.output;
    EXPECT_FLOAT_EQ(std::stof(values_of(abcd)[0]), 123.45F);
    const Output cdab = mbpoll_tcp(sim.port, {"-t", "4:float", "-r", "2", "-c", "1"});
    ASSERT_EQ(values_of(cdab).size(), 1U) << cdab.output;
    EXPECT_FLOAT_EQ(std::stof(values_of(cdab)[0]), 123.45F);
    // All four orders as registers: 0x42F6E666 as ABCD and CDAB, 0x4144CCCD as BADC and DCBA.
    EXPECT_EQ(hex_registers(sim.port, 0, 8),
              (std::vector<std::string>{"0x42F6", "0xE666", "0xE666", "0x42F6", "0x4441", "0xCDCC",
                                        "0xCDCC", "0x4441"}));
    // An input register (function 4), and the still vessel's heading in CDAB.
    EXPECT_EQ(hex_registers(sim.port, 0, 2, "3:hex"),
              (std::vector<std::string>{"0x42A0", "0x0000"}));
    const Output still = mbpoll_tcp(sim.port, {"-t", "4:float", "-r", "8", "-c", "1"});
    ASSERT_EQ(values_of(still).size(), 1U) << still.output;
    EXPECT_FLOAT_EQ(std::stof(values_of(still)[0]), 271.5F);
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_tcp_replies"), 5) << summary;
}

namespace {

/// A raw Modbus TCP client: a read of one holding register a request, MBAP header and all
/// (Messaging on TCP/IP Implementation Guide v1.0b §3.1.3), so that many connections can be
/// held open at once.
class RawClient {
public:
    explicit RawClient(std::uint16_t port) {
        fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(port);
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        timeval tv{10, 0};  // a bound on every read, not a wait for anything
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    }
    ~RawClient() {
        if (fd_ >= 0) ::close(fd_);
    }
    RawClient(const RawClient&) = delete;
    RawClient& operator=(const RawClient&) = delete;

    [[nodiscard]] bool connected() const noexcept { return connected_; }

    /// Sends a read of holding register `address` with transaction id `tid`.
    void request(std::uint16_t tid, std::uint16_t address) const {
        const std::uint8_t req[12] = {static_cast<std::uint8_t>(tid >> 8),
                                      static_cast<std::uint8_t>(tid & 0xFF),
                                      0,
                                      0,
                                      0,
                                      6,
                                      1,
                                      3,
                                      static_cast<std::uint8_t>(address >> 8),
                                      static_cast<std::uint8_t>(address & 0xFF),
                                      0,
                                      1};
        EXPECT_EQ(::send(fd_, req, sizeof req, MSG_NOSIGNAL), 12);
    }

    /// The register of the reply to transaction `tid`, or nothing if the server closed the
    /// connection instead (-1 on anything else).
    std::optional<long> reply(std::uint16_t tid) const {
        std::uint8_t rsp[11];
        std::size_t got = 0;
        while (got < sizeof rsp) {
            const ssize_t n = ::recv(fd_, rsp + got, sizeof rsp - got, 0);
            if (n == 0 && got == 0) return std::nullopt;
            if (n <= 0) return -1;
            got += static_cast<std::size_t>(n);
        }
        if (rsp[0] != (tid >> 8) || rsp[1] != (tid & 0xFF) || rsp[7] != 3 || rsp[8] != 2) return -1;
        return rsp[9] << 8 | rsp[10];
    }

    /// Whether a reply is waiting to be read within `timeout`.
    [[nodiscard]] bool wait_readable(std::chrono::milliseconds timeout) const {
        pollfd p{fd_, POLLIN, 0};
        return ::poll(&p, 1, static_cast<int>(timeout.count())) > 0;
    }

    /// True once the server has closed the connection (a read of 0 bytes).
    [[nodiscard]] bool closed_by_server() const {
        std::uint8_t b = 0;
        return ::recv(fd_, &b, 1, 0) == 0;
    }

private:
    int fd_ = -1;
    bool connected_ = false;
};

}  // namespace

TEST(BridgeSimModbus, ServesEightTcpClientsAtOnceAndRefusesANinth) {
    expect_tools();
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0"});
    ASSERT_NE(sim.port, 0) << sim.ready;
    std::vector<std::unique_ptr<RawClient>> clients;
    for (int i = 0; i < 8; ++i) {
        clients.push_back(std::make_unique<RawClient>(sim.port));
        ASSERT_TRUE(clients.back()->connected());
    }
    // Requests on all eight before any reply is read: each is answered on its own connection.
    for (std::uint16_t i = 0; i < 8; ++i)
        clients[i]->request(static_cast<std::uint16_t>(100 + i), 4);
    for (std::uint16_t i = 0; i < 8; ++i) {
        EXPECT_EQ(clients[i]->reply(static_cast<std::uint16_t>(100 + i)), 12345) << "client " << i;
    }
    // The accept queue is first come, first served: the eight above are in, so a ninth is
    // accepted and closed.
    RawClient ninth{sim.port};
    ASSERT_TRUE(ninth.connected());
    EXPECT_TRUE(ninth.closed_by_server());
    // One of the eight gone, a newcomer is served (once the server has seen the close, which it
    // may see after the newcomer's connection: then that one is refused and the next tried).
    clients.pop_back();
    bool served = false;
    for (int attempt = 0; attempt < 100 && !served; ++attempt) {
        RawClient next{sim.port};
        ASSERT_TRUE(next.connected());
        next.request(7, 4);
        const std::optional<long> r = next.reply(7);
        if (r) {
            EXPECT_EQ(*r, 12345);
            served = true;
        }
    }
    EXPECT_TRUE(served);
    const std::string summary = sim.stop();
    EXPECT_GE(counter(summary, "modbus_tcp_refused"), 1) << summary;
    EXPECT_GE(counter(summary, "modbus_tcp_clients"), 9) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_requests"), counter(summary, "modbus_tcp_replies"))
        << summary;
}

TEST(BridgeSimModbus, TcpFaultsAsAClientSeesThem) {
    expect_tools();
    struct Case {
        const char* legend;
        const char* faults;
        const char* timeout_s;  // mbpoll's -o
        const char* mbpoll_says;
        const char* counter;
    };
    const Case cases[] = {
        {"exception with its code", "exception=1:6", "1", "Slave device or server is busy",
         "modbus_tcp_exceptions"},
        {"exception, code 4 by default", "exception=1", "1", "Slave device or server failure",
         "modbus_tcp_exceptions"},
        {"silent", "silent=1", "0.3", "Connection timed out", "modbus_tcp_silent"},
        {"drop", "drop=1", "1", "Connection reset by peer", "modbus_tcp_dropped"},
        // 1.5 s late for a client that waits 0.5 s.
        {"slow past the client's timeout", "slow=1500", "0.5", "Connection timed out",
         "modbus_tcp_slow"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.legend);
        TempDir dir;
        Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0", "--modbus-faults", c.faults});
        ASSERT_NE(sim.port, 0) << sim.ready;
        const Output r = mbpoll_tcp(sim.port, {"-o", c.timeout_s, "-t", "4", "-r", "4", "-c", "1"});
        EXPECT_NE(r.output.find(c.mbpoll_says), std::string::npos) << r.output;
        EXPECT_TRUE(values_of(r).empty()) << r.output;
        const std::string summary = sim.stop();
        EXPECT_EQ(counter(summary, c.counter), 1) << summary;
        EXPECT_EQ(counter(summary, "modbus_tcp_requests"), 1) << summary;
    }
    // A slow reply within the client's timeout is simply late.
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0", "--modbus-faults", "slow=100"});
    ASSERT_NE(sim.port, 0) << sim.ready;
    const Output r = mbpoll_tcp(sim.port, {"-o", "5", "-t", "4", "-r", "4", "-c", "1"});
    EXPECT_EQ(values_of(r), (std::vector<std::string>{"12345"})) << r.output;
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_tcp_slow"), 1) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_replies"), 1) << summary;
}

TEST(BridgeSimModbus, ASlowReplyHoldsUpNeitherAnotherClientNorItsOwnOrder) {
    expect_tools();
    // A seed whose first three draws make the first request slow and the next two not, found
    // with the simulator's own injector (the draws are its, not this test's to guess).
    const auto rates = wake::bridge_sim::parse_modbus_faults("slow=3000:0.5");
    ASSERT_TRUE(rates.has_value()) << rates.error().message;
    std::uint64_t seed = 0;
    for (std::uint64_t s = 1; s < 1000 && seed == 0; ++s) {
        wake::bridge_sim::ModbusFaultInjector f{*rates, s};
        const auto d1 = f.decide(true, false);
        const auto d2 = f.decide(true, false);
        const auto d3 = f.decide(true, false);
        if (d1.delay.count() > 0 && d2.delay.count() == 0 && d3.delay.count() == 0) seed = s;
    }
    ASSERT_NE(seed, 0U);
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0", "--modbus-faults", "slow=3000:0.5",
                              "--seed", std::to_string(seed)});
    ASSERT_NE(sim.port, 0) << sim.ready;
    RawClient a{sim.port};
    RawClient b{sim.port};
    ASSERT_TRUE(a.connected() && b.connected());
    // a's request is drawn first: a is accepted first (the accept queue is in order), and the
    // server reads its clients before accepting more, its clients in the order accepted.
    a.request(1, 4);  // the slow one
    b.request(2, 29);
    // b is answered while a's reply waits its 3 s: a server that slept on it would answer b
    // after a.
    EXPECT_EQ(b.reply(2), 27150);
    EXPECT_FALSE(a.wait_readable(0ms)) << "the slow reply came before the fast one";
    // a's second request, not slow itself, is answered after its first, in order.
    a.request(3, 4);
    EXPECT_EQ(a.reply(1), 12345);
    EXPECT_EQ(a.reply(3), 12345);
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_tcp_slow"), 1) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_replies"), 3) << summary;
}

TEST(BridgeSimModbus, SigusrOneSilencesTheGatewayAndSentAgainWakesIt) {
    expect_tools();
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0"});
    ASSERT_NE(sim.port, 0) << sim.ready;
    const std::vector<std::string> read{"-o", "0.3", "-t", "4", "-r", "4", "-c", "1"};
    EXPECT_EQ(values_of(mbpoll_tcp(sim.port, read)), (std::vector<std::string>{"12345"}));
    // A signal is delivered before the simulator next runs its own code, so it is in force for
    // the request sent after kill() returns.
    sim.process->signal(SIGUSR1);
    const Output silent = mbpoll_tcp(sim.port, read);
    EXPECT_NE(silent.output.find("Connection timed out"), std::string::npos) << silent.output;
    sim.process->signal(SIGUSR1);
    EXPECT_EQ(values_of(mbpoll_tcp(sim.port, read)), (std::vector<std::string>{"12345"}));
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_tcp_requests"), 3) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_silent"), 1) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_replies"), 2) << summary;
}

TEST(BridgeSimModbus, AGivenUnitIdMakesTheOthersGatewayExceptions) {
    expect_tools();
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-tcp", "127.0.0.1:0", "--modbus-unit", "7"});
    ASSERT_NE(sim.port, 0) << sim.ready;
    const auto read = [&](const char* unit) {
        return mbpoll({"-m", "tcp", "-p", std::to_string(sim.port), "-a", unit, "-0", "-t", "4",
                       "-r", "4", "-c", "1", "127.0.0.1"});
    };
    EXPECT_EQ(values_of(read("7")), (std::vector<std::string>{"12345"}));
    const Output other = read("1");
    EXPECT_NE(other.output.find("Target device failed to respond"), std::string::npos)
        << other.output;
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_tcp_requests"), 1) << summary;
    EXPECT_EQ(counter(summary, "modbus_tcp_ignored"), 1) << summary;
}

TEST(BridgeSimModbus, ServesRtuOverAPtyPair) {
    expect_tools();
    wake::testing::PtyPair pty{socat_bin};
    ASSERT_FALSE(pty.b.empty()) << "socat gave no pty names";
    TempDir dir;
    Sim sim = start_sim(dir, {"--modbus-rtu", pty.a});
    EXPECT_NE(sim.ready.find(" modbus-rtu:" + pty.a + " "), std::string::npos) << sim.ready;
    const auto read = [&](const char* unit, const char* type, const char* address,
                          const char* count) {
        return mbpoll_rtu(pty.b, unit, {"-t", type, "-r", address, "-c", count});
    };
    const Output regs = read("1", "4", "4", "9");
    EXPECT_EQ(numbers(values_of(regs)),
              (std::vector<long>{12345, 12345, 0, 12345, 1230, 1230, 0, 800, 125}))
        << regs.output;
    const Output coils = read("1", "0", "0", "4");
    EXPECT_EQ(values_of(coils), (std::vector<std::string>{"1", "1", "0", "0"})) << coils.output;
    // Another slave's frame is not for this one: no reply at all.
    const Output other = read("2", "4", "4", "1");
    EXPECT_NE(other.output.find("Connection timed out"), std::string::npos) << other.output;
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_rtu_requests"), 2) << summary;
    EXPECT_EQ(counter(summary, "modbus_rtu_replies"), 2) << summary;
    EXPECT_EQ(counter(summary, "modbus_rtu_ignored"), 1) << summary;
}

TEST(BridgeSimModbus, RtuRepliesWithABadCrcAreRejectedByTheMaster) {
    expect_tools();
    wake::testing::PtyPair pty{socat_bin};
    ASSERT_FALSE(pty.b.empty()) << "socat gave no pty names";
    TempDir dir;
    Sim sim =
        start_sim(dir, {"--modbus-rtu", pty.a, "--modbus-unit", "17", "--modbus-faults", "crc=1"});
    const Output r = mbpoll_rtu(pty.b, "17", {"-t", "4", "-r", "4", "-c", "1"});
    EXPECT_NE(r.output.find("Invalid CRC"), std::string::npos) << r.output;
    EXPECT_TRUE(values_of(r).empty()) << r.output;
    const std::string summary = sim.stop();
    EXPECT_EQ(counter(summary, "modbus_rtu_bad_crc"), 1) << summary;
    EXPECT_EQ(counter(summary, "modbus_rtu_replies"), 1) << summary;
}

namespace {

/// A start-up the simulator refuses: its line holds `message` and it exits 2, before serving.
struct Refusal {
    const char* legend;
    std::vector<std::string> args;
    const char* message;
};

void expect_refusals(const std::vector<Refusal>& cases) {
    TempDir dir;
    for (const Refusal& c : cases) {
        SCOPED_TRACE(c.legend);
        Sim sim = start_sim(dir, c.args);
        EXPECT_NE(sim.ready.find(c.message), std::string::npos) << sim.ready;
        const auto status = sim.process->wait_exit(10s);
        ASSERT_TRUE(status.has_value());
        EXPECT_EQ(WEXITSTATUS(*status), 2);
    }
}

}  // namespace

TEST(BridgeSimModbus, StartUpErrorsStopBeforeServing) {
    expect_refusals({
        {"no such map",
         {"--modbus-tcp", "127.0.0.1:0", "--modbus-map", "nope"},
         "--modbus-map: no map 'nope' (there are: default)"},
        {"bad fault spec",
         {"--modbus-tcp", "127.0.0.1:0", "--modbus-faults", "slow=0"},
         "--modbus-faults: 'slow' needs a delay of 1..60000 ms, got '0'"},
        {"no host", {"--modbus-tcp", ":1502"}, "give the address to listen on"},
        {"no port", {"--modbus-tcp", "127.0.0.1"}, "missing :PORT after the host"},
        {"no such device", {"--modbus-rtu", "/nonexistent/tty"}, "--modbus-rtu: /nonexistent/tty"},
        {"an RTU address out of 1..247",
         {"--modbus-rtu", "/nonexistent/tty", "--modbus-unit", "0"},
         "--modbus-unit: an RTU slave address is 1..247, got 0"},
        {"a Modbus option without a Modbus output",
         {"--candump", "-", "--seconds", "1", "--modbus-unit", "3"},
         "need --modbus-tcp or --modbus-rtu"},
    });
}

TEST(BridgeSimStartUp, UdpAndCandumpErrorsStopBeforeSending) {
    expect_refusals({
        {"bad fault spec",
         {"--udp", "127.0.0.1:9", "--faults", "drop=2"},
         "wake-bridge-sim: --faults: 'drop' needs a probability in [0, 1], got '2'"},
        {"unknown fault",
         {"--udp", "127.0.0.1:9", "--faults", "lose=0.1"},
         "wake-bridge-sim: --faults: unknown fault 'lose' (drop, corrupt, dup, reorder)"},
        {"no port", {"--udp", "127.0.0.1"}, "wake-bridge-sim: --udp: expected HOST:PORT, got"},
        {"a host name",
         {"--udp", "bridge:10110"},
         "wake-bridge-sim: --udp: host must be an IPv4 address or localhost, got 'bridge'"},
        {"no own ship of that id",
         {"--udp", "127.0.0.1:9", "--own", "nobody"},
         ": no vessel with id 'nobody' in the scenario"},
        {"a log that cannot be made",
         {"--candump", "/nonexistent/dir/frames.log", "--seconds", "1"},
         "wake-bridge-sim: --candump: /nonexistent/dir/frames.log: No such file or directory"},
    });
}
