// SPDX-License-Identifier: MIT
// SequenceToneMapper (hdrtone/sequence.hpp): the leaky integrator of the operators' statistics.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "hdrtone/error.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/sequence.hpp"

namespace hdrtone {
namespace {

bool same_bits(const Image& a, const Image& b) {
    return a.width() == b.width() && a.height() == b.height() &&
           std::memcmp(a.values().data(), b.values().data(), a.values().size_bytes()) == 0;
}

// The scene with its top fifth multiplied by `gain`.
Image lit(const Image& base, float gain) {
    Image img = base;
    for (int y = 0; y < img.height() / 5; ++y)
        for (float& v : img.row(y)) v *= gain;
    return img;
}

// The mean of the lower four fifths, in 8-bit code values.
double lower_mean(const Image& img) {
    double sum = 0;
    std::size_t n = 0;
    for (int y = img.height() / 5; y < img.height(); ++y)
        for (float v : img.row(y)) {
            sum += std::round(std::clamp(v, 0.0f, 1.0f) * 255.0f);
            ++n;
        }
    return sum / static_cast<double>(n);
}

TEST(Sequence, FirstFrameAndConstantFramesAreTheFrameByFrameResult) {
    const OperatorSpec& op = *find_operator("reinhard02");
    const ParamValues values = default_values(op);
    const Image scene = make_sample_scene(160, 100);
    SequenceToneMapper seq(op, values, {.fps = 25, .adapt_seconds = 0.5});
    const Image expected = tone_map(op, scene, values);
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(seq.next(scene), expected)) << "frame " << k;
    EXPECT_NEAR(seq.alpha(), 1 - std::exp(-1.0 / 12.5), 1e-12);
}

TEST(Sequence, NoTimeConstantIsFrameByFrame) {
    const OperatorSpec& op = *find_operator("drago03");
    const ParamValues values = default_values(op);
    const Image scene = make_sample_scene(160, 100);
    SequenceToneMapper seq(op, values, {.fps = 25, .adapt_seconds = 0});
    seq.next(scene);
    const Image bright = lit(scene, 50);
    EXPECT_TRUE(same_bits(seq.next(bright), tone_map(op, bright, values)));
}

TEST(Sequence, AStepIsFollowedSmoothlyInTheLogDomain) {
    const OperatorSpec& op = *find_operator("reinhard02");
    const ParamValues values = default_values(op);
    const Image scene = make_sample_scene(200, 120);
    const Image bright = lit(scene, 50);
    SequenceToneMapper seq(op, values, {.fps = 25, .adapt_seconds = 0.5});
    const double before_mean = lower_mean(seq.next(scene));
    const double la0 = seq.smoothed()[0];
    const double jump = before_mean - lower_mean(tone_map(op, bright, values));  // frame by frame
    ASSERT_GT(jump, 5.0);  // the lower part does get darker when the top lights up
    double previous = before_mean, la_prev = la0;
    double la_target = 0;
    for (int k = 1; k <= 40; ++k) {
        const double m = lower_mean(seq.next(bright));
        la_target = seq.measured()[0];
        EXPECT_LE(std::abs(m - previous), jump / 4) << "frame " << k;
        // log s_k - log s_{k-1} = alpha (log x - log s_{k-1}): monotone, never overshooting.
        const double la = seq.smoothed()[0];
        EXPECT_GT(la, la_prev) << k;
        EXPECT_LE(la, la_target * (1 + 1e-12)) << k;
        EXPECT_NEAR(std::log(la / la_prev), seq.alpha() * std::log(la_target / la_prev), 1e-9) << k;
        previous = m;
        la_prev = la;
    }
    // After 40 frames (1.6 s, 3.2 time constants) most of the way there.
    EXPECT_GT(std::log(la_prev / la0), 0.9 * std::log(la_target / la0));
}

TEST(Sequence, RefusesWhatDoesNotSplit) {
    const OperatorSpec& fattal = *find_operator("fattal02");
    EXPECT_THROW(SequenceToneMapper(fattal, default_values(fattal)), UsageError);
    const OperatorSpec& r02 = *find_operator("reinhard02");
    EXPECT_THROW(SequenceToneMapper(r02, default_values(r02), {.fps = 0}), UsageError);
    EXPECT_THROW(SequenceToneMapper(r02, default_values(r02), {.fps = 25, .adapt_seconds = -1}), UsageError);
}

TEST(Sequence, PointwiseOperatorsAreFrameByFrame) {
    const OperatorSpec& op = *find_operator("aces");
    const ParamValues values = default_values(op);
    const Image scene = make_sample_scene(64, 40);
    SequenceToneMapper seq(op, values);
    seq.next(scene);
    const Image bright = lit(scene, 50);
    EXPECT_TRUE(same_bits(seq.next(bright), tone_map(op, bright, values)));
    EXPECT_TRUE(seq.smoothed().empty());
}

}  // namespace
}  // namespace hdrtone
