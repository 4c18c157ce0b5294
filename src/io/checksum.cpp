// SPDX-License-Identifier: MIT
#include "io/checksum.hpp"

#include <array>
#include <cstddef>

namespace hdrtone::io {

namespace {

// Slicing-by-8: tables[k][b] is the CRC of byte b followed by k zero bytes, so eight input
// bytes are folded into the register with eight independent look-ups per step.
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;

constexpr CrcTables make_crc_tables() {
    CrcTables t{};
    for (std::uint32_t b = 0; b < 256; ++b) {
        std::uint32_t c = b;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;
        t[0][b] = c;
    }
    for (int k = 1; k < 8; ++k)
        for (int b = 0; b < 256; ++b) t[k][b] = (t[k - 1][b] >> 8) ^ t[0][t[k - 1][b] & 0xff];
    return t;
}

constexpr CrcTables crc_tables = make_crc_tables();

// Little-endian 32-bit load, independent of the host's byte order.
inline std::uint32_t load_le32(const unsigned char* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
           std::uint32_t{p[3]} << 24;
}

constexpr std::uint32_t adler_base = 65521;  // largest prime below 2^16 (RFC 1950 section 8.2)
// The most bytes that can be summed before s2 may overflow 32 bits: the largest n with
// 255 n (n + 1) / 2 + (n + 1) (base - 1) <= 2^32 - 1. Deferring the modulo this long is what
// makes Adler-32 cheap.
constexpr std::size_t adler_nmax = 5552;

}  // namespace

std::uint32_t crc32(std::span<const unsigned char> data, std::uint32_t crc) {
    const auto& t = crc_tables;
    std::uint32_t c = ~crc;
    const unsigned char* p = data.data();
    std::size_t n = data.size();
    for (; n >= 8; n -= 8, p += 8) {
        const std::uint32_t lo = load_le32(p) ^ c;
        const std::uint32_t hi = load_le32(p + 4);
        c = t[7][lo & 0xff] ^ t[6][(lo >> 8) & 0xff] ^ t[5][(lo >> 16) & 0xff] ^ t[4][lo >> 24] ^
            t[3][hi & 0xff] ^ t[2][(hi >> 8) & 0xff] ^ t[1][(hi >> 16) & 0xff] ^ t[0][hi >> 24];
    }
    for (; n > 0; --n, ++p) c = t[0][(c ^ *p) & 0xff] ^ (c >> 8);
    return ~c;
}

std::uint32_t adler32(std::span<const unsigned char> data, std::uint32_t adler) {
    std::uint32_t s1 = adler & 0xffff, s2 = adler >> 16;
    const unsigned char* p = data.data();
    std::size_t n = data.size();
    while (n > 0) {
        std::size_t block = n < adler_nmax ? n : adler_nmax;
        n -= block;
        for (; block >= 4; block -= 4, p += 4) {
            s1 += p[0];
            s2 += s1;
            s1 += p[1];
            s2 += s1;
            s1 += p[2];
            s2 += s1;
            s1 += p[3];
            s2 += s1;
        }
        for (; block > 0; --block, ++p) {
            s1 += *p;
            s2 += s1;
        }
        s1 %= adler_base;
        s2 %= adler_base;
    }
    return s2 << 16 | s1;
}

std::uint32_t adler32_combine(std::uint32_t first, std::uint32_t second, std::uint64_t second_size) {
    // Summing B after A starts s1 at s1(A) instead of 1, which adds s1(A) - 1 to each of B's
    // n running sums: s1 = s1(A) + s1(B) - 1, s2 = s2(A) + s2(B) + n (s1(A) - 1), mod 65521.
    const std::uint64_t n = second_size % adler_base;
    const std::uint64_t a1 = first & 0xffff, a2 = first >> 16;
    const std::uint64_t b1 = second & 0xffff, b2 = second >> 16;
    const std::uint64_t s1 = (a1 + b1 + adler_base - 1) % adler_base;
    const std::uint64_t s2 = (a2 + b2 + n * ((a1 + adler_base - 1) % adler_base)) % adler_base;
    return static_cast<std::uint32_t>(s2 << 16 | s1);
}

}  // namespace hdrtone::io
