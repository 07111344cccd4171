// Decode rate of wake::codec::Decoder::decode_line beside gpsd's gpsdecode, on the same input in
// the same run (docs/performance.md, "Daemon, decoders and stream").
//
// gpsdecode is a program, not a library, so the comparison is between processes: gpsdecode runs
// as a child reading the input file on stdin with its output thrown away, and its CPU time
// (user + system, from getrusage(RUSAGE_CHILDREN)) is set against the CPU time of this thread
// decoding the same bytes, already in memory, line by line. CPU time rather than wall time,
// because the machine is shared: a descheduled process loses wall time, not CPU time. Both are
// printed. The two are alternated repetition by repetition (ours, theirs, ours, theirs, …) so
// that load from other work falls on both alike, and medians are reported.
//
// Inputs, written to a scratch folder so that both read the very same bytes:
//   - AIS, all types: the `!` sentences of gpsd's sample.aivdm (comments dropped, and the
//     receiver metadata that USCG NAIS logs append after `*hh`, which gpsd ignores and the codec
//     rejects), the whole list repeated in order until the file is a few MB, so multi-sentence
//     messages stay whole. The codec unpacks only the types that carry a vessel's state
//     (1-3, 5, 18, 19, 24) and answers unsupported_type for the others after reading their
//     header, while gpsdecode decodes every field of every type: on this input it does more.
//   - AIS, vessel-state types: the messages of types 1-3, 5, 18, 19 and 24 of the same file,
//     repeated likewise: both sides decode every field of every message. The target figure.
//   - NMEA 0183: a generated own-ship feed, RMC GGA HDT VTG ROT VHW in turn with correct
//     checksums and changing values. Talkers GP, II and TI: gpsd 3.22's packet lexer accepts
//     those, while it discards HE and VD sentences (HEHDT, VDVHW) byte by byte as noise, which
//     would make it both slower and not decoding. gpsdecode then decodes RMC, GGA, VTG and HDT
//     and frames ROT and VHW, for which it has no decoder ("No decoder for sentence type" at
//     -D 9); the codec decodes all six. The ratio is printed with that caveat.
// End to end, the tools: wake-decode (JSON lines) beside `gpsdecode -j`, each a child process.
//
// gpsdecode -c prints AIS in a pipe-separated dump: it decodes every field, without JSON. Each
// gpsdecode figure includes its start-up (exec, dynamic linking), printed on its own from an
// empty input; with inputs of a few MB it is under 5 % of the time.
//
// Run: build/release/tests/bench/wake-bench-decode ../shared/corpora/gpsd/sample.aivdm
//      [--repetitions 9] [--megabytes 3]
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "codec/decoder.hpp"
#include "codec/error.hpp"
#include "codec/framing.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace codec = wake::codec;

constexpr const char* gpsdecode_bin = "/usr/bin/gpsdecode";

/// One timed run: wall and CPU seconds.
struct Timing {
    double wall_s = 0.0;
    double cpu_s = 0.0;
};

double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Medians over the repetitions of one measured thing.
struct Series {
    std::vector<double> wall_s;
    std::vector<double> cpu_s;
    void add(const Timing& t) {
        wall_s.push_back(t.wall_s);
        cpu_s.push_back(t.cpu_s);
    }
    [[nodiscard]] double wall() const { return median(wall_s); }
    [[nodiscard]] double cpu() const { return median(cpu_s); }
};

double thread_cpu_s() {
    timespec ts{};
    ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double children_cpu_s() {
    rusage ru{};
    ::getrusage(RUSAGE_CHILDREN, &ru);
    const auto s = [](const timeval& tv) {
        return static_cast<double>(tv.tv_sec) + static_cast<double>(tv.tv_usec) * 1e-6;
    };
    return s(ru.ru_utime) + s(ru.ru_stime);
}

/// Runs `argv` with stdin from `input` and stdout to /dev/null, waits for it. RUSAGE_CHILDREN
/// only counts children that have been waited for, so the difference around the wait is this
/// child's CPU time alone. Nothing when it cannot start or exits non-zero.
std::optional<Timing> run_child(const std::vector<std::string>& argv, const fs::path& input) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, input.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const double cpu0 = children_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    pid_t pid = -1;
    const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return std::nullopt;
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid) return std::nullopt;
    const auto t1 = std::chrono::steady_clock::now();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
    return Timing{std::chrono::duration<double>(t1 - t0).count(), children_cpu_s() - cpu0};
}

std::string checksummed(std::string_view body) {
    const unsigned c = wake::codec::nmea::checksum(body);
    char hex[4];
    std::snprintf(hex, sizeof hex, "%02X", c);
    return "$" + std::string{body} + "*" + hex;
}

/// The `!` sentences of a gpsd-style AIS log, each cut after its `*hh`.
std::vector<std::string> ais_sentences(const fs::path& log) {
    std::ifstream in{log};
    std::vector<std::string> out;
    std::string line;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
        if (line.empty() || line[0] != '!') continue;
        const std::size_t star = line.find('*');
        if (star != std::string::npos && star + 3 <= line.size()) line.resize(star + 3);
        out.push_back(line);
    }
    return out;
}

/// An own-ship feed at 1 Hz per sentence kind: a ship turning slowly at 10-14 kn.
std::vector<std::string> nmea_sentences(std::size_t count) {
    std::vector<std::string> out;
    out.reserve(count);
    char body[128];
    for (std::size_t i = 0; out.size() < count; ++i) {
        const double t = static_cast<double>(i);
        const int hh = static_cast<int>(i / 3600 % 24);
        const int mm = static_cast<int>(i / 60 % 60);
        const int ss = static_cast<int>(i % 60);
        const double heading = std::fmod(37.0 + 0.35 * t, 360.0);
        const double sog = 12.0 + 2.0 * std::sin(t / 50.0);
        const double lat_min = 57.0 + std::fmod(0.002 * t, 2.0);
        const double lon_min = 3.0 + std::fmod(0.003 * t, 2.0);
        const double rot = 21.0 * std::sin(t / 80.0);
        const char* kinds[] = {"RMC", "GGA", "HDT", "VTG", "ROT", "VHW"};
        for (const char* kind : kinds) {
            const std::string_view k{kind};
            if (k == "RMC") {
                std::snprintf(
                    body, sizeof body,
                    "GPRMC,%02d%02d%02d.00,A,51%07.4f,N,004%07.4f,E,%.1f,%.1f,131226,1.2,W,A", hh,
                    mm, ss, lat_min, lon_min, sog, heading);
            } else if (k == "GGA") {
                std::snprintf(
                    body, sizeof body,
                    "GPGGA,%02d%02d%02d.00,51%07.4f,N,004%07.4f,E,1,09,0.9,12.3,M,47.0,M,,", hh, mm,
                    ss, lat_min, lon_min);
            } else if (k == "HDT") {
                std::snprintf(body, sizeof body, "IIHDT,%.1f,T", heading);
            } else if (k == "VTG") {
                std::snprintf(body, sizeof body, "GPVTG,%.1f,T,%.1f,M,%.1f,N,%.1f,K,A", heading,
                              std::fmod(heading + 1.2, 360.0), sog, sog * 1.852);
            } else if (k == "ROT") {
                std::snprintf(body, sizeof body, "TIROT,%.1f,A", rot);
            } else {
                std::snprintf(body, sizeof body, "IIVHW,%.1f,T,%.1f,M,%.1f,N,%.1f,K", heading,
                              std::fmod(heading + 1.2, 360.0), sog - 0.4, (sog - 0.4) * 1.852);
            }
            out.push_back(checksummed(body));
            if (out.size() == count) break;
        }
    }
    return out;
}

/// `lines` repeated whole, in order, to at least `bytes`, one per line. Sentences in the file.
std::size_t write_repeated(const fs::path& path, const std::vector<std::string>& lines,
                           std::size_t bytes) {
    std::ofstream out{path, std::ios::binary};
    std::size_t written = 0;
    std::size_t sentences = 0;
    while (written < bytes) {
        for (const std::string& l : lines) {
            out << l << '\n';
            written += l.size() + 1;
            ++sentences;
        }
    }
    return sentences;
}

std::string read_file(const fs::path& path) {
    std::ifstream in{path, std::ios::binary};
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// What our decoder made of one pass over the input.
struct Tally {
    std::size_t lines = 0;
    std::size_t observations = 0;  ///< complete messages turned into an observation
    std::size_t pending = 0;       ///< AIS fragments waiting for the rest of their message
    std::map<codec::Error, std::size_t> rejected;
    double sink = 0.0;  ///< folds decoded values in, so the work cannot be dropped
};

/// One pass of the library over `text`, as a source would run it: split into lines, decode
/// each with one Decoder for the whole feed.
Tally decode_all(std::string_view text, const codec::DecoderOptions& options) {
    codec::Decoder decoder{options};
    Tally tally;
    for (std::string_view line = codec::nmea::next_line(text); !line.empty();
         line = codec::nmea::next_line(text)) {
        ++tally.lines;
        auto result = decoder.decode_line(line, 0.0);
        if (!result) {
            ++tally.rejected[result.error()];
        } else if (!result->has_value()) {
            ++tally.pending;
        } else {
            ++tally.observations;
            const codec::Observation& o = **result;
            tally.sink += o.heading_true_deg.value_or(0.0) + o.lat_deg.value_or(0.0) +
                          static_cast<double>(o.mmsi);
        }
    }
    return tally;
}

Timing time_ours(std::string_view text, const codec::DecoderOptions& options, Tally& tally) {
    const double cpu0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    tally = decode_all(text, options);
    const auto t1 = std::chrono::steady_clock::now();
    return Timing{std::chrono::duration<double>(t1 - t0).count(), thread_cpu_s() - cpu0};
}

std::string describe(const Tally& t) {
    std::string s = std::to_string(t.observations) + " observations, " + std::to_string(t.pending) +
                    " fragments pending";
    for (const auto& [e, n] : t.rejected) {
        s += ", " + std::string{codec::error_name(e)} + " " + std::to_string(n);
    }
    return s;
}

std::size_t count_lines(const fs::path& path) {
    std::ifstream in{path};
    std::size_t n = 0;
    std::string line;
    while (std::getline(in, line)) ++n;
    return n;
}

/// The messages of `sentences` that the codec turns into observations (types 1-3, 5, 18, 19,
/// 24), each with all its fragments, in their order.
std::vector<std::string> vessel_state_only(const std::vector<std::string>& sentences,
                                           const codec::DecoderOptions& options) {
    codec::Decoder decoder{options};
    std::vector<std::string> out;
    std::vector<std::string> group;
    for (const std::string& line : sentences) {
        group.push_back(line);
        auto result = decoder.decode_line(line, 0.0);
        if (result && !result->has_value()) continue;  // more fragments to come
        if (result) out.insert(out.end(), group.begin(), group.end());
        group.clear();
    }
    return out;
}

/// One input file and everything measured on it.
struct Input {
    const char* label;
    fs::path path;
    std::string text;
    std::size_t sentences = 0;
    Series ours, gpsdecode_c, gpsdecode_j, wake_decode;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Decode rate of wake::codec beside gpsdecode, on the same input, same run"};
    std::string corpus = "../shared/corpora/gpsd/sample.aivdm";
    int repetitions = 9;
    double megabytes = 3.0;
    std::string scratch;
    app.add_option("corpus", corpus, "gpsd-style AIS log (sample.aivdm)");
    app.add_option("--repetitions", repetitions, "timed passes of each, interleaved")
        ->check(CLI::Range(1, 1000));
    app.add_option("--megabytes", megabytes, "size of each input file")
        ->check(CLI::Range(0.01, 1000.0));
    app.add_option("--scratch", scratch,
                   "folder for the input files, kept (default: a temporary "
                   "one, removed)");
    CLI11_PARSE(app, argc, argv);

    // gpsd accepts AIS sentences longer than NMEA 0183's 82 characters, and so does the
    // comparison: the same lines must count as decoded on both sides.
    codec::DecoderOptions options;
    options.sentence.max_sentence_length = 4096;

    const std::vector<std::string> ais = ais_sentences(corpus);
    if (ais.empty()) {
        std::fprintf(stderr, "wake-bench-decode: no AIS sentences in %s\n", corpus.c_str());
        return 1;
    }
    const fs::path dir = scratch.empty() ? fs::temp_directory_path() /
                                               ("wake-bench-decode-" + std::to_string(::getpid()))
                                         : fs::path{scratch};
    fs::create_directories(dir);
    const auto bytes = static_cast<std::size_t>(megabytes * 1024.0 * 1024.0);
    Input inputs[] = {
        {"AIS, all types", dir / "ais-all.nmea", {}, 0, {}, {}, {}, {}},
        {"AIS, vessel-state types", dir / "ais-vessel-state.nmea", {}, 0, {}, {}, {}, {}},
        {"NMEA 0183 own ship", dir / "own-ship.nmea", {}, 0, {}, {}, {}, {}},
    };
    inputs[0].sentences = write_repeated(inputs[0].path, ais, bytes);
    inputs[1].sentences = write_repeated(inputs[1].path, vessel_state_only(ais, options), bytes);
    inputs[2].sentences = write_repeated(inputs[2].path, nmea_sentences(6000), bytes);
    const fs::path empty_file = dir / "empty.nmea";
    std::ofstream{empty_file};
    for (Input& in : inputs) in.text = read_file(in.path);

    const bool have_gpsdecode = ::access(gpsdecode_bin, X_OK) == 0;
    const std::string wake_decode_bin = WAKE_DECODE_BIN;
    const bool have_wake_decode = ::access(wake_decode_bin.c_str(), X_OK) == 0;

    std::printf("inputs in %s (%zu AIS sentences taken from %s)\n", dir.c_str(), ais.size(),
                corpus.c_str());
    for (const Input& in : inputs) {
        const Tally t = decode_all(in.text, options);
        std::printf("  %-24s %7zu sentences, %.2f MB; ours: %s\n", in.label, in.sentences,
                    static_cast<double>(in.text.size()) / 1048576.0, describe(t).c_str());
        if (have_gpsdecode) {
            // What gpsdecode makes of it, for the record.
            const fs::path out = dir / "gpsdecode.out";
            const std::string cmd =
                std::string{gpsdecode_bin} + " -j < " + in.path.string() + " > " + out.string();
            if (std::system(cmd.c_str()) == 0) {
                std::printf("  %-24s gpsdecode -j prints %zu JSON lines\n", "", count_lines(out));
            }
        }
    }
    if (!have_gpsdecode) {
        std::printf("%s not found (Debian package gpsd-clients): our figures alone\n",
                    gpsdecode_bin);
    }
    std::fflush(stdout);

    Series startup;
    Tally tally;
    double sink = 0.0;
    bool child_failed = false;
    const auto child = [&](Series& s, const std::vector<std::string>& command, const fs::path& in) {
        if (const auto t = run_child(command, in)) {
            s.add(*t);
        } else {
            child_failed = true;
        }
    };
    for (int r = 0; r < repetitions; ++r) {
        for (Input& in : inputs) {
            in.ours.add(time_ours(in.text, options, tally));
            sink += tally.sink;
            if (have_gpsdecode) {
                child(in.gpsdecode_c, {gpsdecode_bin, "-c"}, in.path);
                child(in.gpsdecode_j, {gpsdecode_bin, "-j"}, in.path);
            }
            if (have_wake_decode) child(in.wake_decode, {wake_decode_bin, "-"}, in.path);
        }
        if (have_gpsdecode) child(startup, {gpsdecode_bin, "-c"}, empty_file);
        std::fprintf(stderr, "repetition %d/%d done\n", r + 1, repetitions);
    }
    if (child_failed) std::printf("note: a child process failed to start or exited non-zero\n");

    const auto rate = [](std::size_t n, double s) { return static_cast<double>(n) / s / 1e6; };
    std::printf("\nmedians of %d interleaved repetitions; rates in M sentences/s, one core\n",
                repetitions);
    std::printf("%-50s %9s %9s %9s %9s\n", "", "cpu s", "wall s", "M/s cpu", "M/s wall");
    const auto row = [&](const Input& in, const char* what, const Series& s) {
        if (s.cpu_s.empty()) return;
        const std::string name = std::string{in.label} + ", " + what;
        std::printf("%-50s %9.4f %9.4f %9.3f %9.3f\n", name.c_str(), s.cpu(), s.wall(),
                    rate(in.sentences, s.cpu()), rate(in.sentences, s.wall()));
    };
    for (const Input& in : inputs) {
        row(in, "Decoder::decode_line", in.ours);
        row(in, "gpsdecode -c", in.gpsdecode_c);
        row(in, "gpsdecode -j", in.gpsdecode_j);
        row(in, "wake-decode (JSON)", in.wake_decode);
    }
    if (!startup.cpu_s.empty()) {
        std::printf("%-50s %9.4f %9.4f\n", "gpsdecode start-up (empty input)", startup.cpu(),
                    startup.wall());
    }

    std::printf("\ndecode rate, Decoder::decode_line, cpu time:\n");
    for (const Input& in : inputs) {
        std::printf("  %-24s %.3f M sentences/s\n", in.label, rate(in.sentences, in.ours.cpu()));
    }
    if (have_gpsdecode) {
        std::printf("times faster than gpsdecode -c (cpu; wall in brackets):\n");
        for (const Input& in : inputs) {
            if (in.gpsdecode_c.cpu_s.empty()) continue;
            std::printf(
                "  %-24s %6.2fx (%.2fx)%s\n", in.label, in.gpsdecode_c.cpu() / in.ours.cpu(),
                in.gpsdecode_c.wall() / in.ours.wall(), &in == &inputs[1] ? "  target >= 5x" : "");
        }
        std::printf("  (NMEA 0183: gpsdecode decodes RMC GGA VTG HDT and only frames ROT VHW)\n");
    }
    if (have_gpsdecode && have_wake_decode) {
        std::printf(
            "end to end to JSON, wake-decode times faster than gpsdecode -j (cpu; wall):\n");
        for (const Input& in : inputs) {
            if (in.gpsdecode_j.cpu_s.empty() || in.wake_decode.cpu_s.empty()) continue;
            std::printf("  %-24s %6.2fx (%.2fx)\n", in.label,
                        in.gpsdecode_j.cpu() / in.wake_decode.cpu(),
                        in.gpsdecode_j.wall() / in.wake_decode.wall());
        }
    }
    std::printf("(checksum of decoded values: %g)\n", sink);
    if (scratch.empty()) fs::remove_all(dir);
    return 0;
}
