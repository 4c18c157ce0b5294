// SPDX-License-Identifier: MIT
// hdrtone_exr_to_pfm IN.exr OUT.pfm [THREADS]: the whole-process EXR -> PFM conversion the CLI
// will do once EXR is in the format table (read the file, io::read_exr, write_image), for
// bench/exr_speed.sh to time against ImageMagick and pfstools before that.

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "hdrtone/error.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "io/exr.hpp"

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: hdrtone_exr_to_pfm IN.exr OUT.pfm [THREADS]\n");
        return 2;
    }
    if (argc > 3) hdrtone::set_thread_limit(std::atoi(argv[3]));
    try {
        using clock = std::chrono::steady_clock;
        const auto t0 = clock::now();
        const auto bytes = hdrtone::read_file(argv[1]);
        const auto t1 = clock::now();
        const auto loaded = hdrtone::io::read_exr(bytes, argv[1], {});
        const auto t2 = clock::now();
        hdrtone::write_image(argv[2], loaded.image);
        const auto t3 = clock::now();
        if (std::getenv("HDRTONE_BENCH_VERBOSE")) {
            auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
            std::fprintf(stderr, "read file %.0f ms, decode %.0f ms, write PFM %.0f ms\n", ms(t1 - t0), ms(t2 - t1), ms(t3 - t2));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hdrtone_exr_to_pfm: %s\n", e.what());
        return 1;
    }
    return 0;
}
