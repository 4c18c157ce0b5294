// SPDX-License-Identifier: MIT
// PNG writer: 8- or 16-bit RGB, non-interlaced, IHDR (+ PLTE) + IDAT + IEND (PNG spec sections
// 5, 11.2). Values are display values: round(clamp(v, 0, 1) * (2^bits - 1)); when those codes
// allow it exactly, they are stored as greyscale or as a palette instead. Each row gets the filter
// whose output has the smallest sum of absolute values as signed bytes (the heuristic of PNG
// spec section 12.8), then the rows go through one zlib stream. The work is done a band of rows
// at a time by the row writer of png_rows.hpp; write_png feeds it the whole image.

#include <algorithm>
#include <array>
#include <memory>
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
#include "io/png_rows.hpp"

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

// Grey and palette layouts are chosen only when they hold exactly the same codes, so they cost
// nothing in precision and often halve the file. Rows of codes are added until the layout can
// only be RGB.
class LayoutChooser {
  public:
    explicit LayoutChooser(int bits) : bits_(bits) {
        if (bits == 8) seen_.assign(std::size_t{1} << 18, 0);
    }
    // Returns false once RGB is certain (later rows change nothing).
    bool add(std::span<const unsigned char> codes) {
        if (bits_ == 16) {
            for (std::size_t i = 0; i < codes.size() && grey_; i += 6)
                grey_ = codes[i] == codes[i + 2] && codes[i] == codes[i + 4] &&
                        codes[i + 1] == codes[i + 3] && codes[i + 1] == codes[i + 5];
            return grey_;
        }
        // Distinct colours, in a bit set of all 2^24, until there are more than a palette holds.
        for (std::size_t i = 0; i < codes.size(); i += 3) {
            const std::uint32_t c =
                std::uint32_t{codes[i]} << 16 | std::uint32_t{codes[i + 1]} << 8 | codes[i + 2];
            grey_ = grey_ && codes[i] == codes[i + 1] && codes[i] == codes[i + 2];
            levels_[codes[i]] = true;
            std::uint64_t& word = seen_[c >> 6];
            const std::uint64_t bit = std::uint64_t{1} << (c & 63);
            if (word & bit) continue;
            word |= bit;
            colours_.push_back(c);
            if (colours_.size() > 256 && !grey_) return false;
        }
        return true;
    }

    PngLayout layout() {
        PngLayout layout;
        layout.depth = bits_;
        if (bits_ == 16) {
            if (grey_) layout.colour = png::grey;
            return layout;
        }
        if (colours_.size() > 256 && !grey_) return layout;
        int palette_depth = 8;
        for (int d : {4, 2, 1})
            if (colours_.size() <= (std::size_t{1} << d)) palette_depth = d;
        if (grey_) {
            layout.colour = png::grey;
            layout.depth = grey_depth(levels_);
            layout.grey_step = 255 / ((1 << layout.depth) - 1);
            if (layout.depth <= palette_depth || colours_.size() > 256) return layout;
        }
        layout.colour = png::palette;
        layout.depth = palette_depth;
        layout.grey_step = 1;
        std::sort(colours_.begin(), colours_.end());
        layout.palette = std::move(colours_);
        return layout;
    }

  private:
    int bits_;
    bool grey_ = true;
    std::vector<std::uint64_t> seen_;
    std::array<bool, 256> levels_{};
    std::vector<std::uint32_t> colours_;
};

// Row y of the image in the chosen layout (section 7.2: samples packed most significant bits
// first below 8 bits).
void pack_row(const PngLayout& layout, const unsigned char* codes, int width, unsigned char* row) {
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

// The Paeth predictor (section 9.4) with selects instead of branches, so the loops over it
// vectorise; the same value as png::paeth_predictor.
inline int paeth_select(int a, int b, int c) {
    const int p = a + b - c;
    const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    const int bc = pb <= pc ? b : c;
    return pa <= pb && pa <= pc ? a : bc;
}

// The cost of a filtered byte: its absolute value as a signed byte.
inline unsigned byte_cost(int filtered) { return static_cast<unsigned>(std::abs(static_cast<int>(static_cast<signed char>(filtered)))); }

// Writes filter type + filtered bytes of `row` (with `above` the previous row, zeros for the
// first) into `out`, choosing the filter by the minimum sum of absolute signed differences.
// The five costs are summed first, without storing any filtered byte, and only the chosen
// filter is then applied: two passes over the row, both branch-free.
void filter_row(std::span<const unsigned char> row, std::span<const unsigned char> above,
                std::size_t bpp, unsigned char* out) {
    const std::size_t n = row.size();
    const unsigned char* x = row.data();
    const unsigned char* up = above.data();
    const std::size_t head = std::min(bpp, n);  // the bytes with no left neighbour: a = c = 0
    std::array<std::uint64_t, 5> cost{};
    for (std::size_t i = 0; i < head; ++i) {
        cost[0] += byte_cost(x[i]);
        cost[1] += byte_cost(x[i]);
        cost[2] += byte_cost(x[i] - up[i]);
        cost[3] += byte_cost(x[i] - (up[i] >> 1));
        cost[4] += byte_cost(x[i] - paeth_select(0, up[i], 0));
    }
    // In blocks, so that 32-bit sums (at most 128 a byte) cannot overflow and vectorise.
    constexpr std::size_t block = std::size_t{1} << 20;
    for (std::size_t start = head; start < n; start += block) {
        const std::size_t end = std::min(n, start + block);
        std::uint32_t c0 = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;
        for (std::size_t i = start; i < end; ++i) {
            const int v = x[i], a = x[i - bpp], b = up[i], c = up[i - bpp];
            c0 += byte_cost(v);
            c1 += byte_cost(v - a);
            c2 += byte_cost(v - b);
            c3 += byte_cost(v - ((a + b) >> 1));
            c4 += byte_cost(v - paeth_select(a, b, c));
        }
        cost[0] += c0, cost[1] += c1, cost[2] += c2, cost[3] += c3, cost[4] += c4;
    }
    const int best = static_cast<int>(std::min_element(cost.begin(), cost.end()) - cost.begin());
    out[0] = static_cast<unsigned char>(best);
    unsigned char* f = out + 1;
    auto apply = [&](auto predict) {
        for (std::size_t i = 0; i < head; ++i) f[i] = static_cast<unsigned char>(x[i] - predict(0, up[i], 0));
        for (std::size_t i = head; i < n; ++i)
            f[i] = static_cast<unsigned char>(x[i] - predict(x[i - bpp], up[i], up[i - bpp]));
    };
    switch (best) {
        case png::none: std::copy(x, x + n, f); break;
        case png::sub: apply([](int a, int, int) { return a; }); break;
        case png::up: apply([](int, int b, int) { return b; }); break;
        case png::average: apply([](int a, int b, int) { return (a + b) >> 1; }); break;
        default: apply([](int a, int b, int c) { return paeth_select(a, b, c); }); break;
    }
}

void check_bits(int bits) {
    if (bits != 8 && bits != 16)
        throw UsageError("PNG bit depth must be 8 or 16, got " + std::to_string(bits));
}

class PngRowWriter final : public RowWriter {
  public:
    PngRowWriter(const RowWriterSetup& setup, PngLayout layout)
        : width_(setup.width),
          height_(setup.height),
          bits_(setup.options->png.bits),
          layout_(std::move(layout)),
          out_(*setup.out),
          zlib_([this](std::span<const unsigned char> z) { compressed(z); }, compression_level),
          above_(layout_.row_bytes(setup.width), 0) {
        check_bits(bits_);
        if (width_ <= 0 || height_ <= 0) throw UsageError("cannot write an empty image as PNG");
        out_.write(png::signature);
        // Section 11.2.2: width, height, bit depth, colour type, compression 0, filter 0,
        // interlace 0.
        std::vector<unsigned char> ihdr;
        put_be32(ihdr, static_cast<std::uint32_t>(width_));
        put_be32(ihdr, static_cast<std::uint32_t>(height_));
        ihdr.insert(ihdr.end(), {static_cast<unsigned char>(layout_.depth),
                                 static_cast<unsigned char>(layout_.colour), 0, 0, 0});
        write_chunk(out_, "IHDR", ihdr);
        if (layout_.colour == png::palette) {
            std::vector<unsigned char> plte;
            for (std::uint32_t c : layout_.palette)
                plte.insert(plte.end(), {static_cast<unsigned char>(c >> 16),
                                         static_cast<unsigned char>(c >> 8),
                                         static_cast<unsigned char>(c)});
            write_chunk(out_, "PLTE", plte);
        }
    }

    // The ZlibWriter's sink points at this object.
    PngRowWriter(const PngRowWriter&) = delete;
    PngRowWriter& operator=(const PngRowWriter&) = delete;

    void write_rows(const Image& rows) override { write_band(rows, 0, rows.height()); }

    // Rows y0 .. y1 - 1 of `image` are the next rows of the PNG.
    void write_band(const Image& image, int y0, int y1) {
        const int n = y1 - y0;
        if (n <= 0) return;
        if (image.width() != width_ || n > height_ - rows_done_)
            throw UsageError("PNG row writer: got " + std::to_string(n) + " rows of width " +
                             std::to_string(image.width()) + " after " +
                             std::to_string(rows_done_) + " of " + std::to_string(height_) +
                             " rows of width " + std::to_string(width_));
        const std::size_t row_bytes = layout_.row_bytes(width_);
        const std::size_t code_row =
            static_cast<std::size_t>(3 * bits_ / 8) * static_cast<std::size_t>(width_);
        const std::size_t bpp = std::max<std::size_t>(1, layout_.bits_per_pixel() / 8);
        filtered_.resize(static_cast<std::size_t>(n) * (row_bytes + 1));
        // Rows are filtered against the unfiltered row above, so chunks of rows are independent;
        // each counts its clipped values, summed in chunk order.
        clipped_ += parallel_reduce_rows(n, width_, std::uint64_t{0}, [&](const RowChunk& c) {
            std::vector<unsigned char> codes(code_row), row(row_bytes), above(row_bytes);
            std::uint64_t clipped = 0;
            if (c.y0 > 0) {
                quantise_row(image, y0 + c.y0 - 1, bits_, codes.data());
                pack_row(layout_, codes.data(), width_, above.data());
            } else {
                above = above_;
            }
            for (int y = c.y0; y < c.y1; ++y) {
                for (float v : image.row(y0 + y)) clipped += !(v >= 0.0f && v <= 1.0f);
                unsigned char* out = filtered_.data() + static_cast<std::size_t>(y) * (row_bytes + 1);
                quantise_row(image, y0 + y, bits_, codes.data());
                pack_row(layout_, codes.data(), width_, row.data());
                if (layout_.adaptive_filter()) {
                    filter_row(row, above, bpp, out);
                } else {
                    out[0] = png::none;
                    std::copy(row.begin(), row.end(), out + 1);
                }
                std::swap(row, above);
            }
            return clipped;
        }, [](std::uint64_t a, std::uint64_t b) { return a + b; });
        std::vector<unsigned char> codes(code_row);
        quantise_row(image, y1 - 1, bits_, codes.data());
        pack_row(layout_, codes.data(), width_, above_.data());
        rows_done_ += n;
        zlib_.write(filtered_);
    }

    WriteReport finish() override {
        if (rows_done_ != height_)
            throw UsageError("PNG row writer: finished after " + std::to_string(rows_done_) +
                             " of " + std::to_string(height_) + " rows");
        zlib_.finish();
        if (!idat_.empty()) write_chunk(out_, "IDAT", idat_);
        write_chunk(out_, "IEND", {});
        return ldr_report(clipped_,
                          3 * static_cast<std::uint64_t>(width_) * static_cast<std::uint64_t>(height_),
                          "PNG");
    }

  private:
    // Compressed bytes become IDAT chunks of idat_bytes as they arrive.
    void compressed(std::span<const unsigned char> z) {
        while (!z.empty()) {
            const std::size_t n = std::min(idat_bytes - idat_.size(), z.size());
            idat_.insert(idat_.end(), z.begin(), z.begin() + static_cast<std::ptrdiff_t>(n));
            z = z.subspan(n);
            if (idat_.size() == idat_bytes) {
                write_chunk(out_, "IDAT", idat_);
                idat_.clear();
            }
        }
    }

    int width_, height_, bits_;
    PngLayout layout_;
    ByteSink& out_;
    ZlibWriter zlib_;
    std::vector<unsigned char> above_;     // the last row written, packed (zeros before the first)
    std::vector<unsigned char> filtered_;  // the band's filter bytes and filtered rows
    std::vector<unsigned char> idat_;      // compressed bytes of the next IDAT chunk
    int rows_done_ = 0;
    std::uint64_t clipped_ = 0;
};

// Rows per band of the whole-image write: about 4 MiB of filtered bytes.
int band_rows(const PngLayout& layout, int width) {
    return static_cast<int>(std::max<std::size_t>(1, (std::size_t{4} << 20) / (layout.row_bytes(width) + 1)));
}

}  // namespace

PngLayout choose_png_layout(const Image& image, int bits) {
    check_bits(bits);
    LayoutChooser chooser(bits);
    std::vector<unsigned char> codes(static_cast<std::size_t>(3 * bits / 8) *
                                     static_cast<std::size_t>(image.width()));
    for (int y = 0; y < image.height(); ++y) {
        quantise_row(image, y, bits, codes.data());
        if (!chooser.add(codes)) break;
    }
    return chooser.layout();
}

std::unique_ptr<RowWriter> make_png_row_writer(const RowWriterSetup& setup, PngLayout layout) {
    return std::make_unique<PngRowWriter>(setup, std::move(layout));
}

std::unique_ptr<RowWriter> make_png_row_writer(const RowWriterSetup& setup) {
    check_bits(setup.options->png.bits);
    PngLayout layout;
    layout.depth = setup.options->png.bits;
    return make_png_row_writer(setup, std::move(layout));
}

WriteReport write_png(const Image& image, const WriteOptions& options, ByteSink& out) {
    check_bits(options.png.bits);
    if (image.empty()) throw UsageError("cannot write an empty image as PNG");
    PngLayout layout = choose_png_layout(image, options.png.bits);
    const int rows = band_rows(layout, image.width());
    PngRowWriter writer({.width = image.width(), .height = image.height(), .options = &options,
                         .out = &out},
                        std::move(layout));
    for (int y = 0; y < image.height(); y += rows)
        writer.write_band(image, y, std::min(image.height(), y + rows));
    return writer.finish();
}

}  // namespace hdrtone::io
