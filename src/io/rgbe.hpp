// SPDX-License-Identifier: MIT
#pragma once
// Radiance RGBE internals shared by rgbe_read.cpp and rgbe_write.cpp: the pixel encoding and
// the scanline limits of the run-length encoding (Greg Ward, "The RADIANCE Picture File
// Format", and Radiance's src/common/color.c).

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace hdrtone::io::rgbe {

// New-style run-length encoding is used only for scanlines of this many pixels; shorter and
// longer scanlines are flat (or old-style RLE), as Radiance's fwritecolrs/freadcolrs decide.
constexpr std::uint64_t min_rle_length = 8;
constexpr std::uint64_t max_rle_length = 0x7fff;

// A stored channel m with exponent e means (m + 0.5) / 256 * 2^(e - 128); e = 0 is black
// (Radiance colr_color). Returned as double so callers divide out EXPOSURE before rounding.
// 2^(e - 136) for every exponent byte (0 for e = 0): a multiplication by an exact power of two
// gives the same double as ldexp, without a libm call per channel.
inline const std::array<double, 256> decode_factors = [] {
    std::array<double, 256> t{};
    for (int e = 1; e < 256; ++e) t[e] = std::ldexp(1.0, e - 136);
    return t;
}();

inline double decode_channel(unsigned m, unsigned e) {
    return (static_cast<double>(m) + 0.5) * decode_factors[e & 0xff];
}

// 2^(8 - x) for x in [-127, 128], indexed by x + 127.
inline const std::array<double, 256> encode_factors = [] {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = std::ldexp(1.0, 8 - (i - 127));
    return t;
}();

// Radiance setcolr: the largest channel m = f * 2^x with f in [0.5, 1) gets exponent x + 128
// and mantissa floor(f * 256); the others share the exponent and are truncated too, which the
// +0.5 of decode_channel centres. Values that are not positive (RGBE cannot hold negatives)
// are 0; values beyond the largest RGBE value saturate. Returns whether a value was changed
// beyond rounding (negative, non-finite, or out of range).
inline bool encode_pixel(const float* rgb, unsigned char* out) {
    bool changed = false;
    float v[3];
    for (int c = 0; c < 3; ++c) {
        v[c] = rgb[c];
        if (!(v[c] >= 0.0f) || std::isinf(v[c])) {
            changed = changed || v[c] != 0.0f;
            v[c] = std::isinf(v[c]) && v[c] > 0 ? std::numeric_limits<float>::max() : 0.0f;
        }
    }
    const float m = std::max({v[0], v[1], v[2]});
    int x = 0;
    if (m > 0.0f) {
        // frexp's exponent read from the bits of a normal float (subnormals ask frexp).
        const unsigned biased = std::bit_cast<std::uint32_t>(m) >> 23 & 0xff;
        if (biased != 0) {
            x = static_cast<int>(biased) - 126;
        } else {
            std::frexp(m, &x);
        }
    }
    if (!(m > 0.0f) || x + 128 < 1) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return changed;
    }
    if (x + 128 > 255) {  // floats of 2^127 and more: saturate at 255.5 * 2^119
        x = 127;
        changed = true;
    }
    const double to_mantissa = encode_factors[x + 127];  // 2^(8 - x), exact
    for (int c = 0; c < 3; ++c) {
        double s = std::floor(static_cast<double>(v[c]) * to_mantissa);
        out[c] = static_cast<unsigned char>(std::min(s, 255.0));
    }
    out[3] = static_cast<unsigned char>(x + 128);
    return changed;
}

}  // namespace hdrtone::io::rgbe
