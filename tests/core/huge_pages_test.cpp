// SPDX-License-Identifier: MIT
#include "core/huge_pages.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace hdrtone {
namespace {

using HugeVector = std::vector<float, detail::HugePageAllocator<float>>;

TEST(HugePages, BigBlocksAreAlignedAndHoldTheirValues) {
    const std::size_t n = 5 * detail::huge_page_bytes / sizeof(float) + 7;  // above the threshold
    HugeVector v(n);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % detail::huge_page_bytes, 0u);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<float>(i % 1000);
    HugeVector copy = v;
    copy.resize(2 * n);  // reallocation: the old block is freed by the same path
    for (std::size_t i = 0; i < n; i += 4099) ASSERT_EQ(copy[i], static_cast<float>(i % 1000)) << "at " << i;
}

TEST(HugePages, SmallBlocksTakeTheOrdinaryPath) {
    HugeVector v(1000, 2.5f);
    v.push_back(1.0f);
    EXPECT_EQ(v.size(), 1001u);
    EXPECT_EQ(v[999], 2.5f);
    EXPECT_EQ(v.back(), 1.0f);
}

}  // namespace
}  // namespace hdrtone
