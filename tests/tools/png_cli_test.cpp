// SPDX-License-Identifier: MIT
// PNG through the command line: exit statuses and messages for broken files, the clipping
// warning, --bits, and the outside checks: pngcheck accepts our files and ImageMagick sees the
// same pixels as in our P6 PPM. The outside tools are required: the tests fail without them.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "io/checksum.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

using test::run_tool;
using test::TempDir;

// Runs a shell command, returning its exit status and its output (stdout and stderr).
std::pair<int, std::string> shell(const std::string& command) {
    std::string out;
    FILE* p = popen((command + " 2>&1").c_str(), "r");
    if (!p) return {-1, ""};
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    const int status = pclose(p);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

void require_tool(const std::string& name) {
    ASSERT_EQ(shell("command -v " + name).first, 0)
        << name
        << " is not installed; install it with scripts/deps.sh (apt-get install pngcheck "
           "imagemagick)";
}

std::string tiny_ppm() {
    return "P3\n3 2\n255\n255 0 0  0 255 0  0 0 255\n10 20 30  40 50 60  70 80 90\n";
}

TEST(PngCli, BrokenFilesExitWithStatusOneAndOneLineNamingTheByte) {
    TempDir dir;
    test::write_bytes(dir / "in.ppm", tiny_ppm());
    ASSERT_EQ(run_tool("hdrtone", {"convert", (dir / "in.ppm").string(), (dir / "ok.png").string()})
                  .status,
              0);
    const std::string valid = test::read_bytes(dir / "ok.png");
    ASSERT_EQ(run_tool("hdrtone", {"info", (dir / "ok.png").string()}).status, 0);

    struct Case {
        std::string name, bytes, expect;
    };
    std::string bad_crc = valid, bomb = valid, truncated = valid.substr(0, valid.size() - 20);
    bad_crc[29] = static_cast<char>(bad_crc[29] ^ 1);
    bomb[16] = 0x7f;  // width 0x7f000003: rejected by --max-pixels before any allocation
    const std::uint32_t crc =
        io::crc32({reinterpret_cast<const unsigned char*>(bomb.data()) + 12, 17});
    for (int k = 0; k < 4; ++k) bomb[29 + k] = static_cast<char>(crc >> (24 - 8 * k));
    std::vector<Case> cases = {{"bad-crc.png", bad_crc, "(byte 29): chunk IHDR CRC"},
                               {"bomb-width.png", bomb, "(byte 16): image size"},
                               {"truncated.png", truncated, "(byte "}};
    for (const Case& c : cases) {
        test::write_bytes(dir / c.name, c.bytes);
        const auto r =
            run_tool("hdrtone", {"convert", (dir / c.name).string(), (dir / "out.ppm").string()});
        EXPECT_EQ(r.status, 1) << c.name << ": " << r.err;
        EXPECT_NE(r.err.find(c.name + " " + c.expect), std::string::npos)
            << c.name << ": " << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir / "out.ppm"));
    }
}

TEST(PngCli, HdrInputIsClippedWithAWarningAndBitsChoosesTheDepth) {
    TempDir dir;
    const std::string atrium = test::data_file("ppm/mpi_atrium_3.ppm").string();
    auto r = run_tool("hdrtone", {"convert", atrium, (dir / "a.png").string()});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("warning: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("clipped for the LDR PNG output"), std::string::npos) << r.err;
    r = run_tool("hdrtone", {"convert", atrium, (dir / "b.png").string(), "--bits", "16"});
    ASSERT_EQ(r.status, 0) << r.err;
    r = run_tool("hdrtone", {"info", (dir / "b.png").string()});
    EXPECT_NE(r.out.find("bit depth: 16"), std::string::npos) << r.out;
    r = run_tool("hdrtone", {"convert", atrium, (dir / "c.png").string(), "--bits", "12"});
    EXPECT_EQ(r.status, 2) << r.err;
}

TEST(PngCli, PngcheckAcceptsEightAndSixteenBitOutputOfARealImage) {
    require_tool("pngcheck");
    TempDir dir;
    const std::string atrium = test::data_file("ppm/mpi_atrium_3.ppm").string();
    for (const std::string bits : {"8", "16"}) {
        const std::string out = (dir / ("atrium" + bits + ".png")).string();
        const auto r =
            run_tool("hdrtone", {"clamp-gamma", atrium, out, "--value", "20", "--bits", bits});
        ASSERT_EQ(r.status, 0) << r.err;
        const auto [status, text] = shell("pngcheck -v '" + out + "'");
        EXPECT_EQ(status, 0) << text;
        EXPECT_NE(text.find("No errors detected"), std::string::npos) << text;
        EXPECT_NE(text.find(bits == "8" ? "24-bit RGB" : "48-bit RGB"), std::string::npos) << text;
    }
}

TEST(PngCli, ImageMagickSeesTheSamePixelsInOurPngBmpAndBinaryPpm) {
    require_tool("compare");
    TempDir dir;
    const std::string atrium = test::data_file("ppm/mpi_atrium_3.ppm").string();
    const std::string png = (dir / "a.png").string(), ppm = (dir / "a.ppm").string();
    ASSERT_EQ(run_tool("hdrtone", {"clamp-gamma", atrium, png, "--value", "20"}).status, 0);
    ASSERT_EQ(run_tool("hdrtone", {"clamp-gamma", atrium, ppm, "--value", "20", "--binary"}).status,
              0);
    const std::string bmp = (dir / "a.bmp").string();
    ASSERT_EQ(run_tool("hdrtone", {"clamp-gamma", atrium, bmp, "--value", "20"}).status, 0);
    // AE: the number of differing pixels, printed on stderr; compare exits 0 when equal.
    for (const std::string& other : {png, bmp}) {
        const auto [status, text] = shell("compare -metric AE '" + other + "' '" + ppm + "' null:");
        EXPECT_EQ(status, 0) << other << ": " << text;
        EXPECT_EQ(text, "0") << other << ": " << text;
    }
    // And a different image must not compare equal, or the check above proves nothing.
    ASSERT_EQ(
        run_tool("hdrtone", {"clamp-gamma", atrium, ppm, "--value", "21", "--binary", "--force"})
            .status,
        0);
    EXPECT_NE(shell("compare -metric AE '" + png + "' '" + ppm + "' null:").second, "0");
}

}  // namespace
}  // namespace hdrtone
