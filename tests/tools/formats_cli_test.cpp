// SPDX-License-Identifier: MIT
// The formats through the CLI: convert between every pair, `-` for stdin/stdout with
// --format, `info` header fields, unknown extensions, LDR clamping warnings, and the corpus
// of broken files (exit status 1, one line naming the file and the byte, no output file).

#include <gtest/gtest.h>

#include <algorithm>

#include "io/format_bytes.hpp"
#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::run_tool;

std::size_t count_lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

TEST(FormatsCli, BrokenFilesExitWithStatusOneAndNoOutput) {
    test::TempDir tmp;
    for (const auto& broken : test::broken_files()) {
        SCOPED_TRACE(broken.name);
        std::string file = broken.name;
        std::replace(file.begin(), file.end(), '/', '-');
        const auto in = tmp / file;
        test::write_bytes(in, broken.bytes);
        for (const std::string out : {"out.pfm", "out.hdr", "out.bmp"}) {
            // A memory limit above what the bombs need, so the size checks are what stops them.
            auto r = run_tool("hdrtone", {"convert", in.string(), (tmp / out).string(), "--max-memory=1000T"});
            EXPECT_EQ(r.status, 1) << r.err;
            EXPECT_EQ(count_lines(r.err), 1u) << r.err;
            EXPECT_EQ(r.err.find("hdrtone convert: " + in.string()), 0u) << r.err;
            EXPECT_NE(r.err.find("(byte "), std::string::npos) << r.err;
            EXPECT_NE(r.err.find(broken.message), std::string::npos) << r.err;
            EXPECT_FALSE(std::filesystem::exists(tmp / out));
        }
    }
    // Nothing but the inputs is left in the folder (no temporary output files).
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(tmp.path())) ++files;
    EXPECT_EQ(files, test::broken_files().size());
}

TEST(FormatsCli, ConvertsBetweenEveryPairOfFormats) {
    test::TempDir tmp;
    const std::string src = test::data_file("hdr/rgbr4x4.hdr").string();
    const std::vector<std::string> exts{".hdr", ".pfm", ".ppm", ".bmp", ".pic", ".pnm"};
    for (const auto& from : exts) {
        const auto a = tmp / ("a" + from);
        auto r0 = run_tool("hdrtone", {"convert", src, a.string()});
        ASSERT_EQ(r0.status, 0) << r0.err;
        for (const auto& to : exts) {
            SCOPED_TRACE(from + " -> " + to);
            const auto b = tmp / ("b" + from + to);
            auto r = run_tool("hdrtone", {"convert", a.string(), b.string()});
            ASSERT_EQ(r.status, 0) << r.err;
            const Image ia = read_image(a).image, ib = read_image(b).image;
            ASSERT_EQ(ia.width(), ib.width());
            ASSERT_EQ(ia.height(), ib.height());
            const bool ldr = to == ".bmp";
            for (std::size_t i = 0; i < ia.values().size(); ++i) {
                const float v = ldr ? std::clamp(ia.values()[i], 0.0f, 1.0f) : ia.values()[i];
                // RGBE: 1/256 of the value (its largest channel is smaller than 11); BMP: 1/510.
                ASSERT_NEAR(ib.values()[i], v, ldr ? 0.5 / 255 + 1e-6 : 11.0 / 256) << i;
            }
        }
    }
}

TEST(FormatsCli, StdinAndStdoutWithFormat) {
    test::TempDir tmp;
    const std::string src = test::data_file("hdr/image1.hdr").string();
    for (const std::string format : {"rgbe", "pfm", "bmp", "ppm"}) {
        SCOPED_TRACE(format);
        auto r = run_tool("hdrtone", {"convert", "-", "-", "--format", format}, src);
        ASSERT_EQ(r.status, 0) << r.err;
        const LoadedImage img = decode_image(
            {reinterpret_cast<const unsigned char*>(r.out.data()), r.out.size()}, "<stdout>");
        EXPECT_EQ(img.info.format, format);
        EXPECT_EQ(img.image.width(), 128);
    }
    auto r = run_tool("hdrtone", {"convert", "-", "-"}, src);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--format"), std::string::npos);
}

TEST(FormatsCli, InfoReportsEachFormatsHeaderFields) {
    auto rgbe = run_tool("hdrtone", {"info", test::data_file("hdr/mpi_atrium_3.hdr").string()});
    ASSERT_EQ(rgbe.status, 0) << rgbe.err;
    for (const char* s : {"format: rgbe", "EXPOSURE: 0.2548616 (divided out)", "orientation: -Y 676 +X 1024",
                          "scanline encoding: new-style RLE (676 scanlines)", "FORMAT: 32-bit_rle_rgbe",
                          "header line: pfilt -x 1024 -y 676"})
        EXPECT_NE(rgbe.out.find(s), std::string::npos) << s << "\n" << rgbe.out;
    auto pfm = run_tool("hdrtone", {"info", test::data_file("pfm/reference_be.pfm").string()});
    ASSERT_EQ(pfm.status, 0) << pfm.err;
    for (const char* s : {"format: pfm", "scale: 1", "byte order: big-endian"})
        EXPECT_NE(pfm.out.find(s), std::string::npos) << s << "\n" << pfm.out;
    auto warn = run_tool("hdrtone", {"info", test::data_file("hdr/kiara_1_dawn_1k.hdr").string()});
    // All-zero PRIMARIES (Poly Haven's files) mean "unspecified": no warning, only the field.
    EXPECT_EQ(warn.err, "");
    EXPECT_NE(warn.out.find("PRIMARIES: 0 0 0 0 0 0 0 0 (unspecified: Rec. 709 assumed)"), std::string::npos) << warn.out;
}

TEST(FormatsCli, UnknownExtensionNamesTheSupportedOnes) {
    test::TempDir tmp;
    auto r = run_tool("hdrtone", {"convert", test::data_file("hdr/rgbr4x4.hdr").string(), (tmp / "x.tiff").string()});
    EXPECT_EQ(r.status, 2);
    for (const char* e : {".hdr", ".pic", ".pfm", ".bmp", ".ppm"}) EXPECT_NE(r.err.find(e), std::string::npos) << r.err;
}

TEST(FormatsCli, HdrToLdrFormatWarnsOnceWithTheCount) {
    test::TempDir tmp;
    auto r = run_tool("hdrtone", {"convert", test::data_file("hdr/rgbr4x4.hdr").string(), (tmp / "x.bmp").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(count_lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("values were outside [0, 1] and were clipped for the LDR BMP output"), std::string::npos)
        << r.err;
}

TEST(FormatsCli, InputEncodingSrgbDecodesLdrInputs) {
    test::TempDir tmp;
    test::write_bytes(tmp / "in.ppm", "P3\n1 1\n255\n128 128 128\n");
    auto lin = run_tool("hdrtone", {"convert", (tmp / "in.ppm").string(), (tmp / "lin.pfm").string()});
    auto srgb = run_tool("hdrtone", {"convert", (tmp / "in.ppm").string(), (tmp / "srgb.pfm").string(),
                                     "--input-encoding", "srgb"});
    ASSERT_EQ(lin.status, 0) << lin.err;
    ASSERT_EQ(srgb.status, 0) << srgb.err;
    EXPECT_FLOAT_EQ(read_image(tmp / "lin.pfm").image.at(0, 0)[0], 128.0f / 255);
    EXPECT_NEAR(read_image(tmp / "srgb.pfm").image.at(0, 0)[0], 0.2158605, 1e-6);
    auto bad = run_tool("hdrtone", {"convert", (tmp / "in.ppm").string(), (tmp / "x.pfm").string(),
                                    "--input-encoding", "gamma"});
    EXPECT_EQ(bad.status, 2);
}

}  // namespace
}  // namespace hdrtone
