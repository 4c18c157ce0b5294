// SPDX-License-Identifier: MIT
// The streamed path of `hdrtone OP IN OUT` (hdrtone/stream.hpp) for the formats with row
// readers and writers: the bytes of the in-memory path (taken for standard input; PNG outputs:
// the same pixels), and a memory that does not grow with the image.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "hdrtone/io.hpp"
#include "hdrtone/scene.hpp"
#include "io/checksum.hpp"
#include "io/row_io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::run_tool;
using test::TempDir;

// Display values of the sample scene, for LDR inputs.
Image display_scene(int width, int height) {
    Image img = make_sample_scene(width, height);
    for (float& v : img.values()) v = v / (1.0f + v);
    return img;
}

// The 8-bit codes of an LDR file (of any PNG layout: palette entries and samples of other depths
// decode to slightly different floats for the same code).
std::vector<long> codes(const std::filesystem::path& path) {
    const Image image = read_image(path).image;
    std::vector<long> out;
    for (float v : image.values()) out.push_back(std::lround(v * 255.0f));
    return out;
}

TEST(StreamCli, StreamedAndInMemoryGiveTheSameBytes) {
    TempDir dir;
    const Image ldr = display_scene(97, 61);
    WriteOptions png16{.range = Range::ldr};
    png16.png.bits = 16;
    Image few = ldr;  // few colours: written as a palette
    for (float& v : few.values()) v = v < 0.5f ? 0.25f : 0.75f;
    Image grey = ldr;  // grey: written as colour type 0
    for (int y = 0; y < grey.height(); ++y)
        for (int x = 0; x < grey.width(); ++x) grey.at(x, y)[1] = grey.at(x, y)[2] = grey.at(x, y)[0];
    write_image(dir / "rgb8.png", ldr, {.range = Range::ldr});
    write_image(dir / "rgb16.png", ldr, png16);
    write_image(dir / "palette.png", few, {.range = Range::ldr});
    write_image(dir / "grey.png", grey, {.range = Range::ldr});
    write_image(dir / "hdr.ppm", make_sample_scene(97, 61));
    write_image(dir / "ldr.ppm", ldr, {.range = Range::ldr});
    const std::vector<std::filesystem::path> inputs = {dir / "rgb8.png", dir / "rgb16.png", dir / "palette.png",
                                                       dir / "grey.png", dir / "hdr.ppm", dir / "ldr.ppm",
                                                       test::data_file("ppm/prueba3.ppm")};
    int compared = 0;
    for (const auto& in : inputs) {
        for (const char* op : {"clamp", "gamma", "reinhard02"}) {
            for (const char* ext : {".bmp", ".png", ".ppm"}) {
                const std::string tag = in.filename().string() + " " + op + " " + ext;
                const auto streamed = dir / (std::string("s") + ext), memory = dir / (std::string("m") + ext);
                std::vector<std::string> extra;
                if (in.filename() == "ldr.ppm" || in.extension() == ".png") extra = {"--input-encoding", "srgb"};
                std::vector<std::string> args = {op, in.string(), streamed.string()};
                args.insert(args.end(), extra.begin(), extra.end());
                const auto s = run_tool("hdrtone", args);
                // Standard input is read whole: the in-memory path.
                args[1] = "-";
                args[2] = memory.string();
                const auto m = run_tool("hdrtone", args, in.string());
                ASSERT_EQ(s.status, 0) << tag << ": " << s.err;
                ASSERT_EQ(m.status, 0) << tag << ": " << m.err;
                if (std::string(ext) == ".png") {
                    // A streamed PNG is RGB where write_png may store grey or a palette: the
                    // same codes (io/png_rows.hpp).
                    const auto a = codes(streamed), b = codes(memory);
                    const auto [ia, ib] = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
                    EXPECT_TRUE(ia == a.end()) << tag << ": value " << (ia - a.begin()) << ": " << *ia << " streamed, "
                                               << *ib << " in memory";
                } else {
                    EXPECT_TRUE(test::read_bytes(streamed) == test::read_bytes(memory)) << tag;
                }
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 7 * 3 * 3);
}

// A broken input fails the same way streamed (the error names the file) and leaves no output.
TEST(StreamCli, ABrokenInputFailsAndLeavesNoOutput) {
    TempDir dir;
    write_image(dir / "a.png", display_scene(64, 300), {.range = Range::ldr});
    std::string bytes = test::read_bytes(dir / "a.png");
    // The Adler-32 at the end of the last IDAT's data, changed, with the chunk's CRC made right:
    // found by the row reader after the last row.
    const std::size_t type = bytes.rfind("IDAT"), crc_at = bytes.size() - 16;
    bytes[crc_at - 1] ^= 0x55;
    const std::uint32_t crc = io::crc32({reinterpret_cast<const unsigned char*>(bytes.data()) + type, crc_at - type});
    for (int k = 0; k < 4; ++k) bytes[crc_at + static_cast<std::size_t>(k)] = static_cast<char>(crc >> (24 - 8 * k));
    test::write_bytes(dir / "bad.png", bytes);
    const std::string p3 = "P3\n2 2\n255\n1 2 3 4 5 6 7 8 9 10 11 x12\n";
    test::write_bytes(dir / "bad.ppm", p3);
    for (const char* name : {"bad.png", "bad.ppm"}) {
        const auto r = run_tool("hdrtone", {"gamma", (dir / name).string(), (dir / "out.bmp").string()});
        EXPECT_EQ(r.status, 1) << name;
        EXPECT_NE(r.err.find((dir / name).string()), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("(byte "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(std::string(name) == "bad.png" ? "Adler-32" : "x12"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir / "out.bmp")) << name;
    }
}

// Writes a width x height input through a row writer, a band at a time (the test itself stays
// small too).
void write_in_bands(const std::filesystem::path& path, const Format& format, const WriteOptions& options, int width,
                    int height) {
    auto sink = io::open_output(path);
    const io::RowWriterSetup setup{.width = width, .height = height, .options = &options, .out = sink.get(),
                                   .max_value = 1.0};
    auto writer = format.row_writer(setup);
    ASSERT_TRUE(writer);
    const Image band = display_scene(width, 64);
    for (int y = 0; y < height; y += 64) {
        Image rows(width, std::min(64, height - y));
        std::copy(band.values().begin(), band.values().begin() + static_cast<std::ptrdiff_t>(rows.values().size()),
                  rows.values().begin());
        writer->write_rows(rows);
    }
    writer->finish();
    sink->commit();
}

// Under `ulimit -v 60000` (KiB) the whole image (144 MB of floats for the PNG, 72 MB for the
// P3) cannot be held: the streamed runs succeed where the in-memory one fails. mantiuk08 too
// (two statistics reads, its band-pass stack in windows of rows).
TEST(StreamCli, BigPngAndP3StreamInBoundedMemory) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "ulimit -v does not work with AddressSanitizer's shadow memory";
#else
    TempDir dir;
    write_in_bands(dir / "big.png", *find_format("png"), {.range = Range::ldr}, 4000, 3000);
    write_in_bands(dir / "big.ppm", *find_format("ppm"), {.range = Range::ldr}, 3000, 2000);
    const std::string hdrtone = (test::bin_dir() / "hdrtone").string();
    auto limited = [&](const std::string& args) {
        const std::string cmd = "ulimit -v 60000; exec '" + hdrtone + "' " + args + " --threads 1 2>'" +
                                (dir / "err.txt").string() + "'";
        const int raw = std::system(cmd.c_str());
        return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    };
    for (const auto& [in, out] : {std::pair{"big.png", "o.bmp"}, std::pair{"big.ppm", "o.png"}}) {
        EXPECT_EQ(limited("gamma '" + (dir / in).string() + "' '" + (dir / out).string() + "'"), 0)
            << in << " to " << out << ": " << test::read_bytes(dir / "err.txt");
        std::filesystem::remove(dir / out);
    }
    EXPECT_EQ(limited("mantiuk08 '" + (dir / "big.png").string() + "' '" + (dir / "o.bmp").string() + "'"), 0)
        << "mantiuk08: " << test::read_bytes(dir / "err.txt");
    EXPECT_EQ(read_image(dir / "o.bmp").image.height(), 3000);
    EXPECT_NE(limited("mantiuk08 - '" + (dir / "m.bmp").string() + "' <'" + (dir / "big.png").string() + "'"), 0)
        << "mantiuk08: the in-memory path fits: the limit proves nothing";
    EXPECT_NE(limited("gamma - '" + (dir / "m.bmp").string() + "' <'" + (dir / "big.png").string() + "'"), 0)
        << "the in-memory path fits: the limit proves nothing";
#endif
}

}  // namespace
}  // namespace hdrtone
