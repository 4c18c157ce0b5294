// SPDX-License-Identifier: MIT
// netpbm in full: P1-P6 read, checked against netpbm's own converters (pnmtoplainpnm,
// ppmtopgm, pgmtopbm; Debian package netpbm, installed by scripts/deps.sh), the LDR flag
// (no #MAX and maxval <= 65535) and --input-encoding srgb, and LDR round trips within half a
// code step.

#include <gtest/gtest.h>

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

LoadedImage decode(const std::string& bytes, const ReadOptions& options = {}) {
    return decode_image(span_of(bytes), "test.ppm", options);
}

void run(const std::string& cmd) { ASSERT_EQ(std::system((cmd + " 2>/dev/null").c_str()), 0) << cmd; }

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

TEST(NetpbmFull, EveryVariantAgreesWithNetpbmsOwnConverters) {
    ASSERT_EQ(std::system("command -v pnmtoplainpnm >/dev/null"), 0) << "netpbm is missing: run scripts/deps.sh";
    test::TempDir tmp;
    std::mt19937 rng(5);
    Image img(17, 6);
    for (float& v : img.values()) v = static_cast<float>(rng() % 256) / 255.0f;
    write_image(tmp / "p6.ppm", img, {.range = Range::ldr, .netpbm = {.binary = true}});
    run("pnmtoplainpnm " + q(tmp / "p6.ppm") + " > " + q(tmp / "p3.ppm"));
    run("ppmtopgm " + q(tmp / "p6.ppm") + " > " + q(tmp / "p5.pgm"));
    run("pnmtoplainpnm " + q(tmp / "p5.pgm") + " > " + q(tmp / "p2.pgm"));
    run("pgmtopbm -threshold " + q(tmp / "p5.pgm") + " > " + q(tmp / "p4.pbm"));
    run("pnmtoplainpnm " + q(tmp / "p4.pbm") + " > " + q(tmp / "p1.pbm"));
    run("pamdepth 1000 " + q(tmp / "p6.ppm") + " > " + q(tmp / "p6-16.ppm"));

    const Image p6 = read_image(tmp / "p6.ppm").image;
    EXPECT_EQ(p6, img);  // k / 255 written and read exactly
    EXPECT_EQ(read_image(tmp / "p3.ppm").image, p6);
    const Image p5 = read_image(tmp / "p5.pgm").image;
    EXPECT_EQ(read_image(tmp / "p2.pgm").image, p5);
    const Image p4 = read_image(tmp / "p4.pbm").image;
    EXPECT_EQ(read_image(tmp / "p1.pbm").image, p4);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            auto g = p5.at(x, y);
            EXPECT_EQ(g[0], g[1]);
            EXPECT_EQ(g[1], g[2]);
            // pgmtopbm -threshold: white where the grey is at least half.
            EXPECT_EQ(p4.at(x, y)[0], g[0] >= 0.5f ? 1.0f : 0.0f) << x << ", " << y << " grey " << g[0];
        }
    // 16-bit samples (maxval 1000): within half a step of 1/1000 plus the rescale of pamdepth.
    const Image p16 = read_image(tmp / "p6-16.ppm").image;
    for (std::size_t i = 0; i < p16.values().size(); ++i)
        ASSERT_NEAR(p16.values()[i], p6.values()[i], 0.5 / 1000 + 1e-6) << i;
}

TEST(NetpbmFull, LdrMeansNoMaxCommentAndAtMost65535) {
    EXPECT_TRUE(decode("P3\n1 1\n255\n1 2 3\n").info.ldr);
    EXPECT_TRUE(decode("P6\n1 1\n65535\n" + std::string(6, '\x10')).info.ldr);
    EXPECT_TRUE(decode("P1\n1 1\n1\n").info.ldr);
    EXPECT_FALSE(decode("P3\n#MAX=4\n1 1\n255\n1 2 3\n").info.ldr);
    EXPECT_FALSE(decode("P3\n1 1\n65536\n1 2 3\n").info.ldr);
}

TEST(NetpbmFull, SrgbInputEncodingAppliesOnlyToLdrFiles) {
    const ReadOptions srgb{.input_encoding = InputEncoding::srgb};
    const Image ldr = decode("P3\n1 1\n255\n51 128 255\n", srgb).image;
    EXPECT_FLOAT_EQ(ldr.at(0, 0)[0], decode_srgb(51.0f / 255));
    EXPECT_FLOAT_EQ(ldr.at(0, 0)[1], decode_srgb(128.0f / 255));
    EXPECT_FLOAT_EQ(ldr.at(0, 0)[2], 1.0f);
    // HDR PPM (#MAX): scene values, left alone.
    const Image hdr = decode("P3\n#MAX=2\n1 1\n4\n1 2 4\n", srgb).image;
    EXPECT_FLOAT_EQ(hdr.at(0, 0)[0], 0.5f);
    EXPECT_FLOAT_EQ(hdr.at(0, 0)[2], 2.0f);
}

TEST(NetpbmFull, LdrRoundTripWithinHalfACodeStep) {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Image img(9, 4);
    for (float& v : img.values()) v = unit(rng);
    for (bool binary : {false, true}) {
        auto bytes = encode_image(img, *find_format("ppm"), {.range = Range::ldr, .netpbm = {.binary = binary}});
        const Image back = decode_image(bytes, "rt.ppm").image;
        for (std::size_t i = 0; i < img.values().size(); ++i)
            ASSERT_NEAR(back.values()[i], img.values()[i], 0.5 / 255 + 1e-7) << i;
    }
}

TEST(NetpbmFull, BrokenFilesFailWithTheirPlace) { EXPECT_GE(test::expect_broken_files_fail("ppm/"), 2); }

}  // namespace
}  // namespace hdrtone
