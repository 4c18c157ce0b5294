// SPDX-License-Identifier: MIT
#include "core/select.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

float kth_smallest(std::span<const float> values, std::size_t k) {
    // Radix selection on an order-preserving 32-bit key of the float: a histogram of the top 16
    // bits (per-chunk counts, added in chunk order: exact integers, so thread-independent),
    // then nth_element over the values of the one bucket that holds rank k. Two parallel passes
    // instead of a serial nth_element over a copy.
    auto key = [](float v) {
        const auto b = std::bit_cast<std::uint32_t>(v);
        return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
    };
    constexpr int bins = 1 << 16;
    const std::size_t n = values.size();
    const int chunks = static_cast<int>(std::clamp<std::size_t>(n / 65536, 1, 64));
    std::vector<std::vector<std::uint32_t>> hist(chunks);
    parallel_for(chunks, [&](int c) {
        hist[c].assign(bins, 0);
        const std::size_t b = n * c / chunks, e = n * (c + 1) / chunks;
        for (std::size_t i = b; i < e; ++i) ++hist[c][key(values[i]) >> 16];
    });
    std::size_t below = 0;
    std::uint32_t bucket = 0;
    for (; bucket < static_cast<std::uint32_t>(bins); ++bucket) {
        std::size_t count = 0;
        for (const auto& h : hist) count += h[bucket];
        if (below + count > k) break;
        below += count;
    }
    std::vector<float> in_bucket;
    for (float v : values)
        if ((key(v) >> 16) == bucket) in_bucket.push_back(v);
    const std::size_t r = k - below;
    std::nth_element(in_bucket.begin(), in_bucket.begin() + static_cast<long>(r), in_bucket.end());
    return in_bucket[r];
}

float quantile(std::span<const float> values, double q) {
    const double rank = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
    return kth_smallest(values, static_cast<std::size_t>(rank));
}

}  // namespace hdrtone
