// SPDX-License-Identifier: MIT
// zlib/DEFLATE: checksums, round trips, streams made by Python's zlib and by hand, and a corpus
// of corrupt streams that must each fail with a message.

#include "io/deflate.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "io/checksum.hpp"
#include "io/deflate_tables.hpp"

namespace hdrtone::io {
namespace {

using Bytes = std::vector<unsigned char>;

Bytes bytes_of(std::string_view s) { return Bytes(s.begin(), s.end()); }

Bytes random_bytes(std::size_t n, std::uint32_t seed, int alphabet = 256) {
    std::mt19937 rng(seed);
    Bytes b(n);
    for (auto& c : b) c = static_cast<unsigned char>(rng() % static_cast<unsigned>(alphabet));
    return b;
}

// English-like text: words from a small vocabulary, so there are many long matches.
Bytes text_bytes(std::size_t n) {
    const char* words[] = {"the ",  "quick ", "brown ", "fox ",  "jumps ", "over ",
                           "lazy ", "dog ",   "and ",   "tone ", "maps ",  "\n"};
    std::mt19937 rng(7);
    std::string s;
    while (s.size() < n) s += words[rng() % 12];
    s.resize(n);
    return bytes_of(s);
}

// Rows like a filtered PNG scanline: a filter byte and a smooth gradient with noise.
Bytes image_rows(int width, int height) {
    std::mt19937 rng(3);
    Bytes b;
    for (int y = 0; y < height; ++y) {
        b.push_back(static_cast<unsigned char>(y % 5));
        for (int x = 0; x < 3 * width; ++x)
            b.push_back(static_cast<unsigned char>((x / 3 + y) / 4 + rng() % 3));
    }
    return b;
}

void expect_round_trip(const Bytes& data, int level) {
    const Bytes z = zlib_compress(data, level);
    Bytes back;
    ASSERT_NO_THROW(back = zlib_decompress(z, data.size()))
        << "level " << level << ", " << data.size() << " bytes";
    ASSERT_EQ(back.size(), data.size());
    for (std::size_t i = 0; i < data.size(); ++i)
        ASSERT_EQ(back[i], data[i])
            << "byte " << i << " of " << data.size() << " at level " << level;
}

TEST(Checksum, KnownValues) {
    const Bytes digits = bytes_of("123456789");
    EXPECT_EQ(crc32(digits), 0xcbf43926u);  // the standard CRC-32 check value
    EXPECT_EQ(crc32({}), 0u);
    EXPECT_EQ(adler32(bytes_of("Wikipedia")), 0x11e60398u);
    EXPECT_EQ(adler32({}), 1u);
}

TEST(Checksum, IncrementalEqualsWhole) {
    const Bytes data = random_bytes(100003, 1);
    const std::span<const unsigned char> all(data);
    for (std::size_t cut : {0u, 1u, 7u, 5552u, 5553u, 65536u}) {
        EXPECT_EQ(crc32(all.subspan(cut), crc32(all.first(cut))), crc32(all)) << cut;
        EXPECT_EQ(adler32(all.subspan(cut), adler32(all.first(cut))), adler32(all)) << cut;
    }
}

TEST(Checksum, AdlerDefersModuloWithoutOverflow) {
    // All 0xff is the worst case for the deferred modulo; compare with a byte-at-a-time sum.
    const Bytes ones(3 * 5552 + 17, 0xff);
    std::uint64_t s1 = 1, s2 = 0;
    for (unsigned char c : ones) {
        s1 = (s1 + c) % 65521;
        s2 = (s2 + s1) % 65521;
    }
    EXPECT_EQ(adler32(ones), static_cast<std::uint32_t>(s2 << 16 | s1));
}

TEST(Deflate, RoundTripsVariedDataAtEveryLevel) {
    const std::vector<Bytes> inputs = {
        {},
        {42},
        Bytes(65535, 0),
        Bytes(65536, 0),
        random_bytes(65535, 2),
        random_bytes(65536, 3),
        random_bytes(20000, 4, 4),
        text_bytes(100000),
        image_rows(300, 40),
    };
    for (int level = 0; level <= 9; ++level)
        for (const Bytes& data : inputs) expect_round_trip(data, level);
}

TEST(Deflate, RoundTripsAMillionBytes) {
    expect_round_trip(random_bytes(1000000, 5), 6);
    expect_round_trip(text_bytes(1000000), 6);
    expect_round_trip(image_rows(1000, 333), 6);
    expect_round_trip(Bytes(1000000, 'x'), 9);
}

TEST(Deflate, CompressesRedundantDataAndBarelyGrowsRandomData) {
    EXPECT_LT(zlib_compress(Bytes(1000000, 0)).size(), 2000u);
    EXPECT_LT(zlib_compress(text_bytes(100000)).size(), 30000u);
    // Random bytes go into stored blocks: 5 bytes per block of 16384 symbols (in each piece),
    // 5 per empty stored block between pieces, plus the wrapper.
    const std::size_t pieces = (1000000 + zlib_piece_bytes - 1) / zlib_piece_bytes;
    EXPECT_LE(zlib_compress(random_bytes(1000000, 6)).size(),
              1000000u + 5 * pieces * (zlib_piece_bytes / 16384 + 1) + 5 * (pieces - 1) + 6);
}

TEST(Deflate, DecodesPythonZlibStreams) {
    // Made with python3 -c 'import zlib; print(list(zlib.compress(b"hello", 6)))' and friends.
    const Bytes hello = {0x78, 0x9c, 0xcb, 0x48, 0xcd, 0xc9, 0xc9,
                         0x07, 0x00, 0x06, 0x2c, 0x02, 0x15};
    EXPECT_EQ(zlib_decompress(hello, 5), bytes_of("hello"));
    const Bytes empty = {0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01};
    EXPECT_TRUE(zlib_decompress(empty, 0).empty());
    const Bytes a100 = {0x78, 0xda, 0x4b, 0x4c, 0xa4, 0x3d, 0x00, 0x00, 0x7a, 0x47, 0x25, 0xe5};
    EXPECT_EQ(zlib_decompress(a100, 100), Bytes(100, 'a'));
    const Bytes hellos = {0x78, 0x01, 0xcb, 0x48, 0xcd, 0xc9, 0xc9, 0x57,
                          0xc8, 0x40, 0x27, 0x01, 0x68, 0x03, 0x08, 0xb1};
    EXPECT_EQ(zlib_decompress(hellos, 23), bytes_of("hello hello hello hello"));
}

// A zlib stream around hand-made DEFLATE bytes, with the right Adler-32 of `content`.
Bytes wrap(const Bytes& deflate, const Bytes& content) {
    Bytes z = {0x78, 0x01};
    z.insert(z.end(), deflate.begin(), deflate.end());
    const std::uint32_t a = adler32(content);
    for (int k = 3; k >= 0; --k) z.push_back(static_cast<unsigned char>(a >> (8 * k)));
    return z;
}

TEST(Deflate, DecodesHandBuiltStoredAndFixedBlocks) {
    // Stored: BFINAL=0 BTYPE=00, LEN=3 NLEN=~3, "abc"; then a final stored block "de".
    const Bytes stored = {0x00, 0x03, 0x00, 0xfc, 0xff, 'a', 'b', 'c',
                          0x01, 0x02, 0x00, 0xfd, 0xff, 'd', 'e'};
    EXPECT_EQ(zlib_decompress(wrap(stored, bytes_of("abcde")), 5), bytes_of("abcde"));
    // Fixed: 'a' (code 0x91, 8 bits), then length 3 distance 1 (code 257 = 0000001, dist 00000),
    // then end of block, built bit by bit below.
    std::vector<int> bits = {1, 1, 0};  // BFINAL, BTYPE = 01 (LSB first)
    auto code = [&](std::uint32_t c, int n) {
        for (int k = n - 1; k >= 0; --k) bits.push_back((c >> k) & 1);
    };
    code(0x30 + 'a', 8);
    code(1, 7);  // length code 257: length 3
    code(0, 5);  // distance code 0: distance 1
    code(0, 7);  // end of block
    Bytes fixed((bits.size() + 7) / 8, 0);
    for (std::size_t i = 0; i < bits.size(); ++i)
        fixed[i / 8] |= static_cast<unsigned char>(bits[i] << (i % 8));
    EXPECT_EQ(zlib_decompress(wrap(fixed, bytes_of("aaaa")), 4), bytes_of("aaaa"));
}

// Each corrupt stream must throw ZlibError with a message containing `what`.
void expect_corrupt(const Bytes& z, std::size_t expected, const std::string& what) {
    try {
        zlib_decompress(z, expected);
        ADD_FAILURE() << "no error; expected one about \"" << what << "\"";
    } catch (const ZlibError& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        EXPECT_LE(e.offset(), z.size()) << e.what();
    }
}

TEST(Deflate, RejectsCorruptStreams) {
    const Bytes hello = {0x78, 0x9c, 0xcb, 0x48, 0xcd, 0xc9, 0xc9,
                         0x07, 0x00, 0x06, 0x2c, 0x02, 0x15};
    expect_corrupt({}, 5, "truncated");
    expect_corrupt({0x78}, 5, "truncated");
    expect_corrupt({0x79, 0x9c, 0x03, 0x00}, 0, "compression method");
    expect_corrupt({0x88, 0x98, 0x03, 0x00}, 0, "window size");
    expect_corrupt({0x78, 0x9d, 0x03, 0x00}, 0, "FCHECK");
    expect_corrupt({0x78, 0xbb, 0x03, 0x00}, 0, "FDICT");
    Bytes bad_adler = hello;
    bad_adler[12] ^= 1;
    expect_corrupt(bad_adler, 5, "Adler-32");
    expect_corrupt(Bytes(hello.begin(), hello.end() - 2), 5, "truncated");
    expect_corrupt(Bytes(hello.begin(), hello.begin() + 5), 5, "truncated");
    expect_corrupt(hello, 4, "more than the expected 4 bytes");
    expect_corrupt(hello, 6, "inflates to 5 bytes, expected 6");
    expect_corrupt(wrap({0x07}, {}), 0, "block type 3");
    expect_corrupt(wrap({0x01, 0x03, 0x00, 0xfc, 0xfe, 'a', 'b', 'c'}, bytes_of("abc")), 3,
                   "complement");
    expect_corrupt(wrap({0x01, 0x09, 0x00, 0xf6, 0xff, 'a', 'b'}, bytes_of("ab")), 9, "truncated");
    // Fixed block whose first symbol is a match: distance 1 with nothing written yet.
    expect_corrupt(wrap({0x03, 0x02, 0x00}, {}), 3, "reaches back");
    // A stream cut in the middle of a long dynamic block.
    const Bytes text = text_bytes(50000);
    const Bytes z = zlib_compress(text);
    expect_corrupt(Bytes(z.begin(), z.begin() + static_cast<long>(z.size() / 2)), text.size(),
                   "truncated");
    // The bomb: a megabyte of zeros must not be inflated into a buffer for a kilobyte.
    expect_corrupt(zlib_compress(Bytes(1000000, 0)), 1000, "more than the expected 1000 bytes");
}

// Dynamic-block headers with bad code lengths, written bit by bit.
class BitBuilder {
  public:
    void put(std::uint32_t v, int n) {
        for (int k = 0; k < n; ++k) bits_.push_back((v >> k) & 1);
    }
    Bytes bytes() const {
        Bytes b((bits_.size() + 7) / 8 + 8, 0);  // zero padding so the header parses completely
        for (std::size_t i = 0; i < bits_.size(); ++i)
            b[i / 8] |= static_cast<unsigned char>(bits_[i] << (i % 8));
        return b;
    }

  private:
    std::vector<int> bits_;
};

// The start of a final dynamic block: BFINAL, BTYPE = 10, then HLIT - 257, HDIST - 1, HCLEN - 4.
BitBuilder dynamic_block(std::uint32_t hlit, std::uint32_t hdist, std::uint32_t hclen) {
    BitBuilder b;
    b.put(5, 3);
    b.put(hlit, 5);
    b.put(hdist, 5);
    b.put(hclen, 4);
    return b;
}

// All 19 code length code lengths, in the order they are sent: 1 bit for the two symbols given.
void two_code_lengths(BitBuilder& b, int first, int second) {
    for (int s : deflate::code_length_order) b.put(s == first || s == second ? 1 : 0, 3);
}

TEST(Deflate, RejectsBadDynamicCodes) {
    expect_corrupt(wrap(dynamic_block(30, 0, 0).bytes(), {}), 0,
                   "287 literal/length codes, at most 286");
    expect_corrupt(wrap(dynamic_block(0, 30, 0).bytes(), {}), 0, "31 distance codes, at most 30");
    {  // Code length code with three codes of length 1: over-subscribed.
        BitBuilder b = dynamic_block(0, 0, 0);  // 4 code length code lengths: for 16, 17, 18, 0
        for (std::uint32_t len : {1, 1, 1, 0}) b.put(len, 3);
        expect_corrupt(wrap(b.bytes(), {}), 0, "code length code is over-subscribed");
    }
    {  // Code length code with a single code of length 2: incomplete.
        BitBuilder b = dynamic_block(0, 0, 0);
        for (std::uint32_t len : {0, 0, 0, 2}) b.put(len, 3);
        expect_corrupt(wrap(b.bytes(), {}), 0, "code length code is incomplete");
    }
    {  // Code length symbols 0 (code 0) and 16 (code 1); the first length is a repeat of 16.
        BitBuilder b = dynamic_block(0, 0, 15);
        two_code_lengths(b, 0, 16);
        b.put(1, 1);
        expect_corrupt(wrap(b.bytes(), {}), 0, "no previous length");
    }
    // Code length symbols 0 (code 0) and 18 (code 1), then 138 zeros and 11 + extra more:
    // 120 more give 258 zeros and a code without end-of-block; 138 more run past HLIT + HDIST.
    for (auto [extra, what] :
         {std::pair{109u, "no end-of-block code"}, std::pair{127u, "runs past the 258 lengths"}}) {
        BitBuilder b = dynamic_block(0, 0, 15);
        two_code_lengths(b, 0, 18);
        b.put(1, 1);
        b.put(127, 7);
        b.put(1, 1);
        b.put(extra, 7);
        expect_corrupt(wrap(b.bytes(), {}), 0, what);
    }
}

TEST(Deflate, RejectsInvalidFixedSymbols) {
    // Fixed code, literal/length symbol 286 (8-bit code 11000110).
    BitBuilder b;
    b.put(3, 3);
    const std::uint32_t c286 = 0xc6;
    for (int k = 7; k >= 0; --k) b.put((c286 >> k) & 1, 1);
    expect_corrupt(wrap(b.bytes(), {}), 10, "invalid length symbol 286");
    // 'a', then length 3 with distance symbol 30 (5-bit code 11110).
    BitBuilder d;
    d.put(3, 3);
    for (int k = 7; k >= 0; --k) d.put(((0x30 + 'a') >> k) & 1, 1);
    for (int k = 6; k >= 0; --k) d.put((1 >> k) & 1, 1);
    for (int k = 4; k >= 0; --k) d.put((30 >> k) & 1, 1);
    expect_corrupt(wrap(d.bytes(), {}), 10, "invalid distance symbol 30");
}

TEST(Deflate, RandomDamageIsDetectedOrHarmless) {
    // Any damage must end in ZlibError or in output of exactly the expected size.
    std::mt19937 rng(12);
    const Bytes data = text_bytes(5000);
    const Bytes z = zlib_compress(data);
    int errors = 0;
    for (int trial = 0; trial < 5000; ++trial) {
        Bytes b = z;
        if (trial % 5 == 4) {
            b.resize(rng() % b.size());
        } else {
            for (int k = 0; k < 1 + trial % 4; ++k)
                b[rng() % b.size()] ^= static_cast<unsigned char>(1 + rng() % 255);
        }
        try {
            EXPECT_EQ(zlib_decompress(b, data.size()).size(), data.size());
        } catch (const ZlibError& e) {
            ++errors;
            EXPECT_LE(e.offset(), b.size());
        }
    }
    EXPECT_GT(errors, 4900);  // the Adler-32 catches nearly all of what the format allows
}

}  // namespace
}  // namespace hdrtone::io
