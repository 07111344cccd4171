// The one thing every decoder of this module produces: what a single sentence or message says
// about one vessel, in SI-ish units with the unit in each name, whatever the protocol.
//
// Fields a message does not carry, or carries as "not available", stay empty: a consumer can
// merge observations field by field without knowing where they came from (NMEA 0183 now,
// NMEA 2000 and Modbus later). Protocol-specific raw fields belong to the decoders' own types.
// A field that was sent but cannot be believed (out of its range, or a receiver's "unknown"
// sentinel) is left empty too, and named in `dropped`, so that it is counted, not lost silently.
#pragma once

#include <array>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace wake::codec {

/// The fields a decoder may drop while keeping the rest of a sentence or message
/// (docs/daemon.md, "Fields that drop themselves"). Few on purpose: they become metric labels.
enum class DroppedField : std::uint8_t {
    position,  ///< a position in an AIS report (the report keeps its MMSI and motion)
    heading_true,
    heading_magnetic,
    magnetic_variation,
    magnetic_deviation,
    cog,
    sog,
    stw,
    utc_time,
    utc_date,
    dimensions,       ///< AIS hull dimensions that contradict one another
    mothership_mmsi,  ///< an AIS auxiliary craft's parent, not a valid MMSI
    rate_of_turn,     ///< beyond what any vessel turns (the tracker's bound)
};
inline constexpr std::size_t dropped_field_count =
    static_cast<std::size_t>(DroppedField::rate_of_turn) + 1;

[[nodiscard]] constexpr std::string_view dropped_field_name(DroppedField f) noexcept {
    constexpr std::string_view names[] = {"position",
                                          "heading_true",
                                          "heading_magnetic",
                                          "magnetic_variation",
                                          "magnetic_deviation",
                                          "cog",
                                          "sog",
                                          "stw",
                                          "utc_time",
                                          "utc_date",
                                          "dimensions",
                                          "mothership_mmsi",
                                          "rate_of_turn"};
    static_assert(std::size(names) == dropped_field_count);
    return names[static_cast<std::size_t>(f)];
}

/// Why a field was dropped.
enum class DropReason : std::uint8_t {
    out_of_range,  ///< parses, but outside the field's range (variation 200°, heading 400°)
    /// Out of range and written all in nines (999.9, 99.99, -9999): how some receivers say
    /// "unknown" in a field NMEA 0183 would leave empty (a survey receiver's RMC variation).
    sentinel,
};
inline constexpr std::size_t drop_reason_count = static_cast<std::size_t>(DropReason::sentinel) + 1;

[[nodiscard]] constexpr std::string_view drop_reason_name(DropReason r) noexcept {
    return r == DropReason::sentinel ? "sentinel" : "out_of_range";
}

struct FieldDrop {
    DroppedField field = DroppedField::position;
    DropReason reason = DropReason::out_of_range;
    friend bool operator==(const FieldDrop&, const FieldDrop&) = default;
};

/// The fields one observation dropped: a fixed record, so that decoding allocates nothing for
/// it. Room for each field once: an NMEA 0183 sentence drops at most five (RMC: time, SOG, COG,
/// date, variation), but a Signal K update may carry every path at once.
class FieldDrops {
public:
    static constexpr std::size_t capacity = dropped_field_count;
    void add(DroppedField field, DropReason reason) noexcept {
        assert(size_ < capacity);
        if (size_ < capacity) items_[size_++] = {field, reason};
    }
    [[nodiscard]] std::size_t size() const noexcept { return size_; }
    [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
    [[nodiscard]] const FieldDrop* begin() const noexcept { return items_.data(); }
    [[nodiscard]] const FieldDrop* end() const noexcept { return items_.data() + size_; }
    [[nodiscard]] bool contains(DroppedField field) const noexcept {
        for (const FieldDrop& d : *this) {
            if (d.field == field) return true;
        }
        return false;
    }

private:
    std::array<FieldDrop, capacity> items_{};
    std::size_t size_ = 0;
};

/// Whom an observation is about.
enum class Identity : std::uint8_t {
    own_ship,  ///< NMEA 0183 sensor sentences and AIS !--VDO: the ship the feed belongs to
    mmsi,      ///< AIS !--VDM: another vessel, by its MMSI
};

struct Observation {
    Identity identity = Identity::own_ship;
    std::uint32_t mmsi = 0;  ///< when identity is mmsi, or known for own ship from !--VDO
    /// A key the sender chose (protobuf ShipState); when set, the vessel is keyed by it.
    std::optional<std::string> vessel_key;
    std::string talker;    ///< "GP", "HE", "AI", ...: for per-talker counters
    std::string sentence;  ///< message kind for counters: "RMC", "HDT", "VDM:1", "VDO:5"

    std::optional<double> lat_deg, lon_deg;  ///< WGS84, north and east positive
    std::optional<double> heading_true_deg;
    std::optional<double> heading_magnetic_deg;    ///< HDG without variation, VHW
    std::optional<double> magnetic_variation_deg;  ///< east positive (RMC, HDG)
    std::optional<double> cog_true_deg;
    std::optional<double> sog_kn;
    std::optional<double> stw_kn;           ///< speed through water (VHW)
    std::optional<double> rot_deg_per_min;  ///< positive: bow turning to starboard

    std::optional<double> utc_time_s_of_day;        ///< when the sentence carries a time
    std::optional<std::int32_t> utc_date_yyyymmdd;  ///< when it carries a date

    // Static data (AIS types 5, 19, 24).
    std::optional<std::string> name, callsign;
    std::optional<std::uint32_t> ship_type;  ///< ITU-R M.1371 ship and cargo type, 1..255
    /// Distances from the GNSS antenna (reference point) to the hull's extremes.
    std::optional<double> to_bow_m, to_stern_m, to_port_m, to_starboard_m;
    std::optional<double> draught_m;
    std::optional<std::uint32_t> mothership_mmsi;  ///< AIS type 24B of an auxiliary craft

    /// NMEA 0183 v4.10 tag block `s:` field (IEC 61162-450 source identity), when present.
    std::optional<std::string> tag_source;
    /// NMEA 2000: the sending device's source address on its bus (0..253).
    std::optional<std::uint8_t> can_source;

    /// Not a report but news about the reporter: the device that reported this vessel stopped
    /// answering (a Modbus slave that times out), so what was last heard of it is stale now.
    /// Every other field is empty.
    bool link_lost = false;
    /// Not a report but news of the vessel itself: its sender says it has left (a DIS Remove
    /// Entity PDU, or its entity deactivated or timed out), so it is dropped now, wake and all.
    /// Every other field is empty.
    bool removed = false;

    /// Fields the message carried that were dropped as unbelievable; the sources count them
    /// (`wake_fields_dropped_total{field,reason}`).
    FieldDrops dropped;
};

}  // namespace wake::codec
