// Decode rates of wake::codec beside the field's reference decoders, on the same input in the
// same run (docs/performance.md, "Decoders"): NMEA 0183 and AIS beside gpsd's gpsdecode, NMEA 2000
// candump logs beside canboat's analyzerjs (@canboat/canboatjs, on node).
//
// gpsdecode and analyzerjs are programs, not libraries, so the comparison is between processes:
// each runs as a child reading the input file on stdin with its output thrown away, and its CPU
// time (user + system, from getrusage(RUSAGE_CHILDREN); all of node's threads for analyzerjs) is
// set against the CPU time of this thread decoding the same bytes, already in memory, and
// against wake-decode, a child like them. CPU time rather than wall time, because the machine
// is shared: a descheduled process loses wall time, not CPU time. Both are printed. Everything
// is alternated repetition by repetition (ours, theirs, ours, theirs, …) so that load from other
// work falls on all alike; medians are reported, with the spread (half the range over the
// median), and each ratio is the median of the ratios of one repetition, with its range.
//
// Inputs, written to a scratch folder so that all read the very same bytes:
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
//   - candump, all frames: canboat's candumpSample1-3 (three of candump's forms) one after the
//     other, repeated whole to a few MB. The codec decodes 12 PGNs and answers unsupported_pgn
//     for the others from the identifier alone, while analyzerjs decodes every PGN it knows.
//   - candump, decoded PGNs: only the frames of those 12 PGNs, repeated likewise: both decode
//     every frame (analyzerjs more fields of each: SIDs, reserved bits, enums by name).
// End to end, the tools: wake-decode (JSON lines) beside `gpsdecode -j` and beside analyzerjs,
// and on candump `wake-replay - --decode --speed max` (the same JSON through wake-replay's
// player) beside analyzerjs, each a child process.
//
// gpsdecode -c prints AIS in a pipe-separated dump: it decodes every field, without JSON. Each
// child's figure includes its start-up (exec, dynamic linking; node's start and canboat's PGN
// database for analyzerjs), printed on its own from an empty input: under 5 % of gpsdecode's
// time with inputs of a few MB, a fifth of analyzerjs's, so its ratio is printed without it too.
//
// Run: build/release/tests/bench/wake-bench-decode ../shared/corpora/gpsd/sample.aivdm
//      [--repetitions 9] [--megabytes 3] [--canboat ../shared/corpora/canboat]
//      [--analyzerjs build/npm/node_modules/.bin/analyzerjs]
#include <CLI/CLI.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/candump.hpp"
#include "codec/decoder.hpp"
#include "codec/error.hpp"
#include "codec/framing.hpp"
#include "codec/n2k.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
namespace codec = wake::codec;
namespace n2k = wake::codec::n2k;

constexpr const char* gpsdecode_bin = "/usr/bin/gpsdecode";
constexpr const char* candump_samples[] = {"candumpSample1.txt", "candumpSample2.txt",
                                           "candumpSample3.txt"};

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
    /// Half the range of the CPU times over their median, in percent.
    [[nodiscard]] double cpu_spread_percent() const {
        if (cpu_s.empty()) return std::nan("");
        const auto [lo, hi] = std::minmax_element(cpu_s.begin(), cpu_s.end());
        return 50.0 * (*hi - *lo) / cpu();
    }
};

/// `theirs` over `ours`, repetition by repetition (each pair measured back to back): the
/// median and range of the ratios. `less_*` is taken off each side first (start-up).
struct Ratio {
    double median = std::nan("");
    double min = std::nan("");
    double max = std::nan("");
};
Ratio ratio(const std::vector<double>& theirs, const std::vector<double>& ours,
            double less_theirs = 0.0, double less_ours = 0.0) {
    std::vector<double> r;
    for (std::size_t i = 0; i < std::min(theirs.size(), ours.size()); ++i) {
        r.push_back((theirs[i] - less_theirs) / (ours[i] - less_ours));
    }
    if (r.empty()) return {};
    const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
    return Ratio{median(r), *lo, *hi};
}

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

/// Runs `argv` with stdin from `input` and stdout and stderr to /dev/null (analyzerjs prints
/// a stack for each line it has no parser for), waits for it. RUSAGE_CHILDREN
/// only counts children that have been waited for, so the difference around the wait is this
/// child's CPU time alone. Nothing when it cannot start or exits non-zero.
std::optional<Timing> run_child(const std::vector<std::string>& argv, const fs::path& input) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, input.c_str(), O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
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
    std::size_t lines = 0;         ///< lines (NMEA 0183) or frames (candump) decoded
    std::size_t observations = 0;  ///< complete messages turned into an observation
    std::size_t pending = 0;       ///< AIS fragments or fast-packet frames waiting for the rest
    /// Per reason; an array, as a map's look-up per line would be timed with the decoder.
    std::array<std::size_t, codec::error_count> rejected{};
    double sink = 0.0;  ///< folds decoded values in, so the work cannot be dropped

    /// One decoder result: an observation, nothing yet, or a reason.
    template <class R>
    void count(const R& result) {
        ++lines;
        if (!result) {
            ++rejected[static_cast<std::size_t>(result.error())];
        } else if (!result->has_value()) {
            ++pending;
        } else {
            ++observations;
            const codec::Observation& o = **result;
            sink += o.heading_true_deg.value_or(0.0) + o.lat_deg.value_or(0.0) +
                    static_cast<double>(o.mmsi);
        }
    }
};

/// One pass of the library over `text`, as a source would run it: split into lines, decode
/// each with one Decoder for the whole feed.
Tally decode_all(std::string_view text, const codec::DecoderOptions& options) {
    codec::Decoder decoder{options};
    Tally tally;
    for (std::string_view line = codec::nmea::next_line(text); !line.empty();
         line = codec::nmea::next_line(text)) {
        tally.count(decoder.decode_line(line, 0.0));
    }
    return tally;
}

/// A candump line parsed once, so that the NMEA 2000 decoder can be timed alone.
struct StampedFrame {
    n2k::CanFrame frame;
    std::optional<double> time_s;
};

std::vector<StampedFrame> parse_frames(std::string_view text) {
    std::vector<StampedFrame> out;
    for (std::string_view line = codec::nmea::next_line(text); !line.empty();
         line = codec::nmea::next_line(text)) {
        const auto parsed = codec::candump::parse_line(line);
        if (parsed && *parsed) out.push_back({(*parsed)->frame, (*parsed)->time_s});
    }
    return out;
}

/// `passes` passes of one NMEA 2000 decoder over parsed frames: as the candump: source runs it
/// (observations alone) or as wake-decode does (`with_fields`: canboat's fields too). A log
/// without stamps never times a fast packet out.
Tally decode_frames(const std::vector<StampedFrame>& frames, bool with_fields, int passes) {
    n2k::Decoder decoder;
    std::vector<n2k::Field> fields;
    Tally tally;
    double last_s = 0.0;
    for (int pass = 0; pass < passes; ++pass) {
        for (const StampedFrame& f : frames) {
            if (f.time_s) last_s = *f.time_s;
            tally.count(decoder.decode_frame(f.frame, last_s, with_fields ? &fields : nullptr));
            tally.sink += static_cast<double>(fields.size());
        }
    }
    return tally;
}

/// The same from the log's text: each line parsed (candump::parse_line), then decoded.
Tally parse_and_decode(std::string_view text, int passes) {
    n2k::Decoder decoder;
    Tally tally;
    double last_s = 0.0;
    for (int pass = 0; pass < passes; ++pass) {
        std::string_view rest = text;
        for (std::string_view line = codec::nmea::next_line(rest); !line.empty();
             line = codec::nmea::next_line(rest)) {
            const auto parsed = codec::candump::parse_line(line);
            if (!parsed) {
                ++tally.lines;
                ++tally.rejected[static_cast<std::size_t>(parsed.error())];
                continue;
            }
            if (!*parsed) continue;  // a comment, candump 4.0's header
            if ((*parsed)->time_s) last_s = *(*parsed)->time_s;
            tally.count(decoder.decode_frame((*parsed)->frame, last_s));
        }
    }
    return tally;
}

/// CPU and wall time of `work` on this thread.
template <class Work>
Timing timed(Work&& work) {
    const double cpu0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    work();
    const auto t1 = std::chrono::steady_clock::now();
    return Timing{std::chrono::duration<double>(t1 - t0).count(), thread_cpu_s() - cpu0};
}

std::string describe(const Tally& t, const char* what = "fragments") {
    std::string s = std::to_string(t.observations) + " observations, " + std::to_string(t.pending) +
                    " " + what + " pending";
    for (std::size_t e = 0; e < t.rejected.size(); ++e) {
        if (t.rejected[e] == 0) continue;
        s += ", " + std::string{codec::error_name(static_cast<codec::Error>(e))} + " " +
             std::to_string(t.rejected[e]);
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

/// The lines of canboat's candump samples in `dir`, one file after the other; empty when one
/// is missing.
std::vector<std::string> candump_lines(const fs::path& dir) {
    std::vector<std::string> out;
    for (const char* name : candump_samples) {
        std::ifstream in{dir / name};
        if (!in) return {};
        std::string line;
        while (std::getline(in, line)) out.push_back(line);
    }
    return out;
}

/// The frames of `lines` of the PGNs the codec decodes.
std::vector<std::string> decoded_pgns_only(const std::vector<std::string>& lines) {
    std::vector<std::string> out;
    for (const std::string& line : lines) {
        const auto parsed = codec::candump::parse_line(line);
        if (!parsed || !*parsed) continue;
        const n2k::CanFrame& f = (*parsed)->frame;
        if (!f.extended || f.rtr || f.error || f.fd) continue;
        if (n2k::is_decoded(n2k::parse_can_id(f.id).pgn)) out.push_back(line);
    }
    return out;
}

/// One candump input and everything measured on it.
struct CandumpInput {
    CandumpInput(const char* l, fs::path p) : label(l), path(std::move(p)) {}
    const char* label;
    fs::path path;
    std::string text;
    std::vector<StampedFrame> frames;
    Series observations, with_fields, parse_decode, wake_decode, wake_replay, analyzerjs;
};

/// The objects analyzerjs prints for `input`, for the record.
std::size_t analyzerjs_objects(const std::string& analyzerjs, const fs::path& input,
                               const fs::path& out) {
    const std::string cmd =
        "'" + analyzerjs + "' < '" + input.string() + "' > '" + out.string() + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) return 0;
    std::ifstream in{out};
    std::size_t n = 0;
    std::string line;
    while (std::getline(in, line)) n += !line.empty() && line[0] == '{' ? 1U : 0U;
    return n;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Decode rates of wake::codec beside gpsdecode and canboat's analyzerjs, on the same "
        "input, same run"};
    std::string corpus = "../shared/corpora/gpsd/sample.aivdm";
    std::string canboat = "../shared/corpora/canboat";
    std::string analyzerjs = WAKE_CANBOATJS_ANALYZER;
    int repetitions = 9;
    double megabytes = 3.0;
    int frame_passes = 10;
    std::string scratch;
    app.add_option("corpus", corpus, "gpsd-style AIS log (sample.aivdm)");
    app.add_option("--canboat", canboat, "folder of canboat's candumpSample1-3.txt");
    app.add_option("--analyzerjs", analyzerjs, "canboatjs's analyzerjs");
    app.add_option("--repetitions", repetitions, "timed passes of each, interleaved")
        ->check(CLI::Range(1, 1000));
    app.add_option("--megabytes", megabytes, "size of each input file")
        ->check(CLI::Range(0.01, 1000.0));
    app.add_option("--frame-passes", frame_passes,
                   "passes over the parsed frames in each timing of the NMEA 2000 decoder alone")
        ->check(CLI::Range(1, 1000));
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

    const std::vector<std::string> can = candump_lines(canboat);
    std::vector<CandumpInput> candump;
    if (!can.empty()) {
        candump.emplace_back("candump, all frames", dir / "candump-all.log");
        candump.emplace_back("candump, decoded PGNs", dir / "candump-decoded.log");
        write_repeated(candump[0].path, can, bytes);
        write_repeated(candump[1].path, decoded_pgns_only(can), bytes);
        for (CandumpInput& in : candump) {
            in.text = read_file(in.path);
            in.frames = parse_frames(in.text);
        }
    }

    const bool have_gpsdecode = ::access(gpsdecode_bin, X_OK) == 0;
    const std::string wake_decode_bin = WAKE_DECODE_BIN;
    const bool have_wake_decode = ::access(wake_decode_bin.c_str(), X_OK) == 0;
    const std::string wake_replay_bin = WAKE_REPLAY_BIN;
    const bool have_wake_replay = ::access(wake_replay_bin.c_str(), X_OK) == 0;
    const bool have_analyzerjs = ::access(analyzerjs.c_str(), X_OK) == 0;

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
    if (candump.empty()) {
        std::printf("no candumpSample1-3.txt in %s: no NMEA 2000 figures\n", canboat.c_str());
    } else {
        std::printf("candump inputs: %zu lines of candumpSample1-3.txt from %s\n", can.size(),
                    canboat.c_str());
    }
    for (const CandumpInput& in : candump) {
        const Tally t = decode_frames(in.frames, false, 1);
        std::printf("  %-24s %7zu frames, %.2f MB; ours: %s\n", in.label, in.frames.size(),
                    static_cast<double>(in.text.size()) / 1048576.0,
                    describe(t, "fast-packet frames").c_str());
        if (have_analyzerjs) {
            std::printf("  %-24s analyzerjs prints %zu JSON objects\n", "",
                        analyzerjs_objects(analyzerjs, in.path, dir / "analyzerjs.out"));
        }
    }
    if (!candump.empty() && !have_analyzerjs) {
        std::printf("%s not found (tools/wake.sh installs it): our figures alone\n",
                    analyzerjs.c_str());
    }
    std::fflush(stdout);

    Series startup, analyzerjs_startup, wake_decode_startup;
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
            in.ours.add(timed([&] { tally = decode_all(in.text, options); }));
            sink += tally.sink;
            if (have_gpsdecode) {
                child(in.gpsdecode_c, {gpsdecode_bin, "-c"}, in.path);
                child(in.gpsdecode_j, {gpsdecode_bin, "-j"}, in.path);
            }
            if (have_wake_decode) child(in.wake_decode, {wake_decode_bin, "-"}, in.path);
        }
        for (CandumpInput& in : candump) {
            in.observations.add(
                timed([&] { tally = decode_frames(in.frames, false, frame_passes); }));
            sink += tally.sink;
            in.with_fields.add(
                timed([&] { tally = decode_frames(in.frames, true, frame_passes); }));
            sink += tally.sink;
            in.parse_decode.add(timed([&] { tally = parse_and_decode(in.text, frame_passes); }));
            sink += tally.sink;
            if (have_wake_decode) child(in.wake_decode, {wake_decode_bin, "-"}, in.path);
            if (have_wake_replay) {
                child(in.wake_replay, {wake_replay_bin, "-", "--decode", "--speed", "max", "-q"},
                      in.path);
            }
            if (have_analyzerjs) child(in.analyzerjs, {analyzerjs}, in.path);
        }
        if (have_gpsdecode) child(startup, {gpsdecode_bin, "-c"}, empty_file);
        if (have_wake_decode) child(wake_decode_startup, {wake_decode_bin, "-"}, empty_file);
        if (have_analyzerjs && !candump.empty()) {
            child(analyzerjs_startup, {analyzerjs}, empty_file);
        }
        std::fprintf(stderr, "repetition %d/%d done\n", r + 1, repetitions);
    }
    if (child_failed) std::printf("note: a child process failed to start or exited non-zero\n");

    const auto rate = [](std::size_t n, double s) { return static_cast<double>(n) / s / 1e6; };
    std::printf(
        "\nmedians of %d interleaved repetitions, one core; rates in M sentences/s (NMEA "
        "0183, AIS) or M frames/s (candump); +-: half the range of the cpu times over their "
        "median; the decoder alone in %d passes over the frames per timing\n",
        repetitions, frame_passes);
    std::printf("%-58s %9s %6s %9s %9s %9s\n", "", "cpu s", "+-%", "wall s", "M/s cpu", "M/s wall");
    const auto row = [&](const std::string& name, const Series& s, std::size_t n) {
        if (s.cpu_s.empty()) return;
        std::printf("%-58s %9.4f %6.1f %9.4f %9.3f %9.3f\n", name.c_str(), s.cpu(),
                    s.cpu_spread_percent(), s.wall(), rate(n, s.cpu()), rate(n, s.wall()));
    };
    for (const Input& in : inputs) {
        const std::string l = std::string{in.label} + ", ";
        row(l + "Decoder::decode_line", in.ours, in.sentences);
        row(l + "gpsdecode -c", in.gpsdecode_c, in.sentences);
        row(l + "gpsdecode -j", in.gpsdecode_j, in.sentences);
        row(l + "wake-decode (JSON)", in.wake_decode, in.sentences);
    }
    const auto passes = static_cast<std::size_t>(frame_passes);
    for (const CandumpInput& in : candump) {
        const std::string l = std::string{in.label} + ", ";
        const std::size_t n = in.frames.size();
        row(l + "n2k::Decoder::decode_frame", in.observations, n * passes);
        row(l + "decode_frame with canboat's fields", in.with_fields, n * passes);
        row(l + "candump::parse_line + decode_frame", in.parse_decode, n * passes);
        row(l + "wake-decode (JSON)", in.wake_decode, n);
        row(l + "wake-replay --decode --speed max (JSON)", in.wake_replay, n);
        row(l + "analyzerjs (node)", in.analyzerjs, n);
    }
    const auto startup_row = [](const char* name, const Series& s) {
        if (s.cpu_s.empty()) return;
        std::printf("%-58s %9.4f %6.1f %9.4f\n", name, s.cpu(), s.cpu_spread_percent(), s.wall());
    };
    startup_row("gpsdecode start-up (empty input)", startup);
    startup_row("wake-decode start-up (empty input)", wake_decode_startup);
    startup_row("analyzerjs start-up (empty input: node, canboat's PGNs)", analyzerjs_startup);

    // The median and range of the per-repetition ratios, each side less the median of its
    // start-up when given.
    const auto ratios = [](const Series& theirs, const Series& ours,
                           const Series& theirs_startup = {}, const Series& ours_startup = {}) {
        const auto less = [](const Series& s, bool cpu) {
            return s.cpu_s.empty() ? 0.0 : cpu ? s.cpu() : s.wall();
        };
        const Ratio cpu =
            ratio(theirs.cpu_s, ours.cpu_s, less(theirs_startup, true), less(ours_startup, true));
        const Ratio wall = ratio(theirs.wall_s, ours.wall_s, less(theirs_startup, false),
                                 less(ours_startup, false));
        char text[128];
        std::snprintf(text, sizeof text, "%7.2fx [%.2f-%.2f] (wall %.2fx)", cpu.median, cpu.min,
                      cpu.max, wall.median);
        return std::string{text};
    };
    std::printf(
        "\nratios: the median of the per-repetition ratios of cpu times [their range] "
        "(and of wall times)\n");
    std::printf("decode rate, Decoder::decode_line, cpu time:\n");
    for (const Input& in : inputs) {
        std::printf("  %-24s %.3f M sentences/s\n", in.label, rate(in.sentences, in.ours.cpu()));
    }
    if (have_gpsdecode) {
        std::printf("times faster than gpsdecode -c:\n");
        for (const Input& in : inputs) {
            if (in.gpsdecode_c.cpu_s.empty()) continue;
            std::printf("  %-24s %s%s\n", in.label, ratios(in.gpsdecode_c, in.ours).c_str(),
                        &in == &inputs[1] ? "  target >= 5x" : "");
        }
        std::printf("  (NMEA 0183: gpsdecode decodes RMC GGA VTG HDT and only frames ROT VHW)\n");
    }
    if (have_gpsdecode && have_wake_decode) {
        std::printf("end to end to JSON, wake-decode times faster than gpsdecode -j:\n");
        for (const Input& in : inputs) {
            if (in.gpsdecode_j.cpu_s.empty() || in.wake_decode.cpu_s.empty()) continue;
            std::printf("  %-24s %s  target >= 5x\n", in.label,
                        ratios(in.gpsdecode_j, in.wake_decode).c_str());
        }
    }
    if (!candump.empty()) {
        std::printf(
            "NMEA 2000 decode rate, one core, cpu time (target >= 5 M frames/s for "
            "decode_frame):\n");
        for (const CandumpInput& in : candump) {
            const std::size_t n = in.frames.size() * passes;
            std::printf(
                "  %-24s decode_frame %.2f M frames/s; with canboat's fields %.2f; parse_line + "
                "decode_frame %.2f\n",
                in.label, rate(n, in.observations.cpu()), rate(n, in.with_fields.cpu()),
                rate(n, in.parse_decode.cpu()));
        }
    }
    if (!candump.empty() && have_analyzerjs && have_wake_decode) {
        std::printf("end to end to JSON, wake-decode times faster than analyzerjs:\n");
        for (const CandumpInput& in : candump) {
            std::printf("  %-24s %s  target >= 20x\n", in.label,
                        ratios(in.analyzerjs, in.wake_decode).c_str());
            std::printf(
                "  %-24s %s  without either's start-up (medians above)\n", "",
                ratios(in.analyzerjs, in.wake_decode, analyzerjs_startup, wake_decode_startup)
                    .c_str());
        }
    }
    if (!candump.empty() && have_analyzerjs && have_wake_replay) {
        std::printf(
            "end to end to JSON, wake-replay --decode --speed max times faster than "
            "analyzerjs:\n");
        for (const CandumpInput& in : candump) {
            std::printf("  %-24s %s  target >= 20x\n", in.label,
                        ratios(in.analyzerjs, in.wake_replay).c_str());
        }
    }
    std::printf("(checksum of decoded values: %g)\n", sink);
    if (scratch.empty()) fs::remove_all(dir);
    return 0;
}
