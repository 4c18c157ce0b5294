// SPDX-License-Identifier: MIT
// Mantiuk 2008 as a whole: properties of the curve and of the result on real and synthetic
// images, threads, the options, and the registry entry.

#include "hdrtone/tmo/mantiuk08.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "support/test_support.hpp"

namespace hdrtone::tmo {
namespace {

const Image& atrium() {
    static const Image img = read_image(test::data_file("ppm/mpi_atrium_3.ppm")).image;
    return img;
}
const Image& kiara() {
    static const Image img = read_image(test::data_file("ppm/kiara_1_dawn_1k.ppm")).image;
    return img;
}

// Luminance ramp over `decades` (from 1) with a fine texture, so every level has contrast.
Image textured_ramp(double decades, int width = 256, int height = 64) {
    Image img(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double l = std::pow(10.0, decades * x / (width - 1) + 0.05 * ((x + y) % 3 - 1));
            auto p = img.at(x, y);
            p[0] = static_cast<float>(l * 1.2);
            p[1] = static_cast<float>(l);
            p[2] = static_cast<float>(l * 0.7);
        }
    return img;
}

void expect_curve_fills_the_display(const ToneCurve& c, const DisplayModel& d, const char* what) {
    for (int i = 1; i < static_cast<int>(c.log_display.size()); ++i)
        EXPECT_GE(c.log_display[i], c.log_display[i - 1]) << what << ": not monotone at node " << i;
    // The top of the image's range lands on the display's peak and, when the scene has more
    // range than the display, the bottom on its black level (sum d = dynamic range).
    EXPECT_NEAR(c.log_display[c.last_used], std::log10(d.max_luminance()), 1e-9) << what;
    EXPECT_NEAR(c.log_display[c.first_used], std::log10(d.min_luminance()), 1e-6) << what;
    EXPECT_GE(c.log_display.front(), std::log10(d.min_luminance()) - 1e-12) << what;
    EXPECT_LE(c.log_display.back(), std::log10(d.max_luminance()) + 1e-12) << what;
}

TEST(Mantiuk08, CurveIsMonotoneAndUsesTheWholeDisplayRangeOnRealImages) {
    for (const char* preset : {"lcd", "lcd_office", "lcd_bright", "crt"}) {
        const DisplayModel d = display_preset(preset);
        for (const Image* img : {&atrium(), &kiara()}) {
            const Mantiuk08Result r = mantiuk08_with_curve(*img, {.display = d});
            expect_curve_fills_the_display(r.curve, d, preset);
            const auto [lo, hi] =
                std::minmax_element(r.image.values().begin(), r.image.values().end());
            EXPECT_EQ(*lo, 0.0f) << preset;  // black is used ...
            EXPECT_EQ(*hi, 1.0f) << preset;  // ... and so is white
            EXPECT_LT(r.curve.iterations, 200) << preset << ": the iteration did not settle";
        }
    }
}

TEST(Mantiuk08, BitIdenticalWithOneAndManyThreads) {
    set_thread_limit(1);
    const Image one = mantiuk08(kiara());
    set_thread_limit(4);
    const Image four = mantiuk08(kiara());
    set_thread_limit(0);
    EXPECT_TRUE(one == four);
}

TEST(Mantiuk08, OutputIsFiniteDisplayValuesEvenForBadPixels) {
    Image img = textured_ramp(4, 64, 32);
    img.at(3, 3)[0] = std::nanf("");
    img.at(4, 3)[1] = -5;
    img.at(5, 3)[0] = img.at(5, 3)[1] = img.at(5, 3)[2] = 0;
    img.at(6, 3)[2] = std::numeric_limits<float>::infinity();
    const Image out = mantiuk08(img);
    for (float v : out.values()) {
        ASSERT_TRUE(v >= 0 && v <= 1) << v;
    }
}

TEST(Mantiuk08, LowRangeSceneKeepsItsContrastAndEnhancementAddsMore) {
    // Half a decade (0.6 with the texture) fits the bright lcd's 3 decades: the curve need not
    // compress. It expands a little (the display is darker than the 1000 cd/m^2 the scene is
    // seen at, so it needs more contrast for the same response); with e = 2 it is about twice
    // as steep, still within the display.
    const Image img = textured_ramp(0.5);
    const ToneCurve plain =
        mantiuk08_with_curve(img, {.display = display_preset("lcd_bright")}).curve;
    const ToneCurve enhanced =
        mantiuk08_with_curve(img, {.display = display_preset("lcd_bright"), .contrast = 2}).curve;
    const double span = plain.log_display[plain.last_used] - plain.log_display[plain.first_used];
    const double span_e =
        enhanced.log_display[enhanced.last_used] - enhanced.log_display[enhanced.first_used];
    EXPECT_GT(span, 0.6);
    EXPECT_LT(span, 1.5);
    EXPECT_GT(span_e, 1.5 * span);
    const DisplayModel bright = display_preset("lcd_bright");
    EXPECT_LE(span_e, std::log10(bright.max_luminance() / bright.min_luminance()) + 1e-9);
}

TEST(Mantiuk08, WhiteYMapsThatLuminanceToTheDisplayPeak) {
    const double white = 10;  // well below the atrium's maximum (718)
    const ToneCurve free = mantiuk08_with_curve(atrium()).curve;
    const ToneCurve anchored = mantiuk08_with_curve(atrium(), {.white_y = white}).curve;
    const double peak = std::log10(DisplayModel{}.max_luminance());
    EXPECT_LT(free.log_display_at(std::log10(white)), peak - 0.1);
    EXPECT_NEAR(anchored.log_display_at(std::log10(white)), peak, 0.02);
    expect_curve_fills_the_display(anchored, DisplayModel{}, "white-y");
}

TEST(Mantiuk08, SaturationZeroGivesGreyAndOneKeepsHue) {
    const Image img = textured_ramp(3);
    const Image grey = mantiuk08(img, {.saturation = 0});
    for (int y = 0; y < grey.height(); y += 7)
        for (int x = 0; x < grey.width(); x += 5) {
            auto p = grey.at(x, y);
            ASSERT_EQ(p[0], p[1]);
            ASSERT_EQ(p[1], p[2]);
        }
    const Image colour = mantiuk08(img);
    auto p = colour.at(128, 10);
    EXPECT_GT(p[0], p[1]);  // the input's R > G > B order survives
    EXPECT_GT(p[1], p[2]);
}

TEST(Mantiuk08, PfstmoStatisticsOptionChangesTheCurveOnlySlightly) {
    const ToneCurve paper = mantiuk08_with_curve(atrium()).curve;
    const ToneCurve bug = mantiuk08_with_curve(atrium(), {.pfstmo_statistics = true}).curve;
    double largest = 0;
    for (int i = 0; i < static_cast<int>(paper.log_display.size()); ++i)
        largest = std::max(largest, std::abs(paper.log_display[i] - bug.log_display[i]));
    EXPECT_GT(largest, 0);
    EXPECT_LT(largest, 0.05);
}

TEST(Mantiuk08, PixelsPerDegreeChangesTheBands) {
    const ToneCurve near = mantiuk08_with_curve(atrium(), {.pixels_per_degree = 15}).curve;
    const ToneCurve far = mantiuk08_with_curve(atrium(), {.pixels_per_degree = 120}).curve;
    expect_curve_fills_the_display(near, DisplayModel{}, "ppd 15");
    expect_curve_fills_the_display(far, DisplayModel{}, "ppd 120");
    EXPECT_NE(near.log_display, far.log_display);
}

TEST(Mantiuk08, EmptyAndTinyImages) {
    EXPECT_TRUE(mantiuk08(Image()).empty());
    Image one(1, 1);
    one.at(0, 0)[0] = one.at(0, 0)[1] = one.at(0, 0)[2] = 3;
    const Image out = mantiuk08(one);
    ASSERT_EQ(out.width(), 1);
    EXPECT_GT(out.at(0, 0)[1], 0.5f);  // a lone pixel is the image's maximum: near white
}

TEST(Mantiuk08, TableAndPlotShowTheCurve) {
    const Mantiuk08Result r = mantiuk08_with_curve(textured_ramp(3));
    const std::string table = tone_curve_table(r.curve, DisplayModel{});
    EXPECT_NE(table.find("# log10_scene"), std::string::npos);
    const auto lines = std::count(table.begin(), table.end(), '\n');
    EXPECT_EQ(lines, 2 + r.curve.last_used - r.curve.first_used + 1);
    const Image plot = plot_tone_curve(r.curve, DisplayModel{}, 320, 240);
    ASSERT_EQ(plot.width(), 320);
    int blue = 0;
    for (int y = 0; y < plot.height(); ++y)
        for (int x = 0; x < plot.width(); ++x) {
            auto p = plot.at(x, y);
            if (p[2] > 0.6f && p[0] < 0.3f) ++blue;
        }
    EXPECT_GT(blue, 200);  // a curve across the plot, 1.5 pixels thick
}

// The entry returns the curve (the library prints and writes nothing: the command line does).
TEST(Mantiuk08Registry, EntryRunsReturnsTheCurveAndChecksOptions) {
    const OperatorSpec* op = find_operator("mantiuk08");
    ASSERT_NE(op, nullptr);
    EXPECT_EQ(op->output, OutputKind::display_encoded);
    EXPECT_TRUE(op->has_curve);
    EXPECT_EQ(find_param(*op, "plot-curve"), nullptr);
    ParamValues v = default_values(*op);
    set_param(*op, v, "display", "crt");
    const Image img = textured_ramp(3, 64, 32);
    ToneMapReport report;
    const Image out = tone_map(*op, img, v, &report);
    const Mantiuk08Result direct = mantiuk08_with_curve(img, {.display = display_preset("crt")});
    EXPECT_TRUE(out == direct.image);
    EXPECT_EQ(report.curve_table, tone_curve_table(direct.curve, display_preset("crt")));
    ASSERT_TRUE(report.curve_plot);
    EXPECT_TRUE(report.curve_plot(320, 200) == plot_tone_curve(direct.curve, display_preset("crt"), 320, 200));

    ParamValues bad = default_values(*op);
    set_param(*op, bad, "viewing-distance", "0.5");
    EXPECT_THROW(tone_map(*op, img, bad), UsageError);
    set_param(*op, bad, "screen-height", "0.3");
    EXPECT_NO_THROW(tone_map(*op, img, bad));
    ParamValues inverted = default_values(*op);
    set_param(*op, inverted, "display-black", "300");
    EXPECT_THROW(tone_map(*op, img, inverted), UsageError);
    EXPECT_THROW(set_param(*op, v, "display", "oled"), UsageError);
}

// The registry runs the split (statistics from windows of rows, then a row map, as streaming
// does): the bits of the whole-image computation (conditional_density, apply_tone_curve).
TEST(Mantiuk08Registry, SplitGivesTheBitsOfTheWholeImageComputation) {
    const OperatorSpec& op = *find_operator("mantiuk08");
    for (const Image* img : {&atrium(), &kiara()}) {
        for (const char* ppd : {"30", "60", "200", "1600"}) {
            for (bool pfstmo : {false, true}) {
                ParamValues v = default_values(op);
                set_param(op, v, "ppd", ppd);
                if (pfstmo) set_param(op, v, "pfstmo-statistics", "");
                ASSERT_TRUE(splits(op, v));
                ToneMapReport report;
                const Image out = tone_map(op, *img, v, &report);
                const Mantiuk08Result direct =
                    mantiuk08_with_curve(*img, {.pixels_per_degree = std::stod(ppd), .pfstmo_statistics = pfstmo});
                EXPECT_TRUE(out == direct.image) << "ppd " << ppd << (pfstmo ? " pfstmo" : "");
                EXPECT_EQ(report.curve_table, tone_curve_table(direct.curve, DisplayModel{})) << ppd;
            }
        }
    }
}

}  // namespace
}  // namespace hdrtone::tmo
