// SPDX-License-Identifier: MIT
#pragma once
// Timing helpers for the in-memory microbenchmarks: the median of several runs, in seconds.

#include <algorithm>
#include <chrono>
#include <vector>

namespace hdrtone::bench {

// The median time of f(), with setup() run untimed before each run.
template <typename Setup, typename F>
double median_seconds(int runs, Setup setup, F f) {
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) {
        setup();
        const auto start = std::chrono::steady_clock::now();
        f();
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

template <typename F>
double median_seconds(int runs, F f) {
    return median_seconds(runs, [] {}, f);
}

}  // namespace hdrtone::bench
