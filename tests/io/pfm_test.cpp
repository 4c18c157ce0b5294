// SPDX-License-Identifier: MIT
// PFM: bit-exact round trips, both byte orders, greyscale, bottom-to-top rows, the scale as
// metadata, and broken files. Uses ../shared/data/pfm.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "format_bytes.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::field;
using test::span_of;

void expect_bit_identical(const Image& a, const Image& b) {
    ASSERT_EQ(a.width(), b.width());
    ASSERT_EQ(a.height(), b.height());
    int failures = 0;
    for (int y = 0; y < a.height() && failures < 5; ++y)
        for (int x = 0; x < a.width() && failures < 5; ++x)
            for (int c = 0; c < 3; ++c) {
                const auto wa = std::bit_cast<std::uint32_t>(a.at(x, y)[c]);
                const auto wb = std::bit_cast<std::uint32_t>(b.at(x, y)[c]);
                if (wa != wb) {
                    ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << "RGB"[c] << ": wrote "
                                  << a.at(x, y)[c] << ", read " << b.at(x, y)[c];
                    ++failures;
                }
            }
}

TEST(Pfm, RoundTripIsBitExactIncludingSpecialValues) {
    std::mt19937 rng(7);
    Image img(37, 11);
    for (float& v : img.values()) v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    img.at(0, 0)[0] = -0.0f;
    img.at(1, 0)[0] = -std::numeric_limits<float>::infinity();
    img.at(2, 0)[0] = std::numeric_limits<float>::denorm_min();
    img.at(3, 0)[0] = -123.5f;
    // The format's own writer is bit-exact, NaN payloads and infinities included...
    struct Sink final : ByteSink {
        std::vector<unsigned char> bytes;
        void write(std::span<const unsigned char> b) override { bytes.insert(bytes.end(), b.begin(), b.end()); }
    } sink;
    find_format("pfm")->write(img, {}, sink);
    const std::vector<unsigned char>& bytes = sink.bytes;
    EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 12), "PF\n37 11\n-1\n");
    EXPECT_EQ(bytes.size(), 12 + 37 * 11 * 12u);
    LoadedImage back = decode_image(bytes, "rt.pfm");
    expect_bit_identical(img, back.image);
    // ...and encode_image / write_image, which every tool uses, write NaN and infinities as 0
    // (no NaN or Inf in a file written by hdrtone) and keep every finite value bit-exact.
    WriteReport report;
    Image finite = img;
    for (float& v : finite.values())
        if (!std::isfinite(v)) v = 0.0f;
    expect_bit_identical(finite, decode_image(encode_image(img, *find_format("pfm"), {}, &report), "f.pfm").image);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_EQ(field(back, "byte order"), "little-endian");
    EXPECT_EQ(back.info.pfm_scale, 1.0);
    EXPECT_FALSE(back.info.ldr);
}

// read_image's file path reads the rows through a block of about 1 MiB: images of several
// blocks, a last block that is not full, and rows longer than a block all read back exactly.
TEST(Pfm, FilePathReadsEveryBlockSizeBitExact) {
    test::TempDir dir;
    std::mt19937 rng(11);
    for (const auto& [w, h] : {std::pair{1000, 211}, std::pair{90000, 3}, std::pair{1, 1}, std::pair{29127, 7}}) {
        Image img(w, h);
        for (float& v : img.values()) v = std::bit_cast<float>(static_cast<std::uint32_t>(rng()) & 0x7f7fffffu);
        const auto path = dir.path() / "blocks.pfm";
        write_image(path, img);
        expect_bit_identical(img, read_image(path).image);
    }
}

TEST(Pfm, RowsAreStoredBottomToTopAndTheScaleSignGivesTheByteOrder) {
    // 1x2 RGB big-endian, scale 2.5: the first stored row is the bottom one.
    std::string be = "PF\n1 2\n2.5\n";
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f}) {
        const auto w = std::bit_cast<std::uint32_t>(v);
        for (int k = 3; k >= 0; --k) be += static_cast<char>((w >> (8 * k)) & 0xff);
    }
    LoadedImage img = decode_image(span_of(be), "be.pfm");
    EXPECT_EQ(img.image.at(0, 1)[0], 1.0f);
    EXPECT_EQ(img.image.at(0, 0)[2], 6.0f);
    EXPECT_EQ(img.info.pfm_scale, 2.5);
    EXPECT_EQ(field(img, "byte order"), "big-endian");
    EXPECT_EQ(field(img, "scale"), "2.5 (as written: 2.5)");
}

TEST(Pfm, GreyscaleFillsAllThreeChannels) {
    std::string pf = "Pf\n2 1\n-1.0\n";
    for (float v : {0.5f, -7.0f}) test::put_le32(pf, std::bit_cast<std::uint32_t>(v));
    LoadedImage img = decode_image(span_of(pf), "g.pfm");
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(img.image.at(0, 0)[c], 0.5f);
        EXPECT_EQ(img.image.at(1, 0)[c], -7.0f);
    }
    EXPECT_EQ(field(img, "variant"), "Pf (greyscale)");
}

TEST(Pfm, RealFilesInBothByteOrdersAgree) {
    LoadedImage le = read_image(test::data_file("pfm/reference_le.pfm"));
    LoadedImage be = read_image(test::data_file("pfm/reference_be.pfm"));
    EXPECT_EQ(le.image.width(), 3);
    EXPECT_EQ(le.image.height(), 2);
    expect_bit_identical(le.image, be.image);
    LoadedImage grey = read_image(test::data_file("pfm/rstats-gray.pfm"));
    EXPECT_EQ(grey.image.width(), 420);
    for (int y = 0; y < grey.image.height(); y += 7)
        for (int x = 0; x < grey.image.width(); x += 5) {
            auto p = grey.image.at(x, y);
            ASSERT_EQ(p[0], p[1]);
            ASSERT_EQ(p[1], p[2]);
        }
    LoadedImage rgb = read_image(test::data_file("pfm/rstats.pfm"));
    auto bytes = encode_image(rgb.image, *find_format("pfm"));
    expect_bit_identical(rgb.image, decode_image(bytes, "rt.pfm").image);
}

TEST(Pfm, BrokenFilesFailWithTheirPlace) { EXPECT_GE(test::expect_broken_files_fail("pfm/"), 5); }

}  // namespace
}  // namespace hdrtone
