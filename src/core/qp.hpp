// SPDX-License-Identifier: MIT
#pragma once
// A small dense convex quadratic program solver (primal-dual interior point with Mehrotra's
// predictor-corrector), for problems of up to a few hundred variables:
//
//     minimise  1/2 x'Qx + q'x   subject to  Cx >= d
//
// Q must be symmetric positive semi-definite. Written for the tone-curve optimisation of
// Mantiuk 2008 (x >= 0, sum x <= range), but general: any dense inequality constraints.
// References: S. Mehrotra, "On the implementation of a primal-dual interior point method",
// SIAM J. Optim. 2(4), 1992; J. Nocedal, S. Wright, "Numerical Optimization", 2nd ed., §16.6.

#include <span>
#include <vector>

namespace hdrtone::qp {

struct Problem {
    int n = 0;              // number of variables
    std::vector<double> Q;  // n x n, row-major, symmetric
    std::vector<double> q;  // n
    std::vector<double> C;  // m x n, row-major; m = d.size()
    std::vector<double> d;  // m
    int constraint_count() const { return static_cast<int>(d.size()); }
};

struct Options {
    int max_iterations = 100;
    // Converged when the complementarity gap s'z/m and the residuals, relative to the size
    // of the data, are all below this.
    double tolerance = 1e-10;
};

struct Result {
    std::vector<double> x;            // the minimiser (the last iterate when not converged)
    std::vector<double> multipliers;  // z >= 0, one per constraint (Lagrange multipliers)
    int iterations = 0;
    bool converged = false;
};

// Solves the problem from the starting point `start` (size n; empty: the origin). The start need
// not be feasible. Deterministic: the same input gives the same bits.
Result solve(const Problem& problem, const Options& options = {},
             std::span<const double> start = {});

// The objective 1/2 x'Qx + q'x.
double objective(const Problem& problem, std::span<const double> x);

}  // namespace hdrtone::qp
