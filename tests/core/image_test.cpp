// SPDX-License-Identifier: MIT
#include "hdrtone/image.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace hdrtone {
namespace {

TEST(Image, IsZeroFilledInterleavedRowMajor) {
    Image img(4, 3);
    EXPECT_EQ(img.width(), 4);
    EXPECT_EQ(img.height(), 3);
    EXPECT_EQ(img.pixel_count(), 12u);
    ASSERT_EQ(img.values().size(), 36u);
    for (float v : img.values()) EXPECT_EQ(v, 0.0f);
    img.at(1, 2)[2] = 5.0f;  // blue of pixel (1, 2)
    EXPECT_EQ(img.values()[(2 * 4 + 1) * 3 + 2], 5.0f);
    EXPECT_EQ(img.row(2).size(), 12u);
    EXPECT_EQ(img.row(2)[3 + 2], 5.0f);
}

TEST(Image, CopiesDeeplyAndMovesCheaply) {
    Image a(2, 2);
    a.at(0, 0)[0] = 1.0f;
    Image b = a;
    b.at(0, 0)[0] = 2.0f;
    EXPECT_EQ(a.at(0, 0)[0], 1.0f);
    const float* data = b.values().data();
    Image c = std::move(b);
    EXPECT_EQ(c.values().data(), data);
}

TEST(Image, RejectsNegativeSizes) { EXPECT_THROW(Image(-1, 3), std::invalid_argument); }

}  // namespace
}  // namespace hdrtone
