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

#include "hdrtone/error.hpp"
#include "io/formats.hpp"
#include "io/netpbm.hpp"
#include "io/row_io.hpp"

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

namespace {

// The assignment's binary HDR PPM (P6 with #MAX=) and binary greymaps with #MAX= (P5), a band of
// rows per read: the rows are consecutive, of a fixed size.
class BinaryRowReader final : public RowReader {
public:
    BinaryRowReader(std::FILE* file, const Header& h, const std::string& path, const ReadOptions& options)
        : file_(file, &std::fclose), h_(h), path_(path), options_(options) {
        LoadedImage described;
        describe(h_, described);
        info_ = std::move(described.info);
        row_bytes_ = h_.width * (h_.kind == '6' ? 3 : 1) * (h_.maxval > 255 ? 2 : 1);
        scale_ = h_.max.value_or(1.0) / static_cast<double>(h_.maxval);
    }
    int width() const override { return static_cast<int>(h_.width); }
    int height() const override { return static_cast<int>(h_.height); }
    const FileInfo& info() const override { return info_; }
    const std::vector<std::string>& warnings() const override { return warnings_; }

    int read_rows(Image& band, int max_rows) override {
        const int rows = std::min<int>(max_rows, height() - next_);
        if (rows <= 0) return 0;
        if (band.width() != width() || band.height() != rows) band = Image(width(), rows, Image::Uninitialized{});
        const std::uint64_t bytes = row_bytes_ * static_cast<std::uint64_t>(rows);
        block_.resize(bytes);
        if (std::fread(block_.data(), 1, bytes, file_.get()) != bytes)
            throw Error(path_, "cannot read rows " + std::to_string(next_) + " to " + std::to_string(next_ + rows - 1) +
                                   " (the file changed while it was read?)");
        Header window = h_;
        window.raster = 0;
        read_binary(Input(block_, path_, options_, h_.raster + row_bytes_ * static_cast<std::uint64_t>(next_)), window,
                    band, scale_, next_);
        next_ += rows;
        return rows;
    }

private:
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    Header h_;
    std::string path_;
    ReadOptions options_;
    FileInfo info_;
    std::vector<std::string> warnings_;
    std::vector<unsigned char> block_;
    std::uint64_t row_bytes_ = 0;
    double scale_ = 1;
    int next_ = 0;
};

}  // namespace

std::unique_ptr<RowReader> netpbm_row_reader(const std::filesystem::path& path, const ReadOptions& options) {
    std::optional<RowFile> f = open_row_file(path, std::size_t{64} << 10);
    if (!f) return nullptr;
    Header h;
    try {
        h = parse_header(Input(f->head, path.string(), options));
    } catch (const Error&) {
        return nullptr;
    }
    if (h.raster > f->head.size()) return nullptr;
    // Plain P2, P3 (HDR with #MAX= or LDR) rows are found by their text.
    if (h.kind == '2' || h.kind == '3') return plain_row_reader(std::move(*f), h, path.string(), options);
    // Binary HDR files only: LDR ones (no #MAX=) take read_image, which decodes their input
    // encoding.
    if ((h.kind != '5' && h.kind != '6') || !h.max) return nullptr;
    const std::uint64_t needed = h.width * (h.kind == '6' ? 3 : 1) * (h.maxval > 255 ? 2 : 1) * h.height;
    if (f->size < h.raster || f->size - h.raster < needed) return nullptr;  // read_netpbm words it
    if (::fseeko(f->file.get(), static_cast<off_t>(h.raster), SEEK_SET) != 0) return nullptr;
    return std::make_unique<BinaryRowReader>(f->file.release(), h, path.string(), options);
}

}  // namespace hdrtone::io

