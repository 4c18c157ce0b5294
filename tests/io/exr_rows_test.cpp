// SPDX-License-Identifier: MIT
// The OpenEXR row reader and writer (src/io/exr_rows.cpp, exr_write.cpp) against read_image and
// the whole-image writer: the same values, the same errors, the same bytes.

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/stream.hpp"
#include "io/bytes.hpp"
#include "io/row_io.hpp"
#include "support/row_io_support.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

const std::filesystem::path corpus = std::filesystem::path(HDRTONE_SOURCE_DIR) / "tests/corpus/exr";

// The whole file through its row reader in bands of exactly `band_rows` rows (the last one
// shorter), with read_image's warnings; nullopt when it has none.
std::optional<Image> read_in_rows(const std::filesystem::path& path, int band_rows,
                                  const ReadOptions& options = {}) {
    std::vector<std::string> warnings;
    std::optional<Image> out = test::read_in_rows(path, band_rows, options, true, &warnings);
    if (out) {
        EXPECT_EQ(warnings, read_image(path, options).warnings) << path;
    }
    return out;
}

// The first difference in bits, or "".
std::string first_difference(const Image& a, const Image& b) {
    if (a.width() != b.width() || a.height() != b.height()) return "sizes differ";
    for (int y = 0; y < a.height(); ++y) {
        const auto ra = a.row(y), rb = b.row(y);
        for (std::size_t i = 0; i < ra.size(); ++i)
            if (std::bit_cast<std::uint32_t>(ra[i]) != std::bit_cast<std::uint32_t>(rb[i]))
                return "x " + std::to_string(i / 3) + ", y " + std::to_string(y) + ", channel " +
                       std::to_string(i % 3) + ": " + std::to_string(ra[i]) + " whole, " +
                       std::to_string(rb[i]) + " in rows";
    }
    return "";
}

void expect_rows_as_whole(const std::filesystem::path& path, const ReadOptions& options = {}) {
    const Image whole = read_image(path, options).image;
    for (int band_rows : {1, 7, 40, 1000}) {
        const auto rows = read_in_rows(path, band_rows, options);
        ASSERT_TRUE(rows) << path << " has no row reader";
        EXPECT_EQ(first_difference(whole, *rows), "") << path << ", bands of " << band_rows;
    }
}

TEST(ExrRowReader, SharedFilesReadAsReadImageReadsThem) {
    int streamed = 0;
    for (const auto& e : std::filesystem::directory_iterator(test::data_dir() / "exr")) {
        if (e.path().extension() != ".exr") continue;
        if (!io::open_row_reader(e.path(), {}))
            continue;  // tiled, luminance/chroma, ...: read whole
        expect_rows_as_whole(e.path());
        auto reader = io::open_row_reader(e.path(), {});
        EXPECT_EQ(reader->info().fields, read_image(e.path()).info.fields) << e.path();
        ++streamed;
    }
    EXPECT_GE(streamed, 5);
}

// Where the offset table of a file of ours starts: after the last attribute, screenWindowWidth
// (name, type "float", size, 4 bytes), and the NUL ending the header.
std::size_t table_offset(const std::string& bytes) {
    const std::size_t at = bytes.find("screenWindowWidth");
    EXPECT_NE(at, std::string::npos);
    return at + 18 + 6 + 4 + 4 + 1;
}

// Our own files in every compression and both sample types, with odd sizes (a last block
// shorter than the others), and the same rewritten in decreasing line order (chunks stored
// bottom to top, lineOrder 1).
std::string decreasing(const std::string& bytes) {
    std::string out = bytes;
    const std::string order("lineOrder\0lineOrder\0\x01\0\0\0", 24);
    const std::size_t at = out.find(order);
    EXPECT_NE(at, std::string::npos);
    out[at + order.size()] = 1;
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::size_t table = table_offset(bytes);
    const std::size_t first = io::load_le64(p + table), count = (first - table) / 8;
    std::vector<std::string> chunks;
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t o = io::load_le64(p + table + 8 * i);
        chunks.push_back(bytes.substr(o, 8 + io::load_le32(p + o + 4)));
    }
    out.resize(first);
    for (std::size_t i = count; i-- > 0;) {
        const std::uint64_t o = out.size();
        for (int b = 0; b < 8; ++b) out[table + 8 * i + b] = static_cast<char>(o >> (8 * b));
        out += chunks[i];
    }
    return out;
}

// Every compression the writer has, in both sample types.
std::vector<WriteOptions> every_exr_option() {
    std::vector<WriteOptions> all;
    for (auto c : {ExrWriteOptions::Compression::none, ExrWriteOptions::Compression::rle,
                   ExrWriteOptions::Compression::zips, ExrWriteOptions::Compression::zip,
                   ExrWriteOptions::Compression::piz})
        for (auto t : {ExrWriteOptions::PixelType::half, ExrWriteOptions::PixelType::float32})
            all.push_back({.exr = {.compression = c, .type = t}});
    return all;
}

TEST(ExrRowReader, EveryCompressionBothLineOrders) {
    test::TempDir dir;
    Image img = make_sample_scene(45, 83);
    for (const WriteOptions& options : every_exr_option()) {
        write_image(dir / "a.exr", img, options);
        expect_rows_as_whole(dir / "a.exr");
        test::write_bytes(dir / "d.exr", decreasing(test::read_bytes(dir / "a.exr")));
        EXPECT_EQ(
            first_difference(read_image(dir / "a.exr").image, read_image(dir / "d.exr").image), "");
        expect_rows_as_whole(dir / "d.exr");
    }
}

TEST(ExrRowReader, WhatItLeavesToReadImage) {
    test::TempDir dir;
    write_image(dir / "a.exr", make_sample_scene(20, 20));
    EXPECT_TRUE(io::open_row_reader(dir / "a.exr", {}));
    EXPECT_FALSE(io::open_row_reader(dir / "a.exr", {.exr = {.part = "0"}}));
    EXPECT_FALSE(io::open_row_reader(dir / "a.exr", {.exr = {.display_window = true}}));
    // Broken files are read whole, which words the error; every corpus file fails both ways.
    for (const auto& e : std::filesystem::directory_iterator(corpus)) {
        EXPECT_THROW(read_image(e.path()), Error) << e.path();
        if (auto reader = io::open_row_reader(e.path(), {})) {
            std::string whole, rows;
            try {
                read_image(e.path());
            } catch (const Error& x) {
                whole = x.what();
            }
            try {
                read_in_rows(e.path(), 5);
            } catch (const Error& x) {
                rows = x.what();
            }
            EXPECT_EQ(whole, rows) << e.path();
        }
    }
}

TEST(ExrRowReader, ACorruptOrTruncatedChunkFailsAsReadImageFails) {
    test::TempDir dir;
    WriteOptions options;
    options.exr.compression = ExrWriteOptions::Compression::zip;
    write_image(dir / "a.exr", make_sample_scene(64, 100), options);
    std::string bytes = test::read_bytes(dir / "a.exr");
    // The last byte of chunk 4's zlib stream (its checksum), changed.
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    const std::size_t first = table_offset(bytes);
    const std::size_t chunk4 = io::load_le64(p + first + 8 * 4),
                      chunk5 = io::load_le64(p + first + 8 * 5);
    ASSERT_GT(chunk5, chunk4);
    std::string bad = bytes;
    bad[chunk5 - 1] = static_cast<char>(bad[chunk5 - 1] ^ 0x55);
    test::write_bytes(dir / "bad.exr", bad);
    std::string whole, rows;
    try {
        read_image(dir / "bad.exr");
    } catch (const Error& e) {
        whole = e.what();
    }
    ASSERT_TRUE(io::open_row_reader(dir / "bad.exr", {}));
    try {
        read_in_rows(dir / "bad.exr", 7);
    } catch (const Error& e) {
        rows = e.what();
    }
    EXPECT_NE(whole.find("ZIP block 4 (lines from 64)"), std::string::npos) << whole;
    EXPECT_EQ(whole, rows);
    // Truncated: the chunk table no longer fits the file, the row reader leaves it to read_image.
    test::write_bytes(dir / "short.exr", bytes.substr(0, chunk5 - 10));
    EXPECT_FALSE(io::open_row_reader(dir / "short.exr", {}));
    EXPECT_THROW(read_image(dir / "short.exr"), Error);
}

// The whole-image writer to a file (through the row writer, the offset table filled in at the
// end) and to memory (chunks kept until the end); row_io_test compares bands of rows with both.
TEST(ExrRowWriter, SameBytesToFilesAndToMemory) {
    test::TempDir dir;
    Image img = make_sample_scene(37, 71);
    img.at(3, 3)[0] = 1e6f;  // beyond HALF: saturated, reported
    for (const WriteOptions& options : every_exr_option()) {
        const auto c = options.exr.compression;
        const auto t = options.exr.type;
        const std::string tag = "compression " + std::to_string(static_cast<int>(c)) + ", type " +
                                std::to_string(static_cast<int>(t));
        const WriteReport report = write_image(dir / "whole.exr", img, options);
        EXPECT_EQ(report.warnings.size(), t == ExrWriteOptions::PixelType::half ? 1u : 0u) << tag;
        const std::string file = test::read_bytes(dir / "whole.exr");
        const std::vector<unsigned char> memory = encode_image(img, *find_format("exr"), options);
        EXPECT_EQ(file, std::string(memory.begin(), memory.end())) << tag;
    }
}

TEST(ExrRowWriter, NeedsASeekableOutput) {
    WriteOptions options;
    struct Plain final : ByteSink {
        void write(std::span<const unsigned char>) override {}
    } plain;
    io::RowWriterSetup setup{.width = 4, .height = 4, .options = &options, .out = &plain};
    EXPECT_FALSE(io::exr_row_writer(setup));
}

// convert_file (hdrtone convert's streamed path) against read_image + write_image.
TEST(ConvertFile, SameBytesAndWarningsAsReadImageAndWriteImage) {
    test::TempDir dir;
    WriteOptions piz;
    piz.exr.compression = ExrWriteOptions::Compression::piz;
    write_image(dir / "in.exr", make_sample_scene(61, 47), piz);
    // A PFM with a NaN: written as 0 and counted, both ways.
    write_image(dir / "nan.pfm", make_sample_scene(9, 5));
    std::string pfm = test::read_bytes(dir / "nan.pfm");
    const std::string nan("\0\0\xc0\x7f", 4);
    pfm.replace(pfm.size() - 4, 4, nan);
    test::write_bytes(dir / "nan.pfm", pfm);
    const std::filesystem::path inputs[] = {dir / "in.exr", dir / "nan.pfm",
                                            test::data_file("exr/Desk.exr"),
                                            test::data_file("hdr/mpi_atrium_3.hdr")};
    for (const auto& in : inputs) {
        for (const char* ext : {".pfm", ".exr", ".hdr", ".ppm"}) {
            const std::string tag = in.filename().string() + " to " + ext;
            WriteOptions options;
            const auto streamed = dir / (std::string("s") + ext),
                       whole = dir / (std::string("w") + ext);
            const auto done = convert_file(in, streamed, {}, options);
            ASSERT_TRUE(done) << tag;
            LoadedImage loaded = read_image(in);
            const WriteReport report = write_image(whole, loaded.image, options);
            EXPECT_EQ(test::read_bytes(whole), test::read_bytes(streamed)) << tag;
            EXPECT_EQ(done->write.warnings, report.warnings) << tag;
            EXPECT_EQ(done->read_warnings, loaded.warnings) << tag;
        }
    }
    EXPECT_EQ(convert_file(dir / "nan.pfm", dir / "n.pfm", {}, {})->write.warnings.size(), 1u);
    // What it leaves to the whole-image path: LDR outputs, grey inputs, files without a row reader.
    EXPECT_FALSE(convert_file(dir / "in.exr", dir / "o.png", {}, {}));
    write_image(dir / "grey.pfm", read_image(test::data_file("pfm/rstats-gray.pfm")).image);
    EXPECT_FALSE(convert_file(dir / "grey.pfm", dir / "o.pfm", {}, {}));
    EXPECT_FALSE(
        convert_file(test::data_file("exr/KernerEnvLatLong.exr"), dir / "o.pfm", {}, {}));  // tiled
    EXPECT_FALSE(std::filesystem::exists(dir / "o.pfm"));
    EXPECT_FALSE(std::filesystem::exists(dir / "o.png"));
}

}  // namespace
}  // namespace hdrtone
