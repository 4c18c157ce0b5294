// SPDX-License-Identifier: MIT
// The DCT Poisson solver: the residual of the discrete Neumann equation on its output, in float
// and double and for awkward sizes; agreement with a plain conjugate-gradient solve (tests/support); the
// compatibility (mean removal) and thread-count independence.

#include "core/poisson.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

std::vector<float> random_plane(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0, 1);
    std::vector<float> f(static_cast<std::size_t>(w) * h);
    for (auto& v : f) v = n(rng);
    return f;
}

TEST(Poisson, FloatResidualIsSmallForManySizes) {
    for (auto [w, h] : {std::pair{1, 1},
                        {1, 7},
                        {9, 1},
                        {2, 2},
                        {17, 13},
                        {64, 64},
                        {127, 61},
                        {300, 211},
                        {1021, 97}}) {
        const auto f = random_plane(w, h, 31u * w + h);
        auto u = f;
        solve_poisson_neumann<float>(u, w, h);
        double mean = 0;
        for (float v : u) mean += v;
        EXPECT_NEAR(mean / u.size(), 0.0, 1e-4) << w << "x" << h;
        if (w * h > 1) {
            EXPECT_LE(poisson_residual(u, f, w, h), 1e-4) << w << "x" << h;
        }
    }
}

TEST(Poisson, DoubleResidualIsAtRoundOff) {
    const int w = 97, h = 64;
    const auto f = random_plane(w, h, 1);
    std::vector<double> u(f.begin(), f.end());
    solve_poisson_neumann<double>(u, w, h);
    std::vector<float> uf(u.begin(), u.end());
    // uf is rounded to float: its residual is float round-off of u, not the solver's.
    EXPECT_LE(poisson_residual(uf, f, w, h), 1e-5);
    // In double, directly.
    double num = 0, den = 0, mean = 0;
    for (float v : f) mean += v;
    mean /= f.size();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            double s = 0;
            if (x > 0) s += u[i - 1] - u[i];
            if (x + 1 < w) s += u[i + 1] - u[i];
            if (y > 0) s += u[i - w] - u[i];
            if (y + 1 < h) s += u[i + w] - u[i];
            num += (s - (f[i] - mean)) * (s - (f[i] - mean));
            den += (f[i] - mean) * (f[i] - mean);
        }
    EXPECT_LE(std::sqrt(num / den), 1e-11);
}

// Conjugate gradients on -lap(u) = -(f - mean f) in the zero-mean subspace.
std::vector<double> cg_solve(const std::vector<float>& f, int w, int h) {
    double mean = 0;
    for (float v : f) mean += v;
    mean /= static_cast<double>(f.size());
    std::vector<double> rhs(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) rhs[i] = f[i] - mean;
    return test::neumann_poisson_cg(rhs, w, h, 1e-28, 20000);
}

TEST(Poisson, AgreesWithConjugateGradients) {
    const int w = 23, h = 31;
    const auto f = random_plane(w, h, 77);
    const auto ref = cg_solve(f, w, h);
    auto u = f;
    solve_poisson_neumann<float>(u, w, h);
    double scale = 0;
    for (double v : ref) scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < u.size(); ++i)
        ASSERT_NEAR(u[i], ref[i], 1e-5 * scale) << "at " << i;
}

TEST(Poisson, IncompatibleRightHandSideIsProjected) {
    // f = 1 everywhere has no Neumann solution; after removing the mean it is 0, so u = 0.
    std::vector<float> f(40 * 30, 1.0f);
    solve_poisson_neumann<float>(f, 40, 30);
    for (float v : f) ASSERT_NEAR(v, 0.0f, 1e-6f);
}

TEST(Poisson, KnownSolution) {
    // u = cos(pi (2x + 1) / 2W) is an eigenvector: lap(u) = -4 sin^2(pi / 2W) u.
    const int w = 50, h = 20;
    std::vector<float> f(w * h), u_true(w * h);
    const double lambda = -4 * std::pow(std::sin(M_PI / (2.0 * w)), 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            u_true[y * w + x] = static_cast<float>(std::cos(M_PI * (2 * x + 1) / (2.0 * w)));
            f[y * w + x] = static_cast<float>(lambda * u_true[y * w + x]);
        }
    solve_poisson_neumann<float>(f, w, h);
    for (int i = 0; i < w * h; ++i) ASSERT_NEAR(f[i], u_true[i], 2e-4) << i;
}

TEST(Poisson, IdenticalAtOneAndFourThreads) {
    const int w = 301, h = 160;
    const auto f = random_plane(w, h, 5);
    auto a = f, b = f;
    set_thread_limit(1);
    solve_poisson_neumann<float>(a, w, h);
    set_thread_limit(4);
    solve_poisson_neumann<float>(b, w, h);
    set_thread_limit(0);
    EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace hdrtone
