// CPU drawing primitives; see image.hpp.
#include "raster/image.hpp"

#include <algorithm>
#include <cmath>

#include <stb_image_write.h>

namespace wake::raster {

Image::Image(int width, int height, Rgb fill)
    : width_(std::max(1, width)),
      height_(std::max(1, height)),
      rgb_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3U) {
    for (std::size_t i = 0; i < rgb_.size(); i += 3) {
        rgb_[i] = fill.r;
        rgb_[i + 1] = fill.g;
        rgb_[i + 2] = fill.b;
    }
}

Rgb Image::at(int x, int y) const noexcept {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
    const auto i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                    static_cast<std::size_t>(x)) *
                   3U;
    return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void Image::set(int x, int y, Rgb c) noexcept {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    const auto i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                    static_cast<std::size_t>(x)) *
                   3U;
    rgb_[i] = c.r;
    rgb_[i + 1] = c.g;
    rgb_[i + 2] = c.b;
}

void Image::blend(int x, int y, Rgb c, float alpha) noexcept {
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    const auto i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                    static_cast<std::size_t>(x)) *
                   3U;
    const auto mix = [alpha](std::uint8_t dst, std::uint8_t src) {
        return static_cast<std::uint8_t>(std::lround(dst + alpha * (float(src) - float(dst))));
    };
    rgb_[i] = mix(rgb_[i], c.r);
    rgb_[i + 1] = mix(rgb_[i + 1], c.g);
    rgb_[i + 2] = mix(rgb_[i + 2], c.b);
}

void Image::fill_polygon(const std::vector<std::pair<double, double>>& points, Rgb c) {
    if (points.size() < 3) return;
    double min_y = points[0].second;
    double max_y = min_y;
    for (const auto& p : points) {
        min_y = std::min(min_y, p.second);
        max_y = std::max(max_y, p.second);
    }
    const int y_begin = std::max(0, static_cast<int>(std::floor(min_y)));
    const int y_end = std::min(height_ - 1, static_cast<int>(std::ceil(max_y)));
    std::vector<double> crossings;
    for (int y = y_begin; y <= y_end; ++y) {
        const double yc = y + 0.5;  // sample at pixel centres
        crossings.clear();
        for (std::size_t i = 0; i < points.size(); ++i) {
            const auto& a = points[i];
            const auto& b = points[(i + 1) % points.size()];
            if ((a.second <= yc) != (b.second <= yc)) {
                crossings.push_back(a.first +
                                    (yc - a.second) / (b.second - a.second) * (b.first - a.first));
            }
        }
        std::sort(crossings.begin(), crossings.end());
        for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
            const int x0 = std::max(0, static_cast<int>(std::ceil(crossings[i] - 0.5)));
            const int x1 =
                std::min(width_ - 1, static_cast<int>(std::floor(crossings[i + 1] - 0.5)));
            for (int x = x0; x <= x1; ++x) set(x, y, c);
        }
    }
}

void Image::line(double x0, double y0, double x1, double y1, Rgb c) {
    const double steps = std::max({std::abs(x1 - x0), std::abs(y1 - y0), 1.0});
    const int n = static_cast<int>(std::ceil(steps));
    for (int i = 0; i <= n; ++i) {
        const double t = i / static_cast<double>(n);
        set(static_cast<int>(std::floor(x0 + t * (x1 - x0))),
            static_cast<int>(std::floor(y0 + t * (y1 - y0))), c);
    }
}

bool Image::write_png(const std::string& path) const {
    return stbi_write_png(path.c_str(), width_, height_, 3, rgb_.data(), width_ * 3) != 0;
}

bool write_rgb_png(const std::string& path, const std::vector<std::uint8_t>& rgb, int width,
                   int height) {
    Image image{width, height, {}};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
            image.set(x, y, {rgb[i], rgb[i + 1], rgb[i + 2]});
        }
    }
    return image.write_png(path);
}

}  // namespace wake::raster
