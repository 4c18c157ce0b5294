// SPDX-License-Identifier: MIT
// TMQI on small cases worked out here from the definition (hdrtone/tmqi.hpp): the constants, the
// luminance rescale, the 2x2 reduce of odd sizes, the naturalness blocks and their zero padding,
// an 11x11 pair whose valid region is one pixel, constant images, and the input checks.

#include "hdrtone/tmqi.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "quality/tmqi_internal.hpp"

namespace hdrtone {
namespace {

using namespace tmqi_detail;

double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

Luma luma(int width, int height, std::vector<double> values) {
    return {width, height, std::move(values)};
}

Image grey(int width, int height, const std::vector<float>& values) {
    Image img(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c)
                img.at(x, y)[c] = values[static_cast<std::size_t>(y) * width + x];
    return img;
}

std::vector<std::uint8_t> grey_codes(const std::vector<int>& codes) {
    std::vector<std::uint8_t> rgb;
    for (int c : codes)
        for (int k = 0; k < 3; ++k) rgb.push_back(static_cast<std::uint8_t>(c));
    return rgb;
}

TEST(TmqiSteps, ConstantsOfThePaper) {
    // CSF(16) = 260 (0.0192 + 1.824) exp(-1.824^1.1), by hand.
    EXPECT_NEAR(csf(16), 260 * 1.8432 * std::exp(-std::pow(1.824, 1.1)), 1e-12);
    EXPECT_NEAR(visibility_threshold(1),
                128 / (1.4 * 260 * 0.1332 * std::exp(-std::pow(0.114, 1.1))), 1e-12);
    const auto& g = gaussian_taps();
    double sum = 0;
    for (double v : g) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-15);
    EXPECT_NEAR(g[4] / g[5], std::exp(-1 / 4.5), 1e-15);
    EXPECT_NEAR(g[0] / g[5], std::exp(-25 / 4.5), 1e-15);
    // The visibility mapping is Phi((sigma - tau) / (tau / 3)) (tabulated: within 1e-10), on a
    // fine sweep over the tabulated range and beyond it.
    double worst = 0;
    for (double sigma = 0; sigma < 6; sigma += 0.000731) {
        worst = std::max(worst, std::abs(visibility(sigma, 1.3) - phi((sigma - 1.3) / (1.3 / 3))));
    }
    EXPECT_LT(worst, 1e-10);
    EXPECT_EQ(visibility(0, 1.3), phi(-3));
    EXPECT_EQ(visibility(1e6, 1.3), 1.0);
    EXPECT_NEAR(combine(1, 1), 1.0, 1e-12);
    EXPECT_NEAR(combine(0.5, 0.25),
                0.8012 * std::pow(0.5, 0.3046) + 0.1988 * std::pow(0.25, 0.7088), 1e-15);
}

TEST(TmqiSteps, HdrLuminanceIsRescaledWithARoundedFactor) {
    Image img(3, 1);
    const float rgb[3][3] = {{1, 1, 1}, {2, 0, 0}, {0.5f, 3, 0.25f}};
    for (int x = 0; x < 3; ++x)
        for (int c = 0; c < 3; ++c) img.at(x, 0)[c] = rgb[x][c];
    const double y0 = 1.0, y1 = 0.2126 * 2, y2 = 0.2126 * 0.5 + 0.7152 * 3 + 0.0722 * 0.25;
    const double lo = y1, hi = y2;
    const double factor = std::round(4294967295.0 / (hi - lo));
    const Luma y = hdr_luminance(img);
    EXPECT_DOUBLE_EQ(y.values[0], factor * (y0 - lo));
    EXPECT_EQ(y.values[1], 0.0);
    EXPECT_DOUBLE_EQ(y.values[2], factor * (hi - lo));
    // The rounding of the factor shows: the maximum is not exactly 2^32 - 1.
    EXPECT_NE(y.values[2], 4294967295.0);
    // A constant image becomes 0; a non-finite value is refused with its position.
    EXPECT_EQ(hdr_luminance(grey(2, 2, {5, 5, 5, 5})).values, std::vector<double>(4, 0.0));
    Image bad = grey(4, 3, std::vector<float>(12, 1.0f));
    bad.at(2, 1)[1] = std::nanf("");
    try {
        hdr_luminance(bad);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("(2, 1)"), std::string::npos) << e.what();
    }
}

TEST(TmqiSteps, LdrLuminanceUsesTheCodeValues) {
    const std::vector<std::uint8_t> rgb{255, 0, 0, 10, 20, 30};
    const Luma y = ldr_luminance(rgb, 2, 1);
    EXPECT_DOUBLE_EQ(y.values[0], 0.2126 * 255);
    EXPECT_DOUBLE_EQ(y.values[1], 0.2126 * 10 + 0.7152 * 20 + 0.0722 * 30);
}

TEST(TmqiSteps, ReduceHalfOfOddSizes) {
    // 3x3 -> 2x2: the last row and column are averaged with themselves.
    const Luma in = luma(3, 3, {1, 2, 3, 4, 5, 6, 7, 8, 9});
    const Luma out = reduce_half(in);
    ASSERT_EQ(out.width, 2);
    ASSERT_EQ(out.height, 2);
    EXPECT_DOUBLE_EQ(out.values[0], (1 + 2 + 4 + 5) / 4.0);
    EXPECT_DOUBLE_EQ(out.values[1], (3 + 3 + 6 + 6) / 4.0);
    EXPECT_DOUBLE_EQ(out.values[2], (7 + 8 + 7 + 8) / 4.0);
    EXPECT_DOUBLE_EQ(out.values[3], 9.0);
    // 5x2 -> 3x1.
    const Luma wide = reduce_half(luma(5, 2, {1, 2, 3, 4, 5, 10, 20, 30, 40, 50}));
    ASSERT_EQ(wide.width, 3);
    ASSERT_EQ(wide.height, 1);
    EXPECT_DOUBLE_EQ(wide.values[0], (1 + 2 + 10 + 20) / 4.0);
    EXPECT_DOUBLE_EQ(wide.values[1], (3 + 4 + 30 + 40) / 4.0);
    EXPECT_DOUBLE_EQ(wide.values[2], (5 + 5 + 50 + 50) / 4.0);
}

// The standard deviation (n - 1) of a block given its real values; the rest of the 121 are 0.
double block_sd(const std::vector<double>& real) {
    double mean = 0;
    for (double v : real) mean += v;
    mean /= 121;
    double ss = (121 - static_cast<double>(real.size())) * mean * mean;
    for (double v : real) ss += (v - mean) * (v - mean);
    return std::sqrt(ss / 120);
}

TEST(TmqiSteps, NaturalnessBlocksArePaddedWithZeros) {
    // 12x11: one full block (columns 0-10) and one block with one real column (column 11) and
    // 110 padded zeros. Each block's deviation counts once per real pixel: 121 and 11 times.
    const int width = 12, height = 11;
    std::vector<double> v(static_cast<std::size_t>(width) * height);
    std::vector<double> full, edge;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double value = (x * 7 + y * 13) % 256;
            v[static_cast<std::size_t>(y) * width + x] = value;
            (x < 11 ? full : edge).push_back(value);
        }
    const Naturalness n = naturalness(luma(width, height, v));
    double total = 0;
    for (double x : v) total += x;
    EXPECT_NEAR(n.mean, total / 132, 1e-12);
    const double c = (121 * block_sd(full) + 11 * block_sd(edge)) / 132;
    EXPECT_NEAR(n.contrast, c, 1e-12);
    EXPECT_NEAR(n.p_m, std::exp(-std::pow(n.mean - 115.94, 2) / (2 * 27.99 * 27.99)), 1e-15);
    // Beta(x; 4.4, 10.1) / Beta(mode; 4.4, 10.1), the Beta function written out with lgamma.
    auto beta_pdf = [](double x) {
        const double a = 4.4, b = 10.1;
        return std::exp((a - 1) * std::log(x) + (b - 1) * std::log(1 - x) + std::lgamma(a + b) -
                        std::lgamma(a) - std::lgamma(b));
    };
    EXPECT_NEAR(n.p_c, beta_pdf(c / 64.29) / beta_pdf(3.4 / 12.5), 1e-12);
    EXPECT_NEAR(n.n, n.p_m * n.p_c, 1e-15);
    // A constant image has zero contrast: N = 0.
    EXPECT_EQ(naturalness(luma(11, 11, std::vector<double>(121, 100.0))).n, 0.0);
}

TEST(Tmqi, ElevenByElevenHasOneValidPixel) {
    // The window covers the whole image; every coarser scale is too small, so S = S_16.
    std::vector<float> hdr_values(121);
    std::vector<int> codes(121);
    for (int i = 0; i < 121; ++i) {
        hdr_values[i] = static_cast<float>(1 + (i * 37) % 11 + (i / 11));
        codes[i] = (i * 53) % 256;
    }
    const Image hdr = grey(11, 11, hdr_values);
    const auto ldr = grey_codes(codes);

    // By the formula: the 2-D window, centred moments of the one window.
    double lo = 1e30, hi = -1e30;
    for (float v : hdr_values) {
        lo = std::min<double>(lo, v);
        hi = std::max<double>(hi, v);
    }
    const double factor = std::round(4294967295.0 / (hi - lo));
    const auto& g = gaussian_taps();
    double mh = 0, ml = 0;
    for (int i = 0; i < 121; ++i) {
        const double w = g[i / 11] * g[i % 11];
        mh += w * factor * (hdr_values[i] - lo);
        ml += w * codes[i];
    }
    double vh = 0, vl = 0, cov = 0;
    for (int i = 0; i < 121; ++i) {
        const double w = g[i / 11] * g[i % 11];
        const double dh = factor * (hdr_values[i] - lo) - mh, dl = codes[i] - ml;
        vh += w * dh * dh;
        vl += w * dl * dl;
        cov += w * dh * dl;
    }
    const double tau = 128 / (1.4 * csf(16));
    const double sh = std::sqrt(vh), sl = std::sqrt(vl);
    const double ph = phi((sh - tau) / (tau / 3)), pl = phi((sl - tau) / (tau / 3));
    const double s =
        (2 * ph * pl + 0.01) / (ph * ph + pl * pl + 0.01) * (cov + 10) / (sh * sl + 10);

    std::vector<float> map;
    const TmqiResult r = tmqi(hdr, ldr, &map);
    EXPECT_EQ(r.scale_count, 1);
    EXPECT_NEAR(r.s_scales[0], s, 1e-12);
    for (int k = 1; k < 5; ++k) EXPECT_TRUE(std::isnan(r.s_scales[k])) << k;
    EXPECT_NEAR(r.s, s, 1e-12);
    EXPECT_NEAR(r.n, naturalness(ldr_luminance(ldr, 11, 11)).n, 1e-15);
    EXPECT_NEAR(r.q, 0.8012 * std::pow(s, 0.3046) + 0.1988 * std::pow(r.n, 0.7088), 1e-12);
    // The map: the one valid value replicated over the whole image.
    ASSERT_EQ(map.size(), 121u);
    for (float m : map) EXPECT_EQ(m, static_cast<float>(r.s_scales[0]));
}

TEST(Tmqi, ConstantImagesHaveExactlyZeroDeviation) {
    // HDR constant (so Y = 0) and LDR constant: sigma = 0 on both sides, sigma' = Phi(-3), and
    // s = (2 Phi(-3)^2 + 0.01) / (2 Phi(-3)^2 + 0.01) * 10 / 10 = 1 at every scale.
    const int size = 176;  // 16 whole naturalness blocks: zero contrast
    const Image hdr = grey(size, size, std::vector<float>(size * size, 3.0f));
    const auto ldr = grey_codes(std::vector<int>(size * size, 118));
    const TmqiResult r = tmqi(hdr, ldr);
    EXPECT_EQ(r.scale_count, 5);
    for (double sf : r.s_scales) EXPECT_DOUBLE_EQ(sf, 1.0);
    EXPECT_DOUBLE_EQ(r.s, 1.0);
    EXPECT_EQ(r.n, 0.0);  // zero contrast
    EXPECT_NEAR(r.q, 0.8012, 1e-12);

    // A bright constant HDR region next to a ramp: a constant window far from 0 (Y ~ 2^32) still
    // has exactly zero deviation, so with a textured LDR there s = first factor with sigma'_h =
    // Phi(-3) (computed here) and the covariance term is exactly 10 / 10.
    const int w = 40, h = 20;
    std::vector<float> v(static_cast<std::size_t>(w) * h);
    std::vector<int> codes(v.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            v[static_cast<std::size_t>(y) * w + x] = x < 20 ? 1000.0f : static_cast<float>(x - 20);
            codes[static_cast<std::size_t>(y) * w + x] = (x * 31 + y * 17) % 256;
        }
    std::vector<float> map;
    tmqi(grey(w, h, v), grey_codes(codes), &map);
    const Luma l = ldr_luminance(grey_codes(codes), w, h);
    const auto& g = gaussian_taps();
    const double tau = visibility_threshold(16);
    for (int y0 = 0; y0 < h - 10; ++y0) {
        const int x0 = 3;  // window columns 3..13: inside the constant part
        double ml = 0;
        for (int i = 0; i < 11; ++i)
            for (int j = 0; j < 11; ++j) ml += g[i] * g[j] * l.values[(y0 + i) * w + x0 + j];
        double vl = 0;
        for (int i = 0; i < 11; ++i)
            for (int j = 0; j < 11; ++j)
                vl += g[i] * g[j] * std::pow(l.values[(y0 + i) * w + x0 + j] - ml, 2);
        const double ph = phi(-3), pl = phi((std::sqrt(vl) - tau) / (tau / 3));
        const double s = (2 * ph * pl + 0.01) / (ph * ph + pl * pl + 0.01);
        EXPECT_NEAR(map[static_cast<std::size_t>(y0 + 5) * w + x0 + 5], s, 1e-6) << y0;
    }
}

TEST(Tmqi, MapBorderReplicatesTheNearestValidValue) {
    const int w = 30, h = 24;
    std::vector<float> v(static_cast<std::size_t>(w) * h);
    std::vector<int> codes(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        v[i] = static_cast<float>(1 + (i * 7919) % 101);
        codes[i] = static_cast<int>((i * 104729) % 256);
    }
    std::vector<float> map;
    tmqi(grey(w, h, v), grey_codes(codes), &map);
    ASSERT_EQ(map.size(), static_cast<std::size_t>(w) * h);
    auto at = [&](int x, int y) { return map[static_cast<std::size_t>(y) * w + x]; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            EXPECT_EQ(at(x, y), at(std::clamp(x, 5, w - 6), std::clamp(y, 5, h - 6)))
                << x << "," << y;
    // Not all the same: the valid values vary.
    EXPECT_NE(at(5, 5), at(w - 6, h - 6));
}

TEST(Tmqi, RefusesBadInputs) {
    const Image hdr = grey(12, 12, std::vector<float>(144, 1.0f));
    EXPECT_THROW(tmqi(hdr, Image(12, 11)), std::invalid_argument);
    EXPECT_THROW(tmqi(hdr, std::vector<std::uint8_t>(3 * 143)), std::invalid_argument);
    EXPECT_THROW(tmqi(grey(10, 12, std::vector<float>(120, 1.0f)), Image(10, 12)),
                 std::invalid_argument);
    EXPECT_THROW(tmqi(grey(12, 10, std::vector<float>(120, 1.0f)), std::vector<std::uint8_t>(360)),
                 std::invalid_argument);
    Image ldr(12, 12);
    ldr.at(3, 4)[2] = 0.5f;  // 127.5 / 255: not a code value
    try {
        tmqi(hdr, ldr);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("(3, 4), channel 2"), std::string::npos) << e.what();
    }
    ldr.at(3, 4)[2] = 1.5f;
    EXPECT_THROW(tmqi(hdr, ldr), std::invalid_argument);
    ldr.at(3, 4)[2] = std::nanf("");
    EXPECT_THROW(tmqi(hdr, ldr), std::invalid_argument);
    ldr.at(3, 4)[2] = -1.0f / 255;
    EXPECT_THROW(tmqi(hdr, ldr), std::invalid_argument);
    // Two bad values: the message names the first in row-major order.
    ldr.at(3, 4)[2] = 0.5f;
    ldr.at(11, 2)[0] = 0.3f;
    try {
        tmqi(hdr, ldr);
        FAIL() << "no exception";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("(11, 2), channel 0"), std::string::npos) << e.what();
    }
    ldr.at(11, 2)[0] = 0.0f;
    ldr.at(3, 4)[2] = 128.0f / 255.0f;  // as an 8-bit file loads
    EXPECT_NO_THROW(tmqi(hdr, ldr));
    EXPECT_EQ(ldr_code_values(ldr)[3 * (4 * 12 + 3) + 2], 128);
}

TEST(Tmqi, ImageAndCodeOverloadsAgree) {
    // A pair big enough for all five scales and odd-sized at every reduce: 173 -> 87 -> 44 -> 22
    // -> 11.
    const int w = 173, h = 181;
    Image hdr(w, h), ldr(w, h);
    std::vector<std::uint8_t> codes(3 * static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const double v = std::exp(4 * std::sin(0.05 * x + c) * std::cos(0.07 * y)) *
                                 (1 + ((x * 7 + y * 3) % 5) * 0.1);
                hdr.at(x, y)[c] = static_cast<float>(v);
                const int code = static_cast<int>(255 * v / (1 + v));
                codes[3 * (static_cast<std::size_t>(y) * w + x) + c] =
                    static_cast<std::uint8_t>(code);
                ldr.at(x, y)[c] = code / 255.0f;
            }
    std::vector<float> map_a, map_b;
    const TmqiResult a = tmqi(hdr, ldr, &map_a);
    const TmqiResult b = tmqi(hdr, codes, &map_b);
    EXPECT_EQ(a.scale_count, 5);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.s_scales, b.s_scales);
    EXPECT_EQ(a.n, b.n);
    EXPECT_EQ(map_a, map_b);
    EXPECT_EQ(ldr_code_values(ldr), codes);
    // The streamed scales agree with the plane path of the same definition.
    const Luma hl = hdr_luminance(hdr), ll = ldr_luminance(codes, w, h);
    std::vector<float> valid;
    EXPECT_EQ(structural_fidelity(hl, ll, 16, &valid), a.s_scales[0]);
    EXPECT_EQ(valid[0], map_a[0]);
    const Luma h1 = reduce_half(hl), l1 = reduce_half(ll);
    EXPECT_EQ(structural_fidelity(h1, l1, 8, nullptr), a.s_scales[1]);
    EXPECT_EQ(structural_fidelity(reduce_half(h1), reduce_half(l1), 4, nullptr), a.s_scales[2]);
    EXPECT_EQ(naturalness(ll).n, a.n);
    // S is the weighted product of the five.
    double s = 1;
    for (int k = 0; k < 5; ++k) s *= std::pow(a.s_scales[k], scale_weights[k]);
    EXPECT_NEAR(a.s, s, 1e-14);
}

TEST(Tmqi, QuantiseMatchesAnEightBitWriter) {
    Image img(4, 1);
    const float values[12] = {0.0f, 1.0f,   0.5f,   -1.0f,      2.0f,  std::nanf(""),
                              0.2f, 0.998f, 0.001f, 1.0f / 255, 0.25f, 0.75f};
    for (int i = 0; i < 12; ++i) img.values()[i] = values[i];
    const auto q = quantise_8bit(img);
    const int expected[12] = {0, 255, 128, 0, 255, 0, 51, 254, 0, 1, 64, 191};
    for (int i = 0; i < 12; ++i) EXPECT_EQ(q[i], expected[i]) << i;
}

}  // namespace
}  // namespace hdrtone
