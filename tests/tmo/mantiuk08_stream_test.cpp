// SPDX-License-Identifier: MIT
// Mantiuk 2008 streamed file to file (tone_map_file: two statistics reads of the rows, then rows
// in, rows out) against the in-memory path (read_image + tone_map + write_image): the same bytes
// on real images, on small and odd sizes, with more bands, the pfstmo statistics and a viewing
// geometry that depends on the image's height; and the whole-image computation's pixels.

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/stream.hpp"
#include "hdrtone/tmo/mantiuk08.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using Options = std::vector<std::pair<const char*, const char*>>;

ParamValues mantiuk08_values(const Options& options) {
    const OperatorSpec& op = *find_operator("mantiuk08");
    ParamValues values = default_values(op);
    for (const auto& [name, value] : options) set_param(op, values, name, value);
    return values;
}

std::string describe(const std::filesystem::path& in, const Options& options, const char* ext) {
    std::string s = in.filename().string() + " " + ext;
    for (const auto& [name, value] : options) s += std::string(" --") + name + " " + value;
    return s;
}

// Streams `in` through mantiuk08 to OUT.ext and writes the in-memory result next to it: the same
// bytes, and three reads of the input (the smallest luminance, the counts, the map).
void expect_streamed_as_in_memory(const std::filesystem::path& in, const Options& options, const char* ext,
                                  const test::TempDir& dir) {
    const std::string tag = describe(in, options, ext);
    const OperatorSpec& op = *find_operator("mantiuk08");
    const ParamValues values = mantiuk08_values(options);
    const WriteOptions write{.range = std::string(ext) == ".pfm" ? Range::hdr : Range::ldr};
    const auto streamed = dir / (std::string("s") + ext), memory = dir / (std::string("m") + ext);
    const std::optional<StreamResult> done = tone_map_file(op, values, in, streamed, {}, write);
    ASSERT_TRUE(done) << tag << ": not streamed";
    EXPECT_EQ(done->passes, 3) << tag;
    write_image(memory, tone_map(op, read_image(in).image, values), write);
    const std::string s = test::read_bytes(streamed), m = test::read_bytes(memory);
    if (s.compare(0, 2, "PF") == 0 && m.compare(0, 2, "Pf") == 0) {
        // A grey result (grey inputs): the row writer writes RGB, "PF", where write_image writes
        // "Pf", as for every streamed operator (README): the same values.
        EXPECT_TRUE(read_image(streamed).image == read_image(memory).image) << tag;
    } else {
        EXPECT_TRUE(s == m) << tag;
    }
}

TEST(Mantiuk08Stream, RealImagesStreamWithTheBytesOfTheInMemoryPath) {
    test::TempDir dir;
    const Options cases[] = {{},
                             {{"ppd", "60"}},
                             {{"ppd", "200"}},
                             {{"ppd", "1600"}},
                             {{"pfstmo-statistics", ""}},
                             {{"viewing-distance", "2"}, {"screen-height", "0.5"}},
                             {{"display", "crt"}, {"contrast", "1.3"}, {"white-y", "20"}}};
    for (const char* name : {"hdr/mpi_atrium_3.hdr", "hdr/kiara_1_dawn_1k.hdr", "hdr/scale.hdr", "exr/Desk.exr",
                             "exr/AllHalfValues.exr", "exr/stripes.exr"}) {
        for (const Options& options : cases) {
            expect_streamed_as_in_memory(test::data_file(name), options, ".pfm", dir);
            if (options.empty()) expect_streamed_as_in_memory(test::data_file(name), options, ".ppm", dir);
        }
    }
}

TEST(Mantiuk08Stream, SmallAndOddSizesStreamWithTheBytesOfTheInMemoryPath) {
    test::TempDir dir;
    const int sizes[][2] = {{37, 1}, {37, 2}, {23, 7}, {41, 31}, {19, 64}, {1, 40}, {1, 1}, {300, 700}};
    for (const auto& [w, h] : sizes) {
        const auto in = dir / ("in_" + std::to_string(w) + "x" + std::to_string(h) + ".pfm");
        write_image(in, make_sample_scene(w, h));
        for (const char* ppd : {"30", "60", "200", "1600"}) {
            expect_streamed_as_in_memory(in, {{"ppd", ppd}}, ".pfm", dir);
            expect_streamed_as_in_memory(in, {{"ppd", ppd}, {"pfstmo-statistics", ""}}, ".pfm", dir);
        }
    }
}

// The in-memory path itself (the split over one band) against the whole-image computation of
// the library (conditional_density, then the curve applied to the image).
TEST(Mantiuk08Stream, TheSplitHasThePixelsOfTheWholeImageComputation) {
    for (const char* name : {"hdr/mpi_atrium_3.hdr", "hdr/kiara_1_dawn_1k.hdr"}) {
        const Image img = read_image(test::data_file(name)).image;
        const OperatorSpec& op = *find_operator("mantiuk08");
        const double screen = 0.5, distance = 2;
        const Image split = tone_map(op, img, mantiuk08_values({{"viewing-distance", "2"}, {"screen-height", "0.5"}}));
        const tmo::Mantiuk08Params p{.pixels_per_degree = tmo::pixels_per_degree(img.height(), screen, distance)};
        EXPECT_TRUE(split == tmo::mantiuk08(img, p)) << name;
    }
}

// --max-memory is checked against the band and mantiuk08's windows, which grow with the width and
// the bands (4 at 30 pixels per degree, 9 at 1600: windows of 4 * 256 + 1 rows), not the height.
TEST(Mantiuk08Stream, MaxMemoryCountsTheWindows) {
    test::TempDir dir;
    const auto in = dir / "wide.hdr";
    write_image(in, make_sample_scene(6000, 600));
    const OperatorSpec& op = *find_operator("mantiuk08");
    ReadOptions read;
    read.max_memory = 60 << 20;
    read.bytes_per_pixel = 80;  // the whole image would need 288 MB
    EXPECT_TRUE(tone_map_file(op, mantiuk08_values({}), in, dir / "a.ppm", read, {.range = Range::ldr}));
    try {
        tone_map_file(op, mantiuk08_values({{"ppd", "1600"}}), in, dir / "b.ppm", read, {.range = Range::ldr});
        ADD_FAILURE() << "9 bands' windows 6000 pixels wide fit in 60 MiB";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("streaming rows 6000 pixels wide needs about"), std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "b.ppm"));
}

}  // namespace
}  // namespace hdrtone
