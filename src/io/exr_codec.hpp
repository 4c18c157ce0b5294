// SPDX-License-Identifier: MIT
#pragma once
// The block codecs of OpenEXR, behind one interface, so the file reader (exr_read.cpp) and
// writer (exr_write.cpp) need not know how each compression works.
//
// A block is one chunk of an EXR part: a group of scanlines (1 for NONE/RLE/ZIPS, 16 for ZIP
// and PXR24, 32 for PIZ and B44/B44A) or one tile. Its uncompressed bytes are laid out as for
// NONE compression (OpenEXR's "Xdr" order): for each line y of the block from top to bottom,
// for each channel in the header's (alphabetical) order, when y % y_sampling == 0, the
// channel's samples of that line (those x of the block with x % x_sampling == 0), each
// little-endian: UINT 4 bytes, HALF 2 bytes, FLOAT 4 bytes. Coordinates are absolute (the
// data window's), because sampling is relative to x = 0, y = 0.
//
// A decompressor writes exactly out.size() bytes (the caller computes the size from the
// block's shape and refuses sizes beyond its memory limit first) and throws CodecError when
// the data is corrupt or decodes to any other size; it never reads outside `in` nor writes
// outside `out`.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdrtone::io::exr {

enum class PixelType : int { uint = 0, half = 1, float32 = 2 };

// The compression field of the header (the numbers are the file's).
enum class Compression : int {
    none = 0, rle = 1, zips = 2, zip = 3, piz = 4, pxr24 = 5, b44 = 6, b44a = 7,
    dwaa = 8, dwab = 9, htj2k = 10  // refused by the reader with a message naming them
};

struct Channel {
    std::string name;
    PixelType type = PixelType::half;
    int x_sampling = 1;
    int y_sampling = 1;
    bool p_linear = false;  // pLinear flag (B44 uses it for HALF channels)
};

// The rectangle of a block, in absolute pixel coordinates (inclusive min, exclusive max).
struct BlockShape {
    int x0 = 0, y0 = 0;
    int width = 0, height = 0;
};

// A corrupt block: what was expected and found, without file or offset (the reader adds them).
class CodecError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Number of samples of `channel` in `count` coordinates starting at `start` (x or y).
inline int sampled_count(int start, int count, int sampling) {
    // How many v in [start, start + count) have v % sampling == 0 (v may be negative).
    auto floor_div = [](long a, long b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
    const long first = floor_div(static_cast<long>(start) + sampling - 1, sampling);
    const long last = floor_div(static_cast<long>(start) + count - 1, sampling);
    return last >= first ? static_cast<int>(last - first + 1) : 0;
}

inline std::size_t type_size(PixelType t) { return t == PixelType::half ? 2 : 4; }

// Lines per block of each scanline compression (tiles: one tile per block).
int lines_per_block(Compression c);

// Decompression of one block into `out` (exactly its uncompressed size). NONE is a copy.
// exr_codec.cpp dispatches to the codec files (exr_rle_zip.cpp, exr_piz.cpp, exr_pxr24.cpp,
// exr_b44.cpp).
void decompress_block(Compression c, std::span<const unsigned char> in, std::span<unsigned char> out,
                      std::span<const Channel> channels, const BlockShape& shape);

// Compression of one block's uncompressed bytes, for the writer (NONE, RLE, ZIPS, ZIP, PIZ).
// When the result would not be smaller than the input, the writer stores the raw bytes
// instead (as OpenEXR does; the reader recognises a block whose size equals the raw size).
std::vector<unsigned char> compress_block(Compression c, std::span<const unsigned char> raw,
                                          std::span<const Channel> channels,
                                          const BlockShape& shape);

// The individual codecs (each in its own file).
void decompress_rle(std::span<const unsigned char> in, std::span<unsigned char> out);
std::vector<unsigned char> compress_rle(std::span<const unsigned char> raw);
void decompress_zip(std::span<const unsigned char> in, std::span<unsigned char> out);
std::vector<unsigned char> compress_zip(std::span<const unsigned char> raw);
void decompress_piz(std::span<const unsigned char> in, std::span<unsigned char> out,
                    std::span<const Channel> channels, const BlockShape& shape);
std::vector<unsigned char> compress_piz(std::span<const unsigned char> raw,
                                        std::span<const Channel> channels, const BlockShape& shape);
void decompress_pxr24(std::span<const unsigned char> in, std::span<unsigned char> out,
                      std::span<const Channel> channels, const BlockShape& shape);
// B44 and B44A (B44A's flat 3-byte blocks are recognised from the data itself).
void decompress_b44(std::span<const unsigned char> in, std::span<unsigned char> out,
                    std::span<const Channel> channels, const BlockShape& shape);

}  // namespace hdrtone::io::exr
