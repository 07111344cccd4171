// Samples ↔ messages; see samples.hpp.
#include "dds/samples.hpp"

#include <cmath>
#include <string>

#include "wake/v1/ship_state.pb.h"
#include "wake/v1/stream.pb.h"
#include "wake/v1/wake.h"

namespace wake::dds {

namespace {

bool finite(double v) {
    return std::isfinite(v);
}

// A vessel's runs: a Births_ entry's or a LiveSet_'s.
template <class Sample>
SampleError check_runs(const Sample& in) {
    if (in.key().empty() || in.key().size() > max_text_bytes) return SampleError::bad_key;
    if (!std::isfinite(in.resolution_m())) return SampleError::bad_number;
    if (in.run_emitters().size() > max_runs || in.run_counts().size() > max_runs ||
        in.particles().size() > max_particle_bytes) {
        return SampleError::too_large;
    }
    return SampleError::none;
}

SampleError check_clock(double time_s, double step_s) {
    if (!finite(time_s) || !finite(step_s) || step_s <= 0.0) return SampleError::bad_number;
    return SampleError::none;
}

// What changes from tick to tick, a FleetState_'s or a VesselBirths_'s (the same members),
// presence for presence.
template <class Sample>
void set_pose(const Sample& in, v1::FleetState_Vessel& out) {
    if (in.has_position()) {
        out.set_lat_deg(in.lat_deg());
        out.set_lon_deg(in.lon_deg());
        out.set_east_m(in.east_m());
        out.set_north_m(in.north_m());
    }
    if (in.has_heading()) out.set_heading_deg(in.heading_deg());
    if (in.has_speed()) out.set_speed_kn(in.speed_kn());
    out.set_length_m(in.length_m());
    out.set_beam_m(in.beam_m());
    out.set_age_s(in.age_s());
    out.set_stale(in.stale());
    out.set_emitting(in.emitting());
    out.set_position_is_antenna(in.position_is_antenna());
}

template <class Sample>
void copy_runs(const Sample& in, v1::BirthsFrame_VesselBirths& out) {
    out.set_key(in.key());
    out.set_encoding(static_cast<v1::BirthEncoding>(in.encoding()));
    out.set_resolution_m(in.resolution_m());
    out.mutable_run_emitters()->Reserve(static_cast<int>(in.run_emitters().size()));
    for (const std::uint8_t e : in.run_emitters())
        out.add_run_emitters(static_cast<v1::Emitter>(e));
    out.mutable_run_counts()->Add(in.run_counts().begin(), in.run_counts().end());
    out.set_particles(std::string{in.particles().begin(), in.particles().end()});
}

template <class Sample>
void copy_from(const v1::BirthsFrame_VesselBirths& in, Sample& out) {
    out.encoding(static_cast<std::uint8_t>(in.encoding()));
    out.resolution_m(in.resolution_m());
    auto& emitters = out.run_emitters();
    emitters.clear();
    for (const int e : in.run_emitters()) emitters.push_back(static_cast<std::uint8_t>(e));
    out.run_counts().assign(in.run_counts().begin(), in.run_counts().end());
    out.particles().assign(in.particles().begin(), in.particles().end());
}

}  // namespace

const char* sample_error_name(SampleError e) noexcept {
    switch (e) {
        case SampleError::none:
            return "none";
        case SampleError::bad_key:
            return "bad_key";
        case SampleError::bad_text:
            return "bad_text";
        case SampleError::bad_number:
            return "bad_number";
        case SampleError::too_large:
            return "too_large";
    }
    return "?";
}

SampleError to_vessel(const msgs::FleetState_& in, v1::FleetState_Vessel& out) {
    if (in.key().empty() || in.key().size() > max_text_bytes) return SampleError::bad_key;
    if (in.name().size() > max_text_bytes || in.shard().size() > max_text_bytes ||
        in.sources().size() > max_sources) {
        return SampleError::bad_text;
    }
    for (const std::string& s : in.sources()) {
        if (s.size() > max_text_bytes) return SampleError::bad_text;
    }
    for (const double v : {in.time_s(), in.step_s(), in.origin_lat_deg(), in.origin_lon_deg(),
                           in.lat_deg(), in.lon_deg(), in.east_m(), in.north_m(), in.heading_deg(),
                           in.speed_kn(), in.length_m(), in.beam_m(), in.age_s()}) {
        if (!finite(v)) return SampleError::bad_number;
    }
    if (in.step_s() <= 0.0) return SampleError::bad_number;
    out.Clear();
    out.set_key(in.key());
    out.set_mmsi(in.mmsi());
    out.set_name(in.name());
    set_pose(in, out);
    for (const std::string& s : in.sources()) out.add_sources(s);
    return SampleError::none;
}

SampleError check_births(const msgs::Births_& in) {
    if (in.shard().size() > max_text_bytes) return SampleError::bad_key;
    if (const SampleError e = check_clock(in.time_s(), in.step_s()); e != SampleError::none) {
        return e;
    }
    if (!finite(in.origin_lat_deg()) || !finite(in.origin_lon_deg())) {
        return SampleError::bad_number;
    }
    if (in.parts() == 0 || in.part() >= in.parts() || in.parts() > max_parts) {
        return SampleError::bad_number;
    }
    if (in.vessels().size() > max_part_vessels) return SampleError::too_large;
    return SampleError::none;
}

SampleError to_vessel_births(const msgs::VesselBirths_& in, std::uint64_t age,
                             v1::BirthsFrame_VesselBirths& out) {
    if (const SampleError e = check_runs(in); e != SampleError::none) return e;
    for (const double v : {in.lat_deg(), in.lon_deg(), in.east_m(), in.north_m(), in.heading_deg(),
                           in.speed_kn(), in.length_m(), in.beam_m(), in.age_s()}) {
        if (!finite(v)) return SampleError::bad_number;
    }
    out.Clear();
    copy_runs(in, out);
    out.set_live_set(false);
    if (age != 0) {
        for (std::size_t r = 0; r < in.run_counts().size(); ++r) {
            out.add_run_ages(static_cast<std::uint32_t>(age));
        }
    }
    return SampleError::none;
}

void pose_into(const msgs::VesselBirths_& in, v1::FleetState_Vessel& out) {
    out.clear_lat_deg();
    out.clear_lon_deg();
    out.clear_east_m();
    out.clear_north_m();
    out.clear_heading_deg();
    out.clear_speed_kn();
    set_pose(in, out);
}

SampleError to_vessel_births(const msgs::LiveSet_& in, std::uint64_t age,
                             v1::BirthsFrame_VesselBirths& out) {
    if (const SampleError e = check_runs(in); e != SampleError::none) return e;
    if (const SampleError e = check_clock(in.time_s(), in.step_s()); e != SampleError::none) {
        return e;
    }
    if (in.run_ages().size() > max_runs) return SampleError::too_large;
    out.Clear();
    copy_runs(in, out);
    out.set_live_set(true);
    for (const std::uint32_t a : in.run_ages()) {
        out.add_run_ages(static_cast<std::uint32_t>(a + age));
    }
    return SampleError::none;
}

void from_vessel_births(const v1::BirthsFrame_VesselBirths& in, msgs::VesselBirths_& out) {
    copy_from(in, out);
}

void from_vessel_births(const v1::BirthsFrame_VesselBirths& in, msgs::LiveSet_& out) {
    copy_from(in, out);
    out.run_ages().assign(in.run_ages().begin(), in.run_ages().end());
}

void to_ship_state(const msgs::ShipState_& in, v1::ShipState& out) {
    out.Clear();
    if (!in.key().empty()) out.set_key(in.key());
    if (in.has_mmsi()) out.set_mmsi(in.mmsi());
    if (in.has_name()) out.set_name(in.name());
    if (in.has_position()) {
        out.set_lat_deg(in.lat_deg());
        out.set_lon_deg(in.lon_deg());
    }
    if (in.has_heading()) out.set_heading_deg(in.heading_deg());
    if (in.has_speed()) out.set_speed_kn(in.speed_kn());
    if (in.has_course()) out.set_cog_deg(in.cog_deg());
    if (in.has_sog()) out.set_sog_kn(in.sog_kn());
    if (in.has_rate_of_turn()) out.set_rate_of_turn_deg_min(in.rate_of_turn_deg_min());
    if (in.has_size()) {
        out.set_length_m(in.length_m());
        out.set_beam_m(in.beam_m());
    }
    if (in.has_time()) out.set_unix_time_s(in.unix_time_s());
}

}  // namespace wake::dds
