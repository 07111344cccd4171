// ShipState records; see proto_writer.hpp.
#include "proto_writer.hpp"

#include "common/varint.hpp"

#include "wake/v1/ship_state.pb.h"

namespace wake::bridge_sim {

std::string encode_ship_state_record(const ShipStateFields& state) {
    wake::v1::ShipState message;
    message.set_key(state.key);
    if (state.mmsi != 0) message.set_mmsi(state.mmsi);
    if (!state.name.empty()) message.set_name(state.name);
    message.set_lat_deg(state.lat_deg);
    message.set_lon_deg(state.lon_deg);
    message.set_heading_deg(state.heading_deg);
    message.set_speed_kn(state.speed_kn);
    message.set_cog_deg(state.cog_deg);
    message.set_sog_kn(state.sog_kn);
    message.set_rate_of_turn_deg_min(state.rate_of_turn_deg_min);
    if (state.length_m > 0.0) message.set_length_m(state.length_m);
    if (state.beam_m > 0.0) message.set_beam_m(state.beam_m);
    message.set_unix_time_s(state.unix_time_s);
    const std::string body = message.SerializeAsString();
    std::string record;
    record.reserve(body.size() + 2);
    common::put_varint(record, body.size());
    record.append(body);
    return record;
}

}  // namespace wake::bridge_sim
