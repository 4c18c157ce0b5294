// SPDX-License-Identifier: MIT
#pragma once
// Timing helpers for the in-memory microbenchmarks: medians of several runs, in seconds.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace hdrtone::bench {

struct Times {
    double wall = 0;  // elapsed
    double cpu = 0;   // of every thread of the process (std::clock): steadier on a shared machine
};

template <typename F>
Times median_times(int runs, F f) {
    std::vector<double> wall, cpu;
    for (int i = 0; i < runs; ++i) {
        const auto start = std::chrono::steady_clock::now();
        const std::clock_t cpu_start = std::clock();
        f();
        cpu.push_back(static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
        wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(wall.begin(), wall.end());
    std::sort(cpu.begin(), cpu.end());
    return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

template <typename F>
double median_seconds(int runs, F f) {
    return median_times(runs, f).wall;
}

}  // namespace hdrtone::bench
