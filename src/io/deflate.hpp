// SPDX-License-Identifier: MIT
#pragma once
// zlib streams (RFC 1950) holding DEFLATE data (RFC 1951), as PNG's IDAT chunks carry them.
//
//   std::vector<unsigned char> z = zlib_compress(bytes);          // level 6, like zlib's default
//   std::vector<unsigned char> back = zlib_decompress(z, bytes.size());
//
//   ZlibWriter writer([&](std::span<const unsigned char> z) { /* next compressed bytes */ }, 6);
//   writer.write(first_rows);  writer.write(more_rows);  writer.finish();
//
// The compressor cuts its input into pieces of `zlib_piece_bytes` and compresses them on the
// thread pool, each with the previous 32 KiB as a dictionary its matches may reach into, joined
// by empty stored blocks (a "sync flush") as pigz does. The pieces sit at fixed offsets of the
// whole input, so the bytes depend neither on the thread count nor on how the input is cut into
// write() calls: zlib_compress(data) equals a ZlibWriter fed the same bytes in any chunks.
//
// The decompressor writes into a buffer of exactly the expected size and never past it, so a
// stream that inflates to more (a decompression bomb) stops with an error instead of growing.

#include <cstddef>
#include <cstdint>
#include <functional>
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

// Input bytes per independently compressed piece (the last may be shorter).
constexpr std::size_t zlib_piece_bytes = std::size_t{1} << 18;

// Compresses a stream of bytes into one zlib stream, handing the compressed bytes to `sink` as
// they are ready (in order; possibly in many calls). `level` 0 stores, 1-3 match greedily, 4-9
// match lazily with longer hash chains (the trade-offs of zlib's levels); values outside 0-9
// are clamped. The sink may throw; the writer is then unusable.
class ZlibWriter {
  public:
    using Sink = std::function<void(std::span<const unsigned char>)>;
    explicit ZlibWriter(Sink sink, int level = 6);
    void write(std::span<const unsigned char> data);
    // Compresses what is left, ends the stream with its Adler-32. Nothing may be written after.
    void finish();

  private:
    void compress_buffered(bool final);

    Sink sink_;
    int level_;
    // The last (up to) 32 KiB already compressed, then the bytes not yet compressed.
    std::vector<unsigned char> buffer_;
    std::size_t dictionary_ = 0;
    std::uint32_t adler_ = 1;
    bool started_ = false, finished_ = false;
};

// The whole of `data` through a ZlibWriter, as one vector.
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
