// SPDX-License-Identifier: MIT
// PIZ blocks: round trips of random and real data in many channel layouts, corrupt blocks,
// speed, and OpenEXR: its chunks of real and generated files decoded here byte for byte as
// OpenEXRCore decodes them, and files made of this encoder's chunks read back by OpenEXR.

#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <vector>

#include "io/exr_codec.hpp"
#include "support/exr_reference.hpp"
#include "support/test_support.hpp"

namespace {

using hdrtone::test::expect_codec_error;

using namespace hdrtone::io::exr;
namespace fs = std::filesystem;
using hdrtone::test::RefFile;

std::size_t block_bytes(const std::vector<Channel>& channels, const BlockShape& s) {
    std::size_t n = 0;
    for (const Channel& c : channels) {
        n += static_cast<std::size_t>(sampled_count(s.x0, s.width, c.x_sampling)) *
             sampled_count(s.y0, s.height, c.y_sampling) * type_size(c.type);
    }
    return n;
}

std::vector<unsigned char> random_block(std::size_t n, std::mt19937& rng, int kind) {
    std::vector<unsigned char> b(n);
    for (std::size_t i = 0; i < n; i += 2) {
        std::uint16_t w;
        switch (kind) {
            case 0:
                w = static_cast<std::uint16_t>(rng());
                break;  // every value
            case 1:
                w = static_cast<std::uint16_t>(0x3c00 + rng() % 64);
                break;  // few values
            case 2:
                w = 0;
                break;
            default:
                w = static_cast<std::uint16_t>(i / 2 % 7 == 0 ? rng() % 3 : 0x4000);
                break;
        }
        b[i] = static_cast<unsigned char>(w);
        if (i + 1 < n) b[i + 1] = static_cast<unsigned char>(w >> 8);
    }
    return b;
}

std::vector<unsigned char> round_trip(const std::vector<unsigned char>& raw,
                                      const std::vector<Channel>& ch, const BlockShape& s) {
    const auto packed = compress_piz(raw, ch, s);
    std::vector<unsigned char> back(raw.size(), 0xaa);
    decompress_piz(packed, back, ch, s);
    return back;
}

TEST(ExrPiz, RoundTripsManyLayouts) {
    std::mt19937 rng(3);
    const std::vector<std::vector<Channel>> layouts = {
        {{"B"}, {"G"}, {"R"}},
        {{"A", PixelType::float32}, {"B"}, {"id", PixelType::uint}},
        {{"BY", PixelType::half, 2, 2}, {"RY", PixelType::half, 2, 2}, {"Y"}},
        {{"Z", PixelType::float32, 3, 1}, {"q", PixelType::half, 1, 3, true}},
    };
    const std::vector<BlockShape> shapes = {{0, 0, 17, 32}, {5, -3, 1, 32}, {-7, 11, 64, 1},
                                            {1, 1, 33, 31}, {0, 0, 2, 2},   {3, 5, 256, 9}};
    for (std::size_t l = 0; l < layouts.size(); ++l) {
        for (const BlockShape& s : shapes) {
            for (int kind = 0; kind < 4; ++kind) {
                const std::size_t n = block_bytes(layouts[l], s);
                if (n == 0) continue;
                const auto raw = random_block(n, rng, kind);
                ASSERT_EQ(round_trip(raw, layouts[l], s), raw)
                    << "layout " << l << ", block " << s.x0 << "," << s.y0 << " " << s.width << "x"
                    << s.height << ", kind " << kind;
            }
        }
    }
}

TEST(ExrPiz, RealHalfDataRoundTripsAndShrinks) {
    const auto words = hdrtone::test::real_half_words("hdr/mpi_atrium_3.hdr");
    const std::vector<Channel> rgb = {{"B"}, {"G"}, {"R"}};
    const BlockShape s{0, 0, 512, 32};
    std::vector<unsigned char> raw(block_bytes(rgb, s));
    ASSERT_LE(raw.size() / 2, words.size());
    // Lines of the block: B, G, R planes of each line (the file layout), from the image's
    // interleaved RGB.
    std::size_t at = 0;
    for (int y = 0; y < 32; ++y) {
        for (int c = 2; c >= 0; --c) {
            for (int x = 0; x < 512; ++x) {
                const std::uint16_t w = words[(static_cast<std::size_t>(y) * 512 + x) * 3 + c];
                raw[at++] = static_cast<unsigned char>(w);
                raw[at++] = static_cast<unsigned char>(w >> 8);
            }
        }
    }
    const auto packed = compress_piz(raw, rgb, s);
    EXPECT_LT(packed.size(), raw.size() * 3 / 4);
    EXPECT_EQ(round_trip(raw, rgb, s), raw);
}

TEST(ExrPiz, CorruptBlocksThrow) {
    std::mt19937 rng(4);
    const std::vector<Channel> ch = {{"G"}, {"Z", PixelType::float32}};
    const BlockShape s{0, 0, 20, 32};
    const auto raw = random_block(block_bytes(ch, s), rng, 1);
    const auto good = compress_piz(raw, ch, s);
    std::vector<unsigned char> out(raw.size());
    auto dec = [&](std::vector<unsigned char> in) { decompress_piz(in, out, ch, s); };
    expect_codec_error([&] { dec({1, 2}); }, "4-byte PIZ bitmap range");
    auto bad = good;
    bad[2] = 0x00;
    bad[3] = 0x20;  // max 8192
    expect_codec_error([&] { dec(bad); }, "within 8192 bytes");
    expect_codec_error([&] { dec(std::vector<unsigned char>(good.begin(), good.begin() + 8)); },
                       "PIZ bitmap bytes");
    const std::size_t bitmap_end = 4 + (good[2] | good[3] << 8) - (good[0] | good[1] << 8) + 1;
    expect_codec_error(
        [&] { dec(std::vector<unsigned char>(good.begin(), good.begin() + bitmap_end + 2)); },
        "4-byte PIZ Huffman length");
    expect_codec_error([&] { dec(std::vector<unsigned char>(good.begin(), good.end() - 1)); },
                       "PIZ Huffman stream of at most");
    bad = good;
    bad[bitmap_end] ^= 0xff;  // the Huffman length
    expect_codec_error([&] { dec(bad); }, "expected");
    // The block's size disagrees with its channels.
    std::vector<unsigned char> small(raw.size() - 2);
    expect_codec_error([&] { decompress_piz(good, small, ch, s); }, "fill the block");
    // Random damage: an error or some output, never a crash (the sanitizer build checks).
    for (int trial = 0; trial < 2000; ++trial) {
        auto d = good;
        d[rng() % d.size()] ^= static_cast<unsigned char>(1 << (rng() % 8));
        try {
            dec(d);
        } catch (const CodecError&) {
        }
    }
}

TEST(ExrPiz, DecodesAnEightMegapixelHalfImageQuickly) {
    // 4096 x 2048 HALF RGB from real data (a 1k image repeated), 64 blocks of 32 lines.
    const auto img = hdrtone::read_image(hdrtone::test::data_file("hdr/forest_slope_1k.hdr")).image;
    const std::vector<Channel> rgb = {{"B"}, {"G"}, {"R"}};
    const int width = 4096, height = 2048;
    std::vector<std::vector<unsigned char>> packed;
    std::size_t raw_bytes = 0;
    for (int y0 = 0; y0 < height; y0 += 32) {
        const BlockShape s{0, y0, width, 32};
        std::vector<unsigned char> raw;
        raw.reserve(block_bytes(rgb, s));
        for (int y = y0; y < y0 + 32; ++y) {
            const auto row = img.row(y % img.height());
            for (int c = 2; c >= 0; --c) {
                for (int x = 0; x < width; ++x) {
                    const std::uint16_t w =
                        hdrtone::test::half_bits(row[(x % img.width()) * 3 + c]);
                    raw.push_back(static_cast<unsigned char>(w));
                    raw.push_back(static_cast<unsigned char>(w >> 8));
                }
            }
        }
        raw_bytes = raw.size();
        packed.push_back(compress_piz(raw, rgb, s));
    }
    std::vector<unsigned char> out(raw_bytes);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t b = 0; b < packed.size(); ++b) {
        decompress_piz(packed[b], out, rgb, BlockShape{0, static_cast<int>(b) * 32, width, 32});
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "PIZ decode of 4096x2048 HALF RGB on one thread: " << seconds << " s\n";
    RecordProperty("piz_decode_8mp_seconds", std::to_string(seconds));
#ifndef __SANITIZE_ADDRESS__
    EXPECT_LT(seconds, 2.0);  // loose: the machine is shared; typical is far below 1 s
#endif
}

// --- Against OpenEXR -----------------------------------------------------------------------

using hdrtone::test::compare_chunks;
using hdrtone::test::need_openexr;

TEST(ExrPizOpenExr, RealFilesDecodeAsOpenExrDoes) {
    if (!need_openexr()) return;
    hdrtone::test::TempDir tmp;
    std::size_t files = 0;
    for (const char* name : {"AllHalfValues.exr", "Desk.exr", "MtTamWest.exr", "stripes.exr"}) {
        RefFile ref;
        ASSERT_TRUE(hdrtone::test::dump_reference(
            hdrtone::test::data_file(std::string("exr/") + name), tmp / name, ref));
        ASSERT_EQ(ref.compression, Compression::piz) << name;
        EXPECT_GT(compare_chunks(ref, name), 0u) << name;
        ++files;
    }
    EXPECT_EQ(files, 4u);
}

// Encodes every chunk of `ref` with compress_piz, writes DIR/i.piz, builds a file with them
// (OpenEXR's writer, raw chunks) and checks that OpenEXRCore and Imf read back the same
// values as from `source`. Returns our total size and OpenEXR's.
std::pair<std::size_t, std::size_t> reencode(const fs::path& source, const RefFile& ref,
                                             const fs::path& dir) {
    std::size_t ours = 0, theirs = 0;
    for (std::size_t i = 0; i < ref.chunks.size(); ++i) {
        const auto& c = ref.chunks[i];
        const auto packed = compress_piz(c.unpacked, ref.channels, c.shape);
        std::vector<unsigned char> back(c.unpacked.size());
        decompress_piz(packed, back, ref.channels, c.shape);
        EXPECT_EQ(back, c.unpacked) << source << " chunk " << i;
        hdrtone::test::write_bytes(dir / (std::to_string(i) + ".piz"),
                                   std::string(packed.begin(), packed.end()));
        ours += std::min(packed.size(), c.unpacked_size);
        theirs += c.packed.size();
    }
    const fs::path out = dir / "ours.exr";
    const std::string tool = hdrtone::test::shell_quote(hdrtone::test::exr_chunks_tool());
    EXPECT_EQ(
        hdrtone::test::run_shell(tool + " write " + hdrtone::test::shell_quote(source.string()) +
                                 " " + hdrtone::test::shell_quote(dir.string()) + " " +
                                 hdrtone::test::shell_quote(out.string())),
        0);
    RefFile back;
    EXPECT_TRUE(hdrtone::test::dump_reference(out, dir / "back", back));
    EXPECT_EQ(back.chunks.size(), ref.chunks.size());
    for (std::size_t i = 0; i < std::min(back.chunks.size(), ref.chunks.size()); ++i) {
        EXPECT_EQ(back.chunks[i].unpacked, ref.chunks[i].unpacked) << "OpenEXRCore, chunk " << i;
    }
    // The C++ library's decoder, on the whole file.
    const fs::path a = dir / "source.bin", b = dir / "ours.bin";
    EXPECT_EQ(
        hdrtone::test::run_shell(tool + " pixels " + hdrtone::test::shell_quote(source.string()) +
                                 " " + hdrtone::test::shell_quote(a.string())),
        0);
    EXPECT_EQ(
        hdrtone::test::run_shell(tool + " pixels " + hdrtone::test::shell_quote(out.string()) +
                                 " " + hdrtone::test::shell_quote(b.string())),
        0);
    const auto pa = hdrtone::test::load_bytes(a), pb = hdrtone::test::load_bytes(b);
    EXPECT_FALSE(pa.empty());
    EXPECT_TRUE(pa == pb) << "Imf::InputFile reads different pixels from " << out;
    return {ours, theirs};
}

TEST(ExrPizOpenExr, OpenExrReadsOurEncoderAndSizesAreClose) {
    if (!need_openexr()) return;
    hdrtone::test::TempDir tmp;
    std::size_t ours = 0, theirs = 0;
    for (const char* name : {"AllHalfValues.exr", "Desk.exr", "MtTamWest.exr", "stripes.exr"}) {
        RefFile ref;
        const fs::path src = hdrtone::test::data_file(std::string("exr/") + name);
        ASSERT_TRUE(hdrtone::test::dump_reference(src, tmp / name, ref));
        const auto [o, t] = reencode(src, ref, tmp / name);
        std::cout << name << ": ours " << o << " bytes, OpenEXR " << t << "\n";
        ours += o;
        theirs += t;
    }
    RecordProperty("piz_size_ratio", std::to_string(double(ours) / double(theirs)));
    EXPECT_LT(double(ours), double(theirs) * 1.10);
    EXPECT_GT(double(ours), double(theirs) * 0.80);  // a sanity bound: same algorithm
}

TEST(ExrPizOpenExr, SampledFloatAndPLinearChannelsBothWays) {
    // Imf::OutputFile's PIZ with a 2x2-sampled HALF channel, FLOAT and UINT channels.
    if (!need_openexr()) return;
    hdrtone::test::TempDir tmp;
    const fs::path f = tmp / "mixed.exr";
    ASSERT_EQ(
        hdrtone::test::run_shell(hdrtone::test::shell_quote(hdrtone::test::exr_chunks_tool()) +
                                 " plinear " + hdrtone::test::shell_quote(f.string()) + " 4"),
        0);
    RefFile ref;
    ASSERT_TRUE(hdrtone::test::dump_reference(f, tmp / "d", ref));
    ASSERT_EQ(ref.channels.size(), 5u);
    EXPECT_EQ(compare_chunks(ref, f.string()), 2u);
    reencode(f, ref, tmp / "d");
}

TEST(ExrPizOpenExr, GeneratedFilesBothWays) {
    if (!need_openexr()) return;
    if (!hdrtone::test::have_opencv()) {
        ADD_FAILURE() << "python3-opencv is needed to generate the test files";
        return;
    }
    hdrtone::test::TempDir tmp;
    const fs::path hdr = hdrtone::test::data_file("hdr/kiara_1_dawn_1k.hdr");
    int made = 0;
    for (int type : {1, 2}) {
        const fs::path f = tmp / ("cv" + std::to_string(type) + ".exr");
        ASSERT_TRUE(hdrtone::test::opencv_write_exr(hdr, f, type, 4, 301));
        RefFile ref;
        ASSERT_TRUE(hdrtone::test::dump_reference(f, tmp / ("d" + std::to_string(type)), ref));
        ASSERT_EQ(ref.compression, Compression::piz);
        EXPECT_GT(compare_chunks(ref, f.string()), 0u);
        reencode(f, ref, tmp / ("d" + std::to_string(type)));
        // Tiled, mipmapped, with exrmaketiled (OpenEXR's own writer), odd tile size.
        const fs::path tiled = tmp / ("tiled" + std::to_string(type) + ".exr");
        ASSERT_EQ(hdrtone::test::run_shell("exrmaketiled -m -z piz -t 40 24 " +
                                           hdrtone::test::shell_quote(f.string()) + " " +
                                           hdrtone::test::shell_quote(tiled.string())),
                  0);
        RefFile tref;
        ASSERT_TRUE(hdrtone::test::dump_reference(tiled, tmp / ("t" + std::to_string(type)), tref));
        EXPECT_EQ(tref.storage, 1);
        EXPECT_GT(compare_chunks(tref, tiled.string()), 10u);
        reencode(tiled, tref, tmp / ("t" + std::to_string(type)));
        ++made;
    }
    EXPECT_EQ(made, 2);
}

}  // namespace
