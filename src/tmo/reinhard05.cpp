// SPDX-License-Identifier: MIT
// Reinhard & Devlin 2005, photoreceptor-inspired dynamic range reduction (operators.md
// section 2.4).

#include "hdrtone/tmo/reinhard05.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hdrtone/color.hpp"
#include "tmo/color_transfer.hpp"
#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/luminance_stats.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double log_delta = 2.3e-5;  // offset of the log-average in the reference code


}  // namespace

Image reinhard05(Image image, const Reinhard05Params& p) {
    const int w = image.width(), h = image.height();
    if (image.pixel_count() == 0) return image;
    const LuminanceStats stats = luminance_stats(image, log_delta);  // no plane: L is recomputed per pixel

    // Channel means, deterministic per-chunk partials.
    using Sums = std::array<double, 3>;
    Sums c_av = parallel_reduce_rows(h, w, Sums{}, [&](const RowChunk& c) {
        Sums sum{};
        for (int y = c.y0; y < c.y1; ++y) {
            const float* px = image.row(y).data();
            for (int x = 0; x < 3 * w; ++x) sum[x % 3] += finite_non_negative(px[x]);
        }
        return sum;
    }, [](Sums a, const Sums& b) {
        for (int ch = 0; ch < 3; ++ch) a[ch] += b[ch];
        return a;
    });
    for (double& v : c_av) v /= static_cast<double>(image.pixel_count());

    // Key k = (ln L_max - L_log) / (ln L_max - ln L_min), contrast m = 0.3 + 0.7 k^1.4.
    // L_min is the smallest positive luminance (a zero would make k = 0).
    double m = p.contrast ? *p.contrast : 0.3;
    if (!p.contrast && stats.max > 0.0 && stats.min_positive < stats.max) {
        const double ln_max = std::log(stats.max), ln_min = std::log(stats.min_positive);
        const double k = std::clamp((ln_max - std::log(stats.log_average)) / (ln_max - ln_min), 0.0, 1.0);
        m = 0.3 + 0.7 * std::pow(k, 1.4);
    }
    const double f = std::exp(-static_cast<double>(p.brightness));
    const double c = p.chromatic, l = p.light;
    std::array<double, 3> global{};  // The global part of I_a per channel
    for (int ch = 0; ch < 3; ++ch) global[ch] = c * c_av[ch] + (1.0 - c) * stats.mean;

    // Adaptation I_a = l (c C + (1 - c) L) + (1 - l) I_global; response C / (C + (f I_a)^m).
    using Range = std::array<float, 2>;  // the smallest and largest response
    constexpr float inf = std::numeric_limits<float>::infinity();
    // Per row, in place: the values (f I_a) first, then their m-th powers in one array pass
    // (fast_math.hpp, within 0.55 ulp of pow in double), then the responses.
    const float m_f = static_cast<float>(m);
    const Range response_range = parallel_reduce_rows(h, w, Range{inf, -inf}, [&](const RowChunk& rc) {
        float lo = inf, hi = -inf;
        std::vector<float> adapted(3 * static_cast<std::size_t>(w));
        for (int y = rc.y0; y < rc.y1; ++y) {
            float* px = image.row(y).data();
            for (int x = 0; x < w; ++x) {
                const double lx = pixel_luminance(px + 3 * x);
                for (int ch = 0; ch < 3; ++ch) {
                    const double col = finite_non_negative(px[3 * x + ch]);
                    const double ia = l * (c * col + (1.0 - c) * lx) + (1.0 - l) * global[ch];
                    adapted[3 * x + ch] = static_cast<float>(f * ia);
                }
            }
            fast_pow_in_place(adapted, m_f);
            for (int i = 0; i < 3 * w; ++i) {
                const float col = finite_non_negative(px[i]);
                const float rf = col > 0.0f ? static_cast<float>(col / (static_cast<double>(col) + adapted[i])) : 0.0f;
                px[i] = rf;
                lo = std::min(lo, rf);
                hi = std::max(hi, rf);
            }
        }
        return Range{lo, hi};
    }, [](Range a, const Range& b) { return Range{std::min(a[0], b[0]), std::max(a[1], b[1])}; });
    const float lo = response_range[0], hi = response_range[1];
    // Normalise the responses of all three channels together to [0, 1].
    if (!(hi > lo)) return image;
    const float inv = 1.0f / (hi - lo);
    map_values_in_place(image, [=](float v) { return std::clamp((v - lo) * inv, 0.0f, 1.0f); });
    return with_kind(std::move(image), ImageKind::display_encoded);
}

}  // namespace hdrtone::tmo
