// SPDX-License-Identifier: MIT
#pragma once
// What the OpenEXR reader decides before it decodes a pixel (the part, the layer, each
// channel's role, every chunk checked against the block it must hold), and the decoding of one
// chunk into rows of floats: shared by the whole-image reader (exr_read.cpp) and the row reader
// (exr_rows.cpp), so both give the same values and the same messages.

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hdrtone/image.hpp"
#include "io/exr.hpp"
#include "io/input.hpp"

namespace hdrtone::io::exr {

enum Role : int {
    role_r = 0,
    role_g = 1,
    role_b = 2,
    role_y = 3,
    role_ry = 4,
    role_by = 5,
    role_none = -1
};

// One chunk after its header was checked.
struct Chunk {
    std::uint64_t at = 0;    // offset of the chunk in the file
    std::uint64_t data = 0;  // offset of its compressed data
    std::size_t size = 0;
    BlockShape shape;
    std::size_t raw_size = 0;
};

struct ReadPlan {
    FileHeader header;
    std::size_t part_index = 0;
    Compression compression = Compression::none;
    std::string layer;        // "" for the base layer
    std::vector<Role> roles;  // per channel of the part
    bool has_rgb = false;
    bool yc = false;           // luminance/chroma (Y, RY, BY)
    bool rgb_half = false;     // exactly one R, G and B, HALF, full resolution
    bool every_value = false;  // the blocks write every value of the image (no zero fill needed)
    bool subsampled = false;   // some R, G, B or Y channel is subsampled
    int width = 0, height = 0;
    std::vector<Chunk> chunks;  // level 0, in offset-table order
    const PartHeader& part() const { return header.parts[part_index]; }
};

// `n` bytes of the file at `offset` (the caller checked offset + n <= file size).
using FileBytes = std::function<const unsigned char*(std::uint64_t offset, std::size_t n)>;

// Parses and checks everything before decoding; `in` holds at least the header(s) (errors name
// its offsets), `file_size` is the size of the whole file, `bytes` gives the offset tables and
// chunk headers. Throws Error as read_image does.
ReadPlan plan_read(const Input& in, std::uint64_t file_size, const FileBytes& bytes);

// Decodes chunk `c` from its compressed bytes into `rows`, the rows of the data window from
// line `y_origin` on, 3 * width floats each; returns what was wrong with the block, if anything.
std::optional<std::string> decode_chunk(const ReadPlan& plan, const Chunk& c,
                                        std::span<const unsigned char> packed, float* rows,
                                        int y_origin);

// The message of a block that failed to decode (thrown at the chunk's offset).
std::string block_error(const ReadPlan& plan, std::size_t index, const std::string& what);

// Grey (Y in G) to R, G, B, and the file's primaries to Rec. 709, in place on rows of the
// image (not for luminance/chroma or subsampled images, whose reconstruction needs neighbours);
// a warning is added when the chromaticities define no colour space and `warn` is set.
void finish_rows(Image& rows, const ReadPlan& plan, const std::string& path,
                 const ReadOptions& options, std::vector<std::string>* warnings);

// What read_image reports about the file.
FileInfo read_info(const ReadPlan& plan);

}  // namespace hdrtone::io::exr
