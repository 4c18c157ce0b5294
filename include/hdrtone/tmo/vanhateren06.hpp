// SPDX-License-Identifier: MIT
#pragma once
// van Hateren, "Encoding of High Dynamic Range Video with a Model of Human Cones", ACM TOG
// 25(4), 2006. operators.md section 2.14. The steady state of the cone model: the retinal
// illuminance I = L A_pupil (trolands, L in cd/m^2) sets the outer-segment signal x >= 0 as
// the positive root of a_C x^5 + x^4 = 1 / (C_beta + k_beta I); the response is
// 1 - x / x_max, x_max the root for I = 0. Colour: C = (C / L)^s response with s = 1/2.2 by
// default: the response is an encoded value, and the encoding of the linear ratio C / L times a
// display luminance is (C / L)^(1/gamma) times the encoded luminance (s = 1 oversaturates).
// Output: display-encoded. The response is the cone's compressive (nearly logarithmic over the
// adapted range) signal, which the paper shows as it is; an sRGB curve on top would compress a
// second time.

#include "hdrtone/image.hpp"
#include "hdrtone/tmo/color_params.hpp"

namespace hdrtone::tmo {

struct VanHateren06Params {
    float pupil_area = 10.0f;  // A_pupil, mm^2: scales the input to trolands
    // cd/m^2 per input unit. 179 is Radiance's luminous efficacy (lm/W): an RGBE file holds
    // radiance in W/(sr m^2), and 179 times it is luminance in cd/m^2. Use 1 for input in cd/m^2.
    float luminance_scale = 179.0f;
    ColorParams color{.saturation = 1.0f / 2.2f};
};

// The constants of the model (paper, section 3.2 and table 1).
inline constexpr double vanhateren06_k_beta = 1.6e-4;  // 1 / (td ms)
inline constexpr double vanhateren06_a_c = 9e-2;
inline constexpr double vanhateren06_c_beta = 2.8e-3;  // 1 / ms

// The root x of a_C x^5 + x^4 = 1 / (C_beta + k_beta I) for a retinal illuminance I >= 0 (td),
// to double precision (Newton from above; the polynomial is convex and increasing for x > 0).
double vanhateren06_outer_segment(double trolands);
// The response 1 - x(I) / x(0), in [0, 1).
double vanhateren06_response(double trolands);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image vanhateren06(Image image, const VanHateren06Params& params = {});

}  // namespace hdrtone::tmo
