// wake-replay: plays recorded feeds as live ones, records a CAN bus, decodes a log.
//
//   wake-replay LOG --to can://IF [--speed X|max] [--loop N|i]
//       a candump log (any of candump's forms) onto one SocketCAN interface at its recorded
//       timing: standard and extended ids, remote requests, error frames, CAN FD (`##`)
//   wake-replay LOG --to can [--map TARGET=SOURCE ...]
//       each frame onto the interface its line names, or as canplayer's assignments say
//       (vcan0=can0: what was logged on can0 goes to vcan0; interfaces not assigned skipped)
//   wake-replay LOG --to udp://HOST:PORT [--speed X|max] [--rate N] [--loop N|i]
//       an NMEA 0183 / AIS log to UDP, paced by its sentences' times (or N lines a second),
//       the sentences due together in one datagram, as Bridge Command sends them
//   wake-replay --record can://IF --out FILE|- [--seconds S] [--frames N]
//       a candump -l log of what the bus carries, stamped by the kernel
//   wake-replay LOG --decode [--speed X|max]
//       the JSON objects wake-decode prints, one per decoded PGN or message, paced like a play
//
// A stamp more than an hour from the one before, forward or back, is played as if no time had
// passed, as waked plays it (ingest/log_pacer.hpp). A progress bar goes to stderr when it is a
// terminal; a summary line (frames, sent or decoded, rejected by reason, clock jumps, duration)
// to stderr at the end. Exit status 0, 1 when the log or the interface cannot be used (or
// frames could not be sent), 2 for a bad command line.
#include <CLI/CLI.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "codec/candump.hpp"
#include "codec/decoder.hpp"
#include "codec/framing.hpp"
#include "common/stop_signal.hpp"
#include "ingest/can_socket.hpp"
#include "ingest/can_source.hpp"
#include "ingest/log_pacer.hpp"
#include "ingest/udp_source.hpp"
#include "log_decoder.hpp"
#include "replay.hpp"
#include "version/version.hpp"

namespace {

namespace codec = wake::codec;
namespace can = wake::ingest::can;
namespace rt = wake::replay_tool;
using SteadyClock = std::chrono::steady_clock;

using wake::common::stop_requested;

void say(const std::string& text) {
    std::fprintf(stderr, "wake-replay: %s\n", text.c_str());
}

/// The play's timing, the progress bar and the summary's clock.
class Player {
public:
    Player(std::optional<double> speed, std::uint64_t plays, bool progress)
        : pacer_(speed), plays_(plays), progress_(progress), started_(SteadyClock::now()) {}

    /// Waits until `stamp_s` (the log's clock) is due; false if stopped meanwhile.
    bool wait_for(double stamp_s, const rt::LineReader& in, const rt::Summary& s) {
        const auto due = pacer_.due(stamp_s, SteadyClock::now());
        for (;;) {
            if (stop_requested().load()) return false;
            const auto now = SteadyClock::now();
            tick(in, s, now);
            if (now >= due) return true;
            std::this_thread::sleep_until(std::min(due, now + std::chrono::milliseconds(100)));
        }
    }
    /// The progress bar, at most ten times a second.
    void tick(const rt::LineReader& in, const rt::Summary& s, SteadyClock::time_point now) {
        if (!progress_ || now - last_drawn_ < std::chrono::milliseconds(100)) return;
        last_drawn_ = now;
        const double elapsed = std::chrono::duration<double>(now - started_).count();
        const std::string bar =
            rt::progress_line(in.position(), in.size(), s.frames,
                              elapsed > 0.0 ? static_cast<double>(s.frames) / elapsed : 0.0);
        std::fprintf(stderr, "\r%s\033[K", bar.c_str());
    }
    /// After a play: whether to play again (rewinding the log).
    bool again(rt::LineReader& in) {
        ++plays_done_;
        if (stop_requested().load() || (plays_ != 0 && plays_done_ >= plays_)) return false;
        if (!in.rewind()) return false;
        pacer_.restart();
        return true;
    }
    [[nodiscard]] bool paced() const noexcept { return pacer_.paced(); }
    void finish(rt::Summary& s) {
        if (progress_) std::fprintf(stderr, "\r\033[K");
        s.seconds = std::chrono::duration<double>(SteadyClock::now() - started_).count();
        using Direction = wake::ingest::LogTimeline::Direction;
        s.clock_jumps_forward = pacer_.timeline().jumps(Direction::forward);
        s.clock_jumps_backward = pacer_.timeline().jumps(Direction::backward);
    }

private:
    wake::ingest::LogPacer pacer_;
    std::uint64_t plays_;
    std::uint64_t plays_done_ = 0;
    bool progress_;
    SteadyClock::time_point started_;
    SteadyClock::time_point last_drawn_{};
};

/// Sockets by interface, opened when first needed; each failure said once.
class Buses {
public:
    can::Socket* get(std::string_view name, rt::Summary& s) {
        auto it = sockets_.find(name);
        if (it != sockets_.end()) return it->second.get();
        auto socket = std::make_unique<can::Socket>();
        can::SocketOptions o;
        o.fd_frames = true;  // so CAN FD frames can be sent; classic ones go as they are
        if (const std::error_code ec = socket->open(std::string{name}, o); ec) {
            say("cannot open " + std::string{name} + ": " + ec.message());
            ++s.send_errors;
            socket.reset();
        }
        return sockets_.emplace(std::string{name}, std::move(socket)).first->second.get();
    }

private:
    std::map<std::string, std::unique_ptr<can::Socket>, std::less<>> sockets_;
};

int play_can(rt::LineReader& in, const rt::InterfaceMap& map, Player& player, rt::Summary& s) {
    Buses buses;
    std::uint64_t errors_said = 0;
    do {
        std::string_view text;
        while (!stop_requested().load() && in.next(text)) {
            const auto parsed = codec::candump::parse_line(text);
            if (parsed && !*parsed) continue;
            ++s.frames;
            if (!parsed) {
                s.reject(parsed.error());
                continue;
            }
            const codec::candump::Line& l = **parsed;
            if (l.time_s && !player.wait_for(*l.time_s, in, s)) break;
            player.tick(in, s, SteadyClock::now());
            const auto target = map.target(l.interface);
            if (!target) {
                ++s.skipped;
                continue;
            }
            can::Socket* bus = buses.get(*target, s);
            if (bus == nullptr) {
                ++s.send_errors;
                continue;
            }
            if (const std::error_code ec = bus->send(l.frame); ec) {
                ++s.send_errors;
                if (++errors_said <= 5)
                    say("send on " + std::string{*target} + ": " + ec.message());
                continue;
            }
            ++s.sent;
        }
    } while (!in.error() && player.again(in));
    return in.error() ? 1 : 0;
}

int play_udp(rt::LineReader& in, const wake::ingest::UdpEndpoint& to, std::optional<double> rate,
             Player& player, rt::Summary& s) {
    sockaddr_storage address{};
    socklen_t address_size = 0;
    int family = AF_INET;
    if (to.host.find(':') != std::string::npos) {
        family = AF_INET6;
        auto& a6 = reinterpret_cast<sockaddr_in6&>(address);
        a6.sin6_family = AF_INET6;
        a6.sin6_port = htons(to.port);
        ::inet_pton(AF_INET6, to.host.c_str(), &a6.sin6_addr);
        address_size = sizeof a6;
    } else {
        auto& a4 = reinterpret_cast<sockaddr_in&>(address);
        a4.sin_family = AF_INET;
        a4.sin_port = htons(to.port);
        ::inet_pton(AF_INET, to.host.c_str(), &a4.sin_addr);
        address_size = sizeof a4;
    }
    const int fd = ::socket(family, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        say("cannot open a UDP socket");
        return 1;
    }
    codec::Decoder decoder;
    wake::ingest::DayUnwrapper day;
    rt::DatagramBatcher batch;
    const auto flush = [&] {
        if (batch.empty()) return;
        const std::string_view b = batch.bytes();
        if (::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&address),
                     address_size) < 0) {
            s.send_errors += batch.lines();
        } else {
            s.sent += batch.lines();
            ++s.datagrams;
        }
        batch.clear();
    };
    do {
        std::uint64_t index = 0;
        day.reset();
        std::string_view text;
        while (!stop_requested().load() && in.next(text)) {
            const std::string_view line = codec::nmea::without_log_suffix(text);
            const auto first = line.find_first_not_of(" \t");
            if (first == std::string_view::npos || line[first] == '#') continue;
            const std::string_view sentence = line.substr(first);
            ++s.frames;
            // When this line is due: its own time, a rate's, or with the line before.
            std::optional<double> stamp;
            if (rate) {
                stamp = static_cast<double>(index) / *rate;
            } else if (const auto r = decoder.decode_line(sentence, 0.0);
                       r && *r && (*r)->utc_time_s_of_day) {
                stamp = day.unwrap(*(*r)->utc_time_s_of_day);
            } else if (!r) {
                s.reject(r.error());  // sent all the same: a replay carries what was recorded
            }
            ++index;
            if (stamp) {
                // A new instant: what was due before goes first.
                flush();
                if (!player.wait_for(*stamp, in, s)) break;
            }
            if (!batch.fits(sentence)) flush();
            batch.add(sentence);
            player.tick(in, s, SteadyClock::now());
        }
        flush();
    } while (!in.error() && player.again(in));
    ::close(fd);
    return in.error() ? 1 : 0;
}

int decode(rt::LineReader& in, const std::string& path, Player& player, rt::Summary& s) {
    // The AIS objects' "device" as wake-decode (and gpsdecode) name it: the file, or stdin.
    wake::decode::LogDecoderOptions options;
    options.device = path == "-" ? "stdin" : path;
    wake::decode::LogDecoder decoder{options};
    std::string out;
    const auto flush = [&] {
        std::fwrite(out.data(), 1, out.size(), stdout);
        out.clear();
    };
    do {
        std::string_view text;
        while (!stop_requested().load() && in.next(text)) {
            const auto first = text.find_first_not_of(" \t");
            if (first != std::string_view::npos && text[first] != '#') ++s.frames;
            // Paced by candump stamps (an NMEA log plays as fast as it reads): what was decoded
            // before goes out before the wait. At any speed, so that jumps are counted.
            if (const auto parsed = codec::candump::parse_line(text);
                parsed && *parsed && (*parsed)->time_s) {
                if (player.paced()) {
                    flush();
                    std::fflush(stdout);
                }
                if (!player.wait_for(*(*parsed)->time_s, in, s)) break;
            }
            decoder.line(text, out);
            if (out.size() > (std::size_t{1} << 20)) flush();
            player.tick(in, s, SteadyClock::now());
        }
    } while (!in.error() && player.again(in));
    decoder.finish(out);
    flush();
    if (std::fflush(stdout) != 0) {
        say("cannot write the decoded log to standard output");
        return 1;
    }
    s.decoded = decoder.decoded();
    s.sent = decoder.decoded();
    for (std::size_t i = 0; i < s.rejected.size(); ++i) {
        s.rejected[i] = decoder.rejected(static_cast<codec::Error>(i));
    }
    return in.error() ? 1 : 0;
}

int record(const std::string& interface, const std::string& out_path, double seconds,
           std::uint64_t max_frames, rt::Summary& s) {
    can::Socket socket;
    can::SocketOptions o;
    o.fd_frames = true;
    o.error_frames = true;
    if (const std::error_code ec = socket.open(interface, o); ec) {
        say("cannot open " + interface + ": " + ec.message());
        return 1;
    }
    std::FILE* out = out_path == "-" ? stdout : std::fopen(out_path.c_str(), "w");
    if (out == nullptr) {
        say("cannot write " + out_path);
        return 1;
    }
    // The readiness line (on stdout unless the log goes there): frames sent from now on are
    // recorded.
    if (out != stdout) {
        std::printf("wake-replay recording can://%s to %s\n", interface.c_str(), out_path.c_str());
        std::fflush(stdout);
    } else {
        say("recording " + interface + " to standard output");
    }
    const auto started = SteadyClock::now();
    const auto deadline = seconds > 0.0
                              ? started + std::chrono::duration_cast<SteadyClock::duration>(
                                              std::chrono::duration<double>(seconds))
                              : SteadyClock::time_point::max();
    int status = 0;
    can::Received r;
    std::string text;
    while (!stop_requested().load() && SteadyClock::now() < deadline &&
           (max_frames == 0 || s.frames < max_frames)) {
        pollfd p{socket.native_handle(), POLLIN, 0};
        const int ready = ::poll(&p, 1, 100);
        if (ready <= 0) continue;
        for (;;) {
            const std::error_code ec = socket.receive(r);
            if (ec == std::errc::resource_unavailable_try_again) break;
            if (ec) {
                say(interface + ": " + ec.message());
                status = 1;
                break;
            }
            const std::uint64_t stamp_us =
                r.kernel_time_us > 0 ? r.kernel_time_us
                                     : static_cast<std::uint64_t>(
                                           std::chrono::duration_cast<std::chrono::microseconds>(
                                               std::chrono::system_clock::now().time_since_epoch())
                                               .count());
            text = codec::candump::format_log_line_us(stamp_us, interface, r.frame);
            text.push_back('\n');
            std::fwrite(text.data(), 1, text.size(), out);
            s.frames += 1;
            s.sent += 1;
            if (max_frames != 0 && s.frames >= max_frames) break;
        }
        std::fflush(out);
        if (status != 0) break;
    }
    if (out != stdout) std::fclose(out);
    s.seconds = std::chrono::duration<double>(SteadyClock::now() - started).count();
    return status;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Plays candump and NMEA logs onto a CAN bus or UDP, records a bus, decodes a log"};
    app.set_version_flag("--version", wake::version::line("wake-replay"));
    std::string log_path;
    std::string to;
    std::vector<std::string> assignments;
    std::string speed_text = "1";
    std::string loop_text = "1";
    double rate = 0.0;
    std::string record_uri;
    std::string out_path;
    double seconds = 0.0;
    std::uint64_t max_frames = 0;
    bool decode_only = false;
    bool quiet = false;
    app.add_option("log", log_path, "candump or NMEA 0183 log to play (- for stdin)");
    app.add_option("--to", to, "can://IF, can (the log's own interfaces), or udp://HOST:PORT");
    app.add_option("--map", assignments,
                   "TARGET=SOURCE: frames logged on SOURCE go to TARGET (with --to can)");
    app.add_option("--speed", speed_text, "times the log's own pace, or max (no waiting)");
    app.add_option("--loop", loop_text, "plays of the log: a count, or i without end");
    app.add_option("--rate", rate, "NMEA to UDP: lines a second instead of the sentences' times")
        ->check(CLI::Range(0.001, 1e6));
    app.add_option("--record", record_uri, "can://IF: record the bus as a candump -l log");
    app.add_option("--out", out_path, "with --record: the log to write, - for stdout");
    app.add_option("--seconds", seconds, "with --record: stop after this long")
        ->check(CLI::Range(0.0, 31.0 * 86400.0));
    app.add_option("--frames", max_frames, "with --record: stop after this many frames");
    app.add_flag("--decode", decode_only, "print the log decoded, as wake-decode does");
    app.add_flag("--quiet,-q", quiet, "no progress bar");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    const auto usage = [](const std::string& why) {
        say(why + " (see --help)");
        return 2;
    };
    wake::common::install_stop_handlers();
    rt::Summary summary;

    if (!record_uri.empty()) {
        if (!log_path.empty() || !to.empty() || decode_only) {
            return usage("--record takes no log, --to or --decode");
        }
        const auto interface = wake::ingest::parse_can_uri(record_uri);
        if (!interface) return usage("--record: " + interface.error().message);
        if (out_path.empty()) return usage("--record needs --out FILE (- for stdout)");
        if (!can::kernel_has_can()) {
            say("this kernel has no SocketCAN (socket(AF_CAN) fails): tools/vcan-vm runs a "
                "kernel that has");
            return 1;
        }
        const int status = record(*interface, out_path, seconds, max_frames, summary);
        char line[128];
        std::snprintf(line, sizeof line, "%llu frames recorded from %s in %.2f s",
                      static_cast<unsigned long long>(summary.frames), interface->c_str(),
                      summary.seconds);
        say(line);
        return status;
    }

    if (log_path.empty()) return usage("no log given");
    if (decode_only == !to.empty()) return usage("give either --to or --decode");
    std::optional<double> speed;
    if (speed_text != "max") {
        char* end = nullptr;
        const double v = std::strtod(speed_text.c_str(), &end);
        if (end == speed_text.c_str() || *end != '\0' || !(v > 0.0) || v > 1e6) {
            return usage("--speed: expected a number above 0, or max");
        }
        speed = v;
    }
    std::uint64_t plays = 0;
    if (loop_text != "i") {
        char* end = nullptr;
        plays = std::strtoull(loop_text.c_str(), &end, 10);
        if (end == loop_text.c_str() || *end != '\0' || plays == 0) {
            return usage("--loop: expected a count from 1, or i");
        }
    }
    auto opened = rt::LineReader::open(log_path);
    if (!opened) {
        say(opened.error().message);
        return 1;
    }
    rt::LineReader& in = *opened;
    const bool progress = !quiet && ::isatty(STDERR_FILENO) == 1;
    int status = 0;
    std::string_view sent_word = "sent";
    if (decode_only) {
        if (!assignments.empty() || rate > 0.0) return usage("--decode takes no --map or --rate");
        Player player{speed, plays, progress};
        status = decode(in, log_path, player, summary);
        player.finish(summary);
        sent_word = "printed";
    } else if (to.rfind("udp://", 0) == 0) {
        const auto endpoint = wake::ingest::parse_udp_uri(to);
        if (!endpoint || endpoint->port == 0) {
            return usage("--to: " + (endpoint ? std::string{"port 0 is no destination"}
                                              : endpoint.error().message));
        }
        if (!assignments.empty()) return usage("--map is for --to can");
        Player player{rate > 0.0 && speed ? std::optional<double>{1.0} : speed, plays, progress};
        status = play_udp(in, *endpoint, rate > 0.0 ? std::optional{rate} : std::nullopt, player,
                          summary);
        player.finish(summary);
    } else if (to == "can" || to.rfind("can://", 0) == 0) {
        rt::InterfaceMap map;
        if (to != "can") {
            const auto interface = wake::ingest::parse_can_uri(to);
            if (!interface) return usage("--to: " + interface.error().message);
            if (!assignments.empty()) return usage("--map goes with --to can, not can://IF");
            map.send_all_to(*interface);
        }
        for (const std::string& a : assignments) {
            if (const auto added = map.add_assignment(a); !added) {
                return usage("--map: " + added.error().message);
            }
        }
        if (!can::kernel_has_can()) {
            say("this kernel has no SocketCAN (socket(AF_CAN) fails): tools/vcan-vm runs a "
                "kernel that has");
            return 1;
        }
        Player player{speed, plays, progress};
        status = play_can(in, map, player, summary);
        player.finish(summary);
    } else {
        return usage("--to: expected can://IF, can or udp://HOST:PORT");
    }
    say(rt::summary_line(summary, sent_word).substr(std::string_view{"wake-replay: "}.size()));
    if (in.error()) say("read error in " + log_path);
    if (status == 0 && summary.send_errors > 0) status = 1;
    return status;
}
