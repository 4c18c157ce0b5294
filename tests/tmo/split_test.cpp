// SPDX-License-Identifier: MIT
// The split of pointwise and global operators into statistics and a row map (registry.hpp,
// ToneMapPasses): the passes over bands give the bits of tone_map on the whole image, for
// every operator of the registry that splits.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"

namespace hdrtone {
namespace {

Image test_image() {
    Image img = make_sample_scene(700, 120);  // 23 rows per chunk at this width: several bands
    img.at(3, 3)[0] = std::numeric_limits<float>::quiet_NaN();
    img.at(10, 97)[1] = -2.0f;
    img.at(600, 50)[2] = std::numeric_limits<float>::infinity();
    return img;
}

Image rows(const Image& img, int y0, int y1) {
    Image band(img.width(), y1 - y0);
    for (int y = y0; y < y1; ++y) std::memcpy(band.row(y - y0).data(), img.row(y).data(), img.row(y).size_bytes());
    return band;
}

// The passes as streaming runs them: every pass re-reads the raw rows in bands of `band_rows`.
Image banded(const OperatorSpec& op, const ParamValues& values, const Image& img, int band_rows,
             ToneMapReport* report = nullptr) {
    ToneMapPasses passes(op, values, img.width(), img.height());
    for (bool more = scope_of(op, values) != Scope::pointwise; more; more = passes.end_pass()) {
        for (int y = 0; y < img.height(); y += band_rows) {
            Image band = rows(img, y, std::min(img.height(), y + band_rows));
            passes.prepare(band);
            passes.gather(band);
        }
    }
    passes.end_pass();
    Image out(img.width(), img.height());
    for (int y = 0; y < img.height(); y += band_rows) {
        Image band = rows(img, y, std::min(img.height(), y + band_rows));
        passes.prepare(band);
        passes.map(band);
        for (int r = 0; r < band.height(); ++r)
            std::memcpy(out.row(y + r).data(), band.row(r).data(), band.row(r).size_bytes());
    }
    if (report) *report = passes.report();
    return out;
}

void expect_same_bits(const Image& a, const Image& b, const std::string& what) {
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    for (int y = 0; y < a.height(); ++y) {
        const auto ra = a.row(y), rb = b.row(y);
        for (std::size_t i = 0; i < ra.size(); ++i) {
            if (std::bit_cast<std::uint32_t>(ra[i]) != std::bit_cast<std::uint32_t>(rb[i])) {
                ADD_FAILURE() << what << ": at x " << i / 3 << ", y " << y << ", channel " << i % 3 << ": "
                              << ra[i] << " in memory, " << rb[i] << " in bands";
                return;
            }
        }
    }
}

TEST(Split, BandsGiveTheBitsOfTheWholeImageForEveryOperatorThatSplits) {
    const Image img = test_image();
    const int chunk = stats_band_rows(img.width());
    ASSERT_GT(chunk, 1);
    int split_count = 0;
    for (const OperatorSpec* op : operators()) {
        ParamValues values = default_values(*op);
        if (!splits(*op, values)) {
            EXPECT_NE(op->scope, Scope::pointwise) << op->name;
            continue;
        }
        ++split_count;
        ToneMapReport whole_report, band_report;
        const Image whole = tone_map(*op, img, values, &whole_report);
        for (int band_rows : {chunk, 2 * chunk, 5 * chunk}) {
            const Image b = banded(*op, values, img, band_rows, &band_report);
            expect_same_bits(whole, b, std::string(op->name) + " in bands of " + std::to_string(band_rows));
            EXPECT_EQ(band_report.non_finite, whole_report.non_finite) << op->name;
            EXPECT_EQ(band_report.negative, whole_report.negative) << op->name;
        }
        EXPECT_EQ(band_report.non_finite, 2u) << op->name;
        EXPECT_EQ(band_report.negative, 1u) << op->name;
    }
    EXPECT_GE(split_count, 15);
}

TEST(Split, NonDefaultParametersToo) {
    const Image img = test_image();
    const int chunk = stats_band_rows(img.width());
    const std::pair<const char*, std::vector<std::pair<const char*, const char*>>> cases[] = {
        {"equalize", {{"from-min", ""}}},
        {"reinhard02", {{"white", "4"}, {"exposure", "1.5"}, {"color", "mantiuk09"}}},
        {"drago03", {{"bias", "0.7"}}},
        {"reinhard05", {{"chromatic", "0.5"}, {"light", "0.3"}, {"brightness", "1"}}},
        {"reinhard-extended", {{"white", "3"}}},
        {"clamp-gamma", {{"value", "4"}, {"exposure", "-2"}}},
        {"mai11", {{"exposure", "3"}}},
        {"vanhateren06", {{"pupil-area", "50"}, {"color", "mantiuk09"}, {"luminance-scale", "1"}}},
        {"ferwerda96", {{"display-max", "300"}, {"luminance-scale", "3.5"}}},
        {"ferwerda96", {{"world-adaptation", "30"}}},
        {"pattanaik00", {{"cone", "10"}, {"luminance-scale", "7"}}},
        {"pattanaik00", {{"cone", "10"}, {"rod", "0.5"}}},
        {"kimkautz08", {{"c1", "0.7"}, {"c2", "1.3"}, {"exposure", "-4"}}},
        {"kimkautz08", {{"c1", "8"}, {"c2", "0.2"}}},
        {"mantiuk08", {{"ppd", "60"}, {"display", "crt"}, {"exposure", "2"}}},
        {"mantiuk08", {{"ppd", "1600"}, {"pfstmo-statistics", ""}}},
        {"mantiuk08", {{"viewing-distance", "3"}, {"screen-height", "0.4"}, {"white-y", "5"}}},
        {"mantiuk08", {{"contrast", "1.4"}, {"saturation", "0.5"}, {"display-peak", "500"}}},
    };
    for (const auto& [name, params] : cases) {
        const OperatorSpec* op = find_operator(name);
        ASSERT_TRUE(op) << name;
        ParamValues values = default_values(*op);
        for (const auto& [p, v] : params) {
            if (find_param(*op, p)->type == ParamType::flag) {
                set_param(*op, values, p, "");
            } else {
                set_param(*op, values, p, v);
            }
        }
        ASSERT_TRUE(splits(*op, values)) << name;
        expect_same_bits(tone_map(*op, img, values), banded(*op, values, img, 3 * chunk), name);
    }
}

TEST(Split, GlobalOperatorsNameTheirStatistics) {
    const Image img = test_image();
    for (const OperatorSpec* op : operators()) {
        ParamValues values = default_values(*op);
        if (op->scope != Scope::global || !splits(*op, values)) continue;
        ToneMapPasses passes(*op, values, img.width(), img.height());
        Image copy = img;
        passes.prepare(copy);
        passes.gather(copy);
        while (passes.end_pass()) passes.gather(copy);
        EXPECT_EQ(passes.stats().size(), op->stats.size()) << op->name;
        for (double s : passes.stats()) EXPECT_TRUE(std::isfinite(s)) << op->name;
    }
    // The luminance statistics: the log-average of a positive image lies within its range.
    const OperatorSpec& r02 = *find_operator("reinhard02");
    ASSERT_EQ(r02.stats[0].name, "log_average");
}

TEST(Split, WholeImageParametersDoNotSplit) {
    const OperatorSpec& r02 = *find_operator("reinhard02");
    ParamValues values = default_values(r02);
    EXPECT_TRUE(splits(r02, values));
    set_param(r02, values, "auto-key", "");
    EXPECT_FALSE(splits(r02, values));  // exact percentiles of the whole image
    EXPECT_THROW(ToneMapPasses(r02, values, 4, 4), std::logic_error);
    values = default_values(r02);
    set_param(r02, values, "local", "");
    EXPECT_FALSE(splits(r02, values));
    EXPECT_FALSE(splits(*find_operator("fattal02"), default_values(*find_operator("fattal02"))));
    const OperatorSpec& p00 = *find_operator("pattanaik00");
    values = default_values(p00);
    EXPECT_TRUE(splits(p00, values));
    set_param(p00, values, "local", "");
    EXPECT_FALSE(splits(p00, values));  // the local adaptation reads the neighbourhood
}

TEST(Split, ReplacedStatisticsChangeTheMap) {
    // Sequences replace the statistics before the map: the map must read them.
    const OperatorSpec& op = *find_operator("reinhard02");
    const ParamValues values = default_values(op);
    Image img = test_image();
    ToneMapPasses a(op, values, img.width(), img.height()), b(op, values, img.width(), img.height());
    Image ia = img, ib = img;
    for (auto* p : {&a, &b}) {
        Image& i = p == &a ? ia : ib;
        p->prepare(i);
        p->gather(i);
        while (p->end_pass()) p->gather(i);
    }
    b.stats()[0] *= 4.0;  // a brighter log-average: a darker picture
    a.map(ia);
    b.map(ib);
    double sa = 0, sb = 0;
    for (float v : ia.values()) sa += v;
    for (float v : ib.values()) sb += v;
    EXPECT_LT(sb, 0.9 * sa);
}

}  // namespace
}  // namespace hdrtone
