// An 8-bit RGB image, drawn on the CPU, written as PNG through stb_image_write.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wake::raster {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb&, const Rgb&) = default;
};

class Image {
public:
    Image(int width, int height, Rgb fill);

    [[nodiscard]] int width() const noexcept { return width_; }
    [[nodiscard]] int height() const noexcept { return height_; }
    [[nodiscard]] Rgb at(int x, int y) const noexcept;
    void set(int x, int y, Rgb c) noexcept;
    /// Mixes `c` into the pixel with weight alpha in [0, 1]; off-image is ignored.
    void blend(int x, int y, Rgb c, float alpha) noexcept;
    /// Fills a convex or concave polygon given in pixel coordinates (even-odd rule).
    void fill_polygon(const std::vector<std::pair<double, double>>& points, Rgb c);
    void line(double x0, double y0, double x1, double y1, Rgb c);

    /// Writes a PNG; false if the file could not be written.
    [[nodiscard]] bool write_png(const std::string& path) const;
    [[nodiscard]] const std::vector<std::uint8_t>& pixels() const noexcept { return rgb_; }

private:
    int width_;
    int height_;
    std::vector<std::uint8_t> rgb_;
};

/// Writes RGB rows (top first, 3 bytes a pixel) as a PNG; false if it could not be written.
[[nodiscard]] bool write_rgb_png(const std::string& path, const std::vector<std::uint8_t>& rgb,
                                 int width, int height);

}  // namespace wake::raster
