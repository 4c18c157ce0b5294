// SPDX-License-Identifier: MIT
// Kim & Kautz 2008, consistent tone reproduction (operators.md section 2.13).

#include "hdrtone/tmo/kimkautz08.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "core/select.hpp"

namespace hdrtone::tmo {

namespace {

struct LogStats {
    double sum = 0;  // of ln(L + delta)
    double min = std::numeric_limits<double>::infinity();
    double max = -std::numeric_limits<double>::infinity();
};

LogStats log_stats(std::span<const float> lum, int width, int height) {
    return parallel_reduce_rows(
        height, width, LogStats{},
        [&](const RowChunk& c) {
            LogStats s;
            const std::size_t end = static_cast<std::size_t>(c.y1) * width;
            for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) {
                const double l = std::log(lum[i] + kimkautz08_delta);
                s.sum += l;
                s.min = std::min(s.min, l);
                s.max = std::max(s.max, l);
            }
            return s;
        },
        [](LogStats a, const LogStats& b) {
            a.sum += b.sum;
            a.min = std::min(a.min, b.min);
            a.max = std::max(a.max, b.max);
            return a;
        });
}

void kimkautz08_luminance(std::span<float> lum, int width, int height, const KimKautz08Params& p) {
    if (lum.empty()) return;
    const LogStats s = log_stats(lum, width, height);
    const double mu = s.sum / static_cast<double>(lum.size());
    const double d0 = s.max - s.min;
    // Eq. 6: the display's log range over the scene's. A flat image (d0 = 0) needs no
    // compression: k1 = 1 makes k2 = 1 everywhere.
    const double k1 = d0 > 0 ? std::log(kimkautz08_display_max / kimkautz08_display_min) / d0 : 1.0;
    const double sigma = d0 / p.c1;
    const double inv_two_var = sigma > 0 ? 1.0 / (2.0 * sigma * sigma) : 0.0;
    const double c2 = p.c2;
    for_each_pixel(width, height, [&](std::size_t i) {
        const double d = std::log(lum[i] + kimkautz08_delta) - mu;
        const double w = std::exp(-d * d * inv_two_var);  // eq. 7
        const double k2 = (1.0 - k1) * w + k1;
        lum[i] = static_cast<float>(std::exp(c2 * k2 * d + mu));  // eq. 8
    });
    // The robust normalisation of Luminance HDR and HDR Toolbox: the 1st and 99th percentiles
    // of L_d (index floor(f N)) go to 0 and 1.
    const auto index = [&](double f) {
        return std::min(lum.size() - 1, static_cast<std::size_t>(f * static_cast<double>(lum.size())));
    };
    const std::size_t ranks[2] = {index(0.01), index(0.99)};
    float bounds[2] = {};
    kth_smallest(lum, ranks, bounds);
    const float lo = bounds[0], hi = bounds[1];
    const float range = hi - lo;
    for_each_pixel(width, height, [&](std::size_t i) {
        // A flat L_d (one value for 98 % of the pixels): every pixel at or above it is white.
        const float v = range > 0 ? (lum[i] - lo) / range : (lum[i] >= hi ? 1.0f : 0.0f);
        lum[i] = std::clamp(v, 0.0f, 1.0f);
    });
}

}  // namespace

Image kimkautz08(Image image, const KimKautz08Params& params) {
    return map_luminance(std::move(image), ColorParams{},
                         [&](std::span<float> lum, int width, int height, std::vector<float>*) {
                             kimkautz08_luminance(lum, width, height, params);
                         });
}

}  // namespace hdrtone::tmo
