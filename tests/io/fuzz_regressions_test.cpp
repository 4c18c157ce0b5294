// SPDX-License-Identifier: MIT
// Every input the fuzzers (fuzz/read_fuzzer.cpp) ever crashed on, kept under
// tests/fuzz/regressions/<target>/<what-it-broke>, replayed with the fuzzer's checks: the
// reader (read-<format>: that format's reader called directly; read-auto: decode_image) throws
// only hdrtone::Error, and whatever decodes is written by every writer in both ranges and
// decodes again to the same size with finite values only. zlib/: fuzz/zlib_fuzzer.cpp's checks
// (two bytes of expected size, then a zlib stream).

#include <gtest/gtest.h>

#include <cmath>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "io/deflate.hpp"
#include "io/format_bytes.hpp"
#include "support/corpus.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

class FuzzRegression : public testing::TestWithParam<std::string> {};

void expect_zlib_checks(const std::string& bytes) {
    ASSERT_GE(bytes.size(), 2u);
    const auto data = test::span_of(bytes);
    const std::size_t expected = static_cast<std::size_t>(data[0]) << 8 | data[1];
    try {
        EXPECT_EQ(io::zlib_decompress(data.subspan(2), expected).size(), expected);
    } catch (const io::ZlibError& e) {
        EXPECT_LE(e.offset(), bytes.size() - 2) << e.what();
    }
    for (int level = 0; level <= 9; ++level) {
        const std::vector<unsigned char> z = io::zlib_compress(data, level);
        EXPECT_EQ(io::zlib_decompress(z, data.size()), std::vector<unsigned char>(data.begin(), data.end()));
    }
}

TEST_P(FuzzRegression, ReadsOrFailsCleanlyAndWritesFiniteFiles) {
    const std::string name = GetParam();
    const std::string target = name.substr(0, name.find('/'));
    if (target == "zlib") return expect_zlib_checks(test::read_bytes(test::fuzz_regressions_dir() / name));
    ASSERT_EQ(target.rfind("read-", 0), 0u) << "unknown target folder " << target;
    const std::string format = target.substr(5);
    const Format* direct = format == "auto" ? nullptr : find_format(format);
    ASSERT_TRUE(format == "auto" || direct) << "no format " << format;
    const std::string bytes = test::read_bytes(test::fuzz_regressions_dir() / name);
    const ReadOptions options{.max_pixels = std::uint64_t{1} << 20};
    LoadedImage loaded;
    try {
        loaded = direct ? direct->read(test::span_of(bytes), name, options)
                        : decode_image(test::span_of(bytes), name, options);
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(name, 0), 0u) << e.what();
        return;
    }
    for (const Format& f : formats()) {
        for (Range range : {Range::hdr, Range::ldr}) {
            SCOPED_TRACE(std::string(f.name) + (range == Range::hdr ? " hdr" : " ldr"));
            const auto written = encode_image(loaded.image, f, {.range = range});
            const Image again = decode_image(written, "<written>").image;
            ASSERT_EQ(again.width(), loaded.image.width());
            ASSERT_EQ(again.height(), loaded.image.height());
            for (float v : again.values()) ASSERT_TRUE(std::isfinite(v)) << v;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Files, FuzzRegression, testing::ValuesIn(test::corpus_files(test::fuzz_regressions_dir())),
                         [](const auto& info) { return test::corpus_test_name(info.param); });

}  // namespace
}  // namespace hdrtone
