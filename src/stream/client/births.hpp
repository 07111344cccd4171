// Births mode on the client: a particle as the stream carries it (launch state and life), the
// formula that places it at a tick, and decoding a BirthsFrame's VesselBirths
// (proto/wake/v1/stream.proto).
//
// The server sends each particle once, when it is born, and the client evaluates it every
// tick; this is the evaluator and the decoder, with nothing of the server's model behind them,
// so a render client links only this library. The formula is the wire's: the same float32
// operations in the same order as the server evaluates its own frames, so a FLOAT32 birth
// lands where the server's frame puts it.
#pragma once

#include <cstdint>
#include <vector>

namespace wake::v1 {
class BirthsFrame_VesselBirths;
}  // namespace wake::v1

namespace wake::client {

/// The stream's emitter numbers (v1::Emitter).
enum class Emitter : std::uint8_t { ship_wave = 0, bow = 1, stern = 2 };
inline constexpr int emitter_count = 3;

/// One particle: launch state in the world frame (ENU metres, m/s, m/s²) and life.
struct Particle {
    float x0 = 0.0F, y0 = 0.0F, z0 = 0.0F;
    float vx = 0.0F, vy = 0.0F, vz = 0.0F;
    float az = 0.0F;
    std::uint64_t birth_tick = 0;
    std::uint64_t death_tick = 0;  ///< first tick it is gone: alive for birth ≤ tick < death

    [[nodiscard]] bool alive(std::uint64_t tick) const noexcept {
        return tick >= birth_tick && tick < death_tick;
    }
};

struct Position {
    float x = 0.0F, y = 0.0F, z = 0.0F;
};

/// Where `p` is at `tick` (≥ its birth) with the clock step `step_s`, never below the surface:
/// p0 + v·t + ½·(0, 0, az)·t², t = (tick − birth) × step, in float32.
[[nodiscard]] inline Position position_at(const Particle& p, std::uint64_t tick,
                                          float step_s) noexcept {
    const float t = static_cast<float>(static_cast<std::int64_t>(tick - p.birth_tick)) * step_s;
    const float z = p.z0 + (p.vz + 0.5F * p.az * t) * t;
    return {p.x0 + p.vx * t, p.y0 + p.vy * t, z > 0.0F ? z : 0.0F};
}

/// A run of decoded particles: one emitter, one birth tick.
struct BirthRun {
    Emitter emitter = Emitter::ship_wave;
    std::uint32_t count = 0;
    std::uint64_t birth_tick = 0;
};

/// Why a VesselBirths could not be decoded.
enum class BirthsError : std::uint8_t {
    none,
    unknown_encoding,
    bad_resolution,  ///< QUANTIZED with a resolution or a frame step ≤ 0 or not finite
    bad_runs,        ///< run lists of different lengths, an empty run, an unknown emitter,
                     ///< a birth before tick 0, or more particles than bytes could carry
    truncated,       ///< the particles end inside a particle
    bad_value,       ///< a life of 0 ticks, or a value that is not a finite float
    trailing_bytes,  ///< bytes left after the last run's particles
};
[[nodiscard]] const char* births_error_name(BirthsError e) noexcept;

/// Decodes `in`, a VesselBirths of the BirthsFrame at `frame_tick` with clock step `step_s`:
/// appends its particles in run order to `particles` and its runs to `runs`. On an error both
/// are left as they were.
[[nodiscard]] BirthsError decode_births(const v1::BirthsFrame_VesselBirths& in,
                                        std::uint64_t frame_tick, double step_s,
                                        std::vector<Particle>& particles,
                                        std::vector<BirthRun>& runs);

/// The velocity quantum of a QUANTIZED particle living `life_ticks`: resolution / T, T its age
/// at its last tick, max(life − 1, 1) × step (proto/wake/v1/stream.proto). In double, as
/// both ends compute it.
[[nodiscard]] inline double velocity_quantum_mps(double resolution_m, std::uint64_t life_ticks,
                                                 double step_s) noexcept {
    const std::uint64_t last = life_ticks > 1 ? life_ticks - 1 : 1;
    return resolution_m / (static_cast<double>(last) * step_s);
}

/// The fewest bytes a particle takes in each BirthEncoding: a head varint and six one-byte
/// varints (QUANTIZED), a head and six floats (FLOAT32). A run count beyond the bytes / this
/// is refused before anything is allocated.
inline constexpr std::size_t min_quantized_birth_bytes = 7;
inline constexpr std::size_t min_float32_birth_bytes = 25;

}  // namespace wake::client
