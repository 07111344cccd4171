// wake's DDS samples (proto/wake/v1/wake.idl) and the stream's protobuf messages
// (proto/wake/v1/stream.proto) one into the other: the same fields, the same births bytes.
// The daemon's output writes what its tick encoded; a client turns what it reads back into
// the messages the TCP stream would have brought, for the same births sync and renderer.
#pragma once

#include <cstddef>
#include <cstdint>

#include "common/setup_error.hpp"

namespace wake_msgs::msg::dds_ {
class FleetState_;
class VesselBirths_;
class Births_;
class LiveSet_;
class ShipState_;
}  // namespace wake_msgs::msg::dds_

namespace wake::v1 {
class BirthsFrame_VesselBirths;
class FleetState_Vessel;
class ShipState;
}  // namespace wake::v1

namespace wake::dds {

namespace msgs = wake_msgs::msg::dds_;

/// What a sample may hold at most: keys and names as the codecs bound them, sources per
/// vessel, runs and particle bytes per vessel (a live set of a large ship at its densest).
inline constexpr std::size_t max_text_bytes = 256;
inline constexpr std::size_t max_sources = 64;
inline constexpr std::size_t max_runs = 1u << 16;
inline constexpr std::size_t max_particle_bytes = 64u << 20;
/// Vessels one Births_ sample may carry, and parts a tick.
inline constexpr std::size_t max_part_vessels = 1u << 16;
inline constexpr std::size_t max_parts = 256;

/// Why a sample was refused, or none.
enum class SampleError : std::uint8_t {
    none,
    bad_key,     ///< empty or longer than max_text_bytes
    bad_text,    ///< a name or a source too long, too many sources
    bad_number,  ///< a value that is not finite, a tick step ≤ 0
    too_large,   ///< more runs or particle bytes than max_runs, max_particle_bytes
};
[[nodiscard]] const char* sample_error_name(SampleError e) noexcept;

/// A FleetState_ → the stream's FleetState.Vessel (the presence flags → optional fields).
[[nodiscard]] SampleError to_vessel(const msgs::FleetState_& in, v1::FleetState_Vessel& out);
/// A Births_'s own fields (shard, clock, tick, part of parts, vessels), not its entries.
[[nodiscard]] SampleError check_births(const msgs::Births_& in);
/// An entry of a Births_ → VesselBirths of a frame `age` ticks after the sample's tick (run
/// ages `age`: born then), live_set false.
[[nodiscard]] SampleError to_vessel_births(const msgs::VesselBirths_& in, std::uint64_t age,
                                           v1::BirthsFrame_VesselBirths& out);
/// An entry's pose (where the vessel was at the sample's tick) over `out`'s, which keeps its
/// key, MMSI, name and sources. The entry is checked by to_vessel_births first.
void pose_into(const msgs::VesselBirths_& in, v1::FleetState_Vessel& out);
/// A LiveSet_ → VesselBirths of a frame `age` ticks after its tick (each run `age` older),
/// live_set true.
[[nodiscard]] SampleError to_vessel_births(const msgs::LiveSet_& in, std::uint64_t age,
                                           v1::BirthsFrame_VesselBirths& out);

/// The other way, for the daemon: a VesselBirths (the tick's encoded part) → the sample's
/// runs and bytes (key, clock and tick are the caller's).
void from_vessel_births(const v1::BirthsFrame_VesselBirths& in, msgs::VesselBirths_& out);
void from_vessel_births(const v1::BirthsFrame_VesselBirths& in, msgs::LiveSet_& out);

/// A ShipState_ → the protobuf ShipState the UDP datagrams carry, presence for presence (the
/// codec turns that into an observation).
void to_ship_state(const msgs::ShipState_& in, v1::ShipState& out);

}  // namespace wake::dds
