// `dds://DOMAIN?partition=NAME` as an output of waked: the fleet's records, each tick's births
// and poses, and live sets published into a DDS domain (topics rt/wake/fleet, rt/wake/births,
// rt/wake/live_set; QoS in participant.hpp and docs/daemon.md, "Distribution"), for any number
// of readers: DDS sends each sample once per multicast group or reader.
//
// At publish_fleet the tick writes the records of the vessels that changed (an observation,
// labels, size, flags) itself, a few a tick; the records due in turn (fleet_period_s), the
// births and live sets it encoded on its workers are copied at publish_particles into a queue
// of a few ticks for the output's writer thread, which writes a tick's births as a few Births_
// parts of births_part_bytes. When it falls behind, the oldest queued ticks go (counted); no
// write blocks, and a reader that falls behind loses births, never the tick. With
// `ownership_strength`, every writer is EXCLUSIVE of that strength with a liveliness lease: two
// waked fed alike are a hot standby, and shards hearing the same vessel publish it once (the
// strongest).
#pragma once

#include "stream/output_kind.hpp"

namespace wake::dds {

/// The kind waked registers for dds:// outputs.
[[nodiscard]] const stream::OutputKind& dds_output_kind();

}  // namespace wake::dds
