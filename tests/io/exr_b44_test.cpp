// SPDX-License-Identifier: MIT
// B44/B44A blocks: against an unpacker written here with a generic bit reader, every flat
// value, partial blocks at the edges, uncompressed non-HALF channels, corrupt blocks, and
// OpenEXR's decoding of real and generated files, pLinear channels and every entry of the
// log table included.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "io/exr_codec.hpp"
#include "support/exr_reference.hpp"
#include "support/test_support.hpp"

namespace {

using hdrtone::test::expect_codec_error;

using namespace hdrtone::io::exr;
namespace fs = std::filesystem;

std::uint16_t unorder(std::uint16_t v) {
    return v & 0x8000 ? v & 0x7fff : static_cast<std::uint16_t>(~v);
}

// The 14-byte block as a bit string: 16 bits of value 0, 6 bits of shift, then 15 six-bit
// differences, each to a neighbour: down the first column, then along each row.
std::vector<std::uint16_t> reference_unpack14(const unsigned char* b) {
    std::size_t pos = 0;
    auto bits = [&](int n) {
        unsigned v = 0;
        for (int i = 0; i < n; ++i, ++pos) v = v << 1 | (b[pos / 8] >> (7 - pos % 8) & 1);
        return v;
    };
    std::vector<int> s(16);
    s[0] = static_cast<int>(bits(16));
    const int shift = static_cast<int>(bits(6));
    const int order[15][2] = {{4, 0}, {8, 4},  {12, 8},  {1, 0}, {5, 4}, {9, 8},   {13, 12}, {2, 1},
                              {6, 5}, {10, 9}, {14, 13}, {3, 2}, {7, 6}, {11, 10}, {15, 14}};
    for (const auto& o : order) {
        const int r = static_cast<int>(bits(6));
        const int bias = (32 << shift) % 65536;  // OpenEXR keeps the bias in 16 bits
        s[o[0]] = ((s[o[1]] + (r << shift) - bias) % 65536 + 65536) % 65536;
    }
    std::vector<std::uint16_t> out(16);
    for (int i = 0; i < 16; ++i) out[i] = unorder(static_cast<std::uint16_t>(s[i]));
    return out;
}

std::vector<std::uint16_t> words_of(const std::vector<unsigned char>& bytes) {
    std::vector<std::uint16_t> w(bytes.size() / 2);
    for (std::size_t i = 0; i < w.size(); ++i)
        w[i] = static_cast<std::uint16_t>(bytes[2 * i] | bytes[2 * i + 1] << 8);
    return w;
}

TEST(ExrB44, FourteenByteBlocksMatchTheBitLayout) {
    std::mt19937 rng(44);
    const std::vector<Channel> ch = {{"Y"}};
    const BlockShape s{0, 0, 4, 4};
    for (int trial = 0; trial < 20000; ++trial) {
        unsigned char b[14];
        for (auto& x : b) x = static_cast<unsigned char>(rng());
        b[2] = static_cast<unsigned char>((trial % 13) << 2 | (b[2] & 3));  // shifts 0..12
        std::vector<unsigned char> out(32);
        decompress_b44({b, 14}, out, ch, s);
        ASSERT_EQ(words_of(out), reference_unpack14(b)) << "trial " << trial;
    }
}

TEST(ExrB44, EveryFlatValue) {
    const std::vector<Channel> ch = {{"Y"}};
    const BlockShape s{0, 0, 4, 4};
    for (unsigned v = 0; v < 65536; ++v) {
        const unsigned char b[3] = {static_cast<unsigned char>(v >> 8),
                                    static_cast<unsigned char>(v), 52};
        std::vector<unsigned char> out(32);
        decompress_b44({b, 3}, out, ch, s);
        const auto w = words_of(out);
        ASSERT_EQ(w, std::vector<std::uint16_t>(16, unorder(static_cast<std::uint16_t>(v)))) << v;
    }
}

TEST(ExrB44, PartialBlocksAndRawChannels) {
    // Channels in file order: "A" FLOAT (stored raw), "B" HALF 6x7 (blocks 2x2, the right and
    // bottom ones partial), "C" HALF sampled 2x2 (3x4 samples), "D" UINT (raw).
    std::mt19937 rng(45);
    const std::vector<Channel> ch = {
        {"A", PixelType::float32}, {"B"}, {"C", PixelType::half, 2, 2}, {"D", PixelType::uint}};
    const BlockShape s{0, 0, 6, 7};
    std::vector<unsigned char> in;
    std::vector<unsigned char> a(6 * 7 * 4), d(6 * 7 * 4);
    for (auto& x : a) x = static_cast<unsigned char>(rng());
    for (auto& x : d) x = static_cast<unsigned char>(rng());
    in.insert(in.end(), a.begin(), a.end());
    // B: 4 blocks, C: 1x1 blocks... C has 3x4 samples -> 1 block wide, 1 block high.
    std::vector<std::vector<std::uint16_t>> blocks;
    auto add_block = [&](bool flat) {
        unsigned char b[14];
        for (auto& x : b) x = static_cast<unsigned char>(rng());
        if (flat) {
            b[2] = 60;
            in.insert(in.end(), b, b + 3);
            blocks.push_back(std::vector<std::uint16_t>(
                16, unorder(static_cast<std::uint16_t>(b[0] << 8 | b[1]))));
        } else {
            b[2] = static_cast<unsigned char>(rng() % 52);
            in.insert(in.end(), b, b + 14);
            blocks.push_back(reference_unpack14(b));
        }
    };
    for (int k = 0; k < 5; ++k) add_block(k % 2 == 1);
    in.insert(in.end(), d.begin(), d.end());
    // Expected lines: A (6 floats), B (6 halfs), C on even lines (3 halfs), D (6 uints).
    std::vector<unsigned char> expect;
    for (int y = 0; y < 7; ++y) {
        expect.insert(expect.end(), a.begin() + y * 24, a.begin() + y * 24 + 24);
        for (int x = 0; x < 6; ++x) {
            const std::uint16_t w = blocks[(y / 4) * 2 + x / 4][(y % 4) * 4 + x % 4];
            expect.push_back(static_cast<unsigned char>(w));
            expect.push_back(static_cast<unsigned char>(w >> 8));
        }
        if (y % 2 == 0) {
            for (int x = 0; x < 3; ++x) {
                const std::uint16_t w = blocks[4][(y / 2) * 4 + x];
                expect.push_back(static_cast<unsigned char>(w));
                expect.push_back(static_cast<unsigned char>(w >> 8));
            }
        }
        expect.insert(expect.end(), d.begin() + y * 24, d.begin() + y * 24 + 24);
    }
    std::vector<unsigned char> out(expect.size(), 0x77);
    decompress_b44(in, out, ch, s);
    EXPECT_EQ(out, expect);
}

TEST(ExrB44, CorruptBlocksThrow) {
    const std::vector<Channel> ch = {{"A", PixelType::float32}, {"B"}};
    const BlockShape s{0, 0, 8, 4};
    std::vector<unsigned char> out((8 * 4) * 6);
    std::vector<unsigned char> in(8 * 4 * 4, 0);  // A raw
    auto dec = [&](const std::vector<unsigned char>& v) { decompress_b44(v, out, ch, s); };
    expect_codec_error([&] { dec(std::vector<unsigned char>(100)); }, "uncompressed channel");
    auto v = in;
    expect_codec_error([&] { dec(v); }, "found 0 bytes");
    v.insert(v.end(), {1, 2});
    expect_codec_error([&] { dec(v); }, "found 2 bytes");
    v.push_back(0);  // a 14-byte block begins: third byte < 52
    expect_codec_error([&] { dec(v); }, "14-byte B44 block");
    v.resize(in.size() + 14);
    expect_codec_error([&] { dec(v); }, "B44 block of channel values");  // second block missing
    v.insert(v.end(), {1, 2, 52});
    EXPECT_NO_THROW(dec(v));
    std::vector<unsigned char> small(out.size() - 2);
    expect_codec_error([&] { decompress_b44(v, small, ch, s); }, "fill the block");
    // Random bytes and lengths: an error or some output, never a read or write outside (the
    // sanitizer build checks).
    std::mt19937 rng(46);
    for (int trial = 0; trial < 3000; ++trial) {
        std::vector<unsigned char> r(rng() % 300);
        for (auto& x : r) x = static_cast<unsigned char>(rng());
        try {
            dec(r);
        } catch (const CodecError&) {
        }
    }
}

std::size_t check_file(const fs::path& file, const fs::path& dir) {
    hdrtone::test::RefFile ref;
    if (!hdrtone::test::dump_reference(file, dir, ref)) return 0;
    EXPECT_TRUE(ref.compression == Compression::b44 || ref.compression == Compression::b44a)
        << file;
    return hdrtone::test::compare_chunks(ref, file.string());
}

TEST(ExrB44OpenExr, RealFilesDecodeAsOpenExrDoes) {
    if (!hdrtone::test::need_openexr()) return;
    hdrtone::test::TempDir tmp;
    EXPECT_GT(check_file(hdrtone::test::data_file("exr/Cannon.exr"), tmp / "c"), 0u);
    EXPECT_GT(check_file(hdrtone::test::data_file("exr/Flowers.exr"), tmp / "f"), 0u);
}

TEST(ExrB44OpenExr, GeneratedFilesDecodeAsOpenExrDoes) {
    if (!hdrtone::test::need_openexr()) return;
    hdrtone::test::TempDir tmp;
    const std::string tool = hdrtone::test::shell_quote(hdrtone::test::exr_chunks_tool());
    for (int compression : {6, 7}) {
        const std::string tag = std::to_string(compression);
        // pLinear and sampled channels, written by Imf::OutputFile.
        const fs::path p = tmp / ("plinear" + tag + ".exr");
        ASSERT_EQ(hdrtone::test::run_shell(tool + " plinear " +
                                           hdrtone::test::shell_quote(p.string()) + " " + tag),
                  0);
        EXPECT_EQ(check_file(p, tmp / ("p" + tag)), 2u);
        if (!hdrtone::test::have_opencv()) {
            ADD_FAILURE() << "python3-opencv is needed to generate the test files";
            continue;
        }
        const fs::path f = tmp / ("cv" + tag + ".exr");
        ASSERT_TRUE(hdrtone::test::opencv_write_exr(
            hdrtone::test::data_file("hdr/studio_small_03_1k.hdr"), f, 1, compression, 150));
        EXPECT_GT(check_file(f, tmp / ("d" + tag)), 0u);
        const fs::path tiled = tmp / ("tiled" + tag + ".exr");
        ASSERT_EQ(hdrtone::test::run_shell("exrmaketiled -m -z " +
                                           std::string(compression == 6 ? "b44" : "b44a") +
                                           " -t 30 18 " + hdrtone::test::shell_quote(f.string()) +
                                           " " + hdrtone::test::shell_quote(tiled.string())),
                  0);
        EXPECT_GT(check_file(tiled, tmp / ("t" + tag)), 10u);
    }
}

TEST(ExrB44OpenExr, EveryPLinearValueAsOpenExr) {
    // A 1024x1024 file with one pLinear HALF channel, its 32 chunks replaced by 2048 flat
    // blocks each, whose values are 0..65535: OpenEXR's log table, entry by entry.
    if (!hdrtone::test::need_openexr()) return;
    hdrtone::test::TempDir tmp;
    const std::string tool = hdrtone::test::shell_quote(hdrtone::test::exr_chunks_tool());
    const fs::path base = tmp / "base.exr";
    ASSERT_EQ(hdrtone::test::run_shell(tool + " plinear " +
                                       hdrtone::test::shell_quote(base.string()) + " 7 single"),
              0);
    hdrtone::test::RefFile ref;
    ASSERT_TRUE(hdrtone::test::dump_reference(base, tmp / "base", ref));
    ASSERT_EQ(ref.chunks.size(), 32u);
    ASSERT_TRUE(ref.channels.size() == 1 && ref.channels[0].p_linear);
    for (std::size_t i = 0; i < 32; ++i) {
        std::string flat;
        for (unsigned j = 0; j < 2048; ++j) {
            const unsigned v = static_cast<unsigned>(i) * 2048 + j;
            flat += static_cast<char>(v >> 8);
            flat += static_cast<char>(v & 0xff);
            flat += static_cast<char>(52);
        }
        hdrtone::test::write_bytes(tmp / "base" / (std::to_string(i) + ".flat"), flat);
    }
    const fs::path crafted = tmp / "crafted.exr";
    ASSERT_EQ(
        hdrtone::test::run_shell(tool + " write " + hdrtone::test::shell_quote(base.string()) +
                                 " " + hdrtone::test::shell_quote((tmp / "base").string()) + " " +
                                 hdrtone::test::shell_quote(crafted.string()) + " 7 flat"),
        0);
    EXPECT_EQ(check_file(crafted, tmp / "crafted"), 32u);
}

}  // namespace
