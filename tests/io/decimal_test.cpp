// SPDX-License-Identifier: MIT
// The decimal helpers of the plain netpbm rasters (src/io/decimal.hpp): formatting against
// std::to_chars, scanning and parsing against a byte-by-byte reading of the same text.

#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "io/decimal.hpp"

namespace hdrtone::io {
namespace {

constexpr std::uint64_t u64_max = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t i64_max = std::numeric_limits<std::int64_t>::max();

std::string to_chars_text(std::uint64_t v) {
    char buf[24];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

std::string format_text(std::uint64_t v) {
    char buf[24];
    return std::string(buf, format_decimal(buf, v));
}

// 0, 9, 10, 99, 100, ... around every power of ten and of two, and the largest values.
std::vector<std::uint64_t> edge_values() {
    std::vector<std::uint64_t> v{0,   1,   9,       10,          11,      99,
                                 100, 101, i64_max, i64_max - 1, u64_max, u64_max - 1};
    for (std::uint64_t p = 10; p <= u64_max / 10; p *= 10)
        for (std::uint64_t x : {p - 1, p, p + 1, 10 * p - 1}) v.push_back(x);
    v.push_back(std::uint64_t{10000000000000000000u});  // 10^19, the only power with 20 digits
    for (int b = 1; b < 64; ++b)
        for (std::uint64_t x :
             {(std::uint64_t{1} << b) - 1, std::uint64_t{1} << b, (std::uint64_t{1} << b) + 1})
            v.push_back(x);
    return v;
}

TEST(DecimalFormat, MatchesToCharsOnEdgeValues) {
    for (std::uint64_t v : edge_values()) {
        EXPECT_EQ(format_text(v), to_chars_text(v)) << v;
        EXPECT_EQ(decimal_length(v), static_cast<int>(to_chars_text(v).size())) << v;
    }
}

TEST(DecimalFormat, MatchesToCharsOnRandomValuesOfEveryWidth) {
    std::mt19937_64 random(12345);
    for (int bits = 1; bits <= 64; ++bits) {
        for (int i = 0; i < 2000; ++i) {
            const std::uint64_t v =
                bits == 64 ? random() : random() & ((std::uint64_t{1} << bits) - 1);
            ASSERT_EQ(format_text(v), to_chars_text(v)) << v;
        }
    }
}

TEST(DecimalFormat, WritesNothingPastItsLength) {
    char buf[24];
    std::fill(std::begin(buf), std::end(buf), '#');
    char* end = format_decimal(buf, 4711);
    EXPECT_EQ(end - buf, 4);
    EXPECT_EQ(buf[4], '#');
}

std::span<const unsigned char> bytes_of(const std::string& s) {
    return {reinterpret_cast<const unsigned char*>(s.data()), s.size()};
}

// The reference: numbers are runs of digits; clean when nothing but digits and whitespace.
DecimalScan scan_by_hand(const std::string& text) {
    DecimalScan s;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const bool digit = text[i] >= '0' && text[i] <= '9';
        s.numbers += digit && (i == 0 || !(text[i - 1] >= '0' && text[i - 1] <= '9'));
        s.clean &= digit || std::string_view(" \t\n\v\f\r").find(text[i]) != std::string_view::npos;
    }
    return s;
}

TEST(DecimalScan, CountsNumbersBetweenEveryKindOfWhitespace) {
    for (char space : std::string(" \t\n\v\f\r")) {
        const std::string text =
            "12" + std::string(1, space) + "3" + std::string(3, space) + "456" + space;
        const DecimalScan s = scan_decimals(bytes_of(text));
        EXPECT_EQ(s.numbers, 3u) << static_cast<int>(space);
        EXPECT_TRUE(s.clean) << static_cast<int>(space);
    }
    EXPECT_EQ(scan_decimals({}).numbers, 0u);
    EXPECT_TRUE(scan_decimals({}).clean);
    EXPECT_EQ(scan_decimals(bytes_of("7")).numbers, 1u);
    EXPECT_EQ(scan_decimals(bytes_of("   ")).numbers, 0u);
}

TEST(DecimalScan, AnyOtherByteMakesTheTextUnclean) {
    // Neighbours of the digits and of the whitespace bytes, signs, comments, NUL and 0xff.
    for (int c : {0, 1, 8, 0x0e, 0x1f, 0x21, int{'#'}, int{'+'}, int{'-'}, int{'.'}, int{'/'},
                  int{':'}, int{'x'}, 0x7f, 0x80, 0xb0, 0xff}) {
        std::string text = "1 2 3 ";
        text[2] = static_cast<char>(c);
        EXPECT_FALSE(scan_decimals(bytes_of(text)).clean) << c;
        EXPECT_FALSE(scan_decimals(bytes_of(std::string(1, static_cast<char>(c)))).clean) << c;
    }
}

TEST(DecimalScan, NumbersAcrossItsInternalBlocksCountOnce) {
    // The scan counts in blocks of 255 bytes; numbers straddling every offset near the seams.
    for (std::size_t offset = 240; offset < 530; ++offset) {
        std::string text(offset, ' ');
        text += "1234567 89";
        text += std::string(300, '\n');
        text[3] = '5';
        const DecimalScan expect = scan_by_hand(text), s = scan_decimals(bytes_of(text));
        ASSERT_EQ(s.numbers, expect.numbers) << offset;
        ASSERT_TRUE(s.clean);
    }
}

TEST(DecimalScan, AgreesWithAByteByByteCountOnRandomText) {
    std::mt19937 random(7);
    const std::string alphabet = "0123456789 \t\n\v\f\r";
    for (int round = 0; round < 200; ++round) {
        std::string text(random() % 2000, ' ');
        for (char& c : text) c = alphabet[random() % alphabet.size()];
        if (round % 4 == 3 && !text.empty()) text[random() % text.size()] = 'z';
        const DecimalScan expect = scan_by_hand(text), s = scan_decimals(bytes_of(text));
        ASSERT_EQ(s.clean, expect.clean) << round;
        if (expect.clean) {
            ASSERT_EQ(s.numbers, expect.numbers) << round;
        }
    }
}

// parse_clean_decimals over all of `text`, readable up to `readable` bytes (>= text.size(),
// the rest whitespace): the values, or nullopt when it gives up.
std::optional<std::vector<std::uint64_t>> parse(const std::string& text, std::uint64_t count,
                                                std::uint64_t max = u64_max,
                                                std::size_t readable = 0) {
    // An allocation of exactly the readable bytes, so that AddressSanitizer sees any read past.
    const std::size_t size = std::max(readable, text.size());
    const auto bytes = std::make_unique<unsigned char[]>(size);
    std::fill(bytes.get(), bytes.get() + size, ' ');
    std::copy(text.begin(), text.end(), bytes.get());
    const unsigned char* d = bytes.get();
    std::vector<std::uint64_t> values;
    if (!parse_clean_decimals(d, d + text.size(), d + size, count, max,
                              [&](std::uint64_t v) { values.push_back(v); }))
        return std::nullopt;
    return values;
}

TEST(DecimalParse, ReadsNumbersBetweenEveryKindOfWhitespace) {
    for (char space : std::string(" \t\n\v\f\r")) {
        const std::string s(1, space);
        const std::string text = s + s + "12" + s + "0" + s + s + s + "4294967296" + s + "7";
        const std::vector<std::uint64_t> expect{12, 0, 4294967296, 7};
        EXPECT_EQ(parse(text, 4), expect) << static_cast<int>(space);
        EXPECT_EQ(parse(text, 4, u64_max, text.size() + 64), expect) << static_cast<int>(space);
    }
}

TEST(DecimalParse, EveryLengthAndAlignmentFarFromAndNearTheEnd) {
    // Lengths 1 to 19, the number at every offset within a word: the eight-byte path (plenty of
    // readable bytes after the text) and the byte path (the text ends the readable bytes).
    const std::string digits = "9876543210123456789";
    for (std::size_t length = 1; length <= 19; ++length) {
        const std::uint64_t value = std::stoull(digits.substr(0, length));
        for (std::size_t offset = 0; offset < 9; ++offset) {
            const std::string text = std::string(offset, ' ') + digits.substr(0, length) + " 5";
            for (std::size_t readable : {text.size(), text.size() + 40}) {
                const auto got = parse(text, 2, u64_max, readable);
                ASSERT_TRUE(got) << length << " digits at " << offset;
                EXPECT_EQ(*got, (std::vector<std::uint64_t>{value, 5}))
                    << length << " at " << offset;
            }
        }
    }
}

TEST(DecimalParse, LeadingZeros) {
    // Up to 19 digits, zeros included (20 are left to the exact path, see below).
    EXPECT_EQ(parse("000123 0000000000 0000000000000000001", 3, u64_max, 100),
              (std::vector<std::uint64_t>{123, 0, 1}));
    EXPECT_EQ(parse("0000000042", 1), (std::vector<std::uint64_t>{42}));
}

TEST(DecimalParse, NineteenDigitsAreReadTwentyAreLeftToTheExactPath) {
    const std::string i64 = std::to_string(i64_max), nines = "9999999999999999999";
    for (std::size_t readable : {std::size_t{0}, std::size_t{100}}) {
        EXPECT_EQ(parse(i64 + " " + nines, 2, u64_max, readable),
                  (std::vector<std::uint64_t>{i64_max, 9999999999999999999u}));
        // 20 digits may not fit 64 bits: the fast path gives up, whatever the value.
        EXPECT_EQ(parse(std::to_string(u64_max), 1, u64_max, readable), std::nullopt);
        EXPECT_EQ(parse("00000000000000000001", 1, u64_max, readable), std::nullopt);
        EXPECT_EQ(parse("1 184467440737095516160", 2, u64_max, readable), std::nullopt);
    }
}

TEST(DecimalParse, ValuesAboveTheLimitFail) {
    EXPECT_EQ(parse("10 11 10", 3, 10), std::nullopt);
    EXPECT_EQ(parse("10 11 10", 3, 11), (std::vector<std::uint64_t>{10, 11, 10}));
    EXPECT_EQ(parse(std::to_string(i64_max) + " 0", 2, i64_max - 1, 64), std::nullopt);
}

TEST(DecimalParse, StopsAfterCountNumbers) {
    EXPECT_EQ(parse("1 2 3 4", 2), (std::vector<std::uint64_t>{1, 2}));
    EXPECT_EQ(parse("1 2 3 4", 0), (std::vector<std::uint64_t>{}));
}

TEST(DecimalParse, RandomCleanTextAgreesWithStoull) {
    std::mt19937_64 random(99);
    const std::string spaces = " \t\n\v\f\r";
    for (int round = 0; round < 100; ++round) {
        std::string text;
        std::vector<std::uint64_t> expect;
        for (int i = 0; i < 500; ++i) {
            const std::uint64_t v = random() >> (random() % 64);
            text += std::string(1 + random() % 2, spaces[random() % spaces.size()]);
            text += std::string(random() % 3 == 0 ? random() % 3 : 0, '0') + std::to_string(v);
            expect.push_back(v);
        }
        const std::size_t readable = round % 2 ? text.size() : text.size() + 30;
        const auto got = parse(text, expect.size(), u64_max, readable);
        // Leading zeros may push a number past 19 digits: then the fast path rightly gives up.
        bool long_number = false;
        for (std::size_t i = 0, run = 0; i < text.size(); ++i) {
            run = text[i] >= '0' && text[i] <= '9' ? run + 1 : 0;
            long_number |= run > 19;
        }
        if (long_number) {
            EXPECT_EQ(got, std::nullopt) << round;
        } else {
            EXPECT_EQ(got, expect) << round;
        }
    }
}

}  // namespace
}  // namespace hdrtone::io
