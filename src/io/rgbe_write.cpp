// SPDX-License-Identifier: MIT
// Radiance RGBE writer: header "#?RADIANCE", FORMAT=32-bit_rle_rgbe, resolution "-Y N +X M"
// (top row first, left to right), new-style run-length encoded scanlines; flat scanlines when
// the width is outside [8, 32767], where Radiance's readers do not expect RLE.

#include <string>

#include "io/encode.hpp"
#include "io/formats.hpp"
#include "io/rgbe.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

namespace {

// Runs shorter than this are cheaper (or no dearer) inside a literal.
constexpr std::size_t min_run = 3;
constexpr std::size_t max_run = 127;      // a run code is 128 + n, n <= 127
constexpr std::size_t max_literal = 128;  // a literal code is n <= 128

// One channel of a scanline (`bytes` with stride 4) as runs and literals.
void append_rle_channel(const unsigned char* bytes, std::size_t length, ChunkText& out) {
    auto at = [&](std::size_t i) { return bytes[4 * i]; };
    auto run_length = [&](std::size_t i) {
        std::size_t n = 1;
        while (i + n < length && n < max_run && at(i + n) == at(i)) ++n;
        return n;
    };
    std::size_t i = 0;
    while (i < length) {
        std::size_t run = run_length(i);
        if (run >= min_run) {
            out.push_back(static_cast<char>(128 + run));
            out.push_back(static_cast<char>(at(i)));
            i += run;
            continue;
        }
        // A literal up to the next run worth encoding as one.
        std::size_t n = 0;
        while (i + n < length && n < max_literal && run_length(i + n) < min_run) ++n;
        out.push_back(static_cast<char>(n));
        for (std::size_t k = 0; k < n; ++k) out.push_back(static_cast<char>(at(i + k)));
        i += n;
    }
}

class RgbeRowWriter final : public RowWriter {
public:
    RgbeRowWriter(int width, int height, ByteSink& out) : width_(width), out_(out) {
        const std::string header = "#?RADIANCE\n# Made with hdrtone\nFORMAT=32-bit_rle_rgbe\n\n-Y " +
                                   std::to_string(height) + " +X " + std::to_string(width) + "\n";
        out.write({reinterpret_cast<const unsigned char*>(header.data()), header.size()});
    }

    void write_rows(const Image& image) override {
        const int w = width_, h = image.height();
        const bool rle = static_cast<std::uint64_t>(w) >= rgbe::min_rle_length &&
                         static_cast<std::uint64_t>(w) <= rgbe::max_rle_length;
        std::vector<std::uint64_t> changed_per_row(h, 0);
        io::write_rows(image, out_, [&](int y0, int y1, ChunkText& text) {
            std::vector<unsigned char> pixels(4 * static_cast<std::size_t>(w));
            for (int y = y0; y < y1; ++y) {
                const float* row = image.row(y).data();
                std::uint64_t changed = 0;
                for (int x = 0; x < w; ++x) changed += rgbe::encode_pixel(row + 3 * x, &pixels[4 * x]);
                changed_per_row[y] = changed;
                if (!rle) {
                    text.insert(text.end(), pixels.begin(), pixels.end());
                    continue;
                }
                text.push_back('\2');
                text.push_back('\2');
                text.push_back(static_cast<char>(w >> 8));
                text.push_back(static_cast<char>(w & 0xff));
                for (int c = 0; c < 4; ++c) append_rle_channel(pixels.data() + c, w, text);
            }
        });
        for (auto n : changed_per_row) clipped_ += n;
    }

    WriteReport finish() override {
        WriteReport report;
        report.clipped = clipped_;
        if (report.clipped > 0) {
            report.warnings.push_back(std::to_string(report.clipped) +
                                      " pixels had negative, non-finite or too large values, which RGBE "
                                      "cannot hold; written as 0 (or the largest RGBE value)");
        }
        return report;
    }

private:
    int width_;
    ByteSink& out_;
    std::uint64_t clipped_ = 0;
};

}  // namespace

std::unique_ptr<RowWriter> rgbe_row_writer(const RowWriterSetup& setup) {
    return std::make_unique<RgbeRowWriter>(setup.width, setup.height, *setup.out);
}

WriteReport write_rgbe(const Image& image, const WriteOptions&, ByteSink& out) {
    RgbeRowWriter writer(image.width(), image.height(), out);
    return write_through_rows(image, writer);
}

}  // namespace hdrtone::io
