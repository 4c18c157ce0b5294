// SPDX-License-Identifier: MIT
#pragma once
// Separable Gaussian blur of a float plane with mirrored borders (half-sample symmetric:
// the pixel at x = -1 is the pixel at x = 0), O(N) per blur whatever sigma is.
//
// sigma >= recursive_sigma_min: the third-order recursive filter of I. T. Young and
// L. J. van Vliet, "Recursive implementation of the Gaussian filter", Signal Processing 44
// (1995) 139-151 (eqs. 9a/9b for the forward and backward passes, eq. 11b for q(sigma),
// eq. 8c for b0..b3), run on each line padded with its own mirror image so the borders see
// mirrored data. Smaller sigma: a direct convolution with the sampled, normalised Gaussian
// truncated at 4 sigma (the recursive filter's q(sigma) fit is poor there, and the kernel is
// only a few taps).

#include <span>
#include <vector>

namespace hdrtone {

inline constexpr double recursive_sigma_min = 2.0;

// The blurred copy of a width x height row-major plane. sigma in pixels; sigma <= 0 copies.
std::vector<float> gaussian_blur(std::span<const float> plane, int width, int height, double sigma);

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
