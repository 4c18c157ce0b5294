// SPDX-License-Identifier: MIT
// hdrtone_tmqi_bench [IMAGE] [RUNS]: times tmqi() on a 2048 x 1024 pair (2.1 MP): IMAGE (default
// the shared data's mpi_atrium_3.hdr) resized by nearest neighbour to 2048 x 1024, tone-mapped
// with reinhard02 and sRGB-encoded to 8 bits. Prints the median wall and CPU time at 1 and 2
// threads, and the score; then times tune_tmqi on reinhard02's key (budget 40).
// hdrtone_tmqi_bench --write HDR_OUT LDR_OUT [IMAGE]: writes that pair to files instead.
// hdrtone_tmqi_bench --score HDR LDR: reads a pair and prints Q S N (time the whole process).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_util.hpp"
#include "hdrtone/auto_tune.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"
#include "hdrtone/tmo/reinhard02.hpp"
#include "hdrtone/tmqi.hpp"

using namespace hdrtone;

namespace {

constexpr int width = 2048, height = 1024;

Image resized(const Image& in) {
    Image out(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const auto p = in.at(x * in.width() / width, y * in.height() / height);
            for (int c = 0; c < 3; ++c) out.at(x, y)[c] = p[c];
        }
    return out;
}

Image tone_mapped(const Image& hdr) {
    Image ldr = tmo::reinhard02(hdr);
    for (float& v : ldr.values()) v = encode_srgb(std::clamp(v, 0.0f, 1.0f));
    const auto codes = quantise_8bit(ldr);
    for (std::size_t i = 0; i < codes.size(); ++i) ldr.values()[i] = codes[i] / 255.0f;
    return ldr;
}

std::string default_image() {
    const char* data = std::getenv("HDRTONE_DATA");
    return std::string(data ? data : HDRTONE_BENCH_DATA) + "/hdr/mpi_atrium_3.hdr";
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string first = argc > 1 ? argv[1] : "";
        if (first == "--score" && argc == 4) {
            using clock = std::chrono::steady_clock;
            const auto t0 = clock::now();
            const Image hdr = read_image(argv[2]).image;
            const auto t1 = clock::now();
            const Image ldr = read_image(argv[3]).image;
            const auto t2 = clock::now();
            const TmqiResult r = tmqi(hdr, ldr);
            const auto t3 = clock::now();
            auto ms = [](auto a, auto b) {
                return 1e3 * std::chrono::duration<double>(b - a).count();
            };
            std::printf("Q %.6f S %.6f N %.6f (read HDR %.1f ms, read LDR %.1f ms, tmqi %.1f ms)\n",
                        r.q, r.s, r.n, ms(t0, t1), ms(t1, t2), ms(t2, t3));
            return 0;
        }
        if (first == "--write" && argc >= 4) {
            const Image hdr = resized(read_image(argc > 4 ? argv[4] : default_image()).image);
            write_image(argv[2], hdr);
            WriteOptions options;
            options.range = Range::ldr;
            write_image(argv[3], tone_mapped(hdr), options);
            return 0;
        }
        const Image hdr = resized(read_image(argc > 1 ? argv[1] : default_image()).image);
        const int runs = argc > 2 ? std::atoi(argv[2]) : 7;
        const Image ldr = tone_mapped(hdr);
        TmqiResult r;
        for (int threads : {1, 2}) {
            set_thread_limit(threads);
            const bench::Timing t = bench::median_timing(runs, [&] { r = tmqi(hdr, ldr); });
            std::printf("tmqi 2048x1024, %d thread(s): wall %.1f ms, cpu %.1f ms\n", threads,
                        1e3 * t.wall, 1e3 * t.cpu);
        }
        std::printf("Q %.6f S %.6f N %.6f\n", r.q, r.s, r.n);

        // --auto's search: reinhard02's key on the 500k-pixel proxy, 40 evaluations.
        set_thread_limit(0);
        const std::vector<TuneParam> box{{.min = 0.02, .max = 1.0, .start = 0.18, .log_scale = true}};
        const LdrRenderer render = [](const Image& proxy, std::span<const double> v) {
            tmo::Reinhard02Params params;
            params.key = static_cast<float>(v[0]);
            Image out = tmo::reinhard02(proxy, params);
            for (float& x : out.values()) x = encode_srgb(std::clamp(x, 0.0f, 1.0f));
            return quantise_8bit(out);
        };
        TmqiTuneResult tuned;
        const bench::Timing t = bench::median_timing(3, [&] { tuned = tune_tmqi(hdr, box, render, 40); });
        std::printf("tune_tmqi reinhard02 key, budget 40, proxy %dx%d: wall %.1f ms, cpu %.1f ms; "
                    "key %.4f Q %.6f (start 0.18: Q %.6f), %d evaluations\n",
                    tuned.proxy_width, tuned.proxy_height, 1e3 * t.wall, 1e3 * t.cpu, tuned.values[0],
                    tuned.best.q, tuned.start.q, tuned.evaluations);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hdrtone_tmqi_bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
