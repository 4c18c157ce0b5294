// SPDX-License-Identifier: MIT
// The PNG row writer: the whole-image write equals the same image fed in bands, the streaming
// (RGB) writer stores the same pixels, reports match, and misuse is refused.

#include "io/png_rows.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "io/formats.hpp"

namespace hdrtone::io {
namespace {

using Bytes = std::vector<unsigned char>;

class VectorSink : public ByteSink {
  public:
    void write(std::span<const unsigned char> b) override { bytes.insert(bytes.end(), b.begin(), b.end()); }
    Bytes bytes;
};

// kind 0: colour noise with gradients and a few values outside [0, 1]; 1: grey; 2: few colours.
Image test_image(int width, int height, int kind) {
    Image img(width, height);
    std::mt19937 rng(11);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            auto p = img.at(x, y);
            const float g = static_cast<float>((x + 2 * y) % 97) / 96.0f;
            for (int c = 0; c < 3; ++c) {
                if (kind == 0) p[c] = g * (0.5f + 0.2f * static_cast<float>(c)) + static_cast<float>(rng() % 7) / 300.0f;
                if (kind == 1) p[c] = g;
                if (kind == 2) p[c] = static_cast<float>((x / 5 + y / 3 + c) % 3) / 2.0f;
            }
        }
    if (kind == 0) {
        img.at(0, 0)[0] = 1.5f;
        img.at(1, 0)[1] = -0.25f;
        img.at(2, 1)[2] = std::nanf("");
    }
    return img;
}

Image rows_of(const Image& img, int y0, int y1) {
    Image band(img.width(), y1 - y0);
    for (int y = y0; y < y1; ++y) std::copy(img.row(y).begin(), img.row(y).end(), band.row(y - y0).begin());
    return band;
}

Bytes in_bands(const Image& img, int rows, const WriteOptions& options, WriteReport& report,
               bool whole_image_layout) {
    VectorSink sink;
    const RowWriterSetup setup{.width = img.width(), .height = img.height(), .options = &options, .out = &sink};
    auto writer = whole_image_layout
                      ? make_png_row_writer(setup, choose_png_layout(img, options.png.bits))
                      : make_png_row_writer(setup);
    for (int y = 0; y < img.height(); y += rows)
        writer->write_rows(rows_of(img, y, std::min(img.height(), y + rows)));
    report = writer->finish();
    return sink.bytes;
}

TEST(PngRows, WholeImageEqualsBandsOf1And7And64Rows) {
    for (int kind : {0, 1, 2}) {
        for (int bits : {8, 16}) {
            const Image img = test_image(301, 150, kind);
            WriteOptions options;
            options.png.bits = bits;
            VectorSink whole;
            const WriteReport expected = write_png(img, options, whole);
            for (int rows : {1, 7, 64}) {
                WriteReport report;
                const Bytes b = in_bands(img, rows, options, report, true);
                EXPECT_TRUE(b == whole.bytes) << "kind " << kind << ", " << bits << " bits, bands of " << rows;
                EXPECT_EQ(report.clipped, expected.clipped);
                EXPECT_EQ(report.warnings, expected.warnings);
            }
        }
    }
    // The whole image is clipped in three values, and says so.
    VectorSink sink;
    EXPECT_EQ(write_png(test_image(301, 150, 0), WriteOptions{}, sink).clipped, 3u);
}

TEST(PngRows, StreamingWriterStoresRgbWithTheSamePixels) {
    for (int kind : {0, 1, 2}) {
        const Image img = test_image(64, 40, kind);
        WriteOptions options;
        VectorSink whole;
        write_png(img, options, whole);
        WriteReport report;
        const Bytes streamed = in_bands(img, 5, options, report, false);
        EXPECT_EQ(streamed[25], 2) << "colour type RGB";  // IHDR: 8 sig + 8 + 4 w + 4 h + depth
        const LoadedImage a = read_png(whole.bytes, "whole.png", {});
        const LoadedImage b = read_png(streamed, "streamed.png", {});
        ASSERT_EQ(a.image.width(), b.image.width());
        ASSERT_EQ(a.image.height(), b.image.height());
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_EQ(a.image.at(x, y)[c], b.image.at(x, y)[c]) << x << "," << y << "," << c;
    }
}

TEST(PngRows, RefusesWrongRowsAndBitDepths) {
    const Image img = test_image(20, 10, 0);
    WriteOptions options;
    VectorSink sink;
    const RowWriterSetup setup{.width = 20, .height = 10, .options = &options, .out = &sink};
    {
        auto writer = make_png_row_writer(setup);
        writer->write_rows(rows_of(img, 0, 6));
        EXPECT_THROW(writer->write_rows(rows_of(img, 0, 6)), UsageError);  // 12 of 10 rows
        EXPECT_THROW(writer->finish(), UsageError);                         // 6 of 10 rows
    }
    {
        auto writer = make_png_row_writer(setup);
        EXPECT_THROW(writer->write_rows(Image(21, 2)), UsageError);
    }
    options.png.bits = 12;
    EXPECT_THROW(make_png_row_writer(setup), UsageError);
}

}  // namespace
}  // namespace hdrtone::io
