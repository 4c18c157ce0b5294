// SPDX-License-Identifier: MIT
// Writes that fail: a sink failing mid-way, a missing folder, a target that cannot be replaced;
// the policy for non-finite values (written as 0, one warning); the memory limit of ReadOptions.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "io/format_bytes.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

// Accepts `budget` bytes, then fails like a full disk.
class FailingSink final : public ByteSink {
public:
    explicit FailingSink(std::size_t budget) : budget_(budget) {}
    void write(std::span<const unsigned char> bytes) override {
        if (bytes.size() > budget_) throw Error("full.out", "cannot write the output file: No space left on device");
        budget_ -= bytes.size();
    }

private:
    std::size_t budget_;
};

Image ramp(int width, int height) {
    Image img(width, height);
    float v = 0;
    for (float& x : img.values()) x = (v += 0.37f);
    return img;
}

std::size_t entries(const std::filesystem::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
    return n;
}

TEST(WriteFailure, EveryWriterPassesOnASinkFailingMidway) {
    const Image img = ramp(64, 64);
    for (const Format& f : formats()) {
        for (Range range : {Range::hdr, Range::ldr}) {
            SCOPED_TRACE(std::string(f.name));
            const std::size_t full = encode_image(img, f, {.range = range}).size();
            FailingSink sink(full / 2);
            EXPECT_THROW(f.write(img, {.range = range}, sink), Error);
        }
    }
}

// Writers that format chunks of rows in parallel while a thread writes them in order: a
// failure part-way through many chunks stops them all, and the error comes out (no hang).
TEST(WriteFailure, ManyChunksOnManyThreadsStopAtTheFailure) {
    const Image img = ramp(600, 400);  // 15 row chunks
    for (int threads : {1, 4}) {
        set_thread_limit(threads);
        for (const char* name : {"ppm", "rgbe"}) {
            SCOPED_TRACE(std::string(name) + ", " + std::to_string(threads) + " threads");
            const Format& f = *find_format(name);
            const std::size_t full = encode_image(img, f).size();
            for (std::size_t budget : {std::size_t{0}, full / 3, full - 1}) {
                FailingSink sink(budget);
                EXPECT_THROW(f.write(img, {}, sink), Error);
            }
        }
    }
    set_thread_limit(0);
}

TEST(WriteFailure, MissingFolderLeavesNothing) {
    test::TempDir tmp;
    const auto target = tmp / "missing" / "out.pfm";
    try {
        write_image(target, ramp(4, 4));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.path(), target.string());
        EXPECT_NE(std::string(e.what()).find("cannot create the output file"), std::string::npos) << e.what();
    }
    EXPECT_EQ(entries(tmp.path()), 0u);
}

TEST(WriteFailure, TargetThatCannotBeReplacedLeavesNoTemporaryFile) {
    test::TempDir tmp;
    const auto target = tmp / "out.pfm";
    std::filesystem::create_directories(target / "inside");  // rename() cannot replace it
    EXPECT_THROW(write_image(target, ramp(4, 4)), Error);
    EXPECT_EQ(entries(tmp.path()), 1u);
    EXPECT_TRUE(std::filesystem::is_directory(target));
}

TEST(WriteFailure, PathUnderProcIsRefusedWithAMessage) {
    // Tests run as root, so a read-only folder made with chmod would still be writable; /proc is
    // not writable even for root.
    try {
        write_image("/proc/hdrtone-test.pfm", ramp(2, 2));
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/proc/hdrtone-test.pfm: cannot create the output file"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists("/proc/hdrtone-test.pfm"));
}

TEST(NonFinite, EveryWriterWritesNanAndInfinityAsZeroWithOneWarning) {
    Image img = ramp(3, 2);
    img.values()[0] = std::numeric_limits<float>::quiet_NaN();
    img.values()[4] = std::numeric_limits<float>::infinity();
    img.values()[8] = -std::numeric_limits<float>::infinity();
    for (const Format& f : formats()) {
        for (Range range : {Range::hdr, Range::ldr}) {
            SCOPED_TRACE(std::string(f.name));
            WriteReport report;
            const auto bytes = encode_image(img, f, {.range = range}, &report);
            ASSERT_FALSE(report.warnings.empty());
            EXPECT_EQ(report.warnings[0], "3 NaN or infinite values were written as 0");
            const Image back = decode_image(bytes, "x").image;
            for (float v : back.values()) EXPECT_TRUE(std::isfinite(v));
            // 0, give or take RGBE's half step of the shared exponent (0.5 * 2^-7 here).
            EXPECT_LT(back.values()[0], 0.005f);
            EXPECT_LT(back.values()[4], 0.01f);
        }
    }
}

TEST(NonFinite, FiniteImagesGetNoWarning) {
    WriteReport report;
    encode_image(ramp(3, 2), *find_format("pfm"), {}, &report);
    EXPECT_TRUE(report.warnings.empty());
}

TEST(MemoryLimit, RefusesBeforeReadingThePixels) {
    const std::string pfm = test::read_bytes(test::data_file("pfm/reference_le.pfm"));
    const ReadOptions tight{.max_memory = 16, .bytes_per_pixel = 12};
    try {
        decode_image(test::span_of(pfm), "ref.pfm", tight);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("more than the memory limit of 16 bytes"), std::string::npos)
            << e.what();
        EXPECT_TRUE(e.has_position());
    }
    const Image img = decode_image(test::span_of(pfm), "ref.pfm").image;
    const std::uint64_t exact = img.pixel_count() * 12;
    EXPECT_NO_THROW(decode_image(test::span_of(pfm), "ref.pfm", {.max_memory = exact, .bytes_per_pixel = 12}));
    EXPECT_THROW(decode_image(test::span_of(pfm), "ref.pfm", {.max_memory = exact - 1, .bytes_per_pixel = 12}),
                 Error);
}

}  // namespace
}  // namespace hdrtone
