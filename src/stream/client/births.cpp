// Decoding births; see births.hpp and proto/wake/v1/stream.proto (BirthsFrame).
#include "stream/client/births.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "stream/client/varint.hpp"
#include "wake/v1/stream.pb.h"

namespace wake::client {

namespace {

// Ticks are 64-bit on the wire; a life or age beyond 2^32 ticks (over two years at 60 Hz) is
// no particle of this server, and keeping them below keeps every sum in range.
constexpr std::uint64_t max_life_ticks = std::uint64_t{1} << 32U;

bool finite(float v) noexcept {
    return std::isfinite(v);
}

}  // namespace

const char* births_error_name(BirthsError e) noexcept {
    switch (e) {
        case BirthsError::none:
            return "none";
        case BirthsError::unknown_encoding:
            return "unknown_encoding";
        case BirthsError::bad_resolution:
            return "bad_resolution";
        case BirthsError::bad_runs:
            return "bad_runs";
        case BirthsError::truncated:
            return "truncated";
        case BirthsError::bad_value:
            return "bad_value";
        case BirthsError::trailing_bytes:
            return "trailing_bytes";
    }
    return "?";
}

BirthsError decode_births(const v1::BirthsFrame_VesselBirths& in, std::uint64_t frame_tick,
                          double step_s, std::vector<Particle>& particles,
                          std::vector<BirthRun>& runs) {
    const bool quantized = in.encoding() == v1::BIRTH_ENCODING_QUANTIZED;
    if (!quantized && in.encoding() != v1::BIRTH_ENCODING_FLOAT32) {
        return BirthsError::unknown_encoding;
    }
    const auto res = static_cast<double>(in.resolution_m());
    if (quantized &&
        (!(res > 0.0) || !std::isfinite(res) || !(step_s > 0.0) || !std::isfinite(step_s))) {
        return BirthsError::bad_resolution;
    }
    const int run_count = in.run_emitters_size();
    if (in.run_counts_size() != run_count ||
        (in.run_ages_size() != 0 && in.run_ages_size() != run_count)) {
        return BirthsError::bad_runs;
    }
    // Every particle takes a known least number of bytes: a count beyond what the bytes can
    // hold is refused before anything is reserved.
    const std::string& bytes = in.particles();
    const std::size_t least = quantized ? min_quantized_birth_bytes : min_float32_birth_bytes;
    std::uint64_t total = 0;
    for (int r = 0; r < run_count; ++r) {
        const int e = in.run_emitters(r);
        const std::uint32_t n = in.run_counts(r);
        const std::uint64_t age = in.run_ages_size() != 0 ? in.run_ages(r) : 0;
        if (e < 0 || e >= emitter_count || n == 0 || age > frame_tick) return BirthsError::bad_runs;
        total += n;
        if (total * least > bytes.size()) return BirthsError::bad_runs;
    }
    const std::size_t particles_before = particles.size();
    const std::size_t runs_before = runs.size();
    const auto fail = [&](BirthsError e) {
        particles.resize(particles_before);
        runs.resize(runs_before);
        return e;
    };
    particles.reserve(particles_before + total);
    std::size_t at = 0;
    float az = 0.0F;
    std::int64_t q[3] = {0, 0, 0};
    for (int r = 0; r < run_count; ++r) {
        const std::uint64_t birth = frame_tick - (in.run_ages_size() != 0 ? in.run_ages(r) : 0);
        runs.push_back({static_cast<Emitter>(in.run_emitters(r)), in.run_counts(r), birth});
        for (std::uint32_t i = 0; i < in.run_counts(r); ++i) {
            std::uint64_t head = 0;
            if (!get_varint(bytes, at, head)) return fail(BirthsError::truncated);
            const std::uint64_t life = head >> 1U;
            if (life == 0 || life > max_life_ticks) return fail(BirthsError::bad_value);
            if ((head & 1U) != 0) {
                if (!get_f32(bytes, at, az)) return fail(BirthsError::truncated);
                if (!finite(az)) return fail(BirthsError::bad_value);
            }
            Particle p;
            p.az = az;
            p.birth_tick = birth;
            p.death_tick = birth + life;
            float* const fields[6] = {&p.x0, &p.y0, &p.z0, &p.vx, &p.vy, &p.vz};
            if (quantized) {
                for (int a = 0; a < 3; ++a) {
                    std::uint64_t z = 0;
                    if (!get_varint(bytes, at, z)) return fail(BirthsError::truncated);
                    // Wrapping arithmetic: a peer's deltas may sum to anything, and whatever
                    // they sum to is checked as a float below.
                    q[a] = static_cast<std::int64_t>(static_cast<std::uint64_t>(q[a]) +
                                                     static_cast<std::uint64_t>(unzigzag(z)));
                    *fields[a] = static_cast<float>(static_cast<double>(q[a]) * res);
                }
                const double qv = velocity_quantum_mps(res, life, step_s);
                for (int a = 3; a < 6; ++a) {
                    std::uint64_t z = 0;
                    if (!get_varint(bytes, at, z)) return fail(BirthsError::truncated);
                    *fields[a] = static_cast<float>(static_cast<double>(unzigzag(z)) * qv);
                }
            } else {
                for (float* f : fields) {
                    if (!get_f32(bytes, at, *f)) return fail(BirthsError::truncated);
                }
            }
            for (const float* f : fields) {
                if (!finite(*f)) return fail(BirthsError::bad_value);
            }
            particles.push_back(p);
        }
    }
    if (at != bytes.size()) return fail(BirthsError::trailing_bytes);
    return BirthsError::none;
}

}  // namespace wake::client
