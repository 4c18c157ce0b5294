// SPDX-License-Identifier: MIT
// libFuzzer target for our own DEFLATE/INFLATE (src/io/deflate.hpp), below the PNG reader:
//   - the input as a zlib stream: the first two bytes give the expected size (0 .. 65535), the
//     rest is the stream; zlib_decompress returns exactly that many bytes or throws ZlibError;
//   - the input as data: zlib_compress at the level of its first byte, and inflating the result
//     gives the data back.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

#include "io/deflate.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace hdrtone::io;
    const std::span<const unsigned char> bytes(data, size);
    if (size >= 2) {
        const std::size_t expected = static_cast<std::size_t>(data[0]) << 8 | data[1];
        try {
            if (zlib_decompress(bytes.subspan(2), expected).size() != expected) {
                std::fprintf(stderr, "zlib_fuzzer: inflated to the wrong size\n");
                std::abort();
            }
        } catch (const ZlibError& e) {
            if (e.offset() > size) {
                std::fprintf(stderr, "zlib_fuzzer: error offset %zu past the stream\n", e.offset());
                std::abort();
            }
        }
    }
    const int level = size > 0 ? data[0] % 10 : 6;
    const std::vector<unsigned char> z = zlib_compress(bytes, level);
    if (zlib_decompress(z, size) != std::vector<unsigned char>(bytes.begin(), bytes.end())) {
        std::fprintf(stderr, "zlib_fuzzer: level %d round trip changed the data\n", level);
        std::abort();
    }
    return 0;
}
