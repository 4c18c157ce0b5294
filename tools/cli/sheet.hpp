// SPDX-License-Identifier: MIT
#pragma once
// hdrtone sheet IN OUT: every operator's result on one labelled contact sheet. The pieces the
// command is made of, declared for its tests: the area downscale and the layout.

#include <cstddef>

#include "hdrtone/image.hpp"

namespace hdrtone::cli {

// `image` resampled to width x height (each no larger than the image's) with an area filter:
// every output pixel is the mean of the input area it covers, partly covered input pixels
// weighted by their covered fraction (separable; sums in double). For an integer factor k it is
// the plain mean of each k x k block.
Image area_downscale(const Image& image, int width, int height);

// Where things go on a sheet of `panels` panels of panel_width x panel_height in `columns`
// columns (fewer when there are fewer panels). Under each panel a label area holds two lines of
// the bitmap font (cli/bitmap_font.hpp) at `scale`; panels and labels are separated by `gap`.
struct SheetLayout {
    int panel_width = 0, panel_height = 0;
    int columns = 0, rows = 0;
    int scale = 1;         // font scale: max(1, panel_width / 200)
    int gap = 0;           // 4 * scale, around and between the cells
    int label_height = 0;  // (2 * line_height + 3) * scale

    int width() const { return columns * panel_width + (columns + 1) * gap; }
    int height() const { return rows * (panel_height + label_height) + (rows + 1) * gap; }
    int panel_x(std::size_t i) const;  // left column of panel i (row-major order)
    int panel_y(std::size_t i) const;  // top row of panel i
    int label_y(std::size_t i, int line) const;  // top row of label line 0 or 1 of panel i
};
SheetLayout sheet_layout(int panel_width, int panel_height, int columns, std::size_t panels);

}  // namespace hdrtone::cli
