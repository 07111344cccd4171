// Rounding to the nearest integer for the quantized encodings, without a library call.
#pragma once

#include <cmath>

namespace wake::stream {

/// std::nearbyint(v) in the default rounding mode (to nearest, ties to even; the server never
/// changes it), but for -0 and values in (-0.5, 0), which give +0. Below 2^51 in magnitude,
/// v + 1.5·2^52 lands in [2^52, 2^53), where binary64 holds integers only, so the sum is v
/// rounded to nearest even, and subtracting 1.5·2^52 back is exact (IEEE 754). Above that the
/// library rounds; from 2^52 every double is already whole. NaN and infinities pass through.
/// The quantizing loops call it per value, where nearbyint's call (it cannot be inlined for
/// x86-64's baseline) was most of their time.
[[nodiscard]] inline double round_to_even(double v) noexcept {
    constexpr double shift = 6755399441055744.0;        // 1.5 × 2^52
    constexpr double exact_below = 2251799813685248.0;  // 2^51
    if (std::fabs(v) < exact_below) return (v + shift) - shift;
    return std::nearbyint(v);
}

}  // namespace wake::stream
