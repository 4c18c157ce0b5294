// SPDX-License-Identifier: MIT
// BMP: 24-bit round trips within half a code step, every layout the reader supports (built
// here byte by byte), netpbm's ppmtobmp as an independent writer, clamping of HDR data, sRGB
// input decoding, and broken files.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "format_bytes.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::span_of;

using test::BmpSpec;
using test::make_bmp;

LoadedImage decode(const std::string& bytes, const ReadOptions& options = {}) {
    return decode_image(span_of(bytes), "test.bmp", options);
}

void expect_rgb(const Image& img, int x, int y, float r, float g, float b) {
    auto p = img.at(x, y);
    EXPECT_FLOAT_EQ(p[0], r) << "pixel (" << x << ", " << y << ") R";
    EXPECT_FLOAT_EQ(p[1], g) << "pixel (" << x << ", " << y << ") G";
    EXPECT_FLOAT_EQ(p[2], b) << "pixel (" << x << ", " << y << ") B";
}

TEST(Bmp, RoundTripWithinHalfACodeStepForEveryRowPadding) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int w : {1, 2, 3, 4, 5, 33}) {
        SCOPED_TRACE("width " + std::to_string(w));
        Image img(w, 3);
        for (float& v : img.values()) v = unit(rng);
        WriteReport report;
        auto bytes = encode_image(img, *find_format("bmp"), {}, &report);
        EXPECT_EQ(report.clipped, 0u);
        EXPECT_EQ(bytes.size(), 54 + 3 * ((3 * w + 3) / 4 * 4u));
        LoadedImage back = decode_image(bytes, "rt.bmp");
        EXPECT_TRUE(back.info.ldr);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c)
                    ASSERT_NEAR(back.image.at(x, y)[c], img.at(x, y)[c], 0.5 / 255 + 1e-7)
                        << "pixel (" << x << ", " << y << ") channel " << "RGB"[c];
    }
}

TEST(Bmp, HdrValuesAreClampedWithACount) {
    Image img(2, 1);
    img.at(0, 0)[0] = 4.0f;
    img.at(1, 0)[2] = -1.0f;
    WriteReport report;
    auto bytes = encode_image(img, *find_format("bmp"), {}, &report);
    EXPECT_EQ(report.clipped, 2u);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("2 of 6 values"), std::string::npos) << report.warnings[0];
    LoadedImage back = decode_image(bytes, "c.bmp");
    EXPECT_EQ(back.image.at(0, 0)[0], 1.0f);
    EXPECT_EQ(back.image.at(1, 0)[2], 0.0f);
}

TEST(Bmp, Reads24BitTopDownAndBottomUp) {
    // Rows of 2 pixels (BGR) padded to 8 bytes; first stored row is the bottom one unless the
    // height is negative.
    const std::string rows = std::string{0, 0, char(255), 0, char(255), 0, 0, 0} +
                             std::string{char(255), 0, 0, 51, 51, 51, 0, 0};
    LoadedImage up = decode(make_bmp({.pixels = rows}));
    expect_rgb(up.image, 0, 1, 1, 0, 0);
    expect_rgb(up.image, 1, 1, 0, 1, 0);
    expect_rgb(up.image, 0, 0, 0, 0, 1);
    expect_rgb(up.image, 1, 0, 0.2f, 0.2f, 0.2f);
    LoadedImage down = decode(make_bmp({.height = -2, .pixels = rows}));
    expect_rgb(down.image, 0, 0, 1, 0, 0);
    expect_rgb(down.image, 1, 1, 0.2f, 0.2f, 0.2f);
}

TEST(Bmp, Reads32BitRgbAndBitfieldsInEveryHeaderVersion) {
    std::string px;
    test::put_le32(px, 0x80ff0033);  // X/alpha 0x80, R 0xff, G 0x00, B 0x33
    test::put_le32(px, 0x00000000);
    for (std::uint32_t header : {40u, 52u, 56u, 108u, 124u}) {
        SCOPED_TRACE(header);
        LoadedImage rgb = decode(make_bmp({.width = 1, .height = 2, .bpp = 32, .header_size = header, .pixels = px}));
        expect_rgb(rgb.image, 0, 1, 1, 0, 0.2f);
        LoadedImage bf = decode(make_bmp({.width = 1, .height = 2, .bpp = 32, .compression = 3, .header_size = header,
                                          .masks = {0x00ff0000, 0x0000ff00, 0x000000ff}, .pixels = px}));
        expect_rgb(bf.image, 0, 1, 1, 0, 0.2f);
    }
    // Non-standard but contiguous masks: 10-bit channels.
    std::string px10;
    test::put_le32(px10, (1023u << 20) | (0u << 10) | 341u);
    LoadedImage ten = decode(make_bmp({.width = 1, .height = 1, .bpp = 32, .compression = 3,
                                       .masks = {0x3ff00000, 0x000ffc00, 0x000003ff}, .pixels = px10}));
    expect_rgb(ten.image, 0, 0, 1, 0, 341.0f / 1023);
}

TEST(Bmp, Reads16BitRgb555AndBitfields565) {
    std::string px;
    test::put_le16(px, (31u << 10) | (0u << 5) | 15u);
    px += std::string(2, '\0');
    LoadedImage a = decode(make_bmp({.width = 1, .height = 1, .bpp = 16, .pixels = px}));
    expect_rgb(a.image, 0, 0, 1, 0, 15.0f / 31);
    std::string px565;
    test::put_le16(px565, (0u << 11) | (63u << 5) | 31u);
    px565 += std::string(2, '\0');
    LoadedImage b = decode(make_bmp({.width = 1, .height = 1, .bpp = 16, .compression = 3,
                                     .masks = {0xf800, 0x07e0, 0x001f}, .pixels = px565}));
    expect_rgb(b.image, 0, 0, 0, 1, 1);
}

TEST(Bmp, ReadsPalettised1And4And8Bit) {
    const std::vector<std::uint32_t> palette{0x000000, 0xff0000, 0x00ff00, 0x0000ff};
    // 8-bit, 3x1: indices 1, 2, 3, padded to 4 bytes.
    LoadedImage p8 = decode(make_bmp({.width = 3, .height = 1, .bpp = 8, .palette = palette,
                                      .colours_used = 4, .pixels = std::string{1, 2, 3, 0}}));
    expect_rgb(p8.image, 0, 0, 1, 0, 0);
    expect_rgb(p8.image, 2, 0, 0, 0, 1);
    // 4-bit, 3x1: nibbles 3, 1 | 2, 0.
    LoadedImage p4 = decode(make_bmp({.width = 3, .height = 1, .bpp = 4, .palette = palette,
                                      .colours_used = 4, .pixels = std::string{0x31, 0x20, 0, 0}}));
    expect_rgb(p4.image, 0, 0, 0, 0, 1);
    expect_rgb(p4.image, 1, 0, 1, 0, 0);
    expect_rgb(p4.image, 2, 0, 0, 1, 0);
    // 1-bit, 10x1 with the default palette size (2): bits 1000000001.
    LoadedImage p1 = decode(make_bmp({.width = 10, .height = 1, .bpp = 1, .palette = {0x000000, 0xffffff},
                                      .pixels = std::string{char(0x80), 0x40, 0, 0}}));
    for (int x = 0; x < 10; ++x) {
        const float v = (x == 0 || x == 9) ? 1.0f : 0.0f;
        expect_rgb(p1.image, x, 0, v, v, v);
    }
}

TEST(Bmp, ReadsOs2CoreHeaderWithThreeBytePalette) {
    // BITMAPCOREHEADER: 12 bytes, 16-bit sizes, BGR palette entries.
    std::string info;
    test::put_le32(info, 12);
    test::put_le16(info, 2);
    test::put_le16(info, 1);
    test::put_le16(info, 1);
    test::put_le16(info, 8);
    info += std::string{0, 0, 0, char(255), char(128), 0};  // black, then (0, 128, 255)
    const std::string pixels{1, 0, 0, 0};
    std::string file = "BM";
    test::put_le32(file, static_cast<std::uint32_t>(14 + info.size() + pixels.size()));
    test::put_le32(file, 0);
    test::put_le32(file, static_cast<std::uint32_t>(14 + info.size()));
    LoadedImage img = decode(file + info + pixels);
    expect_rgb(img.image, 0, 0, 0, 128.0f / 255, 1);
    expect_rgb(img.image, 1, 0, 0, 0, 0);
}

TEST(Bmp, SrgbInputEncodingDecodesToLinear) {
    const std::string rows = std::string{char(128), char(64), char(255), 0};
    LoadedImage lin = decode(make_bmp({.width = 1, .height = 1, .pixels = rows}));
    LoadedImage srgb = decode(make_bmp({.width = 1, .height = 1, .pixels = rows}),
                              {.input_encoding = InputEncoding::srgb});
    expect_rgb(lin.image, 0, 0, 1, 64.0f / 255, 128.0f / 255);
    expect_rgb(srgb.image, 0, 0, 1, decode_srgb(64.0f / 255), decode_srgb(128.0f / 255));
}

TEST(Bmp, NetpbmPpmtobmpFilesReadLikeTheSourcePpm) {
    ASSERT_EQ(std::system("command -v ppmtobmp >/dev/null"), 0) << "netpbm is missing: run scripts/deps.sh";
    test::TempDir tmp;
    std::mt19937 rng(11);
    Image img(13, 5);
    for (float& v : img.values()) v = static_cast<float>(rng() % 4) / 3.0f;  // few colours
    write_image(tmp / "src.ppm", img, {.range = Range::ldr, .netpbm = {.binary = true}});
    const Image ppm = read_image(tmp / "src.ppm").image;
    for (int bpp : {24, 8}) {
        SCOPED_TRACE(bpp);
        const auto bmp = tmp / ("x" + std::to_string(bpp) + ".bmp");
        const std::string cmd = "ppmtobmp -bpp " + std::to_string(bpp) + " '" + (tmp / "src.ppm").string() +
                                "' > '" + bmp.string() + "' 2>/dev/null";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        EXPECT_EQ(read_image(bmp).image, ppm);
    }
    // And netpbm reads what we write.
    write_image(tmp / "ours.bmp", ppm);
    const std::string back = "bmptoppm '" + (tmp / "ours.bmp").string() + "' > '" + (tmp / "back.ppm").string() +
                             "' 2>/dev/null";
    ASSERT_EQ(std::system(back.c_str()), 0);
    EXPECT_EQ(read_image(tmp / "back.ppm").image, ppm);
}

TEST(Bmp, BrokenFilesFailWithTheirPlace) { EXPECT_GE(test::expect_broken_files_fail("bmp/"), 10); }

}  // namespace
}  // namespace hdrtone
