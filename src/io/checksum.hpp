// SPDX-License-Identifier: MIT
#pragma once
// The two checksums of PNG and zlib: CRC-32 (PNG spec 5.5, ISO 3309 polynomial) over every
// chunk's type and data, and Adler-32 (RFC 1950 section 8.2) over a zlib stream's content.

#include <cstdint>
#include <span>

namespace hdrtone::io {

// CRC-32 with the reflected polynomial 0xedb88320, initial value and final xor 0xffffffff.
// `crc` is the value for the bytes before `data` (0 to start), so a chunk's CRC can be
// computed over its type and its data in two calls.
std::uint32_t crc32(std::span<const unsigned char> data, std::uint32_t crc = 0);

// Adler-32: s1 = 1 + sum of the bytes, s2 = sum of the s1's, both modulo 65521, s2 << 16 | s1.
// `adler` is the value for the bytes before `data` (1 to start).
std::uint32_t adler32(std::span<const unsigned char> data, std::uint32_t adler = 1);

// The Adler-32 of A followed by B from adler32(A), adler32(B) and B's length, so that pieces
// can be summed in parallel.
std::uint32_t adler32_combine(std::uint32_t first, std::uint32_t second, std::uint64_t second_size);

}  // namespace hdrtone::io
