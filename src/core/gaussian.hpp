// SPDX-License-Identifier: MIT
#pragma once
// Separable Gaussian blur of a float plane with mirrored borders (half-sample symmetric:
// the pixel at x = -1 is the pixel at x = 0), O(N) per blur whatever sigma is.
//
// sigma >= recursive_sigma_min: the fourth-order recursive filter of R. Deriche, "Recursively
// implementing the Gaussian and its derivatives", INRIA RR-1893 (1993) / ICIP 1992: the
// Gaussian fitted as two damped cosines and sines (a0, a1, b0, b1, w0, w1, c0, c1), whose
// causal and anticausal halves are summed and normalised to unit gain. It runs in float as
// two complex one-pole recursions per direction (the fit's poles; see gaussian.cpp for why not
// Deriche's direct form), over 6 sigma of mirrored samples beyond each end of a line, so the
// borders see mirrored data. Within 1e-6 of the peak of the double direct form up to sigma
// 64. (We first tried Young and van Vliet 1995's third-order filter; measured here its
// impulse response is 3-5 % of the peak off and its sigma about 10 % too large, so it was
// replaced.) Smaller sigma: a direct convolution with the sampled, normalised Gaussian
// truncated at 4 sigma (the recursive fit degrades there, and the kernel is only a few taps).
// Both passes run many rows or columns at once in SIMD lanes; results are bit-identical for
// every thread count.

#include <span>
#include <vector>

#include "core/plane.hpp"

namespace hdrtone {

inline constexpr double recursive_sigma_min = 2.0;

// The blurred copy of a width x height row-major plane. sigma in pixels; sigma <= 0 copies.
std::vector<float> gaussian_blur(std::span<const float> plane, int width, int height, double sigma);
// The same into `out`, with `scratch` as working space: both are resized to the plane and can
// be reused from call to call (fresh memory costs a page fault per 4 KiB); nothing else of
// the plane's size is allocated.
void gaussian_blur(std::span<const float> plane, int width, int height, double sigma, Plane& out,
                   Plane& scratch);
// The same into spans of the plane's size that the caller allocated (scratch is not used
// when sigma <= 0).
void gaussian_blur(std::span<const float> plane, int width, int height, double sigma,
                   std::span<float> out, std::span<float> scratch);

// One line (for tests): the same filter along a single row.
std::vector<float> gaussian_blur_line(std::span<const float> line, double sigma);

// Index of the mirrored sample for any integer i, for a line of n samples (n >= 1).
inline int mirror_index(long i, int n) {
    const long period = 2L * n;
    long m = i % period;
    if (m < 0) m += period;
    return static_cast<int>(m < n ? m : period - 1 - m);
}

}  // namespace hdrtone
