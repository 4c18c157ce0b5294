// SPDX-License-Identifier: MIT
#pragma once
// Colour building blocks shared by every operator: luminance, value cleaning, transfer functions.

#include <cmath>

#include "hdrtone/image.hpp"

namespace hdrtone {

// Rec.709 / sRGB luminance weights (linear RGB, D65). The only place they are written.
inline constexpr float luma_r = 0.2126f;
inline constexpr float luma_g = 0.7152f;
inline constexpr float luma_b = 0.0722f;

constexpr float luminance(float r, float g, float b) { return luma_r * r + luma_g * g + luma_b * b; }

// v for finite v > 0, else 0: how the luminance operators read a channel value (NaN, infinities
// and negative values count as 0).
inline float finite_non_negative(float v) { return v > 0.0f && std::isfinite(v) ? v : 0.0f; }

// sRGB transfer functions (IEC 61966-2-1), named by direction.
inline float encode_srgb(float linear) {
    if (!(linear > 0.0f)) return 0.0f;
    if (linear <= 0.0031308f) return 12.92f * linear;
    return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}
inline float decode_srgb(float encoded) {
    if (!(encoded > 0.0f)) return 0.0f;
    if (encoded <= 0.04045f) return encoded / 12.92f;
    return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

}  // namespace hdrtone
