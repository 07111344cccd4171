// Vessel kinematics and hull geometry; see vessel.hpp.
#include "model/vessel.hpp"

#include <numbers>
#include <utility>

namespace wake::model {

double wrap_two_pi(double rad) noexcept {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    double r = std::fmod(rad, two_pi);
    if (r < 0.0) r += two_pi;
    return r >= two_pi ? 0.0 : r;
}

HullGeometry HullGeometry::make(double length_m, double beam_m, const VesselClass& cls) noexcept {
    HullGeometry g;
    g.length_m = length_m;
    g.beam_m = beam_m;
    g.bow = {0.5 * length_m, 0.0, 0.0};
    g.stern = {-0.5 * length_m, 0.0, 0.0};
    g.bow_radius_m = cls.bow.radius_beam_factor * beam_m;
    // The trapezoid's front base is at the transom (paper: a quarter beam each side; physical:
    // the transom's width); its legs open at ±α_max and meet at the apex, forward of the
    // transom under the counter, near the propellers (docs/model.md §4).
    g.trapezoid_tan_half_angle = std::tan(cls.stern.alpha_max_rad);
    g.trapezoid_front_half_width_m = cls.paper() ? cls.stern.front_half_width_beam_factor * beam_m
                                                 : 0.5 * cls.stern.transom_beam_factor * beam_m;
    const double apex_ahead_m = g.trapezoid_front_half_width_m / g.trapezoid_tan_half_angle;
    g.stern_apex = {g.stern.x + apex_ahead_m, 0.0, 0.0};
    g.trapezoid_length_m = cls.stern.length_factor * length_m;
    g.trapezoid_apex_to_back_m = apex_ahead_m + g.trapezoid_length_m;
    g.trapezoid_back_half_width_m = g.trapezoid_apex_to_back_m * g.trapezoid_tan_half_angle;
    return g;
}

Vessel::Vessel(std::string key, const VesselClass& cls, double time_s) noexcept
    : key_(std::move(key)),
      class_(&cls),
      length_m_(cls.default_length_m),
      beam_m_(cls.default_beam_m),
      hull_(HullGeometry::make(length_m_, beam_m_, cls)),
      last_update_s_(time_s) {}

void Vessel::set_class(const VesselClass& cls) noexcept {
    class_ = &cls;
    // A hull nobody has measured takes the new class's size, not the old class's.
    if (!size_observed_) {
        length_m_ = cls.default_length_m;
        beam_m_ = cls.default_beam_m;
    }
    hull_ = HullGeometry::make(length_m_, beam_m_, cls);
    ++hull_revision_;
}

void Vessel::observe(const VesselObservation& obs) noexcept {
    if (obs.east_m && obs.north_m) {
        pose_.east_m = *obs.east_m;
        pose_.north_m = *obs.north_m;
        has_position_ = true;
    }
    if (obs.heading_rad) {
        pose_.heading_rad = wrap_two_pi(*obs.heading_rad);
        has_heading_ = true;
    }
    if (obs.speed_mps) {
        speed_mps_ = *obs.speed_mps;
        has_speed_ = true;
    }
    if (obs.rate_of_turn_radps) rot_radps_ = *obs.rate_of_turn_radps;
    bool resized = false;
    if (obs.length_m && *obs.length_m > 0.0 && *obs.length_m != length_m_) {
        length_m_ = *obs.length_m;
        resized = true;
    }
    if (obs.beam_m && *obs.beam_m > 0.0 && *obs.beam_m != beam_m_) {
        beam_m_ = *obs.beam_m;
        resized = true;
    }
    if (obs.length_m || obs.beam_m) size_observed_ = true;
    if (resized) {
        hull_ = HullGeometry::make(length_m_, beam_m_, *class_);
        ++hull_revision_;
    }
    if (obs.time_s > last_update_s_) last_update_s_ = obs.time_s;
    marked_stale_ = false;
}

void Vessel::advance(double dt_s) noexcept {
    // No heading, no direction to move in: a vessel reported with a speed but neither heading
    // nor course (AIS "not available") holds where it was reported.
    if (!has_heading_) return;
    // Heading first, then position along the new heading: the midpoint would be more exact
    // but at 60 Hz and ≤ 10°/s the difference is under a millimetre per tick.
    pose_.heading_rad = wrap_two_pi(pose_.heading_rad + rot_radps_ * dt_s);
    pose_.east_m += speed_mps_ * dt_s * pose_.fwd_e();
    pose_.north_m += speed_mps_ * dt_s * pose_.fwd_n();
}

VesselPhase Vessel::phase(double time_s) const noexcept {
    const double since = time_s - last_update_s_;
    if (since > class_->remove_after_s) return VesselPhase::removable;
    if (since > class_->stale_after_s || marked_stale_) return VesselPhase::stale;
    return VesselPhase::live;
}

bool Vessel::can_emit(double time_s) const noexcept {
    // No wake from a placeholder: a vessel needs a real position and heading to emit one.
    return has_position_ && has_heading_ && emission_allowed_ && phase(time_s) == VesselPhase::live;
}

bool Vessel::emitting(double time_s) const noexcept {
    return can_emit(time_s) && speed_mps_ >= class_->min_wake_speed_kn * knot_mps;
}

}  // namespace wake::model
