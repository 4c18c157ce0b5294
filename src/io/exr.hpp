// SPDX-License-Identifier: MIT
#pragma once
// OpenEXR (after "The OpenEXR File Layout" and "Technical Introduction to OpenEXR"):
// single- and multi-part files of scanline or tiled images, read into hdrtone's RGB image, and
// single-part scanline files written. The block codecs are behind exr_codec.hpp.
//
//   exr_header.cpp  magic, version flags, attributes, validation, the `info` fields
//   exr_read.cpp    offset tables, blocks (in parallel), channel mapping, windows, colour
//   exr_write.cpp   the writer

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/primaries.hpp"
#include "hdrtone/io.hpp"
#include "io/exr_codec.hpp"
#include "io/input.hpp"

namespace hdrtone::io {

// True for the magic number 76 2f 31 01.
bool sniff_exr(std::span<const unsigned char> head);
LoadedImage read_exr(std::span<const unsigned char> bytes, const std::string& path,
                     const ReadOptions& options);
WriteReport write_exr(const Image& image, const WriteOptions& options, ByteSink& out);
// The header fields alone (what `hdrtone info` shows), without decoding any pixel.
FileInfo read_exr_info(std::span<const unsigned char> bytes, const std::string& path, const ReadOptions& options);

namespace exr {

// Inclusive pixel rectangle (box2i).
struct Box {
    int x_min = 0, y_min = 0, x_max = -1, y_max = -1;
    std::int64_t width() const { return std::int64_t{x_max} - x_min + 1; }
    std::int64_t height() const { return std::int64_t{y_max} - y_min + 1; }
};

enum class LevelMode : int { one = 0, mipmap = 1, ripmap = 2 };

struct Tiling {
    std::uint32_t x_size = 0, y_size = 0;
    LevelMode level_mode = LevelMode::one;
    bool round_up = false;
};

struct PartHeader {
    std::string name;  // "" for single-part files without a name attribute
    std::string type;  // scanlineimage, tiledimage, deepscanline, deeptile ("" when absent)
    std::vector<Channel> channels;  // alphabetical, as in the file
    int compression = -1;           // the file's number (may be outside the enum)
    Box data_window, display_window;
    int line_order = 0;  // 0 increasing y, 1 decreasing y, 2 random (tiles)
    bool tiled = false;
    Tiling tiling;
    bool has_chromaticities = false;
    Chromaticities chromaticities;
    bool has_chunk_count = false;
    std::int64_t chunk_count = 0;  // the attribute, or computed by the reader
    std::size_t header_at = 0;     // file offset of the part's first attribute
    // Every attribute as (name, type: value text), in file order, for `info`.
    std::vector<std::pair<std::string, std::string>> attributes;
};

struct FileHeader {
    int version = 2;
    bool single_tiled = false, long_names = false, non_image = false, multipart = false;
    std::vector<PartHeader> parts;
    std::size_t offset_tables_at = 0;  // first byte after the header(s)
};

// Parses and validates the header(s): every attribute the reader needs is present, of the
// right type and size, the windows are well formed, sampling and tile sizes positive.
// Throws Error at the offending byte. Does not look at the offset tables.
FileHeader parse_header(const Input& in);

// The fields of `hdrtone info`, like exrheader prints them.
std::vector<std::pair<std::string, std::string>> describe(const FileHeader& header);

std::string compression_name(int compression);
std::string pixel_type_name(PixelType type);

}  // namespace exr
}  // namespace hdrtone::io
