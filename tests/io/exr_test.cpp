// SPDX-License-Identifier: MIT
// OpenEXR: half conversion over all 65536 values, writer/reader round trips in every writable
// compression and type, header errors at the right byte, the files of ../shared/data/exr.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "exr_support.hpp"
#include "hdrtone/error.hpp"
#include "hdrtone/parallel.hpp"
#include "io/half.hpp"

namespace hdrtone {
namespace {

using test::exr_bytes;

// The value of a half by the definition (sign, 5-bit exponent with bias 15, 10-bit fraction).
double half_value(std::uint16_t h) {
    const int sign = h >> 15 ? -1 : 1, e = (h >> 10) & 31, m = h & 1023;
    if (e == 0) return sign * std::ldexp(m, -24);
    if (e == 31) return m ? std::numeric_limits<double>::quiet_NaN() : sign * std::numeric_limits<double>::infinity();
    return sign * std::ldexp(1024 + m, e - 25);
}

TEST(Half, ToFloatIsExactForAllValues) {
    for (std::uint32_t h = 0; h < 65536; ++h) {
        const float f = io::half_to_float(static_cast<std::uint16_t>(h));
        const double want = half_value(static_cast<std::uint16_t>(h));
        if (std::isnan(want)) {
            ASSERT_TRUE(std::isnan(f)) << h;
            ASSERT_EQ((std::bit_cast<std::uint32_t>(f) >> 13) & 0x3ff, h & 0x3ff) << "NaN payload of " << h;
        } else {
            ASSERT_EQ(static_cast<double>(f), want) << h;
            ASSERT_EQ(std::signbit(f), (h & 0x8000) != 0) << h;
        }
        ASSERT_EQ(std::bit_cast<std::uint32_t>(io::half_table()[h]), std::bit_cast<std::uint32_t>(f)) << h;
        // Every half survives float and back, NaNs with their payload.
        ASSERT_EQ(io::float_to_half(f), h) << h;
    }
}

TEST(Half, FromFloatRoundsToNearestEven) {
    // Between each pair of neighbouring finite halves of the same sign: just below the midpoint
    // goes down, just above goes up, the midpoint itself to the even one.
    for (std::uint32_t h = 0; h < 0x7bff; ++h) {
        for (std::uint32_t sign : {0u, 0x8000u}) {
            const auto lo = static_cast<std::uint16_t>(h | sign), hi = static_cast<std::uint16_t>((h + 1) | sign);
            const double a = half_value(lo), b = half_value(hi);
            const auto mid = static_cast<float>((a + b) / 2);  // exact in float
            ASSERT_EQ(static_cast<double>(mid), (a + b) / 2);
            const std::uint16_t even = (h & 1) ? hi : lo;
            ASSERT_EQ(io::float_to_half(mid), even) << "midpoint of " << lo << " and " << hi;
            ASSERT_EQ(io::float_to_half(std::nextafter(mid, 0.0f)), std::fabs(a) < std::fabs(b) ? lo : hi);
            ASSERT_EQ(io::float_to_half(std::nextafter(mid, sign ? -1e9f : 1e9f)), std::fabs(a) < std::fabs(b) ? hi : lo);
        }
    }
    EXPECT_EQ(io::float_to_half(65504.0f), 0x7bff);
    EXPECT_EQ(io::float_to_half(65519.99f), 0x7bff);
    EXPECT_EQ(io::float_to_half(65520.0f), 0x7c00);  // the midpoint to "65536" rounds to even: infinity
    EXPECT_EQ(io::float_to_half(-1e10f), 0xfc00);
    EXPECT_EQ(io::float_to_half(std::ldexp(1.0f, -25)), 0x0000);  // halfway to the smallest subnormal: even (0)
    EXPECT_EQ(io::float_to_half(std::nextafter(std::ldexp(1.0f, -25), 1.0f)), 0x0001);
    EXPECT_EQ(io::float_to_half(-0.0f), 0x8000);
    EXPECT_EQ(io::float_to_half(1e-30f), 0x0000);
    EXPECT_EQ(io::float_to_half(std::numeric_limits<float>::infinity()), 0x7c00);
    const std::uint16_t nan = io::float_to_half(std::bit_cast<float>(0x7f800001u));  // payload below half's bits
    EXPECT_EQ(nan & 0x7c00, 0x7c00);
    EXPECT_NE(nan & 0x3ff, 0);
}

Image test_image(int w, int h, unsigned seed) {
    Image img(w, h);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                float v = 0.5f + 0.4f * std::sin(0.1f * x + c) + 0.2f * std::cos(0.07f * y);  // smooth
                if ((x + 3 * y + c) % 17 == 0) v = std::ldexp(u(rng), static_cast<int>(rng() % 40) - 20);
                img.at(x, y)[c] = v;
            }
    img.at(0, 0)[0] = std::numeric_limits<float>::infinity();
    if (w >= 3) {
        img.at(1, 0)[1] = -0.0f;
        img.at(2, 0)[2] = 1e6f;  // HALF: infinity
    }
    return img;
}

struct RoundTripCase {
    ExrWriteOptions::Compression compression;
    ExrWriteOptions::PixelType type;
    const char* name;
};

class RoundTrip : public testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTrip, ReadsBackWhatWasWritten) {
    const auto& p = GetParam();
    for (auto [w, h] : {std::pair{1, 1}, std::pair{37, 41}, std::pair{300, 70}}) {
        const Image img = test_image(w, h, static_cast<unsigned>(w * h));
        const auto bytes = exr_bytes(img, {.compression = p.compression, .type = p.type});
        const LoadedImage back = io::read_exr(bytes, "mem.exr", {});
        ASSERT_EQ(back.image.width(), w);
        ASSERT_EQ(back.image.height(), h);
        Image want = img;
        // HALF: rounded to nearest even, and magnitudes beyond the half range saturated to
        // +-65504 (never infinity: no infinity reaches a file).
        if (p.type == ExrWriteOptions::PixelType::half)
            for (float& v : want.values())
                v = io::half_to_float(io::float_to_half(std::fabs(v) > 65504.0f ? std::copysign(65504.0f, v) : v));
        test::expect_images_match(back.image, want, 0, std::string(p.name) + " " + std::to_string(w) + "x" + std::to_string(h));
    }
}

TEST_P(RoundTrip, SmoothImagesCompress) {
    const auto& p = GetParam();
    Image img(256, 64);
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 256; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = x < 128 ? 0.0f : 0.25f * c + 0.01f * static_cast<float>(x / 16);
    const auto bytes = exr_bytes(img, {.compression = p.compression, .type = p.type});
    const std::size_t raw = 256 * 64 * 3 * (p.type == ExrWriteOptions::PixelType::half ? 2 : 4);
    // RLE sees FLOAT's four bytes interleaved two by two: only the zero half makes runs.
    const bool rle_float = p.compression == ExrWriteOptions::Compression::rle && p.type == ExrWriteOptions::PixelType::float32;
    if (p.compression == ExrWriteOptions::Compression::none) {
        EXPECT_GT(bytes.size(), raw) << "NONE stores every sample";  // plus header and offsets
        EXPECT_LT(bytes.size(), raw + 16 * 64 + 512);  // 64 one-line blocks: offset + chunk header each
    } else {
        EXPECT_LT(bytes.size(), rle_float ? raw * 6 / 10 : raw / 4) << p.name;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Exr, RoundTrip,
    testing::Values(RoundTripCase{ExrWriteOptions::Compression::none, ExrWriteOptions::PixelType::half, "none_half"},
                    RoundTripCase{ExrWriteOptions::Compression::none, ExrWriteOptions::PixelType::float32, "none_float"},
                    RoundTripCase{ExrWriteOptions::Compression::rle, ExrWriteOptions::PixelType::half, "rle_half"},
                    RoundTripCase{ExrWriteOptions::Compression::rle, ExrWriteOptions::PixelType::float32, "rle_float"},
                    RoundTripCase{ExrWriteOptions::Compression::zips, ExrWriteOptions::PixelType::half, "zips_half"},
                    RoundTripCase{ExrWriteOptions::Compression::zips, ExrWriteOptions::PixelType::float32, "zips_float"},
                    RoundTripCase{ExrWriteOptions::Compression::zip, ExrWriteOptions::PixelType::half, "zip_half"},
                    RoundTripCase{ExrWriteOptions::Compression::zip, ExrWriteOptions::PixelType::float32, "zip_float"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ExrRead, IsIdenticalAtEveryThreadCount) {
    const Image img = test_image(200, 300, 7);
    const auto bytes = exr_bytes(img, {});
    set_thread_limit(1);
    const Image one = io::read_exr(bytes, "mem.exr", {}).image;
    set_thread_limit(4);
    const Image four = io::read_exr(bytes, "mem.exr", {}).image;
    set_thread_limit(0);
    test::expect_images_match(four, one, 0, "1 vs 4 threads");
}

TEST(ExrWrite, SameBytesAtEveryThreadCount) {
    const Image img = test_image(150, 260, 9);
    for (auto c : {ExrWriteOptions::Compression::rle, ExrWriteOptions::Compression::zip}) {
        set_thread_limit(1);
        const auto one = exr_bytes(img, {.compression = c});
        set_thread_limit(3);
        const auto three = exr_bytes(img, {.compression = c});
        set_thread_limit(0);
        EXPECT_EQ(one, three);
    }
}

TEST(ExrRead, ReportsTheLowestBrokenBlockAtEveryThreadCount) {
    const Image img = test_image(64, 200, 3);
    auto bytes = exr_bytes(img, {.compression = ExrWriteOptions::Compression::zip});
    // Break the zlib header of blocks 3 and 9: the message must name block 3 every time.
    const std::size_t header_end = [&] {
        // The first offset-table entry points at chunk 0; the table is right before it.
        for (std::size_t i = 0; i + 8 < bytes.size(); ++i) {
            std::uint64_t v = 0;
            std::memcpy(&v, bytes.data() + i, 8);
            if (v == i + 8 * 13 && i > 100) return i;  // 200 lines / 16 = 13 blocks
        }
        return std::size_t{0};
    }();
    ASSERT_GT(header_end, 0u);
    std::string first;
    for (int b : {3, 9}) {
        std::uint64_t at = 0;
        std::memcpy(&at, bytes.data() + header_end + 8 * b, 8);
        bytes[at + 8] ^= 0xff;  // the zlib CMF byte
    }
    for (int threads : {1, 2, 5}) {
        set_thread_limit(threads);
        try {
            io::read_exr(bytes, "broken.exr", {});
            ADD_FAILURE() << "no error";
        } catch (const Error& e) {
            if (first.empty()) first = e.what();
            EXPECT_EQ(first, e.what());
            EXPECT_NE(std::string(e.what()).find("block 3"), std::string::npos) << e.what();
        }
    }
    set_thread_limit(0);
}

// The header, then edits of it that each must give an Error at a byte with a message.
std::vector<unsigned char> small_file() { return exr_bytes(test_image(5, 4, 1), {.compression = ExrWriteOptions::Compression::none}); }

std::size_t find(const std::vector<unsigned char>& b, const std::string& s) {
    const std::string text(b.begin(), b.end());
    return text.find(s);
}

void expect_error(const std::vector<unsigned char>& bytes, const std::string& part_of_message) {
    try {
        io::read_exr(bytes, "bad.exr", {});
        ADD_FAILURE() << "no error, expected one containing \"" << part_of_message << "\"";
    } catch (const Error& e) {
        EXPECT_EQ(e.path(), "bad.exr");
        EXPECT_TRUE(e.has_position());
        EXPECT_NE(std::string(e.what()).find(part_of_message), std::string::npos) << e.what();
    }
}

TEST(ExrHeader, Errors) {
    auto b = small_file();
    {
        auto c = b;
        c[0] = 0x77;
        expect_error(c, "magic number");
    }
    {
        auto c = b;
        c[4] = 3;
        expect_error(c, "version 3");
    }
    {
        auto c = b;
        c[5] |= 0x08;  // deep flag
        expect_error(c, "deep data");
    }
    for (auto [cut, message] : {std::pair{std::size_t{6}, "version field"}, std::pair{std::size_t{30}, "2 are left in the file"},
                                std::pair{find(b, "dataWindow") + 4, "end of file"}, std::pair{b.size() - 3, "claims"}}) {
        expect_error(std::vector<unsigned char>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(cut)), message);
    }
    {
        auto c = b;
        c[find(c, "compression\0compression") + 24 + 4] = 8;  // DWAA
        expect_error(c, "DWAA is not supported");
    }
    {
        auto c = b;
        const std::size_t at = find(c, "chlist") + 7 + 4;  // first channel "B"
        c[at + 2 + 8] = 0;                                   // its x sampling 0
        expect_error(c, "sampling 0 x 1");
    }
    {
        auto c = b;
        const std::size_t at = find(c, "chlist") + 7 + 4;
        c[at + 2] = 7;  // pixel type 7
        expect_error(c, "pixel type 7");
    }
    {
        auto c = b;
        const std::size_t at = find(c, "dataWindow") + 11 + 6 + 4;
        c[at + 8] = 0xff, c[at + 9] = 0xff, c[at + 10] = 0xff, c[at + 11] = 0xff;  // x_max = -1
        expect_error(c, "is empty");
    }
    {
        auto c = b;
        const std::size_t at = find(c, "dataWindow") + 11 + 6;
        c[at] = 200;  // size of the box
        expect_error(c, "must have 16 bytes");
    }
    {
        auto c = b;
        const std::size_t at = find(c, "channels");
        c[at] = 'x';  // the channel list is renamed: no channels attribute
        expect_error(c, "no channels attribute");
    }
}

TEST(ExrRead, RefusesHugeImagesBeforeAllocating) {
    auto b = small_file();
    const std::size_t at = find(b, "dataWindow") + 11 + 6 + 4;
    for (int i = 8; i < 16; ++i) b[at + i] = i % 4 == 3 ? 0x3f : 0xff;  // 2^30 x 2^30
    expect_error(b, "more than the limit");
}

TEST(ExrRead, ShowsHeaderFields) {
    const auto loaded = io::read_exr(exr_bytes(test_image(5, 4, 1), {}), "a.exr", {});
    auto has = [&](const std::string& name, const std::string& part) {
        for (const auto& [n, v] : loaded.info.fields)
            if (n == name && v.find(part) != std::string::npos) return true;
        return false;
    };
    EXPECT_EQ(loaded.info.format, "exr");
    EXPECT_TRUE(has("compression", "ZIP"));
    EXPECT_TRUE(has("channel R", "HALF, sampling 1 1"));
    EXPECT_TRUE(has("dataWindow", "(0 0) - (4 3)"));
    EXPECT_TRUE(has("chromaticities", "0.3127"));
    EXPECT_TRUE(has("lineOrder", "increasing"));
    // The header-only reader gives the same header fields.
    const auto bytes = exr_bytes(test_image(5, 4, 1), {});
    const FileInfo info = io::read_exr_info(bytes, "a.exr", {});
    ASSERT_LE(info.fields.size(), loaded.info.fields.size());
    for (std::size_t i = 0; i < info.fields.size(); ++i) EXPECT_EQ(info.fields[i], loaded.info.fields[i]);
    EXPECT_GT(info.fields.size(), 10u);
}

// Every file of ../shared/data/exr: decoded (or, for codecs not yet in this build, skipped while
// the codec says "not built"), with the size of the data window and no NaN where OpenEXR has none.
class DataFiles : public testing::TestWithParam<std::string> {};

TEST_P(DataFiles, Decode) {
    const auto path = test::data_file("exr/" + GetParam());
    try {
        const LoadedImage loaded = test::read_exr_file(path);
        EXPECT_GT(loaded.image.width(), 0);
        std::size_t finite = 0;
        for (float v : loaded.image.values()) finite += std::isfinite(v);
        EXPECT_GT(finite, loaded.image.values().size() / 2);
        bool has_compression = false;
        for (const auto& [name, value] : loaded.info.fields) has_compression |= name == "compression";
        EXPECT_TRUE(has_compression);
        if (GetParam() == "KernerEnvLatLong.exr") {
            bool tiles = false;
            for (const auto& [name, value] : loaded.info.fields) tiles |= name == "tiles" && value.find("tiledesc") == 0;
            EXPECT_TRUE(tiles);
        }
    } catch (const Error& e) {
        if (std::string(e.what()).find("not built") != std::string::npos) GTEST_SKIP() << e.what();
        throw;
    }
}

INSTANTIATE_TEST_SUITE_P(Exr, DataFiles,
                         testing::Values("AllHalfValues.exr", "BrightRings.exr", "Cannon.exr", "Carrots.exr", "Desk.exr",
                                         "Flowers.exr", "KernerEnvLatLong.exr", "MtTamWest.exr", "WideFloatRange.exr",
                                         "stripes.exr"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

}  // namespace
}  // namespace hdrtone

namespace hdrtone {
namespace {

// HALF cannot hold 1e6: it is written as 65504 with one warning, never as infinity.
TEST(ExrWrite, ValuesBeyondHalfRangeSaturateWithAWarning) {
    Image img(2, 1);
    img.at(0, 0)[0] = 1e6f;
    img.at(1, 0)[2] = -7e4f;
    WriteReport report;
    const auto bytes = encode_image(img, *find_format("exr"), {}, &report);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("2 values are beyond the half-float range"), std::string::npos) << report.warnings[0];
    const Image back = decode_image(bytes, "mem.exr").image;
    EXPECT_EQ(back.at(0, 0)[0], 65504.0f);
    EXPECT_EQ(back.at(1, 0)[2], -65504.0f);
    const auto full = encode_image(img, *find_format("exr"), {.exr = {.type = ExrWriteOptions::PixelType::float32}}, &report);
    EXPECT_TRUE(report.warnings.empty());
    EXPECT_EQ(decode_image(full, "mem.exr").image.at(0, 0)[0], 1e6f);
}

}  // namespace
}  // namespace hdrtone
