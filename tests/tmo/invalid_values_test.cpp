// SPDX-License-Identifier: MIT
// NaN, infinite and negative inputs: tone_map treats them as 0 for every operator, counts them
// in its report, and its results are finite (and in [0, 1] when encoded for display).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hdrtone/registry.hpp"

namespace hdrtone {
namespace {

Image with_invalid_values() {
    Image img(16, 8);
    float v = 0.001f;
    for (float& x : img.values()) x = (v *= 1.07f);
    img.values()[0] = std::numeric_limits<float>::quiet_NaN();
    img.values()[5] = std::numeric_limits<float>::infinity();
    img.values()[7] = -std::numeric_limits<float>::infinity();
    img.values()[9] = -3.0f;
    img.values()[11] = -0.5f;
    img.values()[13] = std::numeric_limits<float>::max();
    return img;
}

TEST(InvalidValues, EveryOperatorCountsThemAndGivesFiniteResults) {
    const Image img = with_invalid_values();
    for (const OperatorSpec* op : operators()) {
        SCOPED_TRACE(std::string(op->name));
        ToneMapReport report;
        const Image out = tone_map(*op, img, default_values(*op), &report);
        EXPECT_EQ(report.non_finite, 3u);
        EXPECT_EQ(report.negative, 2u);
        for (float v : out.values()) {
            ASSERT_TRUE(std::isfinite(v));
            ASSERT_GE(v, 0.0f);
            ASSERT_LE(v, 1.0f);
        }
    }
}

TEST(InvalidValues, TreatedExactlyAsZero) {
    Image bad = with_invalid_values();
    Image zero = bad;
    for (float& v : zero.values())
        if (!std::isfinite(v) || v < 0) v = 0;
    for (const OperatorSpec* op : operators()) {
        SCOPED_TRACE(std::string(op->name));
        EXPECT_EQ(tone_map(*op, bad, default_values(*op)), tone_map(*op, zero, default_values(*op)));
    }
}

TEST(InvalidValues, ValidImagesReportNothing) {
    Image img(4, 4);
    for (float& v : img.values()) v = 0.5f;
    ToneMapReport report{.non_finite = 7, .negative = 7};
    tone_map(*operators()[0], img, default_values(*operators()[0]), &report);
    EXPECT_EQ(report.non_finite, 0u);
    EXPECT_EQ(report.negative, 0u);
}

TEST(MemoryEstimate, CoversTheMeasuredPeaks) {
    // Peak RSS per pixel of whole runs measured with /usr/bin/time (see OperatorSpec): the
    // estimate checked before allocating must not be below it.
    // Measured on 0.7 Mpx with one thread, the image and the program included: 18 B/px for
    // pointwise operators, 22-30 for global ones (30: mantiuk08), 38 for the cheapest local one
    // (reinhard02 --local; the others' own measurements are in their registry entries). The
    // scope the registry declares says which floor applies.
    for (const OperatorSpec* op : operators()) {
        const Scope widest = op->local_switch.empty() ? op->scope : Scope::local;
        const std::uint64_t measured = widest == Scope::local ? 38 : widest == Scope::global ? 30 : 18;
        EXPECT_GE(tone_map_bytes_per_pixel(*op), measured) << op->name;
    }
}

}  // namespace
}  // namespace hdrtone
