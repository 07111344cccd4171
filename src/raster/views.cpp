// Top and side views; see views.hpp.
#include "raster/views.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wake::raster {

std::vector<std::pair<double, double>> hull_outline(const SceneVessel& v) {
    std::vector<std::pair<double, double>> out;
    if (!v.has_heading) {
        // No heading, no orientation to draw: a disc of the beam's diameter marks the place.
        constexpr int sides = 12;
        for (int i = 0; i < sides; ++i) {
            const double a = 2.0 * std::numbers::pi * i / sides;
            out.emplace_back(v.east_m + 0.5 * v.beam_m * std::sin(a),
                             v.north_m + 0.5 * v.beam_m * std::cos(a));
        }
        return out;
    }
    // Vessel frame (x forward, y port): a stem point, shoulders at 80 % of the half length,
    // a slightly narrower transom.
    const double h = 0.5 * v.length_m;
    const double b = 0.5 * v.beam_m;
    const std::pair<double, double> body[] = {
        {h, 0.0}, {0.6 * h, b}, {-h, 0.85 * b}, {-h, -0.85 * b}, {0.6 * h, -b}};
    const double s = std::sin(v.heading_rad);
    const double c = std::cos(v.heading_rad);
    for (const auto& [x, y] : body)
        out.emplace_back(v.east_m + x * s - y * c, v.north_m + x * c + y * s);
    return out;
}

ViewBox fit_view(const Scene& scene, int width, int height, double margin) {
    double min_e = std::numeric_limits<double>::max();
    double min_n = min_e;
    double max_e = std::numeric_limits<double>::lowest();
    double max_n = max_e;
    const auto grow = [&](double e, double n) {
        min_e = std::min(min_e, e);
        max_e = std::max(max_e, e);
        min_n = std::min(min_n, n);
        max_n = std::max(max_n, n);
    };
    for (const SceneVessel& v : scene.vessels) {
        for (const auto& [e, n] : hull_outline(v)) grow(e, n);
    }
    for (const SceneParticle& p : scene.particles) grow(p.east_m, p.north_m);
    if (min_e > max_e) return {-100.0, -100.0, 100.0, 100.0};
    double span_e = std::max(max_e - min_e, 10.0);
    double span_n = std::max(max_n - min_n, 10.0);
    const double centre_e = 0.5 * (min_e + max_e);
    const double centre_n = 0.5 * (min_n + max_n);
    span_e *= 1.0 + 2.0 * margin;
    span_n *= 1.0 + 2.0 * margin;
    const double aspect = static_cast<double>(width) / std::max(1, height);
    if (span_e / span_n < aspect) {
        span_e = span_n * aspect;
    } else {
        span_n = span_e / aspect;
    }
    return {centre_e - 0.5 * span_e, centre_n - 0.5 * span_n, centre_e + 0.5 * span_e,
            centre_n + 0.5 * span_n};
}

Image render_top_view(const Scene& scene, int width, int height, const ViewBox& box) {
    Image img{width, height, sea_colour};
    const Projection proj{box, img.width(), img.height()};
    // Particles as soft 1-pixel splats: density shows as brightness, as point sprites would.
    for (const SceneParticle& p : scene.particles) {
        const auto x = static_cast<int>(std::floor(proj.px(p.east_m)));
        const auto y = static_cast<int>(std::floor(proj.py(p.north_m)));
        img.blend(x, y, kind_colour(p.kind), 0.45F);
    }
    for (const SceneVessel& v : scene.vessels) {
        std::vector<std::pair<double, double>> px;
        for (const auto& [e, n] : hull_outline(v)) px.emplace_back(proj.px(e), proj.py(n));
        img.fill_polygon(px, hull_colour);
        if (!v.has_heading) continue;
        // Heading: a line from the hull's centre to a quarter length beyond the stem.
        const double reach = 0.75 * v.length_m;
        img.line(proj.px(v.east_m), proj.py(v.north_m),
                 proj.px(v.east_m + reach * std::sin(v.heading_rad)),
                 proj.py(v.north_m + reach * std::cos(v.heading_rad)), heading_colour);
    }
    return img;
}

Image render_side_view(const Scene& scene, int width, int height, const ViewBox& box) {
    Image img{width, height, Rgb{150, 190, 220}};  // sky
    float top_m = 2.0F;
    for (const SceneParticle& p : scene.particles) top_m = std::max(top_m, p.up_m);
    top_m *= 1.15F;
    const float bottom_m = -0.25F * top_m;
    const auto py = [&](double up_m) { return (top_m - up_m) / (top_m - bottom_m) * img.height(); };
    const Projection proj{box, img.width(), img.height()};
    const int water_y = static_cast<int>(std::floor(py(0.0)));
    for (int y = std::max(0, water_y); y < img.height(); ++y) {
        for (int x = 0; x < img.width(); ++x) img.set(x, y, sea_colour);
    }
    for (const SceneVessel& v : scene.vessels) {
        // The hull's east extent, as a bar straddling the waterline.
        const double half = 0.5 * v.length_m * std::abs(std::sin(v.heading_rad)) +
                            0.5 * v.beam_m * std::abs(std::cos(v.heading_rad));
        const double freeboard = 0.08 * (top_m - bottom_m);
        img.fill_polygon({{proj.px(v.east_m - half), py(freeboard)},
                          {proj.px(v.east_m + half), py(freeboard)},
                          {proj.px(v.east_m + half), py(-freeboard)},
                          {proj.px(v.east_m - half), py(-freeboard)}},
                         hull_colour);
    }
    for (const SceneParticle& p : scene.particles) {
        img.blend(static_cast<int>(std::floor(proj.px(p.east_m))),
                  static_cast<int>(std::floor(py(p.up_m))), kind_colour(p.kind), 0.45F);
    }
    return img;
}

}  // namespace wake::raster
