// SPDX-License-Identifier: MIT
// Drago 2003 and Reinhard & Devlin 2005 against values computed by hand from the papers'
// formulas, and the colour re-application they share.

#include <gtest/gtest.h>

#include <cmath>
#include <span>
#include <vector>

#include "tmo/color_transfer.hpp"
#include "hdrtone/tmo/drago03.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmo/reinhard05.hpp"

namespace hdrtone::tmo {
namespace {

Image pixels(const std::vector<std::array<float, 3>>& rgb) {
    Image img(static_cast<int>(rgb.size()), 1);
    for (std::size_t i = 0; i < rgb.size(); ++i)
        for (int c = 0; c < 3; ++c) img.at(static_cast<int>(i), 0)[c] = rgb[i][c];
    return img;
}

double y709(const std::array<float, 3>& p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

TEST(Drago03, MatchesTheFormulaOnTrueLuminance) {
    // Grey 0.5 and a saturated blue patch: the green-channel-as-luminance bug of LHDR would
    // map the blue patch by G = 0.02 instead of Y = 0.1727.
    const std::vector<std::array<float, 3>> px{{0.5f, 0.5f, 0.5f}, {0.02f, 0.02f, 2.0f}, {4.0f, 4.0f, 4.0f}};
    const Image out = drago03(pixels(px), {.bias = 0.85f});
    double log_sum = 0, max_l = 0;
    for (const auto& p : px) {
        log_sum += std::log(y709(p) + 1e-4);
        max_l = std::max(max_l, y709(p));
    }
    const double lwa = std::exp(log_sum / 3), lmax = max_l / lwa, bias_p = std::log(0.85) / std::log(0.5);
    for (int i = 0; i < 3; ++i) {
        const double lw = y709(px[i]) / lwa;
        const double ld = std::log(lw + 1) / std::log(2 + 8 * std::pow(lw / lmax, bias_p)) / std::log10(lmax + 1);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(out.at(i, 0)[c], px[i][c] * ld / y709(px[i]), 1e-5) << i << " " << c;
    }
    EXPECT_NEAR(y709({out.at(2, 0)[0], out.at(2, 0)[1], out.at(2, 0)[2]}), 1.0, 1e-5);  // brightest -> 1
}

TEST(Drago03, LowerBiasIsBrighter) {
    const Image img = pixels({{0.05f, 0.05f, 0.05f}, {1.0f, 1.0f, 1.0f}, {50.0f, 50.0f, 50.0f}});
    EXPECT_GT(drago03(img, {.bias = 0.7f}).at(0, 0)[0], drago03(img, {.bias = 0.9f}).at(0, 0)[0]);
}

TEST(Reinhard05, MatchesTheFormulaPerChannel) {
    const std::vector<std::array<float, 3>> px{{0.1f, 0.2f, 0.05f}, {1.0f, 0.5f, 2.0f}, {8.0f, 6.0f, 4.0f}, {0.01f, 0.02f, 0.03f}};
    const float f = 0.5f, c = 0.3f, l = 0.6f;
    const Image out = reinhard05(pixels(px), {.brightness = f, .chromatic = c, .light = l});
    // statistics as the paper defines them
    double lmax = 0, lmin = 1e30, log_sum = 0, lav = 0;
    std::array<double, 3> cav{};
    for (const auto& p : px) {
        const double y = y709(p);
        lmax = std::max(lmax, y);
        lmin = std::min(lmin, y);
        log_sum += std::log(2.3e-5 + y);
        lav += y / px.size();
        for (int ch = 0; ch < 3; ++ch) cav[ch] += p[ch] / px.size();
    }
    const double k = (std::log(lmax) - log_sum / px.size()) / (std::log(lmax) - std::log(lmin));
    const double m = 0.3 + 0.7 * std::pow(k, 1.4);
    std::vector<double> r;
    for (const auto& p : px)
        for (int ch = 0; ch < 3; ++ch) {
            const double ia = l * (c * p[ch] + (1 - c) * y709(p)) + (1 - l) * (c * cav[ch] + (1 - c) * lav);
            r.push_back(p[ch] / (p[ch] + std::pow(std::exp(-f) * ia, m)));
        }
    const double lo = *std::min_element(r.begin(), r.end()), hi = *std::max_element(r.begin(), r.end());
    for (std::size_t i = 0; i < r.size(); ++i)
        EXPECT_NEAR(out.values()[i], (r[i] - lo) / (hi - lo), 1e-5) << i;
}

TEST(Reinhard05, ContrastOverride) {
    const Image img = pixels({{0.1f, 0.2f, 0.05f}, {1.0f, 0.5f, 2.0f}, {8.0f, 6.0f, 4.0f}});
    EXPECT_NE(reinhard05(img, {.contrast = 0.3f}), reinhard05(img, {.contrast = 1.0f}));
}

TEST(ColorTransfer, RatioSaturationAndMantiuk09) {
    const Image img = pixels({{0.4f, 0.2f, 0.1f}, {0.0f, 0.0f, 0.0f}});
    const std::vector<float> lin = luminance_plane(img);
    const std::vector<float> lout{0.5f, 0.3f};
    const Image ratio = apply_color(img, lout, {});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(ratio.at(0, 0)[c], img.at(0, 0)[c] * 0.5f / lin[0], 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ratio.at(1, 0)[c], 0.0f);  // black stays black
    const Image sat = apply_color(img, lout, {.saturation = 0.5f});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sat.at(0, 0)[c], std::pow(img.at(0, 0)[c] / lin[0], 0.5f) * 0.5f, 1e-6);
    // Mantiuk 2009: s(1) = 1 (no compression keeps the colour), s(c) < 1 for c < 1.
    EXPECT_NEAR(mantiuk09_saturation(1.0f), 1.0f, 1e-6);
    EXPECT_NEAR(mantiuk09_saturation(0.5f), 2.48 * std::pow(0.5, 0.82) / (1 + 1.48 * std::pow(0.5, 0.82)), 1e-6);
    const std::vector<float> contrast{0.5f, 0.5f};
    const Image m09 = apply_color(img, lout, {.mode = ColorMode::mantiuk09}, contrast);
    const float s = mantiuk09_saturation(0.5f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m09.at(0, 0)[c], std::pow(img.at(0, 0)[c] / lin[0], s) * 0.5f, 1e-6);
}

// The one-pass operators (luminance, curve and colour per pixel, no plane) against the plane
// kernels the local operators use: luminance_plane, the kernel in place, then apply_color.
TEST(LuminanceCurve, OnePassEqualsThePlaneKernels) {
    Image img(37, 5);
    for (std::size_t i = 0; i < img.values().size(); ++i)
        img.values()[i] = static_cast<float>(std::exp(std::sin(0.37 * static_cast<double>(i)) * 6.0));
    img.values()[4] = 0.0f;  // a black channel and a black pixel
    for (int c = 0; c < 3; ++c) img.at(3, 2)[c] = 0.0f;
    for (const ColorParams color : {ColorParams{}, ColorParams{.saturation = 0.6f}, ColorParams{.mode = ColorMode::mantiuk09}}) {
        const bool m09 = color.mode == ColorMode::mantiuk09;
        auto via_plane = [&](auto kernel) {
            std::vector<float> lum = luminance_plane(img), contrast;
            kernel(std::span<float>(lum), m09 ? &contrast : nullptr);
            return apply_color(img, lum, color, contrast);
        };
        const Reinhard02Params r{.color = color};
        EXPECT_EQ(reinhard02(img, r), via_plane([&](std::span<float> l, std::vector<float>* c) {
                      reinhard02_luminance(l, img.width(), img.height(), r, c);
                  }));
        const Reinhard02Params auto_key{.auto_key = true, .color = color};
        EXPECT_EQ(reinhard02(img, auto_key), via_plane([&](std::span<float> l, std::vector<float>* c) {
                      reinhard02_luminance(l, img.width(), img.height(), auto_key, c);
                  }));
        const Drago03Params d{.color = color};
        EXPECT_EQ(drago03(img, d), via_plane([&](std::span<float> l, std::vector<float>* c) {
                      drago03_luminance(l, img.width(), img.height(), d, c);
                  }));
    }
}

}  // namespace
}  // namespace hdrtone::tmo
