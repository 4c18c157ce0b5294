// SPDX-License-Identifier: MIT
// Mantiuk 2008 statistics from rows (DensityRows): the counts of conditional_density, bit for bit,
// for any banding, image size and number of bands, in memory that does not grow with the height.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "hdrtone/io.hpp"
#include "hdrtone/scene.hpp"
#include "support/test_support.hpp"
#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo::m08 {
namespace {

Image rows(const Image& img, int y0, int y1) {
    Image band(img.width(), y1 - y0);
    for (int y = y0; y < y1; ++y) std::memcpy(band.row(y - y0).data(), img.row(y).data(), img.row(y).size_bytes());
    return band;
}

// Both reads of DensityRows in bands of `band_rows`.
ConditionalDensity from_rows(const Image& img, double ppd, bool pfstmo, int band_rows) {
    DensityRows d(img.width(), img.height(), ppd, pfstmo);
    for (int y = 0; y < img.height(); y += band_rows) d.add_floor_rows(rows(img, y, std::min(img.height(), y + band_rows)));
    for (int y = 0; y < img.height(); y += band_rows) d.add_rows(rows(img, y, std::min(img.height(), y + band_rows)));
    return d.finish();
}

void expect_same(const ConditionalDensity& whole, const ConditionalDensity& banded, const std::string& what) {
    ASSERT_EQ(whole.bands, banded.bands) << what;
    ASSERT_EQ(whole.counts.size(), banded.counts.size()) << what;
    EXPECT_EQ(whole.skip_top_contrast_bin, banded.skip_top_contrast_bin) << what;
    EXPECT_EQ(whole.pixels_per_degree, banded.pixels_per_degree) << what;
    EXPECT_EQ(whole.total, banded.total) << what;
    for (std::size_t i = 0; i < whole.counts.size(); ++i) {
        if (whole.counts[i] != banded.counts[i]) {
            ADD_FAILURE() << what << ": count " << i << " (band " << i / (contrast_bins * node_count) << "): "
                          << whole.counts[i] << " whole, " << banded.counts[i] << " from rows";
            return;
        }
    }
}

// The sample scene with black pixels (raised to the smallest positive luminance) and a NaN.
Image scene(int width, int height) {
    Image img = make_sample_scene(width, height);
    for (int y = 0; y < height; y += 5)
        for (int x = y % 3; x < width; x += 7) img.at(x, y)[0] = img.at(x, y)[1] = img.at(x, y)[2] = 0;
    img.at(width / 2, height / 2)[1] = std::nanf("");
    return img;
}

TEST(Mantiuk08Rows, SmallAndOddSizesGiveTheCountsOfTheWholeImage) {
    // Heights below, at and above the reach of the bands (2 * (1 + 2 + ... + 2^(bands-1)) rows),
    // widths of 1 and below the taps' spacing: the mirrored taps loop, the window is the image.
    const int sizes[][2] = {{1, 1}, {1, 2}, {1, 7}, {1, 64}, {5, 1}, {64, 2}, {33, 7}, {40, 31}, {17, 64}, {3, 200}};
    int compared = 0;
    for (const auto& [w, h] : sizes) {
        const Image img = scene(w, h);
        for (double ppd : {30.0, 60.0, 200.0, 1600.0}) {
            for (bool pfstmo : {false, true}) {
                const ConditionalDensity whole = conditional_density(img, ppd, pfstmo);
                for (int band_rows : {1, 3, 64}) {
                    expect_same(whole, from_rows(img, ppd, pfstmo, band_rows),
                                std::to_string(w) + "x" + std::to_string(h) + " ppd " + std::to_string(ppd) +
                                    (pfstmo ? " pfstmo" : "") + " in bands of " + std::to_string(band_rows));
                    ++compared;
                }
            }
        }
    }
    EXPECT_EQ(compared, 10 * 4 * 2 * 3);
}

TEST(Mantiuk08Rows, TallImagesWrapTheWindowsAtEveryLevel) {
    // 512 wide: blocks of 128 rows, so even the 9th band's window (4 * 256 + 128 rows) is shorter
    // than the image and its ring wraps.
    const Image img = scene(512, 1400);
    for (double ppd : {30.0, 1600.0}) {
        const ConditionalDensity whole = conditional_density(img, ppd, false);
        ASSERT_EQ(whole.bands, ppd == 30.0 ? 4 : 9);
        for (int band_rows : {37, 1400})
            expect_same(whole, from_rows(img, ppd, false, band_rows),
                        "512x1400 ppd " + std::to_string(ppd) + " in bands of " + std::to_string(band_rows));
    }
}

TEST(Mantiuk08Rows, RealImagesGiveTheCountsOfTheWholeImage) {
    for (const char* name : {"hdr/mpi_atrium_3.hdr", "hdr/kiara_1_dawn_1k.hdr", "exr/Desk.exr"}) {
        const Image img = read_image(test::data_file(name)).image;
        for (double ppd : {30.0, 200.0})
            expect_same(conditional_density(img, ppd, ppd > 100), from_rows(img, ppd, ppd > 100, 45),
                        std::string(name) + " ppd " + std::to_string(ppd));
    }
}

TEST(Mantiuk08Rows, MemoryFollowsTheWidthAndTheBandsNotTheHeight) {
    const auto bytes = [](int w, int h, double ppd) { return DensityRows(w, h, ppd, false).work_bytes(); };
    EXPECT_EQ(bytes(4096, 4096, 30), bytes(4096, 100000, 30));
    EXPECT_EQ(bytes(4096, 4096, 1600), bytes(4096, 100000, 1600));
    EXPECT_LT(bytes(4096, 100000, 30), bytes(4096, 100000, 1600));
    EXPECT_LT(bytes(4096, 100000, 30), bytes(16384, 100000, 30));
    // 4 bands at 30 ppd: a few hundred rows, nothing like the image.
    EXPECT_LT(bytes(4096, 100000, 30), std::uint64_t{400} * 4096 * 4);
    // Shorter than the windows: the image itself, three times per level (and the input block).
    EXPECT_LT(bytes(4096, 8, 1600), std::uint64_t{8} * 4096 * 4 * (3 * 9 + 1) + 200000);
}

TEST(Mantiuk08Rows, MisuseIsALogicError) {
    DensityRows d(4, 4, 30, false);
    EXPECT_THROW(d.add_rows(Image(4, 4)), std::logic_error);  // before the first read
    EXPECT_THROW(d.add_floor_rows(Image(4, 5)), std::logic_error);
    d.add_floor_rows(Image(4, 4));
    EXPECT_THROW(d.finish(), std::logic_error);  // before the second read
}

}  // namespace
}  // namespace hdrtone::tmo::m08
