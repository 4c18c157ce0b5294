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

namespace {

struct Weights {
    float r, g, b;
};

// Y, RY, BY (in G, R, B) -> RGB, in place; R = G = B = Y when both chroma values are 0.
void yc_to_rgb(float* p, const Weights& yw) {
    const float ry = p[0], Y = p[1], by = p[2];
    if (ry == 0 && by == 0) {
        p[0] = p[2] = Y;
        return;
    }
    const float r = (ry + 1) * Y, b = (by + 1) * Y;
    p[0] = r;
    p[1] = (Y - r * yw.r - b * yw.b) / yw.g;
    p[2] = b;
}

float saturation(const float* p) {
    const float hi = std::max(p[0], std::max(p[1], p[2])), lo = std::min(p[0], std::min(p[1], p[2]));
    return hi > 0 ? 1 - lo / hi : 0;
}

// RgbaInputFile's last step: a pixel much more saturated than its four diagonal neighbours
// (chroma reconstruction overshoots at sharp edges) is desaturated towards its largest
// component, keeping its luminance.
void fix_saturation(const float* above, const float* in, const float* below, float* out, int w, const Weights& yw) {
    auto at = [w](const float* row, int x) { return row + 3 * static_cast<std::size_t>(std::clamp(x, 0, w - 1)); };
    for (int x = 0; x < w; ++x) {
        const float* p = at(in, x);
        float* o = out + 3 * static_cast<std::size_t>(x);
        o[0] = p[0], o[1] = p[1], o[2] = p[2];
        const float mean = std::min(1.0f, 0.25f * (saturation(at(above, x - 1)) + saturation(at(above, x + 1)) +
                                                   saturation(at(below, x - 1)) + saturation(at(below, x + 1))));
        const float s = saturation(p);
        if (!(s > mean)) continue;
        const float limit = std::min(1.0f, 1 - (1 - mean) * 0.25f);
        if (!(s > limit)) continue;
        const float f = limit / s, hi = std::max(p[0], std::max(p[1], p[2]));
        for (int c = 0; c < 3; ++c) o[c] = std::max(hi - (hi - p[c]) * f, 0.0f);
        const float y_in = p[0] * yw.r + p[1] * yw.g + p[2] * yw.b;
        const float y_out = o[0] * yw.r + o[1] * yw.g + o[2] * yw.b;
        if (y_out > 0)
            for (int c = 0; c < 3; ++c) o[c] *= y_in / y_out;
    }
}

}  // namespace

void reconstruct_yc(Image& image, int xs, int ys, const Chromaticities& chromaticities) {
    const int w = image.width(), h = image.height();
    auto at = [&](int x, int y, int c) -> float& { return image.row(y)[3 * static_cast<std::size_t>(x) + c]; };
    // Luminance weights: row Y of RGB -> XYZ, normalised to sum 1.
    const auto m = rgb_to_xyz(chromaticities).value_or(*rgb_to_xyz(rec709_chromaticities));
    const double sum = m[1][0] + m[1][1] + m[1][2];
    const Weights yw{static_cast<float>(m[1][0] / sum), static_cast<float>(m[1][1] / sum), static_cast<float>(m[1][2] / sum)};
    if (xs == 2 && ys == 2) {
        // RgbaInputFile's own case. Horizontally at the even rows, then the odd rows
        // vertically, with a row above and below the image (clamped like the library's reads)
        // for the saturation step.
        const int last_even_x = (w - 1) & ~1, last_even_y = (h - 1) & ~1;
        parallel_for_rows(h, w, [&](const RowChunk& chunk) {
            for (int y = chunk.y0; y < chunk.y1; ++y) {
                if (y % 2 != 0) continue;
                for (int c = 0; c < 3; c += 2)
                    for (int x = 1; x < w; x += 2)
                        at(x, y, c) = interpolate(x, last_even_x, [&](int j) { return at(j, y, c); });
            }
        });
        Image ext(w, h + 2, Image::Uninitialized{});  // rows -1 .. h
        auto ex = [&](int x, int y, int c) -> float& { return ext.row(y + 1)[3 * static_cast<std::size_t>(x) + c]; };
        for (int x = 0; x < w; ++x) {
            ex(x, -1, 1) = at(x, 0, 1);  // row -1 reads as row 0, then is filtered as an odd row
            for (int c = 0; c < 3; c += 2) ex(x, -1, c) = interpolate(-1, last_even_y, [&](int j) { return at(x, j, c); });
            for (int c = 0; c < 3; ++c) ex(x, h, c) = at(x, std::max(h - 2, 0), c);  // row h reads as the last even row
        }
        parallel_for_rows(h, w, [&](const RowChunk& chunk) {
            for (int y = chunk.y0; y < chunk.y1; ++y) {
                for (int x = 0; x < w; ++x) {
                    ex(x, y, 1) = at(x, y, 1);
                    for (int c = 0; c < 3; c += 2)
                        ex(x, y, c) = y % 2 == 0 ? at(x, y, c) : interpolate(y, last_even_y, [&](int j) { return at(x, j, c); });
                }
            }
        });
        parallel_for_rows(h + 2, w, [&](const RowChunk& chunk) {
            for (int y = chunk.y0; y < chunk.y1; ++y) {
                float* row = ext.row(y).data();
                for (int x = 0; x < w; ++x) yc_to_rgb(row + 3 * static_cast<std::size_t>(x), yw);
            }
        });
        parallel_for_rows(h, w, [&](const RowChunk& chunk) {
            for (int y = chunk.y0; y < chunk.y1; ++y)
                fix_saturation(ext.row(y).data(), ext.row(y + 1).data(), ext.row(y + 2).data(), image.row(y).data(), w, yw);
        });
        return;
    }
    // Other samplings (RgbaInputFile does not read them): each chroma sample covers its pixels.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; c += 2) at(x, y, c) = at(x - x % xs, y - y % ys, c);
    parallel_for_rows(h, w, [&](const RowChunk& chunk) {
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            float* row = image.row(y).data();
            for (int x = 0; x < w; ++x) yc_to_rgb(row + 3 * static_cast<std::size_t>(x), yw);
        }
    });
}

}  // namespace hdrtone::io::exr
