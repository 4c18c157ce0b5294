// SPDX-License-Identifier: MIT
// pattanaik00 against a straightforward implementation of the model written here (double
// precision, std::pow, the local mean with std::exp over every pixel of the disc), on real
// images, global and local; the half-saturation curves and the adaptation state against values
// computed by hand; properties.

#include "hdrtone/tmo/pattanaik00.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

constexpr double n = 0.73;

double y709(std::span<const float, 3> p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

double sigma_cone(double i) {
    const double k = 1 / (5 * i + 1);
    return 12.9223 * i / (std::pow(k, 4) * i + 0.171 * std::pow(1 - std::pow(k, 4), 2) * std::pow(i, 1.0 / 3));
}
double sigma_rod(double i) {
    const double j = 1 / (5e4 * i + 1);
    return 2.5874 * i / (19000 * j * j * i + 0.2615 * std::pow(1 - j * j, 4) * std::pow(i, 1.0 / 6));
}
double resp(double i, double s) { return std::pow(i, n) / (std::pow(i, n) + std::pow(s, n)); }

// The whole model, pixel by pixel (operators.md 2.9 steps 1-5, 7).
Image reference(const Image& img, bool local) {
    const int w = img.width(), h = img.height();
    std::vector<double> lum(static_cast<std::size_t>(w) * h);
    double log_sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            lum[y * w + x] = y709(img.at(x, y));
            log_sum += std::log(lum[y * w + x] + 1e-4);
        }
    const double a = 5 * (std::exp(log_sum / lum.size()) - 1e-4);
    const double bc = 2e6 / (2e6 + a), br = 0.04 / (0.04 + a);
    const double sd = sigma_cone(25), dw = 125, dd = 25 / 6.4;
    const double wd = resp(dw, sd), kd = resp(dd, sd), slope_d = (wd - kd) / (std::log10(dw) - std::log10(dd));
    const double ws = bc * resp(5 * a, sigma_cone(a)) + br * resp(5 * a, sigma_rod(a));
    const double ks = bc * resp(a / 6.4, sigma_cone(a)) + br * resp(a / 6.4, sigma_rod(a));
    const double scale = (wd - kd) / (ws - ks);
    double ox = 0, oy = 1, oz = 0;
    if (scale != 1 && ws > wd) ox = ws, oy = std::min(scale, 1.0), oz = wd;
    else if (scale != 1 && ks < kd) ox = ks, oy = std::min(scale, 1.0), oz = kd;
    Image out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double l = lum[y * w + x];
            if (!(l > 0)) continue;
            double acone = a, arod = a, bcone = bc, brod = br;
            if (local) {
                double sum = 0, num = 0;
                for (int ky = -4; ky <= 4; ++ky)
                    for (int kx = -4; kx <= 4; ++kx) {
                        const int qx = x + kx, qy = y + ky;
                        if (kx * kx + ky * ky > 16 || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
                        const double lq = lum[qy * w + qx];
                        const double wq = lq > 0 ? std::exp(-std::pow(std::log(lq) / std::log(5) - std::log(l) / std::log(5), 6)) : 0;
                        sum += wq * lq, num += wq;
                    }
                acone = arod = sum / num;
                bcone = 2e6 / (2e6 + acone), brod = 0.04 / (0.04 + arod);
            }
            const double sc = sigma_cone(acone);
            double rr = brod * resp(l, sigma_rod(arod)), rc = bcone * resp(l, sc);
            const double rl = rr + rc;
            rr /= rl, rc /= rl;
            const double s = bcone * n * std::pow(sc, n) * std::pow(l, n) / std::pow(std::pow(l, n) + std::pow(sc, n), 2) / slope_d;
            double ra = (rl - ox) * oy + oz;
            ra = std::clamp(ra, 0.0, 0.9999999);
            const double i = sd / dw * std::pow(ra / (1 - ra), 1 / n);
            for (int c = 0; c < 3; ++c)
                out.at(x, y)[c] = static_cast<float>(std::clamp(i * (std::pow(img.at(x, y)[c] / l, s) * rc + rr), 0.0, 1.0));
        }
    return out;
}

double worst_difference(const Image& a, const Image& b) {
    double worst = 0;
    for (std::size_t i = 0; i < a.values().size(); ++i)
        worst = std::max(worst, static_cast<double>(std::abs(a.values()[i] - b.values()[i])));
    return worst;
}

TEST(Pattanaik00, HalfSaturationByHand) {
    // Python: 12.9223 I / (k^4 I + 0.171 (1 - k^4)^2 I^(1/3)), k = 1 / (5 I + 1); and the rods'
    EXPECT_NEAR(pattanaik00_sigma_cone(1.0), 75.34525341970897, 1e-9);
    EXPECT_NEAR(pattanaik00_sigma_cone(25.0), 646.1057885285192, 1e-8);
    EXPECT_NEAR(pattanaik00_sigma_rod(1.0), 9.894167539097493, 1e-10);
    EXPECT_NEAR(pattanaik00_sigma_rod(0.01), 0.21185173853369982, 1e-12);
}

TEST(Pattanaik00, StateSteadyAndTimeStep) {
    const Pattanaik00State s = pattanaik00_steady_state(100.0, 0.04);
    EXPECT_DOUBLE_EQ(s.cone_bleach, 2e6 / (2e6 + 100.0));
    EXPECT_DOUBLE_EQ(s.rod_bleach, 0.5);
    // one step of t0 (80 ms cones, 150 ms rods) covers 1 - 1/e of the way to the goal
    const Pattanaik00State c = pattanaik00_step(s, 200.0, 0.04, 0.080);
    EXPECT_NEAR(c.cone, 100.0 + (1 - std::exp(-1.0)) * 100.0, 1e-9);
    EXPECT_NEAR(c.rod, 0.04, 1e-12);
    // bleaching: dB = dt (1 - B) / 400 - dt G B / 16 for rods
    EXPECT_NEAR(c.rod_bleach, 0.5 + 0.08 * 0.5 / 400 - 0.08 * 0.04 * 0.5 / 16, 1e-12);
    // a long sequence at a constant goal settles at the goal luminance
    Pattanaik00State t = s;
    for (int i = 0; i < 2000; ++i) t = pattanaik00_step(t, 5.0, 5.0, 1.0 / 16);
    EXPECT_NEAR(t.cone, 5.0, 1e-9);
    EXPECT_NEAR(t.rod, 5.0, 1e-9);
    // the static operator's own state: 5 x the log-average
    Image img(2, 1);
    for (float& v : img.values()) v = 3.0f;
    EXPECT_NEAR(pattanaik00_state(img, {}).cone, 15.0, 1e-4);
    EXPECT_NEAR(pattanaik00_state(img, {.rod = 0.5f}).rod, 0.5, 1e-7);
}

TEST(Pattanaik00, MatchesStraightforwardImplementation) {
    for (const char* name : {"hdr/mpi_atrium_3.hdr", "hdr/forest_slope_1k.hdr", "hdr/studio_small_03_1k.hdr"}) {
        Image img = read_image(test::data_file(name)).image;
        EXPECT_LT(worst_difference(pattanaik00(img, {.luminance_scale = 1.0f}), reference(img, false)), 2e-4) << name;
        for (float& v : img.values()) v *= 179.0f;  // the default calibration, 179 cd/m^2 per unit
        EXPECT_LT(worst_difference(pattanaik00(img, {.luminance_scale = 1.0f}), reference(img, false)), 2e-4) << name;
    }
}

TEST(Pattanaik00, LocalMatchesStraightforwardImplementation) {
    const Image full = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    // a 160 x 120 crop with the bright skylight and its edges
    Image img(160, 120);
    for (int y = 0; y < 120; ++y)
        for (int x = 0; x < 160; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = full.at(400 + x, 20 + y)[c];
    const Image ours = pattanaik00(img, {.local = true, .luminance_scale = 1.0f});
    EXPECT_LT(worst_difference(ours, reference(img, true)), 1e-3);
    // local adaptation differs from the global model
    EXPECT_GT(worst_difference(ours, pattanaik00(img, {.luminance_scale = 1.0f})), 0.05);
}

TEST(Pattanaik00, RangeAndThreads) {
    const Image img = read_image(test::data_file("hdr/kiara_1_dawn_1k.hdr")).image;
    for (bool local : {false, true}) {
        set_thread_limit(1);
        const Image a = pattanaik00(img, {.local = local});
        set_thread_limit(3);
        const Image b = pattanaik00(img, {.local = local});
        set_thread_limit(0);
        EXPECT_TRUE(a == b);
        double mean = 0;
        for (float v : a.values()) {
            ASSERT_GE(v, 0.0f);
            ASSERT_LE(v, 1.0f);
            mean += v;
        }
        EXPECT_GT(mean / a.values().size(), 0.05) << local;  // not black on an outdoor scene
    }
    EXPECT_TRUE(pattanaik00(Image{}).empty());
    // --luminance-scale s is the input times s
    Image scaled = img;
    for (float& v : scaled.values()) v *= 179.0f;
    EXPECT_TRUE(pattanaik00(img) == pattanaik00(scaled, {.luminance_scale = 1.0f}));
}

}  // namespace
}  // namespace hdrtone::tmo
