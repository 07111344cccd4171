// DIS geodesy; see dis_geo.hpp. Positions go through GeographicLib's exact WGS84 conversion;
// directions only need the local level frame's axes at a latitude and longitude, built here.
#include "codec/dis_geo.hpp"

#include <GeographicLib/Geocentric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wake::codec::dis {
namespace {

constexpr double rad_per_deg = std::numbers::pi / 180.0;
constexpr double deg_per_rad = 180.0 / std::numbers::pi;

/// The north, east and down axes of the local level frame at a geodetic latitude and longitude,
/// in world (geocentric) components: the rows of the world-to-NED matrix.
Matrix3 world_to_ned(double lat_deg, double lon_deg) noexcept {
    const double sin_lat = std::sin(lat_deg * rad_per_deg),
                 cos_lat = std::cos(lat_deg * rad_per_deg);
    const double sin_lon = std::sin(lon_deg * rad_per_deg),
                 cos_lon = std::cos(lon_deg * rad_per_deg);
    return {{{-sin_lat * cos_lon, -sin_lat * sin_lon, cos_lat},
             {-sin_lon, cos_lon, 0.0},
             {-cos_lat * cos_lon, -cos_lat * sin_lon, -sin_lat}}};
}

/// a · bᵀ: the rotation from the frame of b's rows to the frame of a's rows, where both take
/// the same frame's components.
Matrix3 multiply_transposed(const Matrix3& a, const Matrix3& b) noexcept {
    Matrix3 m{};
    for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) {
            m[i][j] = a[i][0] * b[j][0] + a[i][1] * b[j][1] + a[i][2] * b[j][2];
        }
    }
    return m;
}

Matrix3 multiply(const Matrix3& a, const Matrix3& b) noexcept {
    Matrix3 m{};
    for (std::size_t i = 0; i < 3; ++i) {
        for (std::size_t j = 0; j < 3; ++j) {
            m[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    return m;
}

double dot(const std::array<double, 3>& axis, const Vector3& v) noexcept {
    return axis[0] * v.x + axis[1] * v.y + axis[2] * v.z;
}

}  // namespace

Geodetic to_geodetic(const Vector3& geocentric_m) {
    Geodetic g;
    GeographicLib::Geocentric::WGS84().Reverse(geocentric_m.x, geocentric_m.y, geocentric_m.z,
                                               g.lat_deg, g.lon_deg, g.height_m);
    return g;
}

Vector3 to_geocentric(const Geodetic& g) {
    Vector3 v;
    GeographicLib::Geocentric::WGS84().Forward(g.lat_deg, g.lon_deg, g.height_m, v.x, v.y, v.z);
    return v;
}

Matrix3 world_to_body(const EulerAngles& e) noexcept {
    // IEEE 1278.1-2012 Annex E: rotations psi about z, theta about the new y, phi about the
    // new x; the product of the three elementary rotations written out.
    const double cp = std::cos(e.psi_rad), sp = std::sin(e.psi_rad);
    const double ct = std::cos(e.theta_rad), st = std::sin(e.theta_rad);
    const double cf = std::cos(e.phi_rad), sf = std::sin(e.phi_rad);
    return {{{ct * cp, ct * sp, -st},
             {sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct},
             {cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct}}};
}

EulerAngles euler_angles_of(const Matrix3& m) noexcept {
    EulerAngles e;
    const double sin_theta = std::clamp(-m[0][2], -1.0, 1.0);
    e.theta_rad = std::asin(sin_theta);
    if (std::abs(sin_theta) > 1.0 - 1e-12) {
        // Pointing straight up or down: psi and phi turn about the same axis, so all of the
        // turn is put in psi (row y is then (-sin psi, cos psi, 0)).
        e.phi_rad = 0.0;
        e.psi_rad = std::atan2(-m[1][0], m[1][1]);
    } else {
        e.psi_rad = std::atan2(m[0][1], m[0][0]);
        e.phi_rad = std::atan2(m[1][2], m[2][2]);
    }
    return e;
}

LocalAttitude local_attitude(const EulerAngles& e, double lat_deg, double lon_deg) {
    // Body axes in NED components: the same Euler convention, with NED for the world frame.
    const EulerAngles local =
        euler_angles_of(multiply_transposed(world_to_body(e), world_to_ned(lat_deg, lon_deg)));
    LocalAttitude a;
    a.heading_deg = local.psi_rad * deg_per_rad;
    if (a.heading_deg < 0.0) a.heading_deg += 360.0;
    if (a.heading_deg >= 360.0) a.heading_deg = 0.0;
    a.pitch_deg = local.theta_rad * deg_per_rad;
    a.roll_deg = local.phi_rad * deg_per_rad;
    return a;
}

EulerAngles euler_angles(const LocalAttitude& a, double lat_deg, double lon_deg) {
    const Matrix3 ned_to_body = world_to_body(
        {a.heading_deg * rad_per_deg, a.pitch_deg * rad_per_deg, a.roll_deg * rad_per_deg});
    return euler_angles_of(multiply(ned_to_body, world_to_ned(lat_deg, lon_deg)));
}

LocalVelocity local_velocity(const Vector3& geocentric_mps, double lat_deg, double lon_deg) {
    const Matrix3 ned = world_to_ned(lat_deg, lon_deg);
    return {dot(ned[1], geocentric_mps), dot(ned[0], geocentric_mps), -dot(ned[2], geocentric_mps)};
}

Vector3 geocentric_velocity(const LocalVelocity& v, double lat_deg, double lon_deg) {
    const Matrix3 ned = world_to_ned(lat_deg, lon_deg);
    const double down = -v.up_mps;
    return {ned[0][0] * v.north_mps + ned[1][0] * v.east_mps + ned[2][0] * down,
            ned[0][1] * v.north_mps + ned[1][1] * v.east_mps + ned[2][1] * down,
            ned[0][2] * v.north_mps + ned[1][2] * v.east_mps + ned[2][2] * down};
}

}  // namespace wake::codec::dis
