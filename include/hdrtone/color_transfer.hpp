// SPDX-License-Identifier: MIT
#pragma once
// Colour re-application for luminance operators (operators.md section 0.5), written once and
// used by every operator that tone-maps luminance only: the operator maps L_in to L_out per
// pixel, and this puts the colour back.
//
//   ratio:     C_out = (C_in / L_in)^s * L_out                       (s = 1: plain ratio)
//   mantiuk09: the same with s = saturation * s(c), where c is the local contrast compression
//              (the log-log slope of the tone curve at the pixel) and
//              s(c) = (1 + k1) c^k2 / (1 + k1 c^k2), k1 = 1.48, k2 = 0.82
//              (Mantiuk, Mantiuk, Tomaszewska, Heidrich, "Color Correction for Tone Mapping",
//              Eurographics 2009, eq. 5 with the fitted constants of section 4).

#include <span>
#include <vector>

#include "hdrtone/image.hpp"

namespace hdrtone {

enum class ColorMode { ratio, mantiuk09 };

struct ColorParams {
    ColorMode mode = ColorMode::ratio;
    float saturation = 1.0f;  // s > 0; s < 1 desaturates
};

// The luminance of every pixel, row-major; non-finite and negative luminance counts as 0.
std::vector<float> luminance_plane(const Image& image);

// s(c) of Mantiuk et al. 2009 (eq. 5), for a contrast compression factor c >= 0.
float mantiuk09_saturation(float contrast);

// Builds the output image from the input colours, their luminance `lum_in` (from
// luminance_plane) and the tone-mapped luminance `lum_out`. `contrast` (the per-pixel log-log
// slope of the tone curve) is needed for ColorMode::mantiuk09 only. Pixels with L_in = 0 are
// black; negative or non-finite channel values count as 0.
Image apply_color(const Image& in, std::span<const float> lum_in, std::span<const float> lum_out,
                  const ColorParams& params, std::span<const float> contrast = {});

// The whole colour adapter of a luminance operator: the luminance plane of `image`, the
// operator's kernel on it, then apply_color. `kernel(lum, width, height, contrast)` returns the
// mapped luminance and fills *contrast (the log-log slope) when contrast is not null; it is
// asked for only with ColorMode::mantiuk09.
template <typename Kernel>
Image map_luminance(const Image& image, const ColorParams& color, Kernel kernel) {
    const std::vector<float> lum = luminance_plane(image);
    std::vector<float> contrast;
    std::vector<float>* want = color.mode == ColorMode::mantiuk09 ? &contrast : nullptr;
    const std::vector<float> mapped = kernel(std::span<const float>(lum), image.width(), image.height(), want);
    return apply_color(image, lum, mapped, color, contrast);
}

}  // namespace hdrtone
