// Births-mode messages built by hand, FLOAT32, for the clients' tests (the client library's
// live set, the viewer's births feed): no server or model involved.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "stream/client/varint.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::testing {

inline constexpr double births_step_s = 1.0 / 60.0;

/// A particle of emitter `e` as a test writes it: launch state and life in ticks.
struct Launch {
    float x0, y0, z0, vx, vy, vz, az;
    std::uint32_t life;
};

/// Appends FLOAT32 particles to `vb` as one run of `e` born `age` ticks before the frame.
inline void add_run(v1::BirthsFrame_VesselBirths& vb, v1::Emitter e, std::uint32_t age,
                    const std::vector<Launch>& ps, bool with_age) {
    vb.set_encoding(v1::BIRTH_ENCODING_FLOAT32);
    vb.add_run_emitters(e);
    vb.add_run_counts(static_cast<std::uint32_t>(ps.size()));
    if (with_age) vb.add_run_ages(age);
    std::string& bytes = *vb.mutable_particles();
    for (const Launch& p : ps) {
        // Every particle says its az (flag 1): valid, if not the shortest.
        client::put_varint(bytes, std::uint64_t{p.life} * 2U + 1U);
        client::put_f32(bytes, p.az);
        for (const float v : {p.x0, p.y0, p.z0, p.vx, p.vy, p.vz}) client::put_f32(bytes, v);
    }
}

inline v1::FleetState fleet_of(std::uint64_t tick, const std::vector<std::string>& keys) {
    v1::FleetState f;
    f.set_tick(tick);
    for (const std::string& k : keys) f.add_vessels()->set_key(k);
    return f;
}

inline v1::BirthsFrame births_frame(std::uint64_t tick, bool live_set) {
    v1::BirthsFrame b;
    b.set_tick(tick);
    b.set_time_s(static_cast<double>(tick) * births_step_s);
    b.set_step_s(births_step_s);
    b.set_live_set(live_set);
    return b;
}

}  // namespace wake::testing
