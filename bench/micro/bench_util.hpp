// SPDX-License-Identifier: MIT
#pragma once
// Timing helpers for the in-memory microbenchmarks: the median of several runs, in seconds.

#include <algorithm>
#include <chrono>
#include <ctime>
#include <vector>

namespace hdrtone::bench {

// Wall and CPU time (of the whole process, every thread: std::clock) of one run, each the
// median of `runs`. On a machine shared with other work the wall time includes waiting for a
// core; CPU time does not.
struct Timing {
    double wall = 0;
    double cpu = 0;
};

// The medians of f(), with setup() run untimed before each run.
template <typename Setup, typename F>
Timing median_timing(int runs, Setup setup, F f) {
    std::vector<double> wall, cpu;
    for (int i = 0; i < runs; ++i) {
        setup();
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
Timing median_timing(int runs, F f) {
    return median_timing(runs, [] {}, f);
}

template <typename Setup, typename F>
double median_seconds(int runs, Setup setup, F f) {
    return median_timing(runs, setup, f).wall;
}

template <typename F>
double median_seconds(int runs, F f) {
    return median_timing(runs, f).wall;
}

}  // namespace hdrtone::bench
