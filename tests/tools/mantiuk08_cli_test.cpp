// SPDX-License-Identifier: MIT
// hdrtone mantiuk08 / hdrtone-mantiuk08 from the command line: the curve table goes to stderr,
// so an image written to stdout (OUT = -) stays clean; the plot is written as an image.

#include <gtest/gtest.h>

#include <filesystem>
#include <utility>
#include <vector>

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

// Streamed (a file to a file), --print-curve prints the table of the in-memory path (standard
// input is read whole). --max-memory 40M proves the streaming: the whole image needs more.
TEST(Mantiuk08Cli, PrintCurveWhenStreamedIsTheInMemoryTable) {
    TempDir dir;
    const std::string in = data_file("hdr/mpi_atrium_3.hdr").string();
    const std::string streamed = (dir / "s.ppm").string(), memory = (dir / "m.ppm").string();
    RunResult s = run_tool("hdrtone", {"mantiuk08", in, streamed, "--binary", "--print-curve", "--max-memory", "40M"});
    ASSERT_EQ(s.status, 0) << s.err;
    RunResult m = run_tool("hdrtone", {"mantiuk08", "-", memory, "--format", "ppm", "--binary", "--print-curve"}, in);
    ASSERT_EQ(m.status, 0) << m.err;
    EXPECT_NE(s.err.find("# Mantiuk08 tone curve"), std::string::npos) << s.err;
    EXPECT_EQ(s.err, m.err);
    EXPECT_TRUE(read_bytes(streamed) == read_bytes(memory));
    RunResult whole = run_tool("hdrtone", {"mantiuk08", "-", memory, "--format", "ppm", "--force", "--max-memory", "40M"}, in);
    EXPECT_EQ(whole.status, 1) << "the whole image fits in 40M: the limit proves nothing";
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

// --plot-curve is an output like OUT: it may not be the input (under any name, through either
// program) without --force, nor the same file as OUT; nothing is written when it is refused.
TEST(Mantiuk08Cli, PlotCurveNeverOverwritesTheInputOrOut) {
    TempDir dir;
    const auto in = dir / "in.ppm";
    std::filesystem::copy_file(data_file("ppm/mpi_atrium_3.ppm"), in);
    const auto before = read_bytes(in);
    const std::string out = (dir / "out.png").string();
    const std::string dot_in = (dir / "." / "in.ppm").string();
    for (const auto& [program, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"hdrtone", {"mantiuk08", in.string(), out, "--plot-curve", in.string()}},
             {"hdrtone", {"mantiuk08", in.string(), out, "--plot-curve", dot_in}},
             {"hdrtone-mantiuk08", {in.string(), out, "--plot-curve", in.string()}}}) {
        RunResult r = run_tool(program, args);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_NE(r.err.find("is the input file"), std::string::npos) << r.err;
    }
    EXPECT_EQ(read_bytes(in), before);
    EXPECT_FALSE(std::filesystem::exists(out));
    RunResult r = run_tool("hdrtone", {"mantiuk08", in.string(), out, "--plot-curve", (dir / "." / "out.png").string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("are the same file"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    // With --force the plot may replace the input (the user asked for it), atomically.
    r = run_tool("hdrtone", {"mantiuk08", in.string(), out, "--plot-curve", (dir / "plot.png").string(), "--force"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_image(dir / "plot.png").image.width(), 640);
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
