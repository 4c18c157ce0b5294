// SPDX-License-Identifier: MIT
#pragma once
// The PNG writer a band of rows at a time (src/io/row_io.hpp). Each band is quantised, packed,
// filtered and fed to a ZlibWriter; IDAT chunks of 64 KiB go to the sink as compressed bytes
// arrive. write_png is this writer fed the whole image, so both give the same bytes.
//
//   auto writer = make_png_row_writer(setup);          // RGB, setup.options->png.bits deep
//   for (each band) writer->write_rows(band);
//   WriteReport report = writer->finish();
//
// The layout (RGB, grey or palette) is fixed in the header, before the first row. write_png
// sees every code first and stores grey or a palette when that is lossless; a streaming caller
// cannot, so make_png_row_writer(setup) writes RGB (the same pixels, possibly a larger file).

#include <cstdint>
#include <memory>
#include <vector>

#include "hdrtone/image.hpp"
#include "io/png.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

// How the quantised pixels are stored.
struct PngLayout {
    int colour = png::rgb;
    int depth = 8;
    std::vector<std::uint32_t> palette;  // 0xRRGGBB, sorted, for colour type 3
    int grey_step = 1;                   // 8-bit code = grey sample * grey_step, for depths below 8

    std::size_t bits_per_pixel() const {
        return static_cast<std::size_t>(png::samples_per_pixel(colour) * depth);
    }
    std::size_t row_bytes(int width) const {
        return (static_cast<std::size_t>(width) * bits_per_pixel() + 7) / 8;
    }
    // Section 12.8: filters rarely help palette images and images of fewer than 8 bits.
    bool adaptive_filter() const { return colour != png::palette && depth >= 8; }
};

// The smallest layout that holds every code of `image` at `bits` (8 or 16) exactly: grey or a
// palette when the codes allow it (as libpng-based writers such as ImageMagick do), else RGB.
PngLayout choose_png_layout(const Image& image, int bits);

// A PNG writer for setup.width x setup.height pixels to setup.out, at setup.options->png.bits
// (8 or 16; anything else is a UsageError, as is an empty image), storing RGB. The signature
// and IHDR are written here; finish() writes the last IDAT and IEND and reports the values
// clipped to [0, 1], as write_png does.
std::unique_ptr<RowWriter> make_png_row_writer(const RowWriterSetup& setup);
// The same with a layout chosen by the caller; its codes must hold every pixel written
// (choose_png_layout of the whole image), and its depth is the one written.
std::unique_ptr<RowWriter> make_png_row_writer(const RowWriterSetup& setup, PngLayout layout);

}  // namespace hdrtone::io
