// SPDX-License-Identifier: MIT
#pragma once
// Building canonical Huffman codes (RFC 1951 section 3.2.2), for the compressor (lengths from
// frequencies) and for both directions (codes from lengths).

#include <cstdint>
#include <span>

namespace hdrtone::io::deflate {

// Code lengths of at most `limit` bits for symbols with the given frequencies (0: unused).
// At least two symbols get a code, so that a decoder always reads at least one bit.
void limited_lengths(std::span<const std::uint32_t> freq, int limit,
                     std::span<std::uint8_t> lengths);

// The canonical code of each symbol, bit-reversed so that it can be sent least significant bit
// first; symbols of length 0 get 0. Lengths must be at most 15 and not over-subscribed.
void canonical_codes(std::span<const std::uint8_t> lengths, std::span<std::uint16_t> codes);

}  // namespace hdrtone::io::deflate
