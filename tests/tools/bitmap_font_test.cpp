// SPDX-License-Identifier: MIT
// The sheet's bitmap font (tools/cli/bitmap_font.hpp): glyph bit patterns as designed, every
// printable character distinct and visible, text widths, lit-pixel counts at integer scales,
// clipping at the image's edges.

#include <gtest/gtest.h>

#include <bit>
#include <set>
#include <string>

#include "cli/bitmap_font.hpp"

namespace hdrtone::cli {
namespace {

int lit_bits(const Glyph& g) {
    int n = 0;
    for (std::uint8_t row : g) n += std::popcount(row);
    return n;
}

// The glyph drawn at scale 1 read back from the image as rows of bits.
Glyph read_back(char c) {
    Image img(glyph_width, glyph_height);
    draw_text(img, 0, 0, std::string(1, c), 1, {1, 1, 1});
    Glyph g{};
    for (int y = 0; y < glyph_height; ++y)
        for (int x = 0; x < glyph_width; ++x)
            if (img.at(x, y)[0] == 1.0f) g[y] = static_cast<std::uint8_t>(g[y] | (0x10 >> x));
    return g;
}

TEST(BitmapFont, GlyphPatternsAsDesigned) {
    // 'A': .###. #...# #...# ##### #...# #...# #...#, no descender.
    const Glyph a{0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11, 0, 0};
    EXPECT_EQ(glyph('A'), a);
    // 'g' uses the descender rows: ....# then .###.
    EXPECT_EQ(glyph('g')[7], 0x01);
    EXPECT_EQ(glyph('g')[8], 0x0e);
    EXPECT_EQ(lit_bits(glyph(' ')), 0);
    // Outside 32-126: the glyph of '?'.
    EXPECT_EQ(glyph('\n'), glyph('?'));
    EXPECT_EQ(glyph(static_cast<char>(200)), glyph('?'));
}

TEST(BitmapFont, EveryPrintableGlyphIsVisibleDistinctAndRoundTrips) {
    std::set<Glyph> seen;
    for (int c = 33; c <= 126; ++c) {
        const Glyph& g = glyph(static_cast<char>(c));
        EXPECT_GT(lit_bits(g), 0) << "'" << static_cast<char>(c) << "' is blank";
        EXPECT_TRUE(seen.insert(g).second) << "'" << static_cast<char>(c) << "' looks like another glyph";
        for (std::uint8_t row : g) EXPECT_LT(row, 0x20) << "'" << static_cast<char>(c) << "' wider than 5";
        EXPECT_EQ(read_back(static_cast<char>(c)), g) << "'" << static_cast<char>(c) << "'";
    }
}

TEST(BitmapFont, WidthsAndLitPixelsScale) {
    EXPECT_EQ(text_width("", 3), 0);
    EXPECT_EQ(text_width("a", 1), 5);
    EXPECT_EQ(text_width("TMQI 0.912", 1), 59);
    EXPECT_EQ(text_width("TMQI 0.912", 2), 118);
    const std::string text = "reinhard02 TMQI 0.912";
    int bits = 0;
    for (char c : text) bits += lit_bits(glyph(c));
    for (int scale : {1, 2, 3}) {
        Image img(text_width(text, scale) + 2, glyph_height * scale + 2);
        EXPECT_EQ(draw_text(img, 1, 1, text, scale, {0.5f, 0.25f, 1}), static_cast<std::uint64_t>(bits * scale * scale));
        // Lit pixels only inside the text's box, and each one scale x scale block of the glyph.
        int lit = 0, right = 0;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x)
                if (img.at(x, y)[2] == 1.0f) ++lit, right = std::max(right, x);
        EXPECT_EQ(lit, bits * scale * scale);
        EXPECT_EQ(right, text_width(text, scale));  // the last '2' touches its right edge
        EXPECT_EQ(img.at(1, 1)[0], 0.0f);           // 'r' has no pixel in its top-left corner
        EXPECT_EQ(img.at(1, 1 + 2 * scale)[1], 0.25f);  // ...but one at row 2
    }
}

TEST(BitmapFont, ClipsAtTheImageEdges) {
    Image img(8, 4);
    // Half of 'H' above the top and past the right edge: only the pixels inside are set.
    const std::uint64_t set = draw_text(img, 5, -5, "H", 1, {1, 1, 1});
    // Rows 5, 6 of 'H' (#...#, #...#) land on y 0, 1; columns 0..2 land on x 5..7.
    EXPECT_EQ(set, 2u);
    EXPECT_EQ(img.at(5, 0)[0], 1.0f);
    EXPECT_EQ(img.at(5, 1)[0], 1.0f);
    EXPECT_EQ(draw_text(img, -100, 0, "abc", 1, {1, 1, 1}), 0u);
}

}  // namespace
}  // namespace hdrtone::cli
