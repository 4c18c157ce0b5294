// SPDX-License-Identifier: MIT
// OpenEXR's Huffman coding: the encoder's streams read by a bit-by-bit decoder written here
// from the format description, streams written here read by the library's table decoder,
// round trips of random and real data, and corrupt streams.

#include "io/exr_huffman.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

#include "io/exr_codec.hpp"
#include "support/exr_reference.hpp"

namespace {

using hdrtone::test::expect_codec_error;

using namespace hdrtone::io::exr;

std::uint32_t le32(const std::vector<unsigned char>& b, std::size_t at) {
    return b[at] | b[at + 1] << 8 | b[at + 2] << 16 | std::uint32_t{b[at + 3]} << 24;
}

// Canonical codes as the format describes them: count codes per length; the longest length's
// codes start at 0, each shorter length at (start + count) / 2 of the next longer one.
std::vector<std::uint64_t> reference_codes(const std::vector<std::uint8_t>& lengths) {
    std::vector<std::uint64_t> count(59, 0), start(59, 0);
    for (auto l : lengths) ++count[l];
    std::uint64_t c = 0;
    for (int l = 58; l >= 1; --l) {
        start[l] = c;
        c = (c + count[l]) / 2;
    }
    std::vector<std::uint64_t> codes(lengths.size(), 0);
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        if (lengths[s]) codes[s] = start[lengths[s]]++;
    }
    return codes;
}

struct Bits {
    const std::vector<unsigned char>& b;
    std::size_t pos;
    unsigned get(int n) {
        unsigned v = 0;
        for (int i = 0; i < n; ++i, ++pos) v = v << 1 | (b[pos / 8] >> (7 - pos % 8) & 1);
        return v;
    }
};

// Decodes a stream one bit at a time with a map from (length, code) to symbol.
std::vector<std::uint16_t> reference_decode(const std::vector<unsigned char>& s) {
    const std::uint32_t im = le32(s, 0), iM = le32(s, 4), nbits = le32(s, 12);
    std::vector<std::uint8_t> lengths(65537, 0);
    Bits t{s, 20 * 8};
    for (std::uint32_t i = im; i <= iM; ++i) {
        const unsigned l = t.get(6);
        if (l == 63) {
            i += t.get(8) + 6 - 1;
        } else if (l >= 59) {
            i += l - 59 + 2 - 1;
        } else {
            lengths[i] = static_cast<std::uint8_t>(l);
        }
    }
    const std::size_t data = (t.pos + 7) / 8 * 8;
    const auto codes = reference_codes(lengths);
    std::map<std::pair<int, std::uint64_t>, std::uint32_t> table;
    for (std::uint32_t i = 0; i < 65537; ++i) {
        if (lengths[i]) table[{lengths[i], codes[i]}] = i;
    }
    std::vector<std::uint16_t> out;
    Bits d{s, data};
    std::uint64_t code = 0;
    int len = 0;
    while (d.pos < data + nbits) {
        code = code << 1 | d.get(1);
        ++len;
        auto it = table.find({len, code});
        if (it == table.end()) continue;
        if (it->second == iM) {
            const unsigned n = d.get(8);
            for (unsigned k = 0; k < n; ++k) out.push_back(out.back());
        } else {
            out.push_back(static_cast<std::uint16_t>(it->second));
        }
        code = 0;
        len = 0;
    }
    EXPECT_EQ(len, 0) << "stream ends inside a code";
    return out;
}

std::vector<unsigned char> compress(const std::vector<std::uint16_t>& w) {
    std::vector<unsigned char> out;
    huffman_compress(w, out);
    return out;
}

std::vector<std::uint16_t> decompress(const std::vector<unsigned char>& s, std::size_t n) {
    std::vector<std::uint16_t> out(n);
    huffman_decompress(s, out);
    return out;
}

std::vector<std::vector<std::uint16_t>> samples() {
    std::mt19937 rng(7);
    std::vector<std::vector<std::uint16_t>> all;
    all.push_back({42});
    all.push_back(std::vector<std::uint16_t>(1000, 9));   // runs beyond 255
    all.push_back(std::vector<std::uint16_t>(3, 65535));  // the run symbol is 65536
    std::vector<std::uint16_t> every(65536 * 2);
    for (std::size_t i = 0; i < every.size(); ++i) every[i] = static_cast<std::uint16_t>(i * 7919);
    all.push_back(every);
    std::vector<std::uint16_t> geometric(50000);
    std::geometric_distribution<int> g(0.05);
    for (auto& x : geometric) x = static_cast<std::uint16_t>(g(rng) * 3 + 1000);
    all.push_back(geometric);
    std::vector<std::uint16_t> runs;
    for (int i = 0; i < 3000; ++i)
        runs.insert(runs.end(), rng() % 300 + 1, static_cast<std::uint16_t>(rng() % 5));
    all.push_back(runs);
    // Fibonacci frequencies give codes far longer than 14 bits.
    std::vector<std::uint16_t> fib;
    std::uint64_t a = 1, b = 1;
    for (int s = 0; s < 27; ++s) {
        fib.insert(fib.end(), a, static_cast<std::uint16_t>(100 + s * 11));
        const std::uint64_t c = a + b;
        a = b;
        b = c;
    }
    std::shuffle(fib.begin(), fib.end(), rng);
    all.push_back(fib);
    auto real = hdrtone::test::real_half_words("hdr/mpi_atrium_3.hdr");
    real.resize(std::min<std::size_t>(real.size(), 600000));
    all.push_back(real);
    return all;
}

TEST(ExrHuffman, EncoderStreamsReadBitByBit) {
    for (const auto& w : samples()) {
        const auto s = compress(w);
        EXPECT_EQ(reference_decode(s), w) << w.size() << " words";
    }
}

TEST(ExrHuffman, RoundTrips) {
    for (const auto& w : samples()) {
        const auto s = compress(w);
        EXPECT_EQ(decompress(s, w.size()), w) << w.size() << " words";
    }
}

TEST(ExrHuffman, FibonacciCodesAreLong) {
    const auto all = samples();
    const auto& fib = all[6];
    std::vector<std::uint64_t> freq(65537, 0);
    for (auto w : fib) ++freq[w];
    const auto lengths = huffman_code_lengths(freq);
    EXPECT_GE(*std::max_element(lengths.begin(), lengths.end()), 20);
}

TEST(ExrHuffman, RealDataCompresses) {
    const auto all = samples();
    const auto& real = all.back();
    const auto s = compress(real);
    EXPECT_LT(s.size(), real.size() * 2 * 9 / 10);  // HALF words of a photo: < 90 % of raw
}

TEST(ExrHuffman, CodeLengthsAreOptimalAndPrefixFree) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<std::uint64_t> freq(65537, 0);
        const int n = 2 + static_cast<int>(rng() % 2000);
        for (int i = 0; i < n; ++i) freq[rng() % 65537] += rng() % 1000 + 1;
        const auto lengths = huffman_code_lengths(freq);
        // Kraft sum exactly 1 (a full tree), lengths only for used symbols.
        long double kraft = 0;
        for (std::size_t s = 0; s < lengths.size(); ++s) {
            ASSERT_EQ(lengths[s] != 0, freq[s] != 0);
            if (lengths[s]) kraft += std::ldexp(1.0L, -lengths[s]);
        }
        EXPECT_EQ(kraft, 1.0L);
        const auto codes = huffman_canonical_codes(lengths);
        EXPECT_EQ(codes, reference_codes(lengths));
    }
}

TEST(ExrHuffman, PackedLengthsRoundTrip) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<std::uint8_t> lengths(65537, 0);
        const std::size_t im = rng() % 1000, iM = im + rng() % 3000;
        for (std::size_t i = im; i <= iM; ++i) {
            // Runs of zeros of every length up to 300, and lengths 1..58.
            if (rng() % 3 == 0) {
                i += rng() % 300;
                continue;
            }
            lengths[i] = static_cast<std::uint8_t>(rng() % 58 + 1);
        }
        for (std::size_t i = iM + 1; i < lengths.size(); ++i) lengths[i] = 0;
        std::vector<unsigned char> packed;
        huffman_pack_lengths(lengths, im, iM, packed);
        std::vector<std::uint8_t> back(65537, 9);
        std::size_t pos = 0;
        huffman_unpack_lengths(packed, pos, im, iM, back);
        ASSERT_EQ(pos, packed.size());
        ASSERT_EQ(back, lengths) << "trial " << trial;
    }
}

// A stream written here: header, packed table, codes (MSB first).
struct StreamWriter {
    std::vector<unsigned char> bytes;
    std::uint64_t acc = 0;
    int count = 0;
    std::uint64_t nbits = 0;
    void put(std::uint64_t v, int n) {
        for (int i = n - 1; i >= 0; --i) {
            acc = acc << 1 | (v >> i & 1);
            ++nbits;
            if (++count == 8) {
                bytes.push_back(static_cast<unsigned char>(acc));
                count = 0;
            }
        }
    }
    void flush() {
        while (count != 0) put(0, 1), --nbits;
    }
};

std::vector<unsigned char> make_stream(const std::vector<std::uint8_t>& lengths, std::uint32_t im,
                                       std::uint32_t iM, const std::vector<std::uint32_t>& symbols,
                                       int drop_bits = 0) {
    std::vector<unsigned char> s(20, 0);
    huffman_pack_lengths(lengths, im, iM, s);
    const auto codes = reference_codes(lengths);
    StreamWriter w;
    for (auto sym : symbols) {
        if (sym >= 0x10000000u) {
            w.put(sym & 0xff, 8);  // a raw run count
        } else {
            w.put(codes[sym], lengths[sym]);
        }
    }
    const std::uint64_t nbits = w.nbits - static_cast<std::uint64_t>(drop_bits);
    w.flush();
    s.insert(s.end(), w.bytes.begin(), w.bytes.end());
    const std::uint32_t fields[4] = {im, iM,
                                     static_cast<std::uint32_t>(s.size() - 20 - w.bytes.size()),
                                     static_cast<std::uint32_t>(nbits)};
    for (int f = 0; f < 4; ++f) {
        for (int b = 0; b < 4; ++b) s[4 * f + b] = static_cast<unsigned char>(fields[f] >> (8 * b));
    }
    return s;
}

constexpr std::uint32_t run(unsigned n) { return 0x10000000u | n; }

TEST(ExrHuffman, HandWrittenStreamWithLongCodesAndRuns) {
    // Symbols 5..39 with lengths 1, 2, ..., 35, and the run symbol 41 with 35 (a complete code).
    std::vector<std::uint8_t> lengths(65537, 0);
    for (int i = 0; i < 35; ++i) lengths[5 + i] = static_cast<std::uint8_t>(i + 1);
    lengths[41] = 35;
    const std::vector<std::uint32_t> symbols = {5, 39, 38, 41, run(200), 20, 6, 41, run(0), 7, 38};
    const auto s = make_stream(lengths, 5, 41, symbols);
    std::vector<std::uint16_t> expect = {5, 39, 38};
    expect.insert(expect.end(), 200, 38);
    expect.insert(expect.end(), {20, 6, 7, 38});
    EXPECT_EQ(decompress(s, expect.size()), expect);
}

TEST(ExrHuffman, CorruptStreamsThrow) {
    std::vector<std::uint8_t> lengths(65537, 0);
    lengths[1] = 1;
    lengths[2] = 2;
    lengths[3] = 2;  // 3 is the run symbol
    const auto good = make_stream(lengths, 1, 3, {1, 2, 1, 3, run(4), 2});
    ASSERT_EQ(decompress(good, 8), (std::vector<std::uint16_t>{1, 2, 1, 1, 1, 1, 1, 2}));

    expect_codec_error(
        [&] { decompress(std::vector<unsigned char>(good.begin(), good.begin() + 19), 8); },
        "header of 20 bytes");
    auto bad = good;
    bad[0] = 4;  // im > iM
    expect_codec_error([&] { decompress(bad, 8); }, "im <= iM");
    bad = good;
    bad[6] = 2;  // iM = 131075
    expect_codec_error([&] { decompress(bad, 8); }, "< 65537");
    // The table ends early.
    expect_codec_error(
        [&] { decompress(std::vector<unsigned char>(good.begin(), good.begin() + 20), 8); },
        "found the end of the data");
    // More code bits than bytes.
    bad = good;
    bad[12] = 200;
    expect_codec_error([&] { decompress(bad, 8); }, "bytes of Huffman codes");
    // Truncated: the stream claims fewer bits than the last code needs.
    const auto cut = make_stream(lengths, 1, 3, {1, 2, 1, 3, run(4), 2}, 1);
    expect_codec_error([&] { decompress(cut, 8); }, "found the end of the");
    // Output counts.
    expect_codec_error([&] { decompress(good, 7); }, "found more");
    expect_codec_error([&] { decompress(good, 9); }, "expected 9 Huffman values, found 8");
    expect_codec_error([&] { decompress(good, 5); }, "found a run to");
    const auto extra = make_stream(lengths, 1, 3, {1, 2, 2});
    expect_codec_error([&] { decompress(extra, 2); }, "found more");
    expect_codec_error(
        [&] {
            decompress(make_stream(lengths, 1, 3, {3, run(2), 1}), 3);
        },
        "before the first Huffman run");
    // More codes than lengths allow (three 1-bit codes).
    std::vector<std::uint8_t> over(65537, 0);
    over[1] = over[2] = over[3] = 1;
    std::vector<unsigned char> t(20, 0);
    huffman_pack_lengths(over, 1, 3, t);
    t.push_back(0);
    t[0] = 1;
    t[4] = 3;
    t[12] = 8;
    expect_codec_error([&] { decompress(t, 1); }, "prefix code");
    // A shorter code that would be a prefix of a longer one: lengths 1 and 2 only.
    std::vector<std::uint8_t> clash(65537, 0);
    clash[1] = 1;
    clash[2] = 2;
    t.assign(20, 0);
    huffman_pack_lengths(clash, 1, 2, t);
    t.push_back(0);
    t[0] = 1;
    t[4] = 2;
    t[12] = 8;
    expect_codec_error([&] { decompress(t, 1); }, "prefix code");
    // Bits that start no code (an incomplete code: one 2-bit code 00 only).
    std::vector<std::uint8_t> lone(65537, 0);
    lone[1] = 2;
    t.assign(20, 0);
    huffman_pack_lengths(lone, 1, 2, t);
    t.push_back(0xc0);
    t[0] = 1;
    t[4] = 2;
    t[12] = 2;
    expect_codec_error([&] { decompress(t, 1); }, "start no code");
    // A zero run past iM: 6-bit 63, then 8 bits 255 (a run of 261) for a table of 10 symbols.
    t.assign(20, 0);
    t.push_back(0xff);
    t.push_back(0xfc);
    t.push_back(0);
    t[0] = 0;
    t[4] = 9;
    expect_codec_error([&] { decompress(t, 1); }, "run of unused Huffman symbols");
}

TEST(ExrHuffman, RandomGarbageNeverEscapes) {
    std::mt19937 rng(99);
    const auto base = compress(samples()[4]);
    for (int trial = 0; trial < 3000; ++trial) {
        auto s = base;
        const int flips = 1 + static_cast<int>(rng() % 8);
        for (int f = 0; f < flips; ++f)
            s[rng() % s.size()] ^= static_cast<unsigned char>(1 << (rng() % 8));
        if (rng() % 4 == 0) s.resize(rng() % s.size());
        std::vector<std::uint16_t> out(50000);
        try {
            huffman_decompress(s, out);
        } catch (const CodecError&) {
        }
    }
    SUCCEED();
}

}  // namespace
