// SPDX-License-Identifier: MIT
// The separable Gaussian against a direct convolution with a sampled Gaussian (mirrored
// borders), written here independently: impulse response, measured sigma, mean
// preservation, borders, and the 2-D blur against a direct 2-D sum. And the float SIMD
// implementation against the scalar double one it replaced (Deriche's fourth-order direct
// form, kept here as the reference): lines up to sigma 64, and planes of every awkward size.

#include "core/gaussian.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// The previous implementation, scalar in double: Deriche 1993's fourth-order causal and
// anticausal recursions (direct form) over the line padded with 6 sigma + 4 mirrored samples,
// from the steady state of the first (last) padded sample; below sigma 2 the sampled Gaussian
// truncated at 4 sigma.
std::vector<double> reference_line(const std::vector<double>& line, double sigma) {
    const int n = static_cast<int>(line.size());
    std::vector<double> out(n);
    if (sigma < recursive_sigma_min) {
        const int r = std::max(1, static_cast<int>(std::ceil(4.0 * sigma)));
        double norm = 0;
        for (int k = -r; k <= r; ++k) norm += std::exp(-0.5 * k * k / (sigma * sigma));
        for (int x = 0; x < n; ++x) {
            double sum = 0;
            for (int k = -r; k <= r; ++k)
                sum += std::exp(-0.5 * k * k / (sigma * sigma)) / norm * line[mirror_index(x + k, n)];
            out[x] = sum;
        }
        return out;
    }
    constexpr double a0 = 1.680, a1 = 3.735, b0 = 1.783, b1 = 1.723;
    constexpr double w0 = 0.6318, w1 = 1.997, c0 = -0.6803, c1 = -0.2598;
    const double e0 = std::exp(-b0 / sigma), e1 = std::exp(-b1 / sigma);
    const double cw0 = std::cos(w0 / sigma), sw0 = std::sin(w0 / sigma);
    const double cw1 = std::cos(w1 / sigma), sw1 = std::sin(w1 / sigma);
    double nc[4], m[4], d[4];
    nc[0] = a0 + c0;
    nc[1] = e1 * (c1 * sw1 - (c0 + 2 * a0) * cw1) + e0 * (a1 * sw0 - (2 * c0 + a0) * cw0);
    nc[2] = 2 * e0 * e1 * ((a0 + c0) * cw1 * cw0 - a1 * cw1 * sw0 - c1 * cw0 * sw1) + c0 * e0 * e0 +
            a0 * e1 * e1;
    nc[3] = e1 * e0 * e0 * (c1 * sw1 - c0 * cw1) + e0 * e1 * e1 * (a1 * sw0 - a0 * cw0);
    d[0] = -2 * e1 * cw1 - 2 * e0 * cw0;
    d[1] = 4 * cw1 * cw0 * e0 * e1 + e1 * e1 + e0 * e0;
    d[2] = -2 * cw0 * e0 * e1 * e1 - 2 * cw1 * e1 * e0 * e0;
    d[3] = e0 * e0 * e1 * e1;
    for (int i = 0; i < 3; ++i) m[i] = nc[i + 1] - d[i] * nc[0];
    m[3] = -d[3] * nc[0];
    const double den = 1 + d[0] + d[1] + d[2] + d[3];
    const double causal_gain = (nc[0] + nc[1] + nc[2] + nc[3]) / den;
    const double anticausal_gain = (m[0] + m[1] + m[2] + m[3]) / den;
    const int pad = static_cast<int>(std::ceil(6.0 * sigma)) + 4, total = n + 2 * pad;
    std::vector<double> x(total), y(total);
    for (int i = 0; i < total; ++i) x[i] = line[mirror_index(static_cast<long>(i) - pad, n)];
    double xp[4], yp[4];
    for (int k = 0; k < 4; ++k) xp[k] = x[0], yp[k] = x[0] * causal_gain;
    for (int i = 0; i < total; ++i) {
        y[i] = nc[0] * x[i] + nc[1] * xp[0] + nc[2] * xp[1] + nc[3] * xp[2] - d[0] * yp[0] -
               d[1] * yp[1] - d[2] * yp[2] - d[3] * yp[3];
        std::copy_backward(xp, xp + 3, xp + 4), xp[0] = x[i];
        std::copy_backward(yp, yp + 3, yp + 4), yp[0] = y[i];
    }
    for (int k = 0; k < 4; ++k) xp[k] = x[total - 1], yp[k] = x[total - 1] * anticausal_gain;
    for (int i = total - 1; i >= 0; --i) {
        const double y0 = m[0] * xp[0] + m[1] * xp[1] + m[2] * xp[2] + m[3] * xp[3] - d[0] * yp[0] -
                          d[1] * yp[1] - d[2] * yp[2] - d[3] * yp[3];
        std::copy_backward(xp, xp + 3, xp + 4), xp[0] = x[i];
        std::copy_backward(yp, yp + 3, yp + 4), yp[0] = y0;
        y[i] += y0;
    }
    for (int i = 0; i < n; ++i) out[i] = y[i + pad] / (causal_gain + anticausal_gain);
    return out;
}

// The reference applied to the rows, then to the columns.
std::vector<double> reference_plane(const std::vector<float>& plane, int w, int h, double sigma) {
    std::vector<double> rows(plane.size()), line;
    for (int y = 0; y < h; ++y) {
        line.assign(plane.begin() + y * w, plane.begin() + (y + 1) * w);
        const auto r = reference_line(line, sigma);
        std::copy(r.begin(), r.end(), rows.begin() + y * w);
    }
    for (int x = 0; x < w; ++x) {
        line.resize(h);
        for (int y = 0; y < h; ++y) line[y] = rows[y * w + x];
        const auto c = reference_line(line, sigma);
        for (int y = 0; y < h; ++y) rows[y * w + x] = c[y];
    }
    return rows;
}

// Values in [0, 100) from a fixed hash, with some spikes of 1000.
std::vector<float> noise_plane(int w, int h) {
    std::vector<float> plane(static_cast<std::size_t>(w) * h);
    unsigned state = 12345;
    for (float& v : plane) {
        state = state * 1664525u + 1013904223u;
        v = (state >> 8) % 97 == 0 ? 1000.0f : 100.0f * static_cast<float>(state >> 8) / 16777216.0f;
    }
    return plane;
}

double max_abs_difference(const std::vector<float>& got, const std::vector<double>& want) {
    double err = 0;
    for (std::size_t i = 0; i < got.size(); ++i) err = std::max(err, std::abs(got[i] - want[i]));
    return err;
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

// The float modal form against the double direct form it replaced, on an impulse (error
// relative to the peak of the response), a unit step and noise in [0, 100) with spikes of
// 1000 (relative to the largest input). Measured at most 6e-7 up to sigma 64; Deriche's
// direct form in float (2e-2 at sigma 64) or second-order sections (3e-5) fail this.
TEST(Gaussian, LinesMatchTheDoubleImplementation) {
    for (double sigma : {0.382, 1.664, 2.0, 2.637, 4.204, 6.717, 10.741, 16.0, 32.0, 64.0}) {
        const int n = static_cast<int>(20 * sigma) + 41;
        std::vector<float> impulse(n, 0.0f), step(n), noise = noise_plane(n, 1);
        impulse[n / 2] = 1.0f;
        for (int i = 0; i < n; ++i) step[i] = i < n / 2 ? 0.0f : 1.0f;
        double errors[3];
        int k = 0;
        for (const auto* line : {&impulse, &step, &noise}) {
            const std::vector<double> want = reference_line({line->begin(), line->end()}, sigma);
            const double scale = line == &impulse ? want[n / 2] : *std::max_element(line->begin(), line->end());
            errors[k++] = max_abs_difference(gaussian_blur_line(*line, sigma), want) / scale;
        }
        std::printf("sigma %7.3f  relative error: impulse %.1e  step %.1e  noise %.1e\n", sigma,
                    errors[0], errors[1], errors[2]);
        for (double e : errors) EXPECT_LT(e, 2e-6) << "sigma " << sigma;
    }
}

// Every lane count of both passes and their leftovers (1109 = 4 x 256 + 64 + 16 + 4 + 1
// columns; 1109 rows = 69 x 16 + 4 + 1), widths and heights of 1, 2 and 3, and planes
// smaller than the 6 sigma of mirrored padding, which then mirror periodically.
TEST(Gaussian, PlanesOfAnySizeMatchTheDoubleImplementation) {
    const int sizes[][2] = {{1, 1}, {1, 7}, {7, 1}, {2, 3}, {3, 2}, {17, 5},
                            {5, 17}, {33, 19}, {70, 3}, {1109, 3}, {3, 1109}};
    for (double sigma : {0.382, 0.702, 1.664, 2.0, 3.7, 10.741, 40.0}) {
        for (const auto& size : sizes) {
            const int w = size[0], h = size[1];
            const std::vector<float> plane = noise_plane(w, h);
            const double err = max_abs_difference(gaussian_blur(plane, w, h, sigma),
                                                  reference_plane(plane, w, h, sigma));
            EXPECT_LT(err, 1000 * 2e-6) << w << "x" << h << " sigma " << sigma;
            const std::vector<float> flat(plane.size(), 7.5f);
            for (float v : gaussian_blur(flat, w, h, sigma))
                ASSERT_NEAR(v, 7.5f, 7.5f * 1e-6) << w << "x" << h << " sigma " << sigma;
        }
    }
}

TEST(Gaussian, PlanesAreIdenticalForAnyThreadCount) {
    const int w = 300, h = 200;
    const std::vector<float> plane = noise_plane(w, h);
    for (double sigma : {0.7, 1.664, 2.637, 12.0}) {
        set_thread_limit(1);
        const std::vector<float> one = gaussian_blur(plane, w, h, sigma);
        for (int threads : {2, 3}) {
            set_thread_limit(threads);
            EXPECT_EQ(gaussian_blur(plane, w, h, sigma), one) << threads << " threads, sigma " << sigma;
        }
        set_thread_limit(0);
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
