// DIS geodesy against numbers worked out here, not by the code under test: geocentric
// positions by the closed-form WGS84 formulas, Euler angles from a ship's body axes written in
// geocentric components by hand (north, east, down at the place), velocities from those axes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "codec/dis_geo.hpp"

namespace dis = wake::codec::dis;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double rad_per_deg = pi / 180.0;
constexpr double deg_per_rad = 180.0 / pi;

// WGS84 (NIMA TR8350.2): semi-major axis and flattening.
constexpr double wgs84_a_m = 6378137.0;
constexpr double wgs84_f = 1.0 / 298.257223563;
constexpr double wgs84_e2 = wgs84_f * (2.0 - wgs84_f);

using Axis = std::array<double, 3>;

/// X = (N + h)·cos φ·cos λ, Y = (N + h)·cos φ·sin λ, Z = (N·(1 − e²) + h)·sin φ, with the prime
/// vertical radius N = a / √(1 − e²·sin² φ).
dis::Vector3 closed_form_ecef(double lat_deg, double lon_deg, double h_m) {
    const double lat = lat_deg * rad_per_deg, lon = lon_deg * rad_per_deg;
    const double n = wgs84_a_m / std::sqrt(1.0 - wgs84_e2 * std::sin(lat) * std::sin(lat));
    return {(n + h_m) * std::cos(lat) * std::cos(lon), (n + h_m) * std::cos(lat) * std::sin(lon),
            (n * (1.0 - wgs84_e2) + h_m) * std::sin(lat)};
}

Axis north(double lat_deg, double lon_deg) {
    const double lat = lat_deg * rad_per_deg, lon = lon_deg * rad_per_deg;
    return {-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
}
Axis east(double lon_deg) {
    const double lon = lon_deg * rad_per_deg;
    return {-std::sin(lon), std::cos(lon), 0.0};
}
Axis down(double lat_deg, double lon_deg) {
    const double lat = lat_deg * rad_per_deg, lon = lon_deg * rad_per_deg;
    return {-std::cos(lat) * std::cos(lon), -std::cos(lat) * std::sin(lon), -std::sin(lat)};
}
Axis combine(double a, const Axis& u, double b, const Axis& v) {
    return {a * u[0] + b * v[0], a * u[1] + b * v[1], a * u[2] + b * v[2]};
}

/// A ship at (lat, lon) on `heading_deg`, level but for `roll_deg` (starboard down): its body
/// axes x (bow), y (starboard), z (keel) in geocentric components, and from them the DIS
/// angles of the world-to-body rotation Rx(φ)·Ry(θ)·Rz(ψ), whose first row is x = (cθcψ, cθsψ,
/// −sθ) and whose last column is (−sθ, sφcθ, cφcθ): ψ = atan2(x₂, x₁), θ = −asin(x₃),
/// φ = atan2(y₃, z₃).
dis::EulerAngles hand_euler(double lat_deg, double lon_deg, double heading_deg, double roll_deg) {
    const Axis n = north(lat_deg, lon_deg), e = east(lon_deg), d = down(lat_deg, lon_deg);
    const double h = heading_deg * rad_per_deg, r = roll_deg * rad_per_deg;
    const Axis x = combine(std::cos(h), n, std::sin(h), e);
    const Axis y0 = combine(-std::sin(h), n, std::cos(h), e);
    const Axis y = combine(std::cos(r), y0, std::sin(r), d);
    const Axis z = combine(-std::sin(r), y0, std::cos(r), d);
    return {std::atan2(x[1], x[0]), -std::asin(x[2]), std::atan2(y[2], z[2])};
}

/// a − b in (−180°, 180°].
double angle_difference_deg(double a, double b) {
    double d = std::fmod(a - b, 360.0);
    if (d > 180.0) d -= 360.0;
    if (d <= -180.0) d += 360.0;
    return d;
}

struct Place {
    const char* legend;
    double lat_deg, lon_deg;
};
constexpr Place places[] = {
    {"equator, prime meridian", 0.0, 0.0},
    {"52°N 4°E (North Sea)", 52.0, 4.0},
    {"33.9°S 151.2°E (Sydney)", -33.9, 151.2},
    {"near the north pole", 89.99, 30.0},
    {"near the south pole", -89.95, -120.0},
    {"west of the antimeridian", 10.0, 179.9999},
    {"east of the antimeridian", -10.0, -179.9999},
    {"on the antimeridian", 60.0, 180.0},
    {"western hemisphere", 40.6, -73.8},
};

}  // namespace

TEST(DisGeo, GeocentricOfKnownPlaces) {
    for (const Place& p : places) {
        SCOPED_TRACE(p.legend);
        for (const double h_m : {0.0, 25.0, -10.0}) {
            const dis::Vector3 expected = closed_form_ecef(p.lat_deg, p.lon_deg, h_m);
            const dis::Vector3 got = dis::to_geocentric({p.lat_deg, p.lon_deg, h_m});
            EXPECT_NEAR(got.x, expected.x, 1e-6);
            EXPECT_NEAR(got.y, expected.y, 1e-6);
            EXPECT_NEAR(got.z, expected.z, 1e-6);

            const dis::Geodetic g = dis::to_geodetic(expected);
            EXPECT_NEAR(g.lat_deg, p.lat_deg, 1e-9);
            EXPECT_NEAR(angle_difference_deg(g.lon_deg, p.lon_deg), 0.0, 1e-9);
            EXPECT_NEAR(g.height_m, h_m, 1e-6);
        }
    }
}

TEST(DisGeo, GeocentricSpotValues) {
    // On the equator at the prime meridian the point is (a, 0, 0); at the pole (0, 0, b), with
    // b = a·(1 − f) = 6356752.314245 m.
    const dis::Vector3 origin = dis::to_geocentric({0.0, 0.0, 0.0});
    EXPECT_NEAR(origin.x, 6378137.0, 1e-6);
    EXPECT_NEAR(origin.y, 0.0, 1e-6);
    EXPECT_NEAR(origin.z, 0.0, 1e-6);
    const dis::Geodetic pole = dis::to_geodetic({0.0, 0.0, 6356752.314245});
    EXPECT_NEAR(pole.lat_deg, 90.0, 1e-9);
    EXPECT_NEAR(pole.height_m, 0.0, 1e-5);
    // 52°N 4°E on the ellipsoid: N = 6391435.268211 m, so X = N·cos 52°·cos 4°, Y = N·cos 52°·
    // sin 4°, Z = N·(1 − e²)·sin 52° (worked out with Python's math module).
    const dis::Geodetic g = dis::to_geodetic({3925375.100749, 274488.966478, 5002803.345483});
    EXPECT_NEAR(g.lat_deg, 52.0, 1e-10);
    EXPECT_NEAR(g.lon_deg, 4.0, 1e-10);
    EXPECT_NEAR(g.height_m, 0.0, 1e-5);
}

TEST(DisGeo, HeadingFromHandBuiltEulerAngles) {
    constexpr double headings_deg[] = {0.0, 30.0, 90.0, 179.5, 180.0, 270.0, 359.9};
    for (const Place& p : places) {
        SCOPED_TRACE(p.legend);
        for (const double heading : headings_deg) {
            SCOPED_TRACE(heading);
            const dis::EulerAngles e = hand_euler(p.lat_deg, p.lon_deg, heading, 0.0);
            const dis::LocalAttitude a = dis::local_attitude(e, p.lat_deg, p.lon_deg);
            EXPECT_NEAR(angle_difference_deg(a.heading_deg, heading), 0.0, 1e-6);
            EXPECT_GE(a.heading_deg, 0.0);
            EXPECT_LT(a.heading_deg, 360.0);
            EXPECT_NEAR(a.pitch_deg, 0.0, 1e-6);
            EXPECT_NEAR(a.roll_deg, 0.0, 1e-6);
        }
    }
}

TEST(DisGeo, RollFromHandBuiltEulerAngles) {
    for (const Place& p : places) {
        SCOPED_TRACE(p.legend);
        const dis::EulerAngles e = hand_euler(p.lat_deg, p.lon_deg, 135.0, 10.0);
        const dis::LocalAttitude a = dis::local_attitude(e, p.lat_deg, p.lon_deg);
        EXPECT_NEAR(a.heading_deg, 135.0, 1e-6);
        EXPECT_NEAR(a.pitch_deg, 0.0, 1e-6);
        EXPECT_NEAR(a.roll_deg, 10.0, 1e-6);
    }
}

TEST(DisGeo, EulerAnglesAreTheInverse) {
    for (const Place& p : places) {
        SCOPED_TRACE(p.legend);
        for (const double heading : {0.0, 45.0, 200.0, 359.0}) {
            const dis::EulerAngles e = dis::euler_angles({heading, 0.0, 0.0}, p.lat_deg, p.lon_deg);
            // The same rotation as the hand-built one: the same body axes (angles themselves may
            // differ where theta is ±90°, at the equator and prime meridian heading north).
            const dis::EulerAngles hand = hand_euler(p.lat_deg, p.lon_deg, heading, 0.0);
            const dis::Matrix3 a = dis::world_to_body(e), b = dis::world_to_body(hand);
            for (std::size_t i = 0; i < 3; ++i) {
                for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(a[i][j], b[i][j], 1e-12);
            }
            EXPECT_GT(e.psi_rad, -pi - 1e-12);
            EXPECT_LE(e.psi_rad, pi);
            EXPECT_GE(e.theta_rad, -pi / 2.0);
            EXPECT_LE(e.theta_rad, pi / 2.0);
        }
        const dis::LocalAttitude tilted{300.0, -5.0, 20.0};
        const dis::LocalAttitude back = dis::local_attitude(
            dis::euler_angles(tilted, p.lat_deg, p.lon_deg), p.lat_deg, p.lon_deg);
        EXPECT_NEAR(back.heading_deg, 300.0, 1e-9);
        EXPECT_NEAR(back.pitch_deg, -5.0, 1e-9);
        EXPECT_NEAR(back.roll_deg, 20.0, 1e-9);
    }
}

TEST(DisGeo, EquatorPrimeMeridianNorthIsStraightUpTheZAxis) {
    // Heading north at 0°N 0°E the bow points along geocentric z: theta is −90° exactly.
    const dis::EulerAngles e = dis::euler_angles({0.0, 0.0, 0.0}, 0.0, 0.0);
    EXPECT_NEAR(e.theta_rad, -pi / 2.0, 1e-12);
    EXPECT_NEAR(dis::local_attitude(e, 0.0, 0.0).heading_deg, 0.0, 1e-9);
    // Heading east there the bow points along y: psi 90°, theta 0, and phi −90° (the keel,
    // down, is −x; the starboard side, south, is −z).
    const dis::EulerAngles east_e = dis::euler_angles({90.0, 0.0, 0.0}, 0.0, 0.0);
    EXPECT_NEAR(east_e.psi_rad * deg_per_rad, 90.0, 1e-9);
    EXPECT_NEAR(east_e.theta_rad, 0.0, 1e-12);
    EXPECT_NEAR(east_e.phi_rad * deg_per_rad, -90.0, 1e-9);
}

TEST(DisGeo, VelocityBetweenFrames) {
    for (const Place& p : places) {
        SCOPED_TRACE(p.legend);
        // 3 m/s east, 4 m/s north, 0.5 m/s up, built from the hand axes.
        const Axis n = north(p.lat_deg, p.lon_deg), e = east(p.lon_deg),
                   d = down(p.lat_deg, p.lon_deg);
        const Axis v = combine(1.0, combine(3.0, e, 4.0, n), -0.5, d);
        const dis::LocalVelocity local =
            dis::local_velocity({v[0], v[1], v[2]}, p.lat_deg, p.lon_deg);
        EXPECT_NEAR(local.east_mps, 3.0, 1e-12);
        EXPECT_NEAR(local.north_mps, 4.0, 1e-12);
        EXPECT_NEAR(local.up_mps, 0.5, 1e-12);
        const dis::Vector3 back = dis::geocentric_velocity({3.0, 4.0, 0.5}, p.lat_deg, p.lon_deg);
        EXPECT_NEAR(back.x, v[0], 1e-12);
        EXPECT_NEAR(back.y, v[1], 1e-12);
        EXPECT_NEAR(back.z, v[2], 1e-12);
    }
}
