// Births encoding; see births_encoder.hpp and proto/wake/v1/stream.proto (BirthsFrame).
#include "stream/births_encoder.hpp"

#include <bit>
#include <cmath>
#include <vector>

#include "stream/client/births.hpp"
#include "stream/client/varint.hpp"
#include "stream/round.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::stream {

namespace {

// Quanta are rounded in double and kept within ±2^53, where every integer is a double; the
// model's positions and speeds are many orders of magnitude inside it, and a non-finite value
// (which it never makes) goes as 0 rather than as undefined behaviour.
std::int64_t quanta(double value, double quantum) noexcept {
    constexpr double limit = 9007199254740992.0;  // 2^53
    const double q = round_to_even(value / quantum);
    return q >= -limit && q <= limit ? static_cast<std::int64_t>(q) : 0;
}

// The most bytes one particle takes: a head varint (life × 2 + 1 < 2^33: 5 bytes) and az, then
// six varints of up to 10 bytes (QUANTIZED) or six floats.
constexpr std::size_t max_birth_bytes = 5 + 4 + 6 * client::max_varint64_bytes;

void put_particles(const LaunchSet& set, bool quantized, double resolution_m, double step_s,
                   std::string& bytes) {
    // Written through a pointer into a block of this thread's, sized for the worst case, and
    // appended a block at a time: appending byte by byte checked the string's capacity at each.
    constexpr std::size_t block_particles = 1024;
    thread_local std::vector<char> block(block_particles * max_birth_bytes);
    bytes.clear();
    float az = 0.0F;
    std::int64_t previous[3] = {0, 0, 0};
    std::uint32_t quantum_life = 0;  // the life `qv` is for (lives repeat within a tick's births)
    double qv = 0.0;
    char* w = block.data();
    std::size_t in_block = 0;
    for (const model::Particle& p : set.particles) {
        if (in_block == block_particles) {
            bytes.append(block.data(), w);
            w = block.data();
            in_block = 0;
        }
        ++in_block;
        const std::uint32_t life = p.death_tick - p.birth_tick;  // ≥ 1, the store's promise
        const bool new_az = std::bit_cast<std::uint32_t>(p.az) != std::bit_cast<std::uint32_t>(az);
        w = client::put_varint(w, std::uint64_t{life} * 2U + (new_az ? 1U : 0U));
        if (new_az) {
            w = client::put_f32(w, p.az);
            az = p.az;
        }
        const float position[3] = {p.x0, p.y0, p.z0};
        const float velocity[3] = {p.vx, p.vy, p.vz};
        if (!quantized) {
            for (const float v : position) w = client::put_f32(w, v);
            for (const float v : velocity) w = client::put_f32(w, v);
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            const std::int64_t q = quanta(position[a], resolution_m);
            w = client::put_varint(w, client::zigzag(q - previous[a]));
            previous[a] = q;
        }
        if (life != quantum_life) {
            qv = client::velocity_quantum_mps(resolution_m, life, step_s);
            quantum_life = life;
        }
        for (const float v : velocity) w = client::put_varint(w, client::zigzag(quanta(v, qv)));
    }
    bytes.append(block.data(), w);
}

}  // namespace

void encode_vessel_births(const std::string& key, const LaunchSet& set, std::uint64_t tick,
                          double step_s, bool live_set, ParticleEncoding enc,
                          v1::BirthsFrame_VesselBirths& out) {
    out.Clear();
    out.set_key(key);
    out.set_live_set(live_set);
    const bool quantized = enc.encoding != Encoding::float32;
    const float res_m = quantized ? clamp_resolution_m(enc.resolution_m) : 0.0F;
    out.set_encoding(quantized ? v1::BIRTH_ENCODING_QUANTIZED : v1::BIRTH_ENCODING_FLOAT32);
    out.set_resolution_m(res_m);
    std::size_t at = 0;
    for (int e = 0; e < model::emitter_count; ++e) {
        const std::uint32_t n = set.counts[static_cast<std::size_t>(e)];
        if (!live_set) {
            if (n == 0) continue;
            out.add_run_emitters(static_cast<v1::Emitter>(e));
            out.add_run_counts(n);
            at += n;
            continue;
        }
        // A live set: a run wherever the birth tick changes within the emitter's particles.
        for (std::size_t i = at; i < at + n; ++i) {
            const std::uint32_t birth = set.particles[i].birth_tick;
            if (i > at && birth == set.particles[i - 1].birth_tick) {
                out.set_run_counts(out.run_counts_size() - 1,
                                   out.run_counts(out.run_counts_size() - 1) + 1U);
                continue;
            }
            out.add_run_emitters(static_cast<v1::Emitter>(e));
            out.add_run_counts(1U);
            // Births never lie ahead of the tick, and ticks are the model's 32-bit ones.
            out.add_run_ages(static_cast<std::uint32_t>(tick) - birth);
        }
        at += n;
    }
    put_particles(set, quantized, static_cast<double>(res_m), step_s, *out.mutable_particles());
}

void encode_births_frame(const Snapshot& snap, const VesselFilter& filter, ParticleEncoding enc,
                         bool live_set, v1::BirthsFrame& out) {
    // Clear() keeps the cleared vessel entries and their strings' capacity for the next tick.
    out.Clear();
    out.set_tick(snap.tick);
    out.set_time_s(snap.time_s);
    out.set_step_s(snap.step_s);
    out.set_live_set(live_set);
    static const LaunchSet none;
    for (const SnapshotVessel& v : snap.vessels()) {
        if (!filter.admits(v.key)) continue;
        if (live_set || !v.births_continue) {
            encode_vessel_births(v.key, v.has_live ? v.live : none, snap.tick, snap.step_s, true,
                                 enc, *out.add_vessels());
        } else if (!v.births.particles.empty()) {
            encode_vessel_births(v.key, v.births, snap.tick, snap.step_s, false, enc,
                                 *out.add_vessels());
        }
    }
}

}  // namespace wake::stream
