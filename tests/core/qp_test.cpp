// SPDX-License-Identifier: MIT
// The interior-point QP solver on problems whose solutions are known in closed form or by
// enumerating every active set.

#include "core/qp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace hdrtone::qp {
namespace {

// x >= 0 (identity rows) and sum(x) <= range (one row of -1): the Mantiuk08 constraints.
void add_curve_constraints(Problem& p, double range) {
    const int n = p.n;
    p.C.assign(static_cast<std::size_t>(n + 1) * n, 0.0);
    p.d.assign(n + 1, 0.0);
    for (int i = 0; i < n; ++i) p.C[static_cast<std::size_t>(i) * n + i] = 1;
    for (int j = 0; j < n; ++j) p.C[static_cast<std::size_t>(n) * n + j] = -1;
    p.d[n] = -range;
}

// min sum (x_i - t_i)^2: Q = 2I, q = -2t.
Problem distance_problem(const std::vector<double>& t) {
    Problem p;
    p.n = static_cast<int>(t.size());
    p.Q.assign(t.size() * t.size(), 0.0);
    p.q.resize(t.size());
    for (int i = 0; i < p.n; ++i) {
        p.Q[static_cast<std::size_t>(i) * p.n + i] = 2;
        p.q[i] = -2 * t[i];
    }
    return p;
}

TEST(Qp, UnconstrainedMinimumInsideTheFeasibleSet) {
    Problem p = distance_problem({1, 2});
    add_curve_constraints(p, 10);
    Result r = solve(p);
    ASSERT_TRUE(r.converged);
    EXPECT_NEAR(r.x[0], 1, 1e-8);
    EXPECT_NEAR(r.x[1], 2, 1e-8);
    for (double z : r.multipliers) EXPECT_NEAR(z, 0, 1e-8);  // nothing active
}

TEST(Qp, LowerBoundBecomesActive) {
    Problem p = distance_problem({-1, 2});
    add_curve_constraints(p, 10);
    Result r = solve(p);
    ASSERT_TRUE(r.converged);
    EXPECT_NEAR(r.x[0], 0, 1e-8);
    EXPECT_NEAR(r.x[1], 2, 1e-8);
    EXPECT_NEAR(r.multipliers[0], 2, 1e-6);  // gradient 2(x - t) = 2 at x = 0
}

TEST(Qp, SumConstraintSharesTheRangeEqually) {
    Problem p = distance_problem({1, 1, 1, 1});
    add_curve_constraints(p, 1);
    Result r = solve(p);
    ASSERT_TRUE(r.converged);
    for (double x : r.x) EXPECT_NEAR(x, 0.25, 1e-8);
    EXPECT_NEAR(r.multipliers[4], 1.5, 1e-6);  // 2(0.25 - 1) + z = 0
}

// Projection onto {x >= 0, sum x <= D} of 160 targets: x_i = max(t_i - lambda, 0), with lambda
// found by bisection (water filling). The size of the largest Mantiuk08 problem. 1e-6: an
// interior point leaves O(sqrt(gap)) on variables that are only just active.
TEST(Qp, WaterFillingWith160Variables) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.2, 0.5);
    std::vector<double> t(160);
    for (double& v : t) v = u(rng);
    const double range = 5;
    double lo = 0, hi = 1;
    for (int it = 0; it < 200; ++it) {
        const double lambda = 0.5 * (lo + hi);
        double sum = 0;
        for (double v : t) sum += std::max(v - lambda, 0.0);
        (sum > range ? lo : hi) = lambda;
    }
    const double lambda = 0.5 * (lo + hi);
    Problem p = distance_problem(t);
    add_curve_constraints(p, range);
    Result r = solve(p);
    ASSERT_TRUE(r.converged);
    for (int i = 0; i < 160; ++i)
        EXPECT_NEAR(r.x[i], std::max(t[i] - lambda, 0.0), 1e-6) << "i = " << i;
}

// Solves min 1/2 x'Qx + q'x with the rows of `active` as equalities (KKT system by Gaussian
// elimination); returns false when singular.
bool solve_equality(const Problem& p, const std::vector<int>& active, std::vector<double>& x,
                    std::vector<double>& lambda) {
    const int n = p.n, a = static_cast<int>(active.size()), size = n + a;
    std::vector<double> m(static_cast<std::size_t>(size) * (size + 1), 0.0);
    auto at = [&](int i, int j) -> double& {
        return m[static_cast<std::size_t>(i) * (size + 1) + j];
    };
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) at(i, j) = p.Q[static_cast<std::size_t>(i) * n + j];
        at(i, size) = -p.q[i];
    }
    for (int k = 0; k < a; ++k) {
        for (int j = 0; j < n; ++j) {
            at(n + k, j) = p.C[static_cast<std::size_t>(active[k]) * n + j];
            at(j, n + k) = -p.C[static_cast<std::size_t>(active[k]) * n + j];
        }
        at(n + k, size) = p.d[active[k]];
    }
    for (int col = 0; col < size; ++col) {
        int pivot = col;
        for (int i = col + 1; i < size; ++i)
            if (std::abs(at(i, col)) > std::abs(at(pivot, col))) pivot = i;
        if (std::abs(at(pivot, col)) < 1e-12) return false;
        for (int j = 0; j <= size; ++j) std::swap(at(col, j), at(pivot, j));
        for (int i = 0; i < size; ++i) {
            if (i == col) continue;
            const double f = at(i, col) / at(col, col);
            for (int j = col; j <= size; ++j) at(i, j) -= f * at(col, j);
        }
    }
    x.resize(n);
    lambda.resize(a);
    for (int i = 0; i < n; ++i) x[i] = at(i, size) / at(i, i);
    for (int k = 0; k < a; ++k) lambda[k] = at(n + k, size) / at(n + k, n + k);
    return true;
}

// Random strictly convex problems with random dense constraints: the interior point solution
// must equal the best feasible KKT point over all 2^m active sets.
TEST(Qp, MatchesActiveSetEnumerationOnRandomProblems) {
    std::mt19937 rng(42);
    std::normal_distribution<double> g(0, 1);
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 4, m = 5;
        Problem p;
        p.n = n;
        std::vector<double> b(n * n);
        for (double& v : b) v = g(rng);
        p.Q.assign(n * n, 0.0);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                for (int k = 0; k < n; ++k) p.Q[i * n + j] += b[k * n + i] * b[k * n + j];
                if (i == j) p.Q[i * n + j] += 0.1;
            }
        p.q.resize(n);
        for (double& v : p.q) v = 3 * g(rng);
        p.C.resize(m * n);
        for (double& v : p.C) v = g(rng);
        p.d.resize(m);
        for (double& v : p.d) v = -std::abs(g(rng));  // the origin is feasible

        double best = std::numeric_limits<double>::infinity();
        std::vector<double> best_x;
        for (int mask = 0; mask < (1 << m); ++mask) {
            std::vector<int> active;
            for (int i = 0; i < m; ++i)
                if (mask & (1 << i)) active.push_back(i);
            if (static_cast<int>(active.size()) > n) continue;
            std::vector<double> x, lambda;
            if (!solve_equality(p, active, x, lambda)) continue;
            bool ok =
                std::all_of(lambda.begin(), lambda.end(), [](double l) { return l >= -1e-9; });
            for (int i = 0; i < m && ok; ++i) {
                double cx = 0;
                for (int j = 0; j < n; ++j) cx += p.C[i * n + j] * x[j];
                ok = cx >= p.d[i] - 1e-9;
            }
            if (ok && objective(p, x) < best) {
                best = objective(p, x);
                best_x = x;
            }
        }
        ASSERT_FALSE(best_x.empty());
        Result r = solve(p);
        ASSERT_TRUE(r.converged) << "trial " << trial;
        for (int j = 0; j < n; ++j)
            EXPECT_NEAR(r.x[j], best_x[j], 1e-6) << "trial " << trial << " x" << j;
    }
}

TEST(Qp, InfeasibleProblemIsNotReportedAsConverged) {
    Problem p = distance_problem({0.5});
    p.C = {1, -1};
    p.d = {1, 0};  // x >= 1 and x <= 0
    Result r = solve(p);
    EXPECT_FALSE(r.converged);
}

TEST(Qp, StartingPointDoesNotChangeTheSolution) {
    Problem p = distance_problem({0.3, -0.2, 0.9, 0.4});
    add_curve_constraints(p, 1);
    Result a = solve(p);
    std::vector<double> start{5, 5, 5, 5};  // infeasible start
    Result b = solve(p, {}, start);
    ASSERT_TRUE(a.converged);
    ASSERT_TRUE(b.converged);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(a.x[j], b.x[j], 1e-8);
    EXPECT_NEAR(a.x[0] + a.x[2] + a.x[3], 1, 1e-8);
    EXPECT_NEAR(a.x[1], 0, 1e-8);
}

TEST(Qp, RejectsInconsistentSizes) {
    Problem p = distance_problem({1, 2});
    p.q.pop_back();
    EXPECT_THROW(solve(p), std::invalid_argument);
}

}  // namespace
}  // namespace hdrtone::qp
