// Ship state as an NMEA 2000 bus carries it: the own ship's heading sensor, rate-of-turn
// sensor, speed log and GNSS receiver, and an AIS receiver's reports of other vessels, as PGN
// payloads and then as the CAN frames a device puts on the bus (single frames, or fast packets
// split and counted as senders do). Pure: states in, frames out, in the layouts n2k.hpp's
// decoder reads; wake-bridge-sim's candump writer and SocketCAN sender take the frames.
//
// Field layouts, resolutions, ranges, "not available" values and default priorities are those
// of canboat's PGN database (github.com/canboat/canboat, docs/canboat.json at commit 01d0dc3),
// the decoder src/codec/n2k.cpp reads; each encoder cites its PGN and fields in canboat's names.
// Reserved bits are 1 (canboat's RESERVED field type: "all reserved bits shall be 1"), spare
// bits 0 (SPARE: "all spare bits shall be 0", as ITU-R M.1371 has them).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "codec/ais_writer.hpp"
#include "codec/n2k.hpp"

namespace wake::codec::n2k {

// The PGNs written here, canboat.json "PGN" and "Description"; "Type" Single (8 bytes) or Fast.
inline constexpr std::uint32_t pgn_vessel_heading = 127250;        ///< Single
inline constexpr std::uint32_t pgn_rate_of_turn = 127251;          ///< Single
inline constexpr std::uint32_t pgn_speed = 128259;                 ///< Single
inline constexpr std::uint32_t pgn_position_rapid = 129025;        ///< Single
inline constexpr std::uint32_t pgn_cog_sog_rapid = 129026;         ///< Single
inline constexpr std::uint32_t pgn_gnss_position = 129029;         ///< Fast, 43 bytes here
inline constexpr std::uint32_t pgn_ais_class_a_position = 129038;  ///< Fast, 28 bytes
inline constexpr std::uint32_t pgn_ais_class_b_position = 129039;  ///< Fast, 27 bytes
inline constexpr std::uint32_t pgn_ais_class_a_static = 129794;    ///< Fast, 76 bytes
inline constexpr std::uint32_t pgn_ais_class_b_static_a = 129809;  ///< Fast, 27 bytes
inline constexpr std::uint32_t pgn_ais_class_b_static_b = 129810;  ///< Fast, 35 bytes

/// canboat.json "Priority" of a PGN written here (0 highest .. 7); 6 for any other.
[[nodiscard]] std::uint8_t n2k_default_priority(std::uint32_t pgn) noexcept;

/// A PGN payload under construction: fields appended in canboat's order, least significant bit
/// first (NMEA 2000 is little-endian throughout), so each field lands at canboat's BitOffset.
class N2kFields {
public:
    /// Appends the low `width` bits of `value` as they are (lookups, identifiers, flags).
    void raw(std::uint64_t value, int width);
    /// canboat RESERVED: all ones.
    void reserved(int width);
    /// canboat SPARE: all zeros.
    void spare(int width) { raw(0, width); }
    /// An unsigned NUMBER of `width` bits (8 or more) in units of `resolution`, rounded and
    /// held to canboat's range 0 .. 2^width − 4 (the top three values mean "not available",
    /// "error" and "reserved"); nullopt writes "not available", all ones (0xFFFF).
    void number(std::optional<double> value, double resolution, int width);
    /// A signed NUMBER, held to −(2^(width−1) − 1) .. 2^(width−1) − 4; nullopt writes "not
    /// available", the largest positive value (0x7FFF).
    void signed_number(std::optional<double> value, double resolution, int width);
    /// canboat STRING_FIX of `bytes` bytes: upper-cased as AIS's 6-bit text is, cut at `bytes`,
    /// padded with '@' (AIS's "not available" character, one of the three ends canboat names).
    void text(std::string_view s, int bytes);

    [[nodiscard]] std::size_t bits() const noexcept { return bits_; }
    /// The payload; its bit count must be a whole number of bytes.
    [[nodiscard]] std::vector<std::uint8_t> bytes() const;

private:
    std::vector<std::uint8_t> bytes_;
    std::size_t bits_ = 0;
};

/// What the own ship's sensors measure at one instant, for NMEA 0183 and NMEA 2000 alike.
struct OwnShipFix {
    double unix_time_s = 0.0;
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    double heading_deg = 0.0;  ///< true
    double cog_deg = 0.0;      ///< true
    double sog_kn = 0.0;
    double stw_kn = 0.0;
    double rate_deg_min = 0.0;  ///< positive: bow turning to starboard
    int satellites = 0;
    double hdop = 0.0;
    double altitude_m = 0.0;  ///< antenna above mean sea level
};

// The payloads. `sid` is canboat's SID (0..252: one per measurement cycle, the same in every
// PGN of that cycle, so a listener can tell which belong together). AIS PGNs end with a
// "Sequence ID" of the same kind; `transceiver` is their "AIS Transceiver information"
// (AIS_TRANSCEIVER: 0 channel A VDL reception, 1 channel B).
[[nodiscard]] std::vector<std::uint8_t> encode_vessel_heading(std::uint8_t sid, double heading_deg);
[[nodiscard]] std::vector<std::uint8_t> encode_rate_of_turn(std::uint8_t sid, double rate_deg_min);
[[nodiscard]] std::vector<std::uint8_t> encode_speed(std::uint8_t sid, double stw_kn);
[[nodiscard]] std::vector<std::uint8_t> encode_position_rapid(double lat_deg, double lon_deg);
[[nodiscard]] std::vector<std::uint8_t> encode_cog_sog_rapid(std::uint8_t sid, double cog_deg,
                                                             double sog_kn);
[[nodiscard]] std::vector<std::uint8_t> encode_gnss_position(std::uint8_t sid,
                                                             const OwnShipFix& fix);
[[nodiscard]] std::vector<std::uint8_t> encode_ais_class_a_position(const ais::AisPosition& p,
                                                                    int transceiver,
                                                                    std::uint8_t sid);
[[nodiscard]] std::vector<std::uint8_t> encode_ais_class_b_position(const ais::AisPosition& p,
                                                                    int transceiver,
                                                                    std::uint8_t sid);
[[nodiscard]] std::vector<std::uint8_t> encode_ais_class_a_static(const ais::AisStatic& s,
                                                                  int transceiver,
                                                                  std::uint8_t sid);
[[nodiscard]] std::vector<std::uint8_t> encode_ais_class_b_static_a(const ais::AisStatic& s,
                                                                    int transceiver,
                                                                    std::uint8_t sid);
[[nodiscard]] std::vector<std::uint8_t> encode_ais_class_b_static_b(const ais::AisStatic& s,
                                                                    int transceiver,
                                                                    std::uint8_t sid);

/// The frames of one fast packet (canboat, "fast packet"; the codec's FastPacketAssembler):
/// the first frame has the sequence counter in the top 3 bits of byte 0 and frame index 0 in
/// the low 5, the payload's length in byte 1 and its first 6 bytes; each later frame the same
/// counter and its index, then 7 bytes. The last frame is padded with 0xFF to 8 bytes, as
/// devices send them. `payload` holds at most 223 bytes (max_fast_packet_bytes).
[[nodiscard]] std::vector<CanFrame> fast_packet_frames(std::uint32_t id29,
                                                       std::span<const std::uint8_t> payload,
                                                       std::uint8_t sequence);

/// Bus addresses of the simulated devices (ISO 11783-5: 0..253 claimable; 254 is the null
/// address, 255 global). One address for all own-ship sensors, as a single navigation gateway
/// sends them, so a listener keying own ships by sender (own_key_by_address) sees one ship.
struct N2kAddresses {
    std::uint8_t own_ship = 1;
    std::uint8_t ais = 2;  ///< the AIS receiver
};

/// Frames for each step: the SID counting cycles, a fast-packet sequence counter per PGN and
/// sender, the AIS transceiver channel alternating per cycle (as the NMEA 0183 path alternates
/// AIS channels). Every frame goes to the global address 255 (all these PGNs are PDU2).
class N2kWriter {
public:
    explicit N2kWriter(N2kAddresses addresses = {}) : addresses_(addresses) {}

    /// 127250, 127251, 128259, 129025, 129026 and 129029 for `fix`.
    void own_ship(const OwnShipFix& fix, std::vector<CanFrame>& out);
    /// 129038 (class A) or 129039 (class B).
    void ais_position(const ais::AisPosition& p, bool class_a, std::vector<CanFrame>& out);
    /// 129794 (class A), or 129809 and 129810 (class B, messages 24 A and B).
    void ais_static(const ais::AisStatic& s, bool class_a, std::vector<CanFrame>& out);
    /// Ends a cycle: the next SID (252 wraps to 0) and the other AIS channel.
    void next_cycle() noexcept;

    [[nodiscard]] std::uint8_t sid() const noexcept { return sid_; }
    [[nodiscard]] const N2kAddresses& addresses() const noexcept { return addresses_; }

    /// The frames of PGN `pgn` from `source` at its default priority: one frame, or a fast
    /// packet with the next sequence counter of (source, pgn), 0..7 round.
    void append(std::uint32_t pgn, std::uint8_t source, std::span<const std::uint8_t> payload,
                std::vector<CanFrame>& out);

private:
    [[nodiscard]] int transceiver() const noexcept { return static_cast<int>(cycle_ % 2); }

    N2kAddresses addresses_;
    std::uint8_t sid_ = 0;
    std::uint64_t cycle_ = 0;
    /// (source << 24 | pgn, next sequence counter), a handful of entries.
    std::vector<std::pair<std::uint32_t, std::uint8_t>> sequences_;
};

}  // namespace wake::codec::n2k
