// SPDX-License-Identifier: MIT
// Option files: --save-preset writes what differs from the defaults, --preset reads it back (the
// command line wins), bad files are errors naming FILE:line, and the preset is an output like
// any other (checked against the inputs, written atomically).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using namespace test;

const std::vector<std::string> options{"--key",     "0.25",   "--white", "inf",       "--local",
                                       "--scales",  "6",      "--color", "mantiuk09", "--encode",
                                       "gamma:2.2", "--bits", "16"};

TEST(PresetCli, SavedOptionsReadBackToTheSameRun) {
    TempDir tmp;
    const std::string in = data_file("hdr/mpi_atrium_3.hdr").string();
    const auto preset = tmp / "p.txt";
    std::vector<std::string> args{"reinhard02", in, (tmp / "direct.png").string()};
    args.insert(args.end(), options.begin(), options.end());
    args.push_back("--save-preset");
    args.push_back(preset.string());
    auto r = run_tool("hdrtone", args);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_bytes(preset),
              "# hdrtone reinhard02 options\n# operator: reinhard02\n"
              "key = 0.25\nwhite = inf\nlocal = true\nscales = 6\ncolor = mantiuk09\n"
              "encode = gamma:2.2\nbits = 16\n");

    r = run_tool("hdrtone", {"reinhard02", in, (tmp / "preset.png").string(), "--preset",
                             preset.string(), "--save-preset", (tmp / "again.txt").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_bytes(tmp / "preset.png"), read_bytes(tmp / "direct.png"));
    EXPECT_EQ(read_bytes(tmp / "again.txt"), read_bytes(preset)) << "the round trip is exact";

    // Without a default differing, only the heading; and without files, only the preset.
    r = run_tool("hdrtone-reinhard02", {"--save-preset", (tmp / "defaults.txt").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_bytes(tmp / "defaults.txt"),
              "# hdrtone-reinhard02 options\n# operator: reinhard02\n");
}

TEST(PresetCli, TheCommandLineWins) {
    TempDir tmp;
    const std::string in = data_file("pfm/rstats.pfm").string();
    write_bytes(tmp / "p.txt",
                "# mine\r\n\n  exposure =  2 \r\ngamma = 1.5\n   # indented comment\n");
    auto r = run_tool("hdrtone",
                      {"gamma", in, (tmp / "a.png").string(), "--preset", (tmp / "p.txt").string(),
                       "--exposure", "-1", "--save-preset", (tmp / "saved.txt").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_EQ(run_tool("hdrtone", {"gamma", in, (tmp / "b.png").string(), "--gamma", "1.5",
                                   "--exposure", "-1"})
                  .status,
              0);
    EXPECT_EQ(read_bytes(tmp / "a.png"), read_bytes(tmp / "b.png"));
    EXPECT_EQ(read_bytes(tmp / "saved.txt"),
              "# hdrtone gamma options\n# operator: gamma\ngamma = 1.5\nexposure = -1\n");
}

TEST(PresetCli, BadPresetsNameTheFileAndLine) {
    TempDir tmp;
    const std::string in = data_file("pfm/rstats.pfm").string();
    const auto out = tmp / "out.png";
    struct Case {
        std::string text, expected;
    };
    const std::vector<Case> cases{
        {"key = 0.2\n# fine\nkye = 0.3\n",
         ":3 (byte 17): unknown option kye (names are written without --)"},
        {"key = 0.2\nkey = abc\n", ":2 (byte 10): --key expects a number, got \"abc\""},
        {"key = 7\n", ":1 (byte 0): --key"},
        {"local = maybe\n", ":1 (byte 0): local is a switch: expected true or false, got maybe"},
        {"key 0.2\n", ":1 (byte 0): expected name = value, got key 0.2"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.text);
        const auto preset = (tmp / "p.txt").string();
        write_bytes(preset, c.text);
        const auto r = run_tool("hdrtone", {"reinhard02", in, out.string(), "--preset", preset});
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_EQ(r.err.find("hdrtone reinhard02: " + preset + c.expected), 0u) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
    const auto r = run_tool(
        "hdrtone", {"reinhard02", in, out.string(), "--preset", (tmp / "none.txt").string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err.find("hdrtone reinhard02: " + (tmp / "none.txt").string() + ": cannot open"),
              0u)
        << r.err;
}

// --save-preset is an output: not over an input (the --preset file included), not over another
// output, and not written when the command line is refused.
TEST(PresetCli, TheSavedPresetIsCheckedLikeEveryOutput) {
    TempDir tmp;
    const std::string in = data_file("pfm/rstats.pfm").string();
    const auto preset = (tmp / "p.txt").string();
    write_bytes(preset, "exposure = 1\n");
    auto r = run_tool(
        "hdrtone", {"clamp", "--preset", preset, "--save-preset", (tmp / "." / "p.txt").string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("is the input file"), std::string::npos) << r.err;
    EXPECT_EQ(read_bytes(preset), "exposure = 1\n");

    r = run_tool("hdrtone", {"clamp", in, (tmp / "o.png").string(), "--save-preset",
                             (tmp / "o.png").string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("are the same file"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(tmp / "o.png"));

    r = run_tool("hdrtone", {"clamp", in, (tmp / "o.xyz").string(), "--save-preset",
                             (tmp / "s.txt").string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_FALSE(std::filesystem::exists(tmp / "s.txt"));

    r = run_tool("hdrtone",
                 {"clamp", in, (tmp / "o.png").string(), "--save-preset", tmp.path().string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("Is a directory"), std::string::npos) << r.err;
    for (const auto& e : std::filesystem::directory_iterator(tmp.path()))
        EXPECT_FALSE(e.path().filename().string().starts_with(".hdrtone-")) << e.path();
}

TEST(PresetCli, ConvertAndBatchesTakePresets) {
    TempDir tmp;
    const std::string in = data_file("pfm/rstats.pfm").string();
    auto r = run_tool("hdrtone", {"convert", "--format", "ppm", "--binary", "--save-preset",
                                  (tmp / "c.txt").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_bytes(tmp / "c.txt"),
              "# hdrtone convert options\nformat = ppm\nbinary = true\n");
    r = run_tool("hdrtone", {"convert", in, "--out-dir", (tmp / "out").string(), "--preset",
                             (tmp / "c.txt").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(read_bytes(tmp / "out" / "rstats.ppm").substr(0, 2), "P6");
}

}  // namespace
}  // namespace hdrtone
