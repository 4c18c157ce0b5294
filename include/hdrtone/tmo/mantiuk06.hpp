// SPDX-License-Identifier: MIT
#pragma once
// Mantiuk, Myszkowski & Seidel, "A Perceptual Framework for Contrast Processing of High Dynamic
// Range Images", ACM Transactions on Applied Perception 3(3), 2006. operators.md section 2.7.
//
// Log10 luminance -> gradients G of every level of a Gaussian (area-weighted 2x) pyramid ->
// transducer response R = T(G) (JNDs, computed from the paper's discrimination threshold) ->
// contrast mapping R' = factor R, or contrast equalisation R' = factor T_ref cdf(|R|) sign(R) ->
// G' = T^-1(R') -> the log luminance whose gradients on all levels best match G' in weighted
// least squares (weights 1 / (0.038737 max(0.001, |G'|)^0.537756), from the paper's threshold
// fit, times the level-0 area of the gradient's cell, so that every level weighs alike, as in
// pfstmo and Luminance HDR), solved by conjugate gradients with a multilevel (additive,
// BPX-like) preconditioner to the relative residual `tolerance`
// -> the 0.1-99.9 percentile range scaled to 2.3 decades (200:1), the 99.5th percentile at 0.
// Output: display-linear relative luminance; colour by ratio^s (s = 0.8 by default).

#include <span>
#include <vector>

#include "hdrtone/tmo/color_params.hpp"
#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Mantiuk06Params {
    float factor = 0.1f;  // contrast mapping factor (pfstmo's code default), or the equalisation factor
    bool contrast_equalization = false;
    // Contrasts are scaled by `detail` before the transducer and back after its inverse: above 1
    // the transducer sees larger contrasts (more compression of strong edges), 1 is the paper.
    float detail = 1.0f;
    float tolerance = 1e-3f;  // ||b - A x|| / ||b|| to stop the solver
    int max_iterations = 2000;  // a safety cap, not the stopping rule
    ColorParams color{.mode = ColorMode::ratio, .saturation = 0.8f};
};

struct Mantiuk06Report {
    int iterations = 0;
    double relative_residual = 0;
    bool converged = false;
    int levels = 0;
};

// The luminance kernel: maps the luminance plane in place to display luminance. `contrast`,
// when not null, receives the overall compression for every pixel: 2.3 decades over the
// input's 0.1-99.9 percentile range of log10 luminance.
Mantiuk06Report mantiuk06_luminance(std::span<float> lum, int width, int height, const Mantiuk06Params& params,
                                    std::vector<float>* contrast = nullptr);

// Takes the image by value: pass std::move(image) to tone-map it in place.
Image mantiuk06(Image image, const Mantiuk06Params& params = {});

}  // namespace hdrtone::tmo
