// SPDX-License-Identifier: MIT
#include "tmo/luminance_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tmo/color_transfer.hpp"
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
    const Partial total = parallel_reduce_rows(height, width, Partial{}, [&](const RowChunk& c) {
        Partial p;
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) {
            const double l = lum_at(i);
            p.log_sum += std::log(delta + l);
            p.sum += l;
            p.max = std::max(p.max, l);
            if (l > 0) p.min_pos = std::min(p.min_pos, l);
        }
        return p;
    }, [](Partial a, const Partial& p) {
        a.log_sum += p.log_sum;
        a.sum += p.sum;
        a.max = std::max(a.max, p.max);
        a.min_pos = std::min(a.min_pos, p.min_pos);
        return a;
    });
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
    return parallel_reduce_rows(image.height(), image.width(), 0.0f, [&](const RowChunk& c) {
        float m = 0.0f;
        for (int y = c.y0; y < c.y1; ++y) {
            const float* p = image.row(y).data();
            for (int x = 0; x < image.width(); ++x) m = std::max(m, pixel_luminance(p + 3 * x));
        }
        return m;
    }, [](float a, float b) { return std::max(a, b); });
}

LuminanceStats luminance_stats(const Image& image, double delta) {
    const float* v = image.values().data();
    return reduce(image.width(), image.height(), delta, [=](std::size_t i) { return pixel_luminance(v + 3 * i); });
}

}  // namespace hdrtone::tmo
