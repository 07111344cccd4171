// Why a line, sentence, fragment or message was rejected: one reason per way external input can
// be bad, shared by every decoder of the module so that a source counts drops per reason with
// one table whatever the protocol.
//
// Bad input is never an exception here: decoders return a Result holding one of these.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace wake::codec {

enum class Error : std::uint8_t {
    // Framing of one NMEA 0183 sentence (shared by `$` sentences and `!` AIS fragments).
    empty,                ///< nothing but line terminators
    no_start,             ///< does not begin with `$` or `!`
    too_long,             ///< longer than the limit (130 characters with `$` and CRLF by default)
    bad_character,        ///< a byte outside 0x20..0x7E inside the sentence
    no_checksum,          ///< no `*hh`, and the caller requires checksums
    bad_checksum_syntax,  ///< `*` not followed by exactly two hex digits and the line end
    bad_checksum,         ///< checksum does not match the characters between `$`/`!` and `*`
    bad_address,          ///< the address field is not two talker and three formatter characters
    unknown_sentence,     ///< a formatter (or proprietary sentence) this module does not decode
    too_few_fields,       ///< fewer fields than the sentence defines
    too_many_fields,      ///< more fields than any sentence of ours could hold
    bad_field,            ///< a number, letter or status that does not parse
    empty_field,          ///< the field carrying the sentence's point is empty (no data)
    out_of_range,         ///< parses, but outside the field's range (latitude 91°, month 13)
    invalid_status,       ///< the sender marks the data invalid (RMC V, GGA fix 0, mode N)
    // NMEA 0183 v4.10 tag blocks (IEC 61162-450 transport).
    bad_tag_block,           ///< `\` without a closing `\`, `*hh` or `code:value` syntax
    bad_tag_block_checksum,  ///< the tag block's own checksum does not match
    /// A tag block over max_tag_block_length, or a name (tag-block source, ShipState key or
    /// name) over max_name_bytes: it would become a vessel key or label, so it is bounded.
    string_too_long,
    // AIS (ITU-R M.1371 in !--VDM / !--VDO sentences, IEC 61162-1:2011 §8.3.90/91).
    bad_fragment,           ///< fragment count or number or sequence id out of its range
    bad_fill_bits,          ///< fill bits not 0..5, or non-zero before the last fragment
    bad_payload_character,  ///< a payload character outside the 6-bit armouring alphabet
    payload_too_long,       ///< more than 1008 bits: no AIS message spans more than 5 slots
    payload_too_short,      ///< fewer bits than the message type needs
    fragment_out_of_order,  ///< a fragment that does not continue a pending message
    fragment_timeout,       ///< a fragment of a message begun longer ago than the timeout
    unknown_type,           ///< AIS message type 0 or above 27: not defined by ITU-R M.1371
    unsupported_type,       ///< an AIS message type that carries nothing for a vessel's state
    // Our own protobuf ShipState datagrams (proto/wake/v1/ship_state.proto).
    bad_record,  ///< a record whose length or protobuf encoding does not parse
    // CAN frames and NMEA 2000 (candump logs, SocketCAN).
    bad_frame,        ///< a line or frame that is not a CAN frame (syntax, length, standard id), or
                      ///< WebSocket frames that break RFC 6455 (a Signal K server's stream)
    unsupported_pgn,  ///< a PGN this module does not decode (or an RTR, error or CAN FD frame)
    fast_packet_lost,      ///< a fast packet left unfinished: a frame missing, a new one begun, a
                           ///< timeout
    fast_packet_too_long,  ///< a fast packet announcing more than 223 bytes, or frames beyond it
    // DIS (IEEE 1278.1 PDUs on UDP).
    bad_pdu,          ///< a PDU whose header, length or fields do not parse
    unsupported_pdu,  ///< a protocol version or PDU type this module does not decode
    other_exercise,   ///< a PDU of another exercise than the source's: ignored
    not_surface,      ///< an entity other than a surface platform (kind 1, domain 3): ignored
    // Signal K (JSON deltas and full models over HTTP and WebSocket).
    bad_json,             ///< not JSON, or nested deeper than the parser allows
    bad_delta,            ///< JSON, but not a delta or model of the shape Signal K defines
    unsupported_context,  ///< a context other than a vessel's (aircraft, aton, sar): ignored
};

/// The reason as a snake_case word, for counters and `{"reason": ...}` lines.
[[nodiscard]] constexpr std::string_view error_name(Error e) noexcept {
    switch (e) {
        case Error::empty:
            return "empty";
        case Error::no_start:
            return "no_start";
        case Error::too_long:
            return "too_long";
        case Error::bad_character:
            return "bad_character";
        case Error::no_checksum:
            return "no_checksum";
        case Error::bad_checksum_syntax:
            return "bad_checksum_syntax";
        case Error::bad_checksum:
            return "bad_checksum";
        case Error::bad_address:
            return "bad_address";
        case Error::unknown_sentence:
            return "unknown_sentence";
        case Error::too_few_fields:
            return "too_few_fields";
        case Error::too_many_fields:
            return "too_many_fields";
        case Error::bad_field:
            return "bad_field";
        case Error::empty_field:
            return "empty_field";
        case Error::out_of_range:
            return "out_of_range";
        case Error::invalid_status:
            return "invalid_status";
        case Error::bad_tag_block:
            return "bad_tag_block";
        case Error::bad_tag_block_checksum:
            return "bad_tag_block_checksum";
        case Error::string_too_long:
            return "string_too_long";
        case Error::bad_fragment:
            return "bad_fragment";
        case Error::bad_fill_bits:
            return "bad_fill_bits";
        case Error::bad_payload_character:
            return "bad_payload_character";
        case Error::payload_too_long:
            return "payload_too_long";
        case Error::payload_too_short:
            return "payload_too_short";
        case Error::fragment_out_of_order:
            return "fragment_out_of_order";
        case Error::fragment_timeout:
            return "fragment_timeout";
        case Error::unknown_type:
            return "unknown_type";
        case Error::unsupported_type:
            return "unsupported_type";
        case Error::bad_record:
            return "bad_record";
        case Error::bad_frame:
            return "bad_frame";
        case Error::unsupported_pgn:
            return "unsupported_pgn";
        case Error::fast_packet_lost:
            return "fast_packet_lost";
        case Error::fast_packet_too_long:
            return "fast_packet_too_long";
        case Error::bad_pdu:
            return "bad_pdu";
        case Error::unsupported_pdu:
            return "unsupported_pdu";
        case Error::other_exercise:
            return "other_exercise";
        case Error::not_surface:
            return "not_surface";
        case Error::bad_json:
            return "bad_json";
        case Error::bad_delta:
            return "bad_delta";
        case Error::unsupported_context:
            return "unsupported_context";
    }
    return "?";
}

/// Longest name taken from outside: a tag block's `s:` source (IEC 61162-450's own are six
/// characters, "GP0001"), a ShipState key or name (proto/wake/v1/ship_state.proto). Each
/// becomes part of a vessel key or a label sent to every client every tick: 512 ShipState
/// records with 32 KB keys once made each FleetState 32.8 MB.
inline constexpr std::size_t max_name_bytes = 64;

/// Number of reasons, for per-reason counter arrays indexed by `static_cast<size_t>(Error)`.
inline constexpr std::size_t error_count = static_cast<std::size_t>(Error::unsupported_context) + 1;

}  // namespace wake::codec
