// SPDX-License-Identifier: MIT
// vanhateren06: the quintic's root against bisection written here and a hand-computed x(0);
// the operator (tabulated response) against the root found per pixel by bisection, on real
// images; properties.

#include "hdrtone/tmo/vanhateren06.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

// The positive root of 0.09 x^5 + x^4 = 1 / (2.8e-3 + 1.6e-4 I) by bisection.
double bisect_root(double trolands) {
    const double rhs = 1.0 / (2.8e-3 + 1.6e-4 * trolands);
    double lo = 0, hi = 100;
    for (int i = 0; i < 200; ++i) {
        const double m = 0.5 * (lo + hi);
        (0.09 * std::pow(m, 5) + std::pow(m, 4) > rhs ? hi : lo) = m;
    }
    return 0.5 * (lo + hi);
}

double y709(std::span<const float, 3> p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

TEST(VanHateren06, RootByHandAndByBisection) {
    // x(0): 0.09 x^5 + x^4 = 1 / 2.8e-3 = 357.142857...; x = 4.02396081 (bisection in Python)
    EXPECT_NEAR(vanhateren06_outer_segment(0.0), 4.023960811207271, 1e-9);
    EXPECT_EQ(vanhateren06_response(0.0), 0.0);
    for (double i : {1e-3, 0.5, 10.0, 1e3, 1e5, 1e8}) {
        const double x = vanhateren06_outer_segment(i);
        EXPECT_NEAR(x, bisect_root(i), 1e-9 * bisect_root(i)) << i;
        EXPECT_NEAR(0.09 * std::pow(x, 5) + std::pow(x, 4), 1.0 / (2.8e-3 + 1.6e-4 * i), 1e-9 / (2.8e-3 + 1.6e-4 * i));
    }
    double prev = -1;
    for (double i = 1e-4; i < 1e10; i *= 1.3) {
        const double r = vanhateren06_response(i);
        ASSERT_GT(r, prev);
        ASSERT_LT(r, 1.0);
        prev = r;
    }
}

TEST(VanHateren06, MatchesPerPixelRoots) {
    for (const char* name : {"hdr/mpi_atrium_3.hdr", "hdr/adams_place_bridge_1k.hdr"}) {
        const Image img = read_image(test::data_file(name)).image;
        for (float area : {10.0f, 300.0f}) {
            const Image out = vanhateren06(img, {.pupil_area = area, .luminance_scale = 1.0f});
            const double x_max = bisect_root(0);
            double worst = 0;
            for (int y = 0; y < img.height(); y += 5)
                for (int x = 0; x < img.width(); x += 5) {
                    const double l = y709(img.at(x, y));
                    if (!(l > 0)) continue;
                    const double ld = 1.0 - bisect_root(l * area) / x_max;
                    for (int c = 0; c < 3; ++c)
                        worst = std::max(worst, std::abs(out.at(x, y)[c] - std::min(1.0, std::pow(img.at(x, y)[c] / l, 1 / 2.2) * ld)));
                }
            EXPECT_LT(worst, 2e-5) << name << " area " << area;
            EXPECT_EQ(out.kind(), ImageKind::display_encoded);
        }
    }
}

TEST(VanHateren06, RangeAndThreads) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    set_thread_limit(1);
    const Image a = vanhateren06(img, {.pupil_area = 100});
    set_thread_limit(3);
    const Image b = vanhateren06(img, {.pupil_area = 100});
    set_thread_limit(0);
    EXPECT_TRUE(a == b);
    for (float v : a.values()) {
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
    }
    EXPECT_TRUE(vanhateren06(Image{}).empty());
    // the default calibration (179 cd/m^2 per unit) is the same as a 179 times larger pupil
    EXPECT_TRUE(vanhateren06(img) == vanhateren06(img, {.pupil_area = 1790.0f, .luminance_scale = 1.0f}));
    EXPECT_FALSE(vanhateren06(img) == vanhateren06(img, {.luminance_scale = 1.0f}));
}

// The largest float times --luminance-scale is infinite in trolands: the response table saturates
// (found by the cli fuzzer; the conversion of an out-of-range table index was undefined).
TEST(VanHateren06, ExtremeValuesSaturate) {
    Image img(3, 1);
    for (float& v : img.values()) v = std::numeric_limits<float>::max();
    img.row(0)[0] = img.row(0)[1] = img.row(0)[2] = 1e-30f;
    const Image out = vanhateren06(img, {.luminance_scale = 1e9f});
    for (float v : out.values()) {
        EXPECT_TRUE(std::isfinite(v)) << v;
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
    }
}

}  // namespace
}  // namespace hdrtone::tmo
