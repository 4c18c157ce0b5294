// SPDX-License-Identifier: MIT
#pragma once
// Builders of small files in the formats hdrtone reads, for the format tests, and the corpus of
// broken files (each named after what it breaks) shared by the unit tests and the CLI test.

#include <gtest/gtest.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"

namespace hdrtone::test {

inline std::span<const unsigned char> span_of(const std::string& s) {
    return {reinterpret_cast<const unsigned char*>(s.data()), s.size()};
}

// A header field as the reader reported it, "(missing)" when absent.
inline std::string field(const LoadedImage& img, const std::string& key) {
    for (const auto& [k, v] : img.info.fields)
        if (k == key) return v;
    return "(missing)";
}

inline void put_le16(std::string& s, std::uint32_t v) {
    s += static_cast<char>(v & 0xff);
    s += static_cast<char>((v >> 8) & 0xff);
}
inline void put_le32(std::string& s, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xff);
}

// "#?RADIANCE", the header lines, the blank line and the resolution string.
inline std::string rgbe_header(const std::string& lines, const std::string& resolution) {
    return "#?RADIANCE\n" + lines + "\n" + resolution + "\n";
}

// A new-style RLE scanline of `pixels` (4 bytes each) with every channel as one literal
// (when <= 128 pixels).
inline std::string rle_scanline(const std::vector<unsigned char>& pixels) {
    const std::size_t n = pixels.size() / 4;
    std::string s = {2, 2, static_cast<char>(n >> 8), static_cast<char>(n & 0xff)};
    for (int c = 0; c < 4; ++c) {
        s += static_cast<char>(n);
        for (std::size_t i = 0; i < n; ++i) s += static_cast<char>(pixels[4 * i + c]);
    }
    return s;
}

struct BmpSpec {
    std::int32_t width = 2, height = 2;  // height < 0: top-down
    unsigned bpp = 24;
    std::uint32_t compression = 0;
    std::uint32_t header_size = 40;
    std::vector<std::uint32_t> masks;    // written after a 40-byte header, or inside larger ones
    std::vector<std::uint32_t> palette;  // 0x00RRGGBB
    std::uint32_t colours_used = 0;
    std::string pixels;                  // the rows as stored, padded
    std::int64_t offset = -1;            // -1: right after the headers and palette
};

inline std::string make_bmp(const BmpSpec& b) {
    std::string info;
    put_le32(info, b.header_size);
    put_le32(info, static_cast<std::uint32_t>(b.width));
    put_le32(info, static_cast<std::uint32_t>(b.height));
    put_le16(info, 1);
    put_le16(info, b.bpp);
    put_le32(info, b.compression);
    put_le32(info, static_cast<std::uint32_t>(b.pixels.size()));
    put_le32(info, 2835);
    put_le32(info, 2835);
    put_le32(info, b.colours_used);
    put_le32(info, 0);
    for (auto m : b.masks) put_le32(info, m);
    while (info.size() < b.header_size) info += '\0';
    for (auto c : b.palette) put_le32(info, c);
    const std::uint32_t offset =
        b.offset >= 0 ? static_cast<std::uint32_t>(b.offset) : static_cast<std::uint32_t>(14 + info.size());
    std::string file = "BM";
    put_le32(file, static_cast<std::uint32_t>(14 + info.size() + b.pixels.size()));
    put_le32(file, 0);
    put_le32(file, offset);
    return file + info + b.pixels;
}

struct BrokenFile {
    std::string name;     // what it breaks, e.g. "rgbe/run-past-scanline.hdr"
    std::string bytes;
    std::string message;  // a fragment of the expected error message
};

inline std::vector<BrokenFile> broken_files() {
    std::vector<BrokenFile> v;
    const std::vector<unsigned char> eight(32, 100);
    const std::string line8 = rle_scanline(eight);
    // RGBE
    v.push_back({"rgbe/truncated-rle.hdr",
                 rgbe_header("FORMAT=32-bit_rle_rgbe\n", "-Y 2 +X 8") + line8 + line8.substr(0, 13),
                 "truncated scanline 1"});
    v.push_back({"rgbe/run-past-scanline.hdr",
                 rgbe_header("", "-Y 1 +X 8") + std::string{2, 2, 0, 8, char(128 + 9), 5} + std::string(40, 1),
                 "runs past the end of scanline 0"});
    v.push_back({"rgbe/literal-past-scanline.hdr",
                 rgbe_header("", "-Y 1 +X 8") + std::string{2, 2, 0, 8, 4, 1, 1, 1, 1, 5} + std::string(40, 1),
                 "runs past the end of scanline 0"});
    v.push_back({"rgbe/scanline-width-mismatch.hdr",
                 rgbe_header("", "-Y 1 +X 8") + std::string{2, 2, 0, 9} + std::string(40, '\1'),
                 "says it has 9 pixels"});
    v.push_back({"rgbe/old-rle-repeat-past-scanline.hdr",
                 rgbe_header("", "-Y 1 +X 4") + std::string{10, 20, 30, char(130), 1, 1, 1, 10},
                 "a repeat of 10 at pixel 1 runs past"});
    v.push_back({"rgbe/old-rle-repeat-first.hdr",
                 rgbe_header("", "-Y 1 +X 4") + std::string{1, 1, 1, 3, 1, 2, 3, char(130)},
                 "begins with a repeat"});
    v.push_back({"rgbe/bomb-16000x16000.hdr", rgbe_header("", "-Y 16000 +X 16000") + line8,
                 "too short for 16000x16000"});
    v.push_back({"rgbe/bomb-over-max-pixels.hdr", rgbe_header("", "-Y 65000 +X 65000") + line8,
                 "more than the limit"});
    v.push_back({"rgbe/size-overflow.hdr",
                 rgbe_header("", "-Y 99999999999999999999999 +X 4") + line8, "too large"});
    v.push_back({"rgbe/header-without-end.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n",
                 "the header does not end"});
    v.push_back({"rgbe/bad-resolution.hdr", rgbe_header("", "-Y 4 +Y 4") + line8,
                 "expected a resolution string"});
    v.push_back({"rgbe/unsupported-format.hdr",
                 rgbe_header("FORMAT=32-bit_rle_foo\n", "-Y 1 +X 8") + line8, "unsupported FORMAT"});
    // PFM
    v.push_back({"pfm/truncated-raster.pfm", "PF\n4 4\n-1\n" + std::string(100, '\0'),
                 "truncated raster"});
    v.push_back({"pfm/bomb-16000x16000.pfm", "PF\n16000 16000\n-1\n" + std::string(64, '\0'),
                 "truncated raster"});
    v.push_back({"pfm/size-overflow.pfm", "PF\n18446744073709551617 1\n-1\n" + std::string(12, '\0'),
                 "too large"});
    v.push_back({"pfm/zero-scale.pfm", "Pf\n1 1\n0\n" + std::string(4, '\0'), "expected the scale"});
    v.push_back({"pfm/bad-scale.pfm", "Pf\n1 1\n-1x\n" + std::string(4, '\0'), "expected the scale"});
    v.push_back({"pfm/missing-height.pfm", "PF\n4", "expected the height, got end of file"});
    // BMP
    const std::string px2x2(16, '\x40');  // 2x2, 24-bit: rows of 6 bytes padded to 8
    v.push_back({"bmp/offset-outside-file.bmp", make_bmp({.pixels = px2x2, .offset = 99999}),
                 "pixel data offset 99999 is outside the file"});
    v.push_back({"bmp/truncated-pixels.bmp", make_bmp({.pixels = px2x2.substr(0, 10)}),
                 "truncated pixel data"});
    v.push_back({"bmp/bomb-16000x16000.bmp", make_bmp({.width = 16000, .height = 16000, .pixels = px2x2}),
                 "truncated pixel data"});
    v.push_back({"bmp/bomb-over-max-pixels.bmp",
                 make_bmp({.width = 0x7fffffff, .height = -0x7fffffff, .pixels = px2x2}),
                 "more than the limit"});
    v.push_back({"bmp/palette-index-beyond-palette.bmp",
                 make_bmp({.bpp = 8, .palette = {0xff0000, 0x00ff00}, .colours_used = 2,
                           .pixels = std::string{0, 1, 0, 0, 5, 0, 0, 0}}),
                 "colour index 5 at pixel (0, 0)"});
    v.push_back({"bmp/truncated-header.bmp", std::string("BM") + std::string(10, '\0'),
                 "truncated file header"});
    v.push_back({"bmp/truncated-info-header.bmp", make_bmp({}).substr(0, 30), "truncated info header"});
    v.push_back({"bmp/unknown-header-size.bmp", make_bmp({.header_size = 41, .pixels = px2x2}),
                 "unsupported info header size 41"});
    v.push_back({"bmp/rle8.bmp", make_bmp({.bpp = 8, .compression = 1, .palette = {0}, .colours_used = 1,
                                          .pixels = px2x2}),
                 "BI_RLE8"});
    v.push_back({"bmp/negative-width.bmp", make_bmp({.width = -2, .pixels = px2x2}), "width -2"});
    v.push_back({"bmp/non-contiguous-mask.bmp",
                 make_bmp({.bpp = 32, .compression = 3, .masks = {0xff00ff, 0xff00, 0xff},
                           .pixels = std::string(16, '\0')}),
                 "unsupported R bit mask"});
    v.push_back({"bmp/palette-too-large.bmp",
                 make_bmp({.bpp = 1, .colours_used = 3, .pixels = std::string(8, '\0')}),
                 "palette of 3 colours"});
    // netpbm
    v.push_back({"ppm/truncated-p6.ppm", "P6\n4 4\n255\n" + std::string(10, '\0'), "truncated raster"});
    v.push_back({"ppm/bomb-16000x16000.ppm", "P6\n16000 16000\n255\n" + std::string(10, '\0'),
                 "truncated raster"});
    return v;
}

// Every broken file whose name starts with `prefix` fails to decode with a one-line Error that
// names the file, has a byte position and contains the expected message. Returns how many.
inline int expect_broken_files_fail(const std::string& prefix) {
    int checked = 0;
    for (const auto& broken : broken_files()) {
        if (broken.name.rfind(prefix, 0) != 0) continue;
        SCOPED_TRACE(broken.name);
        ++checked;
        try {
            decode_image(span_of(broken.bytes), broken.name);
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            EXPECT_TRUE(e.has_position());
            EXPECT_EQ(e.path(), broken.name);
            EXPECT_NE(std::string(e.what()).find(broken.message), std::string::npos) << e.what();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        }
    }
    return checked;
}

}  // namespace hdrtone::test
