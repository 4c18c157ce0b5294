// SPDX-License-Identifier: MIT
#pragma once
// Durand & Dorsey, "Fast Bilateral Filtering for the Display of High-Dynamic-Range Images",
// ACM TOG 21(3), 2002 (SIGGRAPH). operators.md section 2.5.
//
// The log10 luminance l is split into a base layer B = bilateral(l) and a detail layer
// D = l - B; only the base is compressed: l_out = (B - B_max) c + D, with
// c = log10(contrast) / (B_max - B_min), B_min and B_max the 1st and 99.5th percentiles of B.
// So the base spans `contrast`:1 on output; the result is then scaled so that its 99.9th
// percentile of luminance maps to 1 (only the brightest 0.1 % exceed it).
// Units follow the paper: log10 luminance, `contrast` a plain ratio (pfstmo's and Luminance
// HDR's "base contrast 5" is in natural-log units, i.e. a ratio of e^5 = 148: pass
// contrast = 148 to match them). The bilateral filter is core/bilateral.hpp's grid, with the
// range kernel exp(-d^2 / (2 sigma_r^2)) (pfstmo's exp(-d^2 / sigma^2) in ln units is
// sigma_r = sigma / (sqrt(2) ln 10) here).
// Output: display-linear relative luminance; colour by ratio^s, or Mantiuk 2009 with the
// global compression factor c as the contrast.

#include <optional>
#include <span>
#include <vector>

#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Durand02Params {
    float contrast = 5.0f;  // output contrast ratio of the base layer (the paper's 5:1)
    // Spatial sigma of the bilateral filter in pixels; nullopt: 2 % of the larger image side
    // (the paper's choice).
    std::optional<float> sigma_spatial;
    float sigma_range = 0.4f;  // range sigma in decades (log10 luminance), the paper's 0.4
    ColorParams color{};
};

// The spatial sigma the operator uses for a width x height image.
float durand02_sigma_spatial(const Durand02Params& params, int width, int height);

// The luminance kernel: maps a luminance plane in place to display luminance. `contrast`,
// when not null, receives the compression factor c for every pixel.
void durand02_luminance(std::span<float> lum, int width, int height, const Durand02Params& params,
                        std::vector<float>* contrast = nullptr);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image durand02(Image image, const Durand02Params& params = {});

}  // namespace hdrtone::tmo
