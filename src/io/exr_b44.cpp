// SPDX-License-Identifier: MIT
// OpenEXR's B44 and B44A compression (Technical Introduction, "B44"), decoding only.
// Channels are stored one after another, each as the whole plane of the block. A non-HALF
// channel is stored as is (little-endian words). A HALF channel is cut into 4x4 blocks, left
// to right, top to bottom; blocks that stick out at the right or bottom edge were padded by
// repeating the last column/row, and only their inside is kept. Each block is 14 bytes, or
// (B44A, when all 16 values are equal) 3 bytes, told apart by the third byte (>= 52 only in a
// 3-byte block, whose shift field is 13).
//
// The 16 values are first mapped to an ordered form (negative values inverted, positive ones
// with the sign bit set), so differences are monotone. A 14-byte block holds value 0 in 16 bits,
// a 6-bit shift, and 15 six-bit differences r: each value is its neighbour plus
// (r << shift) - (32 << shift), modulo 2^16; the first column from top to bottom, then each
// row from left to right. A 3-byte block holds value 0 and the shift 13.
//
// pLinear HALF channels hold perceptually uniform values x; the encoder stores exp(x / 8) so
// that B44's quantisation, uniform in log space, suits them, and the decoder maps back with
// 8 ln(y), rounded to HALF, as OpenEXR's table does (0 for non-finite and negative y;
// 8 ln(+-0) is -infinity).

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "io/bytes.hpp"
#include "io/exr_codec.hpp"
#include "io/exr_planes.hpp"

namespace hdrtone::io::exr {

namespace {

float half_to_float(std::uint16_t h) {
    const std::uint32_t sign = std::uint32_t{h & 0x8000u} << 16;
    const std::uint32_t exponent = (h >> 10) & 0x1f;
    const std::uint32_t mantissa = h & 0x3ffu;
    if (exponent == 0) {  // zero or subnormal: mantissa * 2^-24, exact in float
        const float m = static_cast<float>(mantissa) * 0x1p-24f;
        return sign ? -m : m;
    }
    if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | mantissa << 13);
    return std::bit_cast<float>(sign | (exponent + 112) << 23 | mantissa << 13);
}

// Round to nearest, ties to even (finite, non-negative inputs are all the table needs, but
// negative ones and overflow to infinity are handled the same way).
std::uint16_t float_to_half(float f) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
    const std::uint16_t sign = static_cast<std::uint16_t>((bits >> 16) & 0x8000u);
    const std::uint32_t abs = bits & 0x7fffffffu;
    if (abs >= 0x7f800000u)
        return static_cast<std::uint16_t>(sign | 0x7c00u | (abs > 0x7f800000u ? 0x200u : 0));
    if (abs >= 0x477ff000u)
        return static_cast<std::uint16_t>(sign | 0x7c00u);  // rounds past HALF_MAX
    if (abs < 0x38800000u) {  // below 2^-14: a subnormal half, units of 2^-24
        const float a = std::bit_cast<float>(abs);
        const float scaled = a * 0x1p24f;        // exact (power of two)
        const float r = std::nearbyint(scaled);  // default rounding: ties to even
        return static_cast<std::uint16_t>(sign | static_cast<std::uint16_t>(r));
    }
    // Normal: drop 13 mantissa bits with ties to even; a carry into the exponent is right.
    const std::uint32_t e = abs - (112u << 23);
    const std::uint32_t rounded = e + 0xfffu + ((e >> 13) & 1u);
    return static_cast<std::uint16_t>(sign | (rounded >> 13));
}

// 8 ln(y) for every HALF y, as a HALF (in float arithmetic, as OpenEXR's table generator).
const std::array<std::uint16_t, 65536>& log_table() {
    static const std::array<std::uint16_t, 65536> table = [] {
        std::array<std::uint16_t, 65536> t{};
        for (std::size_t i = 0; i < t.size(); ++i) {
            const auto bits = static_cast<std::uint16_t>(i);
            const float y = half_to_float(bits);
            if ((bits & 0x7c00u) == 0x7c00u || y < 0.0f) {
                t[i] = 0;  // infinity, NaN, negative
                continue;
            }
            t[i] = float_to_half(8.0f * std::log(y));
        }
        return t;
    }();
    return table;
}

// From the ordered form back to HALF bits.
inline std::uint16_t unorder(std::uint16_t v) {
    return (v & 0x8000u) ? static_cast<std::uint16_t>(v & 0x7fffu) : static_cast<std::uint16_t>(~v);
}

void unpack14(const unsigned char* b, std::uint16_t s[16]) {
    const unsigned shift = b[2] >> 2;                  // < 13 here
    const unsigned bias = (0x20u << shift) & 0xffffu;  // OpenEXR keeps it in 16 bits
    auto next = [&](std::uint16_t from, unsigned r) {
        return static_cast<std::uint16_t>(from + ((r & 0x3fu) << shift) - bias);
    };
    s[0] = static_cast<std::uint16_t>(b[0] << 8 | b[1]);
    s[4] = next(s[0], static_cast<unsigned>(b[2] << 4 | b[3] >> 4));
    s[8] = next(s[4], static_cast<unsigned>(b[3] << 2 | b[4] >> 6));
    s[12] = next(s[8], b[4]);
    s[1] = next(s[0], b[5] >> 2);
    s[5] = next(s[4], static_cast<unsigned>(b[5] << 4 | b[6] >> 4));
    s[9] = next(s[8], static_cast<unsigned>(b[6] << 2 | b[7] >> 6));
    s[13] = next(s[12], b[7]);
    s[2] = next(s[1], b[8] >> 2);
    s[6] = next(s[5], static_cast<unsigned>(b[8] << 4 | b[9] >> 4));
    s[10] = next(s[9], static_cast<unsigned>(b[9] << 2 | b[10] >> 6));
    s[14] = next(s[13], b[10]);
    s[3] = next(s[2], b[11] >> 2);
    s[7] = next(s[6], static_cast<unsigned>(b[11] << 4 | b[12] >> 4));
    s[11] = next(s[10], static_cast<unsigned>(b[12] << 2 | b[13] >> 6));
    s[15] = next(s[14], b[13]);
    for (int i = 0; i < 16; ++i) s[i] = unorder(s[i]);
}

}  // namespace

void decompress_b44(std::span<const unsigned char> in, std::span<unsigned char> out,
                    std::span<const Channel> channels, const BlockShape& shape) {
    std::size_t total = 0;
    std::vector<ChannelPlane> planes = channel_planes(channels, shape, out.size(), total);
    if (out.empty()) {
        if (!in.empty()) {
            throw CodecError("expected no B44 data for an empty block, found " +
                             std::to_string(in.size()) + " bytes");
        }
        return;
    }
    std::vector<std::uint16_t> words(total);
    std::size_t pos = 0;
    for (const ChannelPlane& p : planes) {
        const std::size_t n = p.nx * p.ny * p.words;
        if (p.type != PixelType::half) {
            if (2 * n > in.size() - pos) {
                throw CodecError("expected " + std::to_string(2 * n) +
                                 " bytes of an uncompressed channel in B44 data, found " +
                                 std::to_string(in.size() - pos));
            }
            for (std::size_t i = 0; i < n; ++i)
                words[p.start + i] = load_le16(in.data() + pos + 2 * i);
            pos += 2 * n;
            continue;
        }
        const auto* log8 = p.p_linear ? &log_table() : nullptr;
        for (std::size_t y = 0; y < p.ny; y += 4) {
            for (std::size_t x = 0; x < p.nx; x += 4) {
                std::uint16_t s[16];
                if (in.size() - pos < 3) {
                    throw CodecError("expected a B44 block of channel values at byte " +
                                     std::to_string(pos) + ", found " +
                                     std::to_string(in.size() - pos) + " bytes");
                }
                const unsigned char* b = in.data() + pos;
                if (b[2] >= (13 << 2)) {
                    s[0] = unorder(static_cast<std::uint16_t>(b[0] << 8 | b[1]));
                    for (int i = 1; i < 16; ++i) s[i] = s[0];
                    pos += 3;
                } else {
                    if (in.size() - pos < 14) {
                        throw CodecError("expected a 14-byte B44 block at byte " +
                                         std::to_string(pos) + ", found " +
                                         std::to_string(in.size() - pos) + " bytes");
                    }
                    unpack14(b, s);
                    pos += 14;
                }
                if (log8) {
                    for (std::uint16_t& v : s) v = (*log8)[v];
                }
                const std::size_t w = p.nx - x < 4 ? p.nx - x : 4;
                const std::size_t h = p.ny - y < 4 ? p.ny - y : 4;
                for (std::size_t r = 0; r < h; ++r) {
                    std::memcpy(words.data() + p.start + (y + r) * p.nx + x, s + 4 * r,
                                w * sizeof(std::uint16_t));
                }
            }
        }
    }
    from_planes(words, out, planes, shape);
}

}  // namespace hdrtone::io::exr
