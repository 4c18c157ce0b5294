// SPDX-License-Identifier: MIT
// TMQI's fast path against a straightforward double-precision implementation of the same
// definition written here (direct 11x11 window sums with centred moments at every valid pixel,
// per-pixel block lookup for the naturalness), on real images of the shared data folder
// tone-mapped by several operators; and bit-identical results at 1 and 4 threads.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hdrtone/color.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/tmo/basic.hpp"
#include "hdrtone/tmo/drago03.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmqi.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

struct Plane {
    int width, height;
    std::vector<double> v;
    double at(int x, int y) const { return v[static_cast<std::size_t>(y) * width + x]; }
};

struct Reference {
    double q, s, n;
    double s_scales[5];
};

double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

Reference reference_tmqi(const Image& hdr, const std::vector<std::uint8_t>& ldr) {
    const int w = hdr.width(), h = hdr.height();
    Plane ph{w, h, std::vector<double>(static_cast<std::size_t>(w) * h)};
    Plane pl = ph;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const auto p = hdr.at(x, y);
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            ph.v[i] = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            pl.v[i] = 0.2126 * ldr[3 * i] + 0.7152 * ldr[3 * i + 1] + 0.0722 * ldr[3 * i + 2];
        }
    const double lo = *std::min_element(ph.v.begin(), ph.v.end());
    const double hi = *std::max_element(ph.v.begin(), ph.v.end());
    const double factor = std::round(4294967295.0 / (hi - lo));
    for (double& y : ph.v) y = factor * (y - lo);

    // Naturalness: for every pixel, the deviation of its zero-padded 11x11 block.
    double mean = 0;
    for (double y : pl.v) mean += y;
    mean /= static_cast<double>(w) * h;
    const int bw = (w + 10) / 11, bh = (h + 10) / 11;
    std::vector<double> block_sd(static_cast<std::size_t>(bw) * bh);
    for (int by = 0; by < bh; ++by)
        for (int bx = 0; bx < bw; ++bx) {
            double vals[121];
            for (int i = 0; i < 121; ++i) {
                const int x = bx * 11 + i % 11, y = by * 11 + i / 11;
                vals[i] = x < w && y < h ? pl.at(x, y) : 0.0;
            }
            double m = 0;
            for (double v : vals) m += v / 121;
            double ss = 0;
            for (double v : vals) ss += (v - m) * (v - m);
            block_sd[static_cast<std::size_t>(by) * bw + bx] = std::sqrt(ss / 120);
        }
    double c = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) c += block_sd[static_cast<std::size_t>(y / 11) * bw + x / 11];
    c /= static_cast<double>(w) * h;
    const double pm = std::exp(-(mean - 115.94) * (mean - 115.94) / (2 * 27.99 * 27.99));
    auto beta = [](double x) {
        return std::exp(3.4 * std::log(x) + 9.1 * std::log(1 - x) + std::lgamma(14.5) -
                        std::lgamma(4.4) - std::lgamma(10.1));
    };
    const double pc = c / 64.29 > 0 && c / 64.29 < 1 ? beta(c / 64.29) / beta(3.4 / 12.5) : 0.0;

    // Structural fidelity.
    double g[11], gsum = 0;
    for (int k = 0; k < 11; ++k) gsum += g[k] = std::exp(-(k - 5.0) * (k - 5.0) / 4.5);
    double win[11][11], wsum = 0;
    for (int i = 0; i < 11; ++i)
        for (int j = 0; j < 11; ++j) wsum += win[i][j] = g[i] * g[j];
    for (auto& row : win)
        for (double& v : row) v /= wsum;
    const double freq[5] = {16, 8, 4, 2, 1};
    const double weights[5] = {0.0448, 0.2856, 0.3001, 0.2363, 0.1333};
    Reference r{};
    double s_total = 1;
    for (int scale = 0; scale < 5; ++scale) {
        if (scale > 0) {
            auto reduce = [](const Plane& in) {
                Plane out{(in.width + 1) / 2, (in.height + 1) / 2, {}};
                for (int y = 0; y < out.height; ++y)
                    for (int x = 0; x < out.width; ++x) {
                        double sum = 0;
                        for (int dy = 0; dy < 2; ++dy)
                            for (int dx = 0; dx < 2; ++dx)
                                sum += in.at(std::min(2 * x + dx, in.width - 1),
                                             std::min(2 * y + dy, in.height - 1));
                        out.v.push_back(sum / 4);
                    }
                return out;
            };
            ph = reduce(ph);
            pl = reduce(pl);
        }
        const double f = freq[scale];
        const double csf = 100 * 2.6 * (0.0192 + 0.114 * f) * std::exp(-std::pow(0.114 * f, 1.1));
        const double tau = 128 / (1.4 * csf);
        double sum = 0;
        for (int y = 0; y + 11 <= ph.height; ++y)
            for (int x = 0; x + 11 <= ph.width; ++x) {
                double mh = 0, ml = 0;
                for (int i = 0; i < 11; ++i)
                    for (int j = 0; j < 11; ++j) {
                        mh += win[i][j] * ph.at(x + j, y + i);
                        ml += win[i][j] * pl.at(x + j, y + i);
                    }
                double vh = 0, vl = 0, cov = 0;
                for (int i = 0; i < 11; ++i)
                    for (int j = 0; j < 11; ++j) {
                        const double dh = ph.at(x + j, y + i) - mh, dl = pl.at(x + j, y + i) - ml;
                        vh += win[i][j] * dh * dh;
                        vl += win[i][j] * dl * dl;
                        cov += win[i][j] * dh * dl;
                    }
                const double sh = std::sqrt(std::max(0.0, vh)), sl = std::sqrt(std::max(0.0, vl));
                const double a = phi((sh - tau) / (tau / 3)), b = phi((sl - tau) / (tau / 3));
                sum += (2 * a * b + 0.01) / (a * a + b * b + 0.01) * (cov + 10) / (sh * sl + 10);
            }
        r.s_scales[scale] = sum / ((ph.width - 10.0) * (ph.height - 10.0));
        s_total *= std::pow(r.s_scales[scale], weights[scale]);
    }
    r.s = s_total;
    r.n = pm * pc;
    r.q = 0.8012 * std::pow(r.s, 0.3046) + 0.1988 * std::pow(r.n, 0.7088);
    return r;
}

// 8-bit sRGB-encoded result of a display-linear operator output.
std::vector<std::uint8_t> encode_8bit(Image display_linear) {
    for (float& v : display_linear.values()) v = encode_srgb(std::clamp(v, 0.0f, 1.0f));
    return quantise_8bit(display_linear);
}

struct Case {
    const char* name;
    std::function<std::vector<std::uint8_t>(const Image&)> ldr;
};

const std::vector<Case>& cases() {
    static const std::vector<Case> list{
        {"reinhard02", [](const Image& img) { return encode_8bit(tmo::reinhard02(img)); }},
        {"reinhard02_local",
         [](const Image& img) { return encode_8bit(tmo::reinhard02(img, {.local = true})); }},
        {"drago03", [](const Image& img) { return encode_8bit(tmo::drago03(img)); }},
        // clamp_gamma's output is already display-encoded (gamma 2.2): quantised as it is.
        {"clamp_gamma", [](const Image& img) { return quantise_8bit(tmo::clamp_gamma(img)); }},
    };
    return list;
}

class TmqiReference : public ::testing::TestWithParam<const char*> {};

TEST_P(TmqiReference, FastPathAgreesWithDirectDoubleSums) {
    const Image hdr = read_image(test::data_file(std::string("hdr/") + GetParam())).image;
    for (const Case& c : cases()) {
        const auto ldr = c.ldr(hdr);
        const TmqiResult fast = tmqi(hdr, ldr);
        const Reference ref = reference_tmqi(hdr, ldr);
        EXPECT_NEAR(fast.q, ref.q, 0.002) << c.name;
        EXPECT_NEAR(fast.s, ref.s, 0.002) << c.name;
        EXPECT_NEAR(fast.n, ref.n, 0.005) << c.name;
        for (int k = 0; k < 5; ++k)
            EXPECT_NEAR(fast.s_scales[k], ref.s_scales[k], 0.002) << c.name << " " << k;
        // How close it really is (the tolerances above are the requirement).
        std::printf("%-28s %-17s Q %.6f S %.6f N %.6f | dQ %.1e dS %.1e dN %.1e\n", GetParam(),
                    c.name, fast.q, fast.s, fast.n, fast.q - ref.q, fast.s - ref.s, fast.n - ref.n);
        EXPECT_GT(fast.q, 0.0);
        EXPECT_LE(fast.q, 1.0);
    }
}

INSTANTIATE_TEST_SUITE_P(RealImages, TmqiReference,
                         ::testing::Values("mpi_atrium_3.hdr", "kiara_1_dawn_1k.hdr",
                                           "studio_small_03_1k.hdr", "forest_slope_1k.hdr"));

TEST(TmqiReferenceSynthetic, NearFlatBrightRegionsAndConstantPatches) {
    // A bright region with relative variations of 1e-6 (E[h^2] - mu^2 loses everything in
    // double without the offset), constant patches at several levels, and a textured LDR.
    const int w = 190, h = 170;
    Image hdr(w, h);
    std::vector<std::uint8_t> ldr(3 * static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const unsigned hash =
                (static_cast<unsigned>(x) * 73856093u) ^ (static_cast<unsigned>(y) * 19349663u);
            float v = 1000.0f * (1.0f + 1e-6f * static_cast<float>(hash % 16));
            if (x < 40) v = 0.25f;                        // constant, dark
            if (y > 120 && x > 100) v = 1000.0f;          // constant, bright
            if (x >= 40 && x < 60) v = 1.0f + 0.01f * x;  // ramp
            for (int c = 0; c < 3; ++c) {
                hdr.at(x, y)[c] = v;
                ldr[3 * (static_cast<std::size_t>(y) * w + x) + c] =
                    static_cast<std::uint8_t>((hash >> 8) % 256);
            }
        }
    const TmqiResult fast = tmqi(hdr, ldr);
    const Reference ref = reference_tmqi(hdr, ldr);
    // Measured here: 1.5e-8 at worst (the real images above agree to 1e-9); the requirement
    // is 0.002.
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(fast.s_scales[k], ref.s_scales[k], 1e-7) << k;
    EXPECT_NEAR(fast.q, ref.q, 1e-7);
}

TEST(TmqiThreads, BitIdenticalAtOneAndFourThreads) {
    const Image hdr = read_image(test::data_file("hdr/adams_place_bridge_1k.hdr")).image;
    const auto ldr = encode_8bit(tmo::reinhard02(hdr, {.local = true}));
    set_thread_limit(1);
    std::vector<float> map1, map4;
    const TmqiResult one = tmqi(hdr, ldr, &map1);
    set_thread_limit(4);
    const TmqiResult four = tmqi(hdr, ldr, &map4);
    set_thread_limit(0);
    EXPECT_EQ(one.q, four.q);
    EXPECT_EQ(one.s, four.s);
    EXPECT_EQ(one.n, four.n);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(one.s_scales[k], four.s_scales[k]) << k;
    EXPECT_EQ(map1, map4);
}

}  // namespace
}  // namespace hdrtone
