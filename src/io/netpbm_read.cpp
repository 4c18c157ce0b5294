// SPDX-License-Identifier: MIT
// Netpbm reader: P1-P6, with the assignment's extensions (a `#MAX=<real>` header comment and
// colour resolutions up to 2^63 - 1). On load v = s * MAX / c, computed in double.
// This file chooses the strategy (netpbm.hpp lists them).

#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "io/formats.hpp"
#include "io/netpbm.hpp"

namespace hdrtone::io {

using namespace netpbm;

bool sniff_netpbm(std::span<const unsigned char> head) {
    return head.size() >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6' &&
           (head.size() == 2 || is_space(head[2]) || head[2] == '#');
}

namespace {

// Samples are at most c, so values s * MAX / c overflow a float only when MAX does.
void clamp_netpbm_overflow(const Header& h, LoadedImage& result, const std::string& path) {
    if (h.max && *h.max > static_cast<double>(std::numeric_limits<float>::max()))
        clamp_overflow(result, path, "#MAX=" + h.max_text);
}

}  // namespace

LoadedImage read_netpbm(std::span<const unsigned char> bytes, const std::string& path,
                        const ReadOptions& options) {
    Input in(bytes, path, options);
    Header h = parse_header(in);

    // Check that the file can hold the claimed raster before allocating it.
    const std::uint64_t pixels = h.width * h.height;
    const std::uint64_t have = in.size() - std::min(h.raster, in.size());
    const bool plain = h.kind <= '3';
    if (plain) {
        const std::uint64_t samples = pixels * (h.kind == '3' ? 3 : 1);
        // A plain sample takes a digit, and all but the last a separator (P1: one digit).
        const std::uint64_t min_bytes = h.kind == '1' ? samples : 2 * samples - 1;
        const bool too_short = h.kind == '1' ? samples > have : samples > (have + 1) / 2;
        if (too_short) {
            in.fail_text(in.size(), "too few samples: " + std::to_string(h.width) + "x" +
                                        std::to_string(h.height) + " needs " + std::to_string(samples) +
                                        " samples, at least " + std::to_string(min_bytes) +
                                        " bytes, but only " + std::to_string(have) + " remain");
        }
    }

    if (!plain) check_binary_raster(in, h);

    LoadedImage result;
    result.image = Image(static_cast<int>(h.width), static_cast<int>(h.height), Image::Uninitialized{});
    const double m = h.max.value_or(1.0);
    const double scale = m / static_cast<double>(h.maxval);
    switch (h.kind) {
        case '1': read_plain_bits(in, h, result.image); break;
        case '2':
        case '3':
            read_plain_raster(in, h, result.image.values().data(), pixels * (h.kind == '3' ? 3 : 1), scale,
                              h.kind == '3' ? 1 : 3);
            break;
        default: read_binary(in, h, result.image, scale); break;
    }

    clamp_netpbm_overflow(h, result, path);
    describe(h, result);
    return result;
}

std::optional<LoadedImage> read_netpbm_file(const std::filesystem::path& path, const ReadOptions& options) {
    // Plain rasters of big files only (smaller ones are read whole); the header must be within
    // the first 64 KiB.
    constexpr std::size_t big_file = std::size_t{8} << 20;
    constexpr std::size_t head_bytes = std::size_t{64} << 10;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
    const std::uint64_t file_size = std::filesystem::file_size(path, ec);
    if (ec || file_size <= big_file) return std::nullopt;
    std::vector<unsigned char> head(head_bytes);
    {
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
        if (!file) return std::nullopt;
        head.resize(std::fread(head.data(), 1, head.size(), file.get()));
    }
    Header h;
    try {
        if (!sniff_netpbm(std::span<const unsigned char>(head.data(), std::min<std::size_t>(head.size(), 64))))
            return std::nullopt;
        h = parse_header(Input(head, path.string(), options));
    } catch (const Error&) {
        return std::nullopt;
    }
    if ((h.kind != '2' && h.kind != '3') || h.raster >= head.size()) return std::nullopt;
    const int channels_per_sample = h.kind == '3' ? 1 : 3;
    const std::uint64_t samples = h.width * h.height * (h.kind == '3' ? 3 : 1);
    if (samples > (file_size - h.raster + 1) / 2) return std::nullopt;
    LoadedImage result;
    result.image = Image(static_cast<int>(h.width), static_cast<int>(h.height), Image::Uninitialized{});
    const double scale = h.max.value_or(1.0) / static_cast<double>(h.maxval);
    if (!read_plain_file(path, h, file_size, result.image.values().data(), samples, scale, channels_per_sample))
        return std::nullopt;
    clamp_netpbm_overflow(h, result, path.string());
    describe(h, result);
    return result;
}

}  // namespace hdrtone::io

