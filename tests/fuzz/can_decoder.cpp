// Fuzz target: candump lines and NMEA 2000 frames (codec::candump::parse_line, then
// codec::n2k::Decoder::decode_frame), what every line of a candump: source goes through.
//
// Input: lines. Each that parses is decoded as its frame with the log's clock at its stamp
// (or a tenth of a second after the last), so that fast packets are put together across
// lines, interleaved, timed out and overrun. Byte 0, when the input begins with `!`: the
// next byte is a PGN index, and every frame's identifier is rewritten to that PGN of the
// decoded ones (from source 0x2B), so that mutations of the data reach every PGN's decoder
// rather than stopping at unsupported_pgn. What is decoded is read field by field.
#include <string>

#include "codec/candump.hpp"
#include "codec/n2k.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    namespace codec = wake::codec;
    std::string_view text = wake::fuzz::as_text(data, size);
    std::optional<std::uint32_t> forced;
    if (text.size() >= 2 && text[0] == '!') {
        const auto pgns = codec::n2k::decoded_pgns();
        codec::n2k::CanId id;
        id.priority = 3;
        id.source = 0x2B;
        id.pgn = pgns[static_cast<unsigned char>(text[1]) % pgns.size()];
        forced = codec::n2k::make_can_id(id);
        text.remove_prefix(2);
    }
    codec::n2k::Decoder decoder{{.timeout_s = 0.5, .max_pending_per_source = 4}};
    double now = 0.0;
    while (!text.empty()) {
        const std::size_t nl = text.find('\n');
        const std::string_view line = text.substr(0, nl);
        text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
        auto parsed = codec::candump::parse_line(line);
        if (!parsed || !*parsed) continue;
        codec::n2k::CanFrame frame = (*parsed)->frame;
        now = (*parsed)->time_s.value_or(now + 0.1);
        if (forced) {
            frame.id = *forced;
            frame.extended = true;
        }
        // What is written must read back as the same frame.
        const std::string again = codec::candump::format_log_line(now, "can0", frame);
        const auto reparsed = codec::candump::parse_line(again);
        if (!reparsed || !*reparsed || (*reparsed)->frame.id != frame.id ||
            (*reparsed)->frame.length != frame.length) {
            __builtin_trap();
        }
        const auto r = decoder.decode_frame(frame, now);
        if (!r || !*r) continue;
        const codec::Observation& o = **r;
        wake::fuzz::consume(o.mmsi);
        wake::fuzz::consume(o.lat_deg);
        wake::fuzz::consume(o.lon_deg);
        wake::fuzz::consume(o.heading_true_deg);
        wake::fuzz::consume(o.heading_magnetic_deg);
        wake::fuzz::consume(o.magnetic_variation_deg);
        wake::fuzz::consume(o.cog_true_deg);
        wake::fuzz::consume(o.sog_kn);
        wake::fuzz::consume(o.stw_kn);
        wake::fuzz::consume(o.rot_deg_per_min);
        wake::fuzz::consume(o.utc_time_s_of_day);
        wake::fuzz::consume(o.utc_date_yyyymmdd);
        wake::fuzz::consume(o.name);
        wake::fuzz::consume(o.callsign);
        wake::fuzz::consume(o.ship_type);
        wake::fuzz::consume(o.to_bow_m);
        wake::fuzz::consume(o.to_stern_m);
        wake::fuzz::consume(o.to_port_m);
        wake::fuzz::consume(o.to_starboard_m);
        wake::fuzz::consume(o.draught_m);
        wake::fuzz::consume(o.mothership_mmsi);
        // Strings come from at most 20 bytes of a payload.
        if ((o.name && o.name->size() > 20) || (o.callsign && o.callsign->size() > 7)) {
            __builtin_trap();
        }
    }
    return 0;
}
