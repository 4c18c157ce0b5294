// SPDX-License-Identifier: MIT
// hdrtone sheet: the sheet's size follows --columns, --width and the number of operators; every
// panel is what `hdrtone OP` makes of the downscaled input and is labelled with the operator's
// name and the TMQI of that panel; errors exit 2 (1 for files) naming what was wrong and leave
// no output; an operator out of memory gets a grey panel. Also the area downscale and the layout.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/bitmap_font.hpp"
#include "cli/sheet.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/tmqi.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using cli::SheetLayout;
using test::read_bytes;
using test::run_tool;
using test::TempDir;

// A smooth HDR gradient with a bright spot, width x height, values 0.01 .. ~200.
Image gradient(int width, int height) {
    Image img(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const float r = std::hypot(x - width * 0.7f, y - height * 0.3f);
            const float v = 0.01f + 3.0f * x / width + 200.0f / (1 + r * r);
            auto p = img.at(x, y);
            p[0] = v, p[1] = v * (0.5f + 0.5f * y / height), p[2] = v * 0.7f;
        }
    return img;
}

// The label line `line` of panel i as it must look: `text` in the font's ink on the background,
// cut to the whole glyphs that fit in the panel's width.
void expect_label(const Image& sheet, const SheetLayout& l, std::size_t i, int line, std::string text) {
    text.resize(std::min<std::size_t>(text.size(), (l.panel_width / l.scale + 1) / cli::glyph_advance));
    const int x0 = l.panel_x(i), y0 = l.label_y(i, line);
    Image expected(l.panel_width, cli::line_height * l.scale);
    for (float& v : expected.values()) v = std::round(0.12f * 255) / 255;
    cli::draw_text(expected, 0, 0, text, l.scale, {std::round(0.95f * 255) / 255, std::round(0.95f * 255) / 255, std::round(0.95f * 255) / 255});
    int lit = 0, differing = 0;
    for (int y = 0; y < expected.height(); ++y)
        for (int x = 0; x < expected.width(); ++x) {
            if (sheet.at(x0 + x, y0 + y)[0] > 0.5f) ++lit;
            for (int c = 0; c < 3; ++c) differing += std::abs(sheet.at(x0 + x, y0 + y)[c] - expected.at(x, y)[c]) > 1e-6f;
        }
    EXPECT_GT(lit, 0) << "panel " << i << " line " << line << " is blank";
    EXPECT_EQ(differing, 0) << "panel " << i << " line " << line << " is not \"" << text << "\"";
}

TEST(AreaDownscale, BlockMeansForIntegerFactorsAndTheMeanKeptOtherwise) {
    const Image img = gradient(60, 36);
    const Image half = cli::area_downscale(img, 30, 18);
    const Image expected = test::downscale(img, 2);
    for (std::size_t k = 0; k < half.values().size(); ++k)
        ASSERT_NEAR(half.values()[k], expected.values()[k], 1e-5f * expected.values()[k]) << "value " << k;
    // 60 -> 25, 36 -> 17: partly covered pixels are weighted, so the image's mean is kept.
    const Image odd = cli::area_downscale(img, 25, 17);
    for (int c = 0; c < 3; ++c) {
        double in = 0, out = 0;
        for (std::size_t k = c; k < img.values().size(); k += 3) in += img.values()[k];
        for (std::size_t k = c; k < odd.values().size(); k += 3) out += odd.values()[k];
        EXPECT_NEAR(out / odd.pixel_count(), in / img.pixel_count(), 1e-5 * in / img.pixel_count()) << "channel " << c;
    }
    // The same size is the identity; enlarging is refused.
    EXPECT_TRUE(cli::area_downscale(img, 60, 36) == img);
    EXPECT_THROW(cli::area_downscale(img, 61, 36), std::invalid_argument);
}

TEST(SheetLayout, SizeFromColumnsWidthAndPanels) {
    const SheetLayout l = cli::sheet_layout(240, 120, 4, 10);
    EXPECT_EQ(l.columns, 4);
    EXPECT_EQ(l.rows, 3);
    EXPECT_EQ(l.scale, 1);
    EXPECT_EQ(l.width(), 4 * 240 + 5 * 4);
    EXPECT_EQ(l.height(), 3 * (120 + 23) + 4 * 4);
    EXPECT_EQ(l.panel_x(5), 4 + 240 + 4);
    EXPECT_EQ(l.panel_y(5), 4 + 120 + 23 + 4);
    // Fewer panels than columns: only as many columns as panels. Wide panels: a larger font.
    const SheetLayout wide = cli::sheet_layout(400, 100, 6, 2);
    EXPECT_EQ(wide.columns, 2);
    EXPECT_EQ(wide.rows, 1);
    EXPECT_EQ(wide.scale, 2);
    EXPECT_EQ(wide.width(), 2 * 400 + 3 * 8);
    EXPECT_EQ(wide.height(), 100 + 46 + 2 * 8);
}

TEST(SheetCli, SizeFollowsColumnsWidthAndOps) {
    TempDir dir;
    const std::string in = (dir / "in.pfm").string(), out = (dir / "sheet.png").string();
    write_image(in, gradient(256, 128));
    auto r = run_tool("hdrtone", {"sheet", in, out, "--ops", "clamp,gamma,reinhard02,drago03", "--columns", "3",
                                  "--width", "64"});
    ASSERT_EQ(r.status, 0) << r.err;
    Image sheet = read_image(out).image;
    EXPECT_EQ(sheet.width(), 3 * 64 + 4 * 4);
    EXPECT_EQ(sheet.height(), 2 * (32 + 23) + 3 * 4);
    // Every operator by default, in registry order: rows of 5.
    r = run_tool("hdrtone", {"sheet", in, out, "--columns=5", "--width=100"});
    ASSERT_EQ(r.status, 0) << r.err;
    sheet = read_image(out).image;
    const int n = static_cast<int>(operators().size());
    EXPECT_EQ(sheet.width(), std::min(n, 5) * 100 + (std::min(n, 5) + 1) * 4);
    EXPECT_EQ(sheet.height(), (n + 4) / 5 * (50 + 23) + ((n + 4) / 5 + 1) * 4);
    const SheetLayout l = cli::sheet_layout(100, 50, 5, operators().size());
    for (std::size_t i = 0; i < operators().size(); ++i) expect_label(sheet, l, i, 0, std::string(operators()[i]->name));
}

// Every operator's panel against `hdrtone OP` on the 4x-downscaled real image (1024x512 ->
// 256x128, block means by test::downscale), and its label against the name and the TMQI of that run.
// Tolerance: one code value (the downscale's sums may round the last float bit differently),
// on at most 0.5% of the values.
TEST(SheetCli, PanelsAreTheOperatorsOnTheDownscaledInputLabelledWithTheirScore) {
    TempDir dir;
    const std::string hdr = test::data_file("hdr/empty_warehouse_01_1k.hdr").string();
    const Image full = read_image(hdr).image;
    ASSERT_EQ(full.width(), 1024);
    ASSERT_EQ(full.height(), 512);
    const Image small = test::downscale(full, 4);
    const std::string small_path = (dir / "small.pfm").string(), out = (dir / "sheet.png").string();
    write_image(small_path, small);
    const auto r = run_tool("hdrtone", {"sheet", hdr, out, "--width", "256", "--columns", "4"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const Image sheet = read_image(out).image;
    const SheetLayout l = cli::sheet_layout(256, 128, 4, operators().size());
    ASSERT_EQ(sheet.width(), l.width());
    ASSERT_EQ(sheet.height(), l.height());
    for (std::size_t i = 0; i < operators().size(); ++i) {
        const std::string name(operators()[i]->name);
        const std::string alone = (dir / (name + ".png")).string();
        const auto run = run_tool("hdrtone", {name, small_path, alone});
        ASSERT_EQ(run.status, 0) << run.err;
        const Image expected = read_image(alone).image;
        int off = 0, far = 0;
        for (int y = 0; y < 128; ++y)
            for (int x = 0; x < 256; ++x)
                for (int c = 0; c < 3; ++c) {
                    const float d = std::abs(sheet.at(l.panel_x(i) + x, l.panel_y(i) + y)[c] - expected.at(x, y)[c]);
                    off += d > 0.5f / 255;
                    far += d > 1.5f / 255;
                }
        EXPECT_EQ(far, 0) << name << ": values more than one code value from hdrtone " << name;
        EXPECT_LE(off, 3 * 256 * 128 / 200) << name;
        char score[32];
        std::snprintf(score, sizeof score, "TMQI %.3f", tmqi(small, expected).q);
        expect_label(sheet, l, i, 0, name);
        expect_label(sheet, l, i, 1, score);
    }
}

// An operator that runs out of memory gets a grey panel labelled "failed" and a warning; the
// others are drawn. Under `ulimit -v 200000` (KiB) with one thread, mantiuk06 cannot tone-map a
// 2048x1024 panel (it needs ~270 MB in all) while clamp can.
TEST(SheetCli, AnOperatorOutOfMemoryGetsAGreyPanel) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "ulimit -v does not work with AddressSanitizer's shadow memory";
#else
    TempDir dir;
    const std::string in = (dir / "big.pfm").string(), out = (dir / "sheet.png").string(),
                      err = (dir / "err.txt").string();
    ASSERT_EQ(run_tool("hdrtone", {"tile", test::data_file("hdr/empty_warehouse_01_1k.hdr").string(), in, "--width",
                                   "2048", "--height", "1024"})
                  .status,
              0);
    const std::string command = "ulimit -v 200000; exec '" + (test::bin_dir() / "hdrtone").string() + "' sheet '" + in +
                                "' '" + out + "' --width 2048 --ops clamp,mantiuk06 --threads 1 2>'" + err + "'";
    const int status = std::system(("bash -c \"" + command + "\"").c_str());
    const std::string warnings = read_bytes(err);
    ASSERT_EQ(status, 0) << warnings;
    EXPECT_EQ(warnings, "hdrtone sheet: warning: " + in + ": mantiuk06 failed (out of memory); its panel is grey\n");
    const Image sheet = read_image(out).image;
    const SheetLayout l = cli::sheet_layout(2048, 1024, 4, 2);
    ASSERT_EQ(sheet.width(), l.width());
    int grey[2] = {0, 0};
    for (std::size_t i = 0; i < 2; ++i)
        for (int y = 0; y < 1024; y += 7)
            for (int x = 0; x < 2048; x += 7) grey[i] += sheet.at(l.panel_x(i) + x, l.panel_y(i) + y)[1] == 128.0f / 255;
    EXPECT_LT(grey[0], 1000) << "clamp's panel looks grey";
    EXPECT_EQ(grey[1], (1024 / 7 + 1) * (2048 / 7 + 1)) << "mantiuk06's panel is not all grey";
    expect_label(sheet, l, 1, 0, "mantiuk06");
    expect_label(sheet, l, 1, 1, "failed");
#endif
}

TEST(SheetCli, ErrorsNameWhatWasWrongAndWriteNothing) {
    TempDir dir;
    const std::string in = (dir / "in.pfm").string(), out = (dir / "sheet.png").string();
    write_image(in, gradient(128, 64));
    test::write_bytes(out, "keep me");
    auto expect_error = [&](std::vector<std::string> args, int status, const std::string& mention) {
        args.insert(args.begin(), "sheet");
        const auto r = run_tool("hdrtone", args);
        EXPECT_EQ(r.status, status) << r.err;
        EXPECT_EQ(r.err.rfind("hdrtone sheet: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(mention), std::string::npos) << "expected \"" << mention << "\" in: " << r.err;
        EXPECT_EQ(read_bytes(out), "keep me") << r.err;
    };
    expect_error({in, out, "--ops", "clamp,nosuchop"}, 2, "\"nosuchop\"");
    expect_error({in, out, "--columns", "0"}, 2, "--columns");
    expect_error({in, out, "--columns", "2x"}, 2, "--columns");
    expect_error({in, out, "--width", "32"}, 2, "--width");
    expect_error({in, out, "--width", "200"}, 2, "wider than " + in);
    expect_error({in, out, "--bogus"}, 2, "--bogus");
    expect_error({in}, 2, "usage: hdrtone sheet IN OUT");
    expect_error({(dir / "missing.hdr").string(), out}, 1, "missing.hdr");
    expect_error({in, in}, 2, "is the input file");
    EXPECT_EQ(read_bytes(out), "keep me");
    // Too flat for TMQI: 64x8 panels.
    const std::string flat = (dir / "flat.pfm").string();
    write_image(flat, gradient(512, 64));
    expect_error({flat, out, "--width", "64"}, 2, "11x11");
    // An unknown extension is refused before any work.
    const auto r = run_tool("hdrtone", {"sheet", in, (dir / "sheet.xyz").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "sheet.xyz"));
}

TEST(SheetCli, HelpSaysThePanelsScore) {
    const auto r = run_tool("hdrtone", {"sheet", "--help"});
    ASSERT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("the panel's score"), std::string::npos) << r.out;
    const auto list = run_tool("hdrtone", {"help"});
    EXPECT_NE(list.out.find("sheet"), std::string::npos) << list.out;
}

}  // namespace
}  // namespace hdrtone
