// A tracked vessel: its pose in the world frame, dead reckoning between observations, its
// life cycle (live, stale, removable) and the emitter geometry that follows from its size.
//
// Frames (docs/model.md §1): the world is ENU metres (x east, y north, z up). The vessel
// frame has x forward along the centre line, y to port, z up, with its origin at the hull's
// centre on the waterline. Heading is true, clockwise from north, in radians.
#pragma once

#include <cmath>
#include <optional>
#include <string>

#include "model/vessel_class.hpp"

namespace wake::model {

/// A point or vector in the vessel frame (x forward, y port, z up).
struct BodyVec {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
};

struct Pose {
    double east_m = 0.0;
    double north_m = 0.0;
    double heading_rad = 0.0;

    /// Unit vectors of the vessel's forward and port axes in ENU.
    [[nodiscard]] double fwd_e() const noexcept { return std::sin(heading_rad); }
    [[nodiscard]] double fwd_n() const noexcept { return std::cos(heading_rad); }

    /// Vessel frame → world frame (a point).
    [[nodiscard]] BodyVec to_world(const BodyVec& b) const noexcept {
        const double s = std::sin(heading_rad);
        const double c = std::cos(heading_rad);
        return {east_m + b.x * s - b.y * c, north_m + b.x * c + b.y * s, b.z};
    }
    /// World frame → vessel frame (a point).
    [[nodiscard]] BodyVec to_body(const BodyVec& w) const noexcept {
        const double s = std::sin(heading_rad);
        const double c = std::cos(heading_rad);
        const double de = w.x - east_m;
        const double dn = w.y - north_m;
        return {de * s + dn * c, -de * c + dn * s, w.z};
    }
};

/// Where the emitters sit on a hull of a given size (docs/model.md §3-§5).
struct HullGeometry {
    double length_m = 0.0;
    double beam_m = 0.0;
    BodyVec bow;                ///< stem at the waterline: Kelvin source and bow sector centre
    BodyVec stern;              ///< transom centre at the waterline
    double bow_radius_m = 0.0;  ///< R of the bow sector
    /// Where the trapezoid's legs meet, forward of the transom. Paper mode: every stern
    /// particle starts here. Physical: they start across the front base, at the transom.
    BodyVec stern_apex;
    double trapezoid_front_half_width_m = 0.0;  ///< at the transom
    double trapezoid_back_half_width_m = 0.0;
    double trapezoid_length_m = 0.0;        ///< along the axis, transom to the back base
    double trapezoid_apex_to_back_m = 0.0;  ///< along the axis, apex to the back base
    double trapezoid_tan_half_angle = 0.0;  ///< tan α_max

    [[nodiscard]] static HullGeometry make(double length_m, double beam_m,
                                           const VesselClass& cls) noexcept;
};

/// What one observation says about a vessel; absent fields keep their last value.
struct VesselObservation {
    double time_s = 0.0;
    std::optional<double> east_m;
    std::optional<double> north_m;
    std::optional<double> heading_rad;
    std::optional<double> speed_mps;
    std::optional<double> rate_of_turn_radps;
    std::optional<double> length_m;
    std::optional<double> beam_m;
};

enum class VesselPhase : std::uint8_t { live, stale, removable };

class Vessel {
public:
    Vessel(std::string key, const VesselClass& cls, double time_s) noexcept;

    /// Takes an observation: sets what it holds, marks the vessel updated.
    void observe(const VesselObservation& obs) noexcept;
    /// Dead reckoning over dt: heading turns at the rate of turn, position runs at the speed.
    void advance(double dt_s) noexcept;

    [[nodiscard]] VesselPhase phase(double time_s) const noexcept;
    /// Stale from now until the next observation (its source knows it has lost the vessel),
    /// however recent the last one: it stops emitting; it is removed as it would have been.
    void mark_stale() noexcept { marked_stale_ = true; }
    [[nodiscard]] bool emitting(double time_s) const noexcept;
    /// Everything emitting() needs but the speed: a wake already made may still be drawn.
    [[nodiscard]] bool can_emit(double time_s) const noexcept;

    [[nodiscard]] const std::string& key() const noexcept { return key_; }
    [[nodiscard]] const VesselClass& vessel_class() const noexcept { return *class_; }
    void set_class(const VesselClass& cls) noexcept;
    [[nodiscard]] const Pose& pose() const noexcept { return pose_; }
    [[nodiscard]] double speed_mps() const noexcept { return speed_mps_; }
    [[nodiscard]] double rate_of_turn_radps() const noexcept { return rot_radps_; }
    [[nodiscard]] const HullGeometry& hull() const noexcept { return hull_; }
    /// Counts changes of hull or class, so that what depends on them can follow.
    [[nodiscard]] std::uint32_t hull_revision() const noexcept { return hull_revision_; }
    [[nodiscard]] double last_update_s() const noexcept { return last_update_s_; }
    [[nodiscard]] bool has_position() const noexcept { return has_position_; }
    /// False until an observation gave a heading: the pose's 0 is then a placeholder, and a
    /// wake drawn from it would point north whatever the ship does.
    [[nodiscard]] bool has_heading() const noexcept { return has_heading_; }
    [[nodiscard]] bool has_speed() const noexcept { return has_speed_; }
    /// Whether the vessel may emit at all (the daemon turns it off for vessels beyond the
    /// world frame's useful radius); tracking and dead reckoning go on either way.
    void allow_emission(bool allowed) noexcept { emission_allowed_ = allowed; }

private:
    std::string key_;
    const VesselClass* class_;
    Pose pose_;
    double speed_mps_ = 0.0;
    double rot_radps_ = 0.0;
    double length_m_;
    double beam_m_;
    HullGeometry hull_;
    std::uint32_t hull_revision_ = 0;
    double last_update_s_;
    bool has_position_ = false;
    bool has_heading_ = false;
    bool has_speed_ = false;
    bool size_observed_ = false;  // false: the size is the class's default
    bool emission_allowed_ = true;
    bool marked_stale_ = false;
};

/// Wraps an angle into [0, 2π).
[[nodiscard]] double wrap_two_pi(double rad) noexcept;

}  // namespace wake::model
