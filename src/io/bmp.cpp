// SPDX-License-Identifier: MIT
// Windows BMP (LDR), after Microsoft's BITMAPFILEHEADER / BITMAPINFOHEADER documentation:
// a 14-byte file header ("BM", file size, pixel data offset), an info header whose size gives
// its version (12: OS/2 core; 40: INFO; 52, 56: with bit masks; 108: V4; 124: V5), an optional
// palette, then rows padded to 4 bytes, stored bottom-up unless the height is negative.
// Read: 1/4/8-bit palettised, 16/24/32-bit BI_RGB, 16/32-bit BI_BITFIELDS (any contiguous
// masks; alpha ignored). Write: 24-bit BI_RGB, bottom-up. Values are code / max (LDR).

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/bytes.hpp"
#include "io/encode.hpp"
#include "io/formats.hpp"
#include "io/input.hpp"
#include "io/row_io.hpp"

namespace hdrtone::io {

namespace {

constexpr std::size_t file_header_size = 14;
constexpr std::uint32_t bi_rgb = 0, bi_rle8 = 1, bi_rle4 = 2, bi_bitfields = 3, bi_alphabitfields = 6;

// One colour channel of a packed 16/32-bit pixel: (pixel & mask) >> shift, out of max.
struct Channel {
    std::uint32_t mask = 0;
    int shift = 0;
    float scale = 0;  // 1 / (mask >> shift)
};

std::string hex(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08x", v);
    return buf;
}

Channel make_channel(const Input& in, std::uint32_t mask, std::size_t at, char name) {
    const int shift = std::countr_zero(mask);
    const std::uint32_t bits = mask ? mask >> shift : 0;
    if (mask == 0 || (bits & (bits + 1)) != 0) {
        in.fail_binary(at, std::string("unsupported ") + name + " bit mask " + hex(mask) +
                               " (expected a non-empty run of contiguous bits)");
    }
    return {mask, shift, 1.0f / static_cast<float>(bits)};
}

struct Header {
    std::uint32_t header_size = 0;
    std::int64_t width = 0, height = 0;  // height < 0: top-down
    unsigned bpp = 0;
    std::uint32_t compression = bi_rgb;
    std::uint32_t offset = 0;  // pixel data
    std::array<Channel, 3> channels;
    std::vector<std::array<float, 3>> palette;
};

Header parse_header(const Input& in) {
    const unsigned char* d = in.data();
    const std::size_t size = in.size();
    if (size < file_header_size + 4) in.fail_binary(size, "truncated file header (" + std::to_string(size) + " bytes)");
    Header h;
    h.offset = load_le32(d + 10);
    h.header_size = load_le32(d + 14);
    const std::uint32_t hs = h.header_size;
    if (hs != 12 && hs != 40 && hs != 52 && hs != 56 && hs != 108 && hs != 124) {
        in.fail_binary(14, "unsupported info header size " + std::to_string(hs) +
                               " (expected 12, 40, 52, 56, 108 or 124)");
    }
    if (size - file_header_size < hs) {
        in.fail_binary(size, "truncated info header: " + std::to_string(hs) + " bytes declared, " +
                                 std::to_string(size - file_header_size) + " present");
    }
    const unsigned char* ih = d + file_header_size;
    unsigned planes = 0;
    std::uint32_t colours_used = 0;
    if (hs == 12) {  // OS/2 BITMAPCOREHEADER: unsigned 16-bit sizes, always bottom-up
        h.width = load_le16(ih + 4);
        h.height = load_le16(ih + 6);
        planes = load_le16(ih + 8);
        h.bpp = load_le16(ih + 10);
    } else {
        h.width = static_cast<std::int32_t>(load_le32(ih + 4));
        h.height = static_cast<std::int32_t>(load_le32(ih + 8));
        planes = load_le16(ih + 12);
        h.bpp = load_le16(ih + 14);
        h.compression = load_le32(ih + 16);
        colours_used = load_le32(ih + 32);
    }
    if (planes != 1) in.fail_binary(file_header_size + (hs == 12 ? 8 : 12), "expected 1 colour plane, got " + std::to_string(planes));
    const std::size_t size_at = file_header_size + 4;
    if (h.width <= 0) in.fail_binary(size_at, "width " + std::to_string(h.width) + " is not positive");
    if (h.height == 0 || h.height == std::numeric_limits<std::int32_t>::min())
        in.fail_binary(size_at + (hs == 12 ? 2 : 4), "height " + std::to_string(h.height) + " is not usable");
    in.check_size(static_cast<std::uint64_t>(h.width), static_cast<std::uint64_t>(h.height < 0 ? -h.height : h.height),
                  size_at, false);
    const std::size_t bpp_at = file_header_size + (hs == 12 ? 10 : 14);
    const std::size_t compression_at = file_header_size + 16;
    const bool palettised = h.bpp == 1 || h.bpp == 4 || h.bpp == 8;
    if (!palettised && h.bpp != 16 && h.bpp != 24 && h.bpp != 32)
        in.fail_binary(bpp_at, "unsupported bits per pixel " + std::to_string(h.bpp) + " (expected 1, 4, 8, 16, 24 or 32)");
    if (h.compression == bi_rle8 || h.compression == bi_rle4)
        in.fail_binary(compression_at, "RLE-compressed BMP (BI_RLE" + std::string(h.compression == bi_rle8 ? "8" : "4") + ") is not supported");
    const bool bitfields = h.compression == bi_bitfields || h.compression == bi_alphabitfields;
    if (h.compression != bi_rgb && !bitfields)
        in.fail_binary(compression_at, "unsupported compression " + std::to_string(h.compression));
    if (bitfields && h.bpp != 16 && h.bpp != 32)
        in.fail_binary(compression_at, "BI_BITFIELDS needs 16 or 32 bits per pixel, got " + std::to_string(h.bpp));

    // Masks: inside headers of 52 bytes and more; after a 40-byte header for BI_BITFIELDS.
    std::size_t after = file_header_size + hs;
    if (bitfields) {
        std::size_t masks_at = file_header_size + 40;
        if (hs == 40) {
            after += h.compression == bi_alphabitfields ? 16 : 12;
            if (after > size) in.fail_binary(size, "truncated bit masks after the info header");
        }
        for (int c = 0; c < 3; ++c)
            h.channels[c] = make_channel(in, load_le32(d + masks_at + 4 * c), masks_at + 4 * c, "RGB"[c]);
    } else if (h.bpp == 16) {  // BI_RGB 16-bit is X1R5G5B5
        h.channels = {Channel{0x7c00, 10, 1.0f / 31}, Channel{0x03e0, 5, 1.0f / 31}, Channel{0x001f, 0, 1.0f / 31}};
    } else if (h.bpp == 32) {  // BI_RGB 32-bit is X8R8G8B8
        h.channels = {Channel{0xff0000, 16, 1.0f / 255}, Channel{0xff00, 8, 1.0f / 255}, Channel{0xff, 0, 1.0f / 255}};
    }

    if (h.offset < file_header_size + hs || h.offset > size) {
        in.fail_binary(10, "pixel data offset " + std::to_string(h.offset) + " is outside the file (" +
                               std::to_string(size) + " bytes) or inside its headers");
    }
    if (palettised) {
        const std::uint64_t most = std::uint64_t{1} << h.bpp;
        std::uint64_t count = colours_used == 0 ? most : colours_used;
        const std::size_t entry = hs == 12 ? 3 : 4;  // core palettes are BGR, others BGRX
        // Writers often store fewer colours than 2^bpp without saying so (OS/2 headers cannot):
        // the palette then ends where the pixel data begins.
        if (colours_used == 0 && h.offset > after) count = std::min<std::uint64_t>(count, (h.offset - after) / entry);
        if (count > most) {
            in.fail_binary(file_header_size + 32, "palette of " + std::to_string(count) + " colours for " +
                                                      std::to_string(h.bpp) + "-bit pixels (at most " +
                                                      std::to_string(most) + ")");
        }
        if (count == 0) in.fail_binary(after, "empty palette for " + std::to_string(h.bpp) + "-bit pixels");
        if ((size - after) / entry < count) {
            in.fail_binary(size, "truncated palette: " + std::to_string(count) + " colours declared at byte " +
                                     std::to_string(after));
        }
        h.palette.resize(count);
        for (std::uint64_t i = 0; i < count; ++i) {
            const unsigned char* p = d + after + entry * i;
            h.palette[i] = {p[2] / 255.0f, p[1] / 255.0f, p[0] / 255.0f};
        }
    }
    return h;
}

const char* compression_name(std::uint32_t c) {
    return c == bi_rgb ? "BI_RGB" : c == bi_bitfields ? "BI_BITFIELDS" : "BI_ALPHABITFIELDS";
}

}  // namespace

bool sniff_bmp(std::span<const unsigned char> head) {
    return head.size() >= 2 && head[0] == 'B' && head[1] == 'M';
}

LoadedImage read_bmp(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options) {
    Input in(bytes, path, options);
    const Header h = parse_header(in);
    const bool top_down = h.height < 0;
    const std::uint64_t width = static_cast<std::uint64_t>(h.width);
    const std::uint64_t height = static_cast<std::uint64_t>(top_down ? -h.height : h.height);
    const std::uint64_t stride = (width * h.bpp + 31) / 32 * 4;  // rows padded to 4 bytes
    const std::uint64_t have = in.size() - h.offset;
    if (have / stride < height) {
        in.fail_binary(in.size(), "truncated pixel data: " + std::to_string(width) + "x" + std::to_string(height) +
                                      " at " + std::to_string(h.bpp) + " bits needs " +
                                      std::to_string(stride * height) + " bytes from byte " +
                                      std::to_string(h.offset) + ", found " + std::to_string(have));
    }

    LoadedImage result;
    result.image = Image(static_cast<int>(width), static_cast<int>(height));
    Image& img = result.image;
    const int w = img.width(), ht = img.height();
    const unsigned char* base = in.data() + h.offset;
    parallel_for_rows(ht, w, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const std::uint64_t stored = top_down ? y : ht - 1 - y;
            const unsigned char* src = base + stride * stored;
            float* dst = img.row(y).data();
            for (int x = 0; x < w; ++x, dst += 3) {
                if (!h.palette.empty()) {
                    const unsigned shift = 8 - h.bpp - (x * h.bpp) % 8;
                    const unsigned index = src[x * h.bpp / 8] >> shift & ((1u << h.bpp) - 1);
                    if (index >= h.palette.size()) {
                        in.fail_binary(h.offset + stride * stored + x * h.bpp / 8,
                                       "colour index " + std::to_string(index) + " at pixel (" + std::to_string(x) +
                                           ", " + std::to_string(y) + ") is beyond the palette of " +
                                           std::to_string(h.palette.size()));
                    }
                    const auto& rgb = h.palette[index];
                    dst[0] = rgb[0], dst[1] = rgb[1], dst[2] = rgb[2];
                } else if (h.bpp == 24) {
                    const unsigned char* p = src + 3 * x;
                    dst[0] = p[2] / 255.0f, dst[1] = p[1] / 255.0f, dst[2] = p[0] / 255.0f;
                } else {
                    const std::uint32_t px = h.bpp == 16 ? load_le16(src + 2 * x) : load_le32(src + 4 * x);
                    for (int k = 0; k < 3; ++k) {
                        const Channel& ch = h.channels[k];
                        dst[k] = static_cast<float>((px & ch.mask) >> ch.shift) * ch.scale;
                    }
                }
            }
        }
    });

    result.info.format = "bmp";
    result.info.ldr = true;
    auto& f = result.info.fields;
    f.emplace_back("info header", std::to_string(h.header_size) + " bytes");
    f.emplace_back("bits per pixel", std::to_string(h.bpp));
    f.emplace_back("compression", compression_name(h.compression));
    if (!h.palette.empty()) f.emplace_back("palette", std::to_string(h.palette.size()) + " colours");
    if (h.bpp == 16 || h.bpp == 32) {
        f.emplace_back("masks", hex(h.channels[0].mask) + " " + hex(h.channels[1].mask) + " " +
                                    hex(h.channels[2].mask));
    }
    f.emplace_back("row order", top_down ? "top-down" : "bottom-up");
    f.emplace_back("pixel data offset", std::to_string(h.offset));
    return result;
}

namespace {

// The 24-bit BI_RGB writer, a band of rows at a time. Rows are stored bottom-up, so a band goes
// to its place at the end of the file (OutputSink::write_at); a whole image handed over in one
// band is written bottom row first to any sink (write_bmp), with the same bytes.
class BmpRowWriter final : public RowWriter {
public:
    BmpRowWriter(const RowWriterSetup& setup, ByteSink& out, OutputSink* seekable)
        : width_(setup.width), height_(setup.height), out_(out), seekable_(seekable) {
        const std::uint64_t w = static_cast<std::uint64_t>(width_), h = static_cast<std::uint64_t>(height_);
        stride_ = (3 * w + 3) / 4 * 4;
        const std::uint64_t file_bytes = header_bytes + stride_ * h;
        if (file_bytes > std::numeric_limits<std::uint32_t>::max()) {
            throw Error("BMP output", "a " + std::to_string(w) + "x" + std::to_string(h) +
                                          " image needs " + std::to_string(file_bytes) +
                                          " bytes, more than a BMP file can hold (4 GiB)");
        }
        std::string header = "BM";
        append_le32(header, static_cast<std::uint32_t>(file_bytes));
        append_le32(header, 0);  // reserved
        append_le32(header, static_cast<std::uint32_t>(header_bytes));
        append_le32(header, 40);  // BITMAPINFOHEADER
        append_le32(header, static_cast<std::uint32_t>(w));
        append_le32(header, static_cast<std::uint32_t>(h));  // positive: bottom-up
        append_le16(header, 1);   // planes
        append_le16(header, 24);  // bits per pixel
        append_le32(header, bi_rgb);
        append_le32(header, static_cast<std::uint32_t>(stride_ * h));
        append_le32(header, 2835);  // 72 dpi, in pixels per metre
        append_le32(header, 2835);
        append_le32(header, 0);  // colours used
        append_le32(header, 0);  // colours important
        out_.write({reinterpret_cast<const unsigned char*>(header.data()), header.size()});
        row_.assign(stride_, '\0');
    }

    void write_rows(const Image& rows) override {
        clipped_ += count_out_of_unit_range(rows);
        if (!seekable_) {
            // Only the whole image, in one band, can be written in file order.
            if (next_ != 0 || rows.height() != height_)
                throw std::logic_error("BMP rows in bands need a seekable output");
            for (int y = height_; y-- > 0;) write_row(rows, y, nullptr);
        } else {
            for (int y = 0; y < rows.height(); ++y) write_row(rows, y, seekable_);
        }
        next_ += rows.height();
    }

    WriteReport finish() override {
        return ldr_report(clipped_, 3 * static_cast<std::uint64_t>(width_) * static_cast<std::uint64_t>(height_),
                          "BMP");
    }

private:
    static constexpr std::uint64_t header_bytes = file_header_size + 40;

    // Row y of the band (image row next_ + y), as B, G, R codes padded to the stride: appended,
    // or written at its place from the end when `at` is given.
    void write_row(const Image& rows, int y, OutputSink* at) {
        const float* src = rows.row(y).data();
        for (int x = 0; x < width_; ++x) {
            row_[3 * x] = static_cast<char>(quantise(src[3 * x + 2], 255));
            row_[3 * x + 1] = static_cast<char>(quantise(src[3 * x + 1], 255));
            row_[3 * x + 2] = static_cast<char>(quantise(src[3 * x], 255));
        }
        const std::span<const unsigned char> bytes(reinterpret_cast<const unsigned char*>(row_.data()), row_.size());
        if (!at) {
            out_.write(bytes);
            return;
        }
        const std::uint64_t stored = static_cast<std::uint64_t>(height_ - 1 - (next_ + y));
        at->write_at(header_bytes + stride_ * stored, bytes);
    }

    int width_, height_;
    ByteSink& out_;
    OutputSink* seekable_;
    std::uint64_t stride_ = 0;
    std::uint64_t clipped_ = 0;
    int next_ = 0;
    std::string row_;
};

}  // namespace

WriteReport write_bmp(const Image& image, const WriteOptions& options, ByteSink& out) {
    const RowWriterSetup setup{.width = image.width(), .height = image.height(), .options = &options, .out = &out};
    BmpRowWriter writer(setup, out, nullptr);
    return write_through_rows(image, writer);
}

std::unique_ptr<RowWriter> bmp_row_writer(const RowWriterSetup& setup) {
    auto* out = dynamic_cast<OutputSink*>(setup.out);
    if (!out || !out->seekable()) return nullptr;
    return std::make_unique<BmpRowWriter>(setup, *out, out);
}

}  // namespace hdrtone::io
