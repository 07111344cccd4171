// wake-decode: decodes a log of NMEA 0183 and AIS lines to JSON, one object per line on stdout,
// so a recorded feed can be inspected, turned into a golden file, or compared with gpsd.
//
//   wake-decode [FILE|-] [--require-checksum] [--max-sentence-length N]
//
// Blank lines and lines starting with `#` are skipped. What follows a sentence's `*hh` belongs
// to the log, not the sender, and is dropped: trailing spaces and CRs, and the receiving
// station's metadata that USCG NAIS logs append (`...,0*5D,s28089,d-103,T39.44,...`; gpsd's
// sample.aivdm has such lines, and gpsd ignores them too). A line may carry an IEC 61162-450
// `UdPbC\0` header and a tag block. The codec itself accepts nothing after the checksum.
// Output, all on stdout so that it stays in input order:
//   - AIS: one object per message, as `gpsdecode -j` prints it (json_output.hpp says which
//     types get every field and where the two differ);
//   - NMEA 0183: {"class":"NMEA","talker":"GP","sentence":"RMC",...} with the codec's fields;
//   - a rejected line: {"class":"ERROR","reason":"bad_checksum","line":N}, N counting from 1.
// Exit status 0 unless the input cannot be read. Multi-sentence AIS messages never time out
// here: a log has no arrival times.
#include <CLI/CLI.hpp>

#include <cstddef>
#include <fstream>
#include <iostream>
#include <istream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "codec/ais.hpp"
#include "codec/candump.hpp"
#include "codec/framing.hpp"
#include "codec/iec61162_450.hpp"
#include "codec/n2k.hpp"
#include "codec/nmea0183.hpp"
#include "json_output.hpp"

namespace {

namespace codec = wake::codec;

std::string_view trim_end(std::string_view s) {
    while (!s.empty() &&
           (s.back() == '\r' || s.back() == '\n' || s.back() == ' ' || s.back() == '\t')) {
        s.remove_suffix(1);
    }
    return s;
}

/// Decodes every line of `in`; false when reading failed (not at a clean end of input).
bool decode_stream(std::istream& in, const std::string& device,
                   const codec::nmea::ParseOptions& options, std::vector<std::string> pending) {
    codec::ais::Decoder ais{codec::ais::AssemblerOptions{}, options};
    wake::decode::AisPrinter printer{device};
    const auto emit = [](const wake::decode::Json& j) { std::cout << j.dump() << '\n'; };
    std::string buffer;
    std::size_t number = 0;
    // The lines already read first, then the rest.
    const auto next = [&] {
        if (number < pending.size()) {
            buffer = std::move(pending[number]);
            return true;
        }
        return static_cast<bool>(std::getline(in, buffer));
    };
    while (next()) {
        ++number;
        std::string_view line = trim_end(codec::iec450::strip_udpbc_header(buffer));
        if (line.empty() || line[0] == '#') continue;
        const auto fail = [&](codec::Error e) { emit(wake::decode::error_json(e, number)); };

        const codec::Result<codec::iec450::Tagged> tagged = codec::iec450::split_tag_block(line);
        if (!tagged) {
            fail(tagged.error());
            continue;
        }
        const std::string_view sentence = codec::nmea::without_log_suffix(tagged->sentence);
        if (!sentence.empty() && sentence[0] == '!') {
            const auto decoded = ais.push(sentence, 0.0);
            if (!decoded) {
                fail(decoded.error());
            } else if (decoded->has_value()) {
                if (auto j = printer.print(**decoded)) emit(*j);
            }
            continue;
        }
        auto observation = codec::nmea::parse(sentence, options);
        if (!observation) {
            fail(observation.error());
            continue;
        }
        if (tagged->has_tag_block && !tagged->tags.source.empty()) {
            observation->tag_source = std::string(tagged->tags.source);
        }
        emit(wake::decode::nmea_json(*observation));
    }
    return !in.bad();
}

/// Decodes a candump log (any of candump's forms): one object per decoded PGN, as canboat's
/// analyzerjs prints it ({"pgn","prio","src","dst","description","fields"}), fields in
/// canboat's names and units (radians, m/s, metres; "Type of ship" as its number), with the
/// line's stamp as "timestamp" (seconds) when it has one; a rejected frame as an ERROR object,
/// a PGN not decoded here too (unsupported_pgn). `pending` are lines already read.
bool decode_candump(std::istream& in, std::vector<std::string> pending) {
    codec::n2k::Decoder decoder;
    std::vector<codec::n2k::Field> fields;
    std::size_t number = 0;
    double last_s = 0.0;
    std::string buffer;
    const auto one = [&](const std::string& text) {
        ++number;
        const auto line = codec::candump::parse_line(text);
        if (line && !*line) return;
        if (!line) {
            std::cout << wake::decode::error_json(line.error(), number).dump() << '\n';
            return;
        }
        if ((*line)->time_s) last_s = *(*line)->time_s;
        const auto r = decoder.decode_frame((*line)->frame, last_s, &fields);
        if (!r) {
            std::cout << wake::decode::error_json(r.error(), number).dump() << '\n';
            return;
        }
        if (!*r) return;  // a fast packet waiting for more frames
        const codec::n2k::CanId id = codec::n2k::parse_can_id((*line)->frame.id);
        wake::decode::Json j;
        j["pgn"] = id.pgn;
        j["prio"] = id.priority;
        j["src"] = id.source;
        j["dst"] = id.destination;
        if ((*line)->time_s) j["timestamp"] = *(*line)->time_s;
        j["description"] = std::string{codec::n2k::pgn_description(id.pgn)};
        wake::decode::Json f = wake::decode::Json::object();
        for (const auto& field : fields) {
            std::visit([&](const auto& v) { f[std::string{field.name}] = v; }, field.value);
        }
        j["fields"] = std::move(f);
        std::cout << j.dump() << '\n';
    };
    for (const std::string& text : pending) one(text);
    while (std::getline(in, buffer)) one(buffer);
    return !in.bad();
}

/// NMEA 0183/AIS or candump, by the first line that is neither blank nor a comment.
bool decode_input(std::istream& in, const std::string& device,
                  const codec::nmea::ParseOptions& options) {
    std::vector<std::string> head;
    std::string line;
    while (std::getline(in, line)) {
        head.push_back(line);
        const std::string_view t = trim_end(line);
        const auto first = t.find_first_not_of(" \t");
        if (first == std::string_view::npos || t[first] == '#') continue;
        const auto frame = codec::candump::parse_line(t);
        if (frame && !*frame) continue;  // candump 4.0's `interface = …` header
        if (frame) return decode_candump(in, std::move(head));
        break;
    }
    // Not candump: what was read first, then the rest, as NMEA 0183 and AIS.
    return decode_stream(in, device, options, std::move(head));
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "Decodes NMEA 0183 and AIS lines to JSON, one object per message; AIS as "
        "gpsdecode -j prints it"};
    std::string input = "-";
    codec::nmea::ParseOptions options;
    app.add_option("input", input, "log file, or - for stdin");
    app.add_flag("--require-checksum", options.require_checksum,
                 "reject sentences without *hh (no_checksum)");
    app.add_option("--max-sentence-length", options.max_sentence_length,
                   "longest sentence accepted, with $/! and CRLF (default 130, as gpsd; NMEA "
                   "0183 says 82)")
        ->check(CLI::Range(std::size_t{11}, std::size_t{4096}));
    CLI11_PARSE(app, argc, argv);

    std::ios::sync_with_stdio(false);
    bool ok = false;
    if (input == "-") {
        ok = decode_input(std::cin, "stdin", options);
    } else if (std::ifstream file{input}; file) {
        ok = decode_input(file, input, options);
    }
    std::cout.flush();
    if (!ok) {
        std::cerr << "wake-decode: cannot read " << input << '\n';
        return 1;
    }
    return 0;
}
