// Fuzz target: the DIS decoder (wake::codec::dis::decode_all, decode), what a dis:// source
// does with each datagram, and what follows for every Entity State: observation_of(), dead
// reckoning both ways, and an encode -> decode round trip that must give the same PDU back
// (it traps otherwise). The input is one datagram.
#include <cmath>
#include <variant>

#include "codec/dis.hpp"
#include "fuzz_support.hpp"

namespace dis = wake::codec::dis;

namespace {

bool same(const dis::Vector3& a, const dis::Vector3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

/// Every field but the length and family, which encode() writes itself.
bool same_header(const dis::PduHeader& a, const dis::PduHeader& b) {
    return a.version == b.version && a.exercise == b.exercise && a.type == b.type &&
           a.timestamp == b.timestamp && a.status == b.status;
}

bool same(const dis::EntityState& a, const dis::EntityState& b) {
    const dis::DeadReckoning& ad = a.dead_reckoning;
    const dis::DeadReckoning& bd = b.dead_reckoning;
    return same_header(a.header, b.header) && a.id == b.id && a.force == b.force &&
           a.type == b.type && a.alternative_type == b.alternative_type &&
           same(a.velocity_mps, b.velocity_mps) && same(a.location_m, b.location_m) &&
           a.orientation.psi_rad == b.orientation.psi_rad &&
           a.orientation.theta_rad == b.orientation.theta_rad &&
           a.orientation.phi_rad == b.orientation.phi_rad && a.appearance == b.appearance &&
           ad.algorithm == bd.algorithm && ad.other == bd.other &&
           same(ad.linear_acceleration_mps2, bd.linear_acceleration_mps2) &&
           same(ad.angular_velocity_radps, bd.angular_velocity_radps) &&
           a.marking_charset == b.marking_charset && a.marking == b.marking &&
           a.capabilities == b.capabilities && a.variable_parameters == b.variable_parameters;
}

void check_entity_state(const dis::EntityState& s) {
    const wake::codec::Observation o = dis::observation_of(s);
    if (!o.vessel_key || *o.vessel_key != dis::vessel_key(s.id)) __builtin_trap();
    if (o.heading_true_deg && !(*o.heading_true_deg >= 0.0 && *o.heading_true_deg < 360.0)) {
        __builtin_trap();
    }
    if (o.cog_true_deg && !(*o.cog_true_deg >= 0.0 && *o.cog_true_deg < 360.0)) __builtin_trap();
    wake::fuzz::consume(o);
    for (const double dt_s : {1.5, -1.5, 30.0}) {
        const dis::EntityState later = dis::extrapolate(s, dt_s);
        wake::fuzz::consume(later);
        wake::fuzz::consume(dis::observation_of(later));
    }

    const std::vector<std::uint8_t> bytes = dis::encode(s);
    if (bytes.size() !=
        dis::entity_state_fixed_bytes + s.variable_parameters * dis::variable_parameter_bytes) {
        __builtin_trap();
    }
    const auto again = dis::decode(bytes);
    if (!again.has_value()) __builtin_trap();
    const auto* es = std::get_if<dis::EntityState>(&*again);
    if (es == nullptr || es->header.length != bytes.size() || !same(s, *es)) __builtin_trap();
}

void check_remove_entity(const dis::RemoveEntity& r) {
    const std::vector<std::uint8_t> bytes = dis::encode(r);
    const auto again = dis::decode(bytes);
    if (!again.has_value()) __builtin_trap();
    const auto* back = std::get_if<dis::RemoveEntity>(&*again);
    if (back == nullptr || !same_header(r.header, back->header) ||
        back->originating != r.originating || back->receiving != r.receiving ||
        back->request_id != r.request_id) {
        __builtin_trap();
    }
    wake::fuzz::consume(dis::vessel_key(r.receiving));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> datagram{data, size};
    std::size_t pdus = 0;
    dis::decode_all(datagram, [&](wake::codec::Result<dis::Pdu>&& r) {
        ++pdus;
        if (!r.has_value()) {
            wake::fuzz::consume(r.error());
            return;
        }
        if (const auto* s = std::get_if<dis::EntityState>(&*r)) {
            check_entity_state(*s);
        } else {
            check_remove_entity(std::get<dis::RemoveEntity>(*r));
        }
    });
    // decode() is decode_all()'s first PDU.
    const auto first = dis::decode(datagram);
    if (size > 0 && pdus == 0 && first.has_value()) __builtin_trap();
    wake::fuzz::consume(pdus);
    return 0;
}
