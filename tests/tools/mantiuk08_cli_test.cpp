// SPDX-License-Identifier: MIT
// hdrtone mantiuk08 / hdrtone-mantiuk08 from the command line: the curve table goes to stderr,
// so an image written to stdout (OUT = -) stays clean; the plot is written as an image.

#include <gtest/gtest.h>

#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone::test {
namespace {

TEST(Mantiuk08Cli, PrintCurveGoesToStderrWhenTheImageGoesToStdout) {
    const std::string in = data_file("ppm/kiara_1_dawn_1k.ppm").string();
    RunResult r =
        run_tool("hdrtone", {"mantiuk08", in, "-", "--format", "ppm", "--binary", "--print-curve"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.substr(0, 2), "P6");
    EXPECT_NE(r.err.find("# Mantiuk08 tone curve"), std::string::npos);
    EXPECT_EQ(r.out.find("Mantiuk08"), std::string::npos);
}

TEST(Mantiuk08Cli, OwnExecutableWritesImageAndPlot) {
    TempDir dir;
    const std::string in = data_file("ppm/mpi_atrium_3.ppm").string();
    RunResult r =
        run_tool("hdrtone-mantiuk08", {in, (dir / "out.ppm").string(), "--display", "lcd_bright",
                                       "--plot-curve", (dir / "curve.ppm").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_image(dir / "out.ppm").image.width(), 1024);
    EXPECT_EQ(read_image(dir / "curve.ppm").image.height(), 480);
}

TEST(Mantiuk08Cli, UsageErrorsExitWithTwo) {
    TempDir dir;
    const std::string in = data_file("ppm/mpi_atrium_3.ppm").string();
    RunResult r =
        run_tool("hdrtone", {"mantiuk08", in, (dir / "o.ppm").string(), "--viewing-distance", "2"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--screen-height"), std::string::npos) << r.err;
    r = run_tool("hdrtone", {"mantiuk08", in, (dir / "o.ppm").string(), "--display", "oled"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("lcd_bright"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hdrtone::test
