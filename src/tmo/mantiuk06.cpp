// SPDX-License-Identifier: MIT
// Mantiuk, Myszkowski & Seidel 2006: the operator (operators.md section 2.7); the pyramid, the
// transducer and the solver are in mantiuk06_{pyramid,transducer,solver}.cpp.

#include "hdrtone/tmo/mantiuk06.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <utility>
#include <vector>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "tmo/color_transfer.hpp"
#include "core/select.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/mantiuk06_model.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double min_relative_luminance = 1e-7;  // luminance floor, relative to the maximum
constexpr double display_range = 2.3;            // decades of the output (200:1)
constexpr double low_quantile = 0.001, high_quantile = 0.999;
// The display white: the 99.5th percentile maps to 1 (the 99.9th left real scenes 0.03-0.10
// TMQI below the same result scaled by its 99.5th; bench/results/2026-12-18_display_scale.md).
constexpr double white_quantile = 0.995;

// Section 5.1 weights: the inverse discrimination threshold at the target contrast,
// 1 / (0.038737 |G|^0.537756), as 2^(log2(1 / 0.038737) - 0.537756 log2 |G|). In float
// (fast_math.hpp) the relative error is about 1e-5, far below what moves the least-squares
// solution, and a loop of it vectorises (std::pow is a call per value).
constexpr float weight_log2_scale = 4.690144f;  // log2(1 / 0.038737)
constexpr float weight_exponent = 0.537756f;
inline float weight(float g) {
    return fast_exp2(weight_log2_scale - weight_exponent * fast_log2(std::max(0.001f, std::abs(g))));
}
constexpr float log10_of_2 = 0.30102999566f;
constexpr float log2_of_10 = 3.32192809489f;


// Contrast equalisation (section 6.2): each pixel's response vector (R_x, R_y) keeps its
// direction and gets the magnitude T_ref * factor * cdf(|R|), the cumulative distribution of the
// magnitudes over all levels, i.e. the contrasts' rank (histogram equalisation of contrast).
// The ranks come from a histogram on the magnitudes' float bit patterns, which are monotone in
// the value: with 11 mantissa bits kept, a bin spans 0.05 % of its value at every scale, so the
// ranks are those of a sort within that (linear bins over [0, max] put almost every contrast
// of a real image into the first bin and make the mapping nearly linear). Deterministic: the
// counts are integers.
void equalize(m06::Plane& rx, m06::Plane& ry, const m06::Layout& layout, float factor) {
    constexpr int drop_bits = 12;
    constexpr std::size_t bins = std::size_t{1} << (31 - drop_bits);
    const auto magnitude = [&](const m06::LevelSize& s, int x, int y, std::size_t i) {
        const float a = x + 1 < s.width ? rx[i] : 0.0f, b = y + 1 < s.height ? ry[i] : 0.0f;
        return std::sqrt(a * a + b * b);
    };
    const auto key = [](float m) { return std::bit_cast<std::uint32_t>(m); };  // m >= 0
    std::vector<std::uint32_t> hist(bins + 1, 0);
    double count = 0;
    for (const m06::LevelSize& s : layout.levels)
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                ++hist[key(magnitude(s, x, y, i)) >> drop_bits];
                count += 1;
            }
    if (!(count > 0)) return;
    // below[j]: the fraction of magnitudes in bins < j; inside a bin, linear in the bit pattern.
    std::vector<double> below(bins + 1, 0.0);
    double run = 0;
    for (std::size_t j = 0; j < bins; ++j) {
        below[j] = run / count;
        run += hist[j];
    }
    below[bins] = run / count;
    const double top = factor * m06::transducer_reference_max();
    for (const m06::LevelSize& s : layout.levels)
        parallel_for_rows(s.height, s.width, [&](const RowChunk& ch) {
            for (int y = ch.y0; y < ch.y1; ++y)
                for (int x = 0; x < s.width; ++x) {
                    const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                    const float m = magnitude(s, x, y, i);
                    if (!(m > 0)) continue;
                    const std::uint32_t k = key(m);
                    const std::size_t j = k >> drop_bits;
                    const double within = static_cast<double>(k & ((1u << drop_bits) - 1)) / (1u << drop_bits);
                    const double c = below[j] + within * (below[j + 1] - below[j]);
                    const float scale = static_cast<float>(top * c / m);
                    rx[i] *= scale;
                    ry[i] *= scale;
                }
        });
}

}  // namespace

Mantiuk06Report mantiuk06_luminance(std::span<float> lum, int width, int height, const Mantiuk06Params& p,
                                    std::vector<float>* contrast) {
    Mantiuk06Report report;
    if (lum.empty()) return report;
    const LuminanceStats stats = luminance_stats(lum, width, height, 1e-6);
    if (!(stats.max > 0.0)) {
        if (contrast) contrast->assign(lum.size(), 1.0f);
        return report;
    }
    const float floor_l = static_cast<float>(stats.max * min_relative_luminance);
    const m06::Layout layout = m06::make_layout(width, height);
    report.levels = static_cast<int>(layout.levels.size());
    // The log-luminance pyramid's storage is reused for the x weights (fresh memory costs page
    // faults).
    m06::Plane gx(layout.total), gy(layout.total), pyr(layout.total);
    {
        for_each_pixel(width, height, [&](std::size_t k) { pyr[k] = fast_log2(std::max(lum[k], floor_l)) * log10_of_2; });
        m06::build_pyramid(pyr, layout);
        for (const m06::LevelSize& s : layout.levels)
            m06::gradients(std::span<const float>(pyr).subspan(s.offset, s.size()), s,
                           std::span<float>(gx).subspan(s.offset, s.size()), std::span<float>(gy).subspan(s.offset, s.size()));
        std::copy(pyr.begin(), pyr.begin() + static_cast<long>(lum.size()), lum.begin());  // x0 = input log luminance
    }
    // For Mantiuk 2009 colour: the overall compression, output decades over the input's robust range.
    double input_range = 0;
    if (contrast) {
        float q[2];
        const double qs[2] = {low_quantile, high_quantile};
        quantiles(lum, qs, q);
        input_range = q[1] - q[0];
    }
    // To responses, process, and back to log contrast (section 4 and 6).
    const double d = p.detail;
    const auto to_r = [&](float& g) { g = static_cast<float>(m06::transducer(d * g)); };
    const auto to_g = [&](float& r) { r = static_cast<float>(m06::inverse_transducer(r) / d); };
    const auto each = [&](m06::Plane& v, auto f) {
        parallel_for(static_cast<int>((v.size() + 65535) / 65536), [&](int c) {
            const std::size_t i0 = static_cast<std::size_t>(c) * 65536, i1 = std::min(v.size(), i0 + 65536);
            for (std::size_t i = i0; i < i1; ++i) f(v[i]);
        });
    };
    // Contrast mapping is pointwise: one pass, fused with the weights below. Equalisation needs
    // the histogram of all responses first.
    const float f = p.factor;
    const bool equalizing = p.contrast_equalization;
    if (equalizing) {
        each(gx, to_r);
        each(gy, to_r);
        equalize(gx, gy, layout, f);
        each(gx, to_g);
        each(gy, to_g);
    }
    // Each level's misfit counts per unit of image area (a level-k gradient stands for the
    // level-0 pixels of its cell), so every pyramid level weighs about equally in the total, as
    // in the reference implementations' sum of up-sampled divergences. Without it the coarse
    // levels would weigh 4^-k and the result would be nearly a single-level Poisson solve.
    m06::Plane wx = std::move(pyr), wy(layout.total);
    for (const m06::LevelSize& s : layout.levels)
        parallel_for_rows(s.height, s.width, [&](const RowChunk& ch) {
            for (int y = ch.y0; y < ch.y1; ++y) {
                const std::size_t i0 = s.offset + static_cast<std::size_t>(y) * s.width;
                float* rx = gx.data() + i0;
                float* ry = gy.data() + i0;
                float* ox = wx.data() + i0;
                float* oy = wy.data() + i0;
                // The table look-ups of the targets, then the weights (a vectorised loop).
                if (!equalizing) {
                    m06::map_contrast_in_place({rx, static_cast<std::size_t>(s.width)}, d, f);
                    m06::map_contrast_in_place({ry, static_cast<std::size_t>(s.width)}, d, f);
                }
                const float row_area = static_cast<float>(s.rows[static_cast<std::size_t>(y)]);
                for (int x = 0; x < s.width; ++x) {
                    const float area = static_cast<float>(s.cols[static_cast<std::size_t>(x)]) * row_area;
                    ox[x] = weight(rx[x]) * area;
                    oy[x] = weight(ry[x]) * area;
                }
            }
        });
    m06::Workspace ws;
    const m06::System sys = m06::make_system(layout, std::move(gx), std::move(gy), std::move(wx),
                                             std::move(wy), &ws.ap);
    // Start from the multiple of the input log luminance that best solves the system (the
    // minimiser of the energy along that direction): the targets are compressed contrasts.
    {
        m06::Plane& al = ws.ap;
        al.resize(lum.size());
        const double lal = m06::apply(sys, lum, al, ws.scratch);
        const double alpha = lal > 0 ? m06::dot(lum, sys.b, width, height) / lal : 0.0;
        const float a = static_cast<float>(alpha);
        for_each_pixel(width, height, [&](std::size_t k) { lum[k] *= a; });
    }
    const m06::SolveReport solved = m06::solve(sys, lum, p.tolerance, p.max_iterations, ws);
    report.iterations = solved.iterations;
    report.relative_residual = solved.relative_residual;
    report.converged = solved.converged;
    // Section 6.1: the robust range of the result onto the display's 2.3 decades.
    float q[3];
    const double qs[3] = {low_quantile, high_quantile, white_quantile};
    quantiles(lum, qs, q);
    const double l_min = q[0], l_max = q[1];
    const double c = l_max > l_min ? display_range / (l_max - l_min) : 1.0;
    const float cf = static_cast<float>(c), white = q[2];
    const float cf2 = cf * log2_of_10;
    for_each_pixel(width, height, [&](std::size_t k) { lum[k] = fast_exp2((lum[k] - white) * cf2); });
    if (contrast) contrast->assign(lum.size(), input_range > 0 ? static_cast<float>(display_range / input_range) : 1.0f);
    return report;
}

Image mantiuk06(Image image, const Mantiuk06Params& params) {
    Image out = map_luminance(std::move(image), params.color,
                              [&](std::span<float> lum, int w, int h, std::vector<float>* contrast) {
                                  mantiuk06_luminance(lum, w, h, params, contrast);
                              });
    return with_kind(std::move(out), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
