// SPDX-License-Identifier: MIT
// hdrtone_deflate_bench FILE [RUNS]: zlib_compress at levels 1 and 6 (with every thread and
// with one) and zlib_decompress of the file's bytes, in memory; the median of RUNS (default 5)
// of each. bench/deflate_speed.sh runs it next to Python's zlib on the same files.
// Prints per level and thread count the compressed size and the MB/s (of uncompressed bytes,
// wall and CPU) of compression and decompression.

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include "bench_util.hpp"
#include "hdrtone/parallel.hpp"
#include "io/deflate.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: hdrtone_deflate_bench FILE [RUNS]\n");
        return 2;
    }
    const int runs = argc > 2 ? std::atoi(argv[2]) : 5;
    std::ifstream f(argv[1], std::ios::binary);
    const std::vector<unsigned char> data((std::istreambuf_iterator<char>(f)),
                                          std::istreambuf_iterator<char>());
    if (data.empty()) {
        std::fprintf(stderr, "cannot read %s\n", argv[1]);
        return 1;
    }
    const double mb = static_cast<double>(data.size()) / 1e6;
    const int all = hdrtone::thread_limit();
    std::vector<unsigned char> out(data.size());
    for (int level : {1, 6}) {
        for (int threads : {all, 1}) {
            hdrtone::set_thread_limit(threads);
            std::vector<unsigned char> z;
            const auto c = hdrtone::bench::median_timing(
                runs, [&] { z = hdrtone::io::zlib_compress(data, level); });
            // Into a reused buffer, and into a new one (as Python's zlib.decompress returns).
            const auto d = hdrtone::bench::median_timing(
                runs, [&] { hdrtone::io::zlib_decompress_into(z, out); });
            const auto dn = hdrtone::bench::median_timing(
                runs, [&] { (void)hdrtone::io::zlib_decompress(z, data.size()); });
            if (out != data) {
                std::fprintf(stderr, "round trip failed at level %d\n", level);
                return 1;
            }
            std::printf("hdrtone level %d threads %d: size %zu (%.2f%%), compress %.1f MB/s wall "
                        "%.1f MB/s cpu, decompress %.1f MB/s wall %.1f MB/s cpu, into a new buffer "
                        "%.1f MB/s wall %.1f MB/s cpu\n",
                        level, threads, z.size(), 100.0 * static_cast<double>(z.size()) / static_cast<double>(data.size()),
                        mb / c.wall, mb / c.cpu, mb / d.wall, mb / d.cpu, mb / dn.wall,
                        mb / dn.cpu);
        }
    }
    return 0;
}
