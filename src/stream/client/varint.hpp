// The byte primitives of the stream's packed particle fields (proto/wake/v1/stream.proto):
// zigzag and base-128 varints (common/varint.hpp, named here as the stream's code has always
// called them) and little-endian float32.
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

#include "common/varint.hpp"

namespace wake::client {

using common::get_varint;
using common::max_varint64_bytes;
using common::put_varint;
using common::unzigzag;
using common::zigzag;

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
