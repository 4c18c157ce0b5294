// SPDX-License-Identifier: MIT
#include "tmo/luminance_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hdrtone/color_transfer.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::tmo {

namespace {

// The reduction over the n = width x height luminances lum_at(i), i in row-major order.
template <typename LumAt>
LuminanceStats reduce(int width, int height, double delta, LumAt lum_at) {
    struct Partial {
        double log_sum = 0, sum = 0, max = 0;
        double min_pos = std::numeric_limits<double>::infinity();
    };
    std::vector<Partial> partial(row_chunk_count(height, width));
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        Partial p;
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) {
            const double l = lum_at(i);
            p.log_sum += std::log(delta + l);
            p.sum += l;
            p.max = std::max(p.max, l);
            if (l > 0) p.min_pos = std::min(p.min_pos, l);
        }
        partial[c.index] = p;
    });
    Partial total;
    for (const Partial& p : partial) {
        total.log_sum += p.log_sum;
        total.sum += p.sum;
        total.max = std::max(total.max, p.max);
        total.min_pos = std::min(total.min_pos, p.min_pos);
    }
    const double n = static_cast<double>(width) * height;
    LuminanceStats s;
    if (!(n > 0)) return s;
    s.log_average = std::exp(total.log_sum / n);
    s.max = total.max;
    s.min_positive = std::isfinite(total.min_pos) ? total.min_pos : 0.0;
    s.mean = total.sum / n;
    return s;
}

}  // namespace

LuminanceStats luminance_stats(std::span<const float> lum, int width, int height, double delta) {
    return reduce(width, height, delta, [&](std::size_t i) { return lum[i]; });
}

float max_luminance(const Image& image) {
    std::vector<float> partial(row_chunk_count(image.height(), image.width()), 0.0f);
    parallel_for_rows(image.height(), image.width(), [&](const RowChunk& c) {
        float m = 0.0f;
        for (int y = c.y0; y < c.y1; ++y) {
            const float* p = image.row(y).data();
            for (int x = 0; x < image.width(); ++x) m = std::max(m, pixel_luminance(p + 3 * x));
        }
        partial[c.index] = m;
    });
    return partial.empty() ? 0.0f : *std::max_element(partial.begin(), partial.end());
}

LuminanceStats luminance_stats(const Image& image, double delta) {
    const float* v = image.values().data();
    return reduce(image.width(), image.height(), delta, [=](std::size_t i) { return pixel_luminance(v + 3 * i); });
}

}  // namespace hdrtone::tmo
