// SPDX-License-Identifier: MIT
// The piecewise parallel compressor: round trips at piece boundaries, bytes independent of the
// thread count and of how the input is cut into write() calls, matches reaching into the
// previous piece, the combined Adler-32, and Python's zlib decoding our streams.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "io/checksum.hpp"
#include "io/deflate.hpp"
#include "support/test_support.hpp"

namespace hdrtone::io {
namespace {

using Bytes = std::vector<unsigned char>;
constexpr std::size_t piece = zlib_piece_bytes;

// Kinds of data: random (incompressible), one repeated byte, a short repeated pattern, and
// image-like rows (a smooth gradient with noise).
Bytes make_data(std::size_t n, int kind, std::uint32_t seed = 1) {
    std::mt19937 rng(seed);
    Bytes b(n);
    for (std::size_t i = 0; i < n; ++i) {
        switch (kind) {
            case 0: b[i] = static_cast<unsigned char>(rng()); break;
            case 1: b[i] = 'x'; break;
            case 2: b[i] = static_cast<unsigned char>("abcab\n"[i % 6]); break;
            default: b[i] = static_cast<unsigned char>((i % 3000) / 12 + rng() % 4); break;
        }
    }
    return b;
}

Bytes through_writer(const Bytes& data, int level, std::size_t chunk) {
    Bytes out;
    ZlibWriter w([&](std::span<const unsigned char> z) { out.insert(out.end(), z.begin(), z.end()); },
                 level);
    for (std::size_t pos = 0; pos < data.size(); pos += chunk)
        w.write(std::span(data).subspan(pos, std::min(chunk, data.size() - pos)));
    w.finish();
    return out;
}

TEST(DeflateStream, RoundTripsAtPieceBoundaries) {
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{4}, piece - 1, piece,
                          piece + 1, 2 * piece + 17, 8 * piece, 8 * piece + 1}) {
        for (int kind = 0; kind < 4; ++kind) {
            const Bytes data = make_data(n, kind);
            for (int level : {0, 1, 6, 9}) {
                if (n > 2 * piece + 17 && (level == 9 || level == 0)) continue;  // time
                const Bytes z = zlib_compress(data, level);
                Bytes back;
                ASSERT_NO_THROW(back = zlib_decompress(z, n))
                    << n << " bytes of kind " << kind << " at level " << level;
                ASSERT_TRUE(back == data) << n << " bytes of kind " << kind << " at level " << level;
            }
        }
    }
}

TEST(DeflateStream, BytesDoNotDependOnTheThreadCount) {
    const Bytes data = make_data(5 * piece + 1234, 3);
    const int saved = thread_limit();
    set_thread_limit(1);
    const Bytes one = zlib_compress(data, 6);
    set_thread_limit(2);
    const Bytes two = zlib_compress(data, 6);
    set_thread_limit(5);
    const Bytes five = zlib_compress(data, 6);
    set_thread_limit(saved);
    EXPECT_TRUE(one == two);
    EXPECT_TRUE(one == five);
}

TEST(DeflateStream, BytesDoNotDependOnTheWriteChunks) {
    for (std::size_t n : {std::size_t{0}, std::size_t{3000}, piece, 8 * piece, 9 * piece + 5}) {
        const Bytes data = make_data(n, 3, 9);
        const Bytes whole = zlib_compress(data, 6);
        for (std::size_t chunk : {std::size_t{7}, std::size_t{1000}, piece + 3, 8 * piece}) {
            if (chunk == 7 && n > piece) continue;  // time
            EXPECT_TRUE(through_writer(data, 6, chunk) == whole) << n << " bytes in chunks of " << chunk;
        }
    }
    const Bytes small = make_data(2000, 2);
    EXPECT_TRUE(through_writer(small, 6, 1) == zlib_compress(small, 6));
}

TEST(DeflateStream, MatchesReachIntoThePreviousPiece) {
    // 16 KiB of random bytes, repeated: only the first copy is incompressible. Without the
    // previous piece as dictionary each piece would cost at least 16 KiB again.
    const Bytes unit = make_data(16384, 0, 4);
    Bytes data;
    while (data.size() < 4 * piece) data.insert(data.end(), unit.begin(), unit.end());
    const Bytes z = zlib_compress(data, 6);
    EXPECT_LT(z.size(), unit.size() + 8000);
    EXPECT_TRUE(zlib_decompress(z, data.size()) == data);
}

TEST(DeflateStream, AdlerCombinesPieces) {
    const Bytes data = make_data(300000, 0, 2);
    for (std::size_t cut : {std::size_t{0}, std::size_t{1}, std::size_t{65521}, std::size_t{131043},
                            std::size_t{299999}, std::size_t{300000}}) {
        const auto a = std::span(data).first(cut), b = std::span(data).subspan(cut);
        EXPECT_EQ(adler32_combine(adler32(a), adler32(b), b.size()), adler32(data)) << cut;
    }
}

TEST(DeflateStream, PythonZlibDecodesOurStreams) {
    if (std::system("/usr/bin/python3 -c 'import zlib' > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "python3 is not available";
    test::TempDir dir;
    for (int kind : {0, 2, 3}) {
        const Bytes data = make_data(3 * piece + 99, kind, 5);
        const Bytes z = zlib_compress(data, 6);
        test::write_bytes(dir / "raw", std::string(data.begin(), data.end()));
        test::write_bytes(dir / "z", std::string(z.begin(), z.end()));
        const std::string cmd = "/usr/bin/python3 -c 'import sys, zlib; "
                                "sys.exit(zlib.decompress(open(sys.argv[1], \"rb\").read()) != "
                                "open(sys.argv[2], \"rb\").read())' " +
                                (dir / "z").string() + " " + (dir / "raw").string();
        EXPECT_EQ(std::system(cmd.c_str()), 0) << "kind " << kind;
    }
}

}  // namespace
}  // namespace hdrtone::io
