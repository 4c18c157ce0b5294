// SPDX-License-Identifier: MIT
// The multigrid-preconditioned CG of core/grid_pcg.hpp against a dense Cholesky solve of the
// same matrix, built here entry by entry from the definition (data + couplings on the diagonal,
// -c off it), on small grids of odd and even sizes with couplings spread over 8 decades; the
// residual it reports against one recomputed from the dense matrix; bit-identical iterates at
// 1 and 4 threads.

#include "core/grid_pcg.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "support/dense_reference.hpp"

namespace hdrtone {
namespace {

GridSystem random_system(int w, int h, double decades, unsigned seed, bool data_plane) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    GridSystem a;
    a.width = w;
    a.height = h;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    a.east.resize(n);
    a.south.resize(n);
    if (data_plane) a.data.resize(n);
    a.data_value = 0.07f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t k = static_cast<std::size_t>(y) * w + x;
            a.east[k] = x + 1 < w ? static_cast<float>(std::pow(10.0, decades * u(rng) - 1)) : 0.0f;
            a.south[k] =
                y + 1 < h ? static_cast<float>(std::pow(10.0, decades * u(rng) - 1)) : 0.0f;
            if (data_plane) a.data[k] = static_cast<float>(0.01 + u(rng));
        }
    return a;
}

// The matrix of the definition, dense, row-major n x n.
std::vector<double> dense_matrix(const GridSystem& a) {
    const int w = a.width, h = a.height;
    const std::size_t n = static_cast<std::size_t>(w) * h;
    std::vector<double> m(n * n, 0.0);
    auto couple = [&](std::size_t p, std::size_t q, double c) {
        m[p * n + p] += c;
        m[q * n + q] += c;
        m[p * n + q] -= c;
        m[q * n + p] -= c;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t k = static_cast<std::size_t>(y) * w + x;
            m[k * n + k] += a.data.empty() ? a.data_value : a.data[k];
            if (x + 1 < w) couple(k, k + 1, a.east[k]);
            if (y + 1 < h) couple(k, k + w, a.south[k]);
        }
    return m;
}

double dense_relative_residual(const std::vector<double>& m, const std::vector<double>& b,
                               const std::vector<double>& x) {
    const std::size_t n = b.size();
    double rr = 0, bb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        double s = b[i];
        for (std::size_t j = 0; j < n; ++j) s -= m[i * n + j] * x[j];
        rr += s * s;
        bb += b[i] * b[i];
    }
    return std::sqrt(rr / bb);
}

struct Case {
    int w, h;
    double decades;
    bool data_plane;
};

TEST(GridPcg, AgreesWithDenseCholesky) {
    const Case cases[] = {{1, 1, 2, false},   {1, 17, 4, false},  {23, 1, 4, true},
                          {16, 16, 0, false}, {33, 20, 4, false}, {31, 29, 8, true},
                          {40, 25, 8, false}};
    unsigned seed = 1;
    for (const Case& c : cases) {
        const GridSystem a = random_system(c.w, c.h, c.decades, seed++, c.data_plane);
        const std::size_t n = static_cast<std::size_t>(c.w) * c.h;
        std::mt19937 rng(seed++);
        std::uniform_real_distribution<double> u(-1, 1);
        std::vector<double> b(n), x(n, 0.0);
        for (double& v : b) v = u(rng);
        const double tolerance = 1e-8;
        const PcgResult r = grid_pcg(a, b, x, tolerance, 2000);
        const std::vector<double> m = dense_matrix(a);
        bool definite = false;
        const std::vector<double> ref = test::cholesky_solve(m, b, &definite);
        EXPECT_TRUE(definite) << c.w << "x" << c.h;
        EXPECT_TRUE(r.converged) << c.w << "x" << c.h;
        EXPECT_LE(r.relative_residual, tolerance);
        const double dense_res = dense_relative_residual(m, b, x);
        EXPECT_LE(dense_res, 1.02 * tolerance)
            << c.w << "x" << c.h << " reported " << r.relative_residual;
        EXPECT_NEAR(grid_relative_residual(a, b, x), dense_res, 0.02 * dense_res + 1e-11);
        double err = 0, scale = 0;
        for (std::size_t k = 0; k < n; ++k) {
            err = std::max(err, std::abs(x[k] - ref[k]));
            scale = std::max(scale, std::abs(ref[k]));
        }
        // ||x - x*|| <= cond(A) * residual.
        EXPECT_LE(err, 1e-5 * scale)
            << c.w << "x" << c.h << " after " << r.iterations << " iterations";
    }
}

TEST(GridPcg, MultiplyMatchesTheDefinition) {
    const GridSystem a = random_system(13, 9, 3, 7, true);
    const std::size_t n = 13 * 9;
    std::vector<double> x(n), y(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = std::sin(0.7 * static_cast<double>(k));
    grid_multiply(a, x, y);
    const std::vector<double> m = dense_matrix(a);
    for (std::size_t i = 0; i < n; ++i) {
        double s = 0;
        for (std::size_t j = 0; j < n; ++j) s += m[i * n + j] * x[j];
        EXPECT_NEAR(y[i], s, 1e-9 * (1 + std::abs(s))) << i;
    }
}

TEST(GridPcg, ConvergesOnLargeStiffSystems) {
    // The Lischinski kind, harsher: data 0.07, every coupling drawn independently over 5
    // decades (0.4 .. 4e4), so neighbouring edges differ by orders of magnitude.
    GridSystem a = random_system(300, 200, 5, 11, false);
    for (float& c : a.east) c *= 4.0f;
    for (float& c : a.south) c *= 4.0f;
    const std::size_t n = 300 * 200;
    std::vector<double> b(n), x(n, 0.0);
    for (std::size_t k = 0; k < n; ++k) b[k] = 0.07 * ((k / 300) % 50 < 25 ? -2.0 : 1.0);
    const PcgResult r = grid_pcg(a, b, x, 1e-4, 400);
    EXPECT_TRUE(r.converged) << r.iterations << " iterations, residual " << r.relative_residual;
    EXPECT_LE(grid_relative_residual(a, b, x), 1e-4);
}

TEST(GridPcg, ZeroRightHandSideGivesZero) {
    const GridSystem a = random_system(9, 7, 2, 3, false);
    std::vector<double> b(63, 0.0), x(63, 5.0);
    const PcgResult r = grid_pcg(a, b, x, 1e-8, 10);
    EXPECT_TRUE(r.converged);
    for (double v : x) EXPECT_EQ(v, 0.0);
}

TEST(GridPcg, BitIdenticalAtOneAndFourThreads) {
    const GridSystem a = random_system(257, 130, 6, 5, false);
    const std::size_t n = 257 * 130;
    std::vector<double> b(n);
    for (std::size_t k = 0; k < n; ++k) b[k] = std::cos(0.01 * static_cast<double>(k));
    std::vector<double> x1(n, 0.0), x4(n, 0.0);
    set_thread_limit(1);
    const PcgResult r1 = grid_pcg(a, b, x1, 1e-8, 500);
    set_thread_limit(4);
    const PcgResult r4 = grid_pcg(a, b, x4, 1e-8, 500);
    set_thread_limit(0);
    EXPECT_EQ(r1.iterations, r4.iterations);
    EXPECT_EQ(x1, x4);
}

}  // namespace
}  // namespace hdrtone
