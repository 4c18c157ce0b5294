// SPDX-License-Identifier: MIT
// Order statistics (src/core/select.hpp) against std::nth_element.

#include "core/select.hpp"

#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace hdrtone {
namespace {

TEST(Select, KthSmallestMatchesNthElement) {
    std::mt19937 rng(12);
    std::normal_distribution<float> d(0, 3);
    for (std::size_t n : {1u, 2u, 7u, 1000u, 300000u}) {
        std::vector<float> v(n);
        for (auto& x : v) x = d(rng);
        if (n > 10) {
            for (std::size_t i = 0; i < n / 3; ++i) v[i] = 0.25f;  // many equal values
            v[1] = -0.0f;
            v[2] = 1e-30f;
            v[3] = -1e-30f;
        }
        for (std::size_t k : {std::size_t{0}, n / 1000, n / 3, n / 2, n - 1 - n / 200, n - 1}) {
            auto sorted = v;
            std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k), sorted.end());
            ASSERT_EQ(kth_smallest(v, k), sorted[k]) << "n " << n << " k " << k;
        }
    }
}

TEST(Select, SeveralRanksAtOnceMatchNthElement) {
    // Ranks in different buckets, two in one bucket (the many equal values), and a rank given
    // twice: each result is nth_element's.
    std::mt19937 rng(5);
    std::lognormal_distribution<float> d(0, 2);
    std::vector<float> v(200000);
    for (auto& x : v) x = d(rng);
    for (std::size_t i = 0; i < v.size(); i += 4) v[i] = 1.0f;  // the median: ranks 37.5 % to 62.5 %
    const std::vector<std::size_t> ks{v.size() / 100, v.size() / 2, v.size() / 2 + 7, v.size() - 1, v.size() / 100};
    std::vector<float> got(ks.size());
    kth_smallest(v, ks, got);
    for (std::size_t j = 0; j < ks.size(); ++j) {
        auto sorted = v;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(ks[j]), sorted.end());
        EXPECT_EQ(got[j], sorted[ks[j]]) << "rank " << ks[j];
    }
    EXPECT_EQ(got[1], 1.0f);
    EXPECT_EQ(got[2], 1.0f);
}

TEST(Select, QuantileIsTheRankOfFloorQTimesNMinusOne) {
    std::vector<float> v(101);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(100 - i);  // 100 .. 0
    EXPECT_EQ(quantile(v, 0.0), 0.0f);
    EXPECT_EQ(quantile(v, 1.0), 100.0f);
    EXPECT_EQ(quantile(v, 0.995), 99.0f);  // floor(99.5)
    EXPECT_EQ(quantile(v, 0.5), 50.0f);
    EXPECT_EQ(quantile(std::vector<float>{7.0f}, 0.3), 7.0f);
}

}  // namespace
}  // namespace hdrtone
