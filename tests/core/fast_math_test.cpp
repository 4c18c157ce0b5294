// SPDX-License-Identifier: MIT
// core/fast_math.hpp against the double-precision std:: functions: every float of the ranges
// that matter most and a fixed stride of bit patterns elsewhere, checked against the error
// bounds the header states, then the special values it documents. The fast functions run in
// plain loops over arrays, as the operators call them, so it is the vectorised code that is
// checked.

#include "core/fast_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iostream>
#include <limits>
#include <ostream>
#include <random>
#include <vector>

#include "hdrtone/color.hpp"

namespace hdrtone {
namespace {

constexpr float inf = std::numeric_limits<float>::infinity();
constexpr float nan = std::numeric_limits<float>::quiet_NaN();
constexpr float max_float = std::numeric_limits<float>::max();
constexpr float min_subnormal = std::numeric_limits<float>::denorm_min();

std::uint32_t bits_of(float x) { return std::bit_cast<std::uint32_t>(x); }

// |got - exact| in units of the float spacing at exact (2^-149 for subnormal results). A result
// that overflows is right as inf: from 2^128 - 2^103 up, exact rounds to inf.
double ulp_error(float got, double exact) {
    const double magnitude = std::abs(exact);
    if (std::isinf(got) && magnitude >= 0x1p128 - 0x1p103 && (got > 0) == (exact > 0)) return 0;
    if (magnitude < 0x1p-126) return std::abs(got - exact) / 0x1p-149;
    int exponent = 0;
    std::frexp(magnitude, &exponent);  // magnitude in [2^(exponent-1), 2^exponent)
    return std::abs(got - exact) / std::ldexp(1.0, exponent - 24);
}

struct Worst {
    double ulp = 0;
    float x = 0;
    float got = 0;
    double exact = 0;
    double relative = 0;  // the largest |got - exact| / |exact| of all normal results
    void add(float x_, float got_, double exact_) {
        const double e = ulp_error(got_, exact_);
        if (!(e <= ulp)) ulp = e, x = x_, got = got_, exact = exact_;  // a NaN error is the worst
        if (std::abs(exact_) >= 0x1p-126 && std::abs(exact_) <= max_float)
            relative = std::max(relative, std::abs(got_ - exact_) / std::abs(exact_));
    }
};
std::ostream& operator<<(std::ostream& m, const Worst& w);

// The header quotes the measured maxima: each sweep prints its own, to re-measure them.
void report(const char* what, const Worst& w) {
    std::cout << "[ measured ] " << what << ": " << w << "\n";
}

std::ostream& operator<<(std::ostream& m, const Worst& w) {
    return m << "worst " << w.ulp << " ulp at x = " << w.x << " (bits 0x" << std::hex
             << bits_of(w.x) << std::dec << "): got " << w.got << ", exact " << w.exact
             << "; largest relative error " << w.relative;
}

// The floats with bit patterns first, first + stride, ... up to last, in blocks: fast runs over
// a block in a plain loop (vectorised), then each value is compared with exact(x) in double.
// check(x, got) may add assertions of its own.
template <typename Fast, typename Exact, typename Check>
Worst sweep(std::uint32_t first, std::uint32_t last, std::uint32_t stride, Fast fast, Exact exact,
            Check check) {
    constexpr std::size_t block = 1 << 16;
    std::vector<float> in(block), out(block);
    Worst worst;
    for (std::uint64_t b = first; b <= last;) {
        std::size_t n = 0;
        for (; n < block && b <= last; ++n, b += stride)
            in[n] = std::bit_cast<float>(static_cast<std::uint32_t>(b));
        for (std::size_t i = 0; i < n; ++i) out[i] = fast(in[i]);
        for (std::size_t i = 0; i < n; ++i) {
            worst.add(in[i], out[i], exact(in[i]));
            check(in[i], out[i]);
        }
    }
    return worst;
}
template <typename Fast, typename Exact>
Worst sweep(std::uint32_t first, std::uint32_t last, std::uint32_t stride, Fast fast, Exact exact) {
    return sweep(first, last, stride, fast, exact, [](float, float) {});
}

// Counts the values for which a property fails and keeps the first, for one EXPECT at the end
// instead of a message per value.
struct Failures {
    long count = 0;
    float first = 0;
    void add(bool ok, float x) {
        if (!ok && count++ == 0) first = x;
    }
};

// fast over a plain loop, for the special values (vectorised like the sweeps).
template <typename Fast>
std::vector<float> map(std::vector<float> in, Fast fast) {
    for (float& v : in) v = fast(v);
    return in;
}

// ---------------------------------------------------------------------------------------- log2

double exact_log2(float x) { return std::log2(static_cast<double>(x)); }
float log2_of(float x) { return fast_log2(x); }

TEST(FastLog2, EveryFloatFromOneSixteenthToSixteen) {
    double worst_absolute = 0;
    float worst_absolute_x = 0;
    const Worst w = sweep(bits_of(0x1p-4f), bits_of(0x1p4f) - 1, 1, log2_of, exact_log2,
                          [&](float x, float got) {
                              if (x < 0.5f || x > 2.0f) return;
                              const double a = std::abs(got - exact_log2(x));
                              if (a > worst_absolute) worst_absolute = a, worst_absolute_x = x;
                          });
    report("log2 on [1/16, 16)", w);
    std::cout << "[ measured ] log2 absolute error on [0.5, 2]: " << worst_absolute
              << " at x = " << worst_absolute_x << "\n";
    EXPECT_LE(w.ulp, fast_log2_max_ulp) << w;
    EXPECT_LE(worst_absolute, fast_log2_max_absolute_error) << "at x = " << worst_absolute_x;
}

TEST(FastLog2, EveryPositiveFiniteFloatInStridesSubnormalsIncluded) {
    const Worst w = sweep(1, bits_of(max_float), 61, log2_of, exact_log2);
    report("log2 of every 61st positive float", w);
    EXPECT_LE(w.ulp, fast_log2_max_ulp) << w;
}

TEST(FastLog2, PowersOfTwoAreExact) {
    std::vector<float> in;
    for (int k = -149; k <= 127; ++k) in.push_back(std::ldexp(1.0f, k));
    const std::vector<float> out = map(in, log2_of);
    for (int k = -149; k <= 127; ++k) EXPECT_EQ(out[k + 149], static_cast<float>(k)) << "2^" << k;
}

TEST(FastLog2, SpecialValuesAsStd) {
    const std::vector<float> in{0.0f, -0.0f, inf,  -1.0f,     -min_subnormal,
                                -inf, nan,   1.0f, max_float, min_subnormal};
    const std::vector<float> out = map(in, log2_of);
    EXPECT_EQ(out[0], -inf);
    EXPECT_EQ(out[1], -inf);
    EXPECT_EQ(out[2], inf);
    for (int i = 3; i <= 6; ++i)
        EXPECT_TRUE(std::isnan(out[i])) << "log2(" << in[i] << ") = " << out[i];
    EXPECT_EQ(out[7], 0.0f);
    EXPECT_LE(ulp_error(out[8], exact_log2(max_float)), fast_log2_max_ulp);
    EXPECT_EQ(out[9], -149.0f);
}

// The double log2 of positive normal doubles (kimkautz08's ln(L + 1e-6)): a million
// logarithmically spaced values from 1e-300 to 1e300 and every power of two in [2^-1022, 2^1023].
TEST(Log2Wide, PositiveNormalDoubles) {
    std::vector<double> in;
    for (int i = 0; i <= 1000000; ++i) in.push_back(std::pow(10.0, -300.0 + 600.0 * i / 1000000.0));
    for (int k = -1022; k <= 1023; ++k) in.push_back(std::ldexp(1.0, k));
    std::vector<double> out(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = fast_math_detail::log2_wide(in[i]);
    double worst = 0;
    for (std::size_t i = 0; i < in.size(); ++i) worst = std::max(worst, std::abs(out[i] - std::log2(in[i])));
    std::cout << "log2_wide(double): worst absolute error " << worst << "\n";
    EXPECT_LE(worst, log2_wide_max_absolute_error);
    for (int k = -1022; k <= 1023; ++k) EXPECT_EQ(out[1000001 + (k + 1022)], static_cast<double>(k)) << "2^" << k;
}

// ---------------------------------------------------------------------------------------- exp2

double exact_exp2(float x) { return std::exp2(static_cast<double>(x)); }
float exp2_of(float x) { return fast_exp2(x); }

// Every stride-th float from first to last, against the bound.
void expect_exp2_within_bound(const char* what, float first, float last, std::uint32_t stride) {
    const Worst w = sweep(bits_of(first), bits_of(last), stride, exp2_of, exact_exp2);
    report(what, w);
    EXPECT_LE(w.ulp, fast_exp2_max_ulp) << what << ": " << w;
}

TEST(FastExp2, EveryFloatWithMagnitudeFromAQuarterToTwo) {
    // Here t - n takes every value of [-1/2, 1/2] on the 2^-23 grid and finer: the whole
    // polynomial, in every position of the result's binade.
    expect_exp2_within_bound("exp2 on [0.25, 2]", 0.25f, 2.0f, 1);
    expect_exp2_within_bound("exp2 on [-2, -0.25]", -0.25f, -2.0f, 1);
}

TEST(FastExp2, WholeRangeInStridesSubnormalResultsIncluded) {
    // Bit patterns from +0 to 128 and from -0 to -150 (negative floats count up in magnitude).
    expect_exp2_within_bound("exp2 on [0, 128], every 97th", 0.0f, 128.0f, 97);
    expect_exp2_within_bound("exp2 on [-150, 0], every 97th", -0.0f, -150.0f, 97);
}

TEST(FastExp2, IntegersGiveExactPowersOfTwo) {
    std::vector<float> in;
    for (int k = -149; k <= 127; ++k) in.push_back(static_cast<float>(k));
    const std::vector<float> out = map(in, exp2_of);
    for (int k = -149; k <= 127; ++k) EXPECT_EQ(out[k + 149], std::ldexp(1.0f, k)) << "2^" << k;
}

TEST(FastExp2, SpecialValuesAsStd) {
    const std::vector<float> in{0.0f, -0.0f,   128.0f,     1000.0f,  max_float,
                                inf,  -150.0f, -149.5f,    -1000.0f, -max_float,
                                -inf, nan,     127.99999f, 1e-30f};
    const std::vector<float> out = map(in, exp2_of);
    EXPECT_EQ(out[0], 1.0f);
    EXPECT_EQ(out[1], 1.0f);
    for (int i = 2; i <= 5; ++i) EXPECT_EQ(out[i], inf) << "exp2(" << in[i] << ")";
    EXPECT_EQ(out[6], 0.0f);  // 2^-150 is halfway to 2^-149 and rounds to even
    EXPECT_EQ(out[7], min_subnormal);
    for (int i = 8; i <= 10; ++i) EXPECT_EQ(out[i], 0.0f) << "exp2(" << in[i] << ")";
    EXPECT_TRUE(std::isnan(out[11]));
    EXPECT_LE(ulp_error(out[12], exact_exp2(in[12])), fast_exp2_max_ulp) << out[12];
    EXPECT_EQ(out[13], 1.0f);
}

// ----------------------------------------------------------------------------------------- pow

double exact_pow(float x, float y) {
    return std::pow(static_cast<double>(x), static_cast<double>(y));
}

// The exponents of the tone curves: 60 from 0.1 to 10 in equal ratios, the usual gammas, and
// their negatives.
std::vector<float> exponents() {
    std::vector<float> ys;
    for (int i = 0; i < 60; ++i) ys.push_back(static_cast<float>(0.1 * std::pow(100.0, i / 59.0)));
    for (float y : {1 / 2.2f, 1 / 2.4f, 2.2f, 2.4f, 0.5f, 1.0f, 2.0f, 3.0f}) ys.push_back(y);
    const std::size_t positive = ys.size();
    for (std::size_t i = 0; i < positive; i += 4) ys.push_back(-ys[i]);
    return ys;
}

TEST(FastPow, EveryExponentOverXUpToAMillionInStrides) {
    Worst all;
    float all_y = 0;
    for (float y : exponents()) {
        const Worst w = sweep(
            1, bits_of(1e6f), 2039, [y](float x) { return fast_pow(x, y); },
            [y](float x) { return exact_pow(x, y); });
        EXPECT_LE(w.ulp, fast_pow_max_ulp) << "y = " << y << ", " << w;
        const double relative = std::max(all.relative, w.relative);
        if (w.ulp > all.ulp) all = w, all_y = y;
        all.relative = relative;
    }
    std::cout << "[ measured ] pow, y = " << all_y << ": " << all << "\n";
}

TEST(FastPow, RandomPairs) {
    std::mt19937 rng(20261215);
    std::uniform_real_distribution<float> log_x(-149.0f, 20.0f), y_dist(-10.0f, 10.0f);
    std::vector<float> xs(1 << 20), ys(xs.size()), out(xs.size());
    for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = std::exp2(log_x(rng)), ys[i] = y_dist(rng);
    for (std::size_t i = 0; i < xs.size(); ++i) out[i] = fast_pow(xs[i], ys[i]);
    Worst w;
    float worst_y = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
        const double before = w.ulp;
        w.add(xs[i], out[i], exact_pow(xs[i], ys[i]));
        if (w.ulp != before) worst_y = ys[i];
    }
    std::cout << "[ measured ] pow of random pairs, y = " << worst_y << ": " << w << "\n";
    EXPECT_LE(w.ulp, fast_pow_max_ulp) << "y = " << worst_y << ", " << w;
}

TEST(FastPow, ExactCases) {
    // x^1 = x over all positive floats in strides, subnormals included, and 2^k, 4^0.5, 1^y.
    Failures not_x;
    sweep(
        1, bits_of(max_float), 4099, [](float x) { return fast_pow(x, 1.0f); },
        [](float x) { return static_cast<double>(x); },
        [&](float x, float got) { not_x.add(got == x, x); });
    EXPECT_EQ(not_x.count, 0) << "first at pow(" << not_x.first << ", 1)";
    for (int k = -149; k <= 127; ++k)
        EXPECT_EQ(fast_pow(2.0f, static_cast<float>(k)), std::ldexp(1.0f, k)) << "2^" << k;
    EXPECT_EQ(fast_pow(4.0f, 0.5f), 2.0f);
    for (float y : exponents()) EXPECT_EQ(fast_pow(1.0f, y), 1.0f) << "1^" << y;
    for (float x : {min_subnormal, 1e-20f, 0.5f, 3.0f, 1e6f, max_float})
        EXPECT_EQ(fast_pow(x, 0.0f), 1.0f);
}

TEST(FastPow, SpecialValues) {
    struct Case {
        float x, y, want;
    };
    const std::vector<Case> cases{
        {0.0f, 2.2f, 0.0f},       {0.0f, 0.1f, 0.0f},
        {-0.0f, 2.0f, 0.0f},      {0.0f, min_subnormal, 0.0f},
        {0.0f, 0.0f, 1.0f},       {0.0f, -1.0f, inf},
        {inf, 2.0f, inf},         {inf, -2.0f, 0.0f},
        {inf, 0.0f, 1.0f},        {1e6f, 10.0f, inf},
        {1e-6f, 10.0f, 0.0f},     {max_float, 2.0f, inf},
        {1.0000001f, 1e30f, inf}, {0.99999994f, 1e30f, 0.0f},
        {2.0f, -max_float, 0.0f},
    };
    for (const Case& c : cases)
        EXPECT_EQ(fast_pow(c.x, c.y), c.want) << "pow(" << c.x << ", " << c.y << ")";
    // Documented differences from std::pow: negative x, NaN and non-finite y give NaN.
    for (float x : {-1.0f, -min_subnormal, -inf, nan})
        EXPECT_TRUE(std::isnan(fast_pow(x, 2.0f))) << x;
    for (float y : {nan, inf, -inf}) EXPECT_TRUE(std::isnan(fast_pow(2.0f, y))) << y;
    // Subnormal x and subnormal results.
    EXPECT_LE(ulp_error(fast_pow(min_subnormal, 0.5f), std::sqrt(0x1p-149)), fast_pow_max_ulp);
    EXPECT_LE(ulp_error(fast_pow(1e-5f, 8.5f), exact_pow(1e-5f, 8.5f)), fast_pow_max_ulp);
}

// -------------------------------------------------------------------------------- sRGB encode

double exact_srgb(float v) { return 1.055 * std::pow(static_cast<double>(v), 1.0 / 2.4) - 0.055; }
float srgb_of(float v) { return fast_srgb_encode(v); }

TEST(FastSrgbEncode, EveryFloatOfTheCurveUpToOne) {
    // The curve starts after 0.0031308f. Also: at most 3 ulp from encode_srgb, which rounds the
    // formula in float, and non-decreasing.
    double worst_vs_encode_srgb = 0;
    float previous = 0;
    Failures decreasing;
    const Worst w = sweep(
        bits_of(0.0031308f) + 1, bits_of(1.0f), 1, srgb_of, exact_srgb, [&](float v, float got) {
            worst_vs_encode_srgb = std::max(worst_vs_encode_srgb, ulp_error(got, encode_srgb(v)));
            decreasing.add(got >= previous, v);
            previous = got;
        });
    report("sRGB encode on (0.0031308, 1]", w);
    std::cout << "[ measured ] sRGB encode vs encode_srgb: " << worst_vs_encode_srgb << " ulp\n";
    EXPECT_LE(w.ulp, fast_srgb_encode_max_ulp) << w;
    EXPECT_LE(worst_vs_encode_srgb, 3.0);
    EXPECT_EQ(decreasing.count, 0) << "first at v = " << decreasing.first;
}

TEST(FastSrgbEncode, AboveOneInStrides) {
    const Worst w = sweep(bits_of(1.0f), bits_of(max_float), 997, srgb_of, exact_srgb);
    report("sRGB encode above 1, every 997th", w);
    EXPECT_LE(w.ulp, fast_srgb_encode_max_ulp) << w;
}

TEST(FastSrgbEncode, LinearSegmentIsBitIdenticalToEncodeSrgb) {
    // Every 101st float up to the threshold, then every float around it (where the curve takes
    // over, encode_srgb and this differ by their rounding: those are skipped).
    Failures differ;
    const auto same = [&](float v, float got) {
        if (v <= 0.0031308f) differ.add(got == encode_srgb(v), v);
    };
    const auto exact_line = [](float v) { return static_cast<double>(12.92f * v); };
    sweep(0, bits_of(0.0031308f), 101, srgb_of, exact_line, same);
    sweep(bits_of(0.0031308f) - 1000, bits_of(0.0031308f) + 1000, 1, srgb_of, exact_line, same);
    EXPECT_EQ(differ.count, 0) << "first at v = " << differ.first;
}

TEST(FastSrgbEncode, SpecialValues) {
    const std::vector<float> in{0.0f, -0.0f, -1.0f, -inf, nan, min_subnormal, 1.0f, inf, max_float};
    const std::vector<float> out = map(in, srgb_of);
    for (int i = 0; i <= 4; ++i) {
        EXPECT_EQ(out[i], 0.0f) << "encode(" << in[i] << ")";
        EXPECT_FALSE(std::signbit(out[i])) << "encode(" << in[i] << ")";
    }
    EXPECT_EQ(out[5], encode_srgb(min_subnormal));
    EXPECT_EQ(out[6], 1.0f);  // encode_srgb(1) is 0.99999994
    EXPECT_EQ(out[7], inf);
    EXPECT_LE(ulp_error(out[8], exact_srgb(max_float)), fast_srgb_encode_max_ulp);
}

// ---------------------------------------------------------------------------- in-place blocks

TEST(FastInPlace, BitIdenticalToThePerValueFunctions) {
    // Every 4099th bit pattern (negatives, infinities and NaNs included), over sizes around the
    // block of 256.
    std::vector<float> all;
    for (std::uint64_t b = 0; b <= 0xffffffffu; b += 4099)
        all.push_back(std::bit_cast<float>(static_cast<std::uint32_t>(b)));
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256},
                          std::size_t{257}, std::size_t{1000}, all.size()}) {
        const std::vector<float> in(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n));
        for (float y : {1 / 2.2f, 2.4f, -1.0f, 0.0f}) {
            std::vector<float> out = in;
            fast_pow_in_place(out, y);
            Failures differ;
            for (std::size_t i = 0; i < n; ++i)
                differ.add(bits_of(out[i]) == bits_of(fast_pow(in[i], y)), in[i]);
            EXPECT_EQ(differ.count, 0)
                << n << " values, y = " << y << ", first at x = " << differ.first;
        }
        std::vector<float> out = in;
        fast_srgb_encode_in_place(out);
        Failures differ;
        for (std::size_t i = 0; i < n; ++i)
            differ.add(bits_of(out[i]) == bits_of(fast_srgb_encode(in[i])), in[i]);
        EXPECT_EQ(differ.count, 0) << n << " values, first at v = " << differ.first;
    }
}

}  // namespace
}  // namespace hdrtone
