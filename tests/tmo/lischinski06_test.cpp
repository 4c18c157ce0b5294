// SPDX-License-Identifier: MIT
// Lischinski et al. 2006 against a straightforward implementation of the equations written
// here: percentiles, log-average and zone medians by full sorts, the zone targets, the matrix of
// eq. 1's normal equations built densely from the energy and solved by Cholesky, on downscaled
// real images; the relative residual of the solver's output on that dense system; no rings or
// halo around a synthetic sun (also when the exposure is solved on blocks); properties.

#include "hdrtone/tmo/lischinski06.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/dense_reference.hpp"
#include "support/test_support.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/lischinski06_internal.hpp"

namespace hdrtone::tmo {
namespace {

double sorted_quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// The paper's automatic targets, directly: g_p for every pixel (stops).
std::vector<double> reference_targets(const std::vector<float>& lum, bool interpolated) {
    std::vector<double> positive;
    double log_sum = 0, min_pos = 1e300;
    for (float l : lum) {
        log_sum += std::log(1e-6 + l);
        if (l > 0) {
            positive.push_back(l);
            min_pos = std::min(min_pos, static_cast<double>(l));
        }
    }
    const double lav = std::exp(log_sum / static_cast<double>(lum.size()));
    const double lmin = std::log2(sorted_quantile(positive, 0.01)),
                 lmax = std::log2(sorted_quantile(positive, 0.99));
    const double key = 0.18 * std::pow(4.0, (2 * std::log2(lav) - lmin - lmax) / (lmax - lmin));
    const double white = 1.5 * std::exp2(lmax - lmin - 5);
    const int zones = 1 + static_cast<int>(std::ceil(lmax - lmin));
    auto zone_of = [&](double l) {
        const double z = std::ceil(std::log2(std::max(l, min_pos)) - lmin);
        return static_cast<int>(std::clamp(z, 0.0, zones - 1.0));
    };
    std::vector<std::vector<double>> members(static_cast<std::size_t>(zones));
    for (float l : lum)
        if (l > 0) members[static_cast<std::size_t>(zone_of(l))].push_back(l);
    std::vector<double> rep(static_cast<std::size_t>(zones), NAN),
        g(static_cast<std::size_t>(zones), NAN);
    for (int z = 0; z < zones; ++z) {
        if (members[static_cast<std::size_t>(z)].empty()) continue;
        const double r = sorted_quantile(members[static_cast<std::size_t>(z)], 0.5);
        const double rs = key * r / lav;
        rep[static_cast<std::size_t>(z)] = std::log2(r);
        g[static_cast<std::size_t>(z)] = std::log2(rs * (1 + rs / (white * white)) / (1 + rs) / r);
    }
    std::vector<double> out;
    for (float lf : lum) {
        const double l = std::log2(std::max(static_cast<double>(lf), min_pos));
        if (!interpolated) {
            out.push_back(g[static_cast<std::size_t>(zone_of(lf))]);
            continue;
        }
        // piecewise linear through (rep_z, g_z) of the non-empty zones, constant beyond
        std::vector<std::pair<double, double>> pts;
        for (int z = 0; z < zones; ++z)
            if (!std::isnan(rep[static_cast<std::size_t>(z)]))
                pts.emplace_back(rep[static_cast<std::size_t>(z)], g[static_cast<std::size_t>(z)]);
        double v = pts.back().second;
        if (l <= pts.front().first) v = pts.front().second;
        for (std::size_t i = 1; i < pts.size(); ++i)
            if (l > pts[i - 1].first && l <= pts[i].first)
                v = pts[i - 1].second + (pts[i].second - pts[i - 1].second) *
                                            (l - pts[i - 1].first) /
                                            (pts[i].first - pts[i - 1].first);
        out.push_back(v);
    }
    return out;
}

// The normal equations of eq. 1, dense: (w I + lambda L) e = w g.
std::vector<double> reference_matrix(const std::vector<float>& lum, int w, int h,
                                     const Lischinski06Params& p) {
    double min_pos = 1e300;
    for (float l : lum)
        if (l > 0) min_pos = std::min(min_pos, static_cast<double>(l));
    const std::size_t n = lum.size();
    std::vector<double> m(n * n, 0.0);
    auto ll = [&](std::size_t k) {
        return std::log2(std::max(static_cast<double>(lum[k]), min_pos));
    };
    auto edge = [&](std::size_t a, std::size_t b) {
        const double c =
            p.lambda / (std::pow(std::abs(ll(a) - ll(b)), p.edge_exponent) + p.epsilon);
        m[a * n + a] += c;
        m[b * n + b] += c;
        m[a * n + b] -= c;
        m[b * n + a] -= c;
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t k = static_cast<std::size_t>(y) * w + x;
            m[k * n + k] += p.data_weight;
            if (x + 1 < w) edge(k, k + 1);
            if (y + 1 < h) edge(k, k + w);
        }
    return m;
}

struct Sample {
    const char* file;
    int factor;
};

TEST(Lischinski06, MatchesDenseSolveOfThePaperEquations) {
    const Sample samples[] = {{"hdr/mpi_atrium_3.hdr", 28},
                              {"hdr/kiara_1_dawn_1k.hdr", 28},
                              {"hdr/forest_slope_1k.hdr", 28},
                              {"hdr/studio_small_03_1k.hdr", 28}};
    for (const Sample& s : samples) {
        const Image img = read_image(test::data_file(s.file)).image;
        int w = 0, h = 0;
        const std::vector<float> lum = test::downscaled_luminance(img, s.factor, w, h);
        for (const ZoneTargets mode : {ZoneTargets::interpolated, ZoneTargets::zones}) {
            Lischinski06Params p;
            p.targets = mode;
            const std::vector<double> g = reference_targets(lum, mode == ZoneTargets::interpolated);
            const std::vector<double> m = reference_matrix(lum, w, h, p);
            std::vector<double> b(g.size());
            for (std::size_t k = 0; k < g.size(); ++k) b[k] = p.data_weight * g[k];
            const std::vector<double> ref = test::cholesky_solve(m, b);

            const Lischinski06Solve sol = lischinski06_solve(lum, w, h, p);
            ASSERT_EQ(sol.factor, 1);
            ASSERT_TRUE(sol.result.converged);
            EXPECT_LE(sol.result.relative_residual, p.tolerance);
            const std::size_t n = b.size();
            // The targets: the operator's (percentiles and medians from a histogram of 1/1024
            // stop) against the sorted ones. Interpolated targets are continuous in l: within
            // 2e-3 stops; the paper's steps move a pixel lying within a bin of a zone boundary
            // to the next zone, so only most pixels agree that closely.
            std::size_t far = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (std::abs(sol.plan.target_of(std::log2(std::max(lum[i], sol.plan.floor))) -
                             g[i]) > 2e-3)
                    ++far;
            EXPECT_LE(far, mode == ZoneTargets::interpolated ? 0 : n / 50) << s.file;
            // The solver's output on the dense matrix of eq. 1 with the operator's own targets
            // (the same linear system): relative residual within the tolerance, and the
            // solution within 2e-3 stops of the dense solve's.
            std::vector<double> b_own(n);
            for (std::size_t i = 0; i < n; ++i)
                b_own[i] =
                    p.data_weight * sol.plan.target_of(std::log2(std::max(lum[i], sol.plan.floor)));
            const std::vector<double> own = test::cholesky_solve(m, b_own);
            double rr = 0, bb = 0, err_own = 0, err = 0;
            for (std::size_t i = 0; i < n; ++i) {
                double r = b_own[i];
                bb += r * r;
                for (std::size_t j = 0; j < n; ++j) r -= m[i * n + j] * sol.exposure[j];
                rr += r * r;
                err_own = std::max(err_own, std::abs(sol.exposure[i] - own[i]));
                err = std::max(err, std::abs(sol.exposure[i] - ref[i]));
            }
            EXPECT_LE(std::sqrt(rr / bb), 1.05 * p.tolerance) << s.file;
            EXPECT_LE(err_own, 2e-3) << s.file;
            // Against the dense solution with the sorted statistics (the whole operator):
            // within 2e-3 stops for continuous targets (steps: see the count above).
            if (mode == ZoneTargets::interpolated) {
                EXPECT_LE(err, 2e-3) << s.file << " (" << w << "x" << h << ")";
            }
            p.tolerance = 1e-9f;
            const Lischinski06Solve tight = lischinski06_solve(lum, w, h, p);
            double err_tight = 0;
            for (std::size_t i = 0; i < n; ++i)
                err_tight = std::max(err_tight, std::abs(tight.exposure[i] - own[i]));
            EXPECT_LE(err_tight, 1e-5) << s.file;
            std::printf(
                "%s %dx%d %s: %d iterations, residual %.2e, max |e - e_dense| %.2e stops (same "
                "targets), %.2e at tolerance 1e-9; %.2e against the sorted statistics\n",
                s.file, w, h, mode == ZoneTargets::zones ? "zones" : "interpolated",
                sol.result.iterations, sol.result.relative_residual, err_own, err_tight, err);
        }
    }
}

// A sun: a disc of 1e5 with a glow falling off exponentially into a sky of 1 with a faint
// texture, and a dark ground. Along a ray from the centre the input decreases; the output must
// decrease too (no rings) and must not dip below the sky's level just outside the glow (no
// halo). Returns the largest rise of output log2 luminance along rays, in stops.
double ring_overshoot(const Lischinski06Params& p, int size) {
    Image img(size, size);
    const double c = size / 2.0, radius = size / 12.0;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const double r = std::hypot(x + 0.5 - c, y + 0.5 - c);
            double l = r < radius ? 1e5 : 1.0 + 2e3 * std::exp(-(r - radius) / (size / 16.0));
            if (y > size * 0.8) l = 0.01 * (1 + 0.2 * std::sin(x * 0.3));
            for (int ch = 0; ch < 3; ++ch) img.at(x, y)[ch] = static_cast<float>(l);
        }
    std::vector<float> lum = luminance_plane(img);
    const std::vector<float> e = lischinski06_exposure(lum, size, size, p);
    double worst = 0;
    const int cy = size / 2;
    for (int dir : {-1, 1}) {  // horizontal rays from the centre, inside the sky
        double prev = 1e300;
        for (int x = size / 2; x >= 0 && x < size; x += dir) {
            const std::size_t k = static_cast<std::size_t>(cy) * size + x;
            const double out = std::log2(lum[k]) + e[k];
            if (out > prev && out - prev > worst) {
                worst = out - prev;
            }
            prev = out;
        }
    }
    return worst;
}

TEST(Lischinski06, NoRingsAroundTheSun) {
    Lischinski06Params p;
    const double full = ring_overshoot(p, 256);
    p.solve_pixels = 4096;  // solved on 4x4 blocks, then upsampled
    const double blocks = ring_overshoot(p, 256);
    Lischinski06Params zones;
    zones.targets = ZoneTargets::zones;
    const double steps = ring_overshoot(zones, 256);
    std::printf(
        "largest rise along a ray from the sun: %.4f stops (full), %.4f (4x4 blocks), %.4f "
        "(paper's zones)\n",
        full, blocks, steps);
    EXPECT_LE(full, 0.01);
    EXPECT_LE(blocks, 0.05);  // measured 0.040 (the four bilinear taps gave 0.17)
}

TEST(Lischinski06, FiniteBitIdenticalAndBlackStaysBlack) {
    const Image img = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    Lischinski06Params p;
    p.solve_pixels = 1 << 16;  // the block path as well
    set_thread_limit(1);
    const Image one = lischinski06(img, p);
    set_thread_limit(4);
    const Image four = lischinski06(img, p);
    set_thread_limit(0);
    ASSERT_EQ(one.width(), img.width());
    std::size_t bad = 0;
    for (int y = 0; y < one.height(); ++y)
        for (int x = 0; x < one.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const float v = one.at(x, y)[c];
                if (!std::isfinite(v) || v < 0) ++bad;
                if (v != four.at(x, y)[c]) ++bad;
            }
    EXPECT_EQ(bad, 0u);
    Image black(8, 5);
    const Image out = lischinski06(black);
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 8; ++x) EXPECT_EQ(out.at(x, y)[1], 0.0f);
}

}  // namespace
}  // namespace hdrtone::tmo
