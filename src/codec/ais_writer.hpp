// AIS messages as a shipborne receiver hands them to the bridge: ITU-R M.1371-5 bit layouts,
// packed into IEC 61162-1 `!AIVDM` sentences with 6-bit armoring, fill bits, fragments and
// checksums, as ais.hpp's decoder reads them. wake-bridge-sim sends a scenario's other vessels
// this way, as a real AIS receiver would. Pure: bits in, strings out.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace wake::codec::ais {

/// A message body under construction, most significant bit first (ITU-R M.1371-5 §3.3.7:
/// fields are sent MSB first, and the armoring takes the bits in that order).
class AisBits {
public:
    /// Appends the low `width` bits of `value`.
    void push(std::uint64_t value, int width);
    /// Appends a two's-complement field of `width` bits.
    void push_signed(std::int64_t value, int width);
    /// Appends `chars` characters of ITU-R M.1371-5 6-bit text, upper-cased, padded with `@`
    /// (the standard's "not available"); characters outside the 6-bit set become `?`.
    void push_text(std::string_view text, int chars);

    [[nodiscard]] std::size_t size() const noexcept { return bits_.size(); }
    [[nodiscard]] bool bit(std::size_t i) const noexcept { return bits_[i] != 0; }

private:
    std::vector<std::uint8_t> bits_;
};

/// The sentence payload: 6 bits per character, the last padded with `fill_bits` zeros.
struct ArmoredPayload {
    std::string chars;
    int fill_bits = 0;
};
[[nodiscard]] ArmoredPayload armor(const AisBits& bits);

/// `!AIVDM` sentences carrying `bits`, split into as many fragments as the 82-character limit
/// needs. Multi-fragment messages carry `sequence_id` (0-9); a single sentence leaves it empty.
[[nodiscard]] std::vector<std::string> write_aivdm(const AisBits& bits, int sequence_id,
                                                   char channel);

/// ITU-R M.1371-5 message 1 ROT field: 4.733·√|°/min| with the turn's sign, rounded, within
/// ±126 (±127 and −128 mean "no turn indicator" and "not available", not a rate).
[[nodiscard]] int ais_rot(double rate_deg_min) noexcept;

/// What a position report carries (messages 1 and 18).
struct AisPosition {
    std::uint32_t mmsi = 0;
    int nav_status = 0;  ///< 0: under way using engine
    double rate_deg_min = 0.0;
    double sog_kn = 0.0;
    bool high_accuracy = true;
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    double cog_deg = 0.0;
    double heading_deg = 0.0;
    int utc_second = 0;  ///< time stamp field: 0-59
};

/// What static reports carry (messages 5 and 24). Dimensions are from the position reference
/// (the antenna) to the hull's bow, stern, port and starboard sides, whole metres.
struct AisStatic {
    std::uint32_t mmsi = 0;
    std::string name;
    std::string callsign;
    int ship_type = 70;  ///< ITU-R M.1371-5 message 5 "type of ship": 70 cargo
    int to_bow_m = 0;
    int to_stern_m = 0;
    int to_port_m = 0;
    int to_starboard_m = 0;
};

[[nodiscard]] AisBits encode_type1(const AisPosition& p);
[[nodiscard]] AisBits encode_type5(const AisStatic& s);
[[nodiscard]] AisBits encode_type18(const AisPosition& p);
/// Message 19, the class B extended report: a position report and the static data together.
/// The simulator sends 18 and 24 instead; this one is for listeners and tests that want it.
[[nodiscard]] AisBits encode_type19(const AisPosition& p, const AisStatic& s);
[[nodiscard]] AisBits encode_type24a(const AisStatic& s);
[[nodiscard]] AisBits encode_type24b(const AisStatic& s);

[[nodiscard]] std::string write_ais_type1(const AisPosition& p, char channel);
/// Message 5 is 424 bits: always two sentences.
[[nodiscard]] std::vector<std::string> write_ais_type5(const AisStatic& s, int sequence_id,
                                                       char channel);
[[nodiscard]] std::string write_ais_type18(const AisPosition& p, char channel);
/// Message 19 is 312 bits: always two sentences.
[[nodiscard]] std::vector<std::string> write_ais_type19(const AisPosition& p, const AisStatic& s,
                                                        int sequence_id, char channel);
[[nodiscard]] std::string write_ais_type24a(const AisStatic& s, char channel);
[[nodiscard]] std::string write_ais_type24b(const AisStatic& s, char channel);

}  // namespace wake::codec::ais
