// SPDX-License-Identifier: MIT
// hdrtone's OpenEXR reader against OpenEXR's own library (tests/exr_reference, built when
// Debian's libopenexr-dev is installed: scripts/deps.sh), on files made at test time by OpenCV
// (every compression, HALF and FLOAT), OpenEXR's tools (exrmaketiled, exrmultipart, exrstdattr)
// and the reference program (layers, data-window offsets, line order, UINT, luminance/chroma,
// chromaticities); and hdrtone's written files read back by OpenEXR, exrheader and OpenCV.
// Exact comparisons are bit for bit; luminance/chroma within half precision.

#include <gtest/gtest.h>

#include <fstream>

#include "exr_support.hpp"
#include "hdrtone/error.hpp"
#include "io/formats.hpp"
#include "io/half.hpp"

namespace hdrtone {
namespace {

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::filesystem::path reference() {
    const auto p = test::bin_dir() / "exr_reference";
    if (!std::filesystem::exists(p))
        throw std::runtime_error(p.string() + " is missing: install libopenexr-dev (scripts/deps.sh) and re-run cmake");
    return p;
}

Image read_pfm_file(const std::filesystem::path& p) {
    const std::string bytes = test::read_bytes(p);
    return io::read_pfm({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, p.string(), {}).image;
}

// OpenEXR's decode of `exr` (extra arguments: --part N, --layer L, --rgba).
Image openexr_decode(const test::TempDir& dir, const std::filesystem::path& exr, const std::string& args = "") {
    const auto out = dir / (exr.stem().string() + "_ref.pfm");
    const int status = test::shell(q(reference()) + " decode " + q(exr) + " " + q(out) + " " + args);
    if (status != 0) throw std::runtime_error("exr_reference decode failed on " + exr.string());
    return read_pfm_file(out);
}

void make(const std::filesystem::path& out, const std::string& kind, const std::string& compression = "zip") {
    ASSERT_EQ(test::shell(q(reference()) + " make " + kind + " " + q(out) + " " + compression), 0) << kind;
}

ReadOptions keep() {
    ReadOptions o;
    o.keep_primaries = true;
    return o;
}

// OpenCV writes a 61 x 43 colour test image (or grey with grey = true) as EXR.
void opencv_write(const std::filesystem::path& out, int compression, bool half, bool grey = false) {
    const auto script = out.parent_path() / "write.py";
    std::ofstream(script) << "import sys, numpy as np, cv2\n"
                             "h, w = 43, 61\n"
                             "y, x = np.mgrid[0:h, 0:w].astype(np.float32)\n"
                             "img = np.dstack([0.5 + 0.4*np.sin(0.2*x), 0.3 + 0.2*np.cos(0.15*y), (x*y) / 400.0]).astype(np.float32)\n"
                             "img[3, 5] = [1000.0, -2.5, 1e-6]\n"
                             "if sys.argv[4] == '1': img = img[:, :, 0].copy()\n"
                             "t = cv2.IMWRITE_EXR_TYPE_HALF if sys.argv[3] == '1' else cv2.IMWRITE_EXR_TYPE_FLOAT\n"
                             "ok = cv2.imwrite(sys.argv[1], img, [cv2.IMWRITE_EXR_TYPE, t, cv2.IMWRITE_EXR_COMPRESSION, int(sys.argv[2])])\n"
                             "sys.exit(0 if ok else 1)\n";
    ASSERT_EQ(test::shell("OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 " + q(script) + " " + q(out) + " " +
                          std::to_string(compression) + " " + (half ? "1" : "0") + " " + (grey ? "1" : "0")),
              0);
}

// Ours against OpenEXR's, skipping only while the codec is not built into this branch.
void compare(const test::TempDir& dir, const std::filesystem::path& exr, const ReadOptions& options, double tol,
             const std::string& ref_args = "") {
    const Image want = openexr_decode(dir, exr, ref_args);
    LoadedImage got;
    try {
        got = test::read_exr_file(exr, options);
    } catch (const Error& e) {
        if (std::string(e.what()).find("not built") != std::string::npos) GTEST_SKIP() << e.what();
        throw;
    }
    test::expect_images_match(got.image, want, tol, exr.filename().string() + " " + ref_args);
}

class SharedData : public testing::TestWithParam<std::string> {};

TEST_P(SharedData, MatchesOpenEXR) {
    test::TempDir dir;
    // Flowers is a luminance/chroma file (Y, RY, BY 2x2): compared with RgbaInputFile's
    // reconstruction within two half steps, as LuminanceChromaWithinHalfPrecision explains.
    if (GetParam() == "Flowers.exr") return compare(dir, test::data_file("exr/" + GetParam()), keep(), 2.0 / 1024, "--rgba");
    compare(dir, test::data_file("exr/" + GetParam()), keep(), 0);
}

INSTANTIATE_TEST_SUITE_P(Exr, SharedData,
                         testing::Values("AllHalfValues.exr", "BrightRings.exr", "Cannon.exr", "Carrots.exr", "Desk.exr",
                                         "Flowers.exr", "KernerEnvLatLong.exr", "MtTamWest.exr", "WideFloatRange.exr",
                                         "stripes.exr"),
                         [](const auto& info) { return info.param.substr(0, info.param.find('.')); });

const char* const compression_names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a"};

class OpenCvFiles : public testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(OpenCvFiles, MatchOpenEXR) {
    const auto [compression, half] = GetParam();
    test::TempDir dir;
    for (bool grey : {false, true}) {
        const auto exr = dir / (std::string(compression_names[compression]) + (grey ? "_grey" : "") + ".exr");
        opencv_write(exr, compression, half, grey);
        compare(dir, exr, keep(), 0);
    }
}

INSTANTIATE_TEST_SUITE_P(Exr, OpenCvFiles, testing::Combine(testing::Range(0, 8), testing::Bool()),
                         [](const auto& info) {
                             return std::string(compression_names[std::get<0>(info.param)]) +
                                    (std::get<1>(info.param) ? "_half" : "_float");
                         });

TEST(ExrReference, TiledOneLevelMipmapRipmap) {
    test::TempDir dir;
    const auto src = dir / "src.exr";
    opencv_write(src, 3, true);
    int n = 0;
    for (const std::string opts : {"-o -t 16 16", "-o -t 64 8 -z none", "-m -t 16 16", "-m -u -t 8 32 -z rle", "-r -t 16 16",
                                   "-r -u -t 7 5 -z zip"}) {
        const auto tiled = dir / ("tiled" + std::to_string(n++) + ".exr");
        ASSERT_EQ(test::shell("exrmaketiled " + opts + " " + q(src) + " " + q(tiled) + " > /dev/null"), 0) << opts;
        SCOPED_TRACE(opts);
        compare(dir, tiled, keep(), 0);
    }
}

TEST(ExrReference, TiledPiz) {
    test::TempDir dir;
    const auto src = dir / "src.exr", tiled = dir / "tiled.exr";
    opencv_write(src, 3, true);
    ASSERT_EQ(test::shell("exrmaketiled -m -t 16 16 -z piz " + q(src) + " " + q(tiled) + " > /dev/null"), 0);
    compare(dir, tiled, keep(), 0);
}

TEST(ExrReference, MultiPartByIndexNameAndDefault) {
    test::TempDir dir;
    const auto a = dir / "a.exr", b = dir / "b.exr", multi = dir / "multi.exr";
    make(a, "layered", "zip");
    make(b, "window", "rle");
    ASSERT_EQ(test::shell("exrmultipart -combine -i " + q(a) + "::first " + q(b) + "::second -o " + q(multi) + " -override 1 > /dev/null"), 0);
    compare(dir, multi, keep(), 0, "--part 0");
    ReadOptions second = keep();
    second.exr.part = "1";
    compare(dir, multi, second, 0, "--part 1");
    second.exr.part = "second";
    compare(dir, multi, second, 0, "--part 1");
    // A first part without colour (depth only) is passed over for the first part with RGB.
    const auto depth = dir / "depth.exr", multi2 = dir / "multi2.exr";
    make(depth, "depth");
    ASSERT_EQ(test::shell("exrmultipart -combine -i " + q(depth) + "::depth " + q(b) + "::colour -o " + q(multi2) + " -override 1 > /dev/null"), 0);
    compare(dir, multi2, keep(), 0, "--part 1");
    ReadOptions zero = keep();
    zero.exr.part = "0";
    EXPECT_THROW(test::read_exr_file(multi2, zero), Error);  // asked for, and has no R, G, B or Y
    ReadOptions bad = keep();
    bad.exr.part = "third";
    EXPECT_THROW(test::read_exr_file(multi, bad), Error);
    bad.exr.part = "2";
    EXPECT_THROW(test::read_exr_file(multi, bad), Error);
}

TEST(ExrReference, LayersWindowsLineOrderTypes) {
    test::TempDir dir;
    for (const char* compression : {"none", "zip", "rle"}) {
        SCOPED_TRACE(compression);
        const auto layered = dir / "layered.exr";
        make(layered, "layered", compression);
        compare(dir, layered, keep(), 0);
        ReadOptions albedo = keep();
        albedo.exr.layer = "Albedo";
        compare(dir, layered, albedo, 0, "--layer Albedo");
        ReadOptions missing = keep();
        missing.exr.layer = "Normal";
        EXPECT_THROW(test::read_exr_file(layered, missing), Error);
        const auto blender = dir / "blender.exr";
        make(blender, "blender", compression);
        compare(dir, blender, keep(), 0, "--layer ViewLayer.Combined");  // the default: the first layer with RGB
        for (const char* kind : {"window", "decreasing", "uint", "float"}) {
            const auto f = dir / (std::string(kind) + ".exr");
            make(f, kind, compression);
            SCOPED_TRACE(kind);
            compare(dir, f, keep(), 0);
        }
    }
}

TEST(ExrReference, DisplayWindowHasZerosOutsideTheData) {
    test::TempDir dir;
    const auto f = dir / "window.exr";
    make(f, "window");
    const Image data = openexr_decode(dir, f);  // data window (-5, 7) - (61, 51)
    ReadOptions o = keep();
    o.exr.display_window = true;
    const Image shown = test::read_exr_file(f, o).image;  // display window (-10, 0) - (80, 60)
    ASSERT_EQ(shown.width(), 91);
    ASSERT_EQ(shown.height(), 61);
    for (int y = 0; y < 61; ++y)
        for (int x = 0; x < 91; ++x) {
            const int dx = x - 10 + 5 + 0, dy = y - 7;  // display (x - 10, y) is data (x - 10 + 5, y - 7)
            const bool inside = dx >= 0 && dx < data.width() && dy >= 0 && dy < data.height();
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(shown.at(x, y)[c], inside ? data.at(dx, dy)[c] : 0.0f) << x << " " << y;
        }
}

TEST(ExrReference, LuminanceChromaWithinHalfPrecision) {
    test::TempDir dir;
    for (const char* kind : {"yc", "yc-edges"}) {
        for (const char* compression : {"none", "zip", "piz"}) {
            const auto f = dir / (std::string(kind) + ".exr");
            make(f, kind, compression);
            SCOPED_TRACE(std::string(kind) + " " + compression);
            // OpenEXR rounds each step to half (its Rgba is half); we compute in float. Within
            // two half steps everywhere: edges of the image (the filter's padding) and sharp
            // saturated edges (ringing, and the saturation clamp) included.
            compare(dir, f, keep(), 2.0 / 1024, "--rgba");
        }
    }
}

TEST(ExrReference, ChromaticitiesConvertToRec709) {
    test::TempDir dir;
    const auto f = dir / "chroma.exr";
    make(f, "chroma");
    const Image raw = openexr_decode(dir, f);
    const Image kept = test::read_exr_file(f, keep()).image;
    test::expect_images_match(kept, raw, 0, "keep_primaries");
    const Image converted = test::read_exr_file(f).image;
    const Chromaticities c{0.7347f, 0.2653f, 0.0f, 1.0f, 0.0001f, -0.077f, 1.0f / 3, 1.0f / 3};
    const auto m = to_rec709(c);
    ASSERT_TRUE(m.has_value());
    Image want = raw;
    apply_matrix(want, *m);
    test::expect_images_match(converted, want, 1e-5, "converted");
    // The white of the file (R = G = B) becomes D65 white (R = G = B) through Bradford.
    const auto white = to_rec709(c).value();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(white[i][0] + white[i][1] + white[i][2], 1.0, 1e-4);
    // exrstdattr's chromaticities on a Rec. 709 file are applied too.
    const auto src = dir / "src.exr", tagged = dir / "tagged.exr";
    opencv_write(src, 3, false);
    ASSERT_EQ(test::shell("exrstdattr -chromaticities 0.7347 0.2653 0.0 1.0 0.0001 -0.077 0.33333333 0.33333333 " + q(src) + " " +
                          q(tagged)),
              0);
    Image want2 = openexr_decode(dir, tagged);
    apply_matrix(want2, *m);
    test::expect_images_match(test::read_exr_file(tagged).image, want2, 1e-5, "exrstdattr");
}

class Written : public testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(Written, ReadBackByOpenEXRAndOpenCV) {
    const auto [compression, half] = GetParam();
    test::TempDir dir;
    Image img(77, 53);
    for (int y = 0; y < 53; ++y)
        for (int x = 0; x < 77; ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = (0.3f + 0.5f * c) * std::sin(0.1f * x + 0.2f * y + c) + 0.1f * c;
    img.at(4, 4)[1] = 70000.0f;  // HALF: infinity
    const ExrWriteOptions o{.compression = static_cast<ExrWriteOptions::Compression>(compression),
                            .type = half ? ExrWriteOptions::PixelType::half : ExrWriteOptions::PixelType::float32};
    std::vector<unsigned char> bytes;
    try {
        bytes = test::exr_bytes(img, o);
    } catch (const UsageError& e) {
        if (std::string(e.what()).find("not built") != std::string::npos) GTEST_SKIP() << e.what();
        throw;
    }
    const auto f = dir / "ours.exr";
    test::write_bytes(f, std::string(bytes.begin(), bytes.end()));
    Image want = img;
    if (half)  // rounded to nearest even; beyond the half range saturated to +-65504
        for (float& v : want.values())
            v = io::half_to_float(io::float_to_half(std::fabs(v) > 65504.0f ? std::copysign(65504.0f, v) : v));
    test::expect_images_match(openexr_decode(dir, f), want, 0, "OpenEXR");
    EXPECT_EQ(test::shell("exrheader " + q(f) + " > /dev/null"), 0);
    const auto script = dir / "read.py", pfm = dir / "cv.pfm";
    std::ofstream(script) << "import sys, cv2\n"
                             "img = cv2.imread(sys.argv[1], cv2.IMREAD_UNCHANGED)\n"
                             "sys.exit(0 if img is not None and cv2.imwrite(sys.argv[2], img) else 1)\n";
    ASSERT_EQ(test::shell("OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 " + q(script) + " " + q(f) + " " + q(pfm)), 0);
    test::expect_images_match(read_pfm_file(pfm), want, 0, "OpenCV");
}

// Sizes against OpenEXR's own writer (through OpenCV) for the same pixels, compression and type.
TEST(ExrReference, WrittenSizesAreWithinTenPercentOfOpenEXR) {
    test::TempDir dir;
    const auto src = test::data_file("exr/KernerEnvLatLong.exr");
    const LoadedImage loaded = test::read_exr_file(src, keep());
    const auto script = dir / "sizes.py";
    std::ofstream(script) << "import sys, cv2\n"
                             "img = cv2.imread(sys.argv[1], cv2.IMREAD_UNCHANGED)[:, :, :3].copy()\n"
                             "for c in range(4):\n"
                             "    for t, tn in ((cv2.IMWRITE_EXR_TYPE_HALF, 'half'), (cv2.IMWRITE_EXR_TYPE_FLOAT, 'float')):\n"
                             "        cv2.imwrite('%s/cv_%d_%s.exr' % (sys.argv[2], c, tn), img,\n"
                             "                    [cv2.IMWRITE_EXR_TYPE, t, cv2.IMWRITE_EXR_COMPRESSION, c])\n";
    ASSERT_EQ(test::shell("OPENCV_IO_ENABLE_OPENEXR=1 /usr/bin/python3 " + q(script) + " " + q(src) + " " + q(dir.path())), 0);
    for (int c = 0; c < 4; ++c) {
        for (bool half : {true, false}) {
            const std::string name = std::string(compression_names[c]) + (half ? "_half" : "_float");
            const auto theirs = std::filesystem::file_size(dir / ("cv_" + std::to_string(c) + (half ? "_half" : "_float") + ".exr"));
            const auto ours = test::exr_bytes(loaded.image, {.compression = static_cast<ExrWriteOptions::Compression>(c),
                                                             .type = half ? ExrWriteOptions::PixelType::half
                                                                          : ExrWriteOptions::PixelType::float32})
                                  .size();
            std::cout << "  " << name << ": hdrtone " << ours << " bytes, OpenEXR " << theirs << " bytes ("
                      << 100.0 * static_cast<double>(ours) / static_cast<double>(theirs) << " %)\n";
            EXPECT_LE(static_cast<double>(ours), 1.10 * static_cast<double>(theirs)) << name;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Exr, Written, testing::Combine(testing::Range(0, 5), testing::Bool()), [](const auto& info) {
    return std::string(compression_names[std::get<0>(info.param)]) + (std::get<1>(info.param) ? "_half" : "_float");
});

}  // namespace
}  // namespace hdrtone
