// SPDX-License-Identifier: MIT
#include "io/exr_yc.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone::io::exr {

namespace {

// The reconstruction filter's weights for the known samples at distances 1, 3, ..., 13 from a
// missing one (symmetric; they sum to 1 within 2e-6).
constexpr std::array<float, 7> taps{0.627123f, -0.186077f, 0.087929f, -0.043159f, 0.019597f, -0.007540f, 0.002128f};

// Value of the samples at `i` +- (2k + 1), the indices clamped to the known (even) ones.
template <class Get>
float interpolate(int i, int last_even, Get get) {
    float sum = 0;
    for (int k = 0; k < 7; ++k) {
        const int lo = std::max(i - (2 * k + 1), 0), hi = std::min(i + 2 * k + 1, last_even);
        sum += taps[static_cast<std::size_t>(k)] * (get(lo) + get(hi));
    }
    return sum;
}

}  // namespace

void reconstruct_yc(Image& image, int xs, int ys, const Chromaticities& chromaticities) {
    const int w = image.width(), h = image.height();
    auto at = [&](int x, int y, int c) -> float& { return image.row(y)[3 * static_cast<std::size_t>(x) + c]; };
    const bool filter = (xs == 1 || xs == 2) && (ys == 1 || ys == 2);
    if (filter) {
        if (xs == 2) {
            const int last_even = (w - 1) & ~1;
            parallel_for_rows(h, w, [&](const RowChunk& chunk) {
                for (int y = chunk.y0; y < chunk.y1; ++y) {
                    if (y % ys != 0) continue;
                    for (int c = 0; c < 3; c += 2)
                        for (int x = 1; x < w; x += 2)
                            at(x, y, c) = interpolate(x, last_even, [&](int j) { return at(j, y, c); });
                }
            });
        }
        if (ys == 2) {
            const int last_even = (h - 1) & ~1;
            parallel_for_rows(h, w, [&](const RowChunk& chunk) {
                for (int y = chunk.y0; y < chunk.y1; ++y) {
                    if (y % 2 == 0) continue;
                    for (int x = 0; x < w; ++x)
                        for (int c = 0; c < 3; c += 2)
                            at(x, y, c) = interpolate(y, last_even, [&](int j) { return at(x, j, c); });
                }
            });
        }
    } else {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; c += 2) at(x, y, c) = at(x - x % xs, y - y % ys, c);
    }
    // Luminance weights: row Y of RGB -> XYZ, normalised to sum 1.
    const auto m = rgb_to_xyz(chromaticities).value_or(*rgb_to_xyz(rec709_chromaticities));
    const double sum = m[1][0] + m[1][1] + m[1][2];
    const float yr = static_cast<float>(m[1][0] / sum), yg = static_cast<float>(m[1][1] / sum),
                yb = static_cast<float>(m[1][2] / sum);
    parallel_for_rows(h, w, [&](const RowChunk& chunk) {
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            auto row = image.row(y);
            for (int x = 0; x < w; ++x) {
                float* p = row.data() + 3 * static_cast<std::size_t>(x);
                const float ry = p[0], Y = p[1], by = p[2];
                if (ry == 0 && by == 0) {
                    p[0] = p[2] = Y;
                    continue;
                }
                const float r = (ry + 1) * Y, b = (by + 1) * Y;
                p[0] = r;
                p[1] = (Y - r * yr - b * yb) / yg;
                p[2] = b;
            }
        }
    });
}

}  // namespace hdrtone::io::exr
