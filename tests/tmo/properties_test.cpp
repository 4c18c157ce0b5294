// SPDX-License-Identifier: MIT
// Properties every operator of the registry must have, through tone_map (the common
// pipeline): finite output within [0, 1] after encoding, monotone in input luminance for the
// global ones, bit-identical with 1 and N threads. Also the pipeline itself: exposure and
// encoding.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"

namespace hdrtone {
namespace {

// The sample scene with invalid values sprinkled in (NaN and negative count as 0).
Image test_image() {
    Image img = make_sample_scene(300, 200);  // several row chunks
    img.at(3, 3)[0] = std::numeric_limits<float>::quiet_NaN();
    img.at(10, 7)[1] = -2.0f;
    for (int c = 0; c < 3; ++c) img.at(20, 20)[c] = 0.0f;
    return img;
}

// Configurations to check: every operator with its defaults, plus the local Reinhard.
struct Config {
    const OperatorSpec* op;
    std::vector<std::pair<std::string, std::string>> values;
    std::string name() const {
        std::string n(op->name);
        for (const auto& [k, v] : values) n += " --" + k + (v.empty() ? "" : " " + v);
        return n;
    }
};

std::vector<Config> configs() {
    std::vector<Config> all;
    for (const OperatorSpec* op : operators()) all.push_back({op, {}});
    all.push_back({find_operator("reinhard02"), {{"local", ""}}});
    all.push_back({find_operator("reinhard02"), {{"color", "mantiuk09"}, {"saturation", "0.8"}}});
    all.push_back({find_operator("drago03"), {{"color", "mantiuk09"}}});
    all.push_back({find_operator("reinhard02"), {{"encode", "gamma:2.2"}, {"exposure", "-1.5"}}});
    return all;
}

ParamValues values_of(const Config& c) {
    ParamValues v = default_values(*c.op);
    for (const auto& [k, val] : c.values) set_param(*c.op, v, k, val);
    return v;
}

TEST(OperatorProperties, FiniteAndWithinUnitRangeAfterEncoding) {
    const Image img = test_image();
    for (const Config& c : configs()) {
        const Image out = tone_map(*c.op, img, values_of(c));
        ASSERT_EQ(out.width(), img.width()) << c.name();
        std::size_t bad = 0;
        for (float v : out.values()) bad += !(std::isfinite(v) && v >= 0.0f && v <= 1.0f);
        EXPECT_EQ(bad, 0u) << c.name();
    }
}

TEST(OperatorProperties, GlobalOperatorsAreMonotoneInLuminance) {
    // Grey and coloured ramps over 6 decades, one pixel per step.
    const int n = 241;
    for (const std::array<float, 3> tint : {std::array{1.0f, 1.0f, 1.0f}, std::array{1.0f, 0.45f, 0.2f}}) {
        Image ramp(n, 1);
        for (int i = 0; i < n; ++i)
            for (int c = 0; c < 3; ++c) ramp.at(i, 0)[c] = tint[c] * std::pow(10.0f, -3.0f + 6.0f * i / (n - 1));
        for (const Config& c : configs()) {
            // Pointwise and global operators map luminance through one curve (the registry's
            // scope says which they are); local ones may not be monotone, by design.
            if (scope_of(*c.op, values_of(c)) == Scope::local) continue;
            // Mantiuk 2009 colour correction: with sum_c w_c r_c = 1 for the channel ratios r_c,
            // the output luminance is L_out * sum_c w_c r_c^s, a convex function of s that is 1
            // at s = 0 and s = 1 and below 1 between. Where the curve's slope (and so s) rises
            // from the flat black end, a tinted colour's luminance dips: a property of the
            // model. Its tone curve itself is checked for monotonicity in mantiuk08_test.cpp.
            if (c.op->name == "mantiuk08" && tint[1] != 1.0f) continue;
            const Image out = tone_map(*c.op, ramp, values_of(c));
            // AgX minimal's outset matrix has negative entries: once the brightest channel of a
            // tinted colour reaches the top of the log window, the others still rise and pull
            // it down, so its encoded luminance drops by up to 2.1e-5 per 6/240-decade step
            // (measured; 1/190 of an 8-bit step). That is the published curve; allow 3e-5.
            const float slack = c.op->name == "agx" ? 3e-5f : 1e-6f;
            for (int i = 1; i < n; ++i) {
                auto a = out.at(i - 1, 0), b = out.at(i, 0);
                EXPECT_GE(luminance(b[0], b[1], b[2]), luminance(a[0], a[1], a[2]) - slack)
                    << c.name() << " step " << i << " tint " << tint[1];
            }
        }
    }
}

TEST(OperatorProperties, IdenticalWithOneAndManyThreads) {
    const Image img = test_image();
    for (const Config& c : configs()) {
        set_thread_limit(1);
        const Image one = tone_map(*c.op, img, values_of(c));
        set_thread_limit(4);
        const Image many = tone_map(*c.op, img, values_of(c));
        set_thread_limit(0);
        EXPECT_TRUE(one == many) << c.name();
    }
}

TEST(Pipeline, ExposureMultipliesTheInput) {
    const OperatorSpec& op = *find_operator("clamp");
    Image img(2, 1);
    img.at(0, 0)[0] = 0.1f;
    img.at(1, 0)[0] = 0.3f;
    ParamValues v = default_values(op);
    set_param(op, v, "exposure", "1");
    const Image out = tone_map(op, img, v);
    EXPECT_FLOAT_EQ(out.at(0, 0)[0], 0.2f);
    EXPECT_FLOAT_EQ(out.at(1, 0)[0], 0.6f);
}

TEST(Pipeline, EncodingOnlyForDisplayLinearOperators) {
    for (const OperatorSpec* op : operators()) {
        const bool has_encode = find_param(*op, "encode") != nullptr;
        EXPECT_EQ(has_encode, op->output == OutputKind::display_linear) << op->name;
        EXPECT_NE(find_param(*op, "exposure"), nullptr) << op->name;
        for (const ParamSpec& p : op->params) {
            EXPECT_NE(p.name, "exposure") << op->name << " declares a pipeline parameter";
            EXPECT_NE(p.name, "encode") << op->name << " declares a pipeline parameter";
        }
    }
    const OperatorSpec& aces = *find_operator("aces");
    Image img(1, 1);
    img.at(0, 0)[0] = img.at(0, 0)[1] = img.at(0, 0)[2] = 0.18f;
    ParamValues v = default_values(aces);
    const float srgb = tone_map(aces, img, v).at(0, 0)[0];
    set_param(aces, v, "encode", "linear");
    const float linear = tone_map(aces, img, v).at(0, 0)[0];
    set_param(aces, v, "encode", "gamma:2");
    const float gamma2 = tone_map(aces, img, v).at(0, 0)[0];
    EXPECT_NEAR(linear, 0.1401f, 1e-3);
    EXPECT_NEAR(srgb, encode_srgb(linear), 1e-6);
    EXPECT_NEAR(gamma2, std::sqrt(linear), 1e-6);
}

TEST(Pipeline, BadEncodingsAreUsageErrors) {
    const OperatorSpec& op = *find_operator("reinhard02");
    ParamValues v = default_values(op);
    for (const char* bad : {"gamma:", "gamma:0", "gamma:-2", "gamma:2x", "srgb2", "", "gamma:inf"})
        EXPECT_THROW(set_param(op, v, "encode", bad), UsageError) << bad;
    EXPECT_NO_THROW(set_param(op, v, "encode", "gamma:1.8"));
    EXPECT_EQ(parse_encoding("gamma:1.8").gamma, 1.8);
}

}  // namespace
}  // namespace hdrtone
