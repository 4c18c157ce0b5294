// SPDX-License-Identifier: MIT
#pragma once
// Fattal, Lischinski, Werman, "Gradient Domain High Dynamic Range Compression", ACM TOG 21(3)
// (SIGGRAPH 2002), with pfstmo's noise floor and percentile normalisation (operators.md 2.6).
//
// H = ln(100 (Y - Ymin) / (Ymax - Ymin) + 1e-4); a Gaussian pyramid of H down to a smaller side
// of 8 pixels; per level k the central-difference gradient magnitude g_k (per level-0 pixel:
// divided by 2^(k+1)) and its mean m_k give phi_k = ((g_k + noise) / (alpha m_k))^(beta - 1)
// (phi = 1 where g_k < 1e-4); the attenuation Phi is the product of phi_k over the levels
// k >= detail level, propagated from coarse to fine by pixel replication and a [1 2 1] blur
// (eq. 7). The attenuated forward-difference field G = grad(H) (Phi(x) + Phi(x + 1)) / 2 is
// integrated exactly: lap(U) = div(G) with Neumann borders, by DCT-II (core/poisson.hpp),
// which is the same discretisation as the field (pfstmo's DCT-I grid is half a pixel off it).
// L = exp(gamma (U - max U)) - 1e-4, normalised so that the black_point and (100 -
// white_point) percentiles map to 0 and 1 (with a floor at 1e-4); colour by ratio^s.
//
// Image size: the pyramid depth follows the image, so pfstmo's result changes with the size
// (a half-size preview has one attenuated level fewer). With reference_size > 0 the detail level
// and the noise floor are given for an image whose smaller side is reference_size pixels: an
// image 2^j times larger (j = floor(log2(side / reference_size))) skips j more fine levels and
// measures gradients per 2^j pixels, so a 2x-downscaled image gets the attenuation of the
// full-size one, level for level. Images whose smaller side is in [reference_size,
// 2 reference_size) get pfstmo's levels exactly; reference_size = 0 gives pfstmo's rule always.
// Output: display-linear (the pipeline encodes it).

#include <span>
#include <vector>

#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Fattal02Params {
    float alpha = 1.0f;         // gradient threshold, as a multiple of each level's mean gradient
    float beta = 0.9f;          // attenuation exponent: < 1 compresses, 1 keeps the gradients
    float gamma = 0.8f;         // power on the integrated luminance (pfstmo's DCT-solver default)
    float noise = 0.002f;       // gradient noise floor (ln units per pixel), pfstmo's default
    int detail_level = 3;       // the finest attenuated pyramid level
    float white_point = 0.5f;   // percent of pixels at or above 1
    float black_point = 0.1f;   // percent of pixels at or below 0
    int reference_size = 1024;  // smaller side the detail level refers to; 0: the image itself
    ColorParams color{.saturation = 0.8f};
};

// The luminance kernel: maps a luminance plane to display luminance in place. `contrast`, when
// not null, receives gamma Phi, the local log-log slope of the mapping (for ColorMode::mantiuk09).
void fattal02_luminance(std::span<float> lum, int width, int height, const Fattal02Params& params,
                        std::vector<float>* contrast = nullptr);

Image fattal02(Image image, const Fattal02Params& params = {});

}  // namespace hdrtone::tmo
