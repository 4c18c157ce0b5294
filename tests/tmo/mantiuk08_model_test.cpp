// SPDX-License-Identifier: MIT
// Mantiuk 2008 building blocks: display model, viewing geometry, bands, transducer, CSF and
// the contrast statistics.

#include "tmo/mantiuk08_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hdrtone/tmo/mantiuk08.hpp"

namespace hdrtone::tmo {
namespace {

TEST(Mantiuk08Display, PresetsFollowThePaperTable) {
    const DisplayModel lcd = display_preset("lcd");
    // 0.8 cd/m^2 black plus 0.01 / pi * 60 lux reflected; white 200 cd/m^2 plus the same.
    EXPECT_NEAR(lcd.min_luminance(), 0.8 + 0.6 / std::numbers::pi, 1e-12);
    EXPECT_NEAR(lcd.max_luminance(), 200 + 0.6 / std::numbers::pi, 1e-12);
    const DisplayModel office = display_preset("lcd_office");
    EXPECT_NEAR(office.min_luminance(), 0.8 + 4 / std::numbers::pi, 1e-12);
    EXPECT_EQ(display_preset("lcd_bright").gamma, 2.6);
    EXPECT_EQ(display_preset("crt").peak, 80);
    EXPECT_EQ(display_preset_names().size(), 4u);
    EXPECT_FALSE(find_display_preset("oled").has_value());
    EXPECT_THROW(display_preset("oled"), std::invalid_argument);
}

TEST(Mantiuk08Display, PixelValueInvertsLuminanceAndClamps) {
    const DisplayModel d{
        .gamma = 2.4, .peak = 300, .black = 0.3, .reflectivity = 0.02, .ambient = 100};
    for (double v = 0; v <= 1.0001; v += 0.05)
        EXPECT_NEAR(d.pixel_value(d.luminance(v)), v, 1e-12) << v;
    EXPECT_EQ(d.pixel_value(0.01), 0);  // below the black level with reflections
    EXPECT_EQ(d.pixel_value(1e6), 1);
    EXPECT_NEAR(d.luminance(0.5), 299.7 * std::pow(0.5, 2.4) + 0.3 + 2 / std::numbers::pi, 1e-9);
}

TEST(Mantiuk08Geometry, PixelsPerDegreeFromDistanceAndScreenHeight) {
    // A screen 1 m high seen from h / (2 tan 0.5 deg) subtends exactly one degree.
    const double distance = 1 / (2 * std::tan(0.5 * std::numbers::pi / 180));
    EXPECT_NEAR(pixels_per_degree(1080, 1, distance), 1080, 1e-9);
    // Twice as far: about twice the pixels per degree.
    EXPECT_NEAR(pixels_per_degree(1080, 1, 2 * distance), 2160, 1.0);
}

TEST(Mantiuk08Bands, CountAndFrequencies) {
    // 30 ppd: 15, 7.5, 3.75, 1.875 cycles/degree.
    EXPECT_EQ(m08::band_count(30), 4);
    EXPECT_DOUBLE_EQ(m08::band_frequency(3, 30), 1.875);
    EXPECT_EQ(m08::band_count(60), 5);
    EXPECT_EQ(m08::band_count(6), 1);  // the first band is already at 3 cycles/degree
}

TEST(Mantiuk08Visual, TransducerValuesAndShape) {
    EXPECT_EQ(m08::transducer(0, 100), 0);
    // Hand-computed from eq. 6: W = 10^0.1 - 1, SW = 25.89, T = 21.1253.
    EXPECT_NEAR(m08::transducer(0.1, 100), 21.1253, 1e-3);
    EXPECT_NEAR(m08::transducer(0.01, 50), 1.38815, 1e-4);
    EXPECT_DOUBLE_EQ(m08::transducer(-0.1, 100), -m08::transducer(0.1, 100));
    double last = 0;
    for (double g = 0.01; g < 2; g += 0.01) {
        const double t = m08::transducer(g, 80);
        EXPECT_GT(t, last) << g;
        last = t;
    }
    EXPECT_GT(m08::transducer(0.05, 200), m08::transducer(0.05, 100));
}

TEST(Mantiuk08Visual, CsfIsBandPassAndGrowsWithLuminance) {
    EXPECT_EQ(m08::csf(0, 100), 0);
    const double peak = m08::csf(4, 100);
    EXPECT_GT(peak, m08::csf(0.5, 100));
    EXPECT_GT(peak, m08::csf(30, 100));
    EXPECT_GT(m08::csf(4, 1000), m08::csf(4, 10));
    EXPECT_GT(m08::csf(4, 10), m08::csf(4, 0.1));
    // Daly's peak sensitivity at photopic levels is a few hundred (calibration P = 250).
    EXPECT_GT(m08::csf(4, 1000), 100);
    EXPECT_LT(m08::csf(4, 1000), 1000);
}

Image grey_image(int width, int height, auto&& luminance_at) {
    Image img(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float l = static_cast<float>(luminance_at(x, y));
            auto p = img.at(x, y);
            p[0] = p[1] = p[2] = l;
        }
    return img;
}

TEST(Mantiuk08Statistics, FlatImageGetsTheSmallestContrastBothWays) {
    const Image img = grey_image(64, 48, [](int, int) { return 1.0; });  // log10 = 0: node 80
    const m08::ConditionalDensity c = m08::conditional_density(img, 30, false);
    ASSERT_EQ(c.bands, 4);
    for (int f = 0; f < c.bands; ++f) {
        EXPECT_EQ(c.at(80, m08::contrast_centre, f), 64 * 48);
        EXPECT_EQ(c.at(80, m08::contrast_centre + 1, f), 1);
        EXPECT_EQ(c.at(80, m08::contrast_centre - 1, f), 1);
    }
    EXPECT_EQ(c.total, 2 * 4);
}

TEST(Mantiuk08Statistics, SupraThresholdSubBinContrastCountsAsTheSmallestBin) {
    // Columns alternating between 1 and 10^0.04: band-pass contrasts of about +-0.02 log10,
    // above the 0.0043 threshold but below half a bin: they must land in the +-1 bins.
    const Image visible =
        grey_image(64, 64, [](int x, int) { return x % 2 ? std::pow(10.0, 0.04) : 1.0; });
    const m08::ConditionalDensity a = m08::conditional_density(visible, 30, false);
    EXPECT_GT(a.at(80, m08::contrast_centre + 1, 0), 1000);
    EXPECT_GT(a.at(80, m08::contrast_centre - 1, 0), 1000);
    EXPECT_LT(a.at(80, m08::contrast_centre, 0), 200);  // only the border columns
    // 10^0.004: contrasts of about 0.002, below threshold: the centre bin.
    const Image invisible =
        grey_image(64, 64, [](int x, int) { return x % 2 ? std::pow(10.0, 0.004) : 1.0; });
    const m08::ConditionalDensity b = m08::conditional_density(invisible, 30, false);
    EXPECT_EQ(b.at(80, m08::contrast_centre, 0), 64 * 64);
}

TEST(Mantiuk08Statistics, PfstmoBugAddsFakeGradientsWhereContrastExists) {
    // Left half flat at 10^0.2, right half columns alternating 1 and 10^0.4: both have the
    // background 10^0.2 (node 82), the flat half at zero contrast, the columns at +-0.2. The
    // paper adds no fake gradient to that bin; pfstmo's ~gradient_exist adds 2 counts.
    const Image img = grey_image(128, 32, [](int x, int) {
        return x < 64 ? std::pow(10.0, 0.2) : (x % 2 ? std::pow(10.0, 0.4) : 1.0);
    });
    const m08::ConditionalDensity paper = m08::conditional_density(img, 30, false);
    const m08::ConditionalDensity bug = m08::conditional_density(img, 30, true);
    int bins_with_flat_and_contrast = 0, flat_only = 0;
    for (int f = 0; f < paper.bands; ++f)
        for (int x = 0; x < m08::node_count; ++x) {
            if (paper.at(x, m08::contrast_centre, f) == 0) continue;
            bool contrast = false;
            for (int g = 0; g < m08::contrast_bins; ++g)
                if (g != m08::contrast_centre && g != m08::contrast_centre + 1 &&
                    g != m08::contrast_centre - 1 && paper.at(x, g, f) != 0)
                    contrast = true;
            ++(contrast ? bins_with_flat_and_contrast : flat_only);
        }
    ASSERT_GT(bins_with_flat_and_contrast, 0);
    EXPECT_EQ(bug.at(82, m08::contrast_centre + 1, 0),
              paper.at(82, m08::contrast_centre + 1, 0) + 1);
    EXPECT_GT(bug.total, paper.total);
    EXPECT_GE(bug.total - paper.total, 2 * bins_with_flat_and_contrast);
    EXPECT_LE(bug.total - paper.total, 2 * (bins_with_flat_and_contrast + flat_only));
}

TEST(Mantiuk08Statistics, TinyImagesAndCoarseBandsStayInside) {
    // Taps 8 pixels apart on a 3 x 2 image: the mirror boundary must wrap repeatedly.
    const Image img = grey_image(3, 2, [](int x, int y) { return 1 + 0.1 * (x + 3 * y); });
    const m08::ConditionalDensity c = m08::conditional_density(img, 30, false);
    double sum = 0;
    for (int f = 0; f < c.bands; ++f)
        for (int g = 0; g < m08::contrast_bins; ++g)
            for (int x = 0; x < m08::node_count; ++x) sum += c.at(x, g, f);
    EXPECT_GE(sum, 4 * 6);  // every pixel counted once per band, plus any fake gradients
    EXPECT_TRUE(std::isfinite(c.total));
}

}  // namespace
}  // namespace hdrtone::tmo
