// The geodesy DIS needs: its world frame is geocentric (WGS84 ECEF: x through 0°N 0°E, z
// through the north pole), its orientations are Euler angles from that frame, and a ship's
// state is latitude, longitude, heading and speed over ground. Conversions between the two,
// both ways, for the decoder and for the encoders of the tools.
#pragma once

#include "codec/dis.hpp"

namespace wake::codec::dis {

/// WGS84 geodetic coordinates.
struct Geodetic {
    double lat_deg = 0, lon_deg = 0, height_m = 0;
};
/// GeographicLib's WGS84 Geocentric conversions (exact to well under a millimetre anywhere).
[[nodiscard]] Geodetic to_geodetic(const Vector3& geocentric_m);
[[nodiscard]] Vector3 to_geocentric(const Geodetic& g);

/// An orientation in the local level frame (north, east, down) of a place.
struct LocalAttitude {
    double heading_deg = 0;  ///< true, [0, 360)
    double pitch_deg = 0;    ///< bow up positive, [-90, 90]
    double roll_deg = 0;     ///< starboard down positive, (-180, 180]
};
/// DIS Euler angles (world to body) at (lat_deg, lon_deg) as heading, pitch and roll.
[[nodiscard]] LocalAttitude local_attitude(const EulerAngles& e, double lat_deg, double lon_deg);
/// The inverse: psi in (-π, π], theta in [-π/2, π/2], phi in (-π, π].
[[nodiscard]] EulerAngles euler_angles(const LocalAttitude& a, double lat_deg, double lon_deg);

/// A velocity in the local level frame of a place.
struct LocalVelocity {
    double east_mps = 0, north_mps = 0, up_mps = 0;
};
/// A geocentric (world-axis) velocity at (lat_deg, lon_deg) in east, north, up.
[[nodiscard]] LocalVelocity local_velocity(const Vector3& geocentric_mps, double lat_deg,
                                           double lon_deg);
[[nodiscard]] Vector3 geocentric_velocity(const LocalVelocity& v, double lat_deg, double lon_deg);

/// A 3×3 rotation matrix, rows first.
using Matrix3 = std::array<std::array<double, 3>, 3>;
/// The matrix taking world (geocentric) components to body components for Euler angles `e`
/// (IEEE 1278.1-2012 Annex E): its rows are the body x, y, z axes in world components.
[[nodiscard]] Matrix3 world_to_body(const EulerAngles& e) noexcept;
/// Euler angles of a world-to-body rotation matrix (the inverse of world_to_body()).
[[nodiscard]] EulerAngles euler_angles_of(const Matrix3& world_to_body) noexcept;

}  // namespace wake::codec::dis
