// `dds://DOMAIN?partition=NAME` as a source of waked: the ShipState_ samples a host simulator
// publishes on rt/wake/ship_state (proto/wake/v1/wake.idl), each one observation, as a
// ShipState datagram's record is over UDP. Best-effort reader, so it matches every writer,
// reliable or not; a sample that does not deserialize (a rogue writer's bytes under the type's
// name) or that the codec refuses is counted per reason (bad_record, string_too_long) and
// dropped, and values out of range are the tracker's to refuse, as for every source. At most
// max_vessels instances are kept: past them a writer's new keys are refused by DDS itself.
#pragma once

#include "ingest/source_kind.hpp"

namespace wake::dds {

/// The kind waked registers for dds:// sources.
[[nodiscard]] const ingest::SourceKind& dds_source_kind();

}  // namespace wake::dds
