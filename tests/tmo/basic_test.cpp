// SPDX-License-Identifier: MIT
// The assignment's five operators on hand-computed values, their special cases, and their
// registry entries.

#include "hdrtone/tmo/basic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/stats.hpp"

namespace hdrtone {
namespace {

// One row: 0, 0.5, 1, 2, 4 (max), 8 is not there: max = 4; the last pixel holds 1, 3, 0.25.
Image sample() {
    Image img(3, 1);
    const float v[9] = {0.0f, 0.5f, 1.0f, 2.0f, 4.0f, 0.1f, 1.0f, 3.0f, 0.25f};
    std::copy(v, v + 9, img.values().begin());
    return img;
}

void expect_values(const Image& img, std::initializer_list<double> expected) {
    ASSERT_EQ(img.value_count(), expected.size());
    std::size_t i = 0;
    for (double e : expected) {
        EXPECT_NEAR(img.values()[i], e, 1e-6) << "value " << i;
        ++i;
    }
}

TEST(BasicOperators, Clamp) { expect_values(tmo::clamp(sample()), {0, 0.5, 1, 1, 1, 0.1, 1, 1, 0.25}); }

TEST(BasicOperators, Equalize) {
    expect_values(tmo::equalize(sample()), {0, 0.125, 0.25, 0.5, 1, 0.025, 0.25, 0.75, 0.0625});
    // [min, max] = [0, 4] here; shift it to see from_min.
    Image shifted = sample();
    for (float& v : shifted.values()) v += 1.0f;  // [1, 5]
    expect_values(tmo::equalize(shifted, {.from_min = true}),
                  {0, 0.125, 0.25, 0.5, 1, 0.025, 0.25, 0.75, 0.0625});
}

TEST(BasicOperators, EqualizeClamp) {
    expect_values(tmo::equalize_clamp(sample(), {.value = 2.0f}),
                  {0, 0.25, 0.5, 1, 1, 0.05, 0.5, 1, 0.125});
}

TEST(BasicOperators, Gamma) {
    const double g = 2.0;  // v' = sqrt(v / 4)
    expect_values(tmo::gamma(sample(), {.gamma = static_cast<float>(g)}),
                  {0, std::sqrt(0.125), 0.5, std::sqrt(0.5), 1, std::sqrt(0.025), 0.5, std::sqrt(0.75), 0.25});
}

TEST(BasicOperators, ClampGamma) {
    // v' = (min(v, 2) / 2)^(1/2.2)
    Image out = tmo::clamp_gamma(sample(), {.value = 2.0f, .gamma = 2.2f});
    const float in[9] = {0.0f, 0.5f, 1.0f, 2.0f, 4.0f, 0.1f, 1.0f, 3.0f, 0.25f};
    for (int i = 0; i < 9; ++i) {
        EXPECT_NEAR(out.values()[i], std::pow(std::min(in[i], 2.0f) / 2.0, 1 / 2.2), 1e-6) << i;
    }
}

TEST(BasicOperators, SpecialCasesOfEachOther) {
    const Image img = sample();
    const float max = max_value(img);
    EXPECT_EQ(tmo::equalize_clamp(img, {.value = 1.0f}), tmo::clamp(img));
    EXPECT_EQ(tmo::equalize_clamp(img, {.value = max}), tmo::equalize(img));
    EXPECT_EQ(tmo::clamp_gamma(img, {.value = max, .gamma = 2.2f}), tmo::gamma(img, {.gamma = 2.2f}));
    Image a = tmo::clamp_gamma(img, {.value = 1.0f, .gamma = 1.0f});
    Image b = tmo::clamp(img);
    for (std::size_t i = 0; i < a.value_count(); ++i) EXPECT_NEAR(a.values()[i], b.values()[i], 1e-7);
}

TEST(BasicOperators, NonFiniteAndNegativeInputsGiveFiniteOutput) {
    Image img(4, 1);
    const float v[12] = {NAN, -1.0f, INFINITY, 2.0f, 0.5f, -INFINITY, 1, 1, 1, 0, 0, 0};
    std::copy(v, v + 12, img.values().begin());
    for (const OperatorSpec* op : operators()) {
        Image out = tone_map(*op, img, default_values(*op));
        for (float o : out.values()) {
            EXPECT_TRUE(std::isfinite(o)) << op->name;
        }
    }
}

TEST(BasicOperators, SameResultWithOneAndManyThreads) {
    Image img(300, 200);
    for (std::size_t i = 0; i < img.value_count(); ++i) img.values()[i] = std::fmod(i * 0.37f, 17.0f);
    for (const OperatorSpec* op : operators()) {
        set_thread_limit(1);
        Image one = tone_map(*op, img, default_values(*op));
        set_thread_limit(4);
        Image four = tone_map(*op, img, default_values(*op));
        set_thread_limit(0);
        EXPECT_EQ(one, four) << op->name;
    }
}

TEST(Registry, ParametersAreParsedStrictlyAndRangeChecked) {
    const OperatorSpec* op = find_operator("clamp-gamma");
    ASSERT_NE(op, nullptr);
    ParamValues v = default_values(*op);
    EXPECT_FLOAT_EQ(v.number("gamma"), 2.2f);
    EXPECT_FLOAT_EQ(v.number("value"), 1.0f);
    set_param(*op, v, "gamma", "1.8");
    EXPECT_DOUBLE_EQ(v.number("gamma"), 1.8);
    EXPECT_THROW(set_param(*op, v, "gamma", "0"), UsageError);
    EXPECT_THROW(set_param(*op, v, "gamma", "-2"), UsageError);
    EXPECT_THROW(set_param(*op, v, "gamma", "2.2x"), UsageError);
    EXPECT_THROW(set_param(*op, v, "gamma", ""), UsageError);
    EXPECT_THROW(set_param(*op, v, "gamma", "nan"), UsageError);
    EXPECT_THROW(set_param(*op, v, "value", "inf"), UsageError);
    EXPECT_THROW(set_param(*op, v, "nonsense", "1"), UsageError);
    try {
        set_param(*op, v, "gamma", "0");
    } catch (const UsageError& e) {
        EXPECT_STREQ(e.what(), "clamp-gamma: --gamma expects a value > 0, got \"0\"");
    }
    EXPECT_DOUBLE_EQ(v.number("gamma"), 1.8);  // unchanged by the failed attempts
}

TEST(Registry, EveryOperatorIsComplete) {
    ASSERT_GE(operators().size(), 5u);
    for (const OperatorSpec* op : operators()) {
        EXPECT_FALSE(op->name.empty());
        EXPECT_FALSE(op->summary.empty()) << op->name;
        EXPECT_FALSE(op->description.empty()) << op->name;
        EXPECT_FALSE(op->reference.empty()) << op->name;
        EXPECT_NE(op->apply, nullptr) << op->name;
        EXPECT_EQ(find_operator(op->name), op);
        for (const ParamSpec& p : op->params) EXPECT_FALSE(p.help.empty()) << op->name << " --" << p.name;
    }
}

}  // namespace
}  // namespace hdrtone
