// SPDX-License-Identifier: MIT
// PXR24 blocks: against an encoder written here from the format description (byte planes of
// differences, FLOAT rounded to 24 bits), corrupt blocks, and OpenEXR's decoding of real and
// generated files.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "io/deflate.hpp"
#include "io/exr_codec.hpp"
#include "support/exr_reference.hpp"
#include "support/test_support.hpp"

namespace {

using hdrtone::test::expect_codec_error;

using namespace hdrtone::io::exr;
namespace fs = std::filesystem;

// OpenEXR's float -> 24 bits: round the significand to 15 bits unless that overflows to
// infinity (then truncate); NaN keeps a set significand bit.
std::uint32_t float24(std::uint32_t bits) {
    const std::uint32_t s = bits & 0x80000000u, e = bits & 0x7f800000u, m = bits & 0x007fffffu;
    std::uint32_t i;
    if (e == 0x7f800000u) {
        i = m ? (e >> 8) | (m >> 8) | ((m >> 8) == 0) : e >> 8;
    } else {
        i = ((e | m) + (m & 0x80u)) >> 8;
        if (i >= 0x7f8000u) i = (e | m) >> 8;
    }
    return (s >> 8) | i;
}

struct Sample {
    std::vector<Channel> channels;
    BlockShape shape;
    std::vector<unsigned char> raw;       // the block (input of the test encoder)
    std::vector<unsigned char> expected;  // what decoding gives (FLOAT's low byte cleared)
    std::vector<unsigned char> packed;
};

Sample make(const std::vector<Channel>& channels, const BlockShape& s, std::mt19937& rng) {
    Sample out{channels, s, {}, {}, {}};
    std::vector<unsigned char> planes;
    for (int y = s.y0; y < s.y0 + s.height; ++y) {
        for (const Channel& c : channels) {
            if (y % c.y_sampling != 0) continue;
            const int n = sampled_count(s.x0, s.width, c.x_sampling);
            const int np = c.type == PixelType::half ? 2 : c.type == PixelType::uint ? 4 : 3;
            std::vector<std::vector<unsigned char>> p(np, std::vector<unsigned char>(n));
            std::uint32_t previous = 0;
            for (int x = 0; x < n; ++x) {
                std::uint32_t v = 0, stored = 0, diff = 0;
                if (c.type == PixelType::half) {
                    v = rng() % 3 == 0 ? rng() & 0xffff : 0x3c00 + x % 50;
                    diff = (v - previous) & 0xffff;
                    previous = v;
                    stored = v;
                    p[0][x] = diff >> 8;
                    p[1][x] = diff & 0xff;
                } else if (c.type == PixelType::uint) {
                    v = rng() % 2 ? rng() : 1000 + x;
                    diff = v - previous;
                    previous = v;
                    stored = v;
                    for (int k = 0; k < 4; ++k) p[k][x] = (diff >> (24 - 8 * k)) & 0xff;
                } else {
                    const float f = rng() % 4 == 0
                                        ? std::bit_cast<float>(static_cast<std::uint32_t>(rng()))
                                        : std::sin(x * 0.1f) * 100.0f;
                    v = std::bit_cast<std::uint32_t>(f);
                    const std::uint32_t f24 = float24(v);
                    diff = f24 - previous;
                    previous = f24;
                    stored = f24 << 8;
                    for (int k = 0; k < 3; ++k) p[k][x] = (diff >> (16 - 8 * k)) & 0xff;
                }
                const int size = c.type == PixelType::half ? 2 : 4;
                for (int b = 0; b < size; ++b) {
                    out.raw.push_back((v >> (8 * b)) & 0xff);
                    out.expected.push_back((stored >> (8 * b)) & 0xff);
                }
            }
            for (const auto& plane : p) planes.insert(planes.end(), plane.begin(), plane.end());
        }
    }
    out.packed = hdrtone::io::zlib_compress(planes);
    return out;
}

TEST(ExrPxr24, DecodesTheDescribedEncoding) {
    std::mt19937 rng(24);
    const std::vector<std::vector<Channel>> layouts = {
        {{"B"}, {"G"}, {"R"}},
        {{"A", PixelType::float32}, {"B"}, {"id", PixelType::uint}},
        {{"BY", PixelType::half, 2, 2}, {"Y", PixelType::float32}, {"Z", PixelType::uint, 1, 3}},
    };
    const std::vector<BlockShape> shapes = {
        {0, 0, 17, 16}, {3, -5, 1, 16}, {-2, 1, 40, 3}, {1, 7, 300, 16}};
    int compared = 0;
    for (const auto& l : layouts) {
        for (const auto& s : shapes) {
            const Sample smp = make(l, s, rng);
            if (smp.expected.empty()) continue;
            std::vector<unsigned char> out(smp.expected.size(), 0x55);
            decompress_pxr24(smp.packed, out, l, s);
            ASSERT_EQ(out, smp.expected)
                << s.x0 << "," << s.y0 << " " << s.width << "x" << s.height;
            ++compared;
        }
    }
    EXPECT_EQ(compared, 12);
}

TEST(ExrPxr24, CorruptBlocksThrow) {
    std::mt19937 rng(25);
    const std::vector<Channel> ch = {{"G"}, {"Z", PixelType::float32}};
    const BlockShape s{0, 0, 20, 16};
    const Sample smp = make(ch, s, rng);
    std::vector<unsigned char> out(smp.expected.size());
    auto dec = [&](const std::vector<unsigned char>& in) { decompress_pxr24(in, out, ch, s); };
    ASSERT_NO_THROW(dec(smp.packed));
    expect_codec_error([&] { dec({}); }, "PXR24 zlib data");
    expect_codec_error(
        [&] { dec(std::vector<unsigned char>(smp.packed.begin(), smp.packed.end() - 6)); },
        "PXR24 zlib data");
    std::vector<unsigned char> garbage(100);
    for (auto& b : garbage) b = static_cast<unsigned char>(rng());
    expect_codec_error([&] { dec(garbage); }, "PXR24 zlib data");
    // Inflating to one byte more, and to one byte less, than the block's planes.
    const std::size_t planes = 20 * 16 * 2 + 20 * 16 * 3;
    expect_codec_error(
        [&] { dec(hdrtone::io::zlib_compress(std::vector<unsigned char>(planes + 1))); },
        "expected " + std::to_string(planes));
    expect_codec_error(
        [&] { dec(hdrtone::io::zlib_compress(std::vector<unsigned char>(planes - 1))); },
        "expected " + std::to_string(planes));
    // The block's size disagrees with its channels.
    std::vector<unsigned char> small(out.size() + 2);
    expect_codec_error([&] { decompress_pxr24(smp.packed, small, ch, s); }, "fill the block");
    // Random damage: an error or some output, never a crash (the sanitizer build checks).
    for (int trial = 0; trial < 2000; ++trial) {
        auto d = smp.packed;
        d[rng() % d.size()] ^= static_cast<unsigned char>(1 << (rng() % 8));
        if (trial % 3 == 0) d.resize(rng() % d.size());
        try {
            dec(d);
        } catch (const CodecError&) {
        }
    }
}

TEST(ExrPxr24OpenExr, RealAndGeneratedFilesDecodeAsOpenExrDoes) {
    if (!hdrtone::test::need_openexr()) return;
    hdrtone::test::TempDir tmp;
    std::vector<fs::path> files = {hdrtone::test::data_file("exr/WideFloatRange.exr")};
    // Imf::OutputFile's PXR24 with a 2x2-sampled HALF channel, FLOAT and UINT channels.
    const fs::path mixed = tmp / "mixed.exr";
    ASSERT_EQ(
        hdrtone::test::run_shell(hdrtone::test::shell_quote(hdrtone::test::exr_chunks_tool()) +
                                 " plinear " + hdrtone::test::shell_quote(mixed.string()) + " 5"),
        0);
    files.push_back(mixed);
    if (hdrtone::test::have_opencv()) {
        for (int type : {1, 2}) {
            const fs::path f = tmp / ("cv" + std::to_string(type) + ".exr");
            ASSERT_TRUE(hdrtone::test::opencv_write_exr(
                hdrtone::test::data_file("hdr/potsdamer_platz_1k.hdr"), f, type, 5, 203));
            files.push_back(f);
            const fs::path tiled = tmp / ("tiled" + std::to_string(type) + ".exr");
            ASSERT_EQ(hdrtone::test::run_shell("exrmaketiled -m -z pxr24 -t 48 20 " +
                                               hdrtone::test::shell_quote(f.string()) + " " +
                                               hdrtone::test::shell_quote(tiled.string())),
                      0);
            files.push_back(tiled);
        }
    } else {
        ADD_FAILURE() << "python3-opencv is needed to generate the test files";
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
        hdrtone::test::RefFile ref;
        ASSERT_TRUE(hdrtone::test::dump_reference(files[i], tmp / ("d" + std::to_string(i)), ref));
        ASSERT_EQ(ref.compression, Compression::pxr24) << files[i];
        EXPECT_GT(hdrtone::test::compare_chunks(ref, files[i].string()), 0u) << files[i];
    }
}

}  // namespace
