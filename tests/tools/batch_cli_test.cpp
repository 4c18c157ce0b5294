// SPDX-License-Identifier: MIT
// The batch form of the tools (`hdrtone OP IN... --out-dir DIR`, `hdrtone convert ... --format`):
// outputs named after the inputs, the same bytes as one run per file, failures reported at the
// end without stopping the others, the checks before any work, the progress line, the memory
// limit shared by files at once, and no temporary file left by an interrupt.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "cli/batch.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/registry.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using namespace test;

// Files whose names start with a dot: the writer's temporary files (.hdrtone-*.tmp) or worse.
std::size_t hidden_files(const std::filesystem::path& dir) {
    return static_cast<std::size_t>(std::ranges::count_if(
        std::filesystem::directory_iterator(dir),
        [](const auto& e) { return e.path().filename().string().front() == '.'; }));
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
}

// A smooth HDR ramp as PFM, with `bad` negative samples at the start.
std::string write_ramp(const std::filesystem::path& path, int width, int height, int bad = 0) {
    Image img(width, height);
    for (int y = 0; y < height; ++y) {
        auto row = img.row(y);
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c)
                row[3 * x + c] = std::exp2(12.0f * x / width - 6.0f) * (1.0f + c * 0.1f);
    }
    for (int i = 0; i < bad; ++i) img.row(0)[i] = -1.0f;
    write_image(path, img);
    return path.string();
}

// The real images of the batch below, one per format family.
std::vector<std::string> real_inputs() {
    return {data_file("hdr/mpi_atrium_3.hdr").string(), data_file("exr/Desk.exr").string(),
            data_file("pfm/rstats.pfm").string(), data_file("ppm/prueba3.ppm").string()};
}

// The acceptance case of the issue: a batch over real images with one broken file among them
// writes every good file (the same bytes as a run per file), names the broken one, exits 1.
TEST(BatchCli, RealImagesWithOneBrokenFile) {
    TempDir tmp;
    const std::string broken = (tmp / "broken.ppm").string();
    write_bytes(broken, "P6\n4 4\n255\nab");  // 48 raster bytes declared, 2 present
    std::vector<std::string> inputs = real_inputs();
    inputs.insert(inputs.begin() + 2, broken);
    for (const std::string jobs : {"1", "2"}) {
        SCOPED_TRACE("--jobs " + jobs);
        const auto out = tmp / ("out" + jobs);  // does not exist yet: created
        std::vector<std::string> args{"reinhard02"};
        args.insert(args.end(), inputs.begin(), inputs.end());
        // --quiet: Desk.exr's negative values would add a warning; failures are still reported.
        args.insert(args.end(), {"--out-dir", out.string(), "--jobs", jobs, "--quiet"});
        const auto r = run_tool("hdrtone", args);
        EXPECT_EQ(r.status, 1) << r.err;

        const auto single =
            run_tool("hdrtone", {"reinhard02", broken, (tmp / "single.png").string()});
        ASSERT_EQ(single.status, 1);
        EXPECT_EQ(r.err, single.err)
            << "the failure is reported as a run of that file alone reports it";
        EXPECT_EQ(r.err.find("hdrtone reinhard02: " + broken + " (byte 13): "), 0u) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out / "broken.png"));

        for (const std::string& in : real_inputs()) {
            const auto written = out / (std::filesystem::path(in).stem().string() + ".png");
            ASSERT_TRUE(std::filesystem::exists(written)) << written;
            const auto alone = tmp / "alone.png";
            ASSERT_EQ(run_tool("hdrtone", {"reinhard02", in, alone.string()}).status, 0);
            EXPECT_EQ(read_bytes(written), read_bytes(alone)) << in;
        }
        EXPECT_EQ(hidden_files(out), 0u);
    }
}

TEST(BatchCli, EveryFailureIsReportedInInputOrder) {
    TempDir tmp;
    const std::string good = write_ramp(tmp / "good.pfm", 64, 32);
    const std::string missing = (tmp / "missing.hdr").string();
    const std::string empty = (tmp / "empty.pfm").string();
    write_bytes(empty, "");
    const auto r = run_tool("hdrtone", {"clamp", missing, good, empty, "--out-dir",
                                        (tmp / "out").string(), "--jobs", "2"});
    EXPECT_EQ(r.status, 1) << r.err;
    const auto first = r.err.find("hdrtone clamp: " + missing + ": ");
    const auto second = r.err.find("hdrtone clamp: " + empty + " (byte 0): the file is empty");
    EXPECT_EQ(first, 0u) << r.err;
    EXPECT_NE(second, std::string::npos) << r.err;
    EXPECT_GT(second, first);
    EXPECT_EQ(count(r.err, "\n"), 2u) << r.err;
    EXPECT_TRUE(std::filesystem::exists(tmp / "out" / "good.png"));
}

TEST(BatchCli, ConvertWritesTheFormatAskedFor) {
    TempDir tmp;
    const std::string a = write_ramp(tmp / "a.pfm", 40, 30);
    const std::string b = data_file("hdr/mpi_atrium_3.hdr").string();
    const auto r = run_tool(
        "hdrtone", {"convert", a, b, "--out-dir", (tmp / "out").string(), "--format", "pfm"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    for (const std::string& in : {a, b}) {
        const Image original = read_image(in).image;
        const Image copy =
            read_image(tmp / "out" / (std::filesystem::path(in).stem().string() + ".pfm")).image;
        ASSERT_EQ(copy.width(), original.width());
        ASSERT_EQ(copy.height(), original.height());
        for (int y = 0; y < copy.height(); ++y)
            for (std::size_t i = 0; i < copy.row(y).size(); ++i)
                ASSERT_EQ(copy.row(y)[i], original.row(y)[i])
                    << in << " y " << y << " sample " << i;
    }
    const auto no_format =
        run_tool("hdrtone", {"convert", a, "--out-dir", (tmp / "out2").string()});
    EXPECT_EQ(no_format.status, 2);
    EXPECT_NE(no_format.err.find("--out-dir needs --format"), std::string::npos) << no_format.err;
}

// Usage errors are found before any work: nothing is written, not even the folder.
TEST(BatchCli, NameClashesAreUsageErrorsBeforeAnyWork) {
    TempDir tmp;
    std::filesystem::create_directory(tmp / "x");
    const std::string a = write_ramp(tmp / "scene.pfm", 16, 16);
    const std::string b = write_ramp(tmp / "x" / "scene.pfm", 16, 16);
    const std::string c = write_ramp(tmp / "other.pfm", 16, 16);
    const auto out = tmp / "out";
    auto r = run_tool("hdrtone", {"clamp", c, a, b, "--out-dir", out.string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("inputs " + a + " and " + b + " would both be written to " +
                         (out / "scene.png").string()),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));

    // An output that is an input (the same folder and format), whatever the spelling.
    const std::string before = read_bytes(a);
    r = run_tool("hdrtone-clamp",
                 {c, a, "--out-dir", (tmp / "." / "x" / "..").string(), "--format", "pfm"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("is the input file"), std::string::npos) << r.err;
    EXPECT_EQ(read_bytes(a), before);
    EXPECT_FALSE(std::filesystem::exists(tmp / "other.png"));

    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"clamp", "-", "--out-dir", out.string()},
          std::vector<std::string>{"clamp", "--out-dir", out.string()},
          std::vector<std::string>{"reinhard05", c, "--out-dir", out.string(), "--plot-curve",
                                   (tmp / "p.png").string()},
          std::vector<std::string>{"clamp", c, "--out-dir", out.string(), "--save-preset",
                                   (tmp / "other.pfm").string()}}) {
        r = run_tool("hdrtone", bad);
        EXPECT_EQ(r.status, 2) << bad[1] << " " << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << r.err;
    }
}

TEST(BatchCli, ProgressLineWhenForcedAndSilenceWhenQuiet) {
    TempDir tmp;
    std::vector<std::string> args{"gamma"};
    for (int i = 0; i < 3; ++i)
        args.push_back(write_ramp(tmp / ("r" + std::to_string(i) + ".pfm"), 100, 50));
    args.push_back("--out-dir");
    args.push_back((tmp / "out").string());

    auto with = args;
    with.push_back("--progress");
    auto r = run_tool("hdrtone", with);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("\rhdrtone gamma: 0/3 files"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("\rhdrtone gamma: 3/3 files, "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" Mpx/s, 0:00 left"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.back(), '\n');
    EXPECT_EQ(count(r.err, "\n"), 1u) << "one line, redrawn";

    // Not a terminal: no line; --quiet: nothing either.
    r = run_tool("hdrtone", args);
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.err, "");
    auto quiet = args;
    quiet.push_back("--quiet");
    r = run_tool("hdrtone", quiet);
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(r.out, "");
}

// A warning during a batch with the progress line prints on a line of its own, the line having
// been cleared, and the bar is drawn again after it; --quiet drops it.
TEST(BatchCli, WarningsDoNotGarbleTheProgressLine) {
    TempDir tmp;
    const std::string nan = write_ramp(tmp / "negative.pfm", 64, 16, 3);
    const std::string fine = write_ramp(tmp / "fine.pfm", 64, 16);
    auto r = run_tool("hdrtone", {"clamp", nan, fine, "--out-dir", (tmp / "out").string(),
                                  "--progress", "--jobs", "1"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string warning =
        "hdrtone clamp: warning: " + nan + ": 0 NaN or infinite and 3 negative";
    const auto at = r.err.find(warning);
    ASSERT_NE(at, std::string::npos) << r.err;
    ASSERT_GT(at, 0u);
    EXPECT_EQ(r.err[at - 1], '\r') << r.err;  // after the bar was blanked out
    EXPECT_NE(r.err.find("\n\rhdrtone clamp: 0/2 files", at), std::string::npos) << r.err;
    r = run_tool("hdrtone", {"clamp", nan, fine, "--out-dir", (tmp / "out2").string(), "--quiet"});
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.err, "");
}

// Files at once share --max-memory: two files that each fit the limit alone but not together
// are refused their half, then run alone and succeed; a file too big alone fails, named.
TEST(BatchCli, FilesAtOnceShareTheMemoryLimit) {
    TempDir tmp;
    const std::string a = write_ramp(tmp / "a.pfm", 100, 100);
    const std::string b = write_ramp(tmp / "b.pfm", 100, 100);
    const std::uint64_t need = 100 * 100 * (tone_map_bytes_per_pixel(*find_operator("clamp")) + 60);
    auto r = run_tool("hdrtone", {"clamp", a, b, "--out-dir", (tmp / "out").string(), "--jobs", "2",
                                  "--threads", "2", "--max-memory", std::to_string(need * 3 / 2)});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(tmp / "out" / "a.png"));
    EXPECT_TRUE(std::filesystem::exists(tmp / "out" / "b.png"));

    r = run_tool("hdrtone", {"clamp", a, b, "--out-dir", (tmp / "out2").string(), "--jobs", "2",
                             "--max-memory", std::to_string(need * 9 / 10)});
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(count(r.err, "more than the memory limit of"), 2u) << r.err;
    EXPECT_EQ(r.err.find("hdrtone clamp: " + a), 0u) << r.err;
}

// SIGINT while two files are being written at once: both temporary files are removed.
TEST(BatchCli, InterruptLeavesNoTemporaryFiles) {
    TempDir tmp;
    std::vector<std::string> inputs;
    for (int i = 0; i < 4; ++i)
        inputs.push_back(write_ramp(tmp / ("big" + std::to_string(i) + ".pfm"), 1500, 1000));
    const auto out = tmp / "out";
    std::filesystem::create_directory(out);
    const std::string tool = (test::bin_dir() / "hdrtone").string();
    std::vector<std::string> args{tool, "clamp"};
    args.insert(args.end(), inputs.begin(), inputs.end());
    args.insert(args.end(),
                {"--out-dir", out.string(), "--jobs", "2", "--threads", "2"});  // PNG: long encodes
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ), 0);
    bool seen = false;
    int status = 0;
    for (int i = 0; i < 100000 && !seen; ++i) {
        if (::waitpid(pid, &status, WNOHANG) == pid) break;
        seen = hidden_files(out) >= 2;
        if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    ASSERT_TRUE(seen) << "the batch finished before two temporary files were seen at once";
    ::kill(pid, SIGINT);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) << status;
    EXPECT_EQ(hidden_files(out), 0u);
}

// Without --out-dir the command keeps its IN OUT form: a third file is a usage error.
// Without --jobs: as many files at once as threads when there are that many files (measured
// faster, bench/results/2026-12-18_batch.md), else one after another with the pool inside.
TEST(BatchCli, JobsDefaultFollowsTheThreadsAndTheFiles) {
    set_thread_limit(4);
    EXPECT_EQ(cli::batch_jobs_at_once(std::nullopt, 1), 1);
    EXPECT_EQ(cli::batch_jobs_at_once(std::nullopt, 3), 1);
    EXPECT_EQ(cli::batch_jobs_at_once(std::nullopt, 4), 4);
    EXPECT_EQ(cli::batch_jobs_at_once(std::nullopt, 29), 4);
    EXPECT_EQ(cli::batch_jobs_at_once(2.0, 29), 2);
    EXPECT_EQ(cli::batch_jobs_at_once(1.0, 29), 1);
    set_thread_limit(1);
    EXPECT_EQ(cli::batch_jobs_at_once(std::nullopt, 29), 1);
    set_thread_limit(0);
}

TEST(BatchCli, WithoutOutDirTheFormIsInOut) {
    TempDir tmp;
    const std::string a = write_ramp(tmp / "a.pfm", 8, 8);
    const auto r = run_tool("hdrtone", {"clamp", a, a, (tmp / "c.png").string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("expected 2 file arguments, got 3"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hdrtone
