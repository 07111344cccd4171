// ParticleFrame positions to world floats; see positions.hpp.
#include "stream/client/positions.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "common/varint.hpp"

#include "wake/v1/stream.pb.h"

namespace wake::client {

namespace {

constexpr std::size_t float32_bytes_per_particle = 12;
constexpr std::size_t int16_bytes_per_particle = 6;
// An int16 delta spans at most ±65,534 units: zigzagged, at most 17 bits, 3 varint bytes.
constexpr std::size_t max_delta_bytes = 3;

// Takes n == 0 with null pointers (an empty std::string's data() may be null); memcpy's
// pointers must be valid even for 0 bytes (C17 7.24.1p2). Found by fuzzing: a FLOAT32 vessel
// with no particles.
void get_floats_le(float* out, const char* in, std::size_t n) noexcept {
    if (n == 0) return;
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(out, in, n * sizeof(float));
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            std::uint32_t u = 0;
            for (unsigned b = 0; b < 4; ++b) {
                u |= static_cast<std::uint32_t>(static_cast<unsigned char>(in[i * 4 + b]))
                     << (8U * b);
            }
            out[i] = std::bit_cast<float>(u);
        }
    }
}

}  // namespace

const char* positions_error_name(PositionsError e) noexcept {
    switch (e) {
        case PositionsError::none:
            return "none";
        case PositionsError::unknown_encoding:
            return "unknown_encoding";
        case PositionsError::bad_resolution:
            return "bad_resolution";
        case PositionsError::size_mismatch:
            return "size_mismatch";
    }
    return "?";
}

PositionsError decode_positions(const v1::ParticleFrame_VesselParticles& in,
                                std::vector<float>& xyz) {
    xyz.clear();
    std::uint64_t count = 0;
    const std::string& bytes = in.positions();
    // Every particle takes at least 3 bytes in either encoding, so a count above the byte
    // count is inconsistent; stopping the sum there also keeps count * 12 below (and the sum
    // itself within) 64 bits, whatever run counts a peer announces.
    bool too_many = false;
    for (const v1::ParticleFrame_Run& r : in.runs()) {
        count += r.count();
        if (count > bytes.size()) {
            too_many = true;
            break;
        }
    }
    if (in.encoding() == v1::ENCODING_FLOAT32) {
        if (too_many || bytes.size() != count * float32_bytes_per_particle) {
            return PositionsError::size_mismatch;
        }
        xyz.resize(count * 3);
        get_floats_le(xyz.data(), bytes.data(), xyz.size());
        return PositionsError::none;
    }
    if (in.encoding() != v1::ENCODING_INT16 && in.encoding() != v1::ENCODING_INT16_DELTA) {
        return PositionsError::unknown_encoding;
    }
    const auto res = static_cast<double>(in.resolution_m());
    if (!(res > 0.0) || !std::isfinite(res)) return PositionsError::bad_resolution;
    const double origin[3] = {in.origin_east_m(), in.origin_north_m(), in.origin_up_m()};
    if (in.encoding() == v1::ENCODING_INT16) {
        if (too_many || bytes.size() != count * int16_bytes_per_particle) {
            return PositionsError::size_mismatch;
        }
        xyz.resize(count * 3);
        for (std::size_t i = 0; i < xyz.size(); ++i) {
            const auto u = static_cast<std::uint16_t>(
                static_cast<unsigned char>(bytes[2 * i]) |
                (static_cast<unsigned>(static_cast<unsigned char>(bytes[2 * i + 1])) << 8U));
            const auto v = static_cast<std::int16_t>(u);
            if (v < -int16_limit) {  // -32768 is never sent: the range is symmetric
                xyz.clear();
                return PositionsError::size_mismatch;
            }
            xyz[i] = static_cast<float>(origin[i % 3] + v * res);
        }
        return PositionsError::none;
    }
    // At least one byte per value, at most max_delta_bytes: checked before anything is read.
    if (too_many || bytes.size() < count * 3 || bytes.size() > count * 3 * max_delta_bytes) {
        return PositionsError::size_mismatch;
    }
    xyz.resize(count * 3);
    std::int32_t value[3] = {0, 0, 0};
    std::size_t at = 0;
    for (std::size_t i = 0; i < xyz.size(); ++i) {
        std::uint64_t z = 0;
        const std::size_t used =
            common::read_varint(std::string_view{bytes}.substr(at), z, max_delta_bytes);
        if (used == 0 || used > max_delta_bytes) {
            xyz.clear();
            return PositionsError::size_mismatch;
        }
        at += used;
        const auto delta = static_cast<std::int32_t>(common::unzigzag(z));
        value[i % 3] += delta;
        if (value[i % 3] < -int16_limit || value[i % 3] > int16_limit) {
            xyz.clear();
            return PositionsError::size_mismatch;
        }
        xyz[i] = static_cast<float>(origin[i % 3] + value[i % 3] * res);
    }
    if (at != bytes.size()) {
        xyz.clear();
        return PositionsError::size_mismatch;
    }
    return PositionsError::none;
}

}  // namespace wake::client
