// SPDX-License-Identifier: MIT
// Ashikhmin 2002 against a straightforward implementation of the paper's equations written
// here: a direct 2-D Gaussian convolution in double for every scale (mirrored borders, kernel
// to 5 sigma), the scale selection per pixel, the capacity curve, eq. 2 and eq. 4, on
// downscaled real images; golden values of the capacity curve computed by hand; properties.

#include "hdrtone/tmo/ashikhmin02.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/gaussian.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/dense_reference.hpp"
#include "support/test_support.hpp"
#include "tmo/color_transfer.hpp"

namespace hdrtone::tmo {
namespace {

double capacity(double l) {  // eq. 3, written out again
    if (l < 0.0034) return l / 0.0014;
    if (l < 1) return 2.4483 + std::log(l / 0.0034) / 0.4027;
    if (l < 7.2444) return 16.5630 + (l - 1) / 0.4027;
    return 32.0693 + std::log(l / 7.2444) / 0.0556;
}

double tvi(double l) {  // 1 / C'(l), from the derivative of each piece of eq. 3
    if (l < 0.0034) return 0.0014;
    if (l < 1) return 0.4027 * l;
    if (l < 7.2444) return 0.4027;
    return 0.0556 * l;
}

// The Gaussian of standard deviation s by direct summation (mirrored borders, kernel to 5 s),
// along x then along y (the 2-D Gaussian is separable, so this is the same sum).
std::vector<double> direct_gaussian(const std::vector<float>& lum, int w, int h, double s) {
    const int r = static_cast<int>(std::ceil(5 * s));
    std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
    double sum = 0;
    for (int i = -r; i <= r; ++i)
        sum += k[static_cast<std::size_t>(i + r)] = std::exp(-(i * i) / (2 * s * s));
    for (double& v : k) v /= sum;
    std::vector<double> tmp(lum.size()), out(lum.size());
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double a = 0;
            for (int i = -r; i <= r; ++i)
                a += k[static_cast<std::size_t>(i + r)] *
                     lum[static_cast<std::size_t>(y) * w + mirror_index(x + i, w)];
            tmp[static_cast<std::size_t>(y) * w + x] = a;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double a = 0;
            for (int j = -r; j <= r; ++j)
                a += k[static_cast<std::size_t>(j + r)] *
                     tmp[static_cast<std::size_t>(mirror_index(y + j, h)) * w + x];
            out[static_cast<std::size_t>(y) * w + x] = a;
        }
    return out;
}

std::vector<double> reference(const std::vector<float>& lum, int w, int h,
                              const Ashikhmin02Params& p) {
    // in cd/m^2
    const double scale = p.luminance_scale;
    double lmin = 1e300, lmax = 0;
    for (float l : lum) {
        if (l > 0) lmin = std::min(lmin, scale * l);
        lmax = std::max(lmax, scale * l);
    }
    auto tm = [&](double l) {  // l in input units
        l *= scale;
        return std::max(0.0, (capacity(l) - capacity(lmin)) / (capacity(lmax) - capacity(lmin)));
    };
    std::vector<std::vector<double>> g(static_cast<std::size_t>(2 * p.max_scale + 1));
    for (int s = 1; s <= 2 * p.max_scale; ++s)
        if (s <= p.max_scale || s % 2 == 0)
            g[static_cast<std::size_t>(s)] = direct_gaussian(lum, w, h, s);
    std::vector<double> out(lum.size());
    for (std::size_t k = 0; k < lum.size(); ++k) {
        const double l = lum[k];
        if (p.simple) {
            out[k] = tm(l);
            continue;
        }
        // the largest s with LC(s') < t for every s' <= s; G_1 when s = 1 already fails
        int chosen = p.max_scale;
        for (int s = 1; s <= p.max_scale; ++s) {
            const double gs = g[static_cast<std::size_t>(s)][k],
                         g2 = g[static_cast<std::size_t>(2 * s)][k];
            if (gs > 0 && std::abs(gs - g2) / gs >= p.threshold) {
                chosen = std::max(1, s - 1);
                break;
            }
        }
        const double la = g[static_cast<std::size_t>(chosen)][k];
        if (!(la > 0)) {
            out[k] = tm(l);
        } else if (p.detail == AshikhminDetail::ratio) {
            out[k] = l * tm(la) / la;  // eq. 2
        } else {
            const double td = 500 * tm(la);  // eq. 4 in cd/m^2, then / L_dmax
            out[k] = std::max(0.0, (td + tvi(td) / tvi(scale * la) * scale * (l - la)) / 500);
        }
    }
    return out;
}

TEST(Ashikhmin02, CapacityGoldenValues) {
    // By hand: C(0.001) = 0.001 / 0.0014 = 0.714286; C(0.1) = 2.4483 + ln(29.4118) / 0.4027 =
    // 2.4483 + 3.38139 / 0.4027 = 10.8451; C(1) = 16.5630; C(7.2444) = 32.0693;
    // C(100) = 32.0693 + ln(13.8037) / 0.0556 = 32.0693 + 2.62494 / 0.0556 = 79.2805.
    EXPECT_NEAR(ashikhmin02_capacity(0.001), 0.714286, 1e-5);
    EXPECT_NEAR(ashikhmin02_capacity(0.1), 10.8451, 1e-3);
    EXPECT_NEAR(ashikhmin02_capacity(1.0), 16.5630, 1e-9);
    EXPECT_NEAR(ashikhmin02_capacity(7.2444), 32.0693, 1e-9);
    EXPECT_NEAR(ashikhmin02_capacity(100.0), 79.2805, 1e-3);
    // nearly continuous at the knees (the paper's rounded constants)
    EXPECT_NEAR(ashikhmin02_capacity(0.99999999), ashikhmin02_capacity(1.0), 1e-3);
    EXPECT_NEAR(ashikhmin02_capacity(7.2443999), ashikhmin02_capacity(7.2444), 1e-3);
}

TEST(Ashikhmin02, TviIsTheSlopeOfTheCapacity) {
    for (const double l : {0.001, 0.01, 0.5, 3.0, 50.0, 1e4}) {
        const double h = l * 1e-6;
        const double slope = (ashikhmin02_capacity(l + h) - ashikhmin02_capacity(l - h)) / (2 * h);
        EXPECT_NEAR(ashikhmin02_tvi(l) * slope, 1.0, 1e-6) << l;
    }
    EXPECT_DOUBLE_EQ(ashikhmin02_tvi(100.0), 5.56);
    EXPECT_DOUBLE_EQ(ashikhmin02_tvi(0.5), 0.20135);
}

// Eq. 4 keeps detail in threshold steps; where the world and the display levels both follow
// Weber's law (TVI = 0.0556 L above 7.2444 cd/m^2) that is the same as eq. 2's ratio. A scene
// at 50-5000 cd/m^2 maps its adaptation levels to 7.2444+ cd/m^2 on the 500 cd/m^2 display.
TEST(Ashikhmin02, CapacityDetailIsRatioDetailInTheWeberRange) {
    const int w = 48, h = 32;
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = (x < w / 2 ? 50.0f : 5000.0f) * (1.0f + 0.2f * ((x + y) % 2));
            img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = v;
        }
    std::vector<float> ratio = luminance_plane(img), steps = ratio;
    ashikhmin02_luminance(ratio, w, h, {.luminance_scale = 1});  // the values are cd/m^2
    ashikhmin02_luminance(steps, w, h,
                          {.detail = AshikhminDetail::capacity, .luminance_scale = 1});
    double worst = 0, detail = 0;
    for (std::size_t k = 0; k < ratio.size(); ++k) {
        worst = std::max(worst, double(std::abs(ratio[k] - steps[k])));
        if (k > 0) detail = std::max(detail, double(std::abs(steps[k] - steps[k - 1])));
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(detail, 0.01);  // the checkerboard is still there
}

// The input is radiance in W/(sr m^2) by default: 179 times it is cd/m^2, so the default on L
// is the unit scale on 179 L (up to float rounding of the blurs, which can move a pixel near
// the threshold to the next scale), and differs from the unit scale on L.
TEST(Ashikhmin02, DefaultScaleIsRadiancesLuminousEfficacy) {
    const Image img = read_image(test::data_file("hdr/potsdamer_platz_1k.hdr")).image;
    int w = 0, h = 0;
    const std::vector<float> lum = test::downscaled_luminance(img, 8, w, h);
    for (const AshikhminDetail detail : {AshikhminDetail::ratio, AshikhminDetail::capacity}) {
        std::vector<float> radiance = lum, cd = lum, unit = lum;
        for (float& v : cd) v *= 179.0f;
        ashikhmin02_luminance(radiance, w, h, {.detail = detail});
        ashikhmin02_luminance(cd, w, h, {.detail = detail, .luminance_scale = 1});
        ashikhmin02_luminance(unit, w, h, {.detail = detail, .luminance_scale = 1});
        std::size_t off = 0;
        double moved = 0;
        for (std::size_t k = 0; k < lum.size(); ++k) {
            off += std::abs(radiance[k] - cd[k]) > 1e-4f;
            moved = std::max(moved, double(std::abs(radiance[k] - unit[k])));
        }
        EXPECT_LE(off, lum.size() / 1000);
        EXPECT_GT(moved, 0.05);
    }
}

TEST(Ashikhmin02, MatchesDirectGaussiansPerScale) {
    const char* files[] = {"hdr/mpi_atrium_3.hdr", "hdr/kiara_1_dawn_1k.hdr",
                           "hdr/forest_slope_1k.hdr", "hdr/potsdamer_platz_1k.hdr"};
    for (const char* file : files) {
        const Image img = read_image(test::data_file(file)).image;
        int w = 0, h = 0;
        const std::vector<float> lum = test::downscaled_luminance(img, 8, w, h);
        for (const AshikhminDetail detail : {AshikhminDetail::ratio, AshikhminDetail::capacity}) {
            for (const bool simple : {false, true}) {
                if (simple && detail == AshikhminDetail::capacity) continue;
                Ashikhmin02Params p;
                p.detail = detail;
                p.simple = simple;
                const std::vector<double> ref = reference(lum, w, h, p);
                std::vector<float> out = lum;
                ashikhmin02_luminance(out, w, h, p);
                // The scale choice is a threshold on a ratio: where LC sits within rounding of
                // t the two choose neighbouring scales, and that pixel's value jumps (measured
                // up to 1.6 for one bright pixel of the atrium with eq. 2). G_sigma for
                // sigma >= 4 is computed at 1/2 or 1/4 resolution (ashikhmin02.cpp), within
                // about 1e-3 of the direct sum, which moves more pixels to a neighbouring scale:
                // at these 128-pixel-wide images 0.15-0.80 % of the pixels are off by more than
                // 1e-2 (display value, 0..1), with full-resolution blurs 0.01-0.06 % (which had
                // fewer than 0.5 % beyond 1e-3, the tolerance before). All but 1 % of the pixels
                // within 1e-2; simple (no blurs): every pixel within 1e-3.
                const double tolerance = simple ? 1e-3 : 1e-2;
                std::size_t off = 0;
                double worst = 0;
                for (std::size_t k = 0; k < ref.size(); ++k) {
                    const double d = std::abs(out[k] - ref[k]);
                    if (d > tolerance * std::max(1.0, ref[k])) ++off;
                    worst = std::max(worst, d);
                }
                std::printf("%s %dx%d %s%s: %zu of %zu pixels off by > %.0e, largest %.2e\n", file,
                            w, h, simple ? "simple" : "local ",
                            simple ? "" : (detail == AshikhminDetail::ratio ? " eq. 2" : " eq. 4"),
                            off, ref.size(), tolerance, worst);
                EXPECT_LE(off, ref.size() / 100) << file;
                if (simple) {
                    EXPECT_LE(worst, 1e-5) << file;
                }
            }
        }
    }
}

TEST(Ashikhmin02, SimpleIsMonotoneAndLocalKeepsEdges) {
    // Global curve: increasing in L, 0 at the smallest and 1 at the largest luminance.
    std::vector<float> ramp(200);
    for (int i = 0; i < 200; ++i)
        ramp[static_cast<std::size_t>(i)] = static_cast<float>(std::pow(10.0, -3 + 6 * i / 199.0));
    std::vector<float> out = ramp;
    ashikhmin02_luminance(out, 200, 1, {.simple = true});
    for (int i = 1; i < 200; ++i)
        EXPECT_GT(out[static_cast<std::size_t>(i)], out[static_cast<std::size_t>(i - 1)]);
    EXPECT_NEAR(out.front(), 0.0f, 1e-6);
    EXPECT_NEAR(out.back(), 1.0f, 1e-6);
    // A step of 1000:1: the adaptation stops growing at the edge, so the bright side is not
    // darkened by the dark side's average (its L_a stays near its own L).
    const int w = 64, h = 16;
    std::vector<float> step(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            step[static_cast<std::size_t>(y) * w + x] = x < w / 2 ? 0.1f : 100.0f;
    const std::vector<float> la = ashikhmin02_adaptation(step, w, h, {});
    EXPECT_GT(la[static_cast<std::size_t>(8) * w + w / 2 + 1], 50.0f);
    EXPECT_LT(la[static_cast<std::size_t>(8) * w + w / 2 - 4], 0.5f);
}

TEST(Ashikhmin02, FiniteAndBitIdenticalAtOneAndFourThreads) {
    const Image img = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    for (const AshikhminDetail detail : {AshikhminDetail::ratio, AshikhminDetail::capacity}) {
        set_thread_limit(1);
        const Image one = ashikhmin02(img, {.detail = detail});
        set_thread_limit(4);
        const Image four = ashikhmin02(img, {.detail = detail});
        set_thread_limit(0);
        std::size_t bad = 0;
        for (int y = 0; y < one.height(); ++y)
            for (int x = 0; x < one.width(); ++x)
                for (int c = 0; c < 3; ++c) {
                    const float v = one.at(x, y)[c];
                    if (!std::isfinite(v) || v < 0 || v != four.at(x, y)[c]) ++bad;
                }
        EXPECT_EQ(bad, 0u);
    }
}

}  // namespace
}  // namespace hdrtone::tmo
