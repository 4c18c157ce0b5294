// SPDX-License-Identifier: MIT
// hdrtone_io_bench IMAGE DIR [RUNS [CASES]]: decode IMAGE in every HDR format in memory, encode
// it into a sink that discards the bytes (the formatter alone), and read and write it through
// files in DIR, next to a plain memory copy of the same bytes. (Encoding into memory is left
// out: encode_image's growing vector measures reallocation, not the writer.) CASES is a
// comma-separated list of the case names (ppm-p3-hdr, pfm, rgbe), all by default. Prints one
// Markdown table row per measurement: median wall and CPU time, and throughput in GB/s of file
// bytes (10^9 bytes per second).
//
// Every run decodes into a new image, whose fresh pages cost a page fault each (the "new image
// + memcpy" line). To see the cost of the work alone, run it as well with freed memory kept in
// the heap, so that every run after the first writes into touched pages:
//   GLIBC_TUNABLES=glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=4000000000 hdrtone_io_bench ...

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "hdrtone/io.hpp"

using namespace hdrtone;

namespace {

struct Null final : ByteSink {
    void write(std::span<const unsigned char>) override {}
};

void row(const char* what, const char* format, std::size_t bytes, std::size_t pixels,
         bench::Timing t) {
    std::printf("| %s | %s | %.1f | %.1f | %.2f | %.2f | %.2f |\n", what, format, bytes / 1e6,
                pixels / 1e6, t.wall * 1e3, t.cpu * 1e3, bytes / t.wall / 1e9);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s IMAGE DIR [RUNS [CASES]]\n", argv[0]);
        return 2;
    }
    const std::filesystem::path dir = argv[2];
    const int runs = argc > 3 ? std::stoi(argv[3]) : 5;
    const std::string only = argc > 4 ? "," + std::string(argv[4]) + "," : "";
    try {
        const Image image = read_image(argv[1]).image;
        const std::size_t pixels = image.pixel_count();
        // The floor of any reader: a new image (fresh memory, a page fault per 4 KiB) filled
        // by a memory copy.
        const double fresh = bench::median_seconds(runs, [&] {
            Image copy(image.width(), image.height(), Image::Uninitialized{});
            std::memcpy(copy.values().data(), image.values().data(), image.value_count() * sizeof(float));
        });
        std::printf("new image + memcpy of its %.1f MB: %.2f ms\n\n", image.value_count() * 4 / 1e6, fresh * 1e3);
        std::printf("| step | format | MB of file | MP | median ms | median CPU ms | GB/s of file |\n"
                    "|---|---|---|---|---|---|---|\n");
        struct Case {
            const char* name;
            const char* ext;
            WriteOptions options;
        };
        const Case cases[] = {{"ppm-p3-hdr", "ppm", {}},
                              {"pfm", "pfm", {}},
                              {"rgbe", "hdr", {}}};
        for (const Case& c : cases) {
            if (!only.empty() && only.find("," + std::string(c.name) + ",") == std::string::npos) continue;
            const std::filesystem::path path = dir / (std::string("io_bench.") + c.ext);
            write_image(path, image, c.options);
            const std::vector<unsigned char> bytes = read_file(path);
            const std::size_t n = bytes.size();
            std::vector<unsigned char> copy(n);
            // A memory copy of the file's bytes into a buffer already touched (no page faults).
            row("memcpy", c.name, n, pixels,
                bench::median_timing(runs, [&] { std::memcpy(copy.data(), bytes.data(), n); }));
            row("decode (in memory)", c.name, n, pixels,
                bench::median_timing(runs, [&] { (void)decode_image(bytes, "bench", {}); }));
            row("read_image (file)", c.name, n, pixels,
                bench::median_timing(runs, [&] { (void)read_image(path); }));
            const Format& format = format_for_path(path);
            row("encode (discarding sink)", c.name, n, pixels, bench::median_timing(runs, [&] {
                    Null sink;
                    format.write(image, c.options, sink);
                }));
            row("write_image (file)", c.name, n, pixels,
                bench::median_timing(runs, [&] { write_image(path, image, c.options); }));
            std::filesystem::remove(path);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
