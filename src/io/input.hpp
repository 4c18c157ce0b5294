// SPDX-License-Identifier: MIT
#pragma once
// Internal helpers shared by the format readers: the bytes of one file and how to report a
// problem at a place in it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"

namespace hdrtone::io {

class Input {
public:
    // `base`: the file offset of bytes[0], for readers that hold a window of the file (row
    // readers); binary errors name base + offset (text errors are for headers, read from 0).
    Input(std::span<const unsigned char> bytes, const std::string& path,
          const ReadOptions& options, std::uint64_t base = 0)
        : bytes_(bytes), path_(path), options_(options), base_(base) {}

    std::span<const unsigned char> bytes() const { return bytes_; }
    std::size_t size() const { return bytes_.size(); }
    const unsigned char* data() const { return bytes_.data(); }
    const std::string& path() const { return path_; }
    const ReadOptions& options() const { return options_; }

    // Throws Error at `offset`; text formats also get the line number (counted only here, on
    // the error path, so readers need not track lines).
    [[noreturn]] void fail_text(std::size_t offset, const std::string& message) const;
    [[noreturn]] void fail_binary(std::size_t offset, const std::string& message) const;

    // Rejects images that are empty, larger than max_pixels, or whose width * height overflows,
    // before anything is allocated.
    void check_size(std::uint64_t width, std::uint64_t height, std::size_t offset,
                    bool text) const;

private:
    std::span<const unsigned char> bytes_;
    const std::string& path_;
    const ReadOptions& options_;
    std::uint64_t base_ = 0;
};

// Readers that scale integer samples (HDR PPM by #MAX / c, RGBE by 1 / EXPOSURE) in double can
// make values beyond the largest float, which the conversion turns into +infinity. Those are
// replaced by the largest float (the file means "brighter than anything", which the operators
// would otherwise see as invalid, that is 0, black) and, when there are any, a warning naming
// the file, the count and `why` is added. Returns the count.
std::uint64_t clamp_overflow(LoadedImage& result, const std::string& path, std::string_view why);
// Its two halves, for row readers: the replacement (returns the count) and the warning.
std::uint64_t clamp_infinities(std::span<float> values);
std::string overflow_warning(const std::string& path, std::uint64_t count, std::string_view why);

// `text` quoted for an error message: at most 24 characters, control bytes escaped.
std::string quote(std::string_view text);

}  // namespace hdrtone::io
