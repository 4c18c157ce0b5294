// SPDX-License-Identifier: MIT
// PIZ's wavelet: against the pair formulas of the Technical Introduction written out here,
// lossless round trips of every plane size up to 33x33 in both variants, strided planes.

#include "io/exr_wavelet.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "io/exr_codec.hpp"

namespace {

using hdrtone::io::exr::CodecError;
using hdrtone::io::exr::wavelet_decode;
using hdrtone::io::exr::wavelet_encode;

// The 14-bit pair: average and difference of signed 16-bit values.
void enc14(std::uint16_t a, std::uint16_t b, std::uint16_t& l, std::uint16_t& h) {
    const int as = static_cast<std::int16_t>(a), bs = static_cast<std::int16_t>(b);
    l = static_cast<std::uint16_t>((as + bs) >> 1);
    h = static_cast<std::uint16_t>(as - bs);
}
// The 16-bit pair, modulo 2^16 with an offset of 2^15.
void enc16(std::uint16_t a, std::uint16_t b, std::uint16_t& l, std::uint16_t& h) {
    const int ao = (a + 32768) % 65536;
    int m = (ao + b) / 2;
    const int d = ao - b;
    if (d < 0) m = (m + 32768) % 65536;
    l = static_cast<std::uint16_t>(m);
    h = static_cast<std::uint16_t>((d + 65536) % 65536);
}

// One 2x2 square: rows first, then columns.
std::vector<std::uint16_t> square(std::vector<std::uint16_t> v, bool w14) {
    auto e = w14 ? enc14 : enc16;
    std::uint16_t i00, i01, i10, i11;
    e(v[0], v[1], i00, i01);
    e(v[2], v[3], i10, i11);
    e(i00, i10, v[0], v[2]);
    e(i01, i11, v[1], v[3]);
    return v;
}

TEST(ExrWavelet, TwoByTwoMatchesThePairFormulas) {
    std::mt19937 rng(1);
    for (int trial = 0; trial < 20000; ++trial) {
        const bool w14 = trial % 2 == 0;
        std::uniform_int_distribution<int> d(0, w14 ? (1 << 14) - 1 : 65535);
        std::vector<std::uint16_t> v(4);
        for (auto& x : v) x = static_cast<std::uint16_t>(d(rng));
        const std::uint16_t max_value = w14 ? (1 << 14) - 1 : 65535;
        std::vector<std::uint16_t> got = v;
        wavelet_encode(got, 0, 2, 1, 2, 2, max_value);
        ASSERT_EQ(got, square(v, w14)) << "trial " << trial;
        wavelet_decode(got, 0, 2, 1, 2, 2, max_value);
        ASSERT_EQ(got, v) << "trial " << trial;
    }
}

TEST(ExrWavelet, ThreeByThreeTransformsTheOddRowAndColumnOneWay) {
    // Level 1 on a 3x3 plane: the top-left square, then column 2 (rows 0, 1) vertically, then
    // row 2 (columns 0, 1) horizontally; word (2, 2) is untouched.
    std::vector<std::uint16_t> v = {10, 20, 30, 40, 50, 60, 70, 80, 90};
    std::vector<std::uint16_t> got = v;
    wavelet_encode(got, 0, 3, 1, 3, 3, 100);
    const std::vector<std::uint16_t> sq = square({10, 20, 40, 50}, true);
    std::uint16_t l, h;
    EXPECT_EQ(got[0], sq[0]);
    EXPECT_EQ(got[1], sq[1]);
    EXPECT_EQ(got[3], sq[2]);
    EXPECT_EQ(got[4], sq[3]);
    enc14(30, 60, l, h);
    EXPECT_EQ(got[2], l);
    EXPECT_EQ(got[5], h);
    enc14(70, 80, l, h);
    EXPECT_EQ(got[6], l);
    EXPECT_EQ(got[7], h);
    EXPECT_EQ(got[8], 90);
}

TEST(ExrWavelet, ConstantPlaneLeavesOnlyTheAverage) {
    // 14-bit variant: the differences of equal values are 0 (the 16-bit one offsets them).
    for (std::uint16_t c : {std::uint16_t{7}, std::uint16_t{16000}}) {
        std::vector<std::uint16_t> v(16 * 16, c);
        wavelet_encode(v, 0, 16, 1, 16, 16, c);
        EXPECT_EQ(v[0], c);
        std::size_t nonzero = 0;
        for (std::size_t i = 1; i < v.size(); ++i) nonzero += v[i] != 0;
        EXPECT_EQ(nonzero, 0u) << "constant " << c;
    }
}

TEST(ExrWavelet, RoundTripEverySizeBothVariants) {
    std::mt19937 rng(2);
    for (std::size_t nx = 1; nx <= 33; ++nx) {
        for (std::size_t ny = 1; ny <= 33; ++ny) {
            for (int variant = 0; variant < 2; ++variant) {
                const int top = variant == 0 ? (1 << 14) - 1 : 65535;
                std::uniform_int_distribution<int> d(0, top);
                std::vector<std::uint16_t> v(nx * ny);
                for (auto& x : v) x = static_cast<std::uint16_t>(d(rng));
                std::vector<std::uint16_t> w = v;
                wavelet_encode(w, 0, nx, 1, ny, nx, static_cast<std::uint16_t>(top));
                if (nx >= 2 && ny >= 2) {
                    ASSERT_NE(w, v) << nx << "x" << ny;
                }
                wavelet_decode(w, 0, nx, 1, ny, nx, static_cast<std::uint16_t>(top));
                ASSERT_EQ(w, v) << nx << "x" << ny << " variant " << variant;
            }
        }
    }
}

TEST(ExrWavelet, InterleavedPlanesStaySeparate) {
    // Two words per sample (FLOAT in PIZ): each word offset is its own plane.
    std::mt19937 rng(3);
    const std::size_t nx = 13, ny = 9;
    std::vector<std::uint16_t> v(2 * nx * ny);
    for (auto& x : v) x = static_cast<std::uint16_t>(rng());
    std::vector<std::uint16_t> w = v;
    wavelet_encode(w, 0, nx, 2, ny, 2 * nx, 65535);
    for (std::size_t i = 1; i < w.size(); i += 2) ASSERT_EQ(w[i], v[i]) << "odd word " << i;
    wavelet_encode(w, 1, nx, 2, ny, 2 * nx, 65535);
    wavelet_decode(w, 1, nx, 2, ny, 2 * nx, 65535);
    wavelet_decode(w, 0, nx, 2, ny, 2 * nx, 65535);
    EXPECT_EQ(w, v);
}

TEST(ExrWavelet, PlaneOutsideTheBufferThrows) {
    std::vector<std::uint16_t> v(100);
    EXPECT_THROW(wavelet_decode(v, 0, 11, 1, 10, 10, 5), CodecError);
    EXPECT_THROW(wavelet_decode(v, 1, 10, 1, 10, 10, 5), CodecError);
    EXPECT_THROW(wavelet_encode(v, 0, 10, 2, 10, 10, 5), CodecError);
    EXPECT_THROW(wavelet_decode(v, 0, 10, 1, 10, ~std::size_t{0} / 2, 5), CodecError);
    EXPECT_NO_THROW(wavelet_decode(v, 0, 10, 1, 10, 10, 5));
    EXPECT_NO_THROW(wavelet_decode(v, 0, 0, 1, 10, 10, 5));
}

}  // namespace
