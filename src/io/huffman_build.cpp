// SPDX-License-Identifier: MIT
#include "io/huffman_build.hpp"

#include <algorithm>
#include <array>

#include "io/deflate_tables.hpp"

namespace hdrtone::io::deflate {

void limited_lengths(std::span<const std::uint32_t> freq, int limit,
                     std::span<std::uint8_t> lengths) {
    constexpr int max_symbols = literal_length_symbols;
    const int n = static_cast<int>(freq.size());
    std::fill(lengths.begin(), lengths.end(), std::uint8_t{0});

    // Used symbols by increasing frequency (ties by symbol, so the result is deterministic).
    std::array<std::uint16_t, max_symbols> leaf{};
    std::array<std::uint32_t, 2 * max_symbols> weight{};
    int m = 0;
    for (int s = 0; s < n; ++s)
        if (freq[s] != 0) leaf[m++] = static_cast<std::uint16_t>(s);
    // A lone code still needs one bit, and an empty code gets two dummies (as zlib does).
    for (int s = 0; m < 2 && s < n; ++s)
        if (freq[s] == 0) leaf[m++] = static_cast<std::uint16_t>(s);
    std::sort(leaf.begin(), leaf.begin() + m, [&](std::uint16_t a, std::uint16_t b) {
        return freq[a] != freq[b] ? freq[a] < freq[b] : a < b;
    });

    // Huffman's algorithm with two queues: the sorted leaves 0..m-1 and the merged nodes
    // m..2m-2, which are created in order of non-decreasing weight.
    std::array<std::uint16_t, 2 * max_symbols> parent{};
    for (int i = 0; i < m; ++i) weight[i] = std::max<std::uint32_t>(freq[leaf[i]], 1);
    int next_leaf = 0, next_node = m;
    auto take = [&](int created) {
        if (next_leaf < m && (next_node >= created || weight[next_leaf] <= weight[next_node]))
            return next_leaf++;
        return next_node++;
    };
    for (int created = m; created < 2 * m - 1; ++created) {
        const int a = take(created), b = take(created);
        weight[created] = weight[a] + weight[b];
        parent[a] = parent[b] = static_cast<std::uint16_t>(created);
    }
    std::array<std::uint8_t, 2 * max_symbols> depth{};
    std::array<int, 64> count{};
    for (int i = 2 * m - 3; i >= 0; --i) {
        depth[i] = static_cast<std::uint8_t>(depth[parent[i]] + 1);
        if (i < m) ++count[std::min<int>(depth[i], limit)];
    }

    // Length limiting: clamping deep leaves to `limit` over-subscribes the code; each step
    // removes one code of length `limit` and splits a shorter leaf into two one bit longer,
    // which lowers the Kraft sum by one unit of 2^-limit and keeps the number of codes.
    std::uint64_t kraft = 0;
    for (int len = 1; len <= limit; ++len) kraft += std::uint64_t(count[len]) << (limit - len);
    while (kraft > (std::uint64_t{1} << limit)) {
        --count[limit];
        for (int len = limit - 1; len > 0; --len) {
            if (count[len] != 0) {
                --count[len];
                count[len + 1] += 2;
                break;
            }
        }
        --kraft;
    }
    // The most frequent symbols (at the end of `leaf`) get the shortest lengths.
    int i = m - 1;
    for (int len = 1; len <= limit; ++len)
        for (int k = 0; k < count[len]; ++k) lengths[leaf[i--]] = static_cast<std::uint8_t>(len);
}

void canonical_codes(std::span<const std::uint8_t> lengths, std::span<std::uint16_t> codes) {
    std::array<std::uint32_t, max_bits + 1> count{}, next{};
    for (std::uint8_t l : lengths) ++count[l];
    count[0] = 0;
    std::uint32_t code = 0;
    for (int len = 1; len <= max_bits; ++len) {
        code = (code + count[len - 1]) << 1;
        next[len] = code;
    }
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const int len = lengths[s];
        std::uint32_t c = len == 0 ? 0 : next[len]++, reversed = 0;
        for (int k = 0; k < len; ++k) reversed |= ((c >> k) & 1) << (len - 1 - k);
        codes[s] = static_cast<std::uint16_t>(reversed);
    }
}

}  // namespace hdrtone::io::deflate
