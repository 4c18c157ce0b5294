// SPDX-License-Identifier: MIT
#pragma once
// Internal: conjugate gradient preconditioned by a multigrid V-cycle, for symmetric positive
// definite 5-point systems on a width x height grid (edge-aware interpolation, screened
// Poisson problems):
//
//   (A x)_p = (data_p + sum_q c_pq) x_p - sum_q c_pq x_q,   q the 4-neighbours of p,
//
// with data_p > 0 and couplings c_pq = c_qp >= 0, stored once per edge: east[p] couples p and
// its right neighbour (0 in the last column), south[p] p and the pixel below (0 in the last
// row). A is symmetric and strictly diagonally dominant, hence positive definite; its diagonal
// is recomputed from the couplings where needed instead of stored.
//
// The preconditioner is one V-cycle: red-black Gauss-Seidel (two sweeps of red then black
// before the coarse correction, black then red after it, so that the cycle is a symmetric
// operator, as CG needs), coarse grids by aggregating 2x2 blocks (again 5-point systems: data
// summed over the block, couplings over the edges crossing between two blocks, scaled by 0.7: see
// grid_pcg.cpp), piecewise-constant prolongation and its transpose as restriction, down to a few
// pixels. The vectors (x, b and the working planes) are double, the system float (grid_pcg.cpp says
// why). Inner products are summed per row chunk, chunks in order, so the iterates are
// bit-identical for every thread count.

#include <span>
#include <vector>

#include "core/plane.hpp"

namespace hdrtone {

struct GridSystem {
    int width = 0;
    int height = 0;
    Plane data;  // data_p > 0; when empty, every data_p is data_value
    float data_value = 1.0f;
    Plane east;   // c between p and p + 1
    Plane south;  // c between p and p + width
};

struct PcgResult {
    int iterations = 0;
    double relative_residual = 0;  // ||b - A x||_2 / ||b||_2 at the end (0 when b = 0)
    bool converged = false;
};

// y = A x.
void grid_multiply(const GridSystem& a, std::span<const double> x, std::span<double> y);

// ||b - A x||_2 / ||b||_2, in double (1 when b = 0 and x != 0, 0 when both are 0).
double grid_relative_residual(const GridSystem& a, std::span<const double> b,
                              std::span<const double> x);

// Solves A x = b starting from the x given, until ||b - A x|| <= tolerance ||b|| or
// max_iterations. The recursive residual decides when to stop, and the true one is then
// computed from b: when float rounding has let the two drift apart, the iteration restarts
// from the true residual. Working memory: three double planes and the coarse grids (about
// 3 float and 3 double planes at a quarter of the size, and so on).
PcgResult grid_pcg(const GridSystem& a, std::span<const double> b, std::span<double> x,
                   double tolerance, int max_iterations);

}  // namespace hdrtone
