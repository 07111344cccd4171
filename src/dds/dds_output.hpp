// `dds://DOMAIN?partition=NAME` as an output of waked: each tick's fleet, births and live sets
// published into a DDS domain (topics rt/wake/fleet, rt/wake/births, rt/wake/live_set; QoS in
// participant.hpp and docs/daemon.md, "Distribution"), for any number of readers at the cost
// of one: DDS sends each sample once per multicast group or reader, from a writer thread of
// the output's own.
//
// The tick only copies: FleetStates at publish_fleet, the births and live sets it encoded on
// its workers at publish_particles, into a queue of a few ticks. The writer thread writes them;
// when it falls behind, the oldest queued births go first (counted), and a reader that falls
// behind loses births, never the tick. With `ownership_strength`, every writer is EXCLUSIVE of
// that strength with a liveliness lease: two waked fed alike are a hot standby, and shards
// hearing the same vessel publish it once (the strongest).
#pragma once

#include "stream/output_kind.hpp"

namespace wake::dds {

/// The kind waked registers for dds:// outputs.
[[nodiscard]] const stream::OutputKind& dds_output_kind();

}  // namespace wake::dds
