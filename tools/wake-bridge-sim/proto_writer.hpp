// The native source format of proto/wake/v1/ship_state.proto: a ShipState per vessel, each a
// varint-length-prefixed record after the datagram magic (codec::ship_state_magic). Kept behind
// this small header so that only proto_writer.cpp sees protobuf.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace wake::bridge_sim {

/// One vessel's state in the units of ShipState.
struct ShipStateFields {
    std::string key;
    std::uint32_t mmsi = 0;
    std::string name;
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    double heading_deg = 0.0;
    double speed_kn = 0.0;
    double cog_deg = 0.0;
    double sog_kn = 0.0;
    double rate_of_turn_deg_min = 0.0;
    double length_m = 0.0;
    double beam_m = 0.0;
    double unix_time_s = 0.0;
};

/// One record: the protobuf varint byte count, then the serialized ShipState.
[[nodiscard]] std::string encode_ship_state_record(const ShipStateFields& state);

}  // namespace wake::bridge_sim
