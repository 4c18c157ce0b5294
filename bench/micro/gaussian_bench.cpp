// SPDX-License-Identifier: MIT
// hdrtone_gaussian_bench [IMAGE] [RUNS]: times gaussian_blur on a 4096 x 2048 plane (8.4 MP) at
// the nine sigmas of reinhard02 --local (sigma = sqrt((0.25 * 1.6^i)^2 + 1/12), i = 0..8), with
// 1 and 2 threads. The plane is the luminance of IMAGE tiled with mirrored seams, or without
// IMAGE a synthetic HDR pattern. out and scratch are reused as reinhard02 does, so the timings
// leave out first-touch page faults. Prints a Markdown row per sigma: median wall ms, wall and
// CPU (all threads) ns per pixel.

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "core/gaussian.hpp"
#include "tmo/color_transfer.hpp"
#include "hdrtone/io.hpp"
#include "hdrtone/parallel.hpp"

using namespace hdrtone;

namespace {

constexpr int width = 4096, height = 2048;

// Smooth gradients over four decades plus a per-pixel hash, so no region is constant.
std::vector<float> pattern_plane() {
    std::vector<float> plane(static_cast<std::size_t>(width) * height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const unsigned hash =
                (static_cast<unsigned>(x) * 73856093u) ^ (static_cast<unsigned>(y) * 19349663u);
            const double smooth = 2.0 * std::sin(x * 0.003) * std::cos(y * 0.005);
            plane[static_cast<std::size_t>(y) * width + x] =
                static_cast<float>(std::pow(10.0, smooth) * (1.0 + 0.2 * (hash % 1024) / 1024.0));
        }
    }
    return plane;
}

std::vector<float> image_plane(const char* path) {
    const Image image = read_image(path).image;
    const std::vector<float> lum = luminance_plane(image);
    std::vector<float> plane(static_cast<std::size_t>(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            plane[static_cast<std::size_t>(y) * width + x] =
                lum[static_cast<std::size_t>(mirror_index(y, image.height())) * image.width() +
                    mirror_index(x, image.width())];
    return plane;
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 2 ? std::stoi(argv[2]) : 5;
    try {
        const std::vector<float> plane = argc > 1 ? image_plane(argv[1]) : pattern_plane();
        Plane out, scratch;
        gaussian_blur(plane, width, height, 1.0, out, scratch);  // touch out and scratch once
        const double pixels = static_cast<double>(plane.size());
        std::printf(
            "| sigma | threads | median ms | ns per pixel | CPU ns per pixel |\n"
            "|---|---|---|---|---|\n");
        for (int threads : {1, 2}) {
            set_thread_limit(threads);
            bench::Timing total{0, 0};
            for (int i = 0; i <= 8; ++i) {
                const double s = 0.25 * std::pow(1.6, i);
                const double sigma = std::sqrt(s * s + 1.0 / 12.0);
                const bench::Timing t = bench::median_timing(
                    runs, [&] { gaussian_blur(plane, width, height, sigma, out, scratch); });
                total.wall += t.wall, total.cpu += t.cpu;
                std::printf("| %.3f | %d | %.1f | %.2f | %.2f |\n", sigma, threads, t.wall * 1e3,
                            t.wall * 1e9 / pixels, t.cpu * 1e9 / pixels);
            }
            std::printf("| all 9 | %d | %.1f | %.2f (mean %.2f) | %.2f |\n", threads,
                        total.wall * 1e3, total.wall * 1e9 / pixels, total.wall * 1e9 / pixels / 9,
                        total.cpu * 1e9 / pixels);
        }
        set_thread_limit(0);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
