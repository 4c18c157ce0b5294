// SPDX-License-Identifier: MIT
#pragma once
// Ashikhmin, "A Tone Mapping Algorithm for High Contrast Images", Proc. 13th Eurographics
// Workshop on Rendering (EGRW 2002), pp. 145-156 (operators.md section 2.8).
//
// Perceptual capacity (the integrated threshold-versus-intensity curve, section 3, eq. 3),
// L in cd/m^2 (the input times luminance_scale, 179 by default: Radiance's W/(sr m^2) to
// cd/m^2, as Luminance HDR's RGBE reader does before its operators see the values):
//   C(L) = L / 0.0014                          L < 0.0034
//          2.4483 + ln(L / 0.0034) / 0.4027    L < 1
//          16.5630 + (L - 1) / 0.4027          L < 7.2444
//          32.0693 + ln(L / 7.2444) / 0.0556   otherwise.
// Global tone function (eq. 1): TM(L) = L_dmax (C(L) - C(L_min)) / (C(L_max) - C(L_min)),
// L_min and L_max the smallest positive and the largest luminance, L_dmax = 500 cd/m^2.
// Local adaptation (section 4): G_s = L blurred by a Gaussian of standard deviation s pixels
// (for s >= 4 computed on a 1/2 or 1/4 resolution plane and enlarged bilinearly, within about
// 1e-3 of the exact blur; see ashikhmin02.cpp);
// the local contrast LC(s) = |G_s - G_2s| / G_s; the adaptation luminance L_a is G_s for the
// largest s in 1 .. max_scale with LC(s') < threshold for every s' <= s (G_1 when even s = 1
// fails: the smallest neighbourhood).
// Detail (section 5): eq. 2, L_d = L TM(L_a) / L_a (DetailMode::ratio, the default), or eq. 4,
// L_d = TM(L_a) + TVI(TM(L_a)) / TVI(L_a) (L - L_a) (DetailMode::capacity: the detail keeps
// its size in visible steps; TVI = 1 / C', the piecewise-linear threshold curve:
// 0.0014, 0.4027 L, 0.4027, 0.0556 L on the four ranges of C). `simple`: no local
// adaptation, L_d = TM(L).
// Output: L_d / L_dmax, display-linear (detail above the display maximum clips when encoded,
// as on the paper's display; Luminance HDR instead divides by the largest L_d, so one bright
// pixel darkens its whole result). Colour by ratio^saturation.

#include <span>
#include <vector>

#include "hdrtone/image.hpp"
#include "hdrtone/tmo/color_params.hpp"

namespace hdrtone::tmo {

enum class AshikhminDetail { ratio, capacity };

struct Ashikhmin02Params {
    bool simple = false;  // global TM(L) only
    AshikhminDetail detail = AshikhminDetail::ratio;
    float threshold = 0.5f;  // local contrast threshold t (the paper's 0.5)
    int max_scale = 10;      // largest s in pixels (the paper's 10)
    // cd/m^2 per input unit: C, TVI and L_dmax are absolute. 179 is Radiance's luminous
    // efficacy (lm/W): an RGBE file holds radiance in W/(sr m^2), and 179 times it is luminance
    // in cd/m^2 (Luminance HDR's RGBE reader applies it too). Use 1 for input in cd/m^2.
    float luminance_scale = 179.0f;
    ColorParams color{};
};

// C(L) of eq. 3, and the threshold curve TVI(L) = 1 / C'(L) it integrates.
double ashikhmin02_capacity(double l);
double ashikhmin02_tvi(double l);

// The adaptation luminance L_a of every pixel of a luminance plane.
std::vector<float> ashikhmin02_adaptation(std::span<const float> lum, int width, int height,
                                          const Ashikhmin02Params& params);

// The luminance kernel: the plane from L to display luminance L_d / L_dmax, in place.
void ashikhmin02_luminance(std::span<float> lum, int width, int height,
                           const Ashikhmin02Params& params);

Image ashikhmin02(Image image, const Ashikhmin02Params& params = {});

}  // namespace hdrtone::tmo
