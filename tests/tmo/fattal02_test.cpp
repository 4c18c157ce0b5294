// SPDX-License-Identifier: MIT
// fattal02 against a straightforward double-precision implementation of the method written here
// (its own pyramid, attenuation and divergence, and a conjugate-gradient Poisson solve to 1e-12
// instead of the DCT), the Poisson residual of the fast path on a real image, properties
// (finite, in range, the percentile normalisation, thread-count independence) and the
// size independence that reference_size buys.

#include "hdrtone/tmo/fattal02.hpp"
#include "tmo/color_transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>
#include <vector>

#include "core/poisson.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"
#include "tmo/fattal02_internal.hpp"

namespace hdrtone::tmo {
namespace {

// A small HDR luminance scene: a log ramp over 4 decades, texture, a bright window with a dark
// bar, and a dark box.
std::vector<float> scene(int w, int h) {
    std::vector<float> l(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double u = (x + 0.5) / w, v = (y + 0.5) / h;
            double e = -2 + 4 * u + 0.3 * std::sin(40 * u) * std::cos(31 * v);
            if (u > 0.6 && u < 0.8 && v > 0.2 && v < 0.5) e = (u > 0.69 && u < 0.71) ? -1 : 3.5;
            if (u > 0.1 && u < 0.3 && v > 0.6 && v < 0.9) e = -3.5 + 0.2 * std::sin(60 * v);
            l[static_cast<std::size_t>(y) * w + x] = static_cast<float>(std::pow(10.0, e));
        }
    return l;
}

struct Grid {
    int w, h;
    std::vector<double> v;
    double at(int x, int y) const {
        return v[static_cast<std::size_t>(std::clamp(y, 0, h - 1)) * w + std::clamp(x, 0, w - 1)];
    }
};

Grid blur(const Grid& g) {
    Grid o{g.w, g.h, std::vector<double>(g.v.size())};
    for (int y = 0; y < g.h; ++y)
        for (int x = 0; x < g.w; ++x) {
            double s = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    s += (dx ? 1 : 2) * (dy ? 1 : 2) * g.at(x + dx, y + dy);
            o.v[static_cast<std::size_t>(y) * g.w + x] = s / 16;
        }
    return o;
}

// The method in double, step by step (operators.md 2.6 / fattal02.hpp), reference_size = 0.
std::vector<double> reference_fattal(const std::vector<float>& lum, int w, int h,
                                     const Fattal02Params& p) {
    const double lo = *std::min_element(lum.begin(), lum.end()),
                 hi = *std::max_element(lum.begin(), lum.end());
    Grid H{w, h, std::vector<double>(lum.size())};
    for (std::size_t i = 0; i < lum.size(); ++i)
        H.v[i] = std::log(100 * (lum[i] - lo) / (hi - lo) + 1e-4);
    std::vector<Grid> pyr{H};
    while (pyr.back().w / 2 >= 8 && pyr.back().h / 2 >= 8) {
        const Grid b = blur(pyr.back());
        Grid d{b.w / 2, b.h / 2, {}};
        d.v.resize(static_cast<std::size_t>(d.w) * d.h);
        for (int y = 0; y < d.h; ++y)
            for (int x = 0; x < d.w; ++x)
                d.v[static_cast<std::size_t>(y) * d.w + x] =
                    (b.at(2 * x, 2 * y) + b.at(2 * x + 1, 2 * y) + b.at(2 * x, 2 * y + 1) +
                     b.at(2 * x + 1, 2 * y + 1)) /
                    4;
        pyr.push_back(d);
    }
    Grid phi{pyr.back().w, pyr.back().h, std::vector<double>(pyr.back().v.size(), 1.0)};
    for (int k = static_cast<int>(pyr.size()) - 1; k >= 0; --k) {
        const Grid& g = pyr[k];
        if (k >= p.detail_level) {
            std::vector<double> mag(g.v.size());
            double mean = 0;
            for (int y = 0; y < g.h; ++y)
                for (int x = 0; x < g.w; ++x) {
                    const double gx = g.at(x + 1, y) - g.at(x - 1, y),
                                 gy = g.at(x, y + 1) - g.at(x, y - 1);
                    mag[static_cast<std::size_t>(y) * g.w + x] =
                        std::hypot(gx, gy) / std::pow(2.0, k + 1);
                    mean += mag[static_cast<std::size_t>(y) * g.w + x];
                }
            mean /= mag.size();
            for (std::size_t i = 0; i < mag.size(); ++i)
                if (mag[i] >= 1e-4)
                    phi.v[i] *= std::pow((mag[i] + p.noise) / (p.alpha * mean), p.beta - 1);
        }
        if (k > 0) {
            const Grid& f = pyr[k - 1];
            Grid up{f.w, f.h, std::vector<double>(f.v.size())};
            for (int y = 0; y < f.h; ++y)
                for (int x = 0; x < f.w; ++x)
                    up.v[static_cast<std::size_t>(y) * f.w + x] = phi.at(x / 2, y / 2);
            phi = blur(up);
        }
    }
    // div of the attenuated forward-difference field.
    auto gx = [&](int x, int y) {
        return x + 1 < w ? (H.at(x + 1, y) - H.at(x, y)) * 0.5 * (phi.at(x, y) + phi.at(x + 1, y))
                         : 0.0;
    };
    auto gy = [&](int x, int y) {
        return y + 1 < h ? (H.at(x, y + 1) - H.at(x, y)) * 0.5 * (phi.at(x, y) + phi.at(x, y + 1))
                         : 0.0;
    };
    const std::size_t n = lum.size();
    std::vector<double> b(n);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            b[static_cast<std::size_t>(y) * w + x] =
                gx(x, y) - (x ? gx(x - 1, y) : 0) + gy(x, y) - (y ? gy(x, y - 1) : 0);
    // CG on -lap(u) = -b (b sums to 0 by construction).
    const std::vector<double> u = test::neumann_poisson_cg(b, w, h, 1e-24, 50000);
    const double umax = *std::max_element(u.begin(), u.end());
    std::vector<double> l(n);
    for (std::size_t i = 0; i < n; ++i) l[i] = std::exp(p.gamma * (u[i] - umax)) - 1e-4;
    std::vector<double> sorted = l;
    std::sort(sorted.begin(), sorted.end());
    const double black = sorted[static_cast<std::size_t>(p.black_point / 100.0 * n)];
    const double white =
        sorted[std::min(n - 1, static_cast<std::size_t>((1 - p.white_point / 100.0) * n))];
    for (double& v : l) {
        v = std::max((v - black) / (white - black), 1e-4);
    }
    return l;
}

TEST(Fattal02, MatchesDirectDoubleImplementation) {
    for (auto [w, h, beta] : {std::tuple{96, 64, 0.9f}, {131, 77, 0.8f}, {50, 200, 0.85f}}) {
        const Fattal02Params p{.beta = beta, .detail_level = 1, .reference_size = 0};
        const auto lum = scene(w, h);
        const auto ref = reference_fattal(lum, w, h, p);
        auto fast = lum;
        fattal02_luminance(fast, w, h, p);
        double max_err = 0;
        for (std::size_t i = 0; i < fast.size(); ++i)
            max_err = std::max(max_err, std::abs(fast[i] - ref[i]));
        // Display values in [0, 1] (the top 0.5 % above): float against double, measured <= 1e-5.
        std::printf("%dx%d beta %.2f: max |fast - direct| = %.2e\n", w, h, beta, max_err);
        EXPECT_LT(max_err, 5e-5) << w << "x" << h << " beta " << beta;
    }
}

TEST(Fattal02, PoissonResidualOnARealImage) {
    const Image img = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    const int w = img.width(), h = img.height();
    const std::vector<float> lum = luminance_plane(img);
    const double hi = *std::max_element(lum.begin(), lum.end()),
                 lo = *std::min_element(lum.begin(), lum.end());
    std::vector<float> H(lum.size());
    for (std::size_t i = 0; i < lum.size(); ++i)
        H[i] = static_cast<float>(std::log(100 * (lum[i] - lo) / (hi - lo) + 1e-4));
    const Fattal02Params p{};
    const auto phi = fattal02_attenuation(H, w, h, p);
    const auto div = fattal02_divergence(H, phi, w, h);
    auto u = div;
    solve_poisson_neumann<float>(u, w, h);
    const double res = poisson_residual(u, div, w, h);
    std::printf("relative Poisson residual on mpi_atrium_3: %.2e\n", res);
    EXPECT_LE(res, 1e-4);
    // The attenuation really compresses: large gradients are scaled down, Phi is not all 1.
    const auto [pmin, pmax] = std::minmax_element(phi.begin(), phi.end());
    EXPECT_LT(*pmin, 0.8f);
    EXPECT_GT(*pmax, 1.0f);
}

TEST(Fattal02, PropertiesOnARealImage) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    const Image out = fattal02(img, {});
    ASSERT_EQ(out.width(), img.width());
    std::size_t above = 0, n = out.pixel_count();
    for (int y = 0; y < out.height(); ++y)
        for (int x = 0; x < out.width(); ++x) {
            const auto p = out.at(x, y);
            for (float v : p) ASSERT_TRUE(std::isfinite(v) && v >= 0) << x << "," << y;
            if (luminance(p[0], p[1], p[2]) > 1.0f + 1e-4f) ++above;
        }
    // The white point: about 0.5 % of the pixels end above 1.
    EXPECT_LT(above, n * 0.006);
    EXPECT_GT(above, n * 0.002);
}

TEST(Fattal02, IdenticalAtOneAndFourThreads) {
    const Image img = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    set_thread_limit(1);
    const Image a = fattal02(img, {.color = {.mode = ColorMode::mantiuk09, .saturation = 0.8f}});
    set_thread_limit(4);
    const Image b = fattal02(img, {.color = {.mode = ColorMode::mantiuk09, .saturation = 0.8f}});
    set_thread_limit(0);
    EXPECT_TRUE(a == b);
}

// The same scene at 512 and 256 pixels: with reference_size the half-size result is close to the
// full-size one box-downsampled; with pfstmo's rule (reference_size = 0) it is further off.
TEST(Fattal02, ReferenceSizeMakesTheResultSizeIndependent) {
    auto run = [](int s, int ref) {
        auto l = scene(s, s);
        fattal02_luminance(l, s, s, {.reference_size = ref});
        return l;
    };
    auto error = [&](int ref) {
        const auto big = run(512, ref), small = run(256, ref);
        double e = 0;
        for (int y = 0; y < 256; ++y)
            for (int x = 0; x < 256; ++x) {
                const double d =
                    0.25 * (big[2 * y * 512 + 2 * x] + big[2 * y * 512 + 2 * x + 1] +
                            big[(2 * y + 1) * 512 + 2 * x] + big[(2 * y + 1) * 512 + 2 * x + 1]);
                const double a = std::pow(std::clamp(d, 0.0, 1.0), 1 / 2.2);
                const double b =
                    std::pow(std::clamp<double>(small[y * 256 + x], 0.0, 1.0), 1 / 2.2);
                e += (a - b) * (a - b);
            }
        return std::sqrt(e / (256.0 * 256.0));
    };
    const double invariant = error(256), pfstmo_rule = error(0);
    std::printf("rms display difference, 512 vs 256: %.4f (reference_size) vs %.4f (pfstmo rule)\n",
                invariant, pfstmo_rule);
    EXPECT_LT(invariant, 0.7 * pfstmo_rule) << "rms " << invariant << " vs " << pfstmo_rule;
}

TEST(Fattal02, FlatAndEmptyImages) {
    Image flat(16, 9);
    for (float& v : flat.values()) v = 0.3f;
    const Image out = fattal02(flat, {});
    for (float v : out.values()) ASSERT_TRUE(std::isfinite(v));
    EXPECT_TRUE(fattal02(Image{}, {}).empty());
}

}  // namespace
}  // namespace hdrtone::tmo
