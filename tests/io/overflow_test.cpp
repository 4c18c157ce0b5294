// SPDX-License-Identifier: MIT
// Values beyond the float range (issue 17): readers that scale integer samples in double (HDR
// PPM by #MAX / c, RGBE by 1 / EXPOSURE) clamp what a float cannot hold to the largest float and
// warn naming the file and the count, instead of loading +infinity, which the operators would
// treat as invalid (0, black) for the brightest pixels. PFM stores floats: an infinity in the
// file is the file's own value and is loaded as it is (tone_map reports it).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "format_bytes.hpp"
#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::span_of;
constexpr float flt_max = std::numeric_limits<float>::max();

int count_of(const Image& img, float value) {
    int n = 0;
    for (float v : img.values()) n += v == value;
    return n;
}

void expect_all_finite(const Image& img) {
    for (std::size_t k = 0; k < img.values().size(); ++k)
        ASSERT_TRUE(std::isfinite(img.values()[k])) << "value " << k << " is " << img.values()[k];
}

TEST(Overflow, HdrPpmWithMaxBeyondFloatClampsAndWarns) {
    // Samples 0, 1, 1000 of c = 1000 times MAX = 1e300: 0, 1e297, 1e300; only zeros fit a float.
    for (const std::string& bytes : {std::string("P3\n#MAX=1e300\n2 1\n1000\n0 0 0 1 1000 1\n"),
                                     std::string("P6\n#MAX=1e300\n2 1\n255\n") + std::string(3, '\0') +
                                         std::string("\x01\xff\x01", 3)}) {
        SCOPED_TRACE(bytes.substr(0, 2));
        const LoadedImage img = decode_image(span_of(bytes), "huge-max.ppm");
        expect_all_finite(img.image);
        EXPECT_EQ(count_of(img.image, 0.0f), 3);
        EXPECT_EQ(count_of(img.image, flt_max), 3);
        ASSERT_EQ(img.warnings.size(), 1u);
        EXPECT_EQ(img.warnings[0], "huge-max.ppm: 3 values were beyond the largest float (3.4e38) and clamped to it "
                                   "(#MAX=1e300)");
    }
    // MAX just below the largest float: every value fits, no warning.
    const std::string fits = "P3\n#MAX=3.4e38\n1 1\n1\n1 1 0\n";
    const LoadedImage ok = decode_image(span_of(fits), "fits.ppm");
    EXPECT_TRUE(ok.warnings.empty());
    EXPECT_FLOAT_EQ(ok.image.values()[0], 3.4e38f);
    EXPECT_EQ(ok.image.values()[2], 0.0f);
}

TEST(Overflow, BigPlainHdrPpmFilePathClampsToo) {
    // Above 8 MiB a plain P3 file is read by the file path (netpbm_read.cpp), not from memory.
    test::TempDir dir;
    const auto path = dir / "big-huge-max.ppm";
    const int width = 1500, height = 1000;
    std::string text = "P3\n#MAX=1e300\n" + std::to_string(width) + " " + std::to_string(height) + "\n9\n";
    text.reserve(text.size() + 6 * std::size_t{width} * height + 8);
    for (int k = 0; k < width * height; ++k) text += k == 0 ? "0 0 0\n" : "9 0 1\n";
    ASSERT_GT(text.size(), std::size_t{8} << 20);
    test::write_bytes(path, text);
    const LoadedImage img = read_image(path);
    expect_all_finite(img.image);
    const int overflowed = 2 * (width * height - 1);
    EXPECT_EQ(count_of(img.image, flt_max), overflowed);
    ASSERT_EQ(img.warnings.size(), 1u);
    EXPECT_EQ(img.warnings[0], path.string() + ": " + std::to_string(overflowed) +
                                   " values were beyond the largest float (3.4e38) and clamped to it (#MAX=1e300)");
}

TEST(Overflow, RgbeWithTinyExposureClampsAndWarns) {
    // (128, 128, 128, 136) decodes to 128.5 per channel; divided by EXPOSURE=1e-45: 1.3e47.
    std::string bytes = test::rgbe_header("FORMAT=32-bit_rle_rgbe\nEXPOSURE=1e-45\n", "-Y 1 +X 3");
    bytes += std::string("\x80\x80\x80\x88", 4) + std::string(4, '\0') + std::string("\x02\x02\x02\x80", 4);
    const LoadedImage img = decode_image(span_of(bytes), "tiny-exposure.hdr");
    expect_all_finite(img.image);
    // (2, 2, 2, 128): 2.5 / 256 / 1e-45 ~ 9.8e42, beyond the float range too.
    EXPECT_EQ(count_of(img.image, flt_max), 6);
    EXPECT_EQ(count_of(img.image, 0.0f), 3);  // black stays black, not 0 * inf = NaN
    ASSERT_EQ(img.warnings.size(), 1u);
    EXPECT_NE(img.warnings[0].find("tiny-exposure.hdr: "), std::string::npos) << img.warnings[0];
    EXPECT_NE(img.warnings[0].find(" values were beyond the largest float"), std::string::npos) << img.warnings[0];
    EXPECT_NE(img.warnings[0].find("EXPOSURE=1e-45"), std::string::npos) << img.warnings[0];
}

TEST(Overflow, RgbeExposureProductUnderflowGivesNoNaN) {
    // 1e-200 * 1e-200 underflows double to 0: 1 / 0 would make every black pixel 0 * inf = NaN.
    std::string bytes =
        test::rgbe_header("FORMAT=32-bit_rle_rgbe\nEXPOSURE=1e-200\nEXPOSURE=1e-200\n", "-Y 1 +X 2");
    bytes += std::string(4, '\0') + std::string("\x80\x80\x80\x81", 4);
    const LoadedImage img = decode_image(span_of(bytes), "underflow.hdr");
    expect_all_finite(img.image);
    EXPECT_EQ(count_of(img.image, 0.0f), 3);
    EXPECT_EQ(count_of(img.image, flt_max), 3);
    ASSERT_EQ(img.warnings.size(), 1u);
}

TEST(Overflow, RgbeWithinRangeHasNoWarning) {
    std::string bytes = test::rgbe_header("FORMAT=32-bit_rle_rgbe\nEXPOSURE=0.5\n", "-Y 1 +X 1");
    bytes += std::string("\x80\x80\x80\xff", 4);  // 128.5 / 256 * 2^127 = 8.5e37, / 0.5 = 1.7e38
    const LoadedImage img = decode_image(span_of(bytes), "bright.hdr");
    EXPECT_TRUE(img.warnings.empty()) << img.warnings[0];
    EXPECT_FLOAT_EQ(img.image.values()[0], static_cast<float>(128.5 / 256 * std::ldexp(1.0, 127) / 0.5));
}

TEST(Overflow, PfmInfinityIsTheFilesOwnValue) {
    Image in(2, 1);
    in.values()[0] = std::numeric_limits<float>::infinity();
    in.values()[3] = flt_max;
    std::string bytes = "PF\n2 1\n-1\n";
    bytes.append(reinterpret_cast<const char*>(in.values().data()), in.values().size() * sizeof(float));
    const LoadedImage img = decode_image(span_of(bytes), "inf.pfm");
    EXPECT_TRUE(std::isinf(img.image.values()[0]));
    EXPECT_EQ(img.image.values()[3], flt_max);
    EXPECT_TRUE(img.warnings.empty());
}

}  // namespace
}  // namespace hdrtone
