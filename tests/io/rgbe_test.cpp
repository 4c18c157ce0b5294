// SPDX-License-Identifier: MIT
// Radiance RGBE: round trips within RGBE's precision, header variables, the eight
// orientations, the three scanline encodings, and broken files. Uses ../shared/data/hdr.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "format_bytes.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::field;
using test::span_of;

using test::rgbe_header;
using test::rle_scanline;

LoadedImage decode(const std::string& bytes, const ReadOptions& options = {}) {
    return decode_image(span_of(bytes), "test.hdr", options);
}

// Values over many decades, zeros, and pixels with one dominant channel.
Image random_hdr(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> exponent(-20.0f, 20.0f), unit(0.0f, 1.0f);
    Image img(w, h);
    for (float& v : img.values()) v = unit(rng) < 0.05f ? 0.0f : std::exp2(exponent(rng)) * unit(rng);
    return img;
}

// RGBE keeps 8 mantissa bits shared by the pixel: with truncation on write and the +0.5 of the
// decoder each channel is within half a mantissa step, at most max(r, g, b) / 256.
void expect_within_rgbe_precision(const Image& written, const Image& read) {
    ASSERT_EQ(written.width(), read.width());
    ASSERT_EQ(written.height(), read.height());
    int failures = 0;
    for (int y = 0; y < written.height() && failures < 5; ++y) {
        for (int x = 0; x < written.width() && failures < 5; ++x) {
            auto a = written.at(x, y);
            auto b = read.at(x, y);
            const double m = std::max({a[0], a[1], a[2]});
            for (int c = 0; c < 3; ++c) {
                const double tolerance = m / 256.0 * 1.0001;
                if (std::fabs(double(b[c]) - a[c]) > tolerance) {
                    ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << "RGB"[c] << ": wrote "
                                  << a[c] << ", read " << b[c] << ", tolerance " << tolerance;
                    ++failures;
                }
            }
        }
    }
}

TEST(Rgbe, RoundTripWithinPrecisionForRleAndFlatWidths) {
    // 5 and 40000 are outside [8, 32767], written flat; 8, 64 and 1000 are RLE.
    for (int w : {1, 5, 8, 64, 1000, 40000}) {
        SCOPED_TRACE("width " + std::to_string(w));
        const int h = w > 1000 ? 2 : 7;
        Image img = random_hdr(w, h, static_cast<unsigned>(w));
        WriteReport report;
        auto bytes = encode_image(img, *find_format("rgbe"), {}, &report);
        EXPECT_EQ(report.clipped, 0u);
        LoadedImage back = decode_image(bytes, "rt.hdr");
        EXPECT_EQ(back.info.format, "rgbe");
        const bool rle = w >= 8 && w <= 32767;
        EXPECT_EQ(field(back, "scanline encoding"),
                  std::string(rle ? "new-style RLE" : "flat") + " (" + std::to_string(h) + " scanlines)");
        expect_within_rgbe_precision(img, back.image);
    }
}

TEST(Rgbe, RunsCompressConstantRows) {
    Image img(1000, 4);
    for (float& v : img.values()) v = 0.25f;
    auto bytes = encode_image(img, *find_format("rgbe"));
    // 4 channels of 1000 equal bytes: 8 runs of 2 bytes each, plus 4 bytes per scanline.
    EXPECT_LT(bytes.size(), 100u + 4 * (4 + 4 * 8 * 2));
    LoadedImage back = decode_image(bytes, "c.hdr");
    // 0.25 = 0.5 * 2^-1 is stored as mantissa 128, exponent 127: (128 + 0.5) / 256 * 2^-1.
    for (float v : back.image.values()) ASSERT_EQ(v, 128.5f / 512);
}

TEST(Rgbe, DecodesAsRadianceDoes) {
    // (m + 0.5) / 256 * 2^(e - 128); e = 0 is black whatever the mantissas.
    const std::string bytes = rgbe_header("", "-Y 1 +X 3") +
                              std::string{char(128), 64, 0, char(129), 0, 0, 0, 0, 10, 20, 30, 0};
    LoadedImage img = decode(bytes);
    auto p = img.image.at(0, 0);
    EXPECT_EQ(p[0], 128.5f / 256 * 2);
    EXPECT_EQ(p[1], 64.5f / 256 * 2);
    EXPECT_EQ(p[2], 0.5f / 256 * 2);
    for (int x = 1; x < 3; ++x)
        for (float v : img.image.at(x, 0)) EXPECT_EQ(v, 0.0f);
    EXPECT_EQ(field(img, "scanline encoding"), "flat (1 scanlines)");
}

TEST(Rgbe, EveryMantissaAndExponentDecodesExactly) {
    // Row e, column x: mantissas x, x + 1 and x + 7 (mod 256; never 2, 2 first nor 1, 1, 1:
    // flat scanlines), exponent e; against (m + 0.5) 2^(e - 136) in double, rounded to float.
    std::string bytes = rgbe_header("", "-Y 256 +X 256");
    for (int e = 0; e < 256; ++e)
        for (int x = 0; x < 256; ++x)
            bytes += std::string{char(x), char((x + 1) & 255), char((x + 7) & 255), char(e)};
    LoadedImage img = decode(bytes);
    for (int e = 0; e < 256; ++e)
        for (int x = 0; x < 256; ++x) {
            const int m[3] = {x, (x + 1) & 255, (x + 7) & 255};
            for (int c = 0; c < 3; ++c) {
                const float want = e == 0 ? 0.0f : static_cast<float>((m[c] + 0.5) * std::ldexp(1.0, e - 136));
                ASSERT_EQ(img.image.at(x, e)[c], want) << "m " << m[c] << " e " << e;
            }
        }
}

TEST(Rgbe, ExposureAndColorcorrAreDividedOut) {
    const std::string px{char(128), char(128), char(128), char(129)};  // 1.00390625 each
    const std::string bytes =
        rgbe_header("EXPOSURE=0.5\nEXPOSURE= 0.5\nCOLORCORR=1 2 4\n", "-Y 1 +X 1") + px;
    LoadedImage img = decode(bytes);
    const float v = 128.5f / 128;
    auto p = img.image.at(0, 0);
    EXPECT_FLOAT_EQ(p[0], v / 0.25f);
    EXPECT_FLOAT_EQ(p[1], v / 0.5f);
    EXPECT_FLOAT_EQ(p[2], v / 1.0f);
    EXPECT_EQ(field(img, "EXPOSURE"), "0.25 (divided out)");
    EXPECT_TRUE(img.warnings.empty());
}

TEST(Rgbe, UnusableExposureIsIgnoredWithAWarningZeroPrimariesSilently) {
    const std::string px{char(128), char(128), char(128), char(129)};
    for (std::string bad : {"0", "-2", "abc", "1.5x"}) {
        SCOPED_TRACE(bad);
        LoadedImage img = decode(rgbe_header("EXPOSURE=" + bad + "\nPRIMARIES=0 0 0 0 0 0 0 0\n",
                                             "-Y 1 +X 1") + px);
        EXPECT_FLOAT_EQ(img.image.at(0, 0)[0], 128.5f / 128);
        ASSERT_EQ(img.warnings.size(), 1u);  // all-zero PRIMARIES (Poly Haven) mean "unspecified"
        EXPECT_NE(img.warnings[0].find("EXPOSURE=" + bad), std::string::npos) << img.warnings[0];
        EXPECT_NE(field(img, "PRIMARIES").find("unspecified"), std::string::npos) << field(img, "PRIMARIES");
        EXPECT_EQ(field(img, "EXPOSURE"), "absent (1)");
    }
}

TEST(Rgbe, XyzeIsConvertedToRgb) {
    // Mostly Y: the rows of the XYZ -> linear Rec. 709 (D65) matrix.
    const std::string px{0, char(128), 0, char(129)};
    LoadedImage img = decode(rgbe_header("FORMAT=32-bit_rle_xyze\n", "-Y 1 +X 1") + px);
    const float y = 128.5f / 128, x = 0.5f / 128;
    auto p = img.image.at(0, 0);
    EXPECT_NEAR(p[0], 3.2404542 * x - 1.5371385 * y - 0.4985314 * x, 1e-6);
    EXPECT_NEAR(p[1], -0.9692660 * x + 1.8760108 * y + 0.0415560 * x, 1e-6);
    EXPECT_NEAR(p[2], 0.0556434 * x - 0.2040259 * y + 1.0572252 * x, 1e-6);
    EXPECT_EQ(field(img, "FORMAT"), "32-bit_rle_xyze");
}

TEST(Rgbe, AllEightOrientations) {
    // A 3 wide, 2 high image whose pixel (x, y) has red mantissa 10 * y + x + 1.
    auto code = [](int x, int y) { return static_cast<char>(10 * y + x + 1); };
    struct Case {
        const char* resolution;
        bool y_major, x_decreasing, y_decreasing;
    };
    for (Case c : {Case{"-Y 2 +X 3", true, false, true}, Case{"-Y 2 -X 3", true, true, true},
                   Case{"+Y 2 +X 3", true, false, false}, Case{"+Y 2 -X 3", true, true, false},
                   Case{"+X 3 -Y 2", false, false, true}, Case{"+X 3 +Y 2", false, false, false},
                   Case{"-X 3 -Y 2", false, true, true}, Case{"-X 3 +Y 2", false, true, false}}) {
        SCOPED_TRACE(c.resolution);
        std::string data;
        const int count = c.y_major ? 2 : 3, length = c.y_major ? 3 : 2;
        for (int s = 0; s < count; ++s) {
            for (int i = 0; i < length; ++i) {
                int x = c.y_major ? i : s, y = c.y_major ? s : i;
                if (c.x_decreasing) x = 2 - x;
                if (!c.y_decreasing) y = 1 - y;
                data += std::string{code(x, y), 0, 0, char(136)};
            }
        }
        LoadedImage img = decode(rgbe_header("", c.resolution) + data);
        ASSERT_EQ(img.image.width(), 3);
        ASSERT_EQ(img.image.height(), 2);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) EXPECT_EQ(img.image.at(x, y)[0], code(x, y) + 0.5f) << x << "," << y;
        EXPECT_NE(field(img, "orientation").find(c.resolution), std::string::npos);
    }
}

TEST(Rgbe, OldStyleRunsRepeatThePreviousPixelWithGrowingShift) {
    // 300 pixels: one literal, a repeat of 43 (shift 0) and then 1 << 8 = 256 (shift 8).
    std::string data{char(200), 0, 0, char(130), 1, 1, 1, 43, 1, 1, 1, 1};
    LoadedImage img = decode(rgbe_header("", "-Y 1 +X 300") + data);
    for (int x = 0; x < 300; ++x) ASSERT_EQ(img.image.at(x, 0)[0], 200.5f / 64) << x;
    EXPECT_EQ(field(img, "scanline encoding"), "old-style RLE (1 scanlines)");
}

TEST(Rgbe, NewStyleRunsAndLiterals) {
    // 10 pixels; red: run of 6 of 50, literal 4; green: literal 10; blue: run 10; e: run 10.
    std::string data{2, 2, 0, 10, char(128 + 6), 50, 4, 1, 2, 3, 4, 10};
    for (int i = 0; i < 10; ++i) data += static_cast<char>(100 + i);
    data += std::string{char(128 + 10), 7, char(128 + 10), char(136)};
    LoadedImage img = decode(rgbe_header("", "-Y 1 +X 10") + data);
    for (int x = 0; x < 10; ++x) {
        auto p = img.image.at(x, 0);
        EXPECT_EQ(p[0], (x < 6 ? 50 : x - 5) + 0.5f);
        EXPECT_EQ(p[1], 100 + x + 0.5f);
        EXPECT_EQ(p[2], 7.5f);
    }
}

TEST(Rgbe, NegativeAndNonFiniteValuesAreReported) {
    Image img(2, 1);
    img.at(0, 0)[0] = -1.0f;
    img.at(1, 0)[1] = std::nanf("");
    WriteReport report;
    auto bytes = encode_image(img, *find_format("rgbe"), {}, &report);
    // NaN is written as 0 before the writer sees it (one warning for every format); the
    // writer reports the negative value.
    EXPECT_EQ(report.clipped, 1u);
    ASSERT_EQ(report.warnings.size(), 2u);
    EXPECT_EQ(report.warnings[0], "1 NaN or infinite value was written as 0");
    LoadedImage back = decode_image(bytes, "n.hdr");
    for (float v : back.image.values()) EXPECT_EQ(v, 0.0f);
}

TEST(Rgbe, SniffsOnlyTheRadianceMagic) {
    EXPECT_EQ(decode(std::string("#?RGBE\n\n-Y 1 +X 1\n") + std::string{9, 1, 1, char(128)}).info.format,
              "rgbe");
    EXPECT_THROW(decode("#?FOO\n\n-Y 1 +X 1\n\1\1\1\1"), Error);
}

TEST(Rgbe, AtriumExposureIsDividedOut) {
    LoadedImage img = read_image(test::data_file("hdr/mpi_atrium_3.hdr"));
    EXPECT_EQ(img.image.width(), 1024);
    EXPECT_EQ(img.image.height(), 676);
    EXPECT_EQ(field(img, "EXPOSURE"), "0.2548616 (divided out)");
    // The course's PPM of the same picture (radiance, #MAX=718.04, decoded without the +0.5)
    // agrees within half an RGBE step.
    LoadedImage ppm = read_image(test::data_file("ppm/mpi_atrium_3.ppm"));
    double worst = 0;
    for (int y = 0; y < 676; ++y) {
        for (int x = 0; x < 1024; ++x) {
            auto a = img.image.at(x, y);
            auto b = ppm.image.at(x, y);
            const double m = std::max({a[0], a[1], a[2]});
            for (int c = 0; c < 3; ++c) {
                // PPM quantisation step: 718.04 / 2^30.
                if (m > 0) worst = std::max(worst, (std::fabs(double(a[c]) - b[c]) - 718.04 / (1 << 30)) / m);
            }
        }
    }
    EXPECT_LE(worst, 1.0 / 256 * 1.0001);
}

TEST(Rgbe, EveryRealFileDecodesAndRoundTrips) {
    for (const auto& entry : std::filesystem::directory_iterator(test::data_dir() / "hdr")) {
        SCOPED_TRACE(entry.path().string());
        LoadedImage img = read_image(entry.path());
        auto bytes = encode_image(img.image, *find_format("rgbe"));
        LoadedImage back = decode_image(bytes, "rt.hdr");
        // Decoded values are (m + 0.5) steps; re-encoding them is exact unless EXPOSURE moved
        // them off the grid, where it is within precision.
        expect_within_rgbe_precision(img.image, back.image);
    }
}

TEST(Rgbe, BrokenFilesFailWithTheirPlace) { EXPECT_GE(test::expect_broken_files_fail("rgbe/"), 10); }

}  // namespace
}  // namespace hdrtone
