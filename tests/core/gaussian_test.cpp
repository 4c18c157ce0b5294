// SPDX-License-Identifier: MIT
// The separable Gaussian against a direct convolution with a sampled Gaussian (mirrored
// borders), written here independently: impulse response, measured sigma, mean
// preservation, borders, and the 2-D blur against a direct 2-D sum.

#include "core/gaussian.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone {
namespace {

// Direct convolution with the sampled Gaussian, truncated at 8 sigma; samples outside the
// line are the line's mirror image (x = -1 is x = 0).
std::vector<double> direct_line(const std::vector<float>& line, double sigma) {
    const int n = static_cast<int>(line.size());
    const int r = static_cast<int>(std::ceil(8 * sigma));
    double norm = 0;
    for (int k = -r; k <= r; ++k) norm += std::exp(-0.5 * k * k / (sigma * sigma));
    std::vector<double> out(n, 0.0);
    for (int x = 0; x < n; ++x) {
        for (int k = -r; k <= r; ++k) {
            long i = x + k;
            // reflect until inside
            while (i < 0 || i >= n) i = i < 0 ? -1 - i : 2L * n - 1 - i;
            out[x] += std::exp(-0.5 * k * k / (sigma * sigma)) / norm * line[i];
        }
    }
    return out;
}

class GaussianSigma : public ::testing::TestWithParam<double> {};

TEST_P(GaussianSigma, ImpulseResponseMatchesSampledGaussian) {
    const double sigma = GetParam();
    const int n = static_cast<int>(20 * sigma) + 41;
    std::vector<float> line(n, 0.0f);
    line[n / 2] = 1.0f;
    const std::vector<float> got = gaussian_blur_line(line, sigma);
    const std::vector<double> want = direct_line(line, sigma);
    const double peak = want[n / 2];
    double max_err = 0, sum = 0, second = 0, want_second = 0;
    for (int x = 0; x < n; ++x) {
        const double d2 = double(x - n / 2) * double(x - n / 2);
        max_err = std::max(max_err, std::abs(got[x] - want[x]));
        sum += got[x];
        second += got[x] * d2;
        want_second += want[x] * d2;
    }
    // Deriche's fourth-order fit: measured within 2e-3 of the peak for sigma >= 2; the direct
    // path (small sigma) is exact up to its 4-sigma truncation.
    const double tolerance = sigma >= recursive_sigma_min ? 2e-3 : 1e-4;
    EXPECT_LT(max_err / peak, tolerance) << "sigma " << sigma;
    EXPECT_NEAR(sum, 1.0, 1e-4) << "mean preserved, sigma " << sigma;
    // The spread: sigma itself for sigma >= 1; a sampled narrow Gaussian's discrete spread is
    // smaller than its sigma, so below 1 compare with the reference's.
    EXPECT_NEAR(std::sqrt(second / sum) / sigma, 1.0, sigma >= 1 ? 0.005 : 0.5) << "measured sigma";
    EXPECT_NEAR(std::sqrt(second / sum), std::sqrt(want_second), 3e-3 * sigma) << "spread vs reference";
}

INSTANTIATE_TEST_SUITE_P(Sigmas, GaussianSigma, ::testing::Values(0.4, 0.8, 1.5, 2.0, 3.0, 5.0, 10.0, 25.0));

TEST(Gaussian, ConstantStaysConstantUpToTheBorders) {
    for (double sigma : {0.7, 4.0, 30.0}) {
        std::vector<float> line(50, 3.5f);
        for (float v : gaussian_blur_line(line, sigma)) EXPECT_NEAR(v, 3.5f, 1e-4) << sigma;
    }
}

TEST(Gaussian, BordersAreMirrored) {
    // A ramp with a step near the border: the result near the border is the direct
    // convolution with mirrored samples, not with zeros (which would darken it) or a wrap.
    for (double sigma : {1.0, 3.0, 8.0}) {
        std::vector<float> line(64);
        for (int x = 0; x < 64; ++x) line[x] = (x < 5 ? 10.0f : 1.0f) + 0.05f * x;
        const auto got = gaussian_blur_line(line, sigma);
        const auto want = direct_line(line, sigma);
        for (int x = 0; x < 64; ++x) EXPECT_NEAR(got[x], want[x], 0.012 * 10.0) << "x " << x << " sigma " << sigma;
        EXPECT_NEAR(got[0], want[0], 0.01 * want[0]) << sigma;
        EXPECT_NEAR(got[63], want[63], 0.01 * want[63]) << sigma;
    }
}

TEST(Gaussian, LinesShorterThanTheKernel) {
    std::vector<float> line{1.0f, 5.0f, 2.0f};
    const auto got = gaussian_blur_line(line, 6.0);
    const auto want = direct_line(line, 6.0);
    for (int x = 0; x < 3; ++x) EXPECT_NEAR(got[x], want[x], 0.03 * want[x]);
}

TEST(Gaussian, TwoDimensionalIsSeparableAndThreadIndependent) {
    const int w = 37, h = 23;
    std::vector<float> plane(w * h);
    for (int i = 0; i < w * h; ++i) plane[i] = static_cast<float>((i * 7919) % 101) / 10.0f;
    for (double sigma : {1.0, 3.0}) {
        const auto got = gaussian_blur(plane, w, h, sigma);
        // direct 2-D sum of the product kernel with mirrored borders
        for (int y = 0; y < h; y += 5) {
            for (int x = 0; x < w; x += 3) {
                const int r = static_cast<int>(std::ceil(8 * sigma));
                double acc = 0, norm = 0;
                for (int dy = -r; dy <= r; ++dy)
                    for (int dx = -r; dx <= r; ++dx) {
                        const double k = std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma));
                        acc += k * plane[mirror_index(y + dy, h) * w + mirror_index(x + dx, w)];
                        norm += k;
                    }
                EXPECT_NEAR(got[y * w + x], acc / norm, 0.05) << x << "," << y << " sigma " << sigma;
            }
        }
        set_thread_limit(1);
        const auto one = gaussian_blur(plane, w, h, sigma);
        set_thread_limit(0);
        EXPECT_EQ(one, got);
    }
}

TEST(Gaussian, MirrorIndex) {
    EXPECT_EQ(mirror_index(-1, 5), 0);
    EXPECT_EQ(mirror_index(-2, 5), 1);
    EXPECT_EQ(mirror_index(5, 5), 4);
    EXPECT_EQ(mirror_index(6, 5), 3);
    EXPECT_EQ(mirror_index(12, 5), 2);
    EXPECT_EQ(mirror_index(-7, 1), 0);
}

}  // namespace
}  // namespace hdrtone
