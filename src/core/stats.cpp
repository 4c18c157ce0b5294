// SPDX-License-Identifier: MIT
#include "hdrtone/stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "hdrtone/color.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

struct Partial {
    std::array<double, 3> min{}, max{}, sum{};
    std::array<std::uint64_t, 3> finite{};
    double min_y = std::numeric_limits<double>::infinity();
    double max_y = -std::numeric_limits<double>::infinity();
    double min_pos_y = std::numeric_limits<double>::infinity();
    double log_sum = 0;
    std::uint64_t zero = 0, negative = 0, nonfinite = 0;
    Partial() {
        min.fill(std::numeric_limits<double>::infinity());
        max.fill(-std::numeric_limits<double>::infinity());
    }
};

void merge(Partial& into, const Partial& p) {
    for (int c = 0; c < 3; ++c) {
        into.min[c] = std::min(into.min[c], p.min[c]);
        into.max[c] = std::max(into.max[c], p.max[c]);
        into.sum[c] += p.sum[c];
        into.finite[c] += p.finite[c];
    }
    into.min_y = std::min(into.min_y, p.min_y);
    into.max_y = std::max(into.max_y, p.max_y);
    into.min_pos_y = std::min(into.min_pos_y, p.min_pos_y);
    into.log_sum += p.log_sum;
    into.zero += p.zero;
    into.negative += p.negative;
    into.nonfinite += p.nonfinite;
}

// Deterministic min or max over finite values.
template <typename Pick>
float reduce_values(const Image& image, float start, Pick pick) {
    const int w = image.width(), h = image.height();
    return parallel_reduce_rows(h, w, start, [&](const RowChunk& c) {
        float v = start;
        for (int y = c.y0; y < c.y1; ++y)
            for (float s : image.row(y))
                if (std::isfinite(s)) v = pick(v, s);
        return v;
    }, pick);
}

}  // namespace

float max_value(const Image& image) {
    float v = reduce_values(image, -std::numeric_limits<float>::infinity(),
                            [](float a, float b) { return std::max(a, b); });
    return std::isfinite(v) ? v : 0.0f;
}

float min_value(const Image& image) {
    float v = reduce_values(image, std::numeric_limits<float>::infinity(),
                            [](float a, float b) { return std::min(a, b); });
    return std::isfinite(v) ? v : 0.0f;
}

ImageStats compute_stats(const Image& image) {
    const int w = image.width(), h = image.height();
    const Partial all = parallel_reduce_rows(h, w, Partial{}, [&](const RowChunk& chunk) {
        Partial p;
        for (int y = chunk.y0; y < chunk.y1; ++y) {
            auto row = image.row(y);
            for (int x = 0; x < w; ++x) {
                bool all_finite = true;
                for (int c = 0; c < 3; ++c) {
                    double v = row[3 * x + c];
                    if (!std::isfinite(v)) {
                        ++p.nonfinite;
                        all_finite = false;
                        continue;
                    }
                    if (v == 0) ++p.zero;
                    if (v < 0) ++p.negative;
                    p.min[c] = std::min(p.min[c], v);
                    p.max[c] = std::max(p.max[c], v);
                    p.sum[c] += v;
                    ++p.finite[c];
                }
                double l = all_finite ? luminance(row[3 * x], row[3 * x + 1], row[3 * x + 2]) : 0.0;
                if (!all_finite) {
                    p.log_sum += std::log(1e-6);
                    continue;
                }
                p.min_y = std::min(p.min_y, l);
                p.max_y = std::max(p.max_y, l);
                if (l > 0) p.min_pos_y = std::min(p.min_pos_y, l);
                p.log_sum += std::log(1e-6 + std::max(l, 0.0));
            }
        }
        return p;
    }, [](Partial a, const Partial& p) {
        merge(a, p);
        return a;
    });

    ImageStats s;
    auto finite_or_zero = [](double v) { return std::isfinite(v) ? v : 0.0; };
    s.max_value = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < 3; ++c) {
        s.channels[c].min = finite_or_zero(all.min[c]);
        s.channels[c].max = finite_or_zero(all.max[c]);
        s.channels[c].mean = all.finite[c] ? all.sum[c] / all.finite[c] : 0.0;
        s.max_value = std::max(s.max_value, all.max[c]);
    }
    s.max_value = finite_or_zero(s.max_value);
    s.min_luminance = finite_or_zero(all.min_y);
    s.max_luminance = finite_or_zero(all.max_y);
    s.min_positive_luminance = finite_or_zero(all.min_pos_y);
    if (image.pixel_count() > 0)
        s.log_average_luminance = std::exp(all.log_sum / static_cast<double>(image.pixel_count()));
    if (s.min_positive_luminance > 0 && s.max_luminance > 0) {
        s.dynamic_range_stops = std::log2(s.max_luminance / s.min_positive_luminance);
        s.dynamic_range_decades = std::log10(s.max_luminance / s.min_positive_luminance);
    }
    s.zero_values = all.zero;
    s.negative_values = all.negative;
    s.nonfinite_values = all.nonfinite;
    return s;
}

}  // namespace hdrtone
