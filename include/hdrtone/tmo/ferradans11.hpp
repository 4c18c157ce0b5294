// SPDX-License-Identifier: MIT
#pragma once
// Ferradans, Bertalmio, Provenzi, Caselles, "An Analysis of Visual Adaptation and Contrast
// Perception for Tone Mapping", IEEE TPAMI 33(10), 2011 (operators.md section 2.10).
//
// Per RGB channel. Stage 1, visual adaptation: mu = sqrt(mean * median) of the channel (+1e-6),
// moved by rho: mu <- mu 10^z, z = -0.37 (log10 mu + 4 - rho) + 1.9; then a Weber-Fechner
// segment K log10(I + mu / 10^1.2) + c up to I_r = 100 mu (K = 100 / 1.85 for R and G,
// 100 / 8.7 for B; c makes it continuous) and Naka-Rushton I^n / (I^n + mu^n), n = 0.74, above;
// normalised to [0, 1].
// Stage 2, contrast enhancement (the ACE-like variational model): gradient descent on
//   u_t = u0 - u + alpha (mean(u0) - u) + R(u) / 2,
//   R(u)(x) = sum_y w(x - y) s(u(x) - u(y)),
// w a normalised Gaussian of standard deviation min(W, H) / inv_alpha, s the slope-10 arctan
// approximated by an odd degree-7 polynomial. With s a polynomial, R is a sum of terms
// u(x)^a (w * u^b)(x), so each iteration needs the 7 convolutions w * u^b, b = 1..7. Semi-implicit
// step u <- (u + dt (u0 + R / 2 + alpha mean(u0))) / (1 + dt (1 + alpha)), dt = 0.2,
// alpha = 255 / 253, clamped to [0, 1]; stop when the summed per-channel mean |change| is below
// dt / 20 (pfstmo's criterion) or after max_iterations. Each channel is finally normalised to
// [0, 1].
//
// Differences from pfstmo, on purpose: the convolution has mirrored borders (pfstmo's FFT wraps
// the image around, so the top rows weigh on the bottom ones), computed as DCT-II, multiply, and
// inverse DCT-II (core/fft.hpp); for a wide kernel (sigma >= 32 pixels) the powers u^b are
// box-averaged over f x f blocks (f = floor(sigma / 16), the kernel >= 16 coarse pixels wide),
// convolved on that grid and the coefficients of R's polynomial interpolated back bilinearly.
// Measured against the direct sum on noisy test planes: |R error| <= 0.5 % of max |R|, which
// moves the fixed point by about 1e-3 in display value (a quarter of an 8-bit step).
// Output: the stage-2 result is a display value (gamma-encoded, as in the paper); it is returned
// decoded with the sRGB EOTF, i.e. display-linear, so that --encode srgb writes exactly it.

#include "hdrtone/image.hpp"

namespace hdrtone::tmo {

struct Ferradans11Params {
    float rho = -2.0f;  // adaptation shift; larger is darker
    float inv_alpha =
        5.0f;  // kernel standard deviation = min(W, H) / inv_alpha; larger: more local
    int max_iterations = 50;  // cap on the stage-2 iterations
};

Image ferradans11(Image image, const Ferradans11Params& params = {});

}  // namespace hdrtone::tmo
