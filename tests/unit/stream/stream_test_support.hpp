// Shared by the stream tests: synthetic vessels with wake-like particles and runs, and
// driving an io_context until a condition holds or a deadline passes.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include <asio/io_context.hpp>

#include "model/vessel.hpp"
#include "run_until.hpp"
#include "stream/snapshot.hpp"

namespace wake::stream::testing {

/// Particles per emitter and particles per run (one 60 Hz tick's batch).
struct SyntheticWake {
    std::uint32_t ship_wave = 30000, bow = 8000, stern = 12000;
    std::uint32_t ship_wave_run = 250, bow_run = 67, stern_run = 25;
    double extent_m = 600.0;  ///< particles spread over a box this wide (east and north)
    double centre_east_m = 1000.0;
    double centre_north_m = -500.0;
    double dt_s = 1.0 / 60.0;
    std::uint32_t seed = 1;
};

/// Fills `v`'s particles and runs with deterministic pseudo-random positions.
inline void fill_synthetic(SnapshotVessel& v, const SyntheticWake& w) {
    v.xyz.clear();
    v.runs.clear();
    std::uint32_t state = w.seed * 2654435761U + 1U;
    const auto next = [&state]() {  // xorshift32, uniform in [0, 1)
        state ^= state << 13U;
        state ^= state >> 17U;
        state ^= state << 5U;
        return static_cast<double>(state) / 4294967296.0;
    };
    const std::uint32_t counts[3] = {w.ship_wave, w.bow, w.stern};
    const std::uint32_t runs[3] = {w.ship_wave_run, w.bow_run, w.stern_run};
    for (int e = 0; e < 3; ++e) {
        std::uint32_t left = counts[e];
        // Oldest first, as the stores keep them: the first run is the oldest.
        const std::uint32_t run_count = (left + runs[e] - 1) / runs[e];
        for (std::uint32_t r = 0; left > 0; ++r) {
            const std::uint32_t n = left < runs[e] ? left : runs[e];
            const auto age = static_cast<float>((run_count - 1 - r) * w.dt_s);
            v.runs.push_back({static_cast<model::Emitter>(e), n, age});
            for (std::uint32_t i = 0; i < n; ++i) {
                v.xyz.push_back(static_cast<float>(w.centre_east_m + (next() - 0.5) * w.extent_m));
                v.xyz.push_back(static_cast<float>(w.centre_north_m + (next() - 0.5) * w.extent_m));
                v.xyz.push_back(static_cast<float>(next() * 4.0));
            }
            left -= n;
        }
    }
}

/// A snapshot vessel with FleetState fields set from its key.
inline SnapshotVessel& add_vessel(Snapshot& snap, const std::string& key, const SyntheticWake& w) {
    SnapshotVessel& v = snap.add_vessel();
    v.key = key;
    v.mmsi = 235000000U + static_cast<std::uint32_t>(key.size());
    v.name = "Vessel " + key;
    v.has_position = true;
    v.has_heading = true;
    v.has_speed = true;
    v.lat_deg = 50.8;
    v.lon_deg = -1.1;
    v.east_m = w.centre_east_m;
    v.north_m = w.centre_north_m;
    v.heading_deg = 90.0;
    v.speed_kn = 15.0;
    v.length_m = 120.0;
    v.beam_m = 20.0;
    v.age_s = 0.25;
    v.stale = false;
    v.sources = {"test"};
    fill_synthetic(v, w);
    return v;
}

using wake::testing::run_until;

/// A fix for model::Vessel::observe: position, heading, speed and rate of turn at `t`.
inline model::VesselObservation pose(double t, double e, double n, double heading_deg, double kn,
                                     double turn_deg_s = 0.0) {
    model::VesselObservation o;
    o.time_s = t;
    o.east_m = e;
    o.north_m = n;
    o.heading_rad = heading_deg * model::deg_to_rad;
    o.speed_mps = kn * model::knot_mps;
    o.rate_of_turn_radps = turn_deg_s * model::deg_to_rad;
    return o;
}

}  // namespace wake::stream::testing
