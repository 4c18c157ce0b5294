// SPDX-License-Identifier: MIT
#pragma once
// Internal: the Poisson equation lap(u) = f on a width x height grid with Neumann (zero-flux)
// boundaries, solved exactly by the DCT-II.
//
// The discrete operator is the 5-point Laplacian whose missing neighbours outside the grid are
// the pixel itself (a mirror half a pixel beyond the border, so the flux across the border is
// 0): lap(u)(x, y) = sum over the in-grid 4-neighbours n of (u(n) - u(x, y)). It is exactly the
// divergence (backward differences) of forward-difference gradients that are 0 across the
// border. Its eigenvectors are the DCT-II basis cos(pi k (2x + 1) / 2W) cos(pi l (2y + 1) / 2H),
// eigenvalues -4 sin^2(pi k / 2W) - 4 sin^2(pi l / 2H), so the solve is DCT-II, a division, and
// the inverse DCT-II. The operator is singular (constants): f is made compatible by removing
// its mean (the DC coefficient), and the solution returned has mean 0.

#include <span>
#include <vector>

namespace hdrtone {

// Replaces f (row-major, width x height) by the zero-mean solution u of lap(u) = f - mean(f).
// T = float or double; the transforms run in T.
template <typename T>
void solve_poisson_neumann(std::span<T> f, int width, int height);

// lap(u) as defined above, in double.
std::vector<double> neumann_laplacian(std::span<const float> u, int width, int height);
// The relative residual ||lap(u) - (f - mean f)||_2 / ||f - mean f||_2 (0 when f is constant
// and lap(u) = 0), in double.
double poisson_residual(std::span<const float> u, std::span<const float> f, int width, int height);

}  // namespace hdrtone
