// Our own protobuf ShipState datagrams: the magic "WKS1", then records of a varint length and
// a serialized wake.v1.ShipState (proto/wake/v1/ship_state.proto, proto/README.md). For
// simulators that would rather send structured state than NMEA. A decoder like the codec's
// others: bytes in, observations out, a reason per rejected record; a UDP source hands it the
// datagrams that start with the magic.
#pragma once

#include <functional>
#include <string_view>

#include "codec/observation.hpp"
#include "codec/result.hpp"

namespace wake::v1 {
class ShipState;
}  // namespace wake::v1

namespace wake::codec {

/// First bytes of every ShipState datagram (proto/wake/v1/ship_state.proto): what the UDP
/// sources tell them from NMEA by, and what wake-bridge-sim writes.
inline constexpr std::string_view ship_state_magic = "WKS1";

/// One ShipState as an observation (every field present set; the position the hull's centre);
/// a key or name over max_name_bytes refuses it whole. The dds:// source's too.
[[nodiscard]] Result<Observation> ship_state_observation(const v1::ShipState& state);

/// True if the datagram starts with the ShipState magic.
[[nodiscard]] bool is_ship_state_datagram(std::string_view datagram) noexcept;

/// Decodes every record after the magic; `sink` gets one Result per record. A record that
/// does not parse ends the datagram (its length can no longer be trusted).
void decode_ship_state_datagram(std::string_view datagram,
                                const std::function<void(Result<Observation>&&)>& sink);

}  // namespace wake::codec
