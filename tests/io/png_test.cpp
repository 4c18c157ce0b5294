// SPDX-License-Identifier: MIT
// PNG: round trips through the writer, every colour type / bit depth / interlace built here
// with zlib_compress and a chunk writer, a real image, and a corpus of hostile files.

#include "io/png.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/row_io.hpp"
#include "support/row_io_support.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using Bytes = std::vector<unsigned char>;

void put32(Bytes& b, std::uint32_t v) {
    for (int k = 3; k >= 0; --k) b.push_back(static_cast<unsigned char>(v >> (8 * k)));
}

Bytes chunk(const std::string& type, const Bytes& data) {
    Bytes c(4 + type.size());
    for (int k = 0; k < 4; ++k)
        c[static_cast<std::size_t>(k)] = static_cast<unsigned char>(data.size() >> (24 - 8 * k));
    std::copy(type.begin(), type.end(), c.begin() + 4);
    c.insert(c.end(), data.begin(), data.end());
    put32(c, io::crc32(std::span(c).subspan(4)));
    return c;
}

Bytes ihdr_data(std::uint32_t w, std::uint32_t h, int depth, int colour, int interlace) {
    Bytes d;
    put32(d, w);
    put32(d, h);
    d.insert(d.end(), {static_cast<unsigned char>(depth), static_cast<unsigned char>(colour), 0, 0,
                       static_cast<unsigned char>(interlace)});
    return d;
}

Bytes png_file(const std::vector<Bytes>& chunks) {
    Bytes f(io::png::signature.begin(), io::png::signature.end());
    for (const Bytes& c : chunks) f.insert(f.end(), c.begin(), c.end());
    return f;
}

// A test image of any PNG kind: code(x, y, s) is sample s of pixel (x, y).
struct Fixture {
    int width, height, depth, colour, interlace;
    int palette_size = 0;
    unsigned code(int x, int y, int s) const {
        const unsigned max = colour == io::png::palette ? static_cast<unsigned>(palette_size - 1)
                                                        : (1u << depth) - 1;
        return static_cast<unsigned>(x * 7 + y * 13 + s * 5 + x * y) % (max + 1);
    }
    float palette_value(unsigned index, int c) const {
        return static_cast<float>((index * 37 + static_cast<unsigned>(c) * 91) % 256) / 255.0f;
    }
};

// The filtered rows of the fixture: row r of every pass uses filter r % 5 (PNG spec 9.2).
Bytes filtered_data(const Fixture& f) {
    const int spp = io::png::samples_per_pixel(f.colour);
    const std::size_t bits_pp = static_cast<std::size_t>(spp * f.depth);
    const std::size_t bpp = std::max<std::size_t>(1, bits_pp / 8);
    Bytes out;
    int row_number = 0;
    for (int p = 0; p < (f.interlace ? 7 : 1); ++p) {
        const io::png::Pass pass = f.interlace ? io::png::adam7[p] : io::png::Pass{0, 0, 1, 1};
        const auto w = io::png::pass_extent(static_cast<std::uint64_t>(f.width), pass.x0, pass.dx);
        const auto h = io::png::pass_extent(static_cast<std::uint64_t>(f.height), pass.y0, pass.dy);
        if (w == 0 || h == 0) continue;
        const std::size_t n = (w * bits_pp + 7) / 8;
        Bytes above(n, 0);
        for (std::uint64_t j = 0; j < h; ++j) {
            Bytes row(n, 0);
            const int y = pass.y0 + static_cast<int>(j) * pass.dy;
            for (std::uint64_t i = 0; i < w; ++i) {
                const int x = pass.x0 + static_cast<int>(i) * pass.dx;
                for (int s = 0; s < spp; ++s) {
                    const unsigned v = f.code(x, y, s);
                    const std::size_t k =
                        static_cast<std::size_t>(i) * static_cast<std::size_t>(spp) +
                        static_cast<std::size_t>(s);
                    if (f.depth == 16) {
                        row[2 * k] = static_cast<unsigned char>(v >> 8);
                        row[2 * k + 1] = static_cast<unsigned char>(v);
                    } else {
                        const std::size_t bit = k * static_cast<std::size_t>(f.depth);
                        row[bit / 8] |= static_cast<unsigned char>(
                            v << (8 - f.depth - static_cast<int>(bit % 8)));
                    }
                }
            }
            const int filter = row_number++ % 5;
            out.push_back(static_cast<unsigned char>(filter));
            for (std::size_t i = 0; i < n; ++i) {
                const int a = i >= bpp ? row[i - bpp] : 0, b = above[i],
                          c = i >= bpp ? above[i - bpp] : 0;
                const int pred = filter == 0   ? 0
                                 : filter == 1 ? a
                                 : filter == 2 ? b
                                 : filter == 3 ? (a + b) / 2
                                               : io::png::paeth_predictor(a, b, c);
                out.push_back(static_cast<unsigned char>(row[i] - pred));
            }
            above = row;
        }
    }
    return out;
}

Bytes fixture_png(const Fixture& f) {
    std::vector<Bytes> chunks = {chunk(
        "IHDR", ihdr_data(static_cast<std::uint32_t>(f.width), static_cast<std::uint32_t>(f.height),
                          f.depth, f.colour, f.interlace))};
    chunks.push_back(chunk("tEXt", {'C', 'o', 'm', 'm', 'e', 'n', 't', 0, 'h', 'i'}));  // skipped
    if (f.colour == io::png::palette) {
        Bytes plte;
        for (int i = 0; i < f.palette_size; ++i)
            for (int c = 0; c < 3; ++c)
                plte.push_back(static_cast<unsigned char>(
                    std::lround(f.palette_value(static_cast<unsigned>(i), c) * 255.0f)));
        chunks.push_back(chunk("PLTE", plte));
        chunks.push_back(chunk("tRNS", {0, 255}));
    }
    // Split the zlib stream over three IDAT chunks, as encoders may.
    const Bytes z = io::zlib_compress(filtered_data(f));
    const std::size_t third = z.size() / 3;
    chunks.push_back(chunk("IDAT", Bytes(z.begin(), z.begin() + static_cast<long>(third))));
    chunks.push_back(chunk("IDAT", Bytes(z.begin() + static_cast<long>(third),
                                         z.begin() + static_cast<long>(2 * third))));
    chunks.push_back(chunk("IDAT", Bytes(z.begin() + static_cast<long>(2 * third), z.end())));
    chunks.push_back(chunk("IEND", {}));
    return png_file(chunks);
}

// Every colour type with the bit depths it allows (section 11.2.2).
const std::vector<std::pair<int, std::vector<int>>> kinds = {{io::png::grey, {1, 2, 4, 8, 16}},
                                                             {io::png::rgb, {8, 16}},
                                                             {io::png::palette, {1, 2, 4, 8}},
                                                             {io::png::grey_alpha, {8, 16}},
                                                             {io::png::rgba, {8, 16}}};

TEST(Png, ReadsEveryColourTypeBitDepthAndInterlace) {
    int checked = 0;
    for (const auto& [colour, depths] : kinds) {
        for (int depth : depths) {
            for (int interlace : {0, 1}) {
                // 13 x 11 leaves every Adam7 pass with partial blocks; 1 x 1 leaves most passes
                // empty.
                for (auto [w, h] : {std::pair{13, 11}, std::pair{1, 1}, std::pair{3, 9}}) {
                    Fixture f{w, h, depth, colour, interlace};
                    f.palette_size = colour == io::png::palette ? std::min(1 << depth, 200) : 0;
                    const Bytes file = fixture_png(f);
                    const std::string what = "colour " + std::to_string(colour) + " depth " +
                                             std::to_string(depth) + " interlace " +
                                             std::to_string(interlace) + " " + std::to_string(w) +
                                             "x" + std::to_string(h);
                    LoadedImage in;
                    ASSERT_NO_THROW(in = decode_image(file, "fixture.png")) << what;
                    EXPECT_EQ(in.info.format, "png");
                    ASSERT_EQ(in.image.width(), w) << what;
                    ASSERT_EQ(in.image.height(), h) << what;
                    const int spp = io::png::samples_per_pixel(colour);
                    const float max = static_cast<float>((1u << depth) - 1);
                    for (int y = 0; y < h; ++y)
                        for (int x = 0; x < w; ++x)
                            for (int c = 0; c < 3; ++c) {
                                const float expected =
                                    colour == io::png::palette ? f.palette_value(f.code(x, y, 0), c)
                                    : spp >= 3 ? static_cast<float>(f.code(x, y, c)) / max
                                               : static_cast<float>(f.code(x, y, 0)) / max;
                                ASSERT_FLOAT_EQ(in.image.at(x, y)[c], expected)
                                    << what << " at (" << x << ", " << y << ") channel " << c;
                            }
                    ++checked;
                }
            }
        }
    }
    EXPECT_EQ(checked, 15 * 2 * 3);
}

// read_8bit_codes (the scorer's path): the stored codes of every depth-8 kind, Adam7 or not,
// without a float image; other depths and other formats are declined.
TEST(Png, Reads8BitCodesOfEveryDepth8Kind) {
    test::TempDir dir;
    const std::string path = (dir / "f.png").string();
    int checked = 0;
    for (int colour : {io::png::grey, io::png::rgb, io::png::palette, io::png::grey_alpha, io::png::rgba}) {
        for (int interlace : {0, 1}) {
            for (auto [w, h] : {std::pair{13, 11}, std::pair{1, 1}, std::pair{3, 9}}) {
                Fixture f{w, h, 8, colour, interlace};
                f.palette_size = colour == io::png::palette ? 200 : 0;
                const Bytes file = fixture_png(f);
                test::write_bytes(path, std::string(file.begin(), file.end()));
                const std::string what = "colour " + std::to_string(colour) + " interlace " +
                                         std::to_string(interlace) + " " + std::to_string(w) + "x" + std::to_string(h);
                const std::optional<LdrCodes> codes = read_8bit_codes(path);
                ASSERT_TRUE(codes.has_value()) << what;
                ASSERT_EQ(codes->width, w) << what;
                ASSERT_EQ(codes->height, h) << what;
                ASSERT_EQ(codes->rgb.size(), 3u * w * h) << what;
                EXPECT_EQ(codes->info.format, "png");
                const int spp = io::png::samples_per_pixel(colour);
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x)
                        for (int c = 0; c < 3; ++c) {
                            const unsigned expected =
                                colour == io::png::palette
                                    ? static_cast<unsigned>(std::lround(f.palette_value(f.code(x, y, 0), c) * 255.0f))
                                    : f.code(x, y, spp >= 3 ? c : 0);
                            ASSERT_EQ(codes->rgb[3 * (static_cast<std::size_t>(y) * w + x) + c], expected)
                                << what << " at (" << x << ", " << y << ") channel " << c;
                        }
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, 5 * 2 * 3);
    for (auto [colour, depth] : {std::pair{io::png::grey, 4}, std::pair{io::png::rgb, 16}}) {
        const Bytes file = fixture_png({5, 5, depth, colour, 0});
        test::write_bytes(path, std::string(file.begin(), file.end()));
        EXPECT_FALSE(read_8bit_codes(path).has_value()) << "depth " << depth;
    }
    test::write_bytes(path, "P3\n1 1\n255\n1 2 3\n");
    EXPECT_FALSE(read_8bit_codes(path).has_value());
    // Broken files fail as read_image does.
    const std::string broken = std::string(HDRTONE_SOURCE_DIR) + "/tests/corpus/png/palette-index-past-plte.png";
    EXPECT_THROW(read_8bit_codes(broken), Error);
}

TEST(Png, InfoNamesDepthColourInterlaceAndChunks) {
    const LoadedImage in = decode_image(fixture_png({5, 4, 4, io::png::palette, 1, 16}), "p.png");
    const std::vector<std::pair<std::string, std::string>> expected = {
        {"bit depth", "4"},
        {"colour type", "3 (palette)"},
        {"interlace", "Adam7"},
        {"palette entries", "16"},
        {"chunks", "IHDR, tEXt, PLTE, tRNS, IDAT x3, IEND"}};
    EXPECT_EQ(in.info.fields, expected);
    EXPECT_TRUE(decode_image(fixture_png({2, 2, 8, io::png::rgba, 0}), "a.png").warnings.size() ==
                1);
}

Image gradient(int w, int h, bool noise = true) {
    Image img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            img.at(x, y)[0] = static_cast<float>(x) / static_cast<float>(std::max(w - 1, 1));
            img.at(x, y)[1] = static_cast<float>(y) / static_cast<float>(std::max(h - 1, 1));
            img.at(x, y)[2] = noise ? 0.5f + 0.5f * std::sin(0.37f * static_cast<float>(x * y))
                                    : static_cast<float>(x + y) / static_cast<float>(w + h);
        }
    return img;
}

void expect_round_trip(const Image& img, int bits, const std::string& name) {
    const Format& png = *find_format("png");
    WriteReport report;
    const Bytes file = encode_image(img, png, {.range = Range::ldr, .png = {.bits = bits}}, &report);
    const LoadedImage back = decode_image(file, name);
    ASSERT_EQ(back.image.width(), img.width());
    ASSERT_EQ(back.image.height(), img.height());
    const float half_step = 0.5f / static_cast<float>((1u << bits) - 1) + 1e-6f;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const float written = std::clamp(img.at(x, y)[c], 0.0f, 1.0f),
                            read = back.image.at(x, y)[c];
                ASSERT_NEAR(read, written, half_step)
                    << name << " " << bits << "-bit at (" << x << ", " << y << ") channel " << c
                    << ": wrote " << img.at(x, y)[c] << ", read " << read;
            }
}

// The header fields of `img` written as PNG: bit depth, colour type.
std::pair<std::string, std::string> written_layout(const Image& img, int bits) {
    const Bytes file = encode_image(img, *find_format("png"), {.range = Range::ldr, .png = {.bits = bits}});
    expect_round_trip(img, bits, "layout");
    const LoadedImage back = decode_image(file, "layout.png");
    return {back.info.fields[0].second, back.info.fields[1].second};
}

TEST(Png, WriterStoresGreyAndFewColoursLosslesslyInSmallerLayouts) {
    using P = std::pair<std::string, std::string>;
    EXPECT_EQ(written_layout(gradient(97, 61), 8), P("8", "2 (RGB)"));
    EXPECT_EQ(written_layout(gradient(97, 61), 16), P("16", "2 (RGB)"));
    Image grey(300, 2), two(8, 8), three(5, 5);
    for (int x = 0; x < 300; ++x)
        for (int c = 0; c < 3; ++c)
            grey.at(x, 1)[c] = grey.at(x, 0)[c] = static_cast<float>(x % 256) / 255.0f;
    EXPECT_EQ(written_layout(grey, 8), P("8", "0 (greyscale)"));
    EXPECT_EQ(written_layout(grey, 16), P("16", "0 (greyscale)"));
    for (int y = 0; y < 8; ++y)
        for (int c = 0; c < 3; ++c) two.at(y, y)[c] = 1.0f;
    EXPECT_EQ(written_layout(two, 8), P("1", "0 (greyscale)"));
    three.at(1, 1)[0] = 1.0f;
    three.at(2, 2)[2] = 0.25f;
    EXPECT_EQ(written_layout(three, 8), P("2", "3 (palette)"));
    Image many(300, 1);  // 300 colours: too many for a palette
    for (int x = 0; x < 300; ++x)
        many.at(x, 0)[0] = static_cast<float>(x % 150) / 255.0f,
                   many.at(x, 0)[1] = static_cast<float>(x / 150) / 255.0f;
    EXPECT_EQ(written_layout(many, 8), P("8", "2 (RGB)"));
}

TEST(Png, RoundTripsWithinHalfACodeStep) {
    for (int bits : {8, 16}) {
        expect_round_trip(gradient(97, 61), bits, "gradient");
        expect_round_trip(gradient(1, 1), bits, "one pixel");
        expect_round_trip(gradient(2000, 3), bits, "wide");
    }
}

TEST(Png, RoundTripsARealImage) {
    LoadedImage atrium = read_image(test::data_file("ppm/mpi_atrium_3.ppm"));
    Image& img = atrium.image;
    for (float& v : img.values()) v = std::pow(std::clamp(v * 20.0f, 0.0f, 1.0f), 1.0f / 2.2f);
    expect_round_trip(img, 8, "atrium");
    expect_round_trip(img, 16, "atrium");
}

TEST(Png, HdrOutputIsClampedWithOneWarningCountingTheClippedValues) {
    Image img(3, 1);
    img.at(0, 0)[0] = 4.0f;
    img.at(1, 0)[1] = -1.0f;
    img.at(2, 0)[2] = 0.5f;
    WriteReport report;
    const Bytes file = encode_image(img, *find_format("png"), {.range = Range::hdr}, &report);
    EXPECT_EQ(report.clipped, 2u);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("2 of 9 values"), std::string::npos) << report.warnings[0];
    const Image back = decode_image(file, "c.png").image;
    EXPECT_EQ(back.at(0, 0)[0], 1.0f);
    EXPECT_EQ(back.at(1, 0)[1], 0.0f);
    EXPECT_NEAR(back.at(2, 0)[2], 0.5f, 0.5f / 255 + 1e-6f);
    EXPECT_THROW(encode_image(img, *find_format("png"), {.png = {.bits = 12}}), UsageError);
}

TEST(Png, WriterUsesFiltersAndCompresses) {
    // A smooth gradient compresses far below its raw size only with filters and matches.
    const Bytes file =
        encode_image(gradient(512, 512, false), *find_format("png"), {.range = Range::ldr});
    EXPECT_LT(file.size(), 512u * 512 * 3 / 50);
}

// The hostile corpus: small files named after what they break, each of which must fail with
// an Error naming the file and the byte where the problem is.
struct Hostile {
    std::string name;
    Bytes file;
    std::uint64_t byte;
    std::string message;
    std::uint64_t byte_max = 0;  // when not 0, the error may be at any byte in [byte, byte_max]
};

Bytes rgb_ihdr(std::uint32_t w = 4, std::uint32_t h = 3) {
    return chunk("IHDR", ihdr_data(w, h, 8, io::png::rgb, 0));
}
// Filtered data of the 4 x 3 RGB image: three rows of filter 0 and 12 bytes.
Bytes rows_4x3(unsigned char filter = 0) {
    Bytes d;
    for (int y = 0; y < 3; ++y) {
        d.push_back(filter);
        for (int i = 0; i < 12; ++i) d.push_back(static_cast<unsigned char>(y * 12 + i));
    }
    return d;
}
Bytes valid_png() {
    return png_file({rgb_ihdr(), chunk("IDAT", io::zlib_compress(rows_4x3())), chunk("IEND", {})});
}

// Offsets in valid_png(): IHDR chunk at 8 (data 16, CRC 29), IDAT chunk at 33 (data 41).
std::vector<Hostile> hostile_corpus() {
    std::vector<Hostile> c;
    const Bytes valid = valid_png();
    const Bytes z = io::zlib_compress(rows_4x3());
    const Bytes iend = chunk("IEND", {});
    auto with = [&](std::size_t at, unsigned char v) {
        Bytes b = valid;
        b[at] = v;
        return b;
    };
    c.push_back({"bad-signature.png", with(1, 'Q'), 0, "not an image in a known format"});
    c.push_back({"bad-crc-ihdr.png", with(29, static_cast<unsigned char>(valid[29] ^ 1)), 29,
                 "chunk IHDR CRC is"});
    c.push_back(
        {"truncated-idat.png", Bytes(valid.begin(), valid.begin() + 46), 33, "chunk IDAT of"});
    Bytes huge = valid;
    huge[33] = 0x7f;
    huge[34] = 0xff;
    c.push_back({"length-past-end.png", huge, 33, "runs past the end of the file"});
    huge[33] = 0x80;
    c.push_back({"length-over-2-31.png", huge, 33, "exceeds 2^31 - 1"});
    Bytes bad_zlib = z;
    bad_zlib[0] = 0x79;
    c.push_back({"bad-zlib-method.png", png_file({rgb_ihdr(), chunk("IDAT", bad_zlib), iend}), 41,
                 "IDAT: zlib compression method is 9"});
    Bytes bad_adler = z;
    bad_adler.back() ^= 0x10;
    c.push_back({"bad-adler.png", png_file({rgb_ihdr(), chunk("IDAT", bad_adler), iend}),
                 41 + z.size() - 4, "IDAT: Adler-32"});
    // A fixed block whose first symbol is <length 3, distance 1>, with nothing before it.
    c.push_back(
        {"distance-too-far.png",
         png_file({rgb_ihdr(), chunk("IDAT", {0x78, 0x01, 0x03, 0x02, 0x00, 0, 0, 0, 1}), iend}),
         43, "reaches back before the start"});
    c.push_back({"bomb-100000x100000.png",
                 png_file({rgb_ihdr(100000, 100000), chunk("IDAT", z), iend}), 16,
                 "10000000000 pixels, more than the limit"});
    c.push_back({"bomb-16000x16000-tiny-idat.png",
                 png_file({rgb_ihdr(16000, 16000), chunk("IDAT", z), iend}), 41,
                 "cannot inflate to the 768016000 bytes"});
    // Found where the stream goes past the size, or where it ends short: inside the IDAT data.
    const Bytes much = io::zlib_compress(Bytes(100000, 0)),
                little = io::zlib_compress(Bytes(10, 0));
    c.push_back({"inflates-too-much.png", png_file({rgb_ihdr(), chunk("IDAT", much), iend}), 41,
                 "more than the expected 39 bytes", 41 + much.size()});
    c.push_back({"inflates-too-little.png", png_file({rgb_ihdr(), chunk("IDAT", little), iend}), 41,
                 "inflates to 10 bytes, expected 39", 41 + little.size()});
    const Bytes split = png_file({rgb_ihdr(), chunk("IDAT", Bytes(z.begin(), z.begin() + 5)),
                                  chunk("tIME", {7, 234, 1, 1, 0, 0, 0}),
                                  chunk("IDAT", Bytes(z.begin() + 5, z.end())), iend});
    c.push_back(
        {"idat-not-consecutive.png", split, 33 + 17 + 19, "IDAT chunks are not consecutive"});
    c.push_back({"no-idat.png", png_file({rgb_ihdr(), iend}), 33, "no IDAT chunk"});
    c.push_back({"no-iend.png", png_file({rgb_ihdr(), chunk("IDAT", z)}), valid.size() - 12,
                 "without an IEND chunk"});
    c.push_back({"unknown-critical.png",
                 png_file({rgb_ihdr(), chunk("ABCD", {1}), chunk("IDAT", z), iend}), 37,
                 "unknown critical chunk ABCD"});
    c.push_back({"chunk-type-not-letters.png", png_file({rgb_ihdr(), chunk("ID@T", z), iend}), 37,
                 "is not four ASCII letters"});
    c.push_back({"first-not-ihdr.png", png_file({chunk("IDAT", z), rgb_ihdr(), iend}), 8,
                 "first chunk is IDAT"});
    c.push_back({"filter-type-7.png",
                 png_file({rgb_ihdr(), chunk("IDAT", io::zlib_compress(rows_4x3(7))), iend}), 41,
                 "row 0 has filter type 7"});
    c.push_back(
        {"ihdr-depth-3.png",
         png_file({chunk("IHDR", ihdr_data(4, 3, 3, io::png::rgb, 0)), chunk("IDAT", z), iend}), 24,
         "bit depth 3 is not allowed"});
    c.push_back({"ihdr-colour-5.png",
                 png_file({chunk("IHDR", ihdr_data(4, 3, 8, 5, 0)), chunk("IDAT", z), iend}), 25,
                 "colour type 5"});
    c.push_back({"ihdr-interlace-2.png",
                 png_file({chunk("IHDR", ihdr_data(4, 3, 8, 2, 2)), chunk("IDAT", z), iend}), 28,
                 "interlace method 2"});
    c.push_back({"ihdr-zero-width.png", png_file({rgb_ihdr(0, 3), chunk("IDAT", z), iend}), 16,
                 "image size 0x3"});
    c.push_back({"ihdr-short.png", png_file({chunk("IHDR", Bytes(12, 1)), chunk("IDAT", z), iend}),
                 8, "expected 13"});
    // Palette of two entries, 8-bit indices, one of which is 5.
    Bytes indices = {0, 0, 1, 5, 0};
    c.push_back({"palette-index-past-plte.png",
                 png_file({chunk("IHDR", ihdr_data(4, 1, 8, io::png::palette, 0)),
                           chunk("PLTE", {0, 0, 0, 255, 255, 255}),
                           chunk("IDAT", io::zlib_compress(indices)), iend}),
                 33 + 18 + 8, "palette index 5, but PLTE has 2 entries"});
    c.push_back(
        {"palette-without-plte.png",
         png_file({chunk("IHDR", ihdr_data(4, 1, 8, io::png::palette, 0)), chunk("IDAT", z), iend}),
         33, "no PLTE chunk"});
    c.push_back({"plte-in-grey.png",
                 png_file({chunk("IHDR", ihdr_data(4, 1, 8, io::png::grey, 0)),
                           chunk("PLTE", {0, 0, 0}), chunk("IDAT", z), iend}),
                 33, "PLTE chunk in a greyscale image"});
    return c;
}

TEST(PngHostile, EveryBrokenFileFailsNamingTheFileAndByte) {
    for (const Hostile& h : hostile_corpus()) {
        try {
            decode_image(h.file, h.name);
            ADD_FAILURE() << h.name << ": read without error";
        } catch (const Error& e) {
            const std::string what = e.what();
            ASSERT_TRUE(e.has_position()) << what;
            EXPECT_EQ(e.path(), h.name);
            if (h.byte_max == 0) {
                EXPECT_EQ(what.find(h.name + " (byte " + std::to_string(h.byte) + "): "), 0u)
                    << h.name << ": " << what;
            } else {
                EXPECT_GE(e.position().byte, h.byte) << what;
                EXPECT_LE(e.position().byte, h.byte_max) << what;
            }
            EXPECT_NE(what.find(h.message), std::string::npos) << h.name << ": " << what;
            EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        }
    }
}

TEST(PngHostile, ValidBaseOfTheCorpusReads) {
    // The corpus is the valid file with one thing broken, so the valid one must read.
    const Image img = decode_image(valid_png(), "valid.png").image;
    EXPECT_FLOAT_EQ(img.at(3, 2)[2], 35.0f / 255.0f);
}

// Trial `trial` of the random damage: bytes flipped (every other time with the CRCs recomputed,
// so the damage reaches the inflater and the filters) or the file truncated.
Bytes damaged(const Bytes& base, int trial, std::mt19937& rng) {
    Bytes b = base;
    if (trial % 4 == 3) {
        b.resize(rng() % b.size());
        return b;
    }
    for (int k = 0; k < 1 + trial % 3; ++k) b[8 + rng() % (b.size() - 8)] ^= static_cast<unsigned char>(1 + rng() % 255);
    if (trial % 2 == 0) {  // fix every CRC
        for (std::size_t pos = 8; pos + 12 <= b.size();) {
            const std::uint32_t len = static_cast<std::uint32_t>(b[pos]) << 24 | b[pos + 1] << 16 | b[pos + 2] << 8 |
                                      b[pos + 3];
            if (len > b.size() - pos - 12) break;
            const std::uint32_t crc = io::crc32(std::span(b).subspan(pos + 4, 4 + len));
            for (int k = 0; k < 4; ++k)
                b[pos + 8 + len + static_cast<std::size_t>(k)] = static_cast<unsigned char>(crc >> (24 - 8 * k));
            pos += 12 + len;
        }
    }
    return b;
}

TEST(PngHostile, RandomDamageNeverCrashes) {
    // Each read either succeeds or throws hdrtone::Error.
    std::mt19937 rng(11);
    const Bytes base = fixture_png({9, 7, 2, io::png::palette, 1, 4});
    int errors = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        try {
            decode_image(damaged(base, trial, rng), "fuzz.png");
        } catch (const Error&) {
            ++errors;
        }
    }
    EXPECT_GT(errors, 1000);
}

// The row reader (io/row_io.hpp) against read_image: the same bits, the same info and warnings,
// the same errors.
using test::both_errors;
using test::expect_same_bits;
using test::read_in_rows;

std::filesystem::path write_png_file(const test::TempDir& dir, const std::string& name, const Bytes& b) {
    test::write_bytes(dir / name, std::string(b.begin(), b.end()));
    return dir / name;
}

TEST(PngRowReader, EveryColourTypeAndDepthReadsAsReadImage) {
    test::TempDir dir;
    int checked = 0;
    for (const auto& [colour, depths] : kinds) {
        for (int depth : depths) {
            for (auto [w, h] : {std::pair{13, 11}, std::pair{1, 1}, std::pair{3, 9}, std::pair{301, 67}}) {
                Fixture f{w, h, depth, colour, 0};
                f.palette_size = colour == io::png::palette ? std::min(1 << depth, 200) : 0;
                const auto path = write_png_file(dir, "f.png", fixture_png(f));
                const std::string what = "colour " + std::to_string(colour) + " depth " + std::to_string(depth) + " " +
                                         std::to_string(w) + "x" + std::to_string(h);
                for (InputEncoding encoding : {InputEncoding::linear, InputEncoding::srgb}) {
                    const ReadOptions options{.input_encoding = encoding};
                    const LoadedImage whole = read_image(path, options);
                    for (int band_rows : {1, 4, 64}) {
                        const std::optional<Image> rows = read_in_rows(path, band_rows, options);
                        ASSERT_TRUE(rows) << what;
                        expect_same_bits(whole.image, *rows, what);
                    }
                    auto reader = io::open_row_reader(path, options);
                    ASSERT_TRUE(reader);
                    EXPECT_EQ(reader->info().fields, whole.info.fields) << what;
                    EXPECT_EQ(reader->info().format, "png");
                    EXPECT_EQ(reader->warnings(), whole.warnings) << what;
                }
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, 15 * 4);
}

TEST(PngRowReader, StoredBlocksAndARealImage) {
    test::TempDir dir;
    // Level 0: stored blocks only, across IDAT chunks and input blocks.
    Fixture f{700, 50, 8, io::png::rgb, 0};
    const Bytes stored = png_file({chunk("IHDR", ihdr_data(700, 50, 8, io::png::rgb, 0)),
                                   chunk("IDAT", io::zlib_compress(filtered_data(f), 0)), chunk("IEND", {})});
    const auto path = write_png_file(dir, "stored.png", stored);
    expect_same_bits(read_image(path).image, *read_in_rows(path, 7), "stored");
    // Our writer's output of a real image (more than one 32 KiB window of data), 8 and 16 bits.
    const Image scene = read_image(test::data_file("hdr/mpi_atrium_3.hdr")).image;
    Image display = scene;
    for (float& v : display.values()) v = std::min(1.0f, v / (1.0f + v));
    for (int bits : {8, 16}) {
        WriteOptions options{.range = Range::ldr};
        options.png.bits = bits;
        write_image(dir / "real.png", display, options);
        expect_same_bits(read_image(dir / "real.png").image, *read_in_rows(dir / "real.png", 16),
                         "real " + std::to_string(bits));
    }
}

TEST(PngRowReader, InterlacedFilesAreLeftToReadImage) {
    test::TempDir dir;
    const auto path = write_png_file(dir, "i.png", fixture_png({13, 11, 8, io::png::rgb, 1}));
    EXPECT_FALSE(io::open_row_reader(path, {}));
}

TEST(PngRowReader, TheHostileCorpusFailsAsReadImageFails) {
    test::TempDir dir;
    int streamed = 0;
    for (const Hostile& h : hostile_corpus()) {
        const auto path = write_png_file(dir, h.name, h.file);
        const auto [whole, rows] = both_errors(path);
        ASSERT_FALSE(whole.empty()) << h.name;
        if (rows == "none") continue;  // declined at the header: read_image words it
        EXPECT_EQ(whole, rows) << h.name;
        ++streamed;
    }
    // Those broken inside the IDAT data: zlib header, Adler-32, distance, sizes, filter, palette.
    EXPECT_GE(streamed, 7);
}

TEST(PngRowReader, RandomDamageFailsAsReadImageFails) {
    test::TempDir dir;
    std::mt19937 rng(5);
    for (const Fixture& f : {Fixture{9, 7, 2, io::png::palette, 0, 4}, Fixture{40, 30, 16, io::png::rgb, 0}}) {
        const Bytes base = fixture_png(f);
        int compared = 0;
        for (int trial = 0; trial < 1000; ++trial) {
            const auto path = write_png_file(dir, "fuzz.png", damaged(base, trial, rng));
            const auto [whole, rows] = both_errors(path);
            if (rows == "none") {
                EXPECT_FALSE(whole.empty()) << "trial " << trial;
                continue;
            }
            EXPECT_EQ(whole, rows) << "trial " << trial;
            if (whole.empty()) expect_same_bits(read_image(path).image, *read_in_rows(path, 2), "fuzz");
            ++compared;
        }
        EXPECT_GT(compared, 150) << f.width << "x" << f.height;
    }
}

}  // namespace
}  // namespace hdrtone
