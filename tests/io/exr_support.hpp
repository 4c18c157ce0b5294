// SPDX-License-Identifier: MIT
#pragma once
// Helpers of the OpenEXR tests: writing into memory, reading through io::read_exr, comparing.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "hdrtone/io.hpp"
#include "io/exr.hpp"
#include "support/test_support.hpp"

namespace hdrtone::test {

class MemorySink final : public ByteSink {
public:
    void write(std::span<const unsigned char> bytes) override { data.insert(data.end(), bytes.begin(), bytes.end()); }
    std::vector<unsigned char> data;
};

inline std::vector<unsigned char> exr_bytes(const Image& image, ExrWriteOptions exr) {
    MemorySink sink;
    WriteOptions options;
    options.exr = exr;
    io::write_exr(image, options, sink);
    return sink.data;
}

inline LoadedImage read_exr_file(const std::filesystem::path& path, const ReadOptions& options = {}) {
    const std::string bytes = read_bytes(path);
    return io::read_exr({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, path.string(), options);
}

// Compares two images: bit-exact when max_ulp_rel == 0, else |a - b| <= tol * max(1, |b|)
// (NaN matches NaN). Reports the first few differences with x, y, channel and both values.
inline void expect_images_match(const Image& got, const Image& want, double tol, const std::string& what) {
    ASSERT_EQ(got.width(), want.width()) << what;
    ASSERT_EQ(got.height(), want.height()) << what;
    int failures = 0;
    for (int y = 0; y < got.height() && failures < 5; ++y)
        for (int x = 0; x < got.width() && failures < 5; ++x)
            for (int c = 0; c < 3; ++c) {
                const float a = got.at(x, y)[c], b = want.at(x, y)[c];
                bool same = tol == 0 ? std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) ||
                                           (std::isnan(a) && std::isnan(b))
                                     : (std::isnan(a) && std::isnan(b)) || a == b ||
                                           std::fabs(double(a) - double(b)) <= tol * std::max(1.0, std::fabs(double(b)));
                if (!same) {
                    ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") channel " << "RGB"[c] << ": got " << a
                                  << ", expected " << b;
                    ++failures;
                }
            }
}

// Runs a shell command; returns its exit status.
inline int shell(const std::string& command) {
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace hdrtone::test
