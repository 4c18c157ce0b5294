// SPDX-License-Identifier: MIT
#pragma once
// The constants of the DEFLATE format (RFC 1951 section 3.2.5 and 3.2.7), shared by the
// compressor and the decompressor.

#include <array>
#include <cstdint>
#include <string>

namespace hdrtone::io::deflate {

constexpr int max_bits = 15;                 // longest literal/length or distance code
constexpr int max_code_length_bits = 7;      // longest code of the code length alphabet
constexpr int literal_length_symbols = 288;  // 286 and 287 take part in the fixed code only
constexpr int distance_symbols = 30;
constexpr int code_length_symbols = 19;
constexpr int end_of_block = 256;
constexpr int min_match = 3;
constexpr int max_match = 258;
constexpr std::uint32_t window_size = 32768;

// Length codes 257..285: base length and extra bits (section 3.2.5).
constexpr std::array<std::uint16_t, 29> length_base{3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                                    15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                                    67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint8_t, 29> length_extra{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
// Distance codes 0..29: base distance and extra bits.
constexpr std::array<std::uint16_t, 30> distance_base{
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<std::uint8_t, 30> distance_extra{0, 0, 0,  0,  1,  1,  2,  2,  3,  3,
                                                      4, 4, 5,  5,  6,  6,  7,  7,  8,  8,
                                                      9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
// The order in which the code length code's lengths are sent (section 3.2.7).
constexpr std::array<std::uint8_t, 19> code_length_order{16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                         11, 4,  12, 3, 13, 2, 14, 1, 15};

// The fixed Huffman code's lengths (section 3.2.6).
constexpr int fixed_literal_length(int symbol) {
    return symbol < 144 ? 8 : symbol < 256 ? 9 : symbol < 280 ? 7 : 8;
}
constexpr int fixed_distance_length = 5;

// The code lengths of a dynamic block's literal/length and distance codes (RFC 1951 3.2.7),
// read with the code length code: `next()` refills the input and returns the next symbol (after
// decoding it) and the byte position it was at, or -1 for an invalid code; `bits(n)` reads n
// extra bits; `fail(at, message)` throws. Shared by the whole-buffer and the streaming inflater.
template <typename Lengths, typename Next, typename Bits, typename Fail>
void read_code_lengths(Lengths& lengths, int total, Next next, Bits bits, Fail fail) {
    for (int i = 0; i < total;) {
        const auto [sym, at] = next();
        if (sym < 0) fail(at, "invalid code in the code lengths");
        if (sym < 16) {
            lengths[i++] = static_cast<std::uint8_t>(sym);
            continue;
        }
        std::uint8_t value = 0;
        int repeat = 0;
        if (sym == 16) {
            if (i == 0) fail(at, "code length repeat (16) with no previous length");
            value = lengths[i - 1];
            repeat = 3 + static_cast<int>(bits(2));
        } else if (sym == 17) {
            repeat = 3 + static_cast<int>(bits(3));
        } else {
            repeat = 11 + static_cast<int>(bits(7));
        }
        if (i + repeat > total)
            fail(at, "code length repeat runs past the " + std::to_string(total) + " lengths of the block");
        for (int k = 0; k < repeat; ++k) lengths[i++] = value;
    }
}

}  // namespace hdrtone::io::deflate
