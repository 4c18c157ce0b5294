// SPDX-License-Identifier: MIT
#pragma once
// Reinhard, Stark, Shirley, Ferwerda, "Photographic Tone Reproduction for Digital Images",
// ACM TOG 21(3), 2002 (SIGGRAPH), and Reinhard, "Parameter Estimation for Photographic Tone
// Reproduction", Journal of Graphics Tools 7(1), 2002. operators.md section 2.1.
// Output: display-linear relative luminance (the brightest pixel maps to 1 by default).

#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Reinhard02Params {
    float key = 0.18f;  // a, eq. 2: the log-average maps to a
    // L_white of eq. 4, in scaled luminance; nullopt: the largest scaled luminance, so the
    // brightest pixel maps to 1; infinity: L_s / (1 + L_s).
    std::optional<float> white;
    bool auto_key = false;  // estimate a from the image (JGT 2002, eq. 6)
    bool local = false;     // automatic dodging and burning (section 3, eqs. 5-9)
    float phi = 8.0f;       // sharpening, eq. 7 (the paper's value; pfstmo uses 1)
    float epsilon = 0.05f;  // activity threshold, eq. 8
    int scales = 8;         // s_i = 1.6^i pixels, i = 0 .. scales - 1
    ColorParams color{};
};

// The key the JGT paper estimates: a = 0.18 * 4^((2 log2 Lav - log2 Lmin - log2 Lmax) /
// (log2 Lmax - log2 Lmin)), with Lmin and Lmax the 1st and 99th percentiles of the positive
// luminances (robust to a few outliers). 0.18 when the image has no positive luminance.
float reinhard02_estimate_key(std::span<const float> lum, double log_average);

// The luminance kernel: maps the luminance plane (width x height, non-negative) to display
// luminance in place. When `contrast` is not null it receives the per-pixel log-log slope of
// the mapping (the contrast compression factor for Mantiuk 2009 colour correction).
void reinhard02_luminance(std::span<float> lum, int width, int height, const Reinhard02Params& params,
                          std::vector<float>* contrast = nullptr);

// The operator: the kernel on Rec.709 luminance, colour put back by apply_color. Takes the
// image by value: pass std::move(image) to tone-map it in place.
Image reinhard02(Image image, const Reinhard02Params& params = {});

}  // namespace hdrtone::tmo
