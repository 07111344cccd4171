// What distributing wakes over DDS costs waked and its readers, against the TCP births stream,
// through real waked processes (docs/performance.md, "DDS distribution"). Three parts:
//
//   fanout    waked with the moving fleet of moving_fleet.hpp, readers added 0 → 1 → 4 → 16 in
//             each arm: DDS readers (DdsFeed, unicast births), DDS readers whose births come by
//             multicast (`?multicast=239.255.0.1`), and births-mode TCP clients. Per step: waked's
//             CPU seconds per tick (utime + stime of /proc/PID/stat over the ticks /metrics
//             counts), the bytes loopback carried a second (lo's tx bytes in /proc/net/dev,
//             in a network namespace of the benchmark's own), and what the readers lost.
//   latency   the probe vessel's heading changes from sendto() to the first FleetState_ of a
//             raw Fast DDS reader of rt/wake/fleet (every vessel's samples, as a render client
//             takes them), and to the first FleetState of a TCP probe in the same run.
//   failover  two waked on the same feed, EXCLUSIVE ownership strengths 10 and 5, liveliness
//             lease 0.25 s; a raw exclusive reader follows the probe vessel; the strong one is
//             killed with SIGKILL and the gap from its last sample to the standby's first
//             (told apart by clock_id) is timed; a new strong one takes over and the round
//             repeats.
//
// Readers run at nice 19 (render clients have machines of their own; here they take what waked
// leaves), the instrument (the sender, the probes' readers) at SCHED_FIFO 50 where permitted.
// Unless `--netns false`, the program first moves into a network namespace of its own
// (unshare(CLONE_NEWNET), root only) with lo up and a multicast route on it, so that lo's
// counters hold only what it and its waked send and nothing leaves the machine.
//
// Run: build/release/tests/bench/wake-bench-dds [--parts fanout,latency,failover]
//      [--vessels 1000] [--readers 0,1,4,16] [--warm 10] [--settle 3] [--duration 10]
//      [--latency-duration 20] [--failovers 5] [--failover-vessels N] [--netns true|false]
//      [--multicast true|false] [--waked PATH]
#include <CLI/CLI.hpp>

#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "dds/dds_feed.hpp"
#include "dds/dds_uri.hpp"
#include "dds/participant.hpp"
#include "figures.hpp"
#include "moving_fleet.hpp"
#include "wake/v1/wake.h"
#include "waked_harness.hpp"

namespace {

using namespace std::chrono_literals;
using wake::bench::Clock;
using wake::bench::cpu_seconds;
using wake::bench::percentile;
using wake::bench::seconds_since;
namespace fdds = eprosima::fastdds::dds;
namespace msgs = wake_msgs::msg::dds_;

constexpr double period_ms = 1e3 / 60.0;

const char* verdict(bool met) {
    return met ? "met" : "NOT met";
}

/// Bytes lo has sent: the first "transmit" column of its line in /proc/net/dev.
double tx_bytes(const std::string& interface = "lo") {
    std::ifstream in{"/proc/net/dev"};
    std::string line;
    while (std::getline(in, line)) {
        const std::size_t colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string name = line.substr(0, colon);
        name.erase(0, name.find_first_not_of(' '));
        if (name != interface) continue;
        std::istringstream fields{line.substr(colon + 1)};
        double v = 0.0;
        for (int i = 0; i < 9 && fields >> v; ++i) {
        }
        return v;
    }
    return std::nan("");
}

/// UDP datagrams the kernel dropped for a full receive buffer (RcvbufErrors of the Udp line in
/// /proc/net/snmp, per network namespace): a reader that did not take its socket's datagrams
/// in time.
double udp_receive_buffer_errors(const std::string& netns = {}) {
    // Another namespace's, through `ip netns exec` (a file of /proc/net is the reader's own).
    std::stringstream text;
    if (netns.empty()) {
        text << std::ifstream{"/proc/net/snmp"}.rdbuf();
    } else if (FILE* f = ::popen(("ip netns exec " + netns + " cat /proc/net/snmp").c_str(), "r")) {
        char buf[4096];
        std::size_t n = 0;
        while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.write(buf, static_cast<long>(n));
        (void)::pclose(f);
    }
    std::istream& in = text;
    std::string names;
    std::string values;
    while (std::getline(in, names)) {
        if (!names.starts_with("Udp:") || !std::getline(in, values)) continue;
        std::istringstream n{names};
        std::istringstream v{values};
        std::string name;
        std::string value;
        while (n >> name && v >> value) {
            if (name == "RcvbufErrors") return std::stod(value);
        }
    }
    return std::nan("");
}

/// A waked on the feed's UDP port, its stream and metrics on ephemeral loopback ports, its
/// outputs in `config`. Its readiness line ends with ` outputs=…` where it has any, which the
/// integration harness's read_ready does not take, so it is read here.
std::optional<wake::testing::WakedProcess> start_waked(const std::string& bin,
                                                       const std::string& config) {
    wake::testing::WakedProcess w = wake::testing::spawn_waked_in(
        wake::testing::make_waked_dir(), bin,
        "log_interval_s = 0.5\n" + config + "\n[origin]\nlat = 51.95\nlon = 4.05\n",
        {"udp://127.0.0.1:0"});
    const auto line = w.proc->read_line(30s);
    const std::regex ready{R"(^waked ready stream=tcp://127\.0\.0\.1:(\d+) )"
                           R"(sources=udp://127\.0\.0\.1:(\d+) metrics=http://127\.0\.0\.1:(\d+))"
                           R"((?: outputs=\S+)?$)"};
    std::smatch m;
    if (!line || !std::regex_match(*line, m, ready)) {
        w.keep_dir = true;
        std::fprintf(stderr, "wake-bench-dds: waked gave no readiness line (%s)\n",
                     (w.dir / "stderr.log").c_str());
        return std::nullopt;
    }
    w.stream_port = static_cast<std::uint16_t>(std::stoi(m[1]));
    w.source_port = static_cast<std::uint16_t>(std::stoi(m[2]));
    w.metrics_port = static_cast<std::uint16_t>(std::stoi(m[3]));
    return w;
}

void stop_waked(wake::testing::WakedProcess& w) {
    w.proc->signal(SIGTERM);
    w.keep_dir = !w.proc->wait_exit(10s);  // its log stays if it would not stop
}

double ticks_of(const wake::testing::WakedProcess& w) {
    return wake::testing::metric(wake::testing::http_get(w.metrics_port, "/metrics"),
                                 "wake_tick_duration_seconds_count");
}

/// A raw reader of rt/wake/fleet (dds::Participant and the generated type, no DdsFeed): every
/// vessel's samples are taken as they come, on Fast DDS's receive thread (made SCHED_FIFO where
/// permitted: the instrument), and those of one MMSI handed to `on_sample` with the time taken.
class FleetWatch final : public fdds::DataReaderListener {
public:
    using OnSample = std::function<void(const msgs::FleetState_&, Clock::time_point)>;
    /// A Births_ part that carries the vessel: its clock.
    using OnBirths = std::function<void(std::uint64_t, Clock::time_point)>;

    FleetWatch(std::uint32_t mmsi, bool realtime, OnSample on_sample, OnBirths on_births = {})
        : mmsi_(mmsi),
          key_(std::to_string(mmsi)),
          realtime_(realtime),
          on_sample_(std::move(on_sample)),
          on_births_(std::move(on_births)) {}
    ~FleetWatch() override { participant_.reset(); }
    FleetWatch(const FleetWatch&) = delete;
    FleetWatch& operator=(const FleetWatch&) = delete;

    /// Joins `uri` with a reader of EXCLUSIVE ownership (a hot standby's writers) or SHARED, of
    /// the QoS a client gets (Participant::reader_qos) but for a liveliness lease of its own
    /// where `lease_s` > 0. Fast DDS 2.9.1 watches a writer's liveliness with the reader's
    /// lease, not the writer's (RTPSReader's liveliness_lease_duration_, StatefulReader::
    /// matched_writer_add): an infinite one never takes a killed writer for dead before its
    /// participant's lease (20 s by default) runs out; reader_qos asks for the URI's (0.25 s
    /// by default).
    bool open(const wake::dds::DdsUri& uri, bool exclusive, double lease_s = 0.0) {
        auto p = wake::dds::Participant::open(uri, "wake-bench-watch");
        if (!p) {
            std::fprintf(stderr, "wake-bench-dds: %s\n", p.error().message.c_str());
            return false;
        }
        participant_ = std::move(*p);
        wake::dds::Participant& part = *participant_;
        using wake::dds::Channel;
        fdds::DataReaderQos qos = part.reader_qos(Channel::fleet, {.exclusive = exclusive});
        if (lease_s > 0.0) {
            qos.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
            qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t{lease_s};
        }
        reader_ = part.subscriber().create_datareader(&part.topic(Channel::fleet), qos, this,
                                                      fdds::StatusMask::data_available());
        if (on_births_) {
            fdds::DataReaderQos bq = part.reader_qos(Channel::births, {.exclusive = exclusive});
            bq.liveliness() = qos.liveliness();
            births_ = part.subscriber().create_datareader(&part.topic(Channel::births), bq, this,
                                                          fdds::StatusMask::data_available());
            if (births_ == nullptr) return false;
        }
        return reader_ != nullptr;
    }

    void on_data_available(fdds::DataReader* r) override {
        thread_local bool scheduled = false;
        if (realtime_ && !scheduled) {
            scheduled = true;
            (void)wake::bench::make_realtime();
        }
        // A sample of the listener's own: Fast DDS may call it from several receive threads.
        fdds::SampleInfo info;
        if (r == births_) {
            msgs::Births_ births;
            while (r->take_next_sample(&births, &info) == ReturnCode_t::RETCODE_OK) {
                if (!info.valid_data) continue;
                const auto& vs = births.vessels();
                if (std::any_of(vs.begin(), vs.end(), [&](auto& e) { return e.key() == key_; })) {
                    on_births_(births.clock_id(), Clock::now());
                }
            }
            return;
        }
        msgs::FleetState_ sample;
        while (r->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data && sample.mmsi() == mmsi_) on_sample_(sample, Clock::now());
        }
    }

private:
    std::uint32_t mmsi_;
    std::string key_;
    bool realtime_;
    OnSample on_sample_;
    OnBirths on_births_;
    std::unique_ptr<wake::dds::Participant> participant_;
    fdds::DataReader* reader_ = nullptr;
    fdds::DataReader* births_ = nullptr;
};

/// The feed playing on a thread of its own (at SCHED_FIFO where permitted), to ports that may
/// change while it plays.
struct Feed {
    std::vector<wake::bench::Ship> fleet;
    wake::bench::FeedTargets targets;
    wake::bench::Probe probe{2};  // watcher 0: the TCP probe, 1: the DDS probe
    std::atomic<std::uint64_t> sent{0};
    std::atomic<bool> stop{false};
    std::thread thread;

    Feed(std::size_t vessels, double probe_hz, bool realtime)
        : fleet(wake::bench::make_fleet(vessels)) {
        thread = std::thread{[this, probe_hz, realtime] {
            if (realtime) (void)wake::bench::make_realtime();
            wake::bench::play_feed(fleet, targets, probe_hz, false, probe, sent, stop);
        }};
    }
    ~Feed() {
        stop = true;
        thread.join();
    }
    Feed(const Feed&) = delete;
    Feed& operator=(const Feed&) = delete;
};

struct Options {
    std::string waked = WAKED_BIN;
    std::size_t vessels = 1000;
    std::vector<int> readers{0, 1, 4, 16};
    double warm_s = 10.0;
    double settle_s = 3.0;
    double duration_s = 10.0;
    double latency_duration_s = 20.0;
    double probe_hz = 5.0;
    int failovers = 5;
    std::size_t failover_vessels = 0;
    bool realtime = true;
    bool multicast = true;
    bool client_round = true;
    std::string base_uri;  // dds://D?partition=P
    bool raw_readers = true;
    bool link = false;       // the DDS arms again, readers across a veth link
    std::string link_netns;  // the readers' namespace there, and waked's end of the link
    std::string link_if;
};

/// The link arms' network: a namespace for the readers joined to the benchmark's by a veth
/// pair, 10.78.0.1/24 here and 10.78.0.2/24 there, multicast routed over it (as
/// tests/integration/dds_netns_test.sh makes its two). False where it cannot be made.
bool make_link(Options& o) {
    const std::string id = std::to_string(::getpid());
    o.link_netns = "wake-bench-" + id;
    o.link_if = "wbA" + id;
    const std::string peer = "wbB" + id;
    const std::string script =
        "ip netns add " + o.link_netns + " && ip link add " + o.link_if + " type veth peer name " +
        peer + " && ip link set " + peer + " netns " + o.link_netns +
        " && ip addr add 10.78.0.1/24 dev " + o.link_if + " && ip link set " + o.link_if +
        " up && ip route add 224.0.0.0/4 dev " + o.link_if + " metric 10 && ip netns exec " +
        o.link_netns + " sh -c 'ip link set lo up && ip addr add 10.78.0.2/24 dev " + peer +
        " && ip link set " + peer + " up && ip route add 224.0.0.0/4 dev " + peer + "'";
    return std::system(script.c_str()) == 0;
}

void remove_link(const Options& o) {
    if (!o.link_netns.empty()) (void)std::system(("ip netns del " + o.link_netns).c_str());
}

std::string common_config(std::size_t vessels) {
    return "max_vessels = " + std::to_string(vessels + 16) + "\nthreads = \"auto\"\n";
}

std::string dds_output_config(const std::string& uri, const std::string& keys = {}) {
    return "outputs = [\"" + uri + "\"]\n[output.\"" + uri + "\"]\n" + keys;
}

// ---------------------------------------------------------------------------------------------
// Fan-out.

/// A DDS reader in a process of its own (this program with --reader: a DdsFeed at nice 19,
/// its counts on stdout every 200 ms): Fast DDS 2.9.1 may abort a reader (an assertion in
/// DataReaderHistory::update_instance_nts, see docs/performance.md), which then ends that
/// reader alone and is counted.
int run_reader(const std::string& uri_text) {
    wake::bench::make_background();  // Fast DDS's threads, made after, inherit it
    auto uri = wake::dds::parse_dds_uri(uri_text);
    if (!uri) {
        std::fprintf(stderr, "wake-bench-dds: %s\n", uri.error().message.c_str());
        return 2;
    }
    auto feed = wake::dds::DdsFeed::open(*uri);
    if (!feed) {
        std::fprintf(stderr, "wake-bench-dds: %s\n", feed.error().message.c_str());
        return 1;
    }
    wake::v1::ServerMessage m;
    auto next = Clock::now();
    for (;;) {
        const std::error_code ec = (*feed)->read(m, 200ms);
        if (ec && ec != std::errc::timed_out) return 1;
        if (Clock::now() < next) continue;
        next += 200ms;
        const auto& st = (*feed)->stats();
        std::printf("%llu %llu %llu %llu\n", static_cast<unsigned long long>(st.ticks),
                    static_cast<unsigned long long>(st.births_lost),
                    static_cast<unsigned long long>(st.births_late),
                    static_cast<unsigned long long>(st.live_sets));
        std::fflush(stdout);
    }
}

/// A raw DDS reader in a process of its own (this program with --raw-reader): takes every
/// FleetState_, Births_ and LiveSet_ sample of the client's QoS and counts, as the TCP arm's
/// clients take and count their messages, with nothing decoded: what a reader that keeps up
/// costs waked. Its counts on stdout every 200 ms: whole ticks (every part came), ticks lost
/// (a part or all of them missing), 0, live sets.
int run_raw_reader(const std::string& uri_text) {
    wake::bench::make_background();
    auto uri = wake::dds::parse_dds_uri(uri_text);
    if (!uri) {
        std::fprintf(stderr, "wake-bench-dds: %s\n", uri.error().message.c_str());
        return 2;
    }
    auto p = wake::dds::Participant::open(*uri, "wake-bench-raw");
    if (!p) {
        std::fprintf(stderr, "wake-bench-dds: %s\n", p.error().message.c_str());
        return 1;
    }
    using wake::dds::Channel;
    wake::dds::Participant& part = **p;
    struct Wake final : fdds::DataReaderListener {
        std::mutex mutex;
        std::condition_variable cv;
        bool ready = false;
        void on_data_available(fdds::DataReader* /*r*/) override {
            {
                const std::lock_guard lock{mutex};
                ready = true;
            }
            cv.notify_one();
        }
    } wake;
    fdds::DataReader* readers[3] = {};
    const Channel channels[3] = {Channel::fleet, Channel::births, Channel::live_set};
    for (int k = 0; k < 3; ++k) {
        readers[k] = part.subscriber().create_datareader(&part.topic(channels[k]),
                                                         part.reader_qos(channels[k], {}), &wake,
                                                         fdds::StatusMask::data_available());
        if (readers[k] == nullptr) return 1;
    }
    std::map<std::uint64_t, std::pair<unsigned, unsigned>> open;  // tick → parts got, parts
    std::uint64_t ticks = 0, lost = 0, live = 0, last = 0;
    msgs::FleetState_ fleet;
    msgs::Births_ births;
    msgs::LiveSet_ live_set;
    fdds::SampleInfo info;
    auto next = Clock::now();
    for (;;) {
        {
            std::unique_lock lock{wake.mutex};
            wake.cv.wait_for(lock, 200ms, [&] { return wake.ready; });
            wake.ready = false;
        }
        while (readers[0]->take_next_sample(&fleet, &info) == ReturnCode_t::RETCODE_OK) {
        }
        while (readers[1]->take_next_sample(&births, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data || births.tick() <= last) continue;
            auto& [got, parts] = open[births.tick()];
            ++got;
            parts = births.parts();
        }
        while (readers[2]->take_next_sample(&live_set, &info) == ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) ++live;
        }
        // A tick is done once four newer have begun to come.
        while (open.size() > 4) {
            const auto [tick, counts] = *open.begin();
            open.erase(open.begin());
            if (last != 0 && tick > last + 1) lost += tick - last - 1;
            if (counts.first >= counts.second) {
                ++ticks;
            } else {
                ++lost;
            }
            last = tick;
        }
        if (Clock::now() < next) continue;
        next += 200ms;
        std::printf("%llu %llu 0 %llu\n", static_cast<unsigned long long>(ticks),
                    static_cast<unsigned long long>(lost), static_cast<unsigned long long>(live));
        std::fflush(stdout);
    }
}

/// iproute2's `ip`, by its path (readers are spawned without a search of PATH).
std::string ip_tool() {
    for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"}) {
        if (::access(p, X_OK) == 0) return p;
    }
    return "ip";
}

struct DdsReader {
    std::unique_ptr<wake::testing::Process> proc;
    std::string log;
    wake::dds::DdsFeed::Stats stats;  // the last it printed
    bool ended = false;

    DdsReader(const std::string& uri, std::size_t index, bool raw, const std::string& netns) {
        log = (std::filesystem::temp_directory_path() /
               ("wake-bench-dds-" + std::to_string(::getpid()) + "-" + std::to_string(index) +
                ".log"))
                  .string();
        std::vector<std::string> argv{std::filesystem::read_symlink("/proc/self/exe").string(),
                                      raw ? "--raw-reader" : "--reader", uri};
        if (!netns.empty()) argv.insert(argv.begin(), {ip_tool(), "netns", "exec", netns});
        proc = std::make_unique<wake::testing::Process>(argv, log);
    }
    ~DdsReader() {
        proc.reset();
        if (!ended) std::filesystem::remove(log);
    }
    DdsReader(const DdsReader&) = delete;
    DdsReader& operator=(const DdsReader&) = delete;
    /// Takes what it printed since.
    const wake::dds::DdsFeed::Stats& get() {
        while (const auto line = proc->read_line(0ms)) {
            unsigned long long t = 0, l = 0, late = 0, live = 0;
            if (std::sscanf(line->c_str(), "%llu %llu %llu %llu", &t, &l, &late, &live) == 4) {
                stats.ticks = t;
                stats.births_lost = l;
                stats.births_late = late;
                stats.live_sets = live;
            }
        }
        if (!ended && proc->wait_exit(0ms)) ended = true;
        return stats;
    }
    /// The last line it wrote on stderr (why it ended).
    [[nodiscard]] std::string last_words() const {
        std::ifstream in{log};
        std::string line;
        std::string last;
        while (std::getline(in, line)) {
            if (!line.empty()) last = line;
        }
        return last;
    }
};

/// One arm's readers: DDS feeds or TCP births clients.
struct Readers {
    enum class Kind { dds, tcp } kind;
    bool raw = false;    // dds: raw readers, not DdsFeeds
    std::string netns;   // dds: the readers' network namespace, if not waked's
    std::string uri;     // dds
    std::uint16_t port;  // tcp
    std::atomic<bool> stop{false};
    std::vector<std::unique_ptr<DdsReader>> dds;  // destroyed (killed) before the TCP ones
    std::vector<std::unique_ptr<wake::bench::ClientCounts>> tcp;
    std::vector<std::thread> tcp_threads;

    Readers(Kind k, std::string dds_uri, std::uint16_t tcp_port)
        : kind(k), uri(std::move(dds_uri)), port(tcp_port) {}
    Readers(const Readers&) = delete;
    Readers& operator=(const Readers&) = delete;
    ~Readers() {
        stop = true;
        for (auto& t : tcp_threads) t.join();
    }
    [[nodiscard]] std::size_t size() const { return kind == Kind::dds ? dds.size() : tcp.size(); }
    void add() {
        if (kind == Kind::dds) {
            dds.push_back(std::make_unique<DdsReader>(uri, dds.size(), raw, netns));
            return;
        }
        tcp.push_back(std::make_unique<wake::bench::ClientCounts>());
        wake::v1::Subscribe births;
        births.set_mode(wake::v1::MODE_BIRTHS);
        births.set_encoding(wake::v1::ENCODING_INT16);
        wake::bench::ClientCounts& c = *tcp.back();
        tcp_threads.emplace_back(
            [this, births, &c] { wake::bench::read_stream(port, births, c, stop); });
    }
    /// Every reader has had a frame (a tick, over TCP a births frame).
    [[nodiscard]] bool all_served() {
        if (kind == Kind::dds) {
            return std::all_of(dds.begin(), dds.end(),
                               [](auto& r) { return r->get().ticks > 0 || r->ended; });
        }
        return std::all_of(tcp.begin(), tcp.end(),
                           [](auto& c) { return c->failed || c->frames > 0; });
    }

    /// Summed over the readers: ticks (frames) handed out, births lost, resyncs, failures.
    struct Sum {
        double ticks = 0.0;
        double lost = 0.0;     // DdsFeed: vessel-ticks of births never received; raw, TCP: ticks
        double resyncs = 0.0;  // DDS: live sets; TCP: live sets after the first
        double late = 0.0;     // DDS: births handed over in a later tick
        double bytes = 0.0;    // TCP: bytes received
        int failed = 0;        // DDS: readers ended; TCP: clients that failed
        std::string why;       // DDS: the first ended reader's last words
    };
    Sum sum() {
        Sum s;
        for (auto& r : dds) {
            const auto st = r->get();
            s.ticks += static_cast<double>(st.ticks);
            s.lost += static_cast<double>(st.births_lost);
            s.resyncs += static_cast<double>(st.live_sets);
            s.late += static_cast<double>(st.births_late);
            if (r->ended) {
                if (s.failed == 0) s.why = r->last_words();
                ++s.failed;
            }
        }
        for (auto& c : tcp) {
            s.ticks += static_cast<double>(c->frames);
            s.lost += static_cast<double>(c->tick_gaps);
            s.resyncs += static_cast<double>(c->live_sets);
            s.bytes += static_cast<double>(c->bytes);
            s.failed += c->failed ? 1 : 0;
        }
        return s;
    }
};

struct Step {
    int readers = 0;
    double cpu_per_tick_ms = 0.0;
    double ticks_per_s = 0.0;
    double wire_mb_s = 0.0;
    double frames_per_reader_s = 0.0;
    double lost = 0.0;
    double lost_share = 0.0;
    double resyncs = 0.0;
    double late = 0.0;
    double received_mb_s = 0.0;
    double udp_drops_s = 0.0;
    int failed = 0;
};

/// One arm: a fresh waked, its readers added step by step, each step measured.
std::vector<Step> run_arm(const Options& o, const char* name, Readers::Kind kind,
                          const std::string& reader_uri, const std::string& output_uri = {},
                          bool across = false) {
    const bool raw = kind == Readers::Kind::dds && o.raw_readers;
    const std::string out = output_uri.empty() ? o.base_uri : output_uri;
    const std::string wire = across ? o.link_if : "lo";
    std::printf("\n%s: waked with %zu vessels%s; readers at nice 19\n", name, o.vessels,
                kind == Readers::Kind::dds
                    ? (", --output " + out +
                       (raw ? "; raw readers (samples taken and counted)" : "; DdsFeed readers"))
                          .c_str()
                    : ", births-mode TCP clients (INT16)");
    std::fflush(stdout);
    std::vector<Step> steps;
    auto w = start_waked(o.waked,
                         common_config(o.vessels) +
                             (kind == Readers::Kind::dds ? dds_output_config(out) : std::string{}));
    if (!w) return steps;
    const pid_t pid = w->proc->pid();
    Feed feed{o.vessels, o.probe_hz, o.realtime};
    feed.targets.set({w->source_port});
    std::this_thread::sleep_for(std::chrono::duration<double>(o.warm_s));  // the wakes grow
    Readers readers{kind, reader_uri, w->stream_port};
    readers.raw = raw;
    if (across) readers.netns = o.link_netns;
    for (const int n : o.readers) {
        while (readers.size() < static_cast<std::size_t>(n)) readers.add();
        const auto deadline = Clock::now() + 30s;
        while (!readers.all_served() && Clock::now() < deadline) std::this_thread::sleep_for(50ms);
        std::this_thread::sleep_for(std::chrono::duration<double>(o.settle_s));
        const double cpu0 = cpu_seconds(pid);
        const double ticks0 = ticks_of(*w);
        const double tx0 = tx_bytes(wire);
        const double drops0 =
            udp_receive_buffer_errors() + (across ? udp_receive_buffer_errors(o.link_netns) : 0.0);
        const Readers::Sum r0 = readers.sum();
        const auto t0 = Clock::now();
        std::this_thread::sleep_for(std::chrono::duration<double>(o.duration_s));
        const double cpu1 = cpu_seconds(pid);
        const double ticks1 = ticks_of(*w);
        const double tx1 = tx_bytes(wire);
        const double drops1 =
            udp_receive_buffer_errors() + (across ? udp_receive_buffer_errors(o.link_netns) : 0.0);
        const Readers::Sum r1 = readers.sum();
        const double dt = seconds_since(t0);
        Step s;
        s.readers = n;
        const double ticks = ticks1 - ticks0;
        s.ticks_per_s = ticks / dt;
        s.cpu_per_tick_ms = ticks > 0 ? 1e3 * (cpu1 - cpu0) / ticks : std::nan("");
        s.wire_mb_s = (tx1 - tx0) / dt / 1e6;
        s.udp_drops_s = (drops1 - drops0) / dt;
        s.frames_per_reader_s = n > 0 ? (r1.ticks - r0.ticks) / n / dt : 0.0;
        s.lost = r1.lost - r0.lost;
        // A DdsFeed counts a vessel's tick lost, a raw reader and TCP a whole tick.
        const double chances = kind == Readers::Kind::dds && !raw
                                   ? ticks * static_cast<double>(n) * static_cast<double>(o.vessels)
                                   : ticks * static_cast<double>(n);
        s.lost_share = chances > 0 ? s.lost / chances : 0.0;
        s.resyncs = r1.resyncs - r0.resyncs;
        s.late = r1.late - r0.late;
        s.received_mb_s = (r1.bytes - r0.bytes) / dt / 1e6;
        s.failed = r1.failed;
        std::printf(
            "  %2d readers: waked %.3f CPU ms/tick (%.1f ticks/s), %s %.1f MB/s, %.1f frames/s "
            "per reader, births lost %.0f (%.3f %% of %s), resyncs %.0f, late %.0f",
            n, s.cpu_per_tick_ms, s.ticks_per_s, wire.c_str(), s.wire_mb_s, s.frames_per_reader_s,
            s.lost, 100.0 * s.lost_share,
            kind == Readers::Kind::dds && !raw ? "vessel-ticks" : "ticks", s.resyncs, s.late);
        if (kind == Readers::Kind::tcp) std::printf(", received %.1f MB/s", s.received_mb_s);
        std::printf(", UDP receive-buffer drops %.0f/s", s.udp_drops_s);
        if (s.failed > 0) std::printf(" (%d readers ended or failed)", s.failed);
        std::printf("\n");
        if (!r1.why.empty()) std::printf("    a reader ended: %s\n", r1.why.c_str());
        std::fflush(stdout);
        steps.push_back(s);
    }
    const std::string body = wake::testing::http_get(w->metrics_port, "/metrics");
    std::printf(
        "  waked: %.0f skipped ticks, %.0f overruns, %.0f DDS write failures, %.0f DDS "
        "ticks dropped, %.0f stream frames dropped\n",
        wake::testing::metric(body, "wake_ticks_skipped_total"),
        wake::testing::metric(body, "wake_tick_overruns_total"),
        wake::testing::metric_sum(body, "wake_dds_write_failures_total"),
        wake::testing::metric_sum(body, "wake_dds_ticks_dropped_total"),
        wake::testing::metric(body, "wake_stream_frames_dropped_total"));
    stop_waked(*w);
    return steps;
}

/// The cost of the most readers over one reader's, and the marginal cost of a reader.
void print_ratio(const char* name, const std::vector<Step>& steps, bool target) {
    const Step* one = nullptr;
    const Step* none = nullptr;
    for (const Step& s : steps) {
        if (s.readers == 1) one = &s;
        if (s.readers == 0) none = &s;
    }
    if (one == nullptr || steps.empty() || steps.back().readers <= 1) return;
    const Step& most = steps.back();
    const double ratio = most.cpu_per_tick_ms / one->cpu_per_tick_ms;
    // A ratio means nothing where the readers did not get the ticks (starved, not matched).
    const auto served = [](const Step& s) { return s.frames_per_reader_s >= 0.9 * s.ticks_per_s; };
    std::printf("  %-22s %2d readers / 1: %.2f× CPU per tick", name, most.readers, ratio);
    if (none != nullptr) {
        std::printf(" (above no reader: %.3f ms/tick per reader at %d, %.3f at 1)",
                    (most.cpu_per_tick_ms - none->cpu_per_tick_ms) / most.readers, most.readers,
                    one->cpu_per_tick_ms - none->cpu_per_tick_ms);
    }
    if (!served(*one) || !served(most)) {
        std::printf("; the readers were not served (%.1f and %.1f frames/s each)",
                    one->frames_per_reader_s, most.frames_per_reader_s);
    }
    if (target)
        std::printf("   target ≤ 1.3×: %s", verdict(ratio <= 1.3 && served(*one) && served(most)));
    std::printf("\n");
}

void fanout(const Options& o) {
    std::printf("\n== fan-out: %.0f s warm-up, then per step %.0f s to settle, %.0f s measured\n",
                o.warm_s, o.settle_s, o.duration_s);
    const auto dds = run_arm(o, "DDS, unicast", Readers::Kind::dds, o.base_uri);
    std::vector<Step> multicast;
    if (o.multicast) {
        multicast = run_arm(o, "DDS, births by multicast", Readers::Kind::dds,
                            o.base_uri + "&multicast=239.255.0.1");
    }
    const auto tcp = run_arm(o, "TCP births", Readers::Kind::tcp, {});
    // Across the link: waked speaks on its end of the veth pair, the readers on theirs, births
    // and live sets by unicast or by the group (lo's counters then count what crossed the
    // link: the veth's tx).
    std::vector<Step> link_unicast;
    std::vector<Step> link_multicast;
    if (o.link) {
        // Multicast by the link now: lo's route for the groups would take what waked sends
        // there (Fast DDS names no outgoing interface for it).
        (void)std::system("ip route del 224.0.0.0/4 dev lo");
        const std::string here = o.base_uri + "&interface=10.78.0.1";
        const std::string there = o.base_uri + "&interface=10.78.0.2";
        link_unicast = run_arm(o, "DDS across the link, unicast", Readers::Kind::dds,
                               there + "&multicast=off", here, true);
        link_multicast = run_arm(o, "DDS across the link, births by multicast", Readers::Kind::dds,
                                 there + "&multicast=239.255.0.1", here, true);
        (void)std::system("ip route add 224.0.0.0/4 dev lo");
    }
    std::printf("\nfan-out targets (the same run):\n");
    print_ratio("DDS, unicast", dds, true);
    print_ratio("DDS, births multicast", multicast, true);
    print_ratio("TCP births", tcp, false);
    if (o.link) {
        print_ratio("DDS link, unicast", link_unicast, true);
        print_ratio("DDS link, multicast", link_multicast, true);
    }
}

// ---------------------------------------------------------------------------------------------
// Latency.

void latency(const Options& o, const wake::dds::DdsUri& uri) {
    std::printf(
        "\n== latency: waked with %zu vessels, --output %s; probe %.0f Hz; %.0f s warm, "
        "%.0f s measured\n",
        o.vessels, o.base_uri.c_str(), o.probe_hz, o.warm_s, o.latency_duration_s);
    auto w = start_waked(o.waked, common_config(o.vessels) + dds_output_config(o.base_uri));
    if (!w) return;
    Feed feed{o.vessels, o.probe_hz, o.realtime};
    const std::uint32_t mmsi = feed.fleet[0].mmsi;
    const std::string probe_key = std::to_string(mmsi);
    FleetWatch watch{mmsi, o.realtime, [&](const msgs::FleetState_& s, Clock::time_point at) {
                         if (s.has_heading()) feed.probe.seen(1, s.heading_deg(), at);
                     }};
    if (!watch.open(uri, false)) return;
    std::atomic<bool> stop{false};
    std::thread tcp_probe{[&] {
        if (o.realtime) (void)wake::bench::make_realtime();
        if (!wake::bench::read_probe(w->stream_port, probe_key, feed.probe, 0, stop)) {
            std::fprintf(stderr, "wake-bench-dds: the TCP probe cannot subscribe\n");
        }
    }};
    feed.targets.set({w->source_port});
    std::this_thread::sleep_for(std::chrono::duration<double>(o.warm_s));
    feed.probe.measuring = true;
    std::this_thread::sleep_for(std::chrono::duration<double>(o.latency_duration_s));
    feed.probe.measuring = false;
    stop = true;
    tcp_probe.join();
    const double limit_ms = period_ms + 2.0;
    double dds_p99 = 0.0;
    for (const std::size_t k : {std::size_t{0}, std::size_t{1}}) {
        const auto v = feed.probe.latencies_ms(k);
        const double p99 = percentile(v, 0.99);
        if (k == 1) dds_p99 = p99;
        std::printf(
            "  %-26s %zu timed, p50 %.2f ms, p99 %.2f ms, max %.2f ms; %llu superseded "
            "unseen\n",
            k == 0 ? "TCP probe (one vessel):" : "DDS rt/wake/fleet reader:", v.size(),
            percentile(v, 0.5), p99,
            v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end()),
            static_cast<unsigned long long>(feed.probe.missed(k)));
    }
    std::printf("  datagram -> DDS FleetState_ p99 <= %.1f ms   %.2f ms   %s\n", limit_ms, dds_p99,
                verdict(dds_p99 <= limit_ms));
    stop_waked(*w);
}

// ---------------------------------------------------------------------------------------------
// Failover.

/// What the exclusive reader saw of the probe vessel: the owner's clock, when its last sample
/// came, and every change of owner with the gap before it.
struct Ownership {
    std::mutex mutex;
    std::uint64_t clock = 0;
    Clock::time_point last{};
    struct Change {
        std::uint64_t from = 0;
        std::uint64_t to = 0;
        Clock::time_point at{};
        double gap_s = 0.0;
    };
    std::vector<Change> changes;

    void saw(std::uint64_t clock_id, Clock::time_point at) {
        const std::lock_guard lock{mutex};
        if (clock != 0 && clock_id != clock) {
            changes.push_back(
                {clock, clock_id, at, std::chrono::duration<double>(at - last).count()});
        }
        clock = clock_id;
        last = at;
    }
    /// The first change after `after` changes, away from `from`, within `timeout`.
    std::optional<Change> wait_change(std::size_t after, std::chrono::milliseconds timeout) {
        const auto deadline = Clock::now() + timeout;
        while (Clock::now() < deadline) {
            {
                const std::lock_guard lock{mutex};
                if (changes.size() > after) return changes[after];
            }
            std::this_thread::sleep_for(2ms);  // polling what a reader thread records
        }
        return std::nullopt;
    }
    std::size_t count() {
        const std::lock_guard lock{mutex};
        return changes.size();
    }
    std::uint64_t owner() {
        const std::lock_guard lock{mutex};
        return clock;
    }
};

void failover(const Options& o, const wake::dds::DdsUri& uri, double reader_lease_s, int rounds,
              double wait_s) {
    const std::size_t vessels = o.failover_vessels > 0 ? o.failover_vessels : o.vessels;
    std::printf(
        "\n== failover: two waked with %zu vessels on the same feed, --output %s, "
        "ownership_strength 10 and 5, liveliness_lease_s 0.25; the reader's liveliness "
        "lease %s; %d rounds\n",
        vessels, o.base_uri.c_str(),
        reader_lease_s > 0.0 ? (std::to_string(reader_lease_s) + " s").c_str()
                             : "as Participant::reader_qos gives it (the URI's, 0.25 s by default)",
        rounds);
    const auto config = [&](int strength) {
        return common_config(vessels) +
               dds_output_config(o.base_uri, "ownership_strength = " + std::to_string(strength) +
                                                 "\nliveliness_lease_s = 0.25\n");
    };
    Feed feed{vessels, o.probe_hz, o.realtime};
    // The probe vessel in the ticks' Births_ parts (what a renderer follows), and in its
    // FleetState_ records (written when it changes: at the probe's rate, and every
    // fleet_period_s).
    Ownership own;
    Ownership records;
    FleetWatch watch{
        feed.fleet[0].mmsi, o.realtime,
        [&](const msgs::FleetState_& s, Clock::time_point at) { records.saw(s.clock_id(), at); },
        [&](std::uint64_t clock, Clock::time_point at) { own.saw(clock, at); }};
    if (!watch.open(uri, true, reader_lease_s)) return;
    auto standby = start_waked(o.waked, config(5));
    if (!standby) return;
    feed.targets.set({standby->source_port});
    const auto deadline = Clock::now() + 30s;
    while (own.owner() == 0 && Clock::now() < deadline) std::this_thread::sleep_for(10ms);
    if (own.owner() == 0) {
        std::printf("  the reader never heard the standby\n");
        return;
    }
    std::vector<double> gaps_s;
    for (int round = 0; round < rounds; ++round) {
        // The strong one takes the vessel over once it has heard it.
        const std::size_t before = own.count();
        auto primary = start_waked(o.waked, config(10));
        if (!primary) return;
        feed.targets.set({standby->source_port, primary->source_port});
        if (!own.wait_change(before, 30s)) {
            std::printf("  round %d: the strong waked never took the vessel over\n", round + 1);
            return;
        }
        std::this_thread::sleep_for(2s);  // the primary serving
        const std::uint64_t primary_clock = own.owner();
        const std::size_t changes = own.count();
        const std::size_t records_changes = records.count();
        const auto killed = Clock::now();
        primary->proc->signal(SIGKILL);
        const auto change =
            own.wait_change(changes, std::chrono::duration_cast<std::chrono::milliseconds>(
                                         std::chrono::duration<double>(wait_s)));
        (void)primary->proc->wait_exit(5s);
        if (!change || change->from != primary_clock) {
            std::printf("  round %d: no sample from the standby within %.0f s of the kill\n",
                        round + 1, wait_s);
            continue;
        }
        gaps_s.push_back(change->gap_s);
        const auto record = records.wait_change(records_changes, 5s);
        std::printf(
            "  round %d: gap %.3f s (last primary Births_ part to the standby's first), "
            "%.3f s after the kill; FleetState_ records: %s\n",
            round + 1, change->gap_s, std::chrono::duration<double>(change->at - killed).count(),
            record ? (std::to_string(record->gap_s) + " s gap, " +
                      std::to_string(std::chrono::duration<double>(record->at - killed).count()) +
                      " s after the kill")
                         .c_str()
                   : "no change within 5 s");
        std::fflush(stdout);
    }
    stop_waked(*standby);
    const double worst =
        gaps_s.empty() ? std::nan("") : *std::max_element(gaps_s.begin(), gaps_s.end());
    std::printf("  failover gap max <= 0.5 s   %.3f s over %zu rounds   %s\n", worst, gaps_s.size(),
                verdict(!gaps_s.empty() && worst <= 0.5 &&
                        gaps_s.size() == static_cast<std::size_t>(rounds)));
}

/// A network namespace of this process's own, lo up with a multicast route (as
/// tests/integration/multicast_test.sh makes one): false if not permitted.
bool enter_netns() {
    if (::unshare(CLONE_NEWNET) != 0) return false;
    return std::system("ip link set lo up && ip route add 224.0.0.0/4 dev lo") == 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"DDS distribution against the TCP births stream, through real waked processes"};
    Options o;
    std::vector<std::string> parts{"fanout", "latency", "failover"};
    bool netns = true;
    app.add_option("--parts", parts, "fanout, latency, failover")->delimiter(',');
    app.add_option("--vessels", o.vessels, "moving vessels in the feed")
        ->check(CLI::Range(1, 20'000));
    app.add_option("--readers", o.readers, "reader counts, in order, each arm")->delimiter(',');
    app.add_option("--warm", o.warm_s, "seconds before the first step")
        ->check(CLI::Range(0.0, 600.0));
    app.add_option("--settle", o.settle_s, "seconds after readers are added")
        ->check(CLI::Range(0.0, 600.0));
    app.add_option("--duration", o.duration_s, "seconds measured per step")
        ->check(CLI::Range(1.0, 600.0));
    app.add_option("--latency-duration", o.latency_duration_s, "seconds of latency samples")
        ->check(CLI::Range(1.0, 3600.0));
    app.add_option("--probe-hz", o.probe_hz, "reports a second of the probe vessel")
        ->check(CLI::Range(1.0, 50.0));
    app.add_option("--failovers", o.failovers, "rounds of the failover")->check(CLI::Range(1, 100));
    app.add_option("--failover-vessels", o.failover_vessels,
                   "vessels in the failover's feed (0: --vessels)");
    app.add_option("--instrument-realtime", o.realtime,
                   "sender and probe readers at SCHED_FIFO 50 where permitted (default true)");
    app.add_option("--netns", netns, "in a network namespace of its own (default true; root)");
    app.add_option("--multicast", o.multicast, "the fan-out's multicast arm (default true)");
    app.add_option("--waked", o.waked, "the waked to run");
    app.add_option("--client-round", o.client_round,
                   "a failover round with the client's reader QoS first (default true)");
    std::string reader_uri;
    app.add_option("--reader", reader_uri, "be one DDS reader of the fan-out (its child process)");
    std::string raw_reader_uri;
    app.add_option("--raw-reader", raw_reader_uri, "be one raw DDS reader (its child process)");
    app.add_option("--link", o.link,
                   "the DDS arms again with the readers in a namespace of their own across a "
                   "veth link (default false; root)");
    app.add_option("--raw-readers", o.raw_readers,
                   "the fan-out's DDS readers take samples and count (true, as the TCP clients "
                   "do) or are DdsFeeds that rebuild every particle (false)");
    CLI11_PARSE(app, argc, argv);
    if (!reader_uri.empty()) return run_reader(reader_uri);
    if (!raw_reader_uri.empty()) return run_raw_reader(raw_reader_uri);
    std::sort(o.readers.begin(), o.readers.end());

    const bool in_netns = netns && enter_netns();
    if (netns && !in_netns) {
        std::fprintf(stderr,
                     "wake-bench-dds: no network namespace of its own (not root?): lo's "
                     "counters include other traffic, and multicast needs a route on lo\n");
    }
    // A domain and partition of this run's own (other benchmarks and tests may share the host).
    const auto domain = 10 + ::getpid() % 200;
    o.base_uri =
        "dds://" + std::to_string(domain) + "?partition=bench-" + std::to_string(::getpid());
    auto uri = wake::dds::parse_dds_uri(o.base_uri);
    if (!uri) {
        std::fprintf(stderr, "wake-bench-dds: %s\n", uri.error().message.c_str());
        return 1;
    }
    std::printf("wake-bench-dds: waked %s, %s, %s; instrument %s\n", o.waked.c_str(),
                o.base_uri.c_str(),
                in_netns ? "in a network namespace of its own" : "in the host's network",
                o.realtime ? "SCHED_FIFO 50 where permitted" : "at normal priority");
    std::fflush(stdout);
    const auto wants = [&](const char* p) {
        return std::find(parts.begin(), parts.end(), p) != parts.end();
    };
    if (o.link && !(in_netns && make_link(o))) {
        std::fprintf(stderr, "wake-bench-dds: cannot make the veth link (root, ip?)\n");
        remove_link(o);
        o.link = false;
    }
    if (wants("fanout")) fanout(o);
    remove_link(o);
    if (wants("latency")) latency(o, *uri);
    if (wants("failover")) {
        // As a client's reader (DdsFeed's QoS) once: a round takes the participant's lease.
        if (o.client_round) failover(o, *uri, 0.0, 1, 40.0);
        failover(o, *uri, 0.25, o.failovers, 10.0);
    }
    return 0;
}
