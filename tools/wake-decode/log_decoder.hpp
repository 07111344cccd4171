// A recorded log, one line at a time, to the JSON lines wake-decode prints: NMEA 0183 and AIS
// (AIS as `gpsdecode -j` prints it) or a candump log of an NMEA 2000 bus (as canboat's
// analyzerjs prints it), told apart by the first line that says which. wake-decode is a thin
// loop over it; another tool that replays a log links it (wake::decode_json) to print the very
// same lines.
//
// Per line, appended to the caller's string, each object ending in '\n':
//   - NMEA 0183: {"class":"NMEA","talker":"GP","sentence":"RMC",...} with the codec's fields;
//   - AIS: one object per message, as `gpsdecode -j` prints it (json_output.hpp says which
//     types get every field and where the two differ);
//   - candump: one object per decoded PGN ({"pgn","prio","src","dst","description","fields"}),
//     fields in canboat's names and units (radians, m/s, metres; "Type of ship" as its number),
//     the line's stamp as "timestamp" (seconds) when it has one; a message whose fields are all
//     "not available" (or a GNSS fix of "no GNSS"), which waked ignores, is printed all the
//     same with those fields left out, as analyzerjs prints it; a PGN not decoded here is an
//     ERROR (unsupported_pgn), a fast packet's frames print nothing until its last one;
//   - a rejected line: {"class":"ERROR","reason":"bad_checksum","line":N}, N counting every
//     line given from 1.
//
// NMEA 0183 lines: blank lines and lines starting with `#` are skipped. What follows a
// sentence's `*hh` belongs to the log, not the sender, and is dropped: trailing spaces and CRs,
// and the receiving station's metadata that USCG NAIS logs append (`...,0*5D,s28089,d-103,...`;
// gpsd's sample.aivdm has such lines, and gpsd ignores them too). A line may carry an
// IEC 61162-450 `UdPbC\0` header and a tag block. Multi-sentence AIS messages never time out: a
// log has no arrival times.
//
// Which format (LogFormat::automatic): candump when the first line that is neither blank nor a
// comment nor candump 4.0's `interface = …` header parses as a candump frame, NMEA 0183 and
// AIS otherwise. Lines before that one print nothing until it comes; finish() prints what
// they come to when the log ends before any such line.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/ais.hpp"
#include "codec/error.hpp"
#include "codec/framing.hpp"
#include "codec/n2k.hpp"
#include "json_output.hpp"

namespace wake::decode {

enum class LogFormat : std::uint8_t {
    automatic,  ///< decided by the first line that is a sentence or a frame
    nmea,       ///< NMEA 0183 and AIS, optionally with tag blocks
    candump,    ///< candump output of an NMEA 2000 bus, any of its forms
};

struct LogDecoderOptions {
    std::string device = "stdin";        ///< AIS objects' "device", as gpsdecode names it
    codec::nmea::ParseOptions sentence;  ///< NMEA 0183 framing: length limit, checksums
    LogFormat format = LogFormat::automatic;
};

class LogDecoder {
public:
    explicit LogDecoder(LogDecoderOptions options);

    /// One line of the log (its terminator may be left on: CR and LF are trimmed). Appends
    /// 0..n JSON objects, each ending in '\n', to `out`.
    void line(std::string_view text, std::string& out);
    /// At the end of the log: what lines held while the format was undecided come to.
    void finish(std::string& out);

    /// The format, once decided (automatic until then).
    [[nodiscard]] LogFormat format() const noexcept { return format_; }
    /// Lines given so far.
    [[nodiscard]] std::uint64_t lines() const noexcept { return lines_; }
    /// Objects printed for decoded messages (AIS, NMEA 0183, NMEA 2000), ERRORs apart.
    [[nodiscard]] std::uint64_t decoded() const noexcept { return decoded_; }
    /// ERROR objects printed, in all and for one reason.
    [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_total_; }
    [[nodiscard]] std::uint64_t rejected(codec::Error reason) const noexcept {
        return rejected_[static_cast<std::size_t>(reason)];
    }

private:
    void line_at(std::string_view text, std::uint64_t number, json::Writer& out);
    void nmea_line(std::string_view text, std::uint64_t number, json::Writer& out);
    void candump_line(std::string_view text, std::uint64_t number, json::Writer& out);
    void reject(codec::Error reason, std::uint64_t number, json::Writer& out);
    void decided(LogFormat format, json::Writer& out);

    LogDecoderOptions options_;
    LogFormat format_;
    codec::ais::Decoder ais_;
    AisPrinter printer_;
    codec::n2k::Decoder n2k_;
    std::vector<codec::n2k::Field> fields_;
    double last_stamp_s_ = 0.0;  ///< a log without stamps never times a fast packet out
    /// Lines read before the format is known that NMEA 0183 would not skip (`  # note`, an
    /// `interface = can0` header), with their numbers: replayed if it turns out NMEA 0183.
    std::vector<std::pair<std::uint64_t, std::string>> held_;
    std::uint64_t lines_ = 0;
    std::uint64_t decoded_ = 0;
    std::uint64_t rejected_total_ = 0;
    std::array<std::uint64_t, codec::error_count> rejected_{};
};

}  // namespace wake::decode
