// SPDX-License-Identifier: MIT
#pragma once
// The unsigned decimal integers of the plain netpbm rasters (P2, P3), read and written without
// per-number overhead: an 8 MP raster holds 25 million of them.
//
// Reading takes two steps. scan_decimals() counts the numbers of a piece of text and says
// whether it is clean: nothing but digits and netpbm whitespace. parse_clean_decimals() then
// reads a clean piece eight bytes at a time. Anything unusual (any other byte, more than 19
// digits, a value above the limit) sends the caller to its exact byte-by-byte path, which also
// words the error; so the fast path needs no error messages and few branches.

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "io/bytes.hpp"

namespace hdrtone::io {

struct DecimalScan {
    std::uint64_t numbers = 0;  // runs of digits
    bool clean = true;          // only digits and whitespace (space, \t, \n, \v, \f, \r)
};

DecimalScan scan_decimals(std::span<const unsigned char> text);

namespace decimal_detail {

// In clean text bit 4 tells digits ('0'-'9' are 0x30-0x39) from whitespace (0x09-0x0d, 0x20).
constexpr unsigned char digit_bit = 0x10;
constexpr std::uint64_t digit_bits = 0x1010101010101010;
// The most digits read into 64 bits without an overflow check: 10^19 - 1 < 2^64.
constexpr int max_digits = 19;

constexpr std::array<std::uint64_t, 20> powers_of_ten = [] {
    std::array<std::uint64_t, 20> p{};
    p[0] = 1;
    for (std::size_t i = 1; i < p.size(); ++i) p[i] = p[i - 1] * 10;
    return p;
}();

// How many of the 8 bytes of x (first byte in the low bits) are digits before the first
// whitespace byte: 0 to 8. Only for clean text.
inline int leading_digits(std::uint64_t x) { return std::countr_zero(~x & digit_bits) >> 3; }

// The value of the first n (1 to 8) bytes of x, all digits. Shifting them to the top makes the
// zero bytes below them leading zeros; then digits are combined in pairs, pairs in fours, fours
// in eights, each step one multiply for all lanes (no lane can carry into the next).
inline std::uint64_t digits_value(std::uint64_t x, int n) {
    x = (x << (64 - 8 * n)) & 0x0f0f0f0f0f0f0f0f;
    x = (x * 10 + (x >> 8)) & 0x00ff00ff00ff00ff;
    x = (x * 100 + (x >> 16)) & 0x0000ffff0000ffff;
    return (x * 10000 + (x >> 32)) & 0xffffffff;
}

// Reads the number starting at the digit *p, whose next 24 bytes may be read, and moves p past
// it. False for more than max_digits digits.
inline bool read_decimal_wide(const unsigned char*& p, std::uint64_t& value) {
    std::uint64_t x = load_le64(p);
    int n = leading_digits(x);
    value = digits_value(x, n);
    p += n;
    if (n < 8) [[likely]]
        return true;
    for (int digits = 8;;) {  // at most two more loads: the third would pass max_digits
        x = load_le64(p);
        n = leading_digits(x);
        if (n == 0) return true;
        digits += n;
        if (digits > max_digits) return false;
        value = value * powers_of_ten[n] + digits_value(x, n);
        p += n;
        if (n < 8) return true;
    }
}

// The same a byte at a time, for the last bytes before `end`.
inline bool read_decimal_narrow(const unsigned char*& p, const unsigned char* end,
                                std::uint64_t& value) {
    const unsigned char* const start = p;
    value = 0;
    for (; p < end && (*p & digit_bit); ++p) {
        if (p - start == max_digits) return false;
        value = value * 10 + (*p & 0x0f);
    }
    return true;
}

}  // namespace decimal_detail

// Reads the first `count` numbers of the text [begin, end), which scan_decimals() found clean,
// and calls store(value) for each in order. Bytes up to readable_end (>= end) may be read; a
// number does not go on past end (end is readable_end or a whitespace byte). Returns false,
// some values stored or not, when a number has more than 19 digits or is above `max`, or when
// there are fewer than `count` numbers: the caller then takes its exact path. Text that is not
// clean (say, a file changed since it was scanned) gives wrong values but no read out of bounds.
template <typename Store>
bool parse_clean_decimals(const unsigned char* begin, const unsigned char* end,
                          const unsigned char* readable_end, std::uint64_t count, std::uint64_t max,
                          Store&& store) {
    using namespace decimal_detail;
    constexpr std::ptrdiff_t wide_bytes = 24;  // what read_decimal_wide may read
    const unsigned char* const wide_end =
        readable_end - std::min<std::ptrdiff_t>(readable_end - begin, wide_bytes);
    const unsigned char* p = begin;
    bool in_range = true;
    for (std::uint64_t i = 0; i < count; ++i) {
        while (p < end && !(*p & digit_bit)) ++p;  // whitespace
        if (p == end) return false;
        std::uint64_t value;
        const bool read =
            p < wide_end ? read_decimal_wide(p, value) : read_decimal_narrow(p, end, value);
        if (!read) return false;
        in_range &= value <= max;  // no branch: a value above max is rare, checked once
        store(value);
    }
    return in_range;
}

namespace decimal_detail {

// "00", "01", ..., "99": two digits per division.
constexpr std::array<char, 200> digit_pairs = [] {
    std::array<char, 200> t{};
    for (int i = 0; i < 100; ++i) {
        t[2 * i] = static_cast<char>('0' + i / 10);
        t[2 * i + 1] = static_cast<char>('0' + i % 10);
    }
    return t;
}();

}  // namespace decimal_detail

// The number of decimal digits of v (1 for 0).
inline int decimal_length(std::uint64_t v) {
    using decimal_detail::powers_of_ten;
    v |= 1;  // 0 has one digit, as 1 has
    // 1233 / 4096 is just above log10(2): the guess is the digit count or one more than it.
    const int guess = (std::bit_width(v) * 1233) >> 12;
    return guess + 1 - (v < powers_of_ten[guess]);
}

// Writes v, which has `length` digits (decimal_length), in decimal at p and returns the end:
// the characters of std::to_chars, two digits per division (in 32 bits once v fits).
inline char* write_decimal(char* p, std::uint64_t v, int length) {
    using decimal_detail::digit_pairs;
    char* q = p + length;
    for (; v > 0xffffffff; v /= 100) {
        q -= 2;
        std::memcpy(q, &digit_pairs[2 * (v % 100)], 2);
    }
    auto w = static_cast<std::uint32_t>(v);
    for (; w >= 100; w /= 100) {
        q -= 2;
        std::memcpy(q, &digit_pairs[2 * (w % 100)], 2);
    }
    if (w >= 10) {
        std::memcpy(q - 2, &digit_pairs[2 * w], 2);
    } else {
        q[-1] = static_cast<char>('0' + w);
    }
    return p + length;
}

// Writes v in decimal at p, which has room for 20 characters, and returns the end.
inline char* format_decimal(char* p, std::uint64_t v) {
    return write_decimal(p, v, decimal_length(v));
}

}  // namespace hdrtone::io
