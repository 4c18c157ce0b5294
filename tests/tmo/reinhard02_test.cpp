// SPDX-License-Identifier: MIT
// Reinhard et al. 2002: the global curve by hand, the white point, the JGT key, and the local
// operator against a straightforward implementation of the paper's equations written here
// (full pixel-integrated Gaussians by direct separable convolution, double precision), on a
// downscaled real image; plus halo and ghost checks on test patterns.
// Uses the real image ppm/mpi_atrium_3.ppm from the shared data folder.

#include "hdrtone/tmo/reinhard02.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hdrtone/color.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/scene.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

Image grey_image(const std::vector<float>& values) {
    Image img(static_cast<int>(values.size()), 1);
    for (std::size_t i = 0; i < values.size(); ++i)
        for (int c = 0; c < 3; ++c) img.at(static_cast<int>(i), 0)[c] = values[i];
    return img;
}

double log_average(const std::vector<float>& v, double delta) {
    double s = 0;
    for (float x : v) s += std::log(delta + x);
    return std::exp(s / static_cast<double>(v.size()));
}

TEST(Reinhard02, GlobalCurveByHand) {
    const std::vector<float> values{0.01f, 0.1f, 1.0f, 10.0f, 100.0f};
    const Image out = reinhard02(grey_image(values), {.white = std::numeric_limits<float>::infinity()});
    const double scale = 0.18 / log_average(values, 1e-5);
    for (std::size_t i = 0; i < values.size(); ++i) {
        const double ls = scale * values[i];
        EXPECT_NEAR(out.at(static_cast<int>(i), 0)[0], ls / (1 + ls), 1e-6) << i;
    }
}

TEST(Reinhard02, DefaultWhiteMapsTheBrightestPixelToOne) {
    const std::vector<float> values{0.01f, 0.1f, 1.0f, 10.0f, 100.0f};
    const Image out = reinhard02(grey_image(values));
    EXPECT_NEAR(out.at(4, 0)[0], 1.0f, 1e-6);
    const double scale = 0.18 / log_average(values, 1e-5);
    const double white = scale * 100.0, ls = scale * 1.0;
    EXPECT_NEAR(out.at(2, 0)[1], ls * (1 + ls / (white * white)) / (1 + ls), 1e-6);
    // An explicit white point in scaled luminance.
    const Image w2 = reinhard02(grey_image(values), {.white = 2.0f});
    EXPECT_NEAR(w2.at(2, 0)[2], ls * (1 + ls / 4.0) / (1 + ls), 1e-6);
}

TEST(Reinhard02, AutoKeyFollowsJgtEquation) {
    // A symmetric log histogram (log-average in the middle of the range) keeps a = 0.18.
    std::vector<float> lum;
    for (int i = 0; i <= 200; ++i) lum.push_back(std::pow(10.0f, -2.0f + 4.0f * i / 200.0f));
    EXPECT_NEAR(reinhard02_estimate_key(lum, log_average(lum, 0)), 0.18, 0.01);
    // A bright-heavy histogram (most pixels near the top) gets a higher key, up to 0.72.
    std::vector<float> bright = lum;
    for (int i = 0; i < 2000; ++i) bright.push_back(50.0f);
    const float a = reinhard02_estimate_key(bright, log_average(bright, 0));
    EXPECT_GT(a, 0.4f);
    EXPECT_LE(a, 0.72f + 1e-4f);
}

TEST(Reinhard02, ZeroAndInvalidPixelsAreBlack) {
    Image img(3, 1);
    img.at(0, 0)[0] = std::numeric_limits<float>::quiet_NaN();
    img.at(1, 0)[1] = -5.0f;
    img.at(2, 0)[0] = img.at(2, 0)[1] = img.at(2, 0)[2] = 1.0f;
    for (bool local : {false, true}) {
        const Image out = reinhard02(img, {.local = local});
        for (int x = 0; x < 2; ++x)
            for (int c = 0; c < 3; ++c) EXPECT_EQ(out.at(x, 0)[c], 0.0f) << x << " local " << local;
        EXPECT_TRUE(std::isfinite(out.at(2, 0)[0]));
    }
}

// ---- an independent implementation of the local operator (paper, section 3.2) ----

// 1-D weights of the paper's profile exp(-x^2 / (alpha s)^2), alpha = 1 / (2 sqrt 2),
// integrated over each pixel (as the authors' code does with erf), normalised.
std::vector<double> profile_weights(double s, int& radius) {
    const double as = s / (2.0 * std::sqrt(2.0));
    radius = static_cast<int>(std::ceil(5.0 * as)) + 2;
    std::vector<double> w(2 * radius + 1);
    double sum = 0;
    for (int i = -radius; i <= radius; ++i) sum += w[i + radius] = std::erf((i + 0.5) / as) - std::erf((i - 0.5) / as);
    for (double& v : w) v /= sum;
    return w;
}

int reflect(int i, int n) {
    while (i < 0 || i >= n) i = i < 0 ? -1 - i : 2 * n - 1 - i;
    return i;
}

std::vector<double> blur(const std::vector<double>& in, int w, int h, double s) {
    int r = 0;
    const std::vector<double> k = profile_weights(s, r);
    std::vector<double> tmp(in.size(), 0.0), out(in.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int d = -r; d <= r; ++d) tmp[y * w + x] += k[d + r] * in[y * w + reflect(x + d, w)];
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int d = -r; d <= r; ++d) out[y * w + x] += k[d + r] * tmp[reflect(y + d, h) * w + x];
    return out;
}

Image reference_local(const Image& img, double key, double phi, double eps, int scales) {
    const int w = img.width(), h = img.height();
    std::vector<double> lum(w * h), ls(w * h);
    double log_sum = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            auto p = img.at(x, y);
            lum[y * w + x] = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];  // Rec.709
            log_sum += std::log(1e-5 + lum[y * w + x]);
        }
    const double lav = std::exp(log_sum / (w * h));
    for (int i = 0; i < w * h; ++i) ls[i] = key / lav * lum[i];  // eq. 2
    std::vector<std::vector<double>> v;
    for (int i = 0; i < scales; ++i) v.push_back(blur(ls, w, h, std::pow(1.6, i)));  // eq. 5-6
    Image out(w, h);
    for (int k = 0; k < w * h; ++k) {
        int chosen = scales - 1;
        for (int i = 0; i + 1 < scales; ++i) {
            const double s = std::pow(1.6, i);
            const double activity = (v[i][k] - v[i + 1][k]) / (std::pow(2.0, phi) * key / (s * s) + v[i][k]);  // eq. 7
            if (std::abs(activity) > eps) {  // eq. 8, first scale over the threshold
                chosen = i;
                break;
            }
        }
        const double ld = ls[k] / (1.0 + v[chosen][k]);  // eq. 9
        auto src = img.at(k % w, k / w);
        auto dst = out.at(k % w, k / w);
        for (int c = 0; c < 3; ++c) dst[c] = lum[k] > 0 ? static_cast<float>(src[c] * ld / lum[k]) : 0.0f;
    }
    return out;
}

double psnr(const Image& a, const Image& b) {
    double se = 0;
    for (std::size_t i = 0; i < a.values().size(); ++i) {
        const double d = a.values()[i] - b.values()[i];
        se += d * d;
    }
    return 10 * std::log10(1.0 / (se / static_cast<double>(a.values().size())));
}

TEST(Reinhard02, LocalMatchesStraightforwardPaperImplementation) {
    const Image full = read_image(test::data_file("ppm/mpi_atrium_3.ppm")).image;
    const Image img = test::downscale(full, 4);  // 256 x 169
    const Image ours = reinhard02(img, {.local = true});
    const Image want = reference_local(img, 0.18, 8.0, 0.05, 8);
    const double p = psnr(ours, want);
    RecordProperty("psnr_db", std::to_string(p));
    std::cout << "local reinhard02 vs direct paper implementation: PSNR " << p << " dB\n";
    EXPECT_GE(p, 35.0);
    // And with pfstmo's phi = 1 (stops at smaller scales).
    const double p1 = psnr(reinhard02(img, {.local = true, .phi = 1.0f}), reference_local(img, 0.18, 1.0, 0.05, 8));
    std::cout << "  with phi = 1: PSNR " << p1 << " dB\n";
    EXPECT_GE(p1, 35.0);
}

TEST(Reinhard02, NoGhostOfABrightSquare) {
    // Dark uniform field with one bright square near a corner: an FFT implementation with a
    // broken kernel (LHDR issue #281) shows a point-mirrored copy. Far from the square every
    // pixel must be the same.
    Image img(200, 160);
    for (float& v : img.values()) v = 0.02f;
    for (int y = 15; y < 45; ++y)
        for (int x = 15; x < 45; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = 500.0f;
    const Image out = reinhard02(img, {.local = true});
    const float far = out.at(120, 100)[1];
    for (int y = 90; y < 160; y += 3)
        for (int x = 100; x < 200; x += 3)  // includes the point mirror of the square
            EXPECT_NEAR(out.at(x, y)[1], far, 1e-6f * far + 1e-9f) << x << "," << y;
}

// The sky next to a dark mullion, relative to the sky far from it, before and after: a halo
// is a bright (or dark) band along the edge.
double halo(const Image& in, const Image& out, int y, int x_near, int x_far) {
    const double ratio_in = luminance(in.at(x_near, y)[0], in.at(x_near, y)[1], in.at(x_near, y)[2]) /
                            luminance(in.at(x_far, y)[0], in.at(x_far, y)[1], in.at(x_far, y)[2]);
    const double ratio_out = luminance(out.at(x_near, y)[0], out.at(x_near, y)[1], out.at(x_near, y)[2]) /
                             luminance(out.at(x_far, y)[0], out.at(x_far, y)[1], out.at(x_far, y)[2]);
    return ratio_out / ratio_in - 1.0;
}

TEST(Reinhard02, HaloAlongTheWindowMullionsIsThePapersOnly) {
    const Image scene = make_sample_scene(640, 400);
    // Row 120 crosses the sky; the vertical mullion covers x 458..463 (u = 0.72 +- 0.006).
    const int y = 120;
    ASSERT_LT(luminance(scene.at(460, y)[0], scene.at(460, y)[1], scene.at(460, y)[2]), 0.05f);
    const Image local = reinhard02(scene, {.local = true});
    double worst = 0;
    for (int x_near : {452, 454, 456})
        worst = std::max(worst, std::abs(halo(scene, local, y, x_near, 400)));
    const Image want = reference_local(scene, 0.18, 8.0, 0.05, 8);
    double want_worst = 0;
    for (int x_near : {452, 454, 456})
        want_worst = std::max(want_worst, std::abs(halo(scene, want, y, x_near, 400)));
    std::cout << "halo next to the mullion: " << 100 * worst << " % (paper implementation: " << 100 * want_worst
              << " %)\n";
    // With the paper's phi = 8 the scale search accepts scales that reach over the mullion, so
    // the sky within a few pixels of it is brighter: a property of the method (the direct
    // implementation measures the same), not of our blur. Ours must not add to it.
    EXPECT_NEAR(worst, want_worst, 0.02);
    // pfstmo's phi = 1 stops at smaller scales: a much narrower rim.
    const Image phi1 = reinhard02(scene, {.local = true, .phi = 1.0f});
    double worst1 = 0;
    for (int x_near : {452, 454, 456}) worst1 = std::max(worst1, std::abs(halo(scene, phi1, y, x_near, 400)));
    std::cout << "with phi = 1: " << 100 * worst1 << " %\n";
    EXPECT_LT(worst1, worst);
    // A single large adaptation scale (what the scale selection avoids) makes a clear halo:
    // the check can fail.
    const Image one_scale = reinhard02(scene, {.local = true, .epsilon = 1.0f, .scales = 8});
    double naive = 0;
    for (int x_near : {452, 454, 456}) naive = std::max(naive, std::abs(halo(scene, one_scale, y, x_near, 400)));
    std::cout << "with the largest scale everywhere: " << 100 * naive << " %\n";
    EXPECT_GT(naive, 1.5 * worst);
}

}  // namespace
}  // namespace hdrtone::tmo
