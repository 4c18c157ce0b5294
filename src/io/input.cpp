// SPDX-License-Identifier: MIT
#include "io/input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace hdrtone::io {

namespace {

// "512 bytes", "3.5 MiB", "12.0 GiB".
std::string bytes_text(double bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (bytes >= 1024.0 && u < 6) {
        bytes /= 1024.0;
        ++u;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
    return buf;
}

}  // namespace

void Input::fail_text(std::size_t offset, const std::string& message) const {
    offset = std::min(offset, bytes_.size());
    std::uint64_t line =
        1 + std::count(bytes_.begin(), bytes_.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
    throw Error(path_, FilePosition{offset, line}, message);
}

void Input::fail_binary(std::size_t offset, const std::string& message) const {
    throw Error(path_, FilePosition{base_ + std::min(offset, bytes_.size()), 0}, message);
}

void Input::check_size(std::uint64_t width, std::uint64_t height, std::size_t offset,
                       bool text) const {
    auto fail = [&](const std::string& m) {
        if (text) fail_text(offset, m);
        fail_binary(offset, m);
    };
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    if (width == 0 || height == 0) fail("image size " + size + " is empty");
    if (width > 0x7fffffff || height > 0x7fffffff) fail("image size " + size + " is too large");
    if (width * height > options_.max_pixels) {
        fail("image size " + size + " has " + std::to_string(width * height) +
             " pixels, more than the limit of " + std::to_string(options_.max_pixels));
    }
    const std::uint64_t per_pixel = std::max<std::uint64_t>(options_.bytes_per_pixel, 1);
    if (options_.max_memory > 0 && width * height > options_.max_memory / per_pixel) {
        fail("image size " + size + " needs about " +
             bytes_text(static_cast<double>(width * height) * static_cast<double>(per_pixel)) +
             ", more than the memory limit of " + bytes_text(static_cast<double>(options_.max_memory)));
    }
}

std::string quote(std::string_view text) {
    std::string out = "\"";
    std::size_t n = 0;
    for (unsigned char c : text) {
        if (++n > 24) {
            out += "...";
            break;
        }
        if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
            out += static_cast<char>(c);
        } else {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            out += buf;
        }
    }
    return out + "\"";
}

std::uint64_t clamp_infinities(std::span<float> values) {
    std::uint64_t overflowed = 0;
    for (float& v : values) {
        if (std::isinf(v) && v > 0) {
            v = std::numeric_limits<float>::max();
            ++overflowed;
        }
    }
    return overflowed;
}

std::string overflow_warning(const std::string& path, std::uint64_t count, std::string_view why) {
    return quote_name(path) + ": " + std::to_string(count) + " value" + (count == 1 ? " was" : "s were") +
           " beyond the largest float (3.4e38) and clamped to it (" + std::string(why) + ")";
}

std::uint64_t clamp_overflow(LoadedImage& result, const std::string& path, std::string_view why) {
    const std::uint64_t overflowed = clamp_infinities(result.image.values());
    if (overflowed > 0) result.warnings.push_back(overflow_warning(path, overflowed, why));
    return overflowed;
}

}  // namespace hdrtone::io
