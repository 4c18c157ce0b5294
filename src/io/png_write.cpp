// SPDX-License-Identifier: MIT
// PNG writer: 8- or 16-bit RGB, non-interlaced, IHDR (+ PLTE) + IDAT + IEND (PNG spec sections
// 5, 11.2). Values are display values: round(clamp(v, 0, 1) * (2^bits - 1)); when those codes
// allow it exactly, they are stored as greyscale or as a palette instead. Each row gets the filter
// whose output has the smallest sum of absolute values as signed bytes (the heuristic of PNG
// spec section 12.8), then the rows go through one zlib stream.

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/encode.hpp"
#include "io/formats.hpp"
#include "io/png.hpp"

namespace hdrtone::io {

namespace {

constexpr std::size_t idat_bytes = 1 << 16;  // IDAT chunk size; any size is valid (section 11.2.4)
constexpr int compression_level = 6;

void put_be32(std::vector<unsigned char>& v, std::uint32_t x) {
    for (int k = 3; k >= 0; --k) v.push_back(static_cast<unsigned char>(x >> (8 * k)));
}

// Section 5.3: length, type, data, CRC-32 of type and data.
void write_chunk(ByteSink& out, const char (&type)[5], std::span<const unsigned char> data) {
    std::vector<unsigned char> head;
    put_be32(head, static_cast<std::uint32_t>(data.size()));
    head.insert(head.end(), type, type + 4);
    std::uint32_t crc = crc32(std::span(head).subspan(4));
    crc = crc32(data, crc);
    out.write(head);
    out.write(data);
    std::vector<unsigned char> tail;
    put_be32(tail, crc);
    out.write(tail);
}

// Quantised samples of row y, big-endian for 16 bits (section 7.1).
void quantise_row(const Image& image, int y, int bits, unsigned char* row) {
    const std::span<const float> v = image.row(y);
    if (bits == 8) {
        for (std::size_t i = 0; i < v.size(); ++i)
            row[i] = static_cast<unsigned char>(quantise(v[i], 255));
        return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
        const unsigned s = quantise(v[i], 65535);
        row[2 * i] = static_cast<unsigned char>(s >> 8);
        row[2 * i + 1] = static_cast<unsigned char>(s);
    }
}

// How the quantised pixels are stored. Grey and palette layouts are chosen only when they hold
// exactly the same codes, so they cost nothing in precision and often halve the file (as
// libpng-based writers such as ImageMagick do by default).
struct Layout {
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

// The smallest of 1, 2, 4, 8 bits that holds every value of `levels`: true when each is
// a multiple of 255 / (2^d - 1).
int grey_depth(const std::array<bool, 256>& levels) {
    for (int d : {1, 2, 4}) {
        const int step = 255 / ((1 << d) - 1);
        bool exact = true;
        for (int v = 0; v < 256 && exact; ++v) exact = !levels[v] || v % step == 0;
        if (exact) return d;
    }
    return 8;
}

Layout choose_layout(std::span<const unsigned char> codes, int bits) {
    Layout layout;
    layout.depth = bits;
    const std::size_t samples = codes.size() / static_cast<std::size_t>(bits / 8);
    bool grey = true;
    if (bits == 16) {
        for (std::size_t i = 0; i < codes.size() && grey; i += 6)
            grey = codes[i] == codes[i + 2] && codes[i] == codes[i + 4] &&
                   codes[i + 1] == codes[i + 3] && codes[i + 1] == codes[i + 5];
        if (grey) layout.colour = png::grey;
        return layout;
    }
    // Distinct colours, counted in a bit set of all 2^24 until there are more than a palette holds.
    std::vector<std::uint64_t> seen(std::size_t{1} << 18, 0);
    std::array<bool, 256> levels{};
    std::vector<std::uint32_t> colours;
    for (std::size_t i = 0; i < samples; i += 3) {
        const std::uint32_t c =
            std::uint32_t{codes[i]} << 16 | std::uint32_t{codes[i + 1]} << 8 | codes[i + 2];
        grey = grey && codes[i] == codes[i + 1] && codes[i] == codes[i + 2];
        levels[codes[i]] = true;
        std::uint64_t& word = seen[c >> 6];
        const std::uint64_t bit = std::uint64_t{1} << (c & 63);
        if (word & bit) continue;
        word |= bit;
        colours.push_back(c);
        if (colours.size() > 256 && !grey) return layout;
    }
    int palette_depth = 8;
    for (int d : {4, 2, 1})
        if (colours.size() <= (std::size_t{1} << d)) palette_depth = d;
    if (grey) {
        layout.colour = png::grey;
        layout.depth = grey_depth(levels);
        layout.grey_step = 255 / ((1 << layout.depth) - 1);
        if (layout.depth <= palette_depth || colours.size() > 256) return layout;
    }
    layout.colour = png::palette;
    layout.depth = palette_depth;
    layout.grey_step = 1;
    std::sort(colours.begin(), colours.end());
    layout.palette = std::move(colours);
    return layout;
}

// Row y of the image in the chosen layout (section 7.2: samples packed most significant bits
// first below 8 bits).
void pack_row(const Layout& layout, const unsigned char* codes, int width, unsigned char* row) {
    const std::size_t w = static_cast<std::size_t>(width);
    if (layout.colour == png::rgb) {
        std::copy(codes, codes + 3 * w * static_cast<std::size_t>(layout.depth / 8), row);
        return;
    }
    if (layout.colour == png::grey && layout.depth == 16) {
        for (std::size_t x = 0; x < w; ++x) {
            row[2 * x] = codes[6 * x];
            row[2 * x + 1] = codes[6 * x + 1];
        }
        return;
    }
    std::fill(row, row + layout.row_bytes(width), 0);
    for (std::size_t x = 0; x < w; ++x) {
        const unsigned char* c = codes + 3 * x;
        unsigned v;
        if (layout.colour == png::grey) {
            v = c[0] / static_cast<unsigned>(layout.grey_step);
        } else {
            const std::uint32_t rgb = std::uint32_t{c[0]} << 16 | std::uint32_t{c[1]} << 8 | c[2];
            v = static_cast<unsigned>(
                std::lower_bound(layout.palette.begin(), layout.palette.end(), rgb) -
                layout.palette.begin());
        }
        const std::size_t bit = x * static_cast<std::size_t>(layout.depth);
        row[bit / 8] |=
            static_cast<unsigned char>(v << (8 - layout.depth - static_cast<int>(bit % 8)));
    }
}

// Writes filter type + filtered bytes of `row` (with `above` the previous row, zeros for the
// first) into `out`, choosing the filter by the minimum sum of absolute signed differences.
void filter_row(std::span<const unsigned char> row, std::span<const unsigned char> above,
                std::size_t bpp, std::array<std::vector<unsigned char>, 5>& scratch,
                unsigned char* out) {
    const std::size_t n = row.size();
    std::array<std::uint64_t, 5> cost{};
    for (int f = 0; f < 5; ++f) scratch[f].resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int x = row[i], a = i >= bpp ? row[i - bpp] : 0, b = above[i],
                  c = i >= bpp ? above[i - bpp] : 0;
        const unsigned char r[5] = {
            static_cast<unsigned char>(x), static_cast<unsigned char>(x - a),
            static_cast<unsigned char>(x - b), static_cast<unsigned char>(x - ((a + b) >> 1)),
            static_cast<unsigned char>(x - png::paeth_predictor(a, b, c))};
        for (int f = 0; f < 5; ++f) {
            scratch[f][i] = r[f];
            cost[f] +=
                static_cast<unsigned>(std::abs(static_cast<int>(static_cast<signed char>(r[f]))));
        }
    }
    const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
    out[0] = static_cast<unsigned char>(best);
    std::copy(scratch[best].begin(), scratch[best].end(), out + 1);
}

}  // namespace

WriteReport write_png(const Image& image, const WriteOptions& options, ByteSink& out) {
    if (options.png.bits != 8 && options.png.bits != 16)
        throw UsageError("PNG bit depth must be 8 or 16, got " + std::to_string(options.png.bits));
    if (image.empty()) throw UsageError("cannot write an empty image as PNG");
    // PNG holds display values only: HDR input is clamped too, and the report says how much.
    WriteReport report = ldr_report(image, "PNG");

    const int width = image.width(), height = image.height();
    const std::size_t code_row =
        static_cast<std::size_t>(3 * options.png.bits / 8) * static_cast<std::size_t>(width);
    std::vector<unsigned char> codes(code_row * static_cast<std::size_t>(height));
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            quantise_row(image, y, options.png.bits,
                         codes.data() + code_row * static_cast<std::size_t>(y));
    });
    const Layout layout = choose_layout(codes, options.png.bits);

    const std::size_t row_bytes = layout.row_bytes(width);
    const std::size_t bpp =
        std::max<std::size_t>(1, layout.bits_per_pixel() / 8);  // filter distance, bytes
    std::vector<unsigned char> filtered(static_cast<std::size_t>(height) * (row_bytes + 1));
    // Rows are filtered against the unfiltered row above, so chunks of rows are independent.
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        std::vector<unsigned char> row(row_bytes), above(row_bytes, 0);
        std::array<std::vector<unsigned char>, 5> scratch;
        if (c.y0 > 0)
            pack_row(layout, codes.data() + code_row * static_cast<std::size_t>(c.y0 - 1), width,
                     above.data());
        for (int y = c.y0; y < c.y1; ++y) {
            unsigned char* out = filtered.data() + static_cast<std::size_t>(y) * (row_bytes + 1);
            pack_row(layout, codes.data() + code_row * static_cast<std::size_t>(y), width,
                     row.data());
            if (layout.adaptive_filter()) {
                filter_row(row, above, bpp, scratch, out);
            } else {
                out[0] = png::none;
                std::copy(row.begin(), row.end(), out + 1);
            }
            std::swap(row, above);
        }
    });
    codes = {};
    const std::vector<unsigned char> z = zlib_compress(filtered, compression_level);

    out.write(png::signature);
    // Section 11.2.2: width, height, bit depth, colour type, compression 0, filter 0, interlace 0.
    std::vector<unsigned char> ihdr;
    put_be32(ihdr, static_cast<std::uint32_t>(width));
    put_be32(ihdr, static_cast<std::uint32_t>(height));
    ihdr.insert(ihdr.end(), {static_cast<unsigned char>(layout.depth),
                             static_cast<unsigned char>(layout.colour), 0, 0, 0});
    write_chunk(out, "IHDR", ihdr);
    if (layout.colour == png::palette) {
        std::vector<unsigned char> plte;
        for (std::uint32_t c : layout.palette)
            plte.insert(plte.end(),
                        {static_cast<unsigned char>(c >> 16), static_cast<unsigned char>(c >> 8),
                         static_cast<unsigned char>(c)});
        write_chunk(out, "PLTE", plte);
    }
    for (std::size_t pos = 0; pos < z.size(); pos += idat_bytes)
        write_chunk(out, "IDAT", std::span(z).subspan(pos, std::min(idat_bytes, z.size() - pos)));
    write_chunk(out, "IEND", {});
    return report;
}

}  // namespace hdrtone::io
