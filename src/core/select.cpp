// SPDX-License-Identifier: MIT
#include "core/select.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

void kth_smallest(std::span<const float> values, std::span<const std::size_t> ks, std::span<float> out) {
    // Radix selection on an order-preserving 32-bit key of the float: a histogram of the top 16
    // bits (per-chunk counts, added in chunk order: exact integers, so thread-independent),
    // then nth_element over the values of the bucket that holds each rank. Two passes for all
    // the ranks instead of a serial nth_element over a copy per rank.
    auto key = [](float v) {
        const auto b = std::bit_cast<std::uint32_t>(v);
        return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
    };
    constexpr int bins = 1 << 16;
    const std::size_t n = values.size();
    // A chunk per thread at most (at least 256 Ki values each): each zero-fills a 256 KiB
    // histogram. The counts are exact integers, so the result does not depend on the split.
    const int chunks = static_cast<int>(
        std::clamp<std::size_t>(n / (std::size_t{1} << 18), 1, static_cast<std::size_t>(std::max(1, thread_limit()))));
    std::vector<std::vector<std::uint32_t>> hist(chunks);
    parallel_for(chunks, [&](int c) {
        hist[c].assign(bins, 0);
        const std::size_t b = n * c / chunks, e = n * (c + 1) / chunks;
        for (std::size_t i = b; i < e; ++i) ++hist[c][key(values[i]) >> 16];
    });
    std::vector<std::uint64_t> total(hist[0].begin(), hist[0].end());
    for (int c = 1; c < chunks; ++c)
        for (int b = 0; b < bins; ++b) total[b] += hist[c][b];
    // The bucket of each rank and the count below it.
    std::vector<std::uint32_t> bucket(ks.size());
    std::vector<std::size_t> below(ks.size());
    for (std::size_t j = 0; j < ks.size(); ++j) {
        std::size_t under = 0;
        std::uint32_t b = 0;
        for (; b < static_cast<std::uint32_t>(bins); ++b) {
            if (under + total[b] > ks[j]) break;
            under += total[b];
        }
        bucket[j] = b;
        below[j] = under;
    }
    // The values of every bucket wanted, in one pass, in their order in `values`.
    std::vector<std::uint32_t> wanted(bucket);
    std::sort(wanted.begin(), wanted.end());
    wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
    // Collected per chunk in parallel, then joined in chunk order (the k-th value does not
    // depend on the order anyway).
    std::vector<std::vector<std::vector<float>>> parts(chunks, std::vector<std::vector<float>>(wanted.size()));
    parallel_for(chunks, [&](int c) {
        const std::size_t b0 = n * c / chunks, e = n * (c + 1) / chunks;
        for (std::size_t i = b0; i < e; ++i) {
            const std::uint32_t b = key(values[i]) >> 16;
            for (std::size_t w = 0; w < wanted.size(); ++w)
                if (b == wanted[w]) parts[c][w].push_back(values[i]);
        }
    });
    std::vector<std::vector<float>> in_bucket(wanted.size());
    for (const auto& part : parts)
        for (std::size_t w = 0; w < wanted.size(); ++w)
            in_bucket[w].insert(in_bucket[w].end(), part[w].begin(), part[w].end());
    for (std::size_t j = 0; j < ks.size(); ++j) {
        std::vector<float> vs = in_bucket[std::lower_bound(wanted.begin(), wanted.end(), bucket[j]) - wanted.begin()];
        const std::size_t r = ks[j] - below[j];
        std::nth_element(vs.begin(), vs.begin() + static_cast<long>(r), vs.end());
        out[j] = vs[r];
    }
}

float kth_smallest(std::span<const float> values, std::size_t k) {
    float v = 0;
    kth_smallest(values, std::span<const std::size_t>(&k, 1), std::span<float>(&v, 1));
    return v;
}

namespace {

std::size_t quantile_rank(std::size_t size, double q) {
    return static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(size - 1));
}

}  // namespace

float quantile(std::span<const float> values, double q) {
    return kth_smallest(values, quantile_rank(values.size(), q));
}

void quantiles(std::span<const float> values, std::span<const double> qs, std::span<float> out) {
    std::vector<std::size_t> ks(qs.size());
    for (std::size_t j = 0; j < qs.size(); ++j) ks[j] = quantile_rank(values.size(), qs[j]);
    kth_smallest(values, ks, out);
}

}  // namespace hdrtone
