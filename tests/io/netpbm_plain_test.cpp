// SPDX-License-Identifier: MIT
// The plain raster (P3, P2) of big files: pieces of only digits and whitespace take the fast
// path, anything else the exact one. Both give the same values, and errors name the same byte,
// line, pixel and channel wherever in the raster they are, in memory and from a file.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <tuple>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "io/formats.hpp"
#include "support/row_io_support.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

LoadedImage decode(const std::string& text) {
    return decode_image({reinterpret_cast<const unsigned char*>(text.data()), text.size()},
                        "mem.ppm", {});
}

std::string decode_error(const std::string& text) {
    try {
        decode(text);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// v = s * MAX / c in double, stored as float: what the reader must give for sample s.
float value_of(std::uint64_t s, double max, std::uint64_t c) {
    return static_cast<float>(static_cast<double>(s) * (max / static_cast<double>(c)));
}

// A P3 of width x height whose samples are `sample(i)`, one image row per line.
template <typename Sample>
std::string p3(int width, int height, std::uint64_t c, Sample sample) {
    std::string text = "P3\n#MAX=2.5\n" + std::to_string(width) + " " + std::to_string(height) +
                       "\n" + std::to_string(c) + "\n";
    std::uint64_t i = 0;
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < 3 * width; ++x) text += (x ? " " : "") + sample(i++);
        text += "\n";
    }
    return text;
}

TEST(NetpbmPlain, EveryWhitespaceKindLeadingZerosAndLongNumbersInABigRaster) {
    // About 3 MB, several pieces; every separator kind, leading zeros, 19-digit samples, and
    // a few samples of more than 19 digits (leading zeros) that only the exact path reads.
    const std::uint64_t c = std::numeric_limits<std::int64_t>::max();
    const std::string spaces = " \t\n\v\f\r";
    auto s = [&](std::uint64_t i) {
        return (i * 2654435761u) % 1000000007u * (i % 7 == 0 ? 9000000000u : 1);
    };
    std::string text = "P3\n#MAX=2.5\n400 400\n" + std::to_string(c) + "\n";
    for (std::uint64_t i = 0; i < 3 * 400 * 400; ++i) {
        std::string number = std::to_string(s(i));
        if (i % 11 == 0) number = "000" + number;
        if (i == 1000 || i == 470000) number = std::string(30, '0') + number;
        text += number + std::string(1 + i % 3, spaces[i % spaces.size()]);
    }
    for (int threads : {1, 3}) {
        set_thread_limit(threads);
        const Image img = decode(text).image;
        set_thread_limit(0);
        ASSERT_EQ(img.value_count(), 3u * 400 * 400);
        for (std::uint64_t i = 0; i < img.value_count(); ++i)
            ASSERT_EQ(img.values()[i], value_of(s(i), 2.5, c))
                << "sample " << i << ", " << threads << " threads";
    }
}

TEST(NetpbmPlain, GreyRasterFillsAllThreeChannels) {
    std::string text = "P2\n300 300\n1000\n";
    for (int i = 0; i < 300 * 300; ++i)
        text += std::to_string(i % 1001) + (i % 300 == 299 ? "\n" : " ");
    const Image img = decode(text).image;
    for (int i = 0; i < 300 * 300; ++i)
        for (int ch = 0; ch < 3; ++ch)
            ASSERT_EQ(img.values()[3 * i + ch], value_of(i % 1001, 1.0, 1000)) << i;
}

// The raster of NetpbmPlain.ErrorsAnywhere...: 600 x 600 pixels of "7", c = 10, one image row
// a line; sample i is at byte header + 2 * i and on line 5 + i / 1800.
struct Place {
    std::uint64_t sample;
    std::string replacement;
    std::string message;  // after the position
};

TEST(NetpbmPlain, ErrorsAnywhereInABigRasterNameTheirByteLinePixelAndChannel) {
    const std::string good = p3(600, 600, 10, [](std::uint64_t) { return std::string("7"); });
    const std::size_t header = good.find("\n10\n") + 4;
    for (const Place& p :
         {Place{0, "11", "sample 11 for pixel (0, 0) channel R is above the colour resolution 10"},
          Place{1799, "12",
                "sample 12 for pixel (599, 0) channel B is above the colour resolution 10"},
          Place{700001, "99999999999999999999999",
                "sample 99999999999999999999999 for pixel (533, 388) channel B is above the colour "
                "resolution 10"},
          Place{900000, "18446744073709551616",
                "sample 18446744073709551616 for pixel (0, 500) channel R is above the colour "
                "resolution 10"},
          Place{1079999, "7x",
                "expected a sample (a non-negative integer) for pixel (599, 599) channel B, got "
                "\"7x\""},
          Place{540000, "-1",
                "expected a sample (a non-negative integer) for pixel (0, 300) channel R, got "
                "\"-1\""},
          Place{360002, "#",
                "a comment inside the raster (comments are allowed only in the header)"}}) {
        std::string text = good;
        const std::size_t byte = header + 2 * p.sample;
        text.replace(byte, 1, p.replacement);
        const std::string expect = "mem.ppm:" + std::to_string(5 + p.sample / 1800) + " (byte " +
                                   std::to_string(byte) + "): " + p.message;
        for (int threads : {1, 2, 4}) {
            set_thread_limit(threads);
            EXPECT_EQ(decode_error(text), expect) << threads << " threads";
        }
        set_thread_limit(0);
    }
}

TEST(NetpbmPlain, TheEarliestOfSeveralErrorsIsReported) {
    std::string text = p3(600, 600, 10, [](std::uint64_t) { return std::string("7"); });
    const std::size_t header = text.find("\n10\n") + 4;
    text[header + 2 * 1000000] = 'x';  // in a later piece
    text[header + 2 * 300000] = 'y';
    for (int threads : {1, 4}) {
        set_thread_limit(threads);
        EXPECT_NE(decode_error(text).find("(byte " + std::to_string(header + 2 * 300000) + ")"),
                  std::string::npos);
    }
    set_thread_limit(0);
}

// Files over 8 MiB are read in pieces of 1 MiB of raster (io::read_netpbm_file), each on its
// own: every piece boundary falls inside a sample or between two, and the values are those of
// the in-memory reader. Samples of 20 bytes (19 digits and a separator) after a first one of
// `lead` bytes put the boundaries at 5 of the 20 positions of a sample; four leads cover all.
// The last sample ends the file, without a newline.
TEST(NetpbmPlain, BigFileReadInPiecesWithSamplesAcrossEveryBoundary) {
    const std::uint64_t c = std::numeric_limits<std::int64_t>::max();
    const int width = 500, height = 300;  // 450000 samples, 9 MB
    test::TempDir dir;
    for (std::size_t lead : {17, 18, 19, 20}) {
        SCOPED_TRACE("first sample of " + std::to_string(lead) + " bytes");
        auto s = [&](std::uint64_t i) {
            return i == 0 ? std::stoull("1" + std::string(lead - 2, '0')) : c - i * 7919;
        };
        std::string text = "P3\n#MAX=2.5\n" + std::to_string(width) + " " + std::to_string(height) +
                           "\n" + std::to_string(c) + "\n";
        for (std::uint64_t i = 0; i < 3u * width * height; ++i)
            text += std::to_string(s(i)) + (i % 10 == 9 ? "\n" : " ");
        text.pop_back();
        ASSERT_GT(text.size(), std::size_t{8} << 20);
        test::write_bytes(dir / "big.ppm", text);
        const Image from_memory = decode(text).image;
        for (std::uint64_t i = 0; i < from_memory.value_count(); ++i)
            ASSERT_EQ(from_memory.values()[i], value_of(s(i), 2.5, c)) << i;
        for (int threads : {1, 4}) {
            set_thread_limit(threads);
            const auto from_file = io::read_netpbm_file(dir / "big.ppm", {});
            set_thread_limit(0);
            ASSERT_TRUE(from_file) << "not read in pieces";
            ASSERT_TRUE(from_file->image == from_memory) << threads << " threads";
        }
    }
}

// A sample the fast path does not take (more than 19 digits, with leading zeros) sends the
// whole file to the general reader, which reads it right.
TEST(NetpbmPlain, BigFileWithALongSampleIsReadTheGeneralWay) {
    std::string text = p3(1000, 1000, 1000, [](std::uint64_t i) { return std::to_string(i % 1000); });
    const std::size_t at = text.find(" 500 ", text.size() / 2);
    text.insert(at + 1, std::string(30, '0'));
    ASSERT_GT(text.size(), std::size_t{8} << 20);
    test::TempDir dir;
    test::write_bytes(dir / "long.ppm", text);
    EXPECT_FALSE(io::read_netpbm_file(dir / "long.ppm", {}));
    EXPECT_TRUE(read_image(dir / "long.ppm").image == decode(text).image);
}


// The row reader of plain rasters (io/row_io.hpp) against read_image: the same bits, info and
// warnings, the same errors (byte, line, message) wherever they are.

std::filesystem::path write_text(const test::TempDir& dir, const std::string& name, const std::string& text) {
    test::write_bytes(dir / name, text);
    return dir / name;
}

void expect_rows_as_read_image(const std::filesystem::path& path, const ReadOptions& options = {}) {
    const LoadedImage whole = read_image(path, options);
    for (int band_rows : {1, 7, 64}) {
        const std::optional<Image> rows = test::read_in_rows(path, band_rows, options);
        ASSERT_TRUE(rows) << path;
        test::expect_same_bits(whole.image, *rows, path.string());
    }
    auto reader = io::open_row_reader(path, options);
    ASSERT_TRUE(reader);
    Image band;
    while (reader->read_rows(band, 100) > 0) {}
    EXPECT_EQ(reader->info().fields, whole.info.fields) << path;
    EXPECT_EQ(reader->info().ldr, whole.info.ldr) << path;
    EXPECT_EQ(reader->warnings(), whole.warnings) << path;
}

TEST(PlainRowReader, RealFilesReadAsReadImageReadsThem) {
    for (const char* name : {"ppm/mpi_atrium_3.ppm", "ppm/kiara_1_dawn_1k.ppm", "ppm/example_no_tm.ppm",
                             "ppm/output_no_tm.ppm", "ppm/prueba3.ppm", "ppm/r16a.ppm"})
        expect_rows_as_read_image(test::data_file(name));
}

TEST(PlainRowReader, LdrGreyHugeResolutionsAndEveryWhitespace) {
    test::TempDir dir;
    const Image scene = read_image(test::data_file("pfm/rstats.pfm")).image;
    write_image(dir / "hdr.ppm", scene);
    expect_rows_as_read_image(dir / "hdr.ppm");
    write_image(dir / "ldr.ppm", scene, {.range = Range::ldr});
    expect_rows_as_read_image(dir / "ldr.ppm");
    expect_rows_as_read_image(dir / "ldr.ppm", {.input_encoding = InputEncoding::srgb});
    expect_rows_as_read_image(write_text(dir, "grey.pgm", "P2\n# grey\n3 2\n1000\n0 1 2\n999 1000 7\n"));
    // c = 2^63 - 1, separators of every kind, leading zeros, #MAX beyond the largest float.
    const std::string spaces = " \t\n\v\f\r";
    std::string text = "P3 #MAX=1e39\n5 4 9223372036854775807\n";
    for (int i = 0; i < 60; ++i)
        text += (i % 9 == 0 ? "000" : "") + std::to_string(static_cast<std::uint64_t>(i) * 153722867280912930u) +
                spaces[static_cast<std::size_t>(i) % spaces.size()];
    expect_rows_as_read_image(write_text(dir, "huge.ppm", text));
    EXPECT_FALSE(read_image(dir / "huge.ppm").warnings.empty());  // the clamp to the largest float
}

TEST(PlainRowReader, ErrorsAnywhereFailAsReadImageFails) {
    test::TempDir dir;
    const std::string good = p3(600, 600, 10, [](std::uint64_t) { return std::string("7"); });
    const std::size_t header = good.find("\n10\n") + 4;
    const std::pair<std::uint64_t, std::string> places[] = {
        {0, "11"}, {1799, "12"}, {700001, "99999999999999999999999"}, {900000, "18446744073709551616"},
        {1079999, "7x"}, {540000, "-1"}, {360002, "#"}};
    for (const auto& [sample, replacement] : places) {
        std::string text = good;
        text.replace(header + 2 * sample, 1, replacement);
        const auto path = write_text(dir, "bad.ppm", text);
        const auto [whole, rows] = test::both_errors(path, 50);
        EXPECT_NE(whole.find("bad.ppm:" + std::to_string(5 + sample / 1800) + " (byte " +
                             std::to_string(header + 2 * sample) + "): "),
                  std::string::npos)
            << whole;
        EXPECT_EQ(whole, rows);
    }
    // Two bad samples: the earlier; a bad sample and too few: too few; too many after the last.
    std::string two = good;
    two[header + 2 * 1000000] = 'x';
    two[header + 2 * 300000] = 'y';
    std::string short_and_bad = good;  // the last 50 samples blanked: enough bytes, too few samples
    std::fill(short_and_bad.end() - 101, short_and_bad.end() - 1, ' ');
    short_and_bad[header + 2 * 10] = 'z';
    for (const auto& [name, text, what] :
         {std::tuple{"two.ppm", two, "got \"y\""}, std::tuple{"short.ppm", short_and_bad, "too few samples: expected"},
          std::tuple{"many.ppm", good + "1 2\n", "too many samples"},
          std::tuple{"bytes.ppm", good.substr(0, header + 1000), "too few samples: 600x600 needs"},
          std::tuple{"last.ppm", good.substr(0, good.size() - 2) + "\n", "too few samples: expected"}}) {
        const auto [whole, rows] = test::both_errors(write_text(dir, name, text), 64);
        EXPECT_NE(whole.find(what), std::string::npos) << name << ": " << whole;
        if (rows != "none") {
            EXPECT_EQ(whole, rows) << name;
        }
    }
}

TEST(PlainRowReader, RandomDamageFailsAsReadImageFails) {
    test::TempDir dir;
    std::mt19937 rng(3);
    const std::string base = p3(7, 5, 300, [](std::uint64_t i) { return std::to_string(i * 37 % 301); });
    const std::string junk = "0123456789 \n#x-";
    int errors = 0;
    for (int trial = 0; trial < 1500; ++trial) {
        std::string text = base;
        if (trial % 5 == 4) {
            text.resize(text.size() - 1 - rng() % 40);
        } else {
            for (int k = 0; k < 1 + trial % 3; ++k) text[rng() % text.size()] = junk[rng() % junk.size()];
        }
        const auto path = write_text(dir, "fuzz.ppm", text);
        const auto [whole, rows] = test::both_errors(path, 1 + trial % 3);
        if (rows == "none") continue;  // a header the row reader declines (or another variant)
        EXPECT_EQ(whole, rows) << text;
        errors += !whole.empty();
        if (whole.empty()) test::expect_same_bits(read_image(path).image, *test::read_in_rows(path, 2), "fuzz");
    }
    EXPECT_GT(errors, 300);
}

}  // namespace
}  // namespace hdrtone
