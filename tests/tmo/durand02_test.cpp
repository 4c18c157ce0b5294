// SPDX-License-Identifier: MIT
// Durand & Dorsey 2002 against a straightforward implementation of the paper's equations
// written here (brute-force bilateral filter in double, full sort for the percentiles) on
// downscaled real images; plus properties: finite, non-negative, the 99.9th percentile maps to 1,
// the contrast ratio is honoured, bit-identical at 1 and 4 threads.

#include "hdrtone/tmo/durand02.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "tmo/color_transfer.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

// The paper's equations, directly: l = log10 L, B = sum g_s g_r l / sum g_s g_r over the whole
// image (no truncation), l_out = (B - B_max) c + l - B.
std::vector<double> reference_log_output(const std::vector<float>& lum, int w, int h, double ss, double sr,
                                         double contrast) {
    double min_pos = 1e30;
    for (float l : lum)
        if (l > 0) min_pos = std::min(min_pos, static_cast<double>(l));
    std::vector<double> l(lum.size());
    for (std::size_t i = 0; i < lum.size(); ++i) l[i] = std::log10(std::max(static_cast<double>(lum[i]), min_pos));
    std::vector<double> base(l.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double num = 0, den = 0;
            const double lp = l[static_cast<std::size_t>(y) * w + x];
            for (int qy = 0; qy < h; ++qy)
                for (int qx = 0; qx < w; ++qx) {
                    const double lq = l[static_cast<std::size_t>(qy) * w + qx];
                    const double d2 = (qx - x) * (qx - x) + (qy - y) * (qy - y);
                    const double wgt = std::exp(-d2 / (2 * ss * ss) - (lp - lq) * (lp - lq) / (2 * sr * sr));
                    num += wgt * lq;
                    den += wgt;
                }
            base[static_cast<std::size_t>(y) * w + x] = num / den;
        }
    std::vector<double> sorted = base;
    std::sort(sorted.begin(), sorted.end());
    const auto pct = [&](double q) { return sorted[static_cast<std::size_t>(q * (sorted.size() - 1))]; };
    const double b_min = pct(0.01), b_max = pct(0.995);
    const double c = std::min(1.0, std::log10(contrast) / (b_max - b_min));
    std::vector<double> out(l.size());
    for (std::size_t i = 0; i < l.size(); ++i) out[i] = (base[i] - b_max) * c + l[i] - base[i];
    // The display white: the 99.9th percentile of the result at 0 decades.
    std::vector<double> sorted_out = out;
    std::sort(sorted_out.begin(), sorted_out.end());
    const double white = sorted_out[static_cast<std::size_t>(0.999 * (sorted_out.size() - 1))];
    for (double& v : out) v -= white;
    return out;
}

// Stated bound: |log10 L_out(fast) - log10 L_out(reference)| in decades.
constexpr double max_log_error = 0.03;
constexpr double mean_log_error = 0.003;

TEST(Durand02, MatchesThePaperEquationsOnRealImages) {
    for (const char* file : {"hdr/mpi_atrium_3.hdr", "hdr/kiara_1_dawn_1k.hdr", "hdr/empty_warehouse_01_1k.hdr"}) {
        const Image img = test::downscale(read_image(test::data_file(file)).image, 10);
        const int w = img.width(), h = img.height();
        for (double contrast : {5.0, 50.0}) {
            const Durand02Params p{.contrast = static_cast<float>(contrast), .sigma_spatial = 3.0f, .sigma_range = 0.4f};
            std::vector<float> lum = luminance_plane(img);
            const std::vector<double> ref = reference_log_output(lum, w, h, 3.0, 0.4, contrast);
            durand02_luminance(lum, w, h, p);
            double max_e = 0, mean_e = 0;
            for (std::size_t i = 0; i < lum.size(); ++i) {
                ASSERT_TRUE(std::isfinite(lum[i]) && lum[i] > 0) << i;
                const double e = std::abs(std::log10(static_cast<double>(lum[i])) - ref[i]);
                max_e = std::max(max_e, e);
                mean_e += e;
            }
            mean_e /= static_cast<double>(lum.size());
            std::printf("%s %dx%d contrast %.0f: max %.4f mean %.5f decades\n", file, w, h, contrast, max_e, mean_e);
            EXPECT_LT(max_e, max_log_error) << file;
            EXPECT_LT(mean_e, mean_log_error) << file;
        }
    }
}

TEST(Durand02, PropertiesOnAFullImage) {
    const Image img = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    for (ColorMode mode : {ColorMode::ratio, ColorMode::mantiuk09}) {
        const Durand02Params p{.color = {.mode = mode, .saturation = 1.0f}};
        set_thread_limit(1);
        const Image a = durand02(img, p);
        set_thread_limit(4);
        const Image b = durand02(img, p);
        set_thread_limit(0);
        EXPECT_TRUE(a == b) << "thread count changed the result";
        for (float v : a.values()) ASSERT_TRUE(std::isfinite(v) && v >= 0) << v;
        // The luminance: the 99.9th percentile of the output maps to 1, so the 99.5th is a
        // little below it, and the median within the base's 5:1 range below that.
        std::vector<float> lum = luminance_plane(a);
        std::sort(lum.begin(), lum.end());
        const float hi = lum[static_cast<std::size_t>(0.995 * (lum.size() - 1))];
        const float mid = lum[lum.size() / 2];
        EXPECT_GT(hi, 0.5f);
        EXPECT_LE(hi, 1.0f);
        EXPECT_NEAR(lum[static_cast<std::size_t>(0.999 * (lum.size() - 1))], 1.0f, 1e-3f);
        EXPECT_GT(mid, 0.2f / 2);  // the base range is 5:1: the median is not far below 1/5
        EXPECT_LT(mid, 1.0f);
    }
}

TEST(Durand02, ALowDynamicRangeImageIsNotExpanded) {
    // A 2:1 image with contrast 5: c = 1, so the output is the input over the base maximum.
    Image img(64, 48);
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = x < 32 ? 0.5f : 1.0f;
    const Image out = durand02(img, {.sigma_spatial = 4.0f, .sigma_range = 0.1f});
    EXPECT_NEAR(out.at(5, 5)[0] / out.at(60, 5)[0], 0.5f, 1e-3);
    EXPECT_NEAR(out.at(60, 40)[1], 1.0f, 1e-3);
}

TEST(Durand02, BlackAndEmptyImages) {
    Image black(10, 10);
    const Image out = durand02(black);
    for (float v : out.values()) EXPECT_EQ(v, 0.0f);
    EXPECT_TRUE(durand02(Image{}).empty());
}

}  // namespace
}  // namespace hdrtone::tmo
