// SPDX-License-Identifier: MIT
// ferwerda96: the TVI functions against values computed by hand (Python, from the paper's
// eqs. 1-2), the operator against a straightforward per-pixel implementation written here on
// real images at photopic, mesopic and scotopic levels; not black with its defaults (Luminance
// HDR's version is); properties.

#include "hdrtone/tmo/ferwerda96.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

double y709(std::span<const float, 3> p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

double tvi_p(double l) {
    const double x = std::log10(l);
    return std::pow(10.0, x <= -2.6 ? -0.72 : x >= 1.9 ? x - 1.255 : std::pow(0.249 * x + 0.65, 2.7) - 0.72);
}
double tvi_s(double l) {
    const double x = std::log10(l);
    return std::pow(10.0, x <= -3.94 ? -2.86 : x >= -1.44 ? x - 0.395 : std::pow(0.405 * x + 1.6, 2.18) - 2.86);
}

TEST(Ferwerda96, TviByHand) {
    EXPECT_NEAR(ferwerda96_log_tvi_photopic(1.0), -0.40748845717555937, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_photopic(10.0), 0.030155275276428806, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_photopic(1e-3), -0.72, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_photopic(100.0), 0.745, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_scotopic(0.01), -2.261826651782334, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_scotopic(1e-3), -2.735174190736708, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_scotopic(1.0), -0.395, 1e-12);
    EXPECT_NEAR(ferwerda96_log_tvi_scotopic(1e-5), -2.86, 1e-12);
}

TEST(Ferwerda96, MatchesStraightforwardImplementation) {
    const Image base = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    // photopic (max about 6e4), mesopic, scotopic (max about 0.06 cd/m^2)
    for (float scale : {100.0f, 0.1f, 1e-4f}) {
        Image img = base;
        for (float& v : img.values()) v *= scale;
        double log_sum = 0;  // the default L_wa: 5 x the log-average, delta 1e-4
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) log_sum += std::log(y709(img.at(x, y)) + 1e-4);
        const double log_avg = std::exp(log_sum / (double(img.width()) * img.height())) - 1e-4;
        const double l_dmax = 100, l_da = 50, l_wa = 5 * log_avg;
        const double mc = tvi_p(l_da) / tvi_p(l_wa), mr = tvi_s(l_da) / tvi_s(l_wa);
        const double k = std::max(0.0, (100 - l_wa / 4) / (100 + l_wa));
        const double v[3] = {1.05, 0.97, 1.27};
        const Image out = ferwerda96(img, {.luminance_scale = 1.0f});
        double worst = 0, mean = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const double l = y709(img.at(x, y));
                for (int c = 0; c < 3; ++c) {
                    const double e = std::clamp((mc * img.at(x, y)[c] + v[c] * mr * k * l) / l_dmax, 0.0, 1.0);
                    worst = std::max(worst, std::abs(out.at(x, y)[c] - e) / std::max(e, 1e-3));
                    mean += out.at(x, y)[c];
                }
            }
        EXPECT_LT(worst, 1e-4) << scale;
        // With the paper's defaults the picture is an exposure of the scene, not black.
        EXPECT_GT(mean / (3.0 * img.width() * img.height()), 1e-3) << scale;
    }
}

// An interior lit by a lamp: a 20 cd/m^2 room with texture and a 4x4 lamp of 2e5 cd/m^2. The
// default adaptation follows the room (5 x its log-average), so the room is a visible exposure;
// with max / 2 (the former default, HDR Toolbox's) the lamp sets it and the room is black.
TEST(Ferwerda96, IndoorSceneIsNotDarkWithTheDefaultAdaptation) {
    Image img(64, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float v = (x < 4 && y < 4) ? 2e5f : 20.0f * (1.0f + 0.5f * std::sin(0.3f * x + 0.2f * y));
            img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = v;
        }
    const Image out = ferwerda96(img, {.luminance_scale = 1.0f});
    const Image by_max = ferwerda96(img, {.world_adaptation = 1e5f, .luminance_scale = 1.0f});
    const float room = out.at(40, 40)[1], room_by_max = by_max.at(40, 40)[1];
    EXPECT_GT(room, 0.05f);      // a visible grey, well below white
    EXPECT_LT(room, 0.6f);
    EXPECT_LT(room_by_max, 0.005f);  // what max / 2 gives: near black
    EXPECT_EQ(out.at(0, 0)[1], 1.0f);  // the lamp clips
}

TEST(Ferwerda96, ExplicitAdaptationAndRodTint) {
    // A grey scotopic scene: the rods dominate, so the result is tinted blue (v_B = 1.27).
    Image img(4, 1);
    for (float& v : img.values()) v = 1e-3f;
    const Image out = ferwerda96(img, {.display_max = 100, .display_adaptation = 10.0f, .world_adaptation = 1e-3f, .luminance_scale = 1.0f});
    const double mc = tvi_p(10) / tvi_p(1e-3), mr = tvi_s(10) / tvi_s(1e-3), k = (100 - 1e-3 / 4) / (100 + 1e-3);
    EXPECT_NEAR(out.at(0, 0)[2], (mc * 1e-3 + 1.27 * mr * k * 1e-3) / 100, 1e-6);
    EXPECT_GT(out.at(0, 0)[2], out.at(0, 0)[0]);
}

TEST(Ferwerda96, RangeAndThreads) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    set_thread_limit(1);
    const Image a = ferwerda96(img);
    set_thread_limit(3);
    const Image b = ferwerda96(img);
    set_thread_limit(0);
    EXPECT_TRUE(a == b);
    for (float v : a.values()) {
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
    }
    EXPECT_TRUE(ferwerda96(Image{}).empty());
    // --luminance-scale s is the input times s
    Image scaled = img;
    for (float& v : scaled.values()) v *= 179.0f;
    EXPECT_TRUE(a == ferwerda96(scaled, {.luminance_scale = 1.0f}));
}

}  // namespace
}  // namespace hdrtone::tmo
