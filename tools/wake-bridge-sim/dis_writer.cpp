// The DIS sender's PDUs; see dis_writer.hpp.
#include "dis_writer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "codec/dis_entity_types.hpp"
#include "codec/dis_geo.hpp"

namespace wake::bridge_sim {

namespace dis = codec::dis;

dis::EntityType entity_type_for(int ship_type) {
    for (const dis::EntityClass& c : dis::default_entity_classes()) {
        const dis::EntityPattern& p = c.pattern;
        if (static_cast<int>(c.ais_ship_type) != ship_type || !p.category) continue;
        // Any country (0, "other"), the class's subcategory and beyond where it fixes them.
        return dis::EntityType{.kind = p.kind.value_or(1),
                               .domain = p.domain.value_or(3),
                               .country = p.country.value_or(0),
                               .category = *p.category,
                               .subcategory = p.subcategory.value_or(0),
                               .specific = p.specific.value_or(0),
                               .extra = p.extra.value_or(0)};
    }
    // SISO-REF-010: surface platform (1.3), category 87, "other vessels".
    return dis::EntityType{.kind = 1, .domain = 3, .category = 87};
}

dis::EntityState DisWriter::entity_state(std::size_t index, const ShipStateFields& s, int ship_type,
                                         double time_s, bool deactivated) const {
    constexpr double kn = 1852.0 / 3600.0;
    constexpr double deg = std::numbers::pi / 180.0;
    dis::EntityState e;
    e.header.version = options_.version;
    e.header.exercise = options_.exercise;
    // IEEE 1278.1-2012 §6.2.88: units of 3600 s / 2^31 past the hour, the low bit 0 for a
    // relative timestamp.
    const double past_hour_s = std::fmod(std::max(time_s, 0.0), 3600.0);
    e.header.timestamp = static_cast<std::uint32_t>(past_hour_s / 3600.0 * 2147483648.0) << 1U;
    e.id = {options_.site, options_.application, static_cast<std::uint16_t>(index + 1)};
    e.type = entity_type_for(ship_type);
    const dis::Geodetic at{s.lat_deg, s.lon_deg, 0.0};
    e.location_m = dis::to_geocentric(at);
    const double sog_mps = s.sog_kn * kn;
    e.velocity_mps = dis::geocentric_velocity({.east_mps = sog_mps * std::sin(s.cog_deg * deg),
                                               .north_mps = sog_mps * std::cos(s.cog_deg * deg)},
                                              s.lat_deg, s.lon_deg);
    e.orientation = dis::euler_angles({.heading_deg = s.heading_deg}, s.lat_deg, s.lon_deg);
    // RVW (IEEE 1278.1-2012 Annex E): world velocity and a body rotation, the turn being a
    // yaw about the body's z axis (down), positive to starboard.
    e.dead_reckoning.algorithm = 4;
    e.dead_reckoning.angular_velocity_radps = {0.0, 0.0, s.rate_of_turn_deg_min * deg / 60.0};
    // Bit 23: deactivated (SISO-REF-010, the general appearance record).
    if (deactivated) e.appearance |= 1U << 23U;
    e.marking_charset = 1;
    e.marking = s.name.substr(0, 11);
    return e;
}

}  // namespace wake::bridge_sim
