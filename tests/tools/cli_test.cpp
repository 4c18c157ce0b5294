// SPDX-License-Identifier: MIT
// The command-line tools as a user runs them: results on a real image against formulas
// computed here independently, per-operator executables, exit statuses, bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::data_file;
using test::read_bytes;
using test::run_tool;
using test::TempDir;
using test::write_bytes;

// A deliberately simple PPM reader, independent of the library: P3 only, header comments
// (remembering #MAX=), then every sample as an integer.
struct PlainPpm {
    long width = 0, height = 0;
    double c = 0, max = 1;
    std::vector<double> samples;  // raw s
};

PlainPpm read_plain_ppm(const std::filesystem::path& path) {
    std::ifstream in(path);
    PlainPpm p;
    std::string token;
    std::vector<std::string> header;
    while (header.size() < 4 && in >> token) {
        if (token[0] == '#') {
            std::string rest;
            std::getline(in, rest);
            if (token.rfind("#MAX=", 0) == 0) p.max = std::stod(token.substr(5));
            continue;
        }
        header.push_back(token);
    }
    EXPECT_EQ(header.at(0), "P3");
    p.width = std::stol(header.at(1));
    p.height = std::stol(header.at(2));
    p.c = std::stod(header.at(3));
    p.samples.reserve(3 * p.width * p.height);
    double s;
    while (in >> s) p.samples.push_back(s);
    EXPECT_EQ(p.samples.size(), static_cast<std::size_t>(3 * p.width * p.height)) << path;
    return p;
}

struct Case {
    std::string op;
    std::vector<std::string> args;
    std::function<double(double v, double max, double min)> formula;
};

TEST(Cli, OperatorsOnTheAtriumMatchTheFormulas) {
    const auto input = data_file("ppm/mpi_atrium_3.ppm");
    const PlainPpm in = read_plain_ppm(input);
    std::vector<double> v(in.samples.size());
    double max = 0, min = INFINITY;
    for (std::size_t i = 0; i < v.size(); ++i) {
        v[i] = in.samples[i] * in.max / in.c;
        max = std::max(max, v[i]);
        min = std::min(min, v[i]);
    }
    const std::vector<Case> cases = {
        {"clamp", {}, [](double x, double, double) { return std::min(x, 1.0); }},
        {"equalize", {}, [](double x, double m, double) { return x / m; }},
        {"equalize", {"--from-min"}, [](double x, double m, double lo) { return (x - lo) / (m - lo); }},
        {"equalize-clamp", {"--value", "20"}, [](double x, double, double) { return std::min(x, 20.0) / 20.0; }},
        {"gamma", {"--gamma=2.2"}, [](double x, double m, double) { return std::pow(x / m, 1 / 2.2); }},
        {"clamp-gamma", {"--value", "30", "--gamma", "1.8"},
         [](double x, double, double) { return std::pow(std::min(x, 30.0) / 30.0, 1 / 1.8); }},
    };
    TempDir dir;
    for (const Case& c : cases) {
        const auto out = dir / (c.op + ".ppm");
        std::vector<std::string> args{c.op, input.string(), out.string()};
        args.insert(args.end(), c.args.begin(), c.args.end());
        auto r = run_tool("hdrtone", args);
        ASSERT_EQ(r.status, 0) << c.op << ": " << r.err;
        const PlainPpm got = read_plain_ppm(out);
        ASSERT_EQ(got.width, in.width);
        ASSERT_EQ(got.height, in.height);
        ASSERT_EQ(got.c, 255);
        int bad = 0;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const double expected = 255 * std::clamp(c.formula(v[i], max, min), 0.0, 1.0);
            if (std::abs(got.samples[i] - expected) > 1.0 && bad++ < 5) {
                ADD_FAILURE() << c.op << ": value " << i << " (pixel " << i / 3 % in.width << ", "
                              << i / 3 / in.width << ") is " << got.samples[i] << ", expected " << expected;
            }
        }
        EXPECT_EQ(bad, 0) << c.op;
    }
}

TEST(Cli, PerOperatorExecutablesGiveByteIdenticalOutput) {
    const auto input = data_file("ppm/kiara_1_dawn_1k.ppm");
    TempDir dir;
    for (const OperatorSpec* op : operators()) {
        const std::string name(op->name);
        const auto a = dir / (name + "-umbrella.ppm");
        const auto b = dir / (name + "-own.ppm");
        auto r1 = run_tool("hdrtone", {name, input.string(), a.string()});
        auto r2 = run_tool("hdrtone-" + name, {input.string(), b.string()});
        ASSERT_EQ(r1.status, 0) << r1.err;
        ASSERT_EQ(r2.status, 0) << r2.err;
        EXPECT_EQ(read_bytes(a), read_bytes(b)) << name;
        EXPECT_GT(read_bytes(a).size(), 1000u);
    }
}

TEST(Cli, EveryRegistryOperatorHasItsOwnExecutable) {
    for (const OperatorSpec* op : operators()) {
        EXPECT_TRUE(std::filesystem::exists(test::bin_dir() / ("hdrtone-" + std::string(op->name))))
            << op->name << ": tools/CMakeLists.txt builds one per line of src/tmo/operators.def";
    }
    for (const auto& entry : std::filesystem::directory_iterator(test::bin_dir())) {
        const std::string file = entry.path().filename().string();
        if (file.rfind("hdrtone-", 0) != 0) continue;
        EXPECT_NE(find_operator(file.substr(8)), nullptr) << file << " has no operator in the registry";
    }
}

TEST(Cli, HelpAndListComeFromTheRegistry) {
    auto list = run_tool("hdrtone", {"list"});
    ASSERT_EQ(list.status, 0);
    for (const OperatorSpec* op : operators()) {
        EXPECT_NE(list.out.find(std::string(op->name)), std::string::npos) << op->name;
        auto help = run_tool("hdrtone", {"help", std::string(op->name)});
        ASSERT_EQ(help.status, 0) << op->name;
        auto own = run_tool("hdrtone-" + std::string(op->name), {"--help"});
        EXPECT_EQ(own.status, 0);
        for (const ParamSpec& p : op->params) {
            const std::string flag = "--" + std::string(p.name);
            EXPECT_NE(list.out.find(flag), std::string::npos) << op->name << " " << flag;
            EXPECT_NE(help.out.find(flag), std::string::npos) << op->name << " " << flag;
            EXPECT_NE(own.out.find(flag), std::string::npos) << op->name << " " << flag;
        }
        EXPECT_NE(help.out.find(std::string(output_kind_name(op->output))), std::string::npos);
    }
    auto version = run_tool("hdrtone", {"--version"});
    EXPECT_EQ(version.status, 0);
    EXPECT_EQ(version.out.rfind("hdrtone ", 0), 0u);
}

TEST(Cli, UsageErrorsExitWithTwo) {
    TempDir dir;
    const auto input = data_file("ppm/r16a.ppm").string();
    const auto out = (dir / "out.ppm").string();
    const std::vector<std::vector<std::string>> cases = {
        {"no-such-operator", input, out},
        {"gamma", input, out, "--gamma", "0"},
        {"gamma", input, out, "--gamma", "abc"},
        {"gamma", input, out, "--gamma"},
        {"gamma", input, out, "--gama", "2"},
        {"clamp", input},
        {"clamp", input, out, "extra"},
        {"clamp", input, (dir / "out.xyz").string()},
        {"clamp", input, out, "--threads", "0"},
        {"convert", input, out, "--resolution", "0"},
        {"equalize", input, out, "--from-min=maybe"},
        {"clamp", input, "-"},
    };
    for (const auto& args : cases) {
        auto r = run_tool("hdrtone", args);
        std::string joined;
        for (const auto& a : args) joined += a + " ";
        EXPECT_EQ(r.status, 2) << joined << "\n" << r.err;
        EXPECT_FALSE(r.err.empty()) << joined;
        EXPECT_FALSE(std::filesystem::exists(out)) << joined;
    }
}

TEST(Cli, RefusesToOverwriteTheInput) {
    TempDir dir;
    const auto file = dir / "in.ppm";
    std::filesystem::copy_file(data_file("ppm/r16a.ppm"), file);
    const std::string before = read_bytes(file);
    auto r = run_tool("hdrtone", {"clamp", file.string(), file.string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
    EXPECT_EQ(read_bytes(file), before);
    auto forced = run_tool("hdrtone", {"convert", file.string(), file.string(), "--force"});
    EXPECT_EQ(forced.status, 0) << forced.err;
}

struct BadFile {
    const char* name;
    std::string bytes;
    const char* message;  // part of the expected message
};

TEST(Cli, BadInputFilesExitWithOneAndLeaveNoOutput) {
    TempDir dir;
    const std::vector<BadFile> corpus = {
        {"empty.ppm", "", "empty"},
        {"wrong-magic.ppm", "P9\n1 1\n1\n0 0 0\n", "not an image in a known format"},
        {"size-12abc.ppm", "P3\n12abc 1\n255\n0 0 0\n", "got \"12abc\""},
        {"negative-size.ppm", "P3\n-4 4\n255\n", "got \"-4\""},
        {"zero-size.ppm", "P3\n0 4\n255\n", "empty"},
        {"bomb-65000x65000.ppm", "P3\n65000 65000\n255\n0 0 0\n", "more than the limit"},
        {"bomb-10000x10000.ppm", "P3\n10000 10000\n255\n0 0 0\n", "too few samples"},
        {"overflow-size.ppm", "P3\n4294967296 4294967296\n255\n", "too large"},
        {"sample-above-c.ppm", "P3\n1 1\n100\n0 101 0\n", "sample 101"},
        {"c-zero.ppm", "P3\n1 1\n0\n0 0 0\n", "colour resolution must be at least 1"},
        {"bad-max.ppm", "P3\n#MAX=-1\n1 1\n1\n0 0 0\n", "#MAX"},
        {"comment-in-raster.ppm", "P3\n1 1\n255\n0 # x\n0 0\n", "comment inside the raster"},
        {"too-few-samples.ppm", "P3\n2 2\n255\n0 0 0 0 0 0 0 0 0 0 0         \n", "too few samples"},
        {"too-many-samples.ppm", "P3\n1 1\n255\n0 0 0 0\n", "too many samples"},
        {"truncated-p6.ppm", "P6\n4 4\n255\nabc", "truncated raster"},
    };
    for (const BadFile& b : corpus) {
        const auto in = dir / b.name;
        write_bytes(in, b.bytes);
        const auto out = dir / (std::string(b.name) + ".out.ppm");
        // A memory limit above what these bombs need, so the size checks are what stops them.
        auto r = run_tool("hdrtone", {"clamp", in.string(), out.string(), "--max-memory=1000T"});
        EXPECT_EQ(r.status, 1) << b.name << ": " << r.err;
        EXPECT_NE(r.err.find(in.string()), std::string::npos) << b.name << ": " << r.err;
        EXPECT_NE(r.err.find("(byte "), std::string::npos) << b.name << ": " << r.err;
        EXPECT_NE(r.err.find(b.message), std::string::npos) << b.name << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << b.name << ": one line: " << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << b.name;
    }
    // A previous output is not clobbered by a failed run.
    const auto out = dir / "keep.ppm";
    write_bytes(out, "previous");
    auto r = run_tool("hdrtone", {"clamp", (dir / "empty.ppm").string(), out.string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(read_bytes(out), "previous");
    // Missing files and folders.
    auto missing = run_tool("hdrtone", {"clamp", (dir / "nope.ppm").string(), (dir / "x.ppm").string()});
    EXPECT_EQ(missing.status, 1);
    EXPECT_NE(missing.err.find("nope.ppm"), std::string::npos);
    auto folder = run_tool("hdrtone", {"info", dir.path().string()});
    EXPECT_EQ(folder.status, 1);
    EXPECT_NE(folder.err.find("directory"), std::string::npos) << folder.err;
    // Leftover temporary files: none.
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
        EXPECT_EQ(e.path().string().find("hdrtone-tmp"), std::string::npos) << e.path();
    }
}

TEST(Cli, InfoReportsHeaderAndStatistics) {
    auto r = run_tool("hdrtone", {"info", data_file("ppm/mpi_atrium_3.ppm").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* part : {"1024 x 676", "format: ppm", "colour resolution: 1073741824", "MAX: 718.03677",
                             "log-average luminance", "dynamic range", "stops", "decades", "zero",
                             "negative", "non-finite"}) {
        EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
    }
}

TEST(Cli, StdinAndStdout) {
    TempDir dir;
    const auto input = data_file("ppm/r16a.ppm");
    auto to_stdout = run_tool("hdrtone", {"clamp", "-", "-", "--format", "ppm"}, input.string());
    ASSERT_EQ(to_stdout.status, 0) << to_stdout.err;
    auto to_file = run_tool("hdrtone", {"clamp", input.string(), (dir / "a.ppm").string()});
    ASSERT_EQ(to_file.status, 0);
    EXPECT_EQ(to_stdout.out, read_bytes(dir / "a.ppm"));
}

TEST(Cli, ConvertKeepsHdrValues) {
    TempDir dir;
    const auto out = dir / "c.ppm";
    auto r = run_tool("hdrtone", {"convert", data_file("ppm/output_no_tm.ppm").string(), out.string(),
                                  "--resolution", "4096"});
    ASSERT_EQ(r.status, 0) << r.err;
    const PlainPpm p = read_plain_ppm(out);
    EXPECT_EQ(p.c, 4096);
    EXPECT_NEAR(p.max, 3.490534, 1e-6);
}

TEST(Cli, SceneIsHdr) {
    TempDir dir;
    const auto out = dir / "scene.ppm";
    auto r = run_tool("hdrtone", {"scene", out.string(), "--width", "320", "--height", "200"});
    ASSERT_EQ(r.status, 0) << r.err;
    auto info = run_tool("hdrtone", {"info", out.string()});
    ASSERT_EQ(info.status, 0);
    EXPECT_NE(info.out.find("320 x 200"), std::string::npos);
    const PlainPpm p = read_plain_ppm(out);
    double lo = INFINITY;
    for (double s : p.samples)
        if (s > 0) lo = std::min(lo, s * p.max / p.c);
    EXPECT_GT(p.max / lo, 1e4) << "the scene should span more than four decades";
}

}  // namespace
}  // namespace hdrtone

namespace hdrtone {
namespace {

TEST(Readme, TablesNameEveryOperatorAndFormat) {
    const std::string readme = test::read_bytes(std::filesystem::path(HDRTONE_SOURCE_DIR) / "README.md");
    ASSERT_FALSE(readme.empty());
    for (const OperatorSpec* op : operators()) {
        EXPECT_NE(readme.find("| `" + std::string(op->name) + "` |"), std::string::npos)
            << op->name << " is missing from the README's operator table";
    }
    for (const Format& f : formats()) {
        for (std::string_view ext : f.extensions) {
            EXPECT_NE(readme.find("`" + std::string(ext) + "`"), std::string::npos)
                << ext << " is missing from the README's format table";
        }
    }
    // The README opens with the two commands.
    const auto first_block = readme.find("```sh\n");
    ASSERT_NE(first_block, std::string::npos);
    EXPECT_EQ(readme.find("bash scripts/demo.sh", first_block), first_block + 6);
    EXPECT_NE(readme.find("bash scripts/test.sh"), std::string::npos);
}

}  // namespace
}  // namespace hdrtone
