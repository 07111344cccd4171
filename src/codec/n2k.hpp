// NMEA 2000 on CAN: 29-bit identifiers, fast-packet reassembly, and the PGNs that carry a
// vessel's state, turned into observations.
//
// Field layouts, resolutions and the values that mean "not available" are those of canboat's
// PGN database (github.com/canboat/canboat, docs/canboat.json, commit 01d0dc3), the public
// reference for NMEA 2000; each decoder cites its PGN and fields. Values a field reserves
// (the top three of an unsigned field, of a signed field's positive range: not available, out
// of range, reserved) never become state. Pure: bytes in, observations out.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "codec/observation.hpp"
#include "codec/result.hpp"

namespace wake::codec::n2k {

/// One classic CAN frame as a log or a socket gives it.
struct CanFrame {
    std::uint32_t id = 0;  ///< 11 or 29 bits
    bool extended = false;
    bool rtr = false;           ///< a remote request: no data
    bool error = false;         ///< an error frame (SocketCAN CAN_ERR_FLAG)
    bool fd = false;            ///< CAN FD (`##` in candump): not NMEA 2000
    std::uint8_t fd_flags = 0;  ///< a CAN FD frame's flags (BRS 1, ESI 2: the digit after `##`)
    std::uint8_t length = 0;
    std::array<std::uint8_t, 64> data{};  ///< `length` bytes (up to 8, 64 for CAN FD)
};

/// A 29-bit identifier's parts (ISO 11783-3 / J1939-21 as NMEA 2000 uses them).
struct CanId {
    std::uint8_t priority = 0;       ///< 0 (highest) .. 7
    std::uint32_t pgn = 0;           ///< PDU1 PGNs with the destination byte cleared
    std::uint8_t source = 0;         ///< sender's address
    std::uint8_t destination = 255;  ///< PDU1's destination; 255 (global) for PDU2
};
[[nodiscard]] CanId parse_can_id(std::uint32_t id29) noexcept;
/// The 29-bit identifier of `id` (its inverse; PDU1 PGNs get `destination` in PS).
[[nodiscard]] std::uint32_t make_can_id(const CanId& id) noexcept;

/// PGNs sent as fast packets (more than 8 bytes, in up to 32 frames) among those decoded here.
[[nodiscard]] bool is_fast_packet(std::uint32_t pgn) noexcept;
/// PGNs decoded here.
[[nodiscard]] bool is_decoded(std::uint32_t pgn) noexcept;
/// The PGNs decoded here, for the kernel's receive filters.
[[nodiscard]] std::span<const std::uint32_t> decoded_pgns() noexcept;

/// The most a fast packet carries: 6 bytes in its first frame, 7 in each of 31 more.
inline constexpr std::size_t max_fast_packet_bytes = 223;

struct FastPacketOptions {
    /// A packet whose next frame has not come this long after the one before is dropped.
    /// Frames of one packet mostly come a few milliseconds apart, but not always: an AIS
    /// receiver on a real bus sent two frames of a PGN 129038 and the other three 1.2 s later.
    /// canboat's analyzer and analyzerjs wait for ever (one packet per sender and PGN, dropped
    /// only when another begins); a timeout of a few seconds keeps such a packet and still
    /// frees what a sender that went quiet left.
    double timeout_s = 5.0;
    /// A packet completed with a gap longer than this between two of its frames is counted
    /// late (FastPacketStats::late): kept, but a sign of a slow gateway or a busy bus.
    double late_s = 1.0;
    /// Packets under way per sender at most; a new one beyond it drops the oldest.
    std::size_t max_pending_per_source = 8;
};

/// Why a fast packet was dropped unfinished.
enum class FastPacketDrop : std::uint8_t {
    timeout,          ///< no frame of it for FastPacketOptions::timeout_s
    new_message,      ///< a frame of another sequence id, or a first frame again, from the
                      ///< same sender and PGN: another packet has begun
    out_of_sequence,  ///< a frame counter it already had: the frames do not belong together
    evicted,          ///< the sender had max_pending_per_source packets under way
    too_long,         ///< announced more than 223 bytes, or a frame beyond its announced end
};
inline constexpr std::size_t fast_packet_drop_count =
    static_cast<std::size_t>(FastPacketDrop::too_long) + 1;
[[nodiscard]] constexpr std::string_view fast_packet_drop_name(FastPacketDrop d) noexcept {
    constexpr std::string_view names[] = {"timeout", "new_message", "out_of_sequence", "evicted",
                                          "too_long"};
    return names[static_cast<std::size_t>(d)];
}

struct FastPacketStats {
    std::uint64_t completed = 0;
    std::uint64_t late = 0;  ///< of the completed, those with a gap over late_s
    std::array<std::uint64_t, fast_packet_drop_count> dropped{};  ///< by FastPacketDrop

    [[nodiscard]] std::uint64_t dropped_for(FastPacketDrop d) const noexcept {
        return dropped[static_cast<std::size_t>(d)];
    }
    /// Dropped unfinished for any reason but too_long.
    [[nodiscard]] std::uint64_t lost() const noexcept {
        return dropped_for(FastPacketDrop::timeout) + dropped_for(FastPacketDrop::new_message) +
               dropped_for(FastPacketDrop::out_of_sequence) + dropped_for(FastPacketDrop::evicted);
    }
};

/// Puts fast packets together from their frames, per (sender, PGN), one packet at a time as
/// canboat does: while the frames carry the packet's sequence id and a frame counter it does
/// not have yet, they belong to it, in any order (canboat's analyzer.c: Yacht Devices'
/// gateway YDWG can pass frames on out of order). A frame of another sequence id or a first
/// frame again begins a new packet (new_message), a frame counter it already has too
/// (out_of_sequence); a packet whose frames stop for timeout_s is dropped (timeout). Bounded:
/// at most max_pending_per_source packets per sender, each at most 223 bytes.
class FastPacketAssembler {
public:
    explicit FastPacketAssembler(FastPacketOptions options = {});

    /// One frame of a fast-packet PGN: the whole payload once its last missing frame arrives
    /// (valid until the next call), an empty optional while frames are missing, or why the
    /// frame is refused (fast_packet_lost when it ended an unfinished packet, new_message or
    /// out_of_sequence, and begins a new one; fast_packet_too_long; bad_frame for an empty
    /// frame).
    [[nodiscard]] Result<std::optional<std::span<const std::uint8_t>>> add(
        const CanId& id, std::span<const std::uint8_t> data, double now_s);

    [[nodiscard]] const FastPacketStats& stats() const noexcept { return stats_; }
    /// Packets under way now, for tests.
    [[nodiscard]] std::size_t pending() const noexcept;

private:
    struct Packet {
        std::uint32_t pgn = 0;
        std::uint8_t source = 0;
        std::uint8_t sequence = 0;
        std::int16_t length = -1;    ///< from the first frame; -1 until it arrives
        std::uint32_t received = 0;  ///< bit n: frame n is in
        double last_s = 0.0;
        double longest_gap_s = 0.0;
        std::array<std::uint8_t, max_fast_packet_bytes> bytes{};
    };
    void expire(double now_s);
    void drop(std::vector<Packet>::iterator it, FastPacketDrop reason);

    FastPacketOptions options_;
    std::vector<Packet> pending_;
    std::array<std::uint8_t, max_fast_packet_bytes> done_{};
    FastPacketStats stats_;
};

/// One field of a PGN as canboat names it ("Heading", "User ID") in canboat's units (radians,
/// m/s, metres, degrees of latitude), for printing: a number, an identifier or a text.
struct Field {
    std::string_view name;
    std::variant<double, std::uint64_t, std::string> value;
};

/// canboat's description of a decoded PGN ("Vessel Heading"), empty for others.
[[nodiscard]] std::string_view pgn_description(std::uint32_t pgn) noexcept;

/// A whole PGN's payload: the observation it carries; `empty_field` when every field of it is
/// not available, `out_of_range` when the position of 129025 or 129029 is (or every field was
/// dropped), `invalid_status` (a GNSS fix of "no GNSS"), `payload_too_short`,
/// `unsupported_pgn`. Other fields out of their range drop themselves (Observation::dropped).
/// With `fields`, also every available field the decoder reads, in canboat's names and units:
/// filled for every PGN that is long enough, also when the observation is refused
/// (empty_field, out_of_range, invalid_status), as canboat prints such a message too.
[[nodiscard]] Result<Observation> decode_pgn(const CanId& id, std::span<const std::uint8_t> payload,
                                             std::vector<Field>* fields = nullptr);

/// One sender's bus: frames in, observations out (fast packets put together first).
class Decoder {
public:
    explicit Decoder(FastPacketOptions options = {}) : fast_(options) {}

    /// An empty optional while a fast packet waits for more frames.
    [[nodiscard]] Result<std::optional<Observation>> decode_frame(
        const CanFrame& frame, double now_s, std::vector<Field>* fields = nullptr);
    [[nodiscard]] const FastPacketStats& fast_packet_stats() const noexcept {
        return fast_.stats();
    }

private:
    FastPacketAssembler fast_;
};

}  // namespace wake::codec::n2k
