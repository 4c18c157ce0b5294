// SPDX-License-Identifier: MIT
#pragma once
// IEEE 754 binary16 ("half", OpenEXR's HALF) to and from binary32.
//   half_to_float: exact for all 65536 values (subnormals, infinities, NaN payloads kept).
//   float_to_half: round to nearest, ties to even; overflow gives infinity, NaN stays NaN.
// The reader's fast path uses a 65536-entry table (256 KiB, built once), which is one load
// per sample instead of a few branches.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>

namespace hdrtone::io {

inline float half_to_float(std::uint16_t h) {
    const std::uint32_t sign = static_cast<std::uint32_t>(h & 0x8000u) << 16;
    const std::uint32_t exponent = (h >> 10) & 0x1fu;
    const std::uint32_t mantissa = h & 0x3ffu;
    if (exponent == 0) {
        // Zero or subnormal: mantissa * 2^-24, exact in binary32.
        const float magnitude = static_cast<float>(mantissa) * 0x1p-24f;
        return std::bit_cast<float>(std::bit_cast<std::uint32_t>(magnitude) | sign);
    }
    if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | mantissa << 13);
    return std::bit_cast<float>(sign | (exponent + 112) << 23 | mantissa << 13);
}

inline std::uint16_t float_to_half(float f) {
    std::uint32_t x = std::bit_cast<std::uint32_t>(f);
    const auto sign = static_cast<std::uint16_t>((x >> 16) & 0x8000u);
    x &= 0x7fffffffu;
    if (x >= 0x7f800000u) {
        if (x == 0x7f800000u) return sign | 0x7c00u;  // infinity
        // NaN: keep the top payload bits; make sure the result is still a NaN.
        const std::uint32_t payload = (x >> 13) & 0x3ffu;
        return static_cast<std::uint16_t>(sign | 0x7c00u | (payload != 0 ? payload : 0x200u));
    }
    // 65520 and above round to infinity (65504 is the largest half).
    if (x >= 0x477ff000u) return sign | 0x7c00u;
    if (x < 0x38800000u) {
        // Below 2^-14: a subnormal half, value in units of 2^-24. The scaling is exact, and
        // nearbyint rounds to nearest even in the default floating-point environment; 1024
        // becomes the smallest normal half, which is the right encoding.
        const float units = std::bit_cast<float>(x) * 0x1p24f;
        return static_cast<std::uint16_t>(sign | static_cast<std::uint16_t>(std::nearbyint(units)));
    }
    // Normal: rebias the exponent (127 -> 15) and round the 13 dropped mantissa bits to
    // nearest even; a mantissa carry moves into the exponent, as it should.
    const std::uint32_t r = x - (112u << 23);
    return static_cast<std::uint16_t>(sign | ((r + 0xfffu + ((r >> 13) & 1u)) >> 13));
}

// half_to_float for every half, indexed by its bits.
inline const float* half_table() {
    static const std::unique_ptr<float[]> table = [] {
        std::unique_ptr<float[]> t(new float[65536]);
        for (std::uint32_t h = 0; h < 65536; ++h) t[h] = half_to_float(static_cast<std::uint16_t>(h));
        return t;
    }();
    return table.get();
}

}  // namespace hdrtone::io
