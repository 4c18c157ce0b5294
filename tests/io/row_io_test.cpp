// SPDX-License-Identifier: MIT
// Row readers and writers (src/io/row_io.hpp) against the whole-image paths, and
// tone_map_file (hdrtone/stream.hpp) against read_image + tone_map + write_image: the same
// values and the same bytes, on real images and generated ones.

#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <string>
#include <vector>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/registry.hpp"
#include "hdrtone/scene.hpp"
#include "hdrtone/stream.hpp"
#include "io/row_io.hpp"
#include "support/test_support.hpp"

namespace hdrtone {
namespace {

// Reads the whole file through its row reader, in bands of `band_rows`.
Image read_in_rows(const std::filesystem::path& path, int band_rows) {
    auto reader = io::open_row_reader(path, {});
    if (!reader) throw std::runtime_error("no row reader for " + path.string());
    Image out(reader->width(), reader->height());
    Image band;
    int y = 0;
    for (int n; (n = reader->read_rows(band, band_rows)) > 0; y += n) {
        EXPECT_LE(n, band_rows);
        for (int r = 0; r < n; ++r) std::memcpy(out.row(y + r).data(), band.row(r).data(), band.row(r).size_bytes());
    }
    EXPECT_EQ(y, out.height());
    return out;
}

// read_image and the row reader fail on `path` with the same message, which contains `what`.
void expect_same_error(const std::filesystem::path& path, const std::string& what) {
    std::string whole, rows;
    try { read_image(path); } catch (const Error& e) { whole = e.what(); }
    try { read_in_rows(path, 5); } catch (const Error& e) { rows = e.what(); }
    EXPECT_NE(whole.find(what), std::string::npos) << whole;
    EXPECT_EQ(whole, rows);
}

void expect_same_bits(const Image& a, const Image& b, const std::string& what) {
    ASSERT_EQ(a.width(), b.width()) << what;
    ASSERT_EQ(a.height(), b.height()) << what;
    for (int y = 0; y < a.height(); ++y) {
        const auto ra = a.row(y), rb = b.row(y);
        for (std::size_t i = 0; i < ra.size(); ++i)
            if (std::bit_cast<std::uint32_t>(ra[i]) != std::bit_cast<std::uint32_t>(rb[i])) {
                ADD_FAILURE() << what << ": x " << i / 3 << ", y " << y << ", channel " << i % 3 << ": " << ra[i]
                              << " whole, " << rb[i] << " in rows";
                return;
            }
    }
}

TEST(RowReaders, RealFilesReadAsReadImageReadsThem) {
    for (const char* name : {"pfm/rstats.pfm", "pfm/reference_be.pfm", "pfm/reference_le.pfm", "pfm/rstats-gray.pfm",
                             "hdr/mpi_atrium_3.hdr", "hdr/forest_slope_1k.hdr", "hdr/rgbr4x4.hdr", "hdr/image1.hdr"}) {
        const auto path = test::data_file(name);
        const Image whole = read_image(path).image;
        for (int band_rows : {1, 7, 64}) expect_same_bits(whole, read_in_rows(path, band_rows), name);
        auto reader = io::open_row_reader(path, {});
        ASSERT_TRUE(reader);
        EXPECT_EQ(reader->info().format, read_image(path).info.format) << name;
    }
}

TEST(RowReaders, BinaryHdrPpm) {
    test::TempDir dir;
    const Image scene = read_image(test::data_file("pfm/rstats.pfm")).image;
    for (std::uint64_t c : {255u, 65535u}) {
        WriteOptions options;
        options.netpbm.binary = true;
        options.netpbm.resolution = c;
        write_image(dir / "a.ppm", scene, options);
        const Image whole = read_image(dir / "a.ppm").image;
        for (int band_rows : {1, 13}) expect_same_bits(whole, read_in_rows(dir / "a.ppm", band_rows), "P6 #MAX=");
    }
    // A sample above the colour resolution: the same error, naming the same pixel and byte.
    WriteOptions options;
    options.netpbm.binary = true;
    options.netpbm.resolution = 200;
    write_image(dir / "b.ppm", scene, options);
    std::string bytes = test::read_bytes(dir / "b.ppm");
    bytes[bytes.size() - 3 * 7] = static_cast<char>(250);
    test::write_bytes(dir / "c.ppm", bytes);
    expect_same_error(dir / "c.ppm", "above the colour resolution");
}

TEST(RowReaders, FilesTheyLeaveToReadImage) {
    test::TempDir dir;
    // A PFM with bytes after the raster (a warning): read whole, which words it.
    Image img = make_sample_scene(40, 30);
    write_image(dir / "a.pfm", img);
    std::string bytes = test::read_bytes(dir / "a.pfm");
    test::write_bytes(dir / "extra.pfm", bytes + "xx");
    EXPECT_FALSE(io::open_row_reader(dir / "extra.pfm", {}));
    write_image(dir / "a.ppm", img);
    EXPECT_FALSE(io::open_row_reader(dir / "a.ppm", {}));  // plain P3: no fixed row size
    write_image(dir / "ldr.ppm", img, {.range = Range::ldr, .netpbm = {.binary = true}});
    EXPECT_FALSE(io::open_row_reader(dir / "ldr.ppm", {}));  // LDR: read_image decodes it
}

TEST(RowReaders, ATruncatedFileFailsAsReadImageFails) {
    test::TempDir dir;
    write_image(dir / "a.hdr", make_sample_scene(64, 40));
    const std::string bytes = test::read_bytes(dir / "a.hdr");
    test::write_bytes(dir / "short.hdr", bytes.substr(0, bytes.size() / 3));
    expect_same_error(dir / "short.hdr", "truncated scanline");
}

TEST(RowReaders, ABrokenScanlineFailsAtItsFileOffset) {
    test::TempDir dir;
    Image img = make_sample_scene(64, 40);
    write_image(dir / "a.hdr", img);
    std::string bytes = test::read_bytes(dir / "a.hdr");
    // The new-style length of the last scanline, changed: the same message both ways.
    const std::size_t at = bytes.rfind(std::string("\x02\x02\x00\x40", 4));
    ASSERT_NE(at, std::string::npos);
    bytes[at + 3] = 0x41;
    test::write_bytes(dir / "bad.hdr", bytes);
    expect_same_error(dir / "bad.hdr", "scanline 39 says it has 65 pixels");
}

// A whole-image write against a write through the row writer in bands of 5 rows.
std::string through_rows(const Format& format, const Image& img, const WriteOptions& options,
                         const std::filesystem::path& path, double max_value) {
    {
        auto sink = io::open_output(path);
        io::RowWriterSetup setup{.width = img.width(), .height = img.height(), .options = &options,
                                 .out = sink.get(), .max_value = max_value};
        auto writer = format.row_writer(setup);
        EXPECT_TRUE(writer);
        for (int y = 0; y < img.height(); y += 5) {
            Image band(img.width(), std::min(5, img.height() - y));
            for (int r = 0; r < band.height(); ++r)
                std::memcpy(band.row(r).data(), img.row(y + r).data(), img.row(y + r).size_bytes());
            writer->write_rows(band);
        }
        writer->finish();
        sink->commit();
    }
    return test::read_bytes(path);
}

TEST(RowWriters, SameBytesAsTheWholeImageWriters) {
    test::TempDir dir;
    Image img = make_sample_scene(53, 71);  // EXR: two whole PIZ blocks of 32 lines and a short one
    img.at(2, 2)[1] = -1.0f;  // clipped by the LDR writers, reported
    float largest = 0;
    for (float v : img.values()) largest = std::max(largest, v);
    struct Case {
        const char* format;
        WriteOptions options;
    };
    WriteOptions p6;
    p6.netpbm.binary = true;
    WriteOptions ldr{.range = Range::ldr};
    WriteOptions ldr6 = ldr;
    ldr6.netpbm.binary = true;
    std::vector<Case> cases = {{"ppm", {}}, {"ppm", p6}, {"ppm", ldr}, {"ppm", ldr6}, {"rgbe", {}}, {"pfm", {}}};
    for (auto c : {ExrWriteOptions::Compression::none, ExrWriteOptions::Compression::rle, ExrWriteOptions::Compression::zips,
                   ExrWriteOptions::Compression::zip, ExrWriteOptions::Compression::piz})
        for (auto t : {ExrWriteOptions::PixelType::half, ExrWriteOptions::PixelType::float32})
            cases.push_back({"exr", WriteOptions{.exr = {.compression = c, .type = t}}});
    int i = 0;
    for (const Case& c : cases) {
        const Format& f = *find_format(c.format);
        const auto whole_path = dir / ("whole" + std::to_string(i));
        write_image(whole_path, img, [&] { WriteOptions o = c.options; o.format = c.format; return o; }());
        const std::string rows = through_rows(f, img, c.options, dir / ("rows" + std::to_string(i)), largest);
        EXPECT_EQ(test::read_bytes(whole_path), rows) << c.format << " case " << i;
        ++i;
    }
}

TEST(RowWriters, PfmNeedsASeekableOutput) {
    WriteOptions options;
    std::vector<unsigned char> bytes;
    struct Plain final : ByteSink {
        void write(std::span<const unsigned char>) override {}
    } plain;
    io::RowWriterSetup setup{.width = 4, .height = 4, .options = &options, .out = &plain};
    EXPECT_FALSE(io::pfm_row_writer(setup));
    EXPECT_TRUE(io::rgbe_row_writer(setup));
}

// read_image + tone_map + write_image, as the CLI's in-memory path runs them.
std::string in_memory(const OperatorSpec& op, const ParamValues& values, const std::filesystem::path& in,
                      const std::filesystem::path& out, const WriteOptions& options) {
    write_image(out, tone_map(op, read_image(in).image, values), options);
    return test::read_bytes(out);
}

TEST(ToneMapFile, SameBytesAsTheInMemoryPathOnRealImages) {
    test::TempDir dir;
    const std::pair<const char*, const char*> jobs[] = {
        {"clamp-gamma", ""}, {"reinhard02", ""}, {"drago03", ""}, {"reinhard05", ""}, {"equalize", ""},
        {"gamma", ""}, {"aces", ""}, {"agx", ""}, {"reinhard-extended", ""}};
    for (const char* input : {"hdr/mpi_atrium_3.hdr", "pfm/rstats.pfm"}) {
        const auto in = test::data_file(input);
        for (const auto& [name, unused] : jobs) {
            const OperatorSpec& op = *find_operator(name);
            const ParamValues values = default_values(op);
            for (const char* ext : {".ppm", ".pfm", ".hdr"}) {
                for (Range range : {Range::ldr, Range::hdr}) {
                    if (range == Range::ldr && std::string(ext) != ".ppm") continue;
                    WriteOptions options{.range = range};
                    const std::string tag = std::string(name) + " " + input + " " + ext + (range == Range::hdr ? " hdr" : "");
                    const auto streamed = dir / (std::string("s") + ext);
                    auto done = tone_map_file(op, values, in, streamed, {}, options);
                    ASSERT_TRUE(done) << tag;
                    EXPECT_GE(done->passes, 1) << tag;
                    EXPECT_EQ(in_memory(op, values, in, dir / (std::string("m") + ext), options), test::read_bytes(streamed))
                        << tag;
                }
            }
        }
    }
}

TEST(ToneMapFile, NotStreamable) {
    test::TempDir dir;
    const auto in = test::data_file("hdr/mpi_atrium_3.hdr");
    const OperatorSpec& fattal = *find_operator("fattal02");
    EXPECT_FALSE(tone_map_file(fattal, default_values(fattal), in, dir / "o.ppm", {}, {}));
    const OperatorSpec& clamp = *find_operator("clamp");
    EXPECT_FALSE(tone_map_file(clamp, default_values(clamp), in, dir / "o.bmp", {}, {.range = Range::ldr}));
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // nothing left behind
}

TEST(ToneMapFile, MaxPixelsDoesNotBoundItMaxMemoryDoes) {
    test::TempDir dir;
    const auto in = test::data_file("hdr/mpi_atrium_3.hdr");
    const OperatorSpec& op = *find_operator("clamp-gamma");
    ReadOptions read;
    read.max_pixels = 1000;
    EXPECT_TRUE(tone_map_file(op, default_values(op), in, dir / "o.ppm", read, {.range = Range::ldr}));
    read.max_memory = 1 << 20;
    EXPECT_THROW(tone_map_file(op, default_values(op), in, dir / "p.ppm", read, {.range = Range::ldr}), Error);
    EXPECT_FALSE(std::filesystem::exists(dir / "p.ppm"));
}

TEST(ToneMapFile, ATruncatedInputLeavesNoOutput) {
    test::TempDir dir;
    Image img = make_sample_scene(64, 400);
    write_image(dir / "a.hdr", img);
    std::string bytes = test::read_bytes(dir / "a.hdr");
    // The last scanline's length changed: found on the first pass, after some rows.
    const std::size_t at = bytes.rfind(std::string("\x02\x02\x00\x40", 4));
    bytes[at + 3] = 0x41;
    test::write_bytes(dir / "bad.hdr", bytes);
    const OperatorSpec& op = *find_operator("clamp");
    EXPECT_THROW(tone_map_file(op, default_values(op), dir / "bad.hdr", dir / "o.ppm", {}, {.range = Range::ldr}), Error);
    EXPECT_FALSE(std::filesystem::exists(dir / "o.ppm"));
    for (const auto& e : std::filesystem::directory_iterator(dir.path()))
        EXPECT_EQ(e.path().extension(), ".hdr") << e.path();
}

}  // namespace
}  // namespace hdrtone
