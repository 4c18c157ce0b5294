// SPDX-License-Identifier: MIT
#pragma once
// Internal steps of ferradans11, for the tests.

#include <array>
#include <span>

#include "core/plane.hpp"

namespace hdrtone::tmo {

// s(t) = sum over odd a of ferradans11_poly[a / 2] t^a: the slope-10 arctan fit of the paper's
// code (coefficients of t, t^3, t^5, t^7).
inline constexpr std::array<double, 4> ferradans11_poly{3.7891, -11.013, 15.836, -7.7456};

// Stage 1 on one channel plane (channel 0, 1, 2 = R, G, B): values in [0, 1].
void ferradans11_adaptation(std::span<float> channel, int channel_index, float rho);

// R(u)(x) = sum_y w(x - y) s(u(x) - u(y)) with mirrored borders, w the normalised Gaussian of
// standard deviation sigma (pixels). Evaluated by the polynomial expansion and DCT convolutions
// (on a coarse grid for wide kernels).
Plane ferradans11_contrast(std::span<const float> u, int width, int height, double sigma);

// The coarse-grid factor used for a kernel of standard deviation sigma.
int ferradans11_factor(double sigma, int width, int height);

}  // namespace hdrtone::tmo
