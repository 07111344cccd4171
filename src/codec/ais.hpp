// AIS in NMEA 0183: `!--VDM` (other vessels) and `!--VDO` (own vessel) sentences to ITU-R
// M.1371 messages, and those to observations.
//
// Three stages, each usable alone: parse_fragment() frames one sentence; Assembler joins the
// fragments of a multi-sentence message (keyed by sequential message id, channel and VDM/VDO,
// with a timeout and a bounded number of pending messages); decode() unpacks the 6-bit
// payload into one raw struct per message type with every field as transmitted, including the
// "not available" codes. to_observation() then keeps only what is available, in plain units.
// Decoder chains the three for one line at a time.
//
// Bit layouts: ITU-R M.1371-5 Annex 8, as gpsd's "AIVDM/AIVDO protocol decoding" documents
// them. Raw fields keep the message's own units, named in each field.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "codec/framing.hpp"
#include "codec/observation.hpp"
#include "codec/result.hpp"

namespace wake::codec::ais {

using codec::Error;

/// No AIS message spans more than 5 slots; the longest (types 6 and 8 at 5 slots) carry
/// 1008 bits (ITU-R M.1371-5 Annex 8). Bounds the bit buffer.
inline constexpr std::size_t max_payload_bits = 1008;

/// The payload bits of one message, unpacked from the 6-bit armouring of its fragments.
class Bits {
public:
    /// Appends one fragment's armoured payload, less `fill_bits` at its end.
    [[nodiscard]] Result<void> append(std::string_view armoured, unsigned fill_bits) noexcept;

    [[nodiscard]] std::size_t size() const noexcept { return size_; }
    /// `width` (at most 32) bits from bit `start`, most significant first. A field cut short by
    /// the end of the payload reads as the bits that are there, and one past the end as 0: so
    /// gpsd decodes it too (sample.aivdm's 163-bit type 1 has radio status 1076).
    [[nodiscard]] std::uint32_t get(std::size_t start, std::size_t width) const noexcept;
    /// The same, as a two's-complement number.
    [[nodiscard]] std::int32_t get_signed(std::size_t start, std::size_t width) const noexcept;
    /// `chars` 6-bit characters from `start`, up to the first `@` (the padding character),
    /// without trailing spaces.
    [[nodiscard]] std::string text(std::size_t start, std::size_t chars) const;

private:
    // Room for the fill bits written with the last character before size_ drops them.
    std::array<std::uint8_t, (max_payload_bits + 6 + 7) / 8> bytes_{};
    std::size_t size_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Raw messages

struct Header {
    std::uint8_t type = 0;
    std::uint8_t repeat = 0;
    std::uint32_t mmsi = 0;
};

/// Hull dimensions from the reference point (GNSS antenna), metres. All 0: not available;
/// to_bow/to_stern 511 and to_port/to_starboard 63 mean "that much or more".
struct Dimensions {
    std::uint16_t to_bow_m = 0;
    std::uint16_t to_stern_m = 0;
    std::uint8_t to_port_m = 0;
    std::uint8_t to_starboard_m = 0;
};

// Not-available and special codes (ITU-R M.1371-5 Annex 8).
inline constexpr std::int8_t rot_not_available = -128;
inline constexpr std::int8_t rot_fast_right = 127;  ///< more than 5°/30 s, no value
inline constexpr std::int8_t rot_fast_left = -127;
inline constexpr std::uint16_t sog_not_available = 1023;
inline constexpr std::uint16_t sog_fast = 1022;  ///< 102.2 knots or more
inline constexpr std::int32_t lon_not_available = 181 * 600000;
inline constexpr std::int32_t lat_not_available = 91 * 600000;
inline constexpr std::uint16_t cog_not_available = 3600;
inline constexpr std::uint16_t heading_not_available = 511;

/// Types 1, 2, 3: class A position report (168 bits).
struct PositionReportA {
    Header header;
    std::uint8_t nav_status = 15;                   ///< 15: not defined
    std::int8_t rot_indicator = rot_not_available;  ///< ROT_AIS = 4.733·√(°/min), signed
    std::uint16_t sog_tenth_kn = sog_not_available;
    bool position_accuracy = false;                           ///< true: better than 10 m
    std::int32_t lon_ten_thousandth_min = lon_not_available;  ///< 1/10000 minute, east +
    std::int32_t lat_ten_thousandth_min = lat_not_available;  ///< north +
    std::uint16_t cog_tenth_deg = cog_not_available;
    std::uint16_t heading_deg = heading_not_available;
    std::uint8_t utc_second = 60;  ///< 60: not available; 61..63: positioning system states
    std::uint8_t maneuver = 0;
    bool raim = false;
    std::uint32_t radio_status = 0;
};

/// Type 5: class A static and voyage-related data (424 bits, two sentences).
struct StaticVoyageData {
    Header header;
    std::uint8_t ais_version = 0;
    std::uint32_t imo = 0;
    std::string callsign;
    std::string name;
    std::uint8_t ship_type = 0;  ///< 0: not available
    Dimensions dimensions;
    std::uint8_t epfd = 0;  ///< type of position fixing device; 0: undefined
    std::uint8_t eta_month = 0, eta_day = 0, eta_hour = 24, eta_minute = 60;
    std::uint8_t draught_tenth_m = 0;  ///< 0: not available
    std::string destination;
    bool dte = false;  ///< data terminal equipment *not* ready
};

/// Type 18: class B position report (168 bits).
struct PositionReportB {
    Header header;
    std::uint8_t reserved = 0;
    std::uint16_t sog_tenth_kn = sog_not_available;
    bool position_accuracy = false;
    std::int32_t lon_ten_thousandth_min = lon_not_available;
    std::int32_t lat_ten_thousandth_min = lat_not_available;
    std::uint16_t cog_tenth_deg = cog_not_available;
    std::uint16_t heading_deg = heading_not_available;
    std::uint8_t utc_second = 60;
    std::uint8_t regional = 0;
    bool cs_unit = false;  ///< carrier-sense (SOTDMA otherwise)
    bool display = false;
    bool dsc = false;
    bool band = false;
    bool accepts_message_22 = false;
    bool assigned = false;
    bool raim = false;
    std::uint32_t radio_status = 0;
};

/// Type 19: class B extended position report (312 bits).
struct ExtendedReportB {
    Header header;
    std::uint8_t reserved = 0;
    std::uint16_t sog_tenth_kn = sog_not_available;
    bool position_accuracy = false;
    std::int32_t lon_ten_thousandth_min = lon_not_available;
    std::int32_t lat_ten_thousandth_min = lat_not_available;
    std::uint16_t cog_tenth_deg = cog_not_available;
    std::uint16_t heading_deg = heading_not_available;
    std::uint8_t utc_second = 60;
    std::uint8_t regional = 0;
    std::string name;
    std::uint8_t ship_type = 0;
    Dimensions dimensions;
    std::uint8_t epfd = 0;
    bool raim = false;
    bool dte = false;
    bool assigned = false;
};

/// Type 24 part A: class B static data, the name (160 bits; some units send 168).
struct StaticDataA {
    Header header;
    std::string name;
};

/// Type 24 part B: class B static data, type, vendor, callsign and dimensions (168 bits).
/// An auxiliary craft (MMSI 98xxxxxxx) sends its mothership's MMSI instead of dimensions.
struct StaticDataB {
    Header header;
    std::uint8_t ship_type = 0;
    /// Bits 48..89 as seven characters: the M.1371-3 vendor id, which M.1371-4 split into a
    /// 3-character manufacturer id, the unit model and the serial number below. gpsd prints
    /// both readings, so both are kept.
    std::string vendor_id;
    std::uint8_t unit_model = 0;
    std::uint32_t serial_number = 0;
    std::string callsign;
    Dimensions dimensions;                         ///< all 0 for an auxiliary craft
    std::optional<std::uint32_t> mothership_mmsi;  ///< auxiliary craft only
};

/// A type this module does not decode further (base stations, binary messages, ...): only
/// the header, so counters and tools still see who sent what.
struct OtherMessage {
    Header header;
};

using Message = std::variant<PositionReportA, StaticVoyageData, PositionReportB, ExtendedReportB,
                             StaticDataA, StaticDataB, OtherMessage>;

[[nodiscard]] const Header& header(const Message& message) noexcept;

/// MMSIs 98MIDxxxx are auxiliary craft of a parent ship (ITU-R M.585).
[[nodiscard]] constexpr bool is_auxiliary_craft(std::uint32_t mmsi) noexcept {
    return mmsi / 10000000 == 98;
}

/// Unpacks one whole message. Types 0 and 28..63 are unknown_type; types without a struct of
/// their own come back as OtherMessage.
[[nodiscard]] Result<Message> decode(const Bits& bits);

// ---------------------------------------------------------------------------------------------
// Sentences and fragments

/// One `!--VDM` / `!--VDO` sentence: count, number, sequential id, channel, payload, fill bits.
struct Fragment {
    std::string_view talker;                  ///< "AI" mostly; "BS" base station, "AB", ...
    bool own_ship = false;                    ///< VDO
    std::uint8_t count = 1;                   ///< 1..9
    std::uint8_t number = 1;                  ///< 1..count
    std::optional<std::uint8_t> sequence_id;  ///< 0..9, empty for single-sentence messages
    char channel = '\0';                      ///< 'A', 'B', '1', '2'; '\0' when empty
    std::string_view payload;
    std::uint8_t fill_bits = 0;  ///< 0..5, non-zero only in the last fragment
};

[[nodiscard]] Result<Fragment> parse_fragment(std::string_view line,
                                              const nmea::ParseOptions& options = {}) noexcept;

struct AssemblerOptions {
    /// The fragments of one message are sent back to back; a gap this long means one was
    /// lost. Generous, for gateways that buffer serial data before sending it on.
    double timeout_s = 5.0;
    /// Messages being assembled at once; the oldest is dropped to make room (and counted).
    std::size_t max_pending = 16;
};

struct AssemblerStats {
    std::uint64_t timed_out = 0;  ///< dropped: not completed within the timeout
    std::uint64_t evicted = 0;    ///< dropped: the oldest, to make room for a new message
    std::uint64_t abandoned = 0;  ///< dropped: a new first fragment reused its key
};

/// A whole message's bits and where they came from.
struct Assembled {
    Bits bits;
    bool own_ship = false;
    char channel = '\0';
    std::array<char, 2> talker{};
};

class Assembler {
public:
    explicit Assembler(AssemblerOptions options = {});

    /// Feeds one fragment at monotonic time `now_s`. Returns the message's bits once its last
    /// fragment is in, an empty optional while fragments are missing, or why the fragment was
    /// dropped (fragment_out_of_order, fragment_timeout, payload_*).
    [[nodiscard]] Result<std::optional<Assembled>> push(const Fragment& fragment, double now_s);

    [[nodiscard]] std::size_t pending() const noexcept { return pending_.size(); }
    [[nodiscard]] const AssemblerStats& stats() const noexcept { return stats_; }

private:
    struct Pending {
        std::uint8_t sequence_id = 0;  // 10 when the field was empty
        char channel = '\0';
        bool own_ship = false;
        std::uint8_t count = 0;
        std::uint8_t next = 0;  // number of the fragment expected next
        double started_s = 0.0;
        Assembled message;
    };
    void drop(std::size_t index) noexcept;

    AssemblerOptions options_;
    AssemblerStats stats_;
    std::vector<Pending> pending_;
};

// ---------------------------------------------------------------------------------------------
// One line at a time

struct Decoded {
    Message message;
    bool own_ship = false;  ///< from a VDO sentence
    char channel = '\0';
    std::string talker;
};

class Decoder {
public:
    explicit Decoder(AssemblerOptions assembly = {}, nmea::ParseOptions sentence = {});

    /// One `!--VDM`/`!--VDO` line. An empty optional while a multi-sentence message waits for
    /// its other fragments.
    [[nodiscard]] Result<std::optional<Decoded>> push(std::string_view line, double now_s);

    [[nodiscard]] const AssemblerStats& stats() const noexcept { return assembler_.stats(); }
    [[nodiscard]] std::size_t pending() const noexcept { return assembler_.pending(); }

private:
    nmea::ParseOptions sentence_;
    Assembler assembler_;
};

/// What a message says about its vessel, without the not-available values: heading 511,
/// SOG 1023, COG 3600, longitude 181°, latitude 91°, ROT −128 (and ±127, which says only
/// "turning fast"), ship type 0, dimensions all 0, empty names; values out of range (heading
/// 360..510, COG 3601..4095, a position past the poles or 180° other than the not-available
/// codes) are left out too and named in Observation::dropped. OtherMessage gives
/// unsupported_type. The identity is the MMSI for VDM, own_ship (with the MMSI) for VDO.
[[nodiscard]] Result<Observation> to_observation(const Decoded& decoded);

/// ROT_AIS (−126..126) to degrees per minute: (ROT_AIS / 4.733)², with the sign of ROT_AIS.
/// Empty for the not-available and turning-fast codes.
[[nodiscard]] std::optional<double> rot_deg_per_min(std::int8_t rot_indicator) noexcept;

}  // namespace wake::codec::ais
