// SPDX-License-Identifier: MIT
// hdrtone_fast_math_bench [RUNS]: the std:: functions (and encode_srgb) against their
// core/fast_math.hpp versions on 25 M floats in memory, one thread, each a plain loop over the
// array as an operator writes it (and the in-place block versions over the whole array). Each run
// works in place on a copy of the input made before timing, so there are no page faults in it. std
// and fast runs alternate; each row gives ns per value as the median wall time and as the least CPU
// time (std::clock) of RUNS, as the machine is shared and CPU time is the steadier of the two.
// Whether the fast loops vectorise shows in the build with -fopt-info-vec-optimized, or in `objdump
// -d` of this program (mulps, mulpd, divpd).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "core/fast_math.hpp"
#include "hdrtone/color.hpp"

using namespace hdrtone;

namespace {

constexpr std::size_t value_count = 25'000'000;

struct Timing {
    std::vector<double> wall, cpu;
    double median_wall() {
        std::sort(wall.begin(), wall.end());
        return wall[wall.size() / 2];
    }
    double least_cpu() const { return *std::min_element(cpu.begin(), cpu.end()); }
};

// values = in, untimed, then f(values), timed: the wall and CPU seconds go to t.
template <typename F>
void time_in_place(const std::vector<float>& in, std::vector<float>& values, F f, Timing& t) {
    std::copy(in.begin(), in.end(), values.begin());
    const std::clock_t cpu0 = std::clock();
    const auto wall0 = std::chrono::steady_clock::now();
    f(std::span<float>(values));
    t.wall.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
    t.cpu.push_back(static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC);
}

// v = f(v) for every value, a plain loop as an operator writes it.
template <typename F>
auto per_value(F f) {
    return [f](std::span<float> values) {
        for (float& v : values) v = f(v);
    };
}

double checksum(const std::vector<float>& v) {
    double sum = 0;
    for (float x : v) sum += std::isfinite(x) ? x : 0.0f;
    return sum;
}

// A row: std_run against fast_run, each over a copy of in, runs times, alternating.
template <typename Std, typename Fast>
void compare(const char* name, const char* input, const std::vector<float>& in, int runs,
             Std std_run, Fast fast_run) {
    std::vector<float> out_std(in.size(), 0.0f), out_fast(in.size(), 0.0f);
    Timing s, f;
    for (int r = 0; r < runs; ++r) {
        time_in_place(in, out_std, std_run, s);
        time_in_place(in, out_fast, fast_run, f);
    }
    const double per_value = 1e9 / static_cast<double>(value_count);
    std::printf("| %s | %s | %.2f / %.2f | %.2f / %.2f | %.2fx | %.6g / %.6g |\n", name, input,
                s.median_wall() * per_value, s.least_cpu() * per_value, f.median_wall() * per_value,
                f.least_cpu() * per_value, s.least_cpu() / f.least_cpu(), checksum(out_std),
                checksum(out_fast));
}

}  // namespace

int main(int argc, char** argv) {
    const int runs = argc > 1 ? std::stoi(argv[1]) : 5;
    // Luminance-like values over 24 stops, values on [0, 1], and exponents of exp2.
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> stops(-12.0f, 12.0f), unit(0.0f, 1.0f),
        exponent(-20.0f, 20.0f);
    std::vector<float> hdr(value_count), ldr(value_count), exps(value_count);
    for (std::size_t i = 0; i < value_count; ++i) {
        hdr[i] = std::exp2(stops(rng));
        ldr[i] = unit(rng);
        exps[i] = exponent(rng);
    }
    const float inv_gamma = 1.0f / 2.2f;
    std::printf("%zu values, %d runs, one thread; ns per value: median wall / least CPU\n\n",
                value_count, runs);
    std::printf(
        "| function | input | std | fast | CPU speed-up | checksums "
        "|\n|---|---|---|---|---|---|\n");
    const auto std_pow = per_value([=](float x) { return std::pow(x, inv_gamma); });
    const auto std_srgb = per_value([](float v) { return encode_srgb(v); });
    compare("pow(x, 1/2.2)", "2^[-12, 12]", hdr, runs, std_pow,
            per_value([=](float x) { return fast_pow(x, inv_gamma); }));
    compare("pow(x, 1/2.2), fast_pow_in_place", "2^[-12, 12]", hdr, runs, std_pow,
            [=](std::span<float> v) { fast_pow_in_place(v, inv_gamma); });
    compare("sRGB encode", "[0, 1]", ldr, runs, std_srgb,
            per_value([](float v) { return fast_srgb_encode(v); }));
    compare("sRGB encode, fast_srgb_encode_in_place", "[0, 1]", ldr, runs, std_srgb,
            [](std::span<float> v) { fast_srgb_encode_in_place(v); });
    compare("log2", "2^[-12, 12]", hdr, runs, per_value([](float x) { return std::log2(x); }),
            per_value([](float x) { return fast_log2(x); }));
    compare("exp2", "[-20, 20]", exps, runs, per_value([](float x) { return std::exp2(x); }),
            per_value([](float x) { return fast_exp2(x); }));
    return 0;
}
