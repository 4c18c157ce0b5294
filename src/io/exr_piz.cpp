// SPDX-License-Identifier: MIT
// OpenEXR's PIZ compression (Technical Introduction, "PIZ"; OpenEXR's ImfPizCompressor and
// internal_piz.c describe the same steps):
//   1. the block's words (each HALF one 16-bit word, each UINT/FLOAT two, low word first) are
//      regrouped into one plane per channel;
//   2. the set of word values that occur is stored as a bitmap of 65536 bits, of which only
//      the bytes minNonZero..maxNonZero are written (value 0 is implied), and each word is
//      replaced by its rank among the occurring values (a lookup table), so that the
//      wavelet can work on at most 14 bits when few values occur;
//   3. each plane's word interleave (once per word of a sample) is wavelet-transformed;
//   4. all words are Huffman-coded.
// Block: uint16 minNonZero, uint16 maxNonZero, the bitmap bytes (when min <= max),
// int32 length of the Huffman stream, the Huffman stream.

#include <algorithm>
#include <string>
#include <vector>

#include "io/bytes.hpp"
#include "io/exr_codec.hpp"
#include "io/exr_huffman.hpp"
#include "io/exr_planes.hpp"
#include "io/exr_wavelet.hpp"

namespace hdrtone::io::exr {

namespace {

constexpr std::size_t bitmap_bytes = 8192;  // 65536 bits

std::string num(std::uint64_t v) { return std::to_string(v); }

void wavelet_planes(std::span<std::uint16_t> words, const std::vector<ChannelPlane>& planes,
                    std::uint16_t max_value, bool encode) {
    for (const ChannelPlane& p : planes) {
        for (std::size_t j = 0; j < p.words; ++j) {
            if (encode) {
                wavelet_encode(words, p.start + j, p.nx, p.words, p.ny, p.nx * p.words, max_value);
            } else {
                wavelet_decode(words, p.start + j, p.nx, p.words, p.ny, p.nx * p.words, max_value);
            }
        }
    }
}

}  // namespace

void decompress_piz(std::span<const unsigned char> in, std::span<unsigned char> out,
                    std::span<const Channel> channels, const BlockShape& shape) {
    std::size_t total = 0;
    std::vector<ChannelPlane> planes = channel_planes(channels, shape, out.size(), total);
    if (out.empty()) {
        if (!in.empty()) {
            throw CodecError("expected no PIZ data for an empty block, found " + num(in.size()) +
                             " bytes");
        }
        return;
    }
    if (in.size() < 4) {
        throw CodecError("expected the 4-byte PIZ bitmap range, found " + num(in.size()) +
                         " bytes");
    }
    const std::size_t min_nonzero = load_le16(in.data());
    const std::size_t max_nonzero = load_le16(in.data() + 2);
    std::size_t pos = 4;
    if (max_nonzero >= bitmap_bytes) {
        throw CodecError("expected a PIZ bitmap range within 8192 bytes, found bytes " +
                         num(min_nonzero) + ".." + num(max_nonzero));
    }
    std::vector<unsigned char> bitmap(bitmap_bytes, 0);
    if (min_nonzero <= max_nonzero) {  // else no bitmap (OpenEXR writes 8191, 0 for all zeros)
        const std::size_t n = max_nonzero - min_nonzero + 1;
        if (n > in.size() - pos) {
            throw CodecError("expected " + num(n) + " PIZ bitmap bytes, found " +
                             num(in.size() - pos));
        }
        std::copy_n(in.data() + pos, n, bitmap.begin() + static_cast<std::ptrdiff_t>(min_nonzero));
        pos += n;
    }
    // The reverse table: rank -> value; 0 always occurs.
    thread_local std::vector<std::uint16_t> lut(65536);
    std::size_t k = 0;
    for (std::size_t v = 0; v < 65536; ++v) {
        if (v == 0 || (bitmap[v >> 3] >> (v & 7) & 1)) lut[k++] = static_cast<std::uint16_t>(v);
    }
    std::fill(lut.begin() + static_cast<std::ptrdiff_t>(k), lut.end(), std::uint16_t{0});
    const auto max_value = static_cast<std::uint16_t>(k - 1);

    if (in.size() - pos < 4) {
        throw CodecError("expected the 4-byte PIZ Huffman length, found " + num(in.size() - pos) +
                         " bytes");
    }
    const std::uint32_t length = load_le32(in.data() + pos);
    pos += 4;
    if (length > in.size() - pos) {
        throw CodecError("expected a PIZ Huffman stream of at most " + num(in.size() - pos) +
                         " bytes, found a length of " + num(length));
    }
    // Per thread, reused: every word is written by the decoder (or it throws), so no fill.
    thread_local std::vector<std::uint16_t> buffer;
    if (buffer.size() < total) buffer.resize(total);
    const std::span<std::uint16_t> words(buffer.data(), total);
    huffman_decompress(in.subspan(pos, length), words);
    wavelet_planes(words, planes, max_value, false);
    // A hostile stream can produce ranks above max_value; those map to 0, as in OpenEXR
    // (its table is zero beyond the last rank).
    for (std::uint16_t& w : words) w = lut[w];
    from_planes(words, out, planes, shape);
}

std::vector<unsigned char> compress_piz(std::span<const unsigned char> raw,
                                        std::span<const Channel> channels,
                                        const BlockShape& shape) {
    std::size_t total = 0;
    std::vector<ChannelPlane> planes = channel_planes(channels, shape, raw.size(), total);
    std::vector<unsigned char> out;
    if (raw.empty()) return out;
    std::vector<std::uint16_t> words(total);
    to_planes(raw, words, planes, shape);

    std::vector<unsigned char> bitmap(bitmap_bytes, 0);
    for (std::uint16_t w : words) bitmap[w >> 3] |= static_cast<unsigned char>(1u << (w & 7));
    bitmap[0] &= 0xfe;  // 0 is implied
    std::size_t min_nonzero = bitmap_bytes - 1, max_nonzero = 0;
    for (std::size_t i = 0; i < bitmap_bytes; ++i) {
        if (bitmap[i] != 0) {
            min_nonzero = std::min(min_nonzero, i);
            max_nonzero = std::max(max_nonzero, i);
        }
    }
    std::vector<std::uint16_t> lut(65536, 0);  // value -> rank
    std::uint16_t k = 0;
    for (std::size_t v = 0; v < 65536; ++v) {
        if (v == 0 || (bitmap[v >> 3] >> (v & 7) & 1)) lut[v] = k++;
    }
    const auto max_value = static_cast<std::uint16_t>(k - 1);  // k wraps to 0 when all occur
    for (std::uint16_t& w : words) w = lut[w];

    out.reserve(raw.size() / 2 + 8192);
    out.push_back(static_cast<unsigned char>(min_nonzero));
    out.push_back(static_cast<unsigned char>(min_nonzero >> 8));
    out.push_back(static_cast<unsigned char>(max_nonzero));
    out.push_back(static_cast<unsigned char>(max_nonzero >> 8));
    if (min_nonzero <= max_nonzero) {
        out.insert(out.end(), bitmap.begin() + static_cast<std::ptrdiff_t>(min_nonzero),
                   bitmap.begin() + static_cast<std::ptrdiff_t>(max_nonzero) + 1);
    }
    wavelet_planes(words, planes, max_value, true);
    const std::size_t length_at = out.size();
    out.resize(out.size() + 4);
    huffman_compress(words, out);
    const std::size_t length = out.size() - length_at - 4;
    for (int b = 0; b < 4; ++b) out[length_at + b] = static_cast<unsigned char>(length >> (8 * b));
    return out;
}

}  // namespace hdrtone::io::exr
