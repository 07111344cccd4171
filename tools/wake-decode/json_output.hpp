// JSON objects for wake-decode: AIS messages exactly as `gpsdecode -j` (gpsd 3.22) prints them,
// field names, order and scaling included, so the two can be compared field by field; NMEA 0183
// observations with the codec's own field names; NMEA 2000 PGNs as canboat's analyzerjs prints
// them; rejected lines with their reason. Each is written as one line of JSON without its
// newline (json_writer.hpp says how values are printed).
//
// Where gpsd's output is a choice of gpsd's rather than a fact of the message, it is copied so
// the comparison stays meaningful (the text tables, type 24 parts merged into one object), and
// the one place wake-decode deliberately differs is noted at AisPrinter.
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
#include "codec/n2k.hpp"
#include "codec/observation.hpp"
#include "json_writer.hpp"

namespace wake::decode {

/// gpsd's texts for the navigational status, ship-and-cargo type and EPFD codes.
[[nodiscard]] std::string_view nav_status_text(unsigned status) noexcept;
[[nodiscard]] std::string_view ship_type_text(unsigned ship_type) noexcept;
[[nodiscard]] std::string_view epfd_text(unsigned epfd) noexcept;

/// Prints AIS messages as gpsdecode -j does. Decoded types 1, 2, 3, 5, 18, 19 and 24 get all
/// of gpsd's fields; every other type gets only the common header (class, device, type,
/// repeat, mmsi, scaled).
///
/// Type 24: gpsd prints nothing for part A; it keeps the name (8 per channel, the oldest
/// overwritten) and prints one object when part B from the same MMSI follows on the same
/// channel. A part B without its part A is not printed. This does the same.
///
/// Deliberate difference: "turn" carries the sign of the rate of turn (negative: turning to
/// port). gpsd 3.22 prints (ROT_AIS/4.733)² without the sign, so a left turn of ROT_AIS −50
/// shows as 112 there and −112 here.
class AisPrinter {
public:
    explicit AisPrinter(std::string device) : device_(std::move(device)) {}

    /// Writes the object for this message; false when there is none to print (type 24
    /// parts, see above).
    bool print(const codec::ais::Decoded& decoded, json::Writer& out);

private:
    static constexpr std::size_t names_per_channel = 8;
    struct PendingName {
        std::uint32_t mmsi = 0;
        std::string name;
        bool used = false;
    };
    struct ChannelNames {
        std::array<PendingName, names_per_channel> slots{};
        std::size_t next = 0;
    };

    std::string device_;
    std::array<ChannelNames, 2> names_{};  // channel A (and anything else), channel B
};

/// `{"class":"NMEA","talker":..,"sentence":..}` and every field the observation has; as
/// "tag_source", `tag_source` (the line's tag block `s:`) when not empty, else the
/// observation's own; then `"dropped":{"FIELD":"REASON",..}` when it dropped fields (out of
/// range, a sentinel) and kept the rest.
void write_nmea_json(json::Writer& out, const codec::Observation& observation,
                     std::string_view tag_source = {});

/// One decoded PGN as canboat's analyzerjs prints it:
/// `{"pgn","prio","src","dst"[,"timestamp"],"description","fields":{..}}`, the fields in
/// canboat's names and units, "timestamp" (seconds) when the log line has a stamp; then, where
/// the codec dropped fields of it, `"dropped":{..}` as for NMEA 0183 (canboat prints such a
/// field's value as sent).
void write_n2k_json(json::Writer& out, const codec::n2k::CanId& id,
                    std::optional<double> timestamp_s, const std::vector<codec::n2k::Field>& fields,
                    const codec::FieldDrops& dropped = {});

/// `{"class":"ERROR","reason":"bad_checksum","line":N}`.
void write_error_json(json::Writer& out, codec::Error error, std::uint64_t line_number);

}  // namespace wake::decode
