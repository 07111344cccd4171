// Snapshot → ServerMessage bytes, once per distinct request per tick.
//
// Encoding a frame costs a pass over every particle; fifty render clients asking for the same
// thing must not cost fifty passes. FrameEncoder caches, for the current tick, the delimited
// bytes of each distinct (message, vessel filter, encoding, resolution) it was asked for and
// hands out shared, immutable copies that every client's write queue can hold at once.
//
// INT16 (proto/wake/v1/stream.proto): per vessel, the origin is the centre of the particles'
// bounding box and the resolution is the requested one, raised where the box's largest
// half-extent would not fit in ±32,767 quanta. Quantizing to the nearest quantum then keeps
// every axis within resolution / 2 of the float position.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "stream/client/positions.hpp"
#include "stream/encoding.hpp"
#include "stream/snapshot.hpp"

namespace wake::v1 {
class BirthsFrame;
class FleetState;
class FleetState_Vessel;
class ParticleFrame;
class ParticleFrame_VesselParticles;
}  // namespace wake::v1

namespace wake::stream {

using client::int16_limit;

/// The requested resolution as the server uses it: 0 → the default, then clamped and rounded
/// up to the next step of the 1-2-5 series (0.001, 0.002, 0.005, 0.01, … 1 m). Clients asking
/// for nearly the same quantum share one encoding per tick, so a crowd of subscribers that
/// each ask for a slightly different one costs at most ten encodings, not one each.
[[nodiscard]] float clamp_resolution_m(float requested_m) noexcept;

/// The births layout `enc` asks for: FLOAT32 as such, INT16 and INT16_DELTA one quantized
/// layout (Encoding::int16) at the clamped resolution.
[[nodiscard]] ParticleEncoding births_encoding(ParticleEncoding enc) noexcept;

/// Which vessels a client wants: a sorted set of keys, empty for all.
class VesselFilter {
public:
    VesselFilter() = default;
    explicit VesselFilter(std::vector<std::string> keys);

    [[nodiscard]] bool all() const noexcept { return keys_.empty(); }
    [[nodiscard]] bool admits(std::string_view key) const noexcept;
    [[nodiscard]] const std::vector<std::string>& keys() const noexcept { return keys_; }
    friend bool operator==(const VesselFilter&, const VesselFilter&) = default;

private:
    std::vector<std::string> keys_;  // sorted, unique
};

/// One vessel as FleetState.Vessel; and as its entry of a FleetState, serialized (a part the
/// encoder puts together with the others where Snapshot::has_fleet_parts).
void encode_fleet_vessel(const SnapshotVessel& v, v1::FleetState_Vessel& out);
void encode_fleet_part(const SnapshotVessel& v, std::string& out);
/// The vessels of `snap` that `filter` admits, as a FleetState.
void encode_fleet_state(const Snapshot& snap, const VesselFilter& filter, v1::FleetState& out);
/// One vessel's particles in `enc`.
void encode_particles(const SnapshotVessel& v, ParticleEncoding enc,
                      v1::ParticleFrame_VesselParticles& out);
/// The particles of every vessel of `snap` that `filter` admits.
void encode_particle_frame(const Snapshot& snap, const VesselFilter& filter, ParticleEncoding enc,
                           v1::ParticleFrame& out);

// Decoding is the client library's (stream/client/positions.hpp); the server's tests and tools
// name it from here too.
using client::decode_positions;
using client::positions_error_name;
using client::PositionsError;

using SharedBytes = std::shared_ptr<const std::string>;

/// A delimited ServerMessage whose member `field` is a message serialized as `head` followed
/// by `parts`: entries of its repeated fields, serialized one by one (protobuf's wire format
/// concatenates them), so that they can be encoded apart, on other threads, and put together
/// once.
[[nodiscard]] SharedBytes from_parts(int field, const std::string& head,
                                     const std::vector<const std::string*>& parts);

class FrameEncoder {
public:
    FrameEncoder();
    ~FrameEncoder();
    FrameEncoder(const FrameEncoder&) = delete;
    FrameEncoder& operator=(const FrameEncoder&) = delete;

    /// Forgets the previous tick's frames. `snap` must stay unchanged and alive until the next
    /// begin_tick(); the frames asked for until then describe it.
    void begin_tick(const Snapshot& snap);

    /// Delimited ServerMessage{fleet} for `filter`: encoded on the first request this tick,
    /// the same bytes after.
    [[nodiscard]] SharedBytes fleet_state(const VesselFilter& filter);
    /// Delimited ServerMessage{particles} for `filter` in `enc`, likewise.
    [[nodiscard]] SharedBytes particle_frame(const VesselFilter& filter, ParticleEncoding enc);
    /// Delimited ServerMessage{births} for `filter` in `enc` (FLOAT32, or quantized at its
    /// resolution: INT16 and INT16_DELTA share one), likewise: the tick's births, or with
    /// `live_set` a live-set snapshot (stream/births_encoder.hpp). The snapshot must have
    /// births, and for `live_set` every live set.
    [[nodiscard]] SharedBytes births_frame(const VesselFilter& filter, ParticleEncoding enc,
                                           bool live_set);

    /// Messages serialized since construction (each distinct request of each tick once).
    [[nodiscard]] std::uint64_t messages_encoded() const noexcept { return encoded_; }

private:
    enum class Kind : std::uint8_t { fleet, particles, births, live_set };
    struct Entry {
        Kind kind = Kind::fleet;
        VesselFilter filter;
        ParticleEncoding encoding;
        SharedBytes bytes;
    };
    SharedBytes find_or_encode(Kind kind, const VesselFilter& filter, ParticleEncoding enc);

    const Snapshot* snap_ = nullptr;
    std::vector<Entry> cache_;
    // Reused from tick to tick: protobuf keeps the capacity of cleared strings and repeated
    // fields, so a warmed-up encoder does not reallocate the particle bytes.
    std::unique_ptr<v1::FleetState> fleet_scratch_;
    std::unique_ptr<v1::ParticleFrame> particles_scratch_;
    std::unique_ptr<v1::BirthsFrame> births_scratch_;
    std::uint64_t encoded_ = 0;
};

}  // namespace wake::stream
