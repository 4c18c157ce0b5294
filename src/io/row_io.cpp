// SPDX-License-Identifier: MIT
// Choosing a row reader for a file, and whole-image writes through row writers.

#include "io/row_io.hpp"

#include <cstdio>

namespace hdrtone::io {

std::unique_ptr<RowReader> open_row_reader(const std::filesystem::path& path, const ReadOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return nullptr;  // pipes: read whole
    unsigned char head_bytes[64];
    std::size_t head_size = 0;
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
        head_size = std::fread(head_bytes, 1, sizeof head_bytes, f);
        std::fclose(f);
    }
    const std::span<const unsigned char> head(head_bytes, head_size);
    if (head.empty()) return nullptr;
    for (const Format& f : formats())
        if (f.sniff(head)) return f.row_reader ? f.row_reader(path, options) : nullptr;
    return nullptr;
}

std::optional<RowFile> open_row_file(const std::filesystem::path& path, std::size_t head_bytes) {
    RowFile f;
    std::error_code ec;
    f.size = std::filesystem::file_size(path, ec);
    if (ec) return std::nullopt;
    f.file.reset(std::fopen(path.c_str(), "rb"));
    if (!f.file) return std::nullopt;
    f.head.resize(head_bytes);
    f.head.resize(std::fread(f.head.data(), 1, f.head.size(), f.file.get()));
    return f;
}

WriteReport write_through_rows(const Image& image, RowWriter& writer) {
    // The whole image is one band: no copy.
    if (!image.empty()) writer.write_rows(image);
    return writer.finish();
}

}  // namespace hdrtone::io
