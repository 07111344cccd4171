// The particle encodings a subscription may ask for (proto/wake/v1/stream.proto, Encoding and
// Subscribe.resolution_m), as the server's encoders and its snapshot name them.
#pragma once

#include <cstdint>

namespace wake::stream {

/// The wire's Encoding values (proto/wake/v1/stream.proto): FLOAT32, INT16 (fixed 6-byte
/// triplets), INT16_DELTA (zigzag varint deltas of the same quanta).
enum class Encoding : std::uint8_t { float32, int16, int16_delta };

/// INT16 quantum limits (proto/wake/v1/stream.proto, Subscribe.resolution_m).
inline constexpr float default_resolution_m = 0.05F;
inline constexpr float min_resolution_m = 0.001F;
inline constexpr float max_resolution_m = 1.0F;

struct ParticleEncoding {
    Encoding encoding = Encoding::float32;
    float resolution_m = default_resolution_m;  ///< INT16 and INT16_DELTA; already clamped
    friend bool operator==(const ParticleEncoding&, const ParticleEncoding&) = default;
};

}  // namespace wake::stream
