// SPDX-License-Identifier: MIT
// `hdrtone OP FRAME... --out-dir DIR --sequence`: frames of a real scene where, from the third
// on, the top fifth is 50 times brighter. Frame by frame, reinhard02's log-average jumps and the
// unchanged lower part darkens at once; with --sequence it darkens gradually. Identical frames
// give the frame-by-frame bytes; --adapt-seconds 0 is frame by frame; the usage errors.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "hdrtone/io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using namespace test;

// Frames of the downscaled atrium as PFM: frames >= `switch_at` have the top fifth x50.
std::vector<std::string> write_frames(const TempDir& dir, int count, int switch_at) {
    const Image base = downscale(read_image(data_file("hdr/mpi_atrium_3.hdr")).image, 4);
    std::vector<std::string> paths;
    for (int f = 0; f < count; ++f) {
        Image frame = base;
        if (f >= switch_at)
            for (int y = 0; y < frame.height() / 5; ++y)
                for (float& v : frame.row(y)) v *= 50.0f;
        char name[32];
        std::snprintf(name, sizeof name, "frame%02d.pfm", f);
        paths.push_back((dir / name).string());
        write_image(paths.back(), frame);
    }
    return paths;
}

// The mean 8-bit code of the lower four fifths of a PNG.
double lower_mean(const std::filesystem::path& png) {
    const Image img = read_image(png).image;
    double sum = 0;
    std::size_t n = 0;
    for (int y = img.height() / 5; y < img.height(); ++y)
        for (float v : img.row(y)) {
            sum += v * 255.0;
            ++n;
        }
    return sum / static_cast<double>(n);
}

std::vector<double> means(const std::filesystem::path& dir, int count) {
    std::vector<double> m;
    for (int f = 0; f < count; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "frame%02d.png", f);
        m.push_back(lower_mean(dir / name));
    }
    return m;
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
    args.insert(args.end(), more.begin(), more.end());
    return args;
}

// `hdrtone OP FRAME... --out-dir DIR/NAME MORE...`; true when it exits with 0.
bool run_into(const TempDir& dir, const std::string& name, const std::vector<std::string>& op_and_frames,
              const std::vector<std::string>& more) {
    const RunResult r = run_tool("hdrtone", with(with(op_and_frames, {"--out-dir", (dir / name).string()}), more));
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0;
}

TEST(SequenceCli, ALightSwitchingOnIsFollowedSmoothly) {
    TempDir dir;
    const int count = 12, switch_at = 3;
    const auto args = with({"reinhard02"}, write_frames(dir, count, switch_at));
    ASSERT_TRUE(run_into(dir, "plain", args, {}));
    ASSERT_TRUE(run_into(dir, "seq", args, {"--sequence", "--fps", "25", "--adapt-seconds", "0.2"}));
    const auto a = means(dir / "plain", count), b = means(dir / "seq", count);
    const double jump = a[switch_at - 1] - a[switch_at];
    EXPECT_GT(jump, 5.0) << "frame by frame, the lower part should darken at the switch";
    for (int f = 0; f < switch_at; ++f) EXPECT_DOUBLE_EQ(a[f], b[f]) << f;  // same frames, same state
    double largest = 0;
    for (int f = 1; f < count; ++f) largest = std::max(largest, std::abs(b[f] - b[f - 1]));
    EXPECT_LT(largest, jump / 4) << "the sequence should change by at most a quarter of the jump per frame";
    // It does get there: after 12 frames (2.4 time constants) most of the way.
    EXPECT_LT(std::abs(b[count - 1] - a[count - 1]), 0.25 * jump);
}

// pattanaik00 runs its own time-dependent model (cone adaptation t0 = 80 ms): the first frame is
// the static result byte for byte; after the switch the lower part darkens over a few frames
// (at 25 fps one frame moves the cone level 1 - exp(-0.04 / 0.08) = 39 % of the way), not at
// once, and the adaptation gets close to the static result of the bright frame.
TEST(SequenceCli, Pattanaik00AdaptsOverTime) {
    TempDir dir;
    const int count = 12, switch_at = 3;
    const auto args = with({"pattanaik00"}, write_frames(dir, count, switch_at));
    ASSERT_TRUE(run_into(dir, "plain", args, {}));
    ASSERT_TRUE(run_into(dir, "seq", args, {"--sequence", "--fps", "25"}));
    EXPECT_EQ(read_bytes(dir / "plain" / "frame00.png"), read_bytes(dir / "seq" / "frame00.png"));
    const auto a = means(dir / "plain", count), b = means(dir / "seq", count);
    for (int f = 0; f < switch_at; ++f) EXPECT_DOUBLE_EQ(a[f], b[f]) << f;  // a still scene: steady state
    const double jump = a[switch_at - 1] - a[switch_at];
    EXPECT_GT(jump, 5.0) << "frame by frame, the lower part should darken at the switch";
    // The first bright frame is seen with the eye still adapted to the dark: brighter than the
    // static result, then it converges monotonically.
    EXPECT_GT(b[switch_at] - a[switch_at], 0.3 * jump);
    for (int f = switch_at + 1; f < count; ++f) EXPECT_LE(b[f], b[f - 1] + 0.01) << f;
    EXPECT_LT(std::abs(b[count - 1] - a[count - 1]), 0.05 * jump);
    // Faster frames, smaller steps: at 100 fps the first bright frame is closer to the dark one.
    ASSERT_TRUE(run_into(dir, "fast", args, {"--sequence", "--fps", "100"}));
    const auto c = means(dir / "fast", count);
    EXPECT_GT(c[switch_at], b[switch_at] + 0.1 * jump);
}

TEST(SequenceCli, NoSmoothingAndIdenticalFramesGiveTheFrameByFrameBytes) {
    TempDir dir;
    const auto frames = write_frames(dir, 5, 2);
    auto args = with({"drago03"}, frames);
    ASSERT_EQ(run_tool("hdrtone", with(args, {"--out-dir", (dir / "plain").string()})).status, 0);
    const RunResult zero =
        run_tool("hdrtone", with(args, {"--out-dir", (dir / "zero").string(), "--sequence", "--adapt-seconds", "0"}));
    ASSERT_EQ(zero.status, 0) << zero.err;
    for (int f = 0; f < 5; ++f) {
        const std::string name = "frame0" + std::to_string(f) + ".png";
        EXPECT_EQ(read_bytes(dir / "plain" / name), read_bytes(dir / "zero" / name)) << name;
    }
    const std::vector<std::string> same(3, frames[0]);
    // Three copies of one frame need three names: links.
    std::vector<std::string> links;
    for (int i = 0; i < 3; ++i) {
        links.push_back((dir / ("same" + std::to_string(i) + ".pfm")).string());
        std::filesystem::create_symlink(frames[0], links.back());
    }
    ASSERT_EQ(run_tool("hdrtone", with(with({"drago03"}, links), {"--out-dir", (dir / "same").string(), "--sequence"}))
                  .status,
              0);
    for (int i = 0; i < 3; ++i)
        EXPECT_EQ(read_bytes(dir / "same" / ("same" + std::to_string(i) + ".png")), read_bytes(dir / "plain" / "frame00.png"));
}

TEST(SequenceCli, UsageErrors) {
    TempDir dir;
    const auto frames = write_frames(dir, 2, 1);
    const RunResult local = run_tool("hdrtone", {"durand02", frames[0], frames[1], "--out-dir", (dir / "o").string(),
                                                 "--sequence"});
    EXPECT_EQ(local.status, 2);
    EXPECT_NE(local.err.find("durand02 cannot tone-map a sequence"), std::string::npos) << local.err;
    const RunResult no_dir = run_tool("hdrtone", {"reinhard02", frames[0], (dir / "x.png").string(), "--sequence"});
    EXPECT_EQ(no_dir.status, 2);
    EXPECT_NE(no_dir.err.find("--sequence needs --out-dir"), std::string::npos) << no_dir.err;
    const RunResult jobs = run_tool("hdrtone", {"reinhard02", frames[0], frames[1], "--out-dir", (dir / "o").string(),
                                                "--sequence", "--jobs", "2"});
    EXPECT_EQ(jobs.status, 2);
    const RunResult fps = run_tool("hdrtone", {"reinhard02", frames[0], frames[1], "--out-dir", (dir / "o").string(),
                                               "--sequence", "--fps", "0"});
    EXPECT_EQ(fps.status, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "o" / "frame00.png"));
}

}  // namespace
}  // namespace hdrtone
