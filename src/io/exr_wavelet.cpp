// SPDX-License-Identifier: MIT
// PIZ's wavelet. Each level pairs words p apart (p = 1, 2, 4, ... while 2p <= min(nx, ny)):
// every 2x2 square of words at distance p is replaced by its average (low) and differences
// (high), horizontally then vertically; a last odd column or row at a level is transformed in
// one direction only. The decoder runs the levels in reverse.
//
// 14-bit variant (all words < 2^14), on signed 16-bit values:
//   l = (a + b) >> 1, h = a - b;  inverse: a = l + (h & 1) + (h >> 1), b = a - h.
// 16-bit variant, modulo 2^16 with an offset of 2^15 so the average does not overflow:
//   a' = (a + 2^15) mod 2^16, m = (a' + b) >> 1, d = a' - b, if d < 0: m = (m + 2^15) mod 2^16,
//   h = d mod 2^16;  inverse: b = (l - (h >> 1)) mod 2^16, a = (h + b - 2^15) mod 2^16.

#include "io/exr_wavelet.hpp"

#include <string>

#include "io/exr_codec.hpp"

namespace hdrtone::io::exr {

namespace {

struct Kernel14 {
    static void encode(std::uint16_t a, std::uint16_t b, std::uint16_t& l, std::uint16_t& h) {
        const int as = static_cast<std::int16_t>(a);
        const int bs = static_cast<std::int16_t>(b);
        l = static_cast<std::uint16_t>((as + bs) >> 1);
        h = static_cast<std::uint16_t>(as - bs);
    }
    static void decode(std::uint16_t l, std::uint16_t h, std::uint16_t& a, std::uint16_t& b) {
        const int ls = static_cast<std::int16_t>(l);
        const int hs = static_cast<std::int16_t>(h);
        const int ai = ls + (hs & 1) + (hs >> 1);
        a = static_cast<std::uint16_t>(ai);
        b = static_cast<std::uint16_t>(ai - hs);
    }
};

struct Kernel16 {
    static constexpr int offset = 1 << 15;
    static constexpr int mask = 0xffff;
    static void encode(std::uint16_t a, std::uint16_t b, std::uint16_t& l, std::uint16_t& h) {
        const int ao = (a + offset) & mask;
        int m = (ao + b) >> 1;
        const int d = ao - b;
        if (d < 0) m = (m + offset) & mask;
        l = static_cast<std::uint16_t>(m);
        h = static_cast<std::uint16_t>(d & mask);
    }
    static void decode(std::uint16_t l, std::uint16_t h, std::uint16_t& a, std::uint16_t& b) {
        const int bb = (l - (h >> 1)) & mask;
        const int aa = (h + bb - offset) & mask;
        a = static_cast<std::uint16_t>(aa);
        b = static_cast<std::uint16_t>(bb);
    }
};

// One 2x2 square of words at distance p: forward, the horizontal pairs then the vertical ones;
// inverse, the other way round.
template <class K, bool forward>
void square(std::uint16_t* p00, std::uint16_t* p01, std::uint16_t* p10, std::uint16_t* p11) {
    std::uint16_t i00, i01, i10, i11;
    if constexpr (forward) {
        K::encode(*p00, *p01, i00, i01);
        K::encode(*p10, *p11, i10, i11);
        K::encode(i00, i10, *p00, *p10);
        K::encode(i01, i11, *p01, *p11);
    } else {
        K::decode(*p00, *p10, i00, i10);
        K::decode(*p01, *p11, i01, i11);
        K::decode(i00, i01, *p00, *p01);
        K::decode(i10, i11, *p10, *p11);
    }
}

// One pair (a last odd column or row): a, b replaced in place.
template <class K, bool forward>
void pair(std::uint16_t& a, std::uint16_t& b) {
    std::uint16_t first;
    if constexpr (forward) {
        K::encode(a, b, first, b);
    } else {
        K::decode(a, b, first, b);
    }
    a = first;
}

// One level at distance p (p2 = 2p), forward or inverse.
template <class K, bool forward>
void level(std::uint16_t* d, std::size_t nx, std::size_t ox, std::size_t ny, std::size_t oy, std::size_t p) {
    const std::size_t p2 = 2 * p;
    const std::size_t ox1 = ox * p, oy1 = oy * p;
    std::size_t y = 0;
    for (; y + p2 <= ny; y += p2) {
        std::uint16_t* row = d + y * oy;
        std::size_t x = 0;
        for (; x + p2 <= nx; x += p2) {
            std::uint16_t* p00 = row + x * ox;
            square<K, forward>(p00, p00 + ox1, p00 + oy1, p00 + oy1 + ox1);
        }
        if (nx & p) {  // the odd column left over at this level: vertical pair only
            std::uint16_t* p00 = row + x * ox;
            pair<K, forward>(*p00, p00[oy1]);
        }
    }
    if (ny & p) {  // the odd row left over: horizontal pairs only
        std::uint16_t* row = d + y * oy;
        for (std::size_t x = 0; x + p2 <= nx; x += p2) {
            std::uint16_t* p00 = row + x * ox;
            pair<K, forward>(*p00, p00[ox1]);
        }
    }
}

void check_plane(std::span<std::uint16_t> data, std::size_t start, std::size_t nx, std::size_t ox,
                 std::size_t ny, std::size_t oy) {
    if (nx == 0 || ny == 0) return;
    // The last word is start + (nx - 1) * ox + (ny - 1) * oy; check without overflow.
    const std::size_t size = data.size();
    bool ok = start < size && ox <= size && oy <= size && nx <= size && ny <= size;
    if (ok) {
        const std::size_t last = start + (nx - 1) * ox + (ny - 1) * oy;  // < 3 size^2: no wrap
        ok = (nx - 1) * ox <= size && (ny - 1) * oy <= size && last < size;
    }
    if (!ok) {
        throw CodecError("expected a wavelet plane of " + std::to_string(nx) + "x" +
                         std::to_string(ny) + " words (strides " + std::to_string(ox) + ", " +
                         std::to_string(oy) + ") from word " + std::to_string(start) +
                         " inside a buffer of " + std::to_string(size) + " words");
    }
}

// The levels p = 1, 2, 4, ... while 2p <= min(nx, ny); the inverse runs them in reverse.
template <bool forward>
void transform(std::span<std::uint16_t> data, std::size_t start, std::size_t nx, std::size_t ox, std::size_t ny,
               std::size_t oy, std::uint16_t max_value) {
    check_plane(data, start, nx, ox, ny, oy);
    if (nx == 0 || ny == 0) return;
    const std::size_t n = nx < ny ? nx : ny;
    std::uint16_t* d = data.data() + start;
    const bool w14 = max_value < (1 << 14);
    std::size_t top = 1;  // the largest power of two <= n; the last level is top / 2
    while (top * 2 <= n) top *= 2;
    for (std::size_t i = 1; i < top; i *= 2) {
        const std::size_t p = forward ? i : top / (2 * i);
        if (w14) {
            level<Kernel14, forward>(d, nx, ox, ny, oy, p);
        } else {
            level<Kernel16, forward>(d, nx, ox, ny, oy, p);
        }
    }
}

}  // namespace

void wavelet_encode(std::span<std::uint16_t> data, std::size_t start, std::size_t nx,
                    std::size_t ox, std::size_t ny, std::size_t oy, std::uint16_t max_value) {
    transform<true>(data, start, nx, ox, ny, oy, max_value);
}

void wavelet_decode(std::span<std::uint16_t> data, std::size_t start, std::size_t nx,
                    std::size_t ox, std::size_t ny, std::size_t oy, std::uint16_t max_value) {
    transform<false>(data, start, nx, ox, ny, oy, max_value);
}

}  // namespace hdrtone::io::exr
