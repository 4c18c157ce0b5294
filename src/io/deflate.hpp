// SPDX-License-Identifier: MIT
#pragma once
// zlib streams (RFC 1950) holding DEFLATE data (RFC 1951), as PNG's IDAT chunks carry them.
//
//   std::vector<unsigned char> z = zlib_compress(bytes);          // level 6, like zlib's default
//   std::vector<unsigned char> back = zlib_decompress(z, bytes.size());
//
// The decompressor writes into a buffer of exactly the expected size and never past it, so a
// stream that inflates to more (a decompression bomb) stops with an error instead of growing.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace hdrtone::io {

// A corrupt or truncated zlib stream. `offset()` is the byte of the compressed stream where the
// problem was found (for a PNG, a byte of the concatenated IDAT data, which the reader maps back
// to the file); what() says what was expected and what was found, without the offset.
class ZlibError : public std::runtime_error {
  public:
    ZlibError(std::size_t offset, const std::string& message)
        : std::runtime_error(message), offset_(offset) {}
    std::size_t offset() const { return offset_; }

  private:
    std::size_t offset_;
};

// Compresses `data` into one zlib stream. `level` 0 stores, 1-3 match greedily, 4-9 match lazily
// with longer hash chains (the same trade-offs as zlib's levels); values outside 0-9 are clamped.
std::vector<unsigned char> zlib_compress(std::span<const unsigned char> data, int level = 6);

// Inflates one zlib stream that must decode to exactly `expected_size` bytes and end with a
// matching Adler-32. Bytes after the checksum are ignored. Throws ZlibError. The output is
// allocated up front, so callers bound `expected_size` first (the PNG reader checks the image
// size against max_pixels and against what the compressed size can possibly hold).
std::vector<unsigned char> zlib_decompress(std::span<const unsigned char> in,
                                           std::size_t expected_size);
// The same into a buffer the caller owns (of exactly the expected size), for readers that
// inflate many blocks into one reused buffer (OpenEXR's ZIP blocks).
void zlib_decompress_into(std::span<const unsigned char> in, std::span<unsigned char> out);

}  // namespace hdrtone::io
