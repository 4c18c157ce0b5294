// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006: the transducer against its definition (numerical integral of the
// inverse threshold, written here independently) and its inverse; the pyramid operators'
// transposes; the solver against unpreconditioned CG to a tight tolerance and the residual of
// the normal equations (built here independently as dense matrix-free sums) on its output;
// properties: finite, in range, bit-identical at 1 and 4 threads.

#include "hdrtone/tmo/mantiuk06.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/mantiuk06_model.hpp"

namespace hdrtone::tmo {
namespace {

TEST(Mantiuk06, TransducerIsTheIntegralOfTheInverseThreshold) {
    // Midpoint rule in ln W, very fine, from W = 1e-12.
    const auto dw = [](double w) { return 0.0928 * std::pow(w, 1.08) + 0.0046 * std::pow(w, -0.183); };
    for (double g : {0.001, 0.01, 0.1, 0.5, 1.0, 2.0, 4.0}) {
        const double w_end = std::pow(10.0, g) - 1;
        const double u0 = std::log(1e-12), u1 = std::log(w_end);
        const int n = 200000;
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            const double w = std::exp(u0 + (i + 0.5) * (u1 - u0) / n);
            sum += w / dw(w) * (u1 - u0) / n;
        }
        // Linear interpolation of a table with 1/1024-decade steps: 1e-3 relative, except in the
        // first steps where T ~ G^1.18 bends most (3e-3 at G = 0.001).
        const double rel = g < 0.01 ? 3e-3 : 1e-3;
        EXPECT_NEAR(m06::transducer(g), sum, rel * sum) << g;
        EXPECT_NEAR(m06::transducer(-g), -sum, rel * sum) << g;
        EXPECT_NEAR(m06::inverse_transducer(m06::transducer(g)), g, 1e-4 * g + 1e-6) << g;
    }
    // About a hundred JNDs up to W = 10510 (the range pfstmo tabulates in 106 steps).
    EXPECT_GT(m06::transducer_reference_max(), 95);
    EXPECT_LT(m06::transducer_reference_max(), 112);
}

TEST(Mantiuk06, DownsampleTransposeIsTheAdjoint) {
    for (auto [w, h] : {std::pair{13, 9}, std::pair{16, 8}, std::pair{7, 7}}) {
        const m06::Layout l = m06::make_layout(w, h);
        ASSERT_GE(l.levels.size(), 2u);
        const m06::LevelSize f = l.levels[0], c = l.levels[1];
        std::vector<float> a(f.size()), b(c.size()), da(c.size()), dtb(f.size(), 0.0f);
        for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::sin(0.7f * i) + 1.0f;
        for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::cos(1.3f * i);
        m06::downsample(a, f, da, c);
        m06::add_downsample_transpose(b, c, dtb, f);
        double lhs = 0, rhs = 0;
        for (std::size_t i = 0; i < b.size(); ++i) lhs += double(da[i]) * b[i];
        for (std::size_t i = 0; i < a.size(); ++i) rhs += double(a[i]) * dtb[i];
        EXPECT_NEAR(lhs, rhs, 1e-5 * std::abs(lhs) + 1e-5) << w << "x" << h;
        // Area weighting: the mean is kept, on every level.
        std::vector<float> arena(l.total);
        std::copy(a.begin(), a.end(), arena.begin());
        m06::build_pyramid(arena, l);
        double sa = 0;
        for (float v : a) sa += v;
        for (const auto& s : l.levels) {
            double sd = 0;
            for (int y = 0; y < s.height; ++y)
                for (int x = 0; x < s.width; ++x)
                    sd += double(arena[s.offset + static_cast<std::size_t>(y) * s.width + x]) * s.cols[x] * s.rows[y];
            EXPECT_NEAR(sa, sd, 1e-4 * sa);
        }
    }
}

// Independent of the solver file: the normal-equation operator by the definition
// A x = sum_k D_k^T grad^T W_k grad D_k x, with D_k^T applied as "each fine pixel takes its
// cell's value over the cell's level-0 area" (cells found by repeated halving).
struct Reference {
    const m06::System& sys;
    std::vector<double> apply(const std::vector<double>& x) const {
        const m06::Layout& L = sys.layout;
        const int w0 = L.levels[0].width, h0 = L.levels[0].height;
        std::vector<double> out(x.size(), 0.0);
        // cell index of a level-0 coordinate at level k
        const auto cell = [&](int v, std::size_t k, bool xa) {
            for (std::size_t j = 1; j <= k; ++j) {
                const int n = xa ? L.levels[j].width : L.levels[j].height;
                v = std::min(v / 2, n - 1);
            }
            return v;
        };
        for (std::size_t k = 0; k < L.levels.size(); ++k) {
            const m06::LevelSize s = L.levels[k];
            std::vector<double> v(s.size(), 0.0), area(s.size(), 0.0);
            for (int y = 0; y < h0; ++y)
                for (int xx = 0; xx < w0; ++xx) {
                    const std::size_t c = static_cast<std::size_t>(cell(y, k, false)) * s.width + cell(xx, k, true);
                    v[c] += x[static_cast<std::size_t>(y) * w0 + xx];
                    area[c] += 1;
                }
            for (std::size_t i = 0; i < v.size(); ++i) v[i] /= area[i];
            std::vector<double> q(s.size(), 0.0);
            for (int y = 0; y < s.height; ++y)
                for (int xx = 0; xx < s.width; ++xx) {
                    const std::size_t i = static_cast<std::size_t>(y) * s.width + xx;
                    if (xx + 1 < s.width) {
                        const double f = sys.wx[s.offset + i] * (v[i + 1] - v[i]);
                        q[i] -= f;
                        q[i + 1] += f;
                    }
                    if (y + 1 < s.height) {
                        const double f = sys.wy[s.offset + i] * (v[i + s.width] - v[i]);
                        q[i] -= f;
                        q[i + s.width] += f;
                    }
                }
            for (int y = 0; y < h0; ++y)
                for (int xx = 0; xx < w0; ++xx) {
                    const std::size_t c = static_cast<std::size_t>(cell(y, k, false)) * s.width + cell(xx, k, true);
                    out[static_cast<std::size_t>(y) * w0 + xx] += q[c] / area[c];
                }
        }
        return out;
    }
};

double norm(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
}

// The system of a real (downscaled) image, with contrast mapping at factor 0.1, built as the
// operator builds it.
m06::System real_system(int factor, std::vector<float>& x0) {
    const Image img = test::downscale(read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image, factor);
    const int w = img.width(), h = img.height();
    std::vector<float> lum = luminance_plane(img);
    float mx = 0;
    for (float v : lum) mx = std::max(mx, v);
    const m06::Layout layout = m06::make_layout(w, h);
    m06::Plane pyr(layout.total), gx(layout.total), gy(layout.total), wx(layout.total),
        wy(layout.total);
    for (std::size_t i = 0; i < lum.size(); ++i) pyr[i] = std::log10(std::max(lum[i], 1e-7f * mx));
    m06::build_pyramid(pyr, layout);
    for (const auto& s : layout.levels)
        m06::gradients(std::span<const float>(pyr).subspan(s.offset, s.size()), s,
                       std::span<float>(gx).subspan(s.offset, s.size()), std::span<float>(gy).subspan(s.offset, s.size()));
    for (std::size_t i = 0; i < layout.total; ++i) {
        gx[i] = static_cast<float>(m06::inverse_transducer(0.1 * m06::transducer(gx[i])));
        gy[i] = static_cast<float>(m06::inverse_transducer(0.1 * m06::transducer(gy[i])));
        wx[i] = 1.0f / (0.038737f * std::pow(std::max(0.001f, std::abs(gx[i])), 0.537756f));
        wy[i] = 1.0f / (0.038737f * std::pow(std::max(0.001f, std::abs(gy[i])), 0.537756f));
    }
    // Per unit of image area, as the operator does.
    for (const auto& s : layout.levels)
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                wx[i] *= static_cast<float>(s.cols[x] * s.rows[y]);
                wy[i] *= static_cast<float>(s.cols[x] * s.rows[y]);
            }
    x0.assign(pyr.begin(), pyr.begin() + static_cast<long>(lum.size()));
    return m06::make_system(layout, gx, gy, wx, wy);
}

TEST(Mantiuk06, SolverMatchesUnpreconditionedCgAndSolvesTheNormalEquations) {
    std::vector<float> x0;
    const m06::System sys = real_system(16, x0);
    const int w = sys.layout.levels[0].width, h = sys.layout.levels[0].height;
    const Reference ref{sys};
    // The operator against the reference.
    {
        std::vector<double> xd(x0.begin(), x0.end());
        std::vector<float> out(x0.size());
        m06::Plane scratch;
        m06::apply(sys, x0, out, scratch);
        const std::vector<double> r = ref.apply(xd);
        double err = 0;
        for (std::size_t i = 0; i < r.size(); ++i) err = std::max(err, std::abs(r[i] - out[i]));
        EXPECT_LT(err, 1e-3 * norm(r) / std::sqrt(double(r.size())) + 1e-3);
    }
    // Plain CG in double with the reference operator, to 1e-10.
    std::vector<double> x(x0.begin(), x0.end()), b(sys.b.begin(), sys.b.end());
    {
        double mean_b = 0;  // b is orthogonal to A's null space (constants) up to float rounding
        for (double v : b) mean_b += v;
        mean_b /= double(b.size());
        for (double& v : b) v -= mean_b;
        std::vector<double> ax = ref.apply(x), r(x.size()), p(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) r[i] = b[i] - ax[i];
        p = r;
        double rr = 0;
        for (double v : r) rr += v * v;
        int it = 0;
        while (std::sqrt(rr) > 1e-9 * norm(b) && it < 20000) {
            const std::vector<double> ap = ref.apply(p);
            double pap = 0;
            for (std::size_t i = 0; i < p.size(); ++i) pap += p[i] * ap[i];
            const double a = rr / pap;
            double rr2 = 0;
            for (std::size_t i = 0; i < p.size(); ++i) {
                x[i] += a * p[i];
                r[i] -= a * ap[i];
                rr2 += r[i] * r[i];
            }
            for (std::size_t i = 0; i < p.size(); ++i) p[i] = r[i] + rr2 / rr * p[i];
            rr = rr2;
            ++it;
        }
        std::printf("reference CG %dx%d: %d iterations to %.1e\n", w, h, it, std::sqrt(rr) / norm(b));
    }
    for (float tol : {1e-3f, 1e-5f}) {
        std::vector<float> xs = x0;
        const m06::SolveReport rep = m06::solve(sys, xs, tol, 5000);
        // The residual of the normal equations on the output, with the reference operator.
        std::vector<double> xd(xs.begin(), xs.end());
        const std::vector<double> ax = ref.apply(xd);
        std::vector<double> res(ax.size());
        for (std::size_t i = 0; i < ax.size(); ++i) res[i] = b[i] - ax[i];
        const double rel = norm(res) / norm(b);
        // The solutions differ by a constant at most (A's null space): compare without the mean.
        double mean_d = 0;
        for (std::size_t i = 0; i < xd.size(); ++i) mean_d += xd[i] - x[i];
        mean_d /= double(xd.size());
        double max_d = 0;
        for (std::size_t i = 0; i < xd.size(); ++i) max_d = std::max(max_d, std::abs(xd[i] - x[i] - mean_d));
        std::printf("PCG tol %.0e: %d iterations, residual %.2e (reference operator %.2e), max |x - x_ref| %.2e decades\n",
                    tol, rep.iterations, rep.relative_residual, rel, max_d);
        EXPECT_TRUE(rep.converged);
        EXPECT_LT(rel, 1.2 * tol);
        EXPECT_LT(max_d, tol == 1e-3f ? 0.05 : 0.002);
    }
}

// The multilevel preconditioner's coarse scales are w A_P^2 / (1_P^T A 1_P) (w the damping), 1_P
// the indicator of cell P's level-0 pixels (mantiuk06_model.hpp); here 1_P^T A 1_P comes from the
// operator itself. Also: apply() and precondition() return x . Ax and r . M^-1 r.
TEST(Mantiuk06, CoarseScalesAreTheCellEnergiesAndTheFusedDotsAreTheDots) {
    std::vector<float> x0;
    const m06::System sys = real_system(24, x0);
    const m06::Layout& L = sys.layout;
    const int w = L.levels[0].width, h = L.levels[0].height;
    const std::size_t n0 = L.levels[0].size();
    ASSERT_GE(L.levels.size(), 4u);
    std::vector<float> ind(n0), out(n0);
    m06::Plane scratch;
    for (std::size_t k = 1; k < L.levels.size(); ++k) {
        const m06::LevelSize& s = L.levels[k];
        // Corners, edges and an interior cell (odd sizes: the last cells hold the leftovers).
        for (const auto& [cx, cy] :
             {std::pair{0, 0}, std::pair{s.width - 1, s.height - 1}, std::pair{s.width / 2, 0},
              std::pair{0, s.height / 2}, std::pair{s.width / 2, s.height / 2}}) {
            // The cell's level-0 rectangle: the cell's index range mapped down level by level.
            int x0c = cx, x1c = cx + 1, y0c = cy, y1c = cy + 1;
            for (std::size_t l = k; l > 0; --l) {
                x0c = m06::cell_first(x0c);
                x1c = m06::cell_last(x1c - 1, L.levels[l].width, L.levels[l - 1].width);
                y0c = m06::cell_first(y0c);
                y1c = m06::cell_last(y1c - 1, L.levels[l].height, L.levels[l - 1].height);
            }
            std::fill(ind.begin(), ind.end(), 0.0f);
            for (int y = y0c; y < y1c; ++y)
                for (int x = x0c; x < x1c; ++x) ind[static_cast<std::size_t>(y) * w + x] = 1.0f;
            const double area = double(x1c - x0c) * (y1c - y0c);
            ASSERT_EQ(area, double(s.cols[cx]) * s.rows[cy]);
            const double energy = m06::apply(sys, ind, out, scratch);
            double direct = 0;
            for (std::size_t i = 0; i < n0; ++i) direct += double(ind[i]) * out[i];
            EXPECT_NEAR(energy, direct, 1e-5 * std::abs(direct));
            const float scale =
                sys.coarse_scale[s.offset - n0 + static_cast<std::size_t>(cy) * s.width + cx];
            const double expected = m06::coarse_damping * area * area / energy;
            EXPECT_NEAR(scale, expected, 2e-3 * expected)
                << "level " << k << " cell " << cx << "," << cy;
        }
    }
    std::vector<float> z(n0);
    const double rz = m06::precondition(sys, x0, z, scratch);
    EXPECT_NEAR(rz, m06::dot(x0, z, w, h), 1e-9 * std::abs(rz));
    EXPECT_GT(rz, 0);
}

TEST(Mantiuk06, PropertiesAndThreads) {
    const Image img = test::downscale(read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image, 2);
    for (bool eq : {false, true}) {
        const Mantiuk06Params p{.contrast_equalization = eq};
        std::vector<float> lum = luminance_plane(img);
        const auto t0 = std::chrono::steady_clock::now();
        const Mantiuk06Report rep = mantiuk06_luminance(lum, img.width(), img.height(), p);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%s %dx%d: %d levels, %d iterations, residual %.2e, %.0f ms\n", eq ? "equalization" : "mapping",
                    img.width(), img.height(), rep.levels, rep.iterations, rep.relative_residual, ms);
        EXPECT_TRUE(rep.converged);
        std::vector<float> sorted = lum;
        std::sort(sorted.begin(), sorted.end());
        for (float v : sorted) ASSERT_TRUE(std::isfinite(v) && v > 0);
        // The display scale: the 99.5th percentile at 1, the 0.1-99.9 percentile range 200:1.
        auto at = [&](double q) { return sorted[static_cast<std::size_t>(q * double(sorted.size() - 1))]; };
        EXPECT_NEAR(at(0.995), 1.0f, 0.01f);
        EXPECT_NEAR(at(0.999) / at(0.001), 200.0f, 4.0f);
        EXPECT_GT(at(0.999), 1.0f);
        set_thread_limit(1);
        const Image a = mantiuk06(img, p);
        set_thread_limit(4);
        const Image b = mantiuk06(img, p);
        set_thread_limit(0);
        EXPECT_TRUE(a == b) << "thread count changed the result";
    }
}

}  // namespace
}  // namespace hdrtone::tmo
