// SPDX-License-Identifier: MIT
// PNG writer: 8- or 16-bit RGB, non-interlaced, IHDR + IDAT + IEND (PNG spec sections 5, 11.2).
// Values are display values: round(clamp(v, 0, 1) * (2^bits - 1)). Each row gets the filter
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
void quantise_row(const Image& image, int y, int bits, std::span<unsigned char> row) {
    const std::span<const float> v = image.row(y);
    if (bits == 8) {
        for (std::size_t i = 0; i < v.size(); ++i) row[i] = static_cast<unsigned char>(quantise(v[i], 255));
        return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
        const unsigned s = quantise(v[i], 65535);
        row[2 * i] = static_cast<unsigned char>(s >> 8);
        row[2 * i + 1] = static_cast<unsigned char>(s);
    }
}

// Writes filter type + filtered bytes of `row` (with `above` the previous row, zeros for the
// first) into `out`, choosing the filter by the minimum sum of absolute signed differences.
void filter_row(std::span<const unsigned char> row, std::span<const unsigned char> above, std::size_t bpp,
                std::array<std::vector<unsigned char>, 5>& scratch, unsigned char* out) {
    const std::size_t n = row.size();
    std::array<std::uint64_t, 5> cost{};
    for (int f = 0; f < 5; ++f) scratch[f].resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int x = row[i], a = i >= bpp ? row[i - bpp] : 0, b = above[i], c = i >= bpp ? above[i - bpp] : 0;
        const unsigned char r[5] = {static_cast<unsigned char>(x), static_cast<unsigned char>(x - a),
                                    static_cast<unsigned char>(x - b),
                                    static_cast<unsigned char>(x - ((a + b) >> 1)),
                                    static_cast<unsigned char>(x - png::paeth_predictor(a, b, c))};
        for (int f = 0; f < 5; ++f) {
            scratch[f][i] = r[f];
            cost[f] += static_cast<unsigned>(std::abs(static_cast<int>(static_cast<signed char>(r[f]))));
        }
    }
    const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
    out[0] = static_cast<unsigned char>(best);
    std::copy(scratch[best].begin(), scratch[best].end(), out + 1);
}

}  // namespace

WriteReport write_png(const Image& image, const WriteOptions& options, ByteSink& out) {
    if (options.bits != 8 && options.bits != 16)
        throw UsageError("PNG bit depth must be 8 or 16, got " + std::to_string(options.bits));
    if (image.empty()) throw UsageError("cannot write an empty image as PNG");
    // PNG holds display values only: HDR input is clamped too, and the report says how much.
    WriteReport report = ldr_report(image, "PNG");

    const int width = image.width(), height = image.height();
    const std::size_t bpp = static_cast<std::size_t>(3 * options.bits / 8);  // bytes per pixel
    const std::size_t row_bytes = bpp * static_cast<std::size_t>(width);
    std::vector<unsigned char> filtered(static_cast<std::size_t>(height) * (row_bytes + 1));
    // Rows are filtered against the unfiltered row above, so chunks of rows are independent.
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        std::vector<unsigned char> row(row_bytes), above(row_bytes, 0);
        std::array<std::vector<unsigned char>, 5> scratch;
        if (c.y0 > 0) quantise_row(image, c.y0 - 1, options.bits, above);
        for (int y = c.y0; y < c.y1; ++y) {
            quantise_row(image, y, options.bits, row);
            filter_row(row, above, bpp, scratch, filtered.data() + static_cast<std::size_t>(y) * (row_bytes + 1));
            std::swap(row, above);
        }
    });
    const std::vector<unsigned char> z = zlib_compress(filtered, compression_level);

    out.write(png::signature);
    // Section 11.2.2: width, height, bit depth, colour type 2, compression 0, filter 0, interlace 0.
    std::vector<unsigned char> ihdr;
    put_be32(ihdr, static_cast<std::uint32_t>(width));
    put_be32(ihdr, static_cast<std::uint32_t>(height));
    ihdr.insert(ihdr.end(), {static_cast<unsigned char>(options.bits), png::rgb, 0, 0, 0});
    write_chunk(out, "IHDR", ihdr);
    for (std::size_t pos = 0; pos < z.size(); pos += idat_bytes)
        write_chunk(out, "IDAT", std::span(z).subspan(pos, std::min(idat_bytes, z.size() - pos)));
    write_chunk(out, "IEND", {});
    return report;
}

}  // namespace hdrtone::io
