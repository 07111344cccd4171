// ShipState datagrams; see ship_state_datagram.hpp.
#include "codec/ship_state_datagram.hpp"

#include "common/varint.hpp"

#include "wake/v1/ship_state.pb.h"

namespace wake::codec {

namespace {

// A record's length is a 32-bit size, as protobuf's delimited reader (ReadVarint32) reads it.
constexpr std::size_t max_varint_bytes = 5;

}  // namespace

Result<Observation> ship_state_observation(const v1::ShipState& s) {
    // Key and name end up in every FleetState: bounded, the record refused whole past that.
    if (s.key().size() > max_name_bytes || s.name().size() > max_name_bytes) {
        return Error::string_too_long;
    }
    Observation o;
    o.sentence = "ShipState";
    if (s.has_key() && !s.key().empty()) o.vessel_key = s.key();
    if (s.has_mmsi() && s.mmsi() != 0) {
        o.mmsi = s.mmsi();
        if (!o.vessel_key) o.identity = Identity::mmsi;
    }
    if (s.has_name()) o.name = s.name();
    if (s.has_lat_deg() && s.has_lon_deg()) {
        o.lat_deg = s.lat_deg();
        o.lon_deg = s.lon_deg();
    }
    if (s.has_heading_deg()) o.heading_true_deg = s.heading_deg();
    if (s.has_speed_kn()) o.stw_kn = s.speed_kn();
    if (s.has_cog_deg()) o.cog_true_deg = s.cog_deg();
    if (s.has_sog_kn()) o.sog_kn = s.sog_kn();
    if (s.has_rate_of_turn_deg_min()) o.rot_deg_per_min = s.rate_of_turn_deg_min();
    if (s.has_length_m() && s.has_beam_m()) {
        // The position is the hull's centre: the antenna offsets are half the size each way.
        o.to_bow_m = o.to_stern_m = 0.5 * s.length_m();
        o.to_port_m = o.to_starboard_m = 0.5 * s.beam_m();
    }
    return o;
}

bool is_ship_state_datagram(std::string_view datagram) noexcept {
    return datagram.starts_with(ship_state_magic);
}

void decode_ship_state_datagram(std::string_view datagram,
                                const std::function<void(Result<Observation>&&)>& sink) {
    std::string_view rest = datagram.substr(ship_state_magic.size());
    while (!rest.empty()) {
        std::uint64_t length = 0;
        const std::size_t used = common::read_varint(rest, length, max_varint_bytes);
        if (used == 0 || used > max_varint_bytes || length > rest.size() - used) {
            sink(Error::bad_record);
            return;
        }
        v1::ShipState state;
        if (!state.ParseFromArray(rest.data() + used, static_cast<int>(length))) {
            sink(Error::bad_record);
            return;
        }
        sink(ship_state_observation(state));
        rest.remove_prefix(used + length);
    }
}

}  // namespace wake::codec
