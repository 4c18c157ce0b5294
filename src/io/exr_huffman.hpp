// SPDX-License-Identifier: MIT
#pragma once
// OpenEXR's Huffman coding of 16-bit words (used by PIZ; OpenEXR's ImfHuf / internal_huf).
//
// Stream: five little-endian uint32 (im, iM, table length in bytes, number of code bits, 0),
// the packed code lengths of symbols im..iM, then the code bits, most significant bit first.
// Symbols are 0..65536: the words, plus one run symbol (iM, one past the largest word) that
// repeats the previous word as many more times as the next 8 bits say.
//
// Code lengths are packed in 6 bits each: 0..58 a length, 59..62 a run of 2..5 unused symbols,
// 63 followed by 8 bits n a run of n + 6 unused symbols. Codes are canonical, longest first:
// the codes of the longest length count up from 0, and each shorter length starts at
// (start + count) / 2 of the next longer one; within a length, symbols take codes in order.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace hdrtone::io::exr {

constexpr std::size_t huffman_symbols = 65537;  // 2^16 words and the run symbol
constexpr int huffman_max_length = 58;

// Appends the compressed form of `words` (which must not be empty) to `out`.
void huffman_compress(std::span<const std::uint16_t> words, std::vector<unsigned char>& out);

// Decodes a whole stream (`in` is exactly the bytes PIZ gives it) into exactly out.size()
// words. Throws CodecError for a bad header, table or code, a truncated stream, or a stream
// that decodes to another number of words.
void huffman_decompress(std::span<const unsigned char> in, std::span<std::uint16_t> out);

// The parts, exposed for the tests.

// Huffman code lengths (at most huffman_max_length) for the frequencies of huffman_symbols
// symbols; unused symbols get 0. At least two frequencies must be non-zero.
std::vector<std::uint8_t> huffman_code_lengths(std::span<const std::uint64_t> frequencies);

// The canonical code of each symbol (meaningful for non-zero lengths); throws CodecError when
// the lengths admit no prefix code in OpenEXR's canonical order.
std::vector<std::uint64_t> huffman_canonical_codes(std::span<const std::uint8_t> lengths);

// Packs lengths[im..iM] (6-bit lengths and zero runs), padded to a byte; appends to `out`.
void huffman_pack_lengths(std::span<const std::uint8_t> lengths, std::size_t im, std::size_t iM,
                          std::vector<unsigned char>& out);
// Unpacks lengths[im..iM] from in[pos...], advancing pos past the table's last byte; the other
// entries of `lengths` (size huffman_symbols) are set to 0.
void huffman_unpack_lengths(std::span<const unsigned char> in, std::size_t& pos, std::size_t im,
                            std::size_t iM, std::span<std::uint8_t> lengths);

}  // namespace hdrtone::io::exr
