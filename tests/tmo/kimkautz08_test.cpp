// SPDX-License-Identifier: MIT
// kimkautz08 against a straightforward implementation of the paper's equations written here
// (double precision, std::sort for the percentiles), on real images; hand-computed values on a
// small image; properties.

#include "hdrtone/tmo/kimkautz08.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/fast_math.hpp"
#include "core/select.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {
namespace {

double y709(std::span<const float, 3> p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

// Eqs. 6-8 and the 1 %-99 % stretch, pixel by pixel; returns the output luminance of each pixel.
std::vector<double> reference(const Image& img, double c1, double c2) {
    std::vector<double> l;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) l.push_back(std::log(y709(img.at(x, y)) + 1e-6));
    double mu = 0;
    for (double v : l) mu += v;
    mu /= l.size();
    const double d0 = *std::max_element(l.begin(), l.end()) - *std::min_element(l.begin(), l.end());
    const double k1 = std::log(300.0 / 0.3) / d0, sigma = d0 / c1;
    std::vector<double> ld;
    for (double v : l) {
        const double w = std::exp(-(v - mu) * (v - mu) / (2 * sigma * sigma));
        ld.push_back(std::exp(c2 * ((1 - k1) * w + k1) * (v - mu) + mu));
    }
    std::vector<double> sorted = ld;
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[static_cast<std::size_t>(0.01 * sorted.size())];
    const double hi = sorted[static_cast<std::size_t>(0.99 * sorted.size())];
    for (double& v : ld) v = std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    return ld;
}

TEST(KimKautz08, MatchesStraightforwardImplementation) {
    for (const char* name : {"hdr/mpi_atrium_3.hdr", "hdr/forest_slope_1k.hdr"}) {
        const Image img = read_image(test::data_file(name)).image;
        for (const auto& [c1, c2] : {std::pair{3.0f, 0.5f}, std::pair{1.0f, 1.2f}}) {
            const std::vector<double> ref = reference(img, c1, c2);
            const Image out = kimkautz08(img, {.c1 = c1, .c2 = c2});
            double worst = 0;
            for (int y = 0, i = 0; y < img.height(); ++y)
                for (int x = 0; x < img.width(); ++x, ++i) {
                    const double lin = y709(img.at(x, y));
                    if (!(lin > 0)) continue;
                    for (int c = 0; c < 3; ++c)  // plain ratio
                        worst = std::max(worst, std::abs(out.at(x, y)[c] - img.at(x, y)[c] * ref[i] / lin));
                }
            EXPECT_LT(worst, 2e-4) << name << " c1 " << c1 << " c2 " << c2;
        }
    }
}

TEST(KimKautz08, HandComputedSmallImage) {
    // 200 grey pixels, 100 at e^-2 and 100 at e^2 (l = -2, 2 up to the 1e-6): mu = 0, d0 = 4,
    // k1 = ln(1000) / 4, sigma = 4 / 3, w = exp(-4 / (2 * 16 / 9)) = exp(-9 / 8) at both.
    // L_d = exp(+-2 c2 k2); the 1st and 99th percentiles are the two levels: 0 and 1.
    Image img(200, 1);
    for (int x = 0; x < 200; ++x)
        for (int c = 0; c < 3; ++c) img.at(x, 0)[c] = x < 100 ? std::exp(-2.0f) : std::exp(2.0f);
    // one mid pixel at l = 0.5 moves the stretch by a known amount
    img.at(150, 0)[0] = img.at(150, 0)[1] = img.at(150, 0)[2] = std::exp(0.5f);
    const Image out = kimkautz08(img, {.c1 = 3.0f, .c2 = 0.5f});
    EXPECT_NEAR(out.at(0, 0)[1], 0.0f, 1e-6);
    EXPECT_NEAR(out.at(199, 0)[1], 1.0f, 1e-6);
    // mu = 0.5 / 200 (with 99 pixels at 2): recompute the mid pixel's value by hand
    const double mu = (100 * -2.0 + 99 * 2.0 + 0.5) / 200, d0 = 4.0, k1 = std::log(1000.0) / d0, s = d0 / 3.0;
    auto ld = [&](double l) {
        const double w = std::exp(-(l - mu) * (l - mu) / (2 * s * s));
        return std::exp(0.5 * ((1 - k1) * w + k1) * (l - mu) + mu);
    };
    const double expect = (ld(0.5) - ld(-2.0)) / (ld(2.0) - ld(-2.0));
    EXPECT_NEAR(out.at(150, 0)[1], expect, 2e-5);
}

TEST(KimKautz08, RangeAndThreads) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    set_thread_limit(1);
    const Image a = kimkautz08(img);
    set_thread_limit(3);
    const Image b = kimkautz08(img);
    set_thread_limit(0);
    EXPECT_TRUE(a == b);
    std::size_t white = 0, black = 0, n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x, ++n) {
            const double l = y709(a.at(x, y));
            ASSERT_TRUE(std::isfinite(l));
            ASSERT_LE(l, 1.0 + 1e-5);
            white += l >= 1.0 - 1e-6;
            black += l <= 1e-6;
        }
    // about 1 % of the pixels at each end (ties at the percentile values included)
    EXPECT_GT(white, n / 200);
    EXPECT_LT(white, n / 50);
    EXPECT_GT(black, n / 200);
    EXPECT_LT(black, n / 50);
    EXPECT_TRUE(kimkautz08(Image{}).empty());
}

// The split's statistics over the whole image: every pass of its gatherer (counted in *passes),
// keeping the luminance of images of up to keep_limit pixels.
std::vector<double> split_stats(const Image& img, const KimKautz08Params& p, std::uint64_t keep_limit, int* passes) {
    auto g = kimkautz08_gatherer(p, keep_limit);
    g->add_rows(img);
    for (*passes = 1; g->next_pass(); ++*passes) g->add_rows(img);
    return g->finish();
}

// The in-memory computation the split replaces: the plane of L_d (the operator's arithmetic:
// core/fast_math.hpp's double logarithm and exponentials of the float luminance) and
// kth_smallest over it.
std::vector<double> plane_stats(const Image& img, const KimKautz08Params& p) {
    using fast_math_detail::clamp_exponent, fast_math_detail::exp2_wide, fast_math_detail::log2_wide;
    constexpr double ln2 = 0.69314718055994531, log2e = 1.4426950408889634;
    const std::vector<float> lum = luminance_plane(img);
    const auto log_of = [](float v) { return log2_wide(static_cast<double>(v) + kimkautz08_delta) * ln2; };
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    for (float v : lum) {
        const double l = log_of(v);
        sum += l;
        lo = std::min(lo, l);
        hi = std::max(hi, l);
    }
    const double mu = sum / static_cast<double>(lum.size()), d0 = hi - lo;
    const double k1 = d0 > 0 ? std::log(kimkautz08_display_max / kimkautz08_display_min) / d0 : 1.0;
    const double sigma = d0 / p.c1, inv = sigma > 0 ? log2e / (2.0 * sigma * sigma) : 0.0;
    std::vector<float> ld(lum.size());
    for (std::size_t i = 0; i < lum.size(); ++i) {
        const double d = log_of(lum[i]) - mu;
        const double k2 = (1.0 - k1) * exp2_wide(clamp_exponent(-d * d * inv)) + k1;
        ld[i] = static_cast<float>(exp2_wide(clamp_exponent((static_cast<double>(p.c2) * k2 * d + mu) * log2e)));
    }
    const std::size_t ranks[2] = {std::min(ld.size() - 1, static_cast<std::size_t>(0.01 * ld.size())),
                                  std::min(ld.size() - 1, static_cast<std::size_t>(0.99 * ld.size()))};
    float bounds[2] = {};
    kth_smallest(ld, ranks, bounds);
    return {bounds[0], bounds[1]};
}

TEST(KimKautz08, SplitPercentilesAreTheExactOrderStatistics) {
    // Real images, a flat one (every L_d equal), two levels (the percentiles' buckets differ
    // or coincide), a 1-pixel one, and a flat one too big for the collected values; at 1 and 3
    // threads.
    std::vector<Image> images;
    images.push_back(read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image);
    images.push_back(read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image);
    images.emplace_back(64, 48);
    for (float& v : images.back().values()) v = 0.25f;
    images.emplace_back(300, 7);
    for (int y = 0; y < 7; ++y)
        for (int x = 0; x < 300; ++x)
            for (int c = 0; c < 3; ++c) images.back().at(x, y)[c] = x % 3 == 0 ? 0.0f : 1.0f + 1e-3f * y;
    images.emplace_back(1, 1);
    images.back().at(0, 0)[1] = 2.0f;
    // More values in the guessed buckets than the histogram pass collects: the second pass.
    images.emplace_back(1100, 1000);
    for (float& v : images.back().values()) v = 0.25f;
    for (const KimKautz08Params p : {KimKautz08Params{}, KimKautz08Params{.c1 = 0.7f, .c2 = 1.3f}}) {
        for (std::size_t i = 0; i < images.size(); ++i) {
            const std::vector<double> want = plane_stats(images[i], p);
            for (int threads : {1, 3}) {
              // The luminance kept (one pass), and not kept (the streamed passes).
              for (const std::uint64_t keep : {kimkautz08_keep_limit, std::uint64_t{0}}) {
                set_thread_limit(threads);
                int passes = 0;
                const std::vector<double> got = split_stats(images[i], p, keep, &passes);
                if (keep > 0) {
                    EXPECT_EQ(passes, 1) << "image " << i;
                }
                // The histogram pass collects the values of the real images' percentiles (the
                // curve rises there); the big flat image has too many of them.
                if (keep == 0 && (i == 0 || i == 1)) {
                    EXPECT_EQ(passes, 2) << "image " << i;
                }
                if (keep == 0 && i + 1 == images.size()) {
                    EXPECT_EQ(passes, 3);
                }
                ASSERT_EQ(got.size(), 5u);
                EXPECT_EQ(got[3], want[0]) << "image " << i << ", " << threads << " threads, c1 " << p.c1 << ", keep " << keep;
                EXPECT_EQ(got[4], want[1]) << "image " << i << ", " << threads << " threads, c1 " << p.c1 << ", keep " << keep;
              }
            }
            set_thread_limit(0);
        }
    }
}

}  // namespace
}  // namespace hdrtone::tmo
