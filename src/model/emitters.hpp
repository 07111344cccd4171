// The paper's three emitters as pure samplers: each call draws one particle's launch state from
// the vessel's RNG.
//
// A sampler is built once per tick from the class parameters, the hull and the speed, so the
// per-particle work is the formulas alone. Each has the paper mode (the formulas as printed) and
// the physical mode (the same forms, grounded in the hull and the Froude number, under g).
// Every formula and each reading of a garbled one is in docs/model.md with its equation number;
// the comments below name them.
#pragma once

#include <cmath>

#include "model/rng.hpp"
#include "model/vessel.hpp"
#include "model/vessel_class.hpp"

namespace wake::model {

/// Which emitter made a particle.
enum class Emitter : std::uint8_t { ship_wave = 0, bow = 1, stern = 2 };
inline constexpr int emitter_count = 3;
[[nodiscard]] constexpr const char* emitter_name(Emitter e) noexcept {
    switch (e) {
        case Emitter::ship_wave:
            return "ship_wave";
        case Emitter::bow:
            return "bow";
        case Emitter::stern:
            return "stern";
    }
    return "?";
}

/// Launch state of one particle in the vessel frame. Acceleration is vertical only in all
/// three emitters (a_x = a_z = 0 in the paper's frame), so one component is kept.
struct Spawn {
    float x = 0.0F, y = 0.0F, z = 0.0F;
    float vx = 0.0F, vy = 0.0F, vz = 0.0F;
    float az = 0.0F;
};

/// Eq. (1): a point of the Kelvin crest line with scale X1 at parameter θ, as
/// (distance behind the source, lateral offset; positive to port for θ > 0).
struct CrestPoint {
    double behind_m = 0.0;
    double lateral_m = 0.0;
    double theta_rad = 0.0;  ///< the θ of Eq. (1) that gave this point
};
[[nodiscard]] CrestPoint kelvin_crest(double x1_m, double theta_rad) noexcept;

/// Transverse wavelength on deep water, λ = 2πV²/g (model-notes §5).
[[nodiscard]] double transverse_wavelength_m(double speed_mps,
                                             double gravity = gravity_mps2) noexcept;

/// The diverging-crest θ of Eq. (1) whose point is seen from the source at polar angle
/// `angle_rad` (≤ the Kelvin angle): tanθ = (1 + √(1 − 8t²))/(4t), t = tan(angle).
[[nodiscard]] double crest_theta_at_angle(double angle_rad) noexcept;

/// Physical mode: the apparent (visible) half-angle of the wake at hull Froude number `froude`:
/// the Kelvin angle up to `narrowing_froude`, then falling as 1/Fr (Rabaud & Moisy 2013).
[[nodiscard]] double apparent_half_angle_rad(double froude, double narrowing_froude) noexcept;

/// Physical mode: how far behind the stem the ship-wave pattern reaches at speed V.
[[nodiscard]] double pattern_extent_m(const VesselClass& cls, const HullGeometry& hull,
                                      double speed_mps) noexcept;

/// Spawns per second of emitter `e` for this class and hull at speed V.
[[nodiscard]] double emission_rate(const VesselClass& cls, const HullGeometry& hull, Emitter e,
                                   double speed_mps) noexcept;
/// The longest a particle of emitter `e` can live at speed V: its flight under its
/// deceleration (or, for foam, its life on the water), never past max_life_s.
[[nodiscard]] double longest_life_s(const VesselClass& cls, const HullGeometry& hull, Emitter e,
                                    double speed_mps) noexcept;
/// Store capacity for emitter `e`, in particles: the class's, or else rate × longest life at
/// capacity_speed_kn with a margin, so that no birth is refused for room up to that speed.
[[nodiscard]] std::uint32_t store_capacity(const VesselClass& cls, const HullGeometry& hull,
                                           Emitter e) noexcept;

/// §2: spray from the diverging crest lines, source at the stem.
class ShipWaveSampler {
public:
    ShipWaveSampler(const VesselClass& cls, const HullGeometry& hull, double speed_mps) noexcept;
    /// Draws one particle in the vessel frame; `crest` (if given) receives the crest point
    /// before the jitter.
    Spawn operator()(Rng& rng, CrestPoint* crest = nullptr) const noexcept;
    /// Draws one particle relative to the crest point's place on the track: x along and y
    /// across the track there (jitter and lateral offset), `behind` the crest point's distance
    /// behind the source, by which the track is looked up.
    Spawn along_track(Rng& rng, float& behind, CrestPoint* crest = nullptr) const noexcept;
    /// X1 of the outermost crest line (the paper's single X1 = V·t in paper mode).
    [[nodiscard]] double outer_x1_m() const noexcept { return x1_m_ * crest_lines_; }
    [[nodiscard]] int crest_lines() const noexcept { return crest_lines_; }
    [[nodiscard]] double extent_m() const noexcept { return extent_m_; }
    /// Physical mode: whether a spawn `behind` the stem at `lateral` lies inside the hull's
    /// footprint (the near-field crest points on the centre line), where no water is to spray.
    [[nodiscard]] bool under_hull(float behind, float lateral) const noexcept {
        return (behind < hull_length_m_) & (std::fabs(lateral) < hull_half_beam_m_);
    }

private:
    const ShipWaveParams& p_;
    BodyVec source_;
    double x1_m_;      // X1 of the first crest line
    int crest_lines_;  // 1 in paper mode
    double extent_m_;
    float speed_mps_;  // S
    float jitter_h_m_;
    float az_;
    float theta_lo_, theta_span_;       // θ range for every particle
    float narrow_theta_, narrow_span_;  // θ range of the narrowed share
    float narrow_share_;                // 0 below the narrowing Froude number
    float hull_length_m_ = 0.0F;        // the footprint under_hull() keeps clear (physical)
    float hull_half_beam_m_ = 0.0F;
};

/// §3.1: bow spray from a sector at the stem's waterline.
class BowSampler {
public:
    BowSampler(const VesselClass& cls, const HullGeometry& hull, double speed_mps) noexcept;
    /// Draws one particle; `r_out` (if given) receives its r, `theta_out` its sector angle.
    Spawn operator()(Rng& rng, float* r_out = nullptr, float* theta_out = nullptr) const noexcept;
    [[nodiscard]] float v_max_mps() const noexcept { return v_max_mps_; }
    /// Physical mode: the share of the ship's velocity the spray leaves the bow wave with.
    [[nodiscard]] float carry_mps() const noexcept { return carry_mps_; }

private:
    const BowParams& p_;
    BodyVec centre_;
    float radius_m_;
    float v_max_mps_;
    float a_max_mps2_;  // × k in paper mode; g in the physical mode (k_in_decel_ false)
    float carry_mps_;
    bool k_in_decel_;
};

/// §3.2: stern wash. Paper mode: from the apex of the trapezoid, a Rand() on each velocity
/// component. Physical: from the front base at the transom, one speed draw per particle,
/// spray under g and foam that rides on the water.
class SternSampler {
public:
    SternSampler(const VesselClass& cls, const HullGeometry& hull, double speed_mps) noexcept;
    Spawn operator()(Rng& rng) const noexcept;
    [[nodiscard]] float spray_v_max_mps() const noexcept { return v_max_mps_; }

private:
    Spawn paper(Rng& rng) const noexcept;
    Spawn physical(Rng& rng) const noexcept;

    const SternParams& p_;
    bool paper_;
    BodyVec apex_;     // paper: the legs' meeting point
    float transom_x_;  // physical: the front base
    float half_width_m_;
    float v_max_mps_;
    float foam_v_mps_;
    float g_;
};

/// Bow launch speed as a function of r (§3.1): v_max·(R − r)/R. Public for the tests.
[[nodiscard]] constexpr float bow_launch_speed(float v_max_mps, float radius_m,
                                               float r_m) noexcept {
    return v_max_mps * (radius_m - r_m) / radius_m;
}

/// max over k ∈ [0, 1] of k·sin(3πk/4): the bow's largest vertical launch speed over v_max.
inline constexpr double bow_max_vertical_ratio = 0.7724;

}  // namespace wake::model
