// The one thing every decoder of this module produces: what a single sentence or message says
// about one vessel, in SI-ish units with the unit in each name, whatever the protocol.
//
// Fields a message does not carry, or carries as "not available", stay empty: a consumer can
// merge observations field by field without knowing where they came from (NMEA 0183 now,
// NMEA 2000 and Modbus later). Protocol-specific raw fields belong to the decoders' own types.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace wake::codec {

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
};

}  // namespace wake::codec
