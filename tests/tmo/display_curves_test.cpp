// SPDX-License-Identifier: MIT
// The display curves against the golden values of operators.md section 3.8 (computed there
// with an independent numpy re-implementation), to 1e-3, grey input r = g = b = x.

#include "hdrtone/tmo/display_curves.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "hdrtone/registry.hpp"

namespace hdrtone::tmo {
namespace {

constexpr std::array<float, 8> xs{0.01f, 0.18f, 0.5f, 1.0f, 2.0f, 4.0f, 8.0f, 16.0f};

void expect_row(const char* name, const std::function<float(float)>& f, const std::array<double, 8>& want) {
    for (std::size_t i = 0; i < xs.size(); ++i)
        EXPECT_NEAR(f(xs[i]), want[i], 1e-3) << name << " at x = " << xs[i];
}

TEST(DisplayCurves, GoldenValuesOfSection38) {
    const float inf = std::numeric_limits<float>::infinity();
    expect_row("x/(1+x)", [&](float x) { return reinhard_extended(x, inf); },
               {0.0099, 0.1525, 0.3333, 0.5000, 0.6667, 0.8000, 0.8889, 0.9412});
    expect_row("extended Reinhard Lw=4", [](float x) { return reinhard_extended(x, 4.0f); },
               {0.0099, 0.1543, 0.3438, 0.5312, 0.7500, 1.0000, 1.3333, 1.8824});
    expect_row("ACES Narkowicz raw", [](float x) { return std::min(1.0f, aces_narkowicz(x)); },
               {0.0038, 0.2669, 0.6163, 0.8038, 0.9149, 0.9734, 1.0000, 1.0000});
    expect_row("ACES Narkowicz x0.6", [](float x) { return std::min(1.0f, aces_narkowicz(0.6f * x)); },
               {0.0019, 0.1401, 0.4385, 0.6733, 0.8397, 0.9342, 0.9833, 1.0000});
    expect_row("ACES Hill", [](float x) { return aces_hill(Rgb{x, x, x})[1]; },
               {0.0011, 0.1056, 0.3743, 0.6191, 0.8036, 0.9090, 0.9630, 0.9899});
    expect_row("Hable", [](float x) { return hable(x); },
               {0.0077, 0.1283, 0.3043, 0.4929, 0.7132, 0.9180, 1.0717, 1.1696});
    expect_row("PBR Neutral", [](float x) { return pbr_neutral(Rgb{x, x, x})[0]; },
               {0.0006, 0.1400, 0.4600, 0.8691, 0.9600, 0.9833, 0.9923, 0.9963});
    expect_row("AgX encoded", [](float x) { return agx_minimal(Rgb{x, x, x})[0]; },
               {0.0977, 0.4967, 0.6778, 0.7867, 0.8737, 0.9340, 0.9706, 0.9976});
    expect_row("AgX ^2.2", [](float x) { return std::pow(agx_minimal(Rgb{x, x, x})[2], 2.2f); },
               {0.0060, 0.2145, 0.4250, 0.5900, 0.7431, 0.8606, 0.9364, 0.9947});
    expect_row("Lottes", [](float x) { return lottes(x); },
               {0.0038, 0.2670, 0.6218, 0.8062, 0.9081, 0.9635, 1.0000, 1.0299});
}

TEST(DisplayCurves, ColourCheckOfSection38) {
    const Rgb in{4.0f, 0.2f, 0.2f};
    const Rgb hill = aces_hill(in), pbr = pbr_neutral(in), agx = agx_minimal(in);
    const Rgb want_hill{1.000f, 0.319f, 0.207f}, want_pbr{0.983f, 0.331f, 0.331f}, want_agx{0.982f, 0.606f, 0.606f};
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(hill[c], want_hill[c], 1e-3) << "Hill channel " << c;
        EXPECT_NEAR(pbr[c], want_pbr[c], 1e-3) << "PBR Neutral channel " << c;
        EXPECT_NEAR(agx[c], want_agx[c], 1e-3) << "AgX channel " << c;
    }
}

TEST(DisplayCurves, LooksChangeAgx) {
    const Rgb in{0.5f, 0.3f, 0.1f};
    const Rgb none = agx_minimal(in), golden = agx_minimal(in, {.look = AgxLook::golden}),
              punchy = agx_minimal(in, {.look = AgxLook::punchy});
    EXPECT_LT(golden[2], none[2]);  // golden: blue slope 0.5, a warmer picture
    // punchy: more saturated (larger spread between channels)
    EXPECT_GT(punchy[0] - punchy[2], none[0] - none[2]);
}

TEST(DisplayCurves, OutputKindsFollowSection3) {
    for (const char* name : {"aces", "aces-hill", "hable", "pbr-neutral", "lottes", "reinhard-extended"}) {
        ASSERT_NE(find_operator(name), nullptr) << name;
        EXPECT_EQ(find_operator(name)->output, OutputKind::display_linear) << name;
    }
    ASSERT_NE(find_operator("agx"), nullptr);
    EXPECT_EQ(find_operator("agx")->output, OutputKind::display_encoded);
}

TEST(DisplayCurves, HableWhiteMapsToOne) {
    EXPECT_NEAR(hable(11.2f / 2.0f), 1.0f, 1e-6);
    EXPECT_NEAR(hable(3.0f, {.white = 6.0f}), 1.0f, 1e-6);
}

}  // namespace
}  // namespace hdrtone::tmo
