// Pictures against checked-in goldens (tests/render/golden/), with max and mean tolerances;
// WAKE_REGOLD=1 (the regold-render target) writes the golden instead.
#pragma once

#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "raster/image.hpp"

namespace wake::render::testing {

inline std::filesystem::path golden_path(const std::string& name) {
    return std::filesystem::path{WAKE_SOURCE_DIR} / "tests/render/golden" / name;
}

/// `rgb` against golden `name`: a mean difference of at most 1.5 levels and at most 0.5 % of
/// the bytes more than 48 apart (the same Mesa gives the same bytes; another rounds sprites'
/// edges otherwise). With WAKE_REGOLD set, writes the golden and says so.
inline ::testing::AssertionResult matches_golden(const std::vector<std::uint8_t>& rgb, int width,
                                                 int height, const std::string& name) {
    const std::filesystem::path golden = golden_path(name);
    if (std::getenv("WAKE_REGOLD") != nullptr) {
        if (!raster::write_rgb_png(golden.string(), rgb, width, height)) {
            return ::testing::AssertionFailure() << "cannot write " << golden;
        }
        std::printf("regold: wrote %s\n", golden.string().c_str());
        return ::testing::AssertionSuccess();
    }
    int w = 0;
    int h = 0;
    int channels = 0;
    unsigned char* want = stbi_load(golden.string().c_str(), &w, &h, &channels, 3);
    if (want == nullptr) {
        return ::testing::AssertionFailure()
               << "no golden at " << golden << " (cmake --build … --target regold-render)";
    }
    if (w != width || h != height) {
        stbi_image_free(want);
        return ::testing::AssertionFailure() << "golden is " << w << "x" << h;
    }
    double total = 0.0;
    std::size_t far = 0;
    for (std::size_t i = 0; i < rgb.size(); ++i) {
        const int d = std::abs(static_cast<int>(rgb[i]) - static_cast<int>(want[i]));
        total += d;
        if (d > 48) ++far;
    }
    stbi_image_free(want);
    const double mean = total / static_cast<double>(rgb.size());
    const double far_share = static_cast<double>(far) / static_cast<double>(rgb.size());
    if (mean <= 1.5 && far_share <= 0.005) return ::testing::AssertionSuccess();
    const auto got = std::filesystem::temp_directory_path() / ("got-" + name);
    (void)raster::write_rgb_png(got.string(), rgb, width, height);
    return ::testing::AssertionFailure()
           << name << ": mean difference " << mean << ", " << far_share * 100.0
           << " % of bytes beyond 48; drawn: " << got;
}

}  // namespace wake::render::testing
