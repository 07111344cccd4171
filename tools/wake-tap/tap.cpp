// JSON lines and scenes of received frames; see tap.hpp.
#include "tap.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <nlohmann/json.hpp>

#include "stream/client/positions.hpp"

namespace wake::tap {

namespace {

constexpr const char* emitter_names[3] = {"ship_wave", "bow", "stern"};

int emitter_index(v1::Emitter e) {
    return e >= v1::EMITTER_SHIP_WAVE && e <= v1::EMITTER_STERN ? static_cast<int>(e) : -1;
}

const v1::ParticleFrame_VesselParticles* find_particles(const v1::ParticleFrame& frame,
                                                        const std::string& key) {
    for (const auto& vp : frame.vessels()) {
        if (vp.key() == key) return &vp;
    }
    return nullptr;
}

// Calls fn(emitter index, xyz pointer) for every decoded particle of a known emitter.
template <class Fn>
client::PositionsError for_each_particle(const v1::ParticleFrame_VesselParticles& vp,
                                         std::vector<float>& xyz, Fn&& fn) {
    const client::PositionsError err = client::decode_positions(vp, xyz);
    if (err != client::PositionsError::none) return err;
    std::size_t at = 0;
    for (const auto& run : vp.runs()) {
        const int e = emitter_index(run.emitter());
        for (std::uint32_t i = 0; i < run.count(); ++i, ++at) {
            if (e >= 0) fn(e, &xyz[at * 3]);
        }
    }
    return err;
}

double mm(float v) {
    return std::round(static_cast<double>(v) * 1000.0) / 1000.0;
}

}  // namespace

std::string json_line(const v1::FleetState& fleet, const v1::ParticleFrame& particles,
                      bool positions) {
    using nlohmann::json;
    json vessels = json::array();
    std::vector<float> xyz;
    for (const auto& v : fleet.vessels()) {
        json counts = {{"ship_wave", 0}, {"bow", 0}, {"stern", 0}};
        // Unknown values are null, never 0: a vessel heard only through static data has no
        // position, and one with no heading sensor or course yet has no heading.
        const auto known = [](bool has, double value) { return has ? json(value) : json(nullptr); };
        json out = {{"key", v.key()},
                    {"mmsi", v.mmsi()},
                    {"name", v.name()},
                    {"has_position", v.has_lat_deg() && v.has_lon_deg()},
                    {"lat", known(v.has_lat_deg(), v.lat_deg())},
                    {"lon", known(v.has_lon_deg(), v.lon_deg())},
                    {"heading_deg", known(v.has_heading_deg(), v.heading_deg())},
                    {"speed_kn", known(v.has_speed_kn(), v.speed_kn())},
                    {"length_m", v.length_m()},
                    {"beam_m", v.beam_m()},
                    {"stale", v.stale()},
                    {"emitting", v.emitting()},
                    {"position_is_antenna", v.position_is_antenna()}};
        if (const auto* vp = find_particles(particles, v.key())) {
            std::array<std::uint64_t, 3> n{};
            for (const auto& run : vp->runs()) {
                const int e = emitter_index(run.emitter());
                if (e >= 0) n[static_cast<std::size_t>(e)] += run.count();
            }
            for (std::size_t e = 0; e < 3; ++e) counts[emitter_names[e]] = n[e];
            if (positions) {
                std::array<json, 3> by_emitter{json::array(), json::array(), json::array()};
                const client::PositionsError err =
                    for_each_particle(*vp, xyz, [&](int e, const float* p) {
                        by_emitter[static_cast<std::size_t>(e)].push_back(
                            {mm(p[0]), mm(p[1]), mm(p[2])});
                    });
                if (err != client::PositionsError::none) {
                    out["particles_error"] = client::positions_error_name(err);
                } else {
                    out["positions"] = {{"ship_wave", std::move(by_emitter[0])},
                                        {"bow", std::move(by_emitter[1])},
                                        {"stern", std::move(by_emitter[2])}};
                }
            }
        }
        out["particles"] = std::move(counts);
        vessels.push_back(std::move(out));
    }
    const json line = {{"tick", particles.tick()},
                       {"time_s", particles.time_s()},
                       {"vessels", std::move(vessels)}};
    return line.dump();
}

raster::Scene scene_of(const v1::FleetState& fleet, const v1::ParticleFrame& particles) {
    raster::Scene scene;
    for (const auto& v : fleet.vessels()) {
        // A vessel without a position has nowhere to be drawn.
        if (!v.has_east_m() || !v.has_north_m()) continue;
        scene.vessels.push_back({v.key(), v.east_m(), v.north_m(),
                                 v.heading_deg() * std::numbers::pi / 180.0, v.length_m(),
                                 v.beam_m(), v.has_heading_deg()});
    }
    std::vector<float> xyz;
    for (const auto& vp : particles.vessels()) {
        // Undecodable vessels are left out of the picture; the JSON line names the reason.
        (void)for_each_particle(vp, xyz, [&](int e, const float* p) {
            scene.particles.push_back({p[0], p[1], p[2], static_cast<raster::ParticleKind>(e)});
        });
    }
    return scene;
}

}  // namespace wake::tap
