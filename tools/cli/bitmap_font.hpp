// SPDX-License-Identifier: MIT
#pragma once
// A 5x9 bitmap font of our own for ASCII 32-126 (labels of `hdrtone sheet`), drawn into an
// Image at integer scales. Glyphs are 5 pixels wide: rows 0-6 hold capitals and digits (the
// baseline is under row 6), rows 7-8 the descenders of g, j, p, q, y and the comma; characters
// advance 6 pixels and lines 10, so text needs no kerning or metrics table.
// It lives with the CLI because only the CLI labels pictures; the library returns data.

#include <array>
#include <cstdint>
#include <string_view>

#include "hdrtone/image.hpp"

namespace hdrtone::cli {

inline constexpr int glyph_width = 5;
inline constexpr int glyph_height = 9;
inline constexpr int glyph_advance = 6;  // glyph_width + one blank column
inline constexpr int line_height = 10;   // glyph_height + one blank row

// One row per entry, top row first; bit 4 is the leftmost pixel. Characters outside 32-126
// get the glyph of '?'.
using Glyph = std::array<std::uint8_t, glyph_height>;
const Glyph& glyph(char c);

// Width in pixels of `text` drawn at `scale` (no trailing blank column); 0 for "".
constexpr int text_width(std::string_view text, int scale) {
    return text.empty() ? 0 : (static_cast<int>(text.size()) * glyph_advance - 1) * scale;
}

// Sets the lit pixels of `text` to `colour`, with the top-left corner of the first glyph at
// (x, y) and every font pixel drawn as a scale x scale square; pixels outside the image are
// skipped. Returns the number of image pixels set.
std::uint64_t draw_text(Image& image, int x, int y, std::string_view text, int scale,
                        const std::array<float, 3>& colour);

}  // namespace hdrtone::cli
