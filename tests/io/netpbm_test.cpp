// SPDX-License-Identifier: MIT
// The assignment's PPM (P3 with #MAX= and large colour resolutions) and the netpbm variants:
// parsing rules, errors with their positions, and round trips on the real images.

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/stats.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::data_file;

LoadedImage decode(const std::string& text, const ReadOptions& options = {}) {
    auto bytes = std::span(reinterpret_cast<const unsigned char*>(text.data()), text.size());
    return decode_image(bytes, "mem.ppm", options);
}

// The error message for decoding `text`, or "" when it decodes.
std::string decode_error(const std::string& text, const ReadOptions& options = {}) {
    try {
        decode(text, options);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(NetpbmRead, AssignmentExampleFeep) {
    const std::string feep =
        "P3\n# feep.ppm\n4 4\n15\n"
        " 0  0  0    0  0  0    0  0  0   15  0 15\n"
        " 0  0  0    0 15  7    0  0  0    0  0  0\n"
        " 0  0  0    0  0  0    0 15  7    0  0  0\n"
        "15  0 15    0  0  0    0  0  0    0  0  0\n";
    Image img = decode(feep).image;
    ASSERT_EQ(img.width(), 4);
    ASSERT_EQ(img.height(), 4);
    EXPECT_FLOAT_EQ(img.at(3, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(img.at(3, 0)[1], 0.0f);
    EXPECT_FLOAT_EQ(img.at(1, 1)[1], 1.0f);
    EXPECT_FLOAT_EQ(img.at(1, 1)[2], 7.0f / 15.0f);
    EXPECT_FLOAT_EQ(img.at(0, 3)[2], 1.0f);
}

TEST(NetpbmRead, MaxCommentScalesValues) {
    // v = s * MAX / c, computed in double.
    Image img = decode("P3\n#MAX=18.35\n2 1\n1000\n1000 500 0  1 2 3\n").image;
    EXPECT_FLOAT_EQ(img.at(0, 0)[0], 18.35f);
    EXPECT_FLOAT_EQ(img.at(0, 0)[1], static_cast<float>(500 * 18.35 / 1000));
    EXPECT_FLOAT_EQ(img.at(1, 0)[2], static_cast<float>(3 * 18.35 / 1000));
    EXPECT_FLOAT_EQ(decode("P3 #MAX=1e4\n1 1 10 10 5 1").image.at(0, 0)[1], 5000.0f);
}

TEST(NetpbmRead, CommentsAnywhereInTheHeaderAndAnyWhitespace) {
    const std::string text =
        "P3#right after the magic\r\n\t# a comment line\n1#after width\n\t#MAX=2\n1 # after height\n"
        "#between\n4\t4 2 0\r\n";
    LoadedImage li = decode(text);
    EXPECT_FLOAT_EQ(li.image.at(0, 0)[0], 2.0f);
    EXPECT_FLOAT_EQ(li.image.at(0, 0)[1], 1.0f);
    EXPECT_FLOAT_EQ(li.image.at(0, 0)[2], 0.0f);
}

TEST(NetpbmRead, HugeColourResolution) {
    const std::uint64_t c = std::numeric_limits<std::int64_t>::max();
    Image img = decode("P3\n1 1\n" + std::to_string(c) + "\n" + std::to_string(c) + " " +
                       std::to_string(c / 2) + " 0\n")
                    .image;
    EXPECT_FLOAT_EQ(img.at(0, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(img.at(0, 0)[1], 0.5f);
    EXPECT_NE(decode_error("P3\n1 1\n9223372036854775808\n0 0 0\n"), "");  // 2^63
}

struct BadCase {
    const char* name;
    std::string text;
    const char* expect;  // a part of the message
};

class NetpbmBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(NetpbmBadInput, IsRejectedWithAPositionAndAReason) {
    const BadCase& c = GetParam();
    std::string message = decode_error(c.text);
    ASSERT_NE(message, "") << c.name << " was accepted";
    EXPECT_NE(message.find("mem.ppm"), std::string::npos) << message;
    EXPECT_NE(message.find("(byte "), std::string::npos) << message;
    EXPECT_NE(message.find(c.expect), std::string::npos) << c.name << ": " << message;
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, NetpbmBadInput,
    ::testing::Values(
        BadCase{"wrong_magic", "P7\n1 1\n1\n0 0 0\n", "not an image in a known format"},
        BadCase{"not_netpbm", "X3\n1 1\n1\n0 0 0\n", "starts with \"X3\\x0a1 1"},
        BadCase{"missing_height", "P3\n1", "expected height, got end of file"},
        BadCase{"non_numeric_width", "P3\n12abc 1\n1\n0 0 0\n", "expected width (a non-negative integer), got \"12abc\""},
        BadCase{"negative_width", "P3\n-1 1\n1\n0 0 0\n", "got \"-1\""},
        BadCase{"zero_height", "P3\n1 0\n1\n", "is empty"},
        BadCase{"width_overflow", "P3\n99999999999999999999999 1\n1\n0 0 0\n", "too large"},
        BadCase{"product_over_limit", "P3\n100000 100000\n1\n0 0 0\n", "more than the limit"},
        BadCase{"claims_more_than_file_holds", "P3\n1000 1000\n255\n0 0 0\n", "too few samples"},
        BadCase{"c_zero", "P3\n1 1\n0\n0 0 0\n", "colour resolution must be at least 1"},
        BadCase{"c_not_a_number", "P3\n1 1\nabc\n0 0 0\n", "expected colour resolution"},
        BadCase{"sample_above_c", "P3\n2 1\n10\n0 0 0 1 11 2\n", "sample 11 for pixel (1, 0) channel G is above the colour resolution 10"},
        BadCase{"sample_overflow", "P3\n1 1\n10\n0 0 99999999999999999999999\n", "is above the colour resolution"},
        BadCase{"sample_12abc", "P3\n1 1\n255\n0 12abc 0\n", "got \"12abc\""},
        BadCase{"negative_sample", "P3\n1 1\n255\n0 -1 0\n", "got \"-1\""},
        BadCase{"comment_in_raster", "P3\n1 1\n255\n0 0 # no\n0\n", "comment inside the raster"},
        BadCase{"comment_after_c", "P3\n1 1\n255#x\n0 0 0\n", "comment after the colour resolution"},
        BadCase{"too_few_samples", "P3\n2 1\n255\n0 0 0 1 1           \n", "too few samples: expected 6, found 5"},
        BadCase{"too_few_bytes", "P3\n2 1\n255\n0 0 0 1 1\n", "too few samples: 2x1 needs 6 samples"},
        BadCase{"too_many_samples", "P3\n1 1\n255\n0 0 0 1\n", "too many samples"},
        BadCase{"max_nan", "P3\n#MAX=nan\n1 1\n1\n0 0 0\n", "finite positive number"},
        BadCase{"max_inf", "P3\n#MAX=inf\n1 1\n1\n0 0 0\n", "finite positive number"},
        BadCase{"max_negative", "P3\n#MAX=-3\n1 1\n1\n0 0 0\n", "finite positive number"},
        BadCase{"max_zero", "P3\n#MAX=0\n1 1\n1\n0 0 0\n", "finite positive number"},
        BadCase{"max_garbage", "P3\n#MAX=18.3x\n1 1\n1\n0 0 0\n", "finite positive number"},
        BadCase{"max_twice", "P3\n#MAX=1\n#MAX=2\n1 1\n1\n0 0 0\n", "a second #MAX"},
        BadCase{"p6_truncated", std::string("P6\n2 2\n255\n\x01\x02\x03", 14), "truncated raster"},
        BadCase{"p6_c_too_large", "P6\n1 1\n65536\n", "too large"},
        BadCase{"p6_16bit_sample_above_c", std::string("P6\n1 1\n1000\n\x03\xe9\0\0\0\0", 18), "above the colour resolution"},
        BadCase{"p1_bad_bit", "P1\n2 1\n0 2\n", "expected a bit 0 or 1"},
        BadCase{"empty", "", "empty"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(NetpbmRead, ErrorsNameTheLine) {
    std::string message = decode_error("P3\n# one\n2 1\n10\n0 0 0\n1 11 2\n");
    EXPECT_NE(message.find("mem.ppm:6 (byte"), std::string::npos) << message;
}

TEST(NetpbmRead, BinaryAndGreyVariants) {
    std::string p6_8 = std::string("P6\n#MAX=4\n2 1\n255\n") + std::string("\xff\x00\x80\x01\x02\x03", 6);
    Image a = decode(p6_8).image;
    EXPECT_FLOAT_EQ(a.at(0, 0)[0], 4.0f);
    EXPECT_FLOAT_EQ(a.at(0, 0)[2], static_cast<float>(128 * 4.0 / 255));
    std::string p6_16 = std::string("P6\n1 1\n1000\n") + std::string("\x03\xe8\x01\xf4\x00\x00", 6);
    Image b = decode(p6_16).image;
    EXPECT_FLOAT_EQ(b.at(0, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(b.at(0, 0)[1], 0.5f);
    Image grey = decode("P2\n2 1\n10\n5 10\n").image;
    EXPECT_FLOAT_EQ(grey.at(0, 0)[0], 0.5f);
    EXPECT_FLOAT_EQ(grey.at(0, 0)[2], 0.5f);
    EXPECT_FLOAT_EQ(grey.at(1, 0)[1], 1.0f);
    Image p5 = decode(std::string("P5\n2 1\n255\n\x00\xff", 13)).image;
    EXPECT_FLOAT_EQ(p5.at(1, 0)[2], 1.0f);
    Image p1 = decode("P1\n3 1\n1 0\n1\n").image;  // 1 is black
    EXPECT_FLOAT_EQ(p1.at(0, 0)[0], 0.0f);
    EXPECT_FLOAT_EQ(p1.at(1, 0)[0], 1.0f);
    Image p4 = decode(std::string("P4\n3 2\n\xa0\x40", 10)).image;  // rows 101, 010
    EXPECT_FLOAT_EQ(p4.at(0, 0)[0], 0.0f);
    EXPECT_FLOAT_EQ(p4.at(1, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(p4.at(1, 1)[0], 0.0f);
}

TEST(NetpbmRead, EveryRealPpmLoads) {
    struct Expect {
        const char* file;
        int width, height;
        double max;
    };
    for (const Expect& e : {Expect{"ppm/mpi_atrium_3.ppm", 1024, 676, 718.03677},
                            Expect{"ppm/kiara_1_dawn_1k.ppm", 1024, 512, 102.5},
                            Expect{"ppm/example_no_tm.ppm", 256, 256, 14454110.493972},
                            Expect{"ppm/output_no_tm.ppm", 512, 512, 3.490534},
                            Expect{"ppm/prueba3.ppm", 256, 256, 16.977684},
                            Expect{"ppm/r16a.ppm", 9, 7, 1.0}}) {
        LoadedImage li = read_image(data_file(e.file));
        EXPECT_EQ(li.image.width(), e.width) << e.file;
        EXPECT_EQ(li.image.height(), e.height) << e.file;
        // The largest value is at most MAX (exactly MAX where a sample equals c).
        EXPECT_LE(max_value(li.image), static_cast<float>(e.max) * (1 + 1e-6f)) << e.file;
        EXPECT_GT(max_value(li.image), 0.0f) << e.file;
    }
    // r16a: standard P3, maxval 3855, comments between tokens; first pixels "0 0 0 3855 2891 2141".
    Image r16 = read_image(data_file("ppm/r16a.ppm")).image;
    EXPECT_FLOAT_EQ(r16.at(1, 0)[0], 1.0f);
    EXPECT_FLOAT_EQ(r16.at(1, 0)[1], static_cast<float>(2891.0 / 3855.0));
    EXPECT_FLOAT_EQ(r16.at(1, 0)[2], static_cast<float>(2141.0 / 3855.0));
}

// Saving as HDR PPM and loading gives back every value within MAX / (2c) plus float rounding.
void expect_round_trip(const Image& original, const WriteOptions& options, std::uint64_t c,
                       const std::string& what) {
    test::TempDir dir;
    auto path = dir / "rt.ppm";
    write_image(path, original, options);
    LoadedImage back = read_image(path);
    ASSERT_EQ(back.image.width(), original.width());
    ASSERT_EQ(back.image.height(), original.height());
    const double m = max_value(original);
    EXPECT_EQ(max_value(back.image), static_cast<float>(m)) << what << ": MAX must read back exactly";
    const double tolerance = m / (2.0 * static_cast<double>(c));
    std::span<const float> a = original.values(), b = back.image.values();
    int reported = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double allowed = tolerance + 2 * std::numeric_limits<float>::epsilon() * std::abs(a[i]);
        if (std::abs(static_cast<double>(b[i]) - a[i]) > allowed && reported++ < 5) {
            const std::size_t pixel = i / 3;
            ADD_FAILURE() << what << ": pixel (" << pixel % original.width() << ", "
                          << pixel / original.width() << ") channel " << "RGB"[i % 3] << " wrote " << a[i]
                          << ", read " << b[i] << ", allowed error " << allowed;
        }
    }
}

TEST(NetpbmWrite, HdrRoundTripOnRealImages) {
    for (const char* file : {"ppm/mpi_atrium_3.ppm", "ppm/kiara_1_dawn_1k.ppm", "ppm/example_no_tm.ppm",
                             "ppm/prueba3.ppm"}) {
        Image img = read_image(data_file(file)).image;
        expect_round_trip(img, {}, std::uint64_t{1} << 30, std::string(file) + " P3 c=2^30");
        expect_round_trip(img, {.netpbm = {.resolution = 1000}}, 1000, std::string(file) + " P3 c=1000");
        expect_round_trip(img, {.netpbm = {.binary = true}}, 65535, std::string(file) + " P6 c=65535");
    }
}

TEST(NetpbmWrite, HdrHeaderHasMaxAndResolution) {
    Image img(2, 1);
    img.at(0, 0)[0] = 18.35f;
    img.at(1, 0)[2] = 0.1f;
    auto bytes = encode_image(img, *find_format("ppm"));
    std::string text(bytes.begin(), bytes.end());
    EXPECT_EQ(text.substr(0, 29), "P3\n#MAX=18.35\n2 1\n1073741824\n") << text;
    // s = round(v * c / m): 18.35 -> c, 0.1 -> round(0.1 * 2^30 / 18.35).
    const long expected = std::lround(static_cast<double>(0.1f) * 1073741824.0 / static_cast<double>(18.35f));
    EXPECT_NE(text.find(" " + std::to_string(expected) + "\n"), std::string::npos) << text;
}

TEST(NetpbmWrite, LdrClampsAndQuantisesTo255) {
    Image img(4, 1);
    float values[12] = {0.0f, 0.5f, 1.0f, 2.0f, -1.0f, 0.25f, NAN, 0.999f, 0.001f, 1.0f / 255, 0.5f / 255, 0.7f};
    std::copy(values, values + 12, img.values().begin());
    WriteReport report;
    auto bytes = encode_image(img, *find_format("ppm"), {.range = Range::ldr}, &report);
    std::string text(bytes.begin(), bytes.end());
    EXPECT_EQ(text, "P3\n4 1\n255\n0 128 255 255 0 64 0 255 0 1 1 179\n");
    // NaN is written as 0 before the writer sees it (one warning for every format), so the
    // writer clips 2.0 and -1.0.
    EXPECT_EQ(report.clipped, 2u);
    ASSERT_EQ(report.warnings.size(), 2u);
    EXPECT_EQ(report.warnings[0], "1 NaN or infinite value was written as 0");
}

TEST(NetpbmWrite, PlainLinesStayShort) {
    Image img = read_image(data_file("ppm/prueba3.ppm")).image;
    auto bytes = encode_image(img, *find_format("ppm"));
    std::size_t line = 0, longest = 0;
    for (unsigned char c : bytes) {
        line = c == '\n' ? 0 : line + 1;
        longest = std::max(longest, line);
    }
    EXPECT_LE(longest, 70u);
}

// The P3 writer's text, built the slow way: s = round(v * c / MAX) (0 for v <= 0, c at MAX),
// formatted by std::to_chars, a row per line, lines wrapped before 70 characters.
std::string reference_p3(const Image& img, std::uint64_t c) {
    float m = max_value(img);
    if (!(m > 0.0f)) m = 1.0f;
    char buf[32];
    std::string text = "P3\n#MAX=" + std::string(buf, std::to_chars(buf, buf + sizeof buf, m).ptr) +
                       "\n" + std::to_string(img.width()) + " " + std::to_string(img.height()) +
                       "\n" + std::to_string(c) + "\n";
    const double to_code = static_cast<double>(c) / static_cast<double>(m);
    for (int y = 0; y < img.height(); ++y) {
        std::string line;
        for (float v : img.row(y)) {
            const double x = static_cast<double>(v) * to_code;
            std::uint64_t s = c;
            if (!(v > 0.0f)) {
                s = 0;
            } else if (x < static_cast<double>(c)) {
                s = static_cast<std::uint64_t>(x + 0.5);
            }
            const std::string token(buf, std::to_chars(buf, buf + sizeof buf, s).ptr);
            if (!line.empty() && line.size() + 1 + token.size() > 70) {
                text += line + "\n";
                line.clear();
            }
            line += (line.empty() ? "" : " ") + token;
        }
        text += line + "\n";
    }
    return text;
}

TEST(NetpbmWrite, PlainTextIsExactlyTheReference) {
    // Several row chunks; values of every magnitude, zeros, negatives and the maximum, so that
    // samples have from 1 to 19 digits and lines wrap at every position.
    Image img(301, 211);
    std::uint64_t state = 1;
    for (float& v : img.values()) {
        state = state * 6364136223846793005u + 1442695040888963407u;
        const int kind = static_cast<int>(state >> 60);
        const float mantissa = static_cast<float>(state >> 40 & 0xffff);
        v = kind == 0 ? 0.0f : kind == 1 ? -1.0f : std::ldexp(mantissa, -4 * kind);
    }
    img.values()[12345] = 1e4f;
    const std::uint64_t largest = std::numeric_limits<std::int64_t>::max();
    for (std::uint64_t c : {std::uint64_t{1}, std::uint64_t{1000}, std::uint64_t{1} << 30,
                            std::uint64_t{1} << 40, largest}) {
        const std::string expect = reference_p3(img, c);
        for (int threads : {1, 4}) {
            set_thread_limit(threads);
            const auto bytes = encode_image(img, *find_format("ppm"), {.netpbm = {.resolution = c}});
            set_thread_limit(0);
            ASSERT_EQ(std::string(bytes.begin(), bytes.end()), expect)
                << "c = " << c << ", " << threads << " threads";
        }
    }
}

TEST(NetpbmWrite, FailedWriteLeavesNoFile) {
    test::TempDir dir;
    Image img(1, 1);
    auto target = dir / "missing-folder" / "out.ppm";
    EXPECT_THROW(write_image(target, img), Error);
    EXPECT_FALSE(std::filesystem::exists(target));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace hdrtone
