// SPDX-License-Identifier: MIT
// Readers and writers give the same bytes and values with 1 and many threads, and the file
// path of the PFM reader (raster read straight into the image) matches the in-memory one.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "support/test_support.hpp"

using namespace hdrtone;

namespace {

// Big enough for several row chunks (16k pixels each), with values over many decades.
Image test_image() {
    Image img(301, 257);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c)
                img.at(x, y)[c] = static_cast<float>(std::exp2((x * 7 + y * 13 + c * 5) % 40 - 20) *
                                                     (1.0 + 0.01 * ((x + y) % 17)));
    return img;
}

struct Case {
    const char* format;
    WriteOptions options;
};

}  // namespace

TEST(ReadersWriters, IdenticalWithOneAndManyThreads) {
    const Image img = test_image();
    WriteOptions p6;
    p6.netpbm.binary = true;
    WriteOptions ldr;
    ldr.range = Range::ldr;
    const Case cases[] = {{"ppm", {}}, {"ppm", p6}, {"ppm", ldr}, {"pfm", {}}, {"rgbe", {}}, {"bmp", ldr}};
    for (const Case& c : cases) {
        const Format* f = find_format(c.format);
        ASSERT_NE(f, nullptr) << c.format;
        set_thread_limit(1);
        const auto bytes_one = encode_image(img, *f, c.options);
        const Image read_one = decode_image(bytes_one, "one", {}).image;
        set_thread_limit(4);
        const auto bytes_many = encode_image(img, *f, c.options);
        const Image read_many = decode_image(bytes_many, "many", {}).image;
        set_thread_limit(0);
        EXPECT_TRUE(bytes_one == bytes_many) << c.format << ": written bytes differ";
        EXPECT_TRUE(read_one == read_many) << c.format << ": read values differ";
    }
}

TEST(ReadersWriters, PfmFromFileEqualsPfmFromMemory) {
    test::TempDir dir;
    const Image img = test_image();
    write_image(dir / "a.pfm", img);
    const auto bytes = read_file(dir / "a.pfm");
    const LoadedImage from_memory = decode_image(bytes, "a.pfm", {});
    for (int threads : {1, 4}) {
        set_thread_limit(threads);
        const LoadedImage from_file = read_image(dir / "a.pfm");
        EXPECT_TRUE(from_file.image == from_memory.image) << threads << " threads";
        EXPECT_TRUE(from_file.image == img);
        EXPECT_EQ(from_file.info.fields, from_memory.info.fields);
    }
    set_thread_limit(0);
}

// Plain files over 8 MiB are parsed in pieces (io::read_netpbm_file): the same values as the
// in-memory reader, and on a broken file the same message (the general path reports it).
TEST(ReadersWriters, BigPlainPpmFromFileEqualsFromMemory) {
    test::TempDir dir;
    Image img(640, 520);
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
            for (int c = 0; c < 3; ++c) img.at(x, y)[c] = 1.0f + static_cast<float>((x * 31 + y * 17 + c) % 1000);
    write_image(dir / "big.ppm", img);
    auto bytes = read_file(dir / "big.ppm");
    ASSERT_GT(bytes.size(), std::size_t{8} << 20) << "the file must exceed one block";
    const LoadedImage from_memory = decode_image(bytes, (dir / "big.ppm").string(), {});
    for (int threads : {1, 4}) {
        set_thread_limit(threads);
        const LoadedImage from_file = read_image(dir / "big.ppm");
        EXPECT_TRUE(from_file.image == from_memory.image) << threads << " threads";
        EXPECT_EQ(from_file.info.fields, from_memory.info.fields);
    }
    set_thread_limit(0);
    // A letter in a sample near the end, in the last block.
    bytes[bytes.size() - 3] = 'x';
    {
        std::FILE* f = std::fopen((dir / "broken.ppm").c_str(), "wb");
        ASSERT_NE(f, nullptr);
        std::fwrite(bytes.data(), 1, bytes.size(), f);
        std::fclose(f);
    }
    std::string from_file_error, from_memory_error;
    try {
        read_image(dir / "broken.ppm");
    } catch (const Error& e) {
        from_file_error = e.what();
    }
    try {
        decode_image(bytes, (dir / "broken.ppm").string(), {});
    } catch (const Error& e) {
        from_memory_error = e.what();
    }
    EXPECT_FALSE(from_file_error.empty());
    EXPECT_EQ(from_file_error, from_memory_error);
}
