// SPDX-License-Identifier: MIT
#include "io/decimal.hpp"

namespace hdrtone::io {

namespace {

// 1 or 0 in a byte, not a bool: the vectoriser keeps byte lanes only with byte arithmetic.
unsigned char is_digit(unsigned char c) { return static_cast<unsigned char>(c - '0') < 10; }
// A sum, not an or, of the two exclusive cases: GCC turns an or of comparisons into a 64-bit
// bit test, which the vectoriser cannot do on bytes.
unsigned char is_space(unsigned char c) {
    const unsigned char control = static_cast<unsigned char>(c - '\t') < 5;  // \t \n \v \f \r
    const unsigned char blank = c == ' ';
    return control + blank;
}

// The numbers starting in the n bytes at d (n <= 255, so that the count fits a byte), where
// d[-1] is readable; `other` gets a bit for each byte neither a digit nor whitespace.
unsigned char count_starts(const unsigned char* d, int n, unsigned char& other) {
    unsigned char starts = 0, bad = 0;
    for (int j = 0; j < n; ++j) {
        const unsigned char digit = is_digit(d[j]);
        starts += digit & (is_digit(d[j - 1]) ^ 1);
        bad |= (digit | is_space(d[j])) ^ 1;
    }
    other |= bad;
    return starts;
}

}  // namespace

DecimalScan scan_decimals(std::span<const unsigned char> text) {
    DecimalScan scan;
    if (text.empty()) return scan;
    const unsigned char* d = text.data();
    scan.numbers = is_digit(d[0]);
    unsigned char other = (is_digit(d[0]) | is_space(d[0])) ^ 1;
    // Blocks of 255 bytes: without a carried state or a wide counter in the inner loop, GCC
    // vectorises it (16 bytes an instruction).
    constexpr std::size_t block = 255;
    for (std::size_t i = 1; i < text.size(); i += block) {
        const int n = static_cast<int>(std::min(block, text.size() - i));
        scan.numbers += count_starts(d + i, n, other);
    }
    scan.clean = other == 0;
    return scan;
}

}  // namespace hdrtone::io
