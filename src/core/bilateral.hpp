// SPDX-License-Identifier: MIT
#pragma once
// Bilateral filter of a float plane (Tomasi & Manduchi 1998):
//
//   out(p) = sum_q g_s(|p - q|) g_r(v(p) - v(q)) v(q) / sum_q g_s(|p - q|) g_r(v(p) - v(q))
//
// with g_s(d) = exp(-d^2 / (2 sigma_s^2)) (d in pixels) and g_r(t) = exp(-t^2 / (2 sigma_r^2))
// (t in the plane's units). Note the factor 2: Durand & Dorsey's and pfstmo's range kernel is
// exp(-t^2 / sigma^2), i.e. their sigma is sqrt(2) times ours. Pixels outside the image do not
// exist (the sums run over the image only; no mirroring), and non-finite values are ignored
// as neighbours and passed through unchanged.
//
// bilateral_exact: the sums above by brute force over a window of radius ceil(4 sigma_s)
// (the spatial weight beyond it is below 3.4e-4). O(N sigma_s^2): for tests and small planes.
//
// bilateral_grid: the bilateral grid of Chen, Paris & Durand, "Real-time Edge-Aware Image
// Processing with the Bilateral Grid", SIGGRAPH 2007. The plane is splatted (trilinear hat
// weights) into a 3-D grid of (x / cell_s, y / cell_s, v / cell_r) cells holding (sum w v,
// sum w), with cell_s = sigma_s / 2 pixels and cell_r = sigma_r / 2; the grid is blurred with
// a separable 3-D Gaussian (zero outside the grid), and sliced back with trilinear
// interpolation of both sums, then divided. Splat, grid and slice are in float (the blur
// sums in double); the float rounding is far below the grid's own error (the bound below). The splat and slice hats each add a cell^2 / 6
// variance on every axis, so the grid blur uses sigma^2 - cell^2 / 3: the effective kernel is
// the Gaussian's second moment, and its shape is a Gaussian convolved with two hats.
// Cost O(N) + O(grid cells); the grid holds about N / cell_s^2 * (range / cell_r) cells, and
// cell_s is enlarged when that would exceed max(8 N, 4 Mi) cells (small sigma_s on a big,
// wide-range plane; accuracy then drops: the bound below holds only when it is not enlarged).
// Accuracy measured in tests/core/bilateral_test.cpp against bilateral_exact (the bound is
// stated there). Results are bit-identical for every thread count.

#include <span>
#include <vector>

namespace hdrtone {

struct BilateralParams {
    double sigma_spatial = 8.0;  // sigma_s, pixels (> 0)
    double sigma_range = 0.4;    // sigma_r, units of the plane's values (> 0)
};

std::vector<float> bilateral_exact(std::span<const float> plane, int width, int height,
                                   const BilateralParams& params);

std::vector<float> bilateral_grid(std::span<const float> plane, int width, int height,
                                  const BilateralParams& params);
// The same into `out` (plane.size() values, every one written; not overlapping `plane`): the
// caller chooses the memory (a plane it already has, or one on huge pages).
void bilateral_grid(std::span<const float> plane, int width, int height, const BilateralParams& params,
                    std::span<float> out);

}  // namespace hdrtone
