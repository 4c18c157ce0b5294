// SPDX-License-Identifier: MIT
// The bilateral grid against the brute-force bilateral filter: synthetic edges and the log10
// luminance of real images (downscaled so the exact filter is affordable). Errors are stated
// in units of sigma_r (the filter's own range scale). Plus properties of the exact filter
// (constant planes, edge preservation, the large-sigma_r limit is a Gaussian) and thread-count
// independence.

#include "core/bilateral.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "tmo/color_transfer.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

struct Plane2 {
    int width = 0, height = 0;
    std::vector<float> v;
};

// log10 luminance of a real image, box-downscaled by `factor`.
Plane2 log_luminance(const std::string& file, int factor) {
    const Image img = read_image(test::data_file(file)).image;
    const std::vector<float> lum = luminance_plane(img);
    Plane2 p{img.width() / factor, img.height() / factor, {}};
    p.v.resize(static_cast<std::size_t>(p.width) * p.height);
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            double s = 0;
            for (int j = 0; j < factor; ++j)
                for (int i = 0; i < factor; ++i)
                    s += lum[static_cast<std::size_t>(y * factor + j) * img.width() + x * factor + i];
            p.v[static_cast<std::size_t>(y) * p.width + x] =
                static_cast<float>(std::log10(std::max(s / (factor * factor), 1e-6)));
        }
    return p;
}

struct Errors {
    double max = 0, mean = 0;
};
Errors compare(const std::vector<float>& a, const std::vector<float>& b, double scale) {
    Errors e;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double d = std::abs(static_cast<double>(a[i]) - b[i]) / scale;
        e.max = std::max(e.max, d);
        e.mean += d;
    }
    e.mean /= static_cast<double>(a.size());
    return e;
}

// Stated bound of bilateral_grid against bilateral_exact, in units of sigma_r.
constexpr double max_error_bound = 0.1;
constexpr double mean_error_bound = 0.01;

TEST(Bilateral, ExactKeepsConstantsAndEdges) {
    const int w = 40, h = 30;
    std::vector<float> flat(w * h, 2.5f);
    for (float v : bilateral_exact(flat, w, h, {.sigma_spatial = 3, .sigma_range = 0.2})) EXPECT_FLOAT_EQ(v, 2.5f);
    // A 2-unit step with sigma_r = 0.1: the other side weighs exp(-200) -- no mixing.
    std::vector<float> step(w * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) step[y * w + x] = x < w / 2 ? 0.0f : 2.0f;
    const auto out = bilateral_exact(step, w, h, {.sigma_spatial = 4, .sigma_range = 0.1});
    for (std::size_t i = 0; i < out.size(); ++i) EXPECT_NEAR(out[i], step[i], 1e-6) << i;
}

TEST(Bilateral, ExactWithHugeRangeSigmaIsANormalisedGaussian) {
    const int w = 31, h = 31;
    std::vector<float> impulse(w * h, 0.0f);
    impulse[15 * w + 15] = 1.0f;
    const double s = 2.0;
    const auto out = bilateral_exact(impulse, w, h, {.sigma_spatial = s, .sigma_range = 1e6});
    double norm = 0;
    for (int k = -8; k <= 8; ++k) norm += std::exp(-0.5 * k * k / (s * s));
    for (int d = 0; d <= 6; ++d) {
        const double expected = std::exp(-0.5 * d * d / (s * s)) / (norm * norm);
        EXPECT_NEAR(out[15 * w + 15 + d], expected, 1e-6) << d;
    }
}

TEST(Bilateral, GridMatchesExactOnSyntheticEdges) {
    // A diagonal 3-unit step, a ramp and a smooth texture with small noise.
    const int w = 160, h = 120;
    std::vector<float> v(w * h);
    unsigned seed = 12345;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            seed = seed * 1664525u + 1013904223u;
            const double noise = ((seed >> 8) / 16777216.0 - 0.5) * 0.1;
            v[y * w + x] = static_cast<float>((x + 0.5 * y > 110 ? 3.0 : 0.0) + 0.01 * x +
                                              0.2 * std::sin(0.3 * x) * std::cos(0.2 * y) + noise);
        }
    for (double ss : {2.0, 5.0, 12.0})
        for (double sr : {0.1, 0.4, 1.0}) {
            const BilateralParams p{.sigma_spatial = ss, .sigma_range = sr};
            const Errors e = compare(bilateral_grid(v, w, h, p), bilateral_exact(v, w, h, p), sr);
            std::printf("synthetic sigma_s %4.1f sigma_r %.2f: max %.4f mean %.5f (sigma_r units)\n", ss, sr,
                        e.max, e.mean);
            EXPECT_LT(e.max, max_error_bound) << ss << " " << sr;
            EXPECT_LT(e.mean, mean_error_bound) << ss << " " << sr;
        }
}

TEST(Bilateral, GridMatchesExactOnRealLogLuminance) {
    for (const char* file : {"hdr/mpi_atrium_3.hdr", "hdr/kiara_1_dawn_1k.hdr", "hdr/forest_slope_1k.hdr",
                             "hdr/empty_warehouse_01_1k.hdr"}) {
        const Plane2 p = log_luminance(file, 4);
        for (double ss : {3.0, 8.0})
            for (double sr : {0.2, 0.4}) {
                const BilateralParams bp{.sigma_spatial = ss, .sigma_range = sr};
                const Errors e = compare(bilateral_grid(p.v, p.width, p.height, bp),
                                         bilateral_exact(p.v, p.width, p.height, bp), sr);
                std::printf("%s %dx%d sigma_s %.0f sigma_r %.1f: max %.4f mean %.5f (sigma_r units)\n", file,
                            p.width, p.height, ss, sr, e.max, e.mean);
                EXPECT_LT(e.max, max_error_bound) << file;
                EXPECT_LT(e.mean, mean_error_bound) << file;
            }
    }
}

TEST(Bilateral, NonFiniteValuesPassThroughAndAreIgnored) {
    const int w = 20, h = 10;
    std::vector<float> v(w * h, 1.0f);
    v[55] = std::numeric_limits<float>::quiet_NaN();
    v[56] = std::numeric_limits<float>::infinity();
    for (auto out : {bilateral_exact(v, w, h, {.sigma_spatial = 2, .sigma_range = 0.5}),
                     bilateral_grid(v, w, h, {.sigma_spatial = 2, .sigma_range = 0.5})}) {
        EXPECT_TRUE(std::isnan(out[55]));
        EXPECT_TRUE(std::isinf(out[56]));
        for (std::size_t i = 0; i < out.size(); ++i) {
            if (i == 55 || i == 56) continue;
            EXPECT_NEAR(out[i], 1.0f, 1e-5) << i;
        }
    }
}

TEST(Bilateral, BitIdenticalAtOneAndFourThreads) {
    // sigma_s 6: cells of 3 pixels, splatted and sliced pixel by pixel; 24: cells of 12, by
    // grid rows (bilateral.cpp's two paths).
    const Plane2 p = log_luminance("hdr/mpi_atrium_3.hdr", 2);
    for (double ss : {6.0, 24.0}) {
        const BilateralParams bp{.sigma_spatial = ss, .sigma_range = 0.3};
        set_thread_limit(1);
        const auto a = bilateral_grid(p.v, p.width, p.height, bp);
        set_thread_limit(4);
        const auto b = bilateral_grid(p.v, p.width, p.height, bp);
        set_thread_limit(3);
        const auto c = bilateral_grid(p.v, p.width, p.height, bp);
        set_thread_limit(0);
        EXPECT_EQ(a, b) << ss;
        EXPECT_EQ(a, c) << ss;
    }
}

TEST(Bilateral, GridIntoACallersPlane) {
    const Plane2 p = log_luminance("hdr/kiara_1_dawn_1k.hdr", 4);
    const BilateralParams bp{.sigma_spatial = 10, .sigma_range = 0.3};
    std::vector<float> out(p.v.size(), -7.0f);  // every value is written
    bilateral_grid(p.v, p.width, p.height, bp, out);
    EXPECT_EQ(out, bilateral_grid(p.v, p.width, p.height, bp));
    std::vector<float> small(p.v.size() - 1);
    EXPECT_THROW(bilateral_grid(p.v, p.width, p.height, bp, small), std::logic_error);
    // No finite sample: the plane comes back as it is.
    std::vector<float> nan(12, std::numeric_limits<float>::quiet_NaN()), nan_out(12, 0.0f);
    bilateral_grid(nan, 4, 3, bp, nan_out);
    for (float v : nan_out) EXPECT_TRUE(std::isnan(v));
}

}  // namespace
}  // namespace hdrtone
