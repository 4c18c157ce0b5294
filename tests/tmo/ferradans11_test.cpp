// SPDX-License-Identifier: MIT
// ferradans11 against a straightforward implementation written here: the stage-1 curve from its
// formulas, R(u) by direct summation over all pixel pairs (mirrored borders), and the whole
// descent with that direct R; properties (finite, in range, thread-count independence).

#include "hdrtone/tmo/ferradans11.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/gaussian.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"
#include "tmo/ferradans11_internal.hpp"

namespace hdrtone::tmo {
namespace {

double poly(double t) {
    double s = 0, p = t;
    for (double c : ferradans11_poly) s += c * p, p *= t * t;
    return s;
}

// 1-D weights of the mirrored, normalised Gaussian: m[x][y] = sum of g(d) over the d with
// mirror(x + d) = y.
std::vector<std::vector<double>> mirrored_weights(int n, double sigma) {
    const int r = static_cast<int>(std::ceil(8 * sigma));
    double sum = 0;
    for (int d = -r; d <= r; ++d) sum += std::exp(-0.5 * d * d / (sigma * sigma));
    std::vector<std::vector<double>> m(n, std::vector<double>(n, 0.0));
    for (int x = 0; x < n; ++x)
        for (int d = -r; d <= r; ++d)
            m[x][mirror_index(x + d, n)] += std::exp(-0.5 * d * d / (sigma * sigma)) / sum;
    return m;
}

std::vector<double> direct_contrast(const std::vector<float>& u, int w, int h, double sigma) {
    const auto mx = mirrored_weights(w, sigma), my = mirrored_weights(h, sigma);
    std::vector<double> r(u.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int yy = 0; yy < h; ++yy)
                for (int xx = 0; xx < w; ++xx)
                    s += my[y][yy] * mx[x][xx] * poly(u[y * w + x] - u[yy * w + xx]);
            r[y * w + x] = s;
        }
    return r;
}

std::vector<float> random_plane(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> d(0, 1);
    std::vector<float> p(static_cast<std::size_t>(w) * h);
    // Smooth structure plus noise, in [0, 1].
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            p[y * w + x] = std::clamp(
                0.5f + 0.3f * std::sin(0.3f * x) * std::cos(0.2f * y) + 0.2f * (d(rng) - 0.5f),
                0.0f, 1.0f);
    return p;
}

TEST(Ferradans11, ContrastTermMatchesDirectSum) {
    // sigma < 32: the full-resolution DCT path (factor 1); wider: the coarse grid.
    for (auto [w, h, sigma, tol] : {std::tuple{40, 30, 6.0, 2e-5},
                                    {33, 27, 3.0, 2e-5},
                                    {64, 48, 24.0, 5e-3},
                                    {96, 64, 48.0, 5e-3}}) {
        const auto u = random_plane(w, h, static_cast<unsigned>(w * h));
        const auto fast = ferradans11_contrast(u, w, h, sigma);
        const auto ref = direct_contrast(u, w, h, sigma);
        double err = 0, scale = 0;
        for (std::size_t i = 0; i < u.size(); ++i) {
            err = std::max(err, std::abs(fast[i] - ref[i]));
            scale = std::max(scale, std::abs(ref[i]));
        }
        std::printf("%dx%d sigma %.0f (factor %d): max |R_fast - R_direct| = %.2e (max |R| %.3f)\n",
                    w, h, sigma, ferradans11_factor(sigma, w, h), err, scale);
        EXPECT_LT(err, tol) << w << "x" << h << " sigma " << sigma;
    }
}

TEST(Ferradans11, AdaptationCurveMatchesFormulas) {
    std::vector<float> c{0.0f, 0.01f, 0.1f, 0.5f, 1.0f, 3.0f, 20.0f, 400.0f, 1e4f};
    for (int ch : {0, 2}) {
        auto out = c;
        const float rho = -2;
        ferradans11_adaptation(out, ch, rho);
        // The formulas, in double.
        std::vector<double> v(c.begin(), c.end());
        for (double& x : v) x += 1e-6;
        std::vector<double> s = v;
        std::sort(s.begin(), s.end());
        double mean = 0;
        for (double x : v) mean += x;
        mean /= v.size();
        double mu = std::sqrt(mean * s[(s.size() - 1) / 2]);
        mu *= std::pow(10.0, -0.37 * (std::log10(mu) + 4 - rho) + 1.9);
        const double k = ch == 2 ? 100 / 8.7 : 100 / 1.85, i0 = mu / std::pow(10, 1.2),
                     ir = 100 * mu;
        auto nr = [&](double x) {
            return std::pow(x, 0.74) / (std::pow(x, 0.74) + std::pow(mu, 0.74));
        };
        std::vector<double> e;
        for (double x : v)
            e.push_back(x <= ir ? k * std::log10(x + i0) + nr(ir) - k * std::log10(ir + i0)
                                : nr(x));
        const double lo = *std::min_element(e.begin(), e.end()),
                     hi = *std::max_element(e.begin(), e.end());
        for (std::size_t i = 0; i < e.size(); ++i)
            EXPECT_NEAR(out[i], (e[i] - lo) / (hi - lo), 2e-5) << ch << " " << i;
        // Monotone.
        for (std::size_t i = 1; i < out.size(); ++i) EXPECT_GE(out[i], out[i - 1]);
    }
}

// The whole operator with the direct R, same steps and stopping rule as documented.
TEST(Ferradans11, MatchesDirectImplementation) {
    const int w = 24, h = 18;
    Image img(w, h);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-2, 2);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float e = 0.15f * x - 1.5f + 0.2f * d(rng);
            img.at(x, y)[0] = std::pow(10.0f, e);
            img.at(x, y)[1] = std::pow(10.0f, e - 0.2f);
            img.at(x, y)[2] = std::pow(10.0f, e + 0.1f * std::sin(0.5f * y));
        }
    const Ferradans11Params p{};
    const Image fast = ferradans11(img, p);
    const double sigma = std::min(w, h) / p.inv_alpha, dt = 0.2, alpha = 255.0 / 253.0;
    std::vector<std::vector<float>> u0(3), u(3);
    std::vector<double> mean0(3);
    for (int c = 0; c < 3; ++c) {
        for (int i = 0; i < w * h; ++i) u0[c].push_back(img.values()[3 * i + c]);
        ferradans11_adaptation(u0[c], c, p.rho);
        u[c] = u0[c];
        for (float v : u0[c]) mean0[c] += v;
        mean0[c] /= w * h;
    }
    for (int it = 0; it < p.max_iterations; ++it) {
        double change = 0;
        for (int c = 0; c < 3; ++c) {
            const auto r = direct_contrast(u[c], w, h, sigma);
            for (int i = 0; i < w * h; ++i) {
                const double next =
                    std::clamp((u[c][i] + dt * (u0[c][i] + 0.5 * r[i] + alpha * mean0[c])) /
                                   (1 + dt * (1 + alpha)),
                               0.0, 1.0);
                change += std::abs(next - u[c][i]) / (w * h);
                u[c][i] = static_cast<float>(next);
            }
        }
        if (change < dt / 20) break;
    }
    double err = 0;
    for (int c = 0; c < 3; ++c) {
        const auto [lo, hi] = std::minmax_element(u[c].begin(), u[c].end());
        const double m = *lo, s = *hi - *lo;
        for (int i = 0; i < w * h; ++i)
            err =
                std::max(err, std::abs(encode_srgb(fast.values()[3 * i + c]) - (u[c][i] - m) / s));
    }
    std::printf("24x18 image: max |fast - direct| (display values) = %.2e\n", err);
    EXPECT_LT(err, 1e-4);
}

TEST(Ferradans11, PropertiesAndThreads) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    set_thread_limit(1);
    const Image a = ferradans11(img, {});
    set_thread_limit(4);
    const Image b = ferradans11(img, {});
    set_thread_limit(0);
    EXPECT_TRUE(a == b);
    float lo = 1, hi = 0;
    for (float v : a.values()) {
        ASSERT_TRUE(std::isfinite(v));
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    EXPECT_GE(lo, 0.0f);
    EXPECT_LE(hi, 1.0f + 1e-6f);
    EXPECT_GT(hi, 0.99f);  // each channel is normalised to [0, 1]
    EXPECT_TRUE(ferradans11(Image{}, {}).empty());
}

}  // namespace
}  // namespace hdrtone::tmo
