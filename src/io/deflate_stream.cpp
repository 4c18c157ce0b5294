// SPDX-License-Identifier: MIT
// The zlib stream (RFC 1950) around DEFLATE pieces compressed in parallel: the 2-byte header,
// pieces at fixed offsets of the input (each with the 32 KiB before it as its dictionary,
// compressed on the thread pool and emitted in order), and the Adler-32, combined from the
// pieces' own sums.

#include <algorithm>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "io/deflate_piece.hpp"
#include "io/deflate_tables.hpp"

namespace hdrtone::io {

namespace {

// Pieces compressed per parallel batch: enough to keep the pool busy, few enough to bound the
// buffered input (2 MiB) and output. The batch does not change the bytes.
constexpr std::size_t batch_pieces = 8;

// RFC 1950 section 2.2: CM = 8, CINFO = 7 (32 KiB window), FLEVEL from the level, and FCHECK
// making CMF * 256 + FLG a multiple of 31.
std::vector<unsigned char> zlib_header(int level) {
    const unsigned cmf = 0x78;
    const unsigned flevel = level <= 1 ? 0 : level <= 5 ? 1 : level == 6 ? 2 : 3;
    unsigned flg = flevel << 6;
    flg += 31 - (cmf * 256 + flg) % 31;
    return {static_cast<unsigned char>(cmf), static_cast<unsigned char>(flg)};
}

// Compresses data[dictionary, size) as pieces of zlib_piece_bytes, the last one final when
// `final` (otherwise the payload must be whole pieces), and hands each piece's bytes to `sink`
// in order. Returns the Adler-32 of the payload continued from `adler`.
template <typename Sink>
std::uint32_t compress_pieces(std::span<const unsigned char> data, std::size_t dictionary,
                              int level, bool final, std::uint32_t adler, Sink&& sink) {
    const std::size_t payload = data.size() - dictionary;
    const std::size_t count = final ? std::max<std::size_t>(1, (payload + zlib_piece_bytes - 1) /
                                                                   zlib_piece_bytes)
                                    : payload / zlib_piece_bytes;
    for (std::size_t first = 0; first < count; first += batch_pieces) {
        const std::size_t n = std::min(batch_pieces, count - first);
        std::vector<std::vector<unsigned char>> out(n);
        std::vector<std::uint32_t> sums(n);
        parallel_for(static_cast<int>(n), [&](int k) {
            const std::size_t i = first + static_cast<std::size_t>(k);
            const std::size_t begin = dictionary + i * zlib_piece_bytes;
            const std::size_t end = std::min(data.size(), begin + zlib_piece_bytes);
            const std::size_t from = begin > deflate::window_size ? begin - deflate::window_size : 0;
            const bool last = final && i + 1 == count;
            out[k].reserve(zlib_piece_bytes / 2);
            deflate::deflate_piece(data.subspan(from, end - from), begin - from, level, last,
                                   out[k]);
            sums[k] = adler32(data.subspan(begin, end - begin));
        });
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t begin = dictionary + (first + k) * zlib_piece_bytes;
            adler = adler32_combine(adler, sums[k],
                                    std::min(zlib_piece_bytes, data.size() - begin));
            sink(std::span<const unsigned char>(out[k]));
        }
    }
    return adler;
}

void append_be32(std::vector<unsigned char>& out, std::uint32_t v) {
    for (int k = 3; k >= 0; --k) out.push_back(static_cast<unsigned char>(v >> (8 * k)));
}

}  // namespace

ZlibWriter::ZlibWriter(Sink sink, int level) : sink_(std::move(sink)), level_(std::clamp(level, 0, 9)) {}

void ZlibWriter::write(std::span<const unsigned char> data) {
    const std::size_t batch = batch_pieces * zlib_piece_bytes;
    while (!data.empty()) {
        const std::size_t room = dictionary_ + batch - buffer_.size();
        const std::size_t n = std::min(room, data.size());
        buffer_.insert(buffer_.end(), data.begin(), data.begin() + static_cast<std::ptrdiff_t>(n));
        data = data.subspan(n);
        // A full batch is compressed only when more input follows, so that the last piece is
        // always compressed by finish() as the final one.
        if (buffer_.size() == dictionary_ + batch && !data.empty()) compress_buffered(false);
    }
}

void ZlibWriter::compress_buffered(bool final) {
    if (!started_) {
        const std::vector<unsigned char> header = zlib_header(level_);
        sink_(header);
        started_ = true;
    }
    adler_ = compress_pieces(buffer_, dictionary_, level_, final, adler_, sink_);
    // Keep the last 32 KiB as the next piece's dictionary (the payload was whole pieces).
    const std::size_t keep = std::min<std::size_t>(deflate::window_size, buffer_.size());
    buffer_.erase(buffer_.begin(), buffer_.end() - static_cast<std::ptrdiff_t>(keep));
    dictionary_ = keep;
}

void ZlibWriter::finish() {
    if (finished_) return;
    compress_buffered(true);
    std::vector<unsigned char> trailer;
    append_be32(trailer, adler_);
    sink_(trailer);
    finished_ = true;
}

std::vector<unsigned char> zlib_compress(std::span<const unsigned char> data, int level) {
    // The same pieces as a ZlibWriter would make, straight from `data` without buffering.
    level = std::clamp(level, 0, 9);
    std::vector<unsigned char> out = zlib_header(level);
    out.reserve(data.size() / 2 + 64);
    const std::uint32_t adler = compress_pieces(data, 0, level, true, 1,
        [&](std::span<const unsigned char> piece) { out.insert(out.end(), piece.begin(), piece.end()); });
    append_be32(out, adler);
    return out;
}

}  // namespace hdrtone::io
