// SPDX-License-Identifier: MIT
// Pyramid and resampling: the [1 2 1] blur against its direct formula, sizes of the levels,
// constants and means preserved, bilinear upsampling reproduces linear ramps.

#include "core/pyramid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace hdrtone {
namespace {

std::vector<float> random_plane(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    std::vector<float> f(static_cast<std::size_t>(w) * h);
    for (auto& v : f) v = u(rng);
    return f;
}

TEST(Pyramid, Blur121MatchesDirectFormula) {
    const int w = 13, h = 9;
    const auto p = random_plane(w, h, 1);
    const auto b = blur121(p, w, h);
    auto at = [&](int x, int y) {
        x = std::clamp(x, 0, w - 1);
        y = std::clamp(y, 0, h - 1);
        return static_cast<double>(p[y * w + x]);
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    s += (dx ? 1 : 2) * (dy ? 1 : 2) * at(x + dx, y + dy);
            ASSERT_NEAR(b[y * w + x], s / 16, 1e-6) << x << "," << y;
        }
}

TEST(Pyramid, LevelSizesAndConstants) {
    const int w = 101, h = 64;
    std::vector<float> c(w * h, 2.5f);
    const auto levels = gaussian_pyramid(c, w, h, 8);
    ASSERT_EQ(levels.size(), 4u);  // 101x64, 50x32, 25x16, 12x8
    EXPECT_EQ(levels[3].width, 12);
    EXPECT_EQ(levels[3].height, 8);
    for (const auto& l : levels)
        for (float v : l.values) ASSERT_FLOAT_EQ(v, 2.5f);
    const auto up = upsample2(levels[1].values, 50, 32, 101, 64);
    for (float v : up) ASSERT_FLOAT_EQ(v, 2.5f);
    EXPECT_EQ(gaussian_pyramid(c, w, h, 8, 2).size(), 2u);
}

TEST(Pyramid, DownsampleKeepsTheMeanOfEvenPlanes) {
    const int w = 64, h = 48;
    const auto p = random_plane(w, h, 2);
    const auto d = downsample2(p, w, h);
    double a = 0, b = 0;
    for (float v : p) a += v;
    for (float v : d.values) b += v;
    EXPECT_NEAR(a / p.size(), b / d.values.size(), 1e-3);
}

TEST(Pyramid, BoxDownsampleAndBilinear) {
    const int w = 70, h = 45, f = 4;
    std::vector<float> ramp(w * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) ramp[y * w + x] = 0.5f * x + 0.25f * y;
    const auto d = box_downsample(ramp, w, h, f);
    EXPECT_EQ(d.width, 18);
    EXPECT_EQ(d.height, 12);
    EXPECT_NEAR(d.values[0], 0.5 * 1.5 + 0.25 * 1.5, 1e-5);
    const auto up = upsample_bilinear(d.values, d.width, d.height, w, h, f);
    // Inside the full blocks the interpolation reproduces the ramp exactly.
    for (int y = 2; y < 42; ++y)
        for (int x = 2; x < 66; ++x)
            ASSERT_NEAR(up[y * w + x], ramp[y * w + x], 1e-4) << x << "," << y;
}

TEST(Pyramid, BilinearRowsIsTheBilinearEnlargement) {
    // Odd sizes (partial edge blocks) and both factors, on a non-separable pattern.
    for (const int f : {2, 4}) {
        const int w = 37, h = 23;
        std::vector<float> p(w * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                p[y * w + x] = 1.0f + std::sin(0.7f * x) * std::cos(0.4f * y + 0.1f * x);
        const auto d = box_downsample(p, w, h, f);
        const auto up = upsample_bilinear(d.values, d.width, d.height, w, h, f);
        const BilinearRows rows(d.width, d.height, w, h, f);
        std::vector<float> row(w), work(d.width);
        for (int y = 0; y < h; ++y) {
            rows.row(d.values, y, row.data(), work.data());
            for (int x = 0; x < w; ++x) ASSERT_NEAR(row[x], up[y * w + x], 1e-6) << f << ": " << x << "," << y;
        }
    }
}

}  // namespace
}  // namespace hdrtone
