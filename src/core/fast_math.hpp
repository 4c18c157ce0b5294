// SPDX-License-Identifier: MIT
#pragma once
// Fast float log2, exp2, pow and sRGB encode for per-pixel loops. Each function is inline and
// branch-free (mask selects, no calls, no tables), so GCC 12 at -O3 vectorises a plain loop
// over an array of floats with them for the default x86-64 target (SSE2); a loop around
// glibc's powf, log2f or exp2f is a call per value and does not vectorise.
//
// Accuracy, measured by tests/core/fast_math_test.cpp against the double-precision std::
// functions, in units in the last place of the float result (the test asserts the bounds
// fast_*_max_ulp below, just above these):
//   fast_log2         every float of [1/16, 16), every 61st positive float (subnormals too):
//                     2.99 ulp, relative error 2.2e-7; absolute error 1.14e-7 on [0.5, 2]
//   fast_exp2         every float with |x| in [1/4, 2], every 97th of [-150, 128]: 1.27 ulp,
//                     relative 1.1e-7 (subnormal results in units of 2^-149)
//   fast_pow          x in (0, 1e6] (every 2039th float) times 85 exponents (60 from 0.1 to 10,
//                     the usual gammas, some negatives) and 2^20 random pairs: 0.531 ulp,
//                     relative 6.1e-8
//   fast_srgb_encode  every float of (0.0031308, 1], every 997th above 1: 0.5034 ulp of the
//                     formula 1.055 v^(1/2.4) - 0.055 in double, relative 6.0e-8, monotone;
//                     bit-identical to encode_srgb on its linear segment, v <= 0.0031308f
// fast_log2 and fast_exp2 work in float, four values per SSE2 vector. fast_pow cannot: y log2 x
// rounded to float is off by up to 2^-18 for |y log2 x| in [64, 128), and 2^t turns an absolute
// error in t into a relative one (times ln 2) in the result: 20 to 40 ulp from that rounding
// alone; fast_exp2(y * fast_log2(x)) measures 105 ulp. Near the sRGB threshold 1.055 p - 0.055
// also amplifies the error of p = v^(1/2.4) by 2.4. So fast_pow and fast_srgb_encode split x into
// its float mantissa and exponent, take the logarithm, the product and the exponential in double
// (two values per vector) and round once at the end: the error is that rounding (0.5 ulp) and a
// few hundredths.
//
// Speed, bench/micro/fast_math_bench.cpp: one thread, 25 M values already in memory, the least
// CPU time of 9 runs on the 2-core development VM (AMD EPYC, glibc 2.36), ns per value:
//   log2            std 1.85, fast_log2 1.23 (1.5x)
//   exp2            std 1.8, fast_exp2 1.4 (1.3x)
//   sRGB encode     encode_srgb 4.5, fast_srgb_encode 4.45 (1.0x), fast_srgb_encode_in_place 2.9
//                   (1.55x)
//   pow(x, 1/2.2)   std 3.7 to 7.0 (it changes between runs), fast_pow 6.2 to 6.7,
//                   fast_pow_in_place 3.7 to 4.3
// glibc's powf is table-driven and short per value; with SSE2's two double lanes and a long
// chain per value, the per-value fast_pow does not beat it. Prefer the in-place versions.
//
// Special values follow std:: except where each function says otherwise. The selects that give
// them need IEEE NaN and infinity, and exp2_wide's rounding needs additions that are not
// reassociated, hence the check below.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <type_traits>

#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "core/fast_math.hpp needs IEEE semantics (NaN, infinity, no reassociation): no -ffast-math"
#endif

namespace hdrtone {

static_assert(std::numeric_limits<float>::is_iec559 && std::numeric_limits<double>::is_iec559,
              "the exponent and mantissa arithmetic assumes IEEE 754 binary32 and binary64");

// The error bounds that tests/core/fast_math_test.cpp asserts, in ulp of the float result.
inline constexpr double fast_log2_max_ulp = 3.0;
inline constexpr double fast_log2_max_absolute_error = 1.2e-7;  // for x in [0.5, 2]
inline constexpr double fast_exp2_max_ulp = 1.3;
inline constexpr double fast_pow_max_ulp = 0.55;
inline constexpr double fast_srgb_encode_max_ulp = 0.51;
inline constexpr double log2_wide_max_absolute_error = 4e-10;  // fast_math_detail::log2_wide(double)

namespace fast_math_detail {

inline constexpr float inf_f = std::numeric_limits<float>::infinity();
inline constexpr float nan_f = std::numeric_limits<float>::quiet_NaN();

// c ? a : b, with masks. GCC turns a conditional expression into a branch and sinks the work
// that only one side needs into that side; the loop then has control flow that if-conversion
// refuses, as the sunk floating-point operations might raise exceptions, and it does not
// vectorise. Here both values are computed and the select is and/andnot/or. a and b must have
// the same type (deduced), so nothing is converted on the way.
template <typename T>
T select(bool c, T a, T b) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8);
    using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    const Bits mask = Bits{0} - static_cast<Bits>(c);
    return std::bit_cast<T>((std::bit_cast<Bits>(a) & mask) | (std::bit_cast<Bits>(b) & ~mask));
}

// x = m 2^e with m in [sqrt(1/2), sqrt(2)), so that log2 m is in [-1/2, 1/2] and the s of
// log2_mantissa stays below 0.1716.
struct Split {
    float m;
    std::int32_t e;
};

// The bits of the float nearest sqrt(1/2), 0.70710677.
inline constexpr std::uint32_t sqrt_half_bits = 0x3f3504f3u;

// Subtracting the bits of sqrt(1/2) moves the binade boundary from 1 to sqrt(1/2): the exponent
// field of the difference is e and its low 23 bits are m's mantissa. Exact for positive normal
// floats; every other pattern (zero, subnormal, negative, inf, NaN) still gives m in range and e
// in [-256, 255], with no undefined behaviour (unsigned arithmetic), for callers to select away.
inline Split split_bits(std::uint32_t bits) {
    const std::uint32_t offset = bits - sqrt_half_bits;
    return {std::bit_cast<float>((offset & 0x007fffffu) + sqrt_half_bits),
            static_cast<std::int32_t>(offset) >> 23};  // arithmetic shift (C++20)
}
// Positive normal x only.
inline Split split_normal(float x) { return split_bits(std::bit_cast<std::uint32_t>(x)); }
// Positive normal and subnormal x: a subnormal is scaled by 2^23 into the normal range first.
inline Split split(float x) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t scaled = std::bit_cast<std::uint32_t>(x * 0x1p23f) - (23u << 23);
    return split_bits(select(bits < 0x00800000u, scaled, bits));
}

// log2 m = (2 / ln 2) atanh s with s = (m - 1) / (m + 1), |s| <= 0.1716 on [sqrt(1/2), sqrt(2));
// atanh(s) / s is a polynomial in z = s^2. Coefficients: Chebyshev interpolation (near-minimax)
// of (2 / ln 2) atanh(sqrt z) / sqrt z on z in [0, 0.02944], computed with mpmath at 50 digits.
// Float, degree 3: 6.9e-10 relative, below the rounding of the first coefficient (1.3e-8).
inline float log2_mantissa(float m) {
    const float s = (m - 1.0f) / (m + 1.0f);  // m - 1 is exact (Sterbenz)
    const float z = s * s;
    return s * (2.88539004f + z * (0.961798847f + z * (0.576715112f + z * 0.431719571f)));
}
// Double, degree 3: 7.0e-10 relative, so at most 3.5e-10 absolute on [-1/2, 1/2]. The double
// polynomials are evaluated by Estrin's scheme (pairs, then powers of the variable): the double
// loops are bound by the latency of one value's chain of operations, not by their number, and
// this shortens the chain.
inline double log2_mantissa(double m) {
    const double s = (m - 1.0) / (m + 1.0);
    const double z = s * s;
    return s * ((2.8853900798025895 + z * 0.96179883941264877) +
                (z * z) * (0.57671511676106446 + z * 0.43171958185991416));
}
inline double log2_wide(Split xs) {
    return static_cast<double>(xs.e) + log2_mantissa(static_cast<double>(xs.m));
}
// log2 x of a positive normal double x, as split_bits on 64 bits (the bits of the double
// nearest sqrt(1/2)): 3.5e-10 absolute, from the polynomial (log2_wide_max_absolute_error). The exponent comes from the high 32
// bits, so that SSE2 (no 64-bit arithmetic shift or conversion) can vectorise it.
inline double log2_wide(double x) {
    constexpr std::uint64_t sqrt_half_bits64 = 0x3fe6a09e667f3bcdu;
    const std::uint64_t offset = std::bit_cast<std::uint64_t>(x) - sqrt_half_bits64;
    const double m = std::bit_cast<double>((offset & 0x000fffffffffffffu) + sqrt_half_bits64);
    const std::int32_t e = static_cast<std::int32_t>(static_cast<std::uint32_t>(offset >> 32)) >> 20;
    return static_cast<double>(e) + log2_mantissa(m);
}

// 2^f = 1 + f q(f) for f in [-0.5001, 0.5001]; q is the Chebyshev interpolant of (2^f - 1) / f
// (mpmath, 50 digits). The constant term is exactly 1, so 2^n for integer n comes out exact.
// Float, degree 6 in f: 9.0e-9 relative.
inline float exp2_fraction(float f) {
    return 1.0f + f * (0.693147182f +
                       f * (0.240226507f + f * (0.0555035695f +
                                                f * (0.00961808208f +
                                                     f * (0.00133908866f + f * 0.000154531823f)))));
}
// Double, degree 7 in f: 1.1e-10 relative.
inline double exp2_fraction(double f) {
    const double f2 = f * f;
    const double q = ((0.69314718055994529 + f * 0.24022650922560759) +
                      f2 * (0.055504108839305552 + f * 0.0096180566205010792)) +
                     (f2 * f2) * ((0.0013333502341501559 + f * 0.00015461467905285986) +
                                  f2 * 1.529734162283227e-05);
    return 1.0 + f * q;
}

// Exponents beyond +-160 give 0 or inf in float either way; clamping there keeps the integer
// conversions defined and every exponent field below in range.
inline constexpr float exp2_limit = 160.0f;

// 2^t in float; t is clamped to [-160, 160] and NaN to -160.
inline float exp2_clamped(float t) {
    float tc = select(t > -exp2_limit, t, -exp2_limit);  // NaN becomes -160
    tc = select(tc < exp2_limit, tc, exp2_limit);
    // tc + 256.5 is positive, so truncation is floor(tc + 0.5) + 256, and tc - n is exact, in
    // [-0.5 - 2^-16, 0.5] (tc + 256.5 is rounded to float).
    const std::int32_t n = static_cast<std::int32_t>(tc + 256.5f) - 256;
    const float p = exp2_fraction(tc - static_cast<float>(n));
    // 2^n as two float factors: 2^-160 is not a float, 2^(n/2) and 2^(n - n/2) are, and p times
    // the first is exact, so the second product is the one rounding (subnormal results too).
    const std::int32_t n1 = n >> 1;
    const std::int32_t n2 = n - n1;
    const float scale1 = std::bit_cast<float>(static_cast<std::uint32_t>(n1 + 127) << 23);
    const float scale2 = std::bit_cast<float>(static_cast<std::uint32_t>(n2 + 127) << 23);
    return p * scale1 * scale2;
}

// 2^t in double for |t| <= 160 (callers keep it there; NaN is not allowed). 2^n is exact in
// double, so the caller's conversion to float is the one rounding of the result. Adding
// 1.5 * 2^52 rounds t to the integer n in the sum's low mantissa bits, which 64-bit integer adds
// and shifts move into the exponent field: SSE2 has those, while converting doubles to 64-bit
// integers and back costs several shuffles per vector.
inline double exp2_wide(double t) {
    constexpr double shifter = 0x1.8p52;
    const double r = t + shifter;
    const double n = r - shifter;  // exact
    const double scale = std::bit_cast<double>((std::bit_cast<std::uint64_t>(r) + 1023u) << 52);
    return exp2_fraction(t - n) * scale;  // t - n is exact, in [-0.5, 0.5]
}

// fast_pow and fast_srgb_encode in two halves, the exponent t = y log2 x in double and the rest,
// so that the in-place versions below can run each half over a block: see there.
// t clamped to [-160, 160] for exp2_wide, NaN to +-160. One clamp of |t|, both arms computed
// from t: two clamps in a row are control flow that GCC threads (the second test is known after
// the first), and a mask select on a double compare does not vectorise for SSE2.
inline double clamp_exponent(double t) {
    const double limit = exp2_limit;
    return std::abs(t) < limit ? t : std::copysign(limit, t);
}
inline double pow_exponent(float x, float y) {
    // A NaN t (non-finite y) becomes +-160 and is replaced in pow_finish.
    return clamp_exponent(static_cast<double>(y) * log2_wide(split(x)));
}
inline float pow_finish(float x, float y, double t) {
    float r = static_cast<float>(exp2_wide(t));
    // Zero and infinite x are replaced in float. The replacements depend on y only, which is
    // usually the same for the whole loop, so they are computed once outside it.
    r = select(x == 0.0f, select(y > 0.0f, 0.0f, select(y < 0.0f, inf_f, 1.0f)), r);
    r = select(x == inf_f, select(y > 0.0f, inf_f, select(y < 0.0f, 0.0f, 1.0f)), r);
    return select((x >= 0.0f) & (std::abs(y) < inf_f), r, nan_f);
}
// Subnormal v never reach the curve, and |log2 v| / 2.4 < 107 needs no clamp.
inline double srgb_exponent(float v) { return log2_wide(split_normal(v)) * (1.0 / 2.4); }
inline float srgb_finish(float v, double t) {
    float r = static_cast<float>(1.055 * exp2_wide(t) - 0.055);
    r = select(v == inf_f, inf_f, r);
    r = select(v <= 0.0031308f, 12.92f * v, r);
    return select(v > 0.0f, r, 0.0f);
}

// values[i] = finish(values[i], exponent(values[i])), as two loops over blocks of 256 values
// (2 KiB of exponents, in L1 with the block): see fast_pow_in_place.
template <typename Exponent, typename Finish>
void in_blocks(std::span<float> values, Exponent exponent, Finish finish) {
    constexpr std::size_t block_size = 256;
    double t[block_size];
    for (std::size_t start = 0; start < values.size(); start += block_size) {
        const std::span<float> block =
            values.subspan(start, std::min(block_size, values.size() - start));
        for (std::size_t i = 0; i < block.size(); ++i) t[i] = exponent(block[i]);
        for (std::size_t i = 0; i < block.size(); ++i) block[i] = finish(block[i], t[i]);
    }
}

}  // namespace fast_math_detail

// log2(x). x = +-0 gives -inf, +inf gives +inf, x < 0 and NaN give NaN (as std::log2).
// Subnormals are exact in their exponent: every power of two, 2^-149 included, gives its exponent
// exactly, and log2(1) = 0.
inline float fast_log2(float x) {
    using namespace fast_math_detail;
    const Split xs = split(x);
    float r = static_cast<float>(xs.e) + log2_mantissa(xs.m);
    r = select(x == 0.0f, -inf_f, r);
    r = select(x == inf_f, inf_f, r);
    return select(x >= 0.0f, r, nan_f);
}

// 2^x. x <= -150 gives 0 (2^-150 is halfway to the smallest subnormal, and rounds to even),
// x >= 128 gives +inf, NaN gives NaN; results below 2^-126 are subnormal, rounded once. Every
// integer x gives its power of two exactly.
inline float fast_exp2(float x) {
    using namespace fast_math_detail;
    return select(x == x, exp2_clamped(x), x);
}

// x^y for x >= 0 and finite y, rounded once from double. As std::pow: pow(x, 0) = 1 for every
// x >= 0 (0 and inf included), pow(0, y > 0) = 0, pow(0, y < 0) = inf, pow(inf, y > 0) = inf,
// pow(inf, y < 0) = 0, pow(1, y) = 1; overflow gives inf, results below 2^-126 are subnormal.
// Unlike std::pow: every x < 0 gives NaN (std::pow has real results for integer y), -0 is +0,
// and a non-finite y gives NaN (std::pow(1, NaN) = 1, std::pow(2, inf) = inf). In a loop over
// an array, fast_pow_in_place is faster.
inline float fast_pow(float x, float y) {
    using namespace fast_math_detail;
    return pow_finish(x, y, pow_exponent(x, y));
}

// encode_srgb (include/hdrtone/color.hpp) without its call and branches: 0 for v <= 0 and NaN,
// 12.92f * v (the same float product, so bit-identical) up to 0.0031308f, above it
// 1.055 v^(1/2.4) - 0.055 taken in double and rounded once, and +inf for +inf. encode_srgb rounds
// that formula in float and is up to 3 ulp from it (0.99999994 at v = 1, where this gives 1).
// Over an array, fast_srgb_encode_in_place is faster. (Where the two pieces meet, the standard's
// curve itself steps down by 2.9e-8: 12.92 * 0.0031308 is just above 1.055 * 0.0031308^(1/2.4) -
// 0.055; each piece alone is monotone.)
inline float fast_srgb_encode(float linear) {
    using namespace fast_math_detail;
    return srgb_finish(linear, srgb_exponent(linear));
}

// v = fast_pow(v, y) and v = fast_srgb_encode(v) for every value, bit-identical to the per-value
// functions and faster: in a loop of the per-value function, the chain of dependent operations
// of one vector (a double division, two polynomials, conversions: some 100 cycles) is too long
// for the out-of-order window to overlap enough vectors, and the loop waits on latency (it is no
// faster unrolled). Run as two loops over a block, the exponents first and then the rest, each
// chain is about half as long: 1.5x faster (the table at the top).
inline void fast_pow_in_place(std::span<float> values, float y) {
    using namespace fast_math_detail;
    in_blocks(
        values, [y](float x) { return pow_exponent(x, y); },
        [y](float x, double t) { return pow_finish(x, y, t); });
}
inline void fast_srgb_encode_in_place(std::span<float> values) {
    using namespace fast_math_detail;
    // Lambdas, not the functions themselves: a function pointer is a call, not inlined.
    in_blocks(
        values, [](float v) { return srgb_exponent(v); },
        [](float v, double t) { return srgb_finish(v, t); });
}

}  // namespace hdrtone
