// The world frame: local east-north-up metres around an origin, and its link to WGS84.
//
// All particles and vessel positions live in this frame (x east, y north, z up). Geodetic
// positions from sources are converted by GeographicLib's LocalCartesian (the exact geodetic
// to ENU transform on the WGS84 ellipsoid), so a scene tens of kilometres wide stays correct.
#pragma once

#include <cmath>
#include <vector>

#include <GeographicLib/LocalCartesian.hpp>

namespace wake::model {

struct Enu {
    double east_m = 0.0;
    double north_m = 0.0;
    double up_m = 0.0;
};

struct Geodetic {
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    double height_m = 0.0;
};

class GeoFrame {
public:
    GeoFrame(double origin_lat_deg, double origin_lon_deg) noexcept
        : origin_{origin_lat_deg, origin_lon_deg, 0.0},
          frame_(origin_lat_deg, origin_lon_deg, 0.0) {}

    [[nodiscard]] Enu to_enu(const Geodetic& g) const noexcept {
        Enu e;
        frame_.Forward(g.lat_deg, g.lon_deg, g.height_m, e.east_m, e.north_m, e.up_m);
        return e;
    }
    /// The bearing of true north at `g`, seen in the frame: radians clockwise from the
    /// frame's north (the meridian convergence; 0 on the origin's meridian). A true heading h
    /// is the frame heading h + convergence_rad(g) there.
    [[nodiscard]] double convergence_rad(const Geodetic& g) const {
        // M turns a vector given in east-north-up at g into the frame's axes (GeographicLib's
        // LocalCartesian::Forward): its middle column is g's north.
        double e = 0.0;
        double n = 0.0;
        double u = 0.0;
        std::vector<double> m(9);
        frame_.Forward(g.lat_deg, g.lon_deg, g.height_m, e, n, u, m);
        return std::atan2(m[1], m[4]);
    }
    [[nodiscard]] Geodetic to_geodetic(const Enu& e) const noexcept {
        Geodetic g;
        frame_.Reverse(e.east_m, e.north_m, e.up_m, g.lat_deg, g.lon_deg, g.height_m);
        return g;
    }
    [[nodiscard]] const Geodetic& origin() const noexcept { return origin_; }

private:
    Geodetic origin_;
    GeographicLib::LocalCartesian frame_;
};

}  // namespace wake::model
