// SPDX-License-Identifier: MIT
// Every warning line the tools print starts with the program and names the file it is about:
// readers' warnings (RGBE header values ignored, bytes after the raster, values beyond the float
// range), writers' (values clipped for an LDR file, NaN written as 0: the output's name is added
// by the CLI) and the commands' own (invalid input values).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::run_tool;
using test::TempDir;

// Every line of `err` is "PROGRAM: warning: FILE: ..." with FILE one of `files`; there is at
// least one line and each file named appears at least once.
void expect_warnings_name(const std::string& err, const std::string& program, const std::vector<std::string>& files) {
    std::istringstream lines(err);
    std::string line;
    std::vector<bool> named(files.size());
    int count = 0;
    while (std::getline(lines, line)) {
        ++count;
        const std::string prefix = program + ": warning: ";
        ASSERT_EQ(line.rfind(prefix, 0), 0u) << line;
        bool found = false;
        for (std::size_t i = 0; i < files.size(); ++i)
            if (line.compare(prefix.size(), files[i].size() + 2, files[i] + ": ") == 0) found = named[i] = true;
        EXPECT_TRUE(found) << "no file named first in: " << line;
    }
    EXPECT_GT(count, 0) << "no warning printed";
    for (std::size_t i = 0; i < files.size(); ++i) EXPECT_TRUE(named[i]) << files[i] << " not named in:\n" << err;
}

TEST(WarningsCli, ReadersNameTheInput) {
    TempDir dir;
    // RGBE: an unusable EXPOSURE, then a usable tiny one that overflows; bytes after the raster.
    const std::string hdr = (dir / "odd.hdr").string();
    test::write_bytes(hdr, std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nEXPOSURE=abc\nEXPOSURE=1e-45\n\n-Y 1 +X 2\n") +
                               std::string("\x80\x80\x80\x88", 4) + std::string(4, '\0') + "junk");
    auto r = run_tool("hdrtone", {"convert", hdr, (dir / "odd.pfm").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone convert", {hdr});
    EXPECT_NE(r.err.find("EXPOSURE=abc"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("beyond the largest float"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bytes after the last scanline"), std::string::npos) << r.err;
    // HDR PPM with #MAX beyond the float range, through an operator.
    const std::string ppm = (dir / "huge.ppm").string();
    test::write_bytes(ppm, "P3\n#MAX=1e300\n2 1\n1000\n0 0 0 1 1000 1\n");
    r = run_tool("hdrtone", {"clamp", ppm, (dir / "huge.png").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone clamp", {ppm});
}

TEST(WarningsCli, WritersAndCommandsNameTheirFile) {
    TempDir dir;
    Image img(12, 12);
    for (std::size_t k = 0; k < img.values().size(); ++k) img.values()[k] = 0.1f * static_cast<float>(k % 30);
    img.values()[5] = std::numeric_limits<float>::quiet_NaN();
    // By hand: write_image never writes a NaN.
    const std::string in = (dir / "in.pfm").string();
    test::write_bytes(in, "PF\n12 12\n-1\n" + std::string(reinterpret_cast<const char*>(img.values().data()),
                                                          img.values().size() * sizeof(float)));
    // NaN written as 0 (convert keeps values), values clipped for an LDR output.
    const std::string out = (dir / "out.ppm").string(), bmp = (dir / "out.bmp").string();
    auto r = run_tool("hdrtone", {"convert", in, out});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone convert", {out});
    r = run_tool("hdrtone", {"convert", in, bmp});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone convert", {bmp});
    // The operator's and the sheet's count of invalid input values name the input.
    r = run_tool("hdrtone", {"reinhard02", in, (dir / "r.png").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone reinhard02", {in});
    Image wide(128, 64);
    for (std::size_t k = 0; k < wide.values().size(); ++k) wide.values()[k] = 0.01f * static_cast<float>(k % 97);
    wide.values()[7] = -1;
    const std::string wide_in = (dir / "wide.pfm").string();
    write_image(wide_in, wide);
    r = run_tool("hdrtone", {"sheet", wide_in, (dir / "s.png").string(), "--ops", "clamp", "--width", "64"});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone sheet", {wide_in});
    // Writing to stdout: the warning calls it <stdout>.
    r = run_tool("hdrtone", {"convert", in, "-", "--format", "pfm"});
    ASSERT_EQ(r.status, 0) << r.err;
    expect_warnings_name(r.err, "hdrtone convert", {"<stdout>"});
}

}  // namespace
}  // namespace hdrtone
