// The byte primitives of the stream's packed particle fields (proto/wake/v1/stream.proto):
// zigzag, base-128 varints read back with a length limit, and little-endian float32.
//
// Server and client both need them, and the INT16_DELTA and births layouts share them, so they
// live here once. Everything reads from bytes a peer chose: a reader checks the end before
// every byte and refuses a varint longer than its type.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

namespace wake::client {

/// Zigzag, as protobuf's sint64: small magnitudes of either sign get short varints.
[[nodiscard]] constexpr std::uint64_t zigzag(std::int64_t v) noexcept {
    return (static_cast<std::uint64_t>(v) << 1U) ^ static_cast<std::uint64_t>(v >> 63);
}
[[nodiscard]] constexpr std::int64_t unzigzag(std::uint64_t z) noexcept {
    return static_cast<std::int64_t>(z >> 1U) ^ -static_cast<std::int64_t>(z & 1U);
}

/// Appends `n` as a base-128 varint, least significant group first.
inline void put_varint(std::string& out, std::uint64_t n) {
    while (n >= 0x80U) {
        out.push_back(static_cast<char>((n & 0x7FU) | 0x80U));
        n >>= 7U;
    }
    out.push_back(static_cast<char>(n));
}

/// A 64-bit varint takes at most 10 bytes.
inline constexpr std::size_t max_varint64_bytes = 10;

/// put_varint into a buffer with room for it (max_varint64_bytes); returns the byte after.
inline char* put_varint(char* w, std::uint64_t n) noexcept {
    while (n >= 0x80U) {
        *w++ = static_cast<char>((n & 0x7FU) | 0x80U);
        n >>= 7U;
    }
    *w++ = static_cast<char>(n);
    return w;
}

/// Reads a varint at `at` of `bytes`, advancing `at`; false if it runs past the end or past
/// 10 bytes (then `at` is left wherever it stopped).
[[nodiscard]] inline bool get_varint(const std::string& bytes, std::size_t& at,
                                     std::uint64_t& out) noexcept {
    out = 0;
    for (unsigned shift = 0; shift < 7U * max_varint64_bytes; shift += 7U) {
        if (at == bytes.size()) return false;
        const auto byte = static_cast<unsigned char>(bytes[at++]);
        out |= static_cast<std::uint64_t>(byte & 0x7FU) << shift;
        if ((byte & 0x80U) == 0) return true;
    }
    return false;
}

inline void put_f32(std::string& out, float v) {
    const auto u = std::bit_cast<std::uint32_t>(v);
    for (unsigned b = 0; b < 4; ++b) out.push_back(static_cast<char>((u >> (8U * b)) & 0xFFU));
}

/// put_f32 into a buffer with room for 4 bytes; returns the byte after.
inline char* put_f32(char* w, float v) noexcept {
    const auto u = std::bit_cast<std::uint32_t>(v);
    for (unsigned b = 0; b < 4; ++b) *w++ = static_cast<char>((u >> (8U * b)) & 0xFFU);
    return w;
}

[[nodiscard]] inline bool get_f32(const std::string& bytes, std::size_t& at, float& out) noexcept {
    if (bytes.size() - at < 4) return false;
    std::uint32_t u = 0;
    for (unsigned b = 0; b < 4; ++b) {
        u |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + b])) << (8U * b);
    }
    at += 4;
    out = std::bit_cast<float>(u);
    return true;
}

}  // namespace wake::client
