// SPDX-License-Identifier: MIT
// Mantiuk, Myszkowski & Seidel 2006: the operator (operators.md section 2.7); the pyramid, the
// transducer and the solver are in mantiuk06_{pyramid,transducer,solver}.cpp.

#include "hdrtone/tmo/mantiuk06.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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
constexpr int equalization_bins = 4096;

// Section 5.1 weights: the inverse discrimination threshold at the target contrast.
inline float weight(float g) { return 1.0f / (0.038737f * std::pow(std::max(0.001f, std::abs(g)), 0.537756f)); }


// Contrast equalisation (section 6.2): responses are replaced by their rank, i.e. the
// cumulative histogram of |R| over all levels (both directions, the existing gradients only),
// times factor T_ref. Deterministic: one histogram, filled in order.
void equalize(m06::Plane& rx, m06::Plane& ry, const m06::Layout& layout, float factor) {
    float r_max = 0;
    for (float r : rx) r_max = std::max(r_max, std::abs(r));
    for (float r : ry) r_max = std::max(r_max, std::abs(r));
    if (!(r_max > 0)) return;
    std::vector<double> hist(equalization_bins + 1, 0.0);
    const double scale = equalization_bins / static_cast<double>(r_max);
    const auto bin = [&](float r) { return std::min(static_cast<double>(equalization_bins) - 1e-9, std::abs(r) * scale); };
    double count = 0;
    for (const m06::LevelSize& s : layout.levels)
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                if (x + 1 < s.width) { hist[static_cast<std::size_t>(bin(rx[i]))] += 1; count += 1; }
                if (y + 1 < s.height) { hist[static_cast<std::size_t>(bin(ry[i]))] += 1; count += 1; }
            }
    // cdf[j] = fraction of values in bins < j; values inside a bin interpolate linearly.
    std::vector<double> cdf(equalization_bins + 1, 0.0);
    for (int j = 0; j < equalization_bins; ++j) cdf[static_cast<std::size_t>(j) + 1] = cdf[static_cast<std::size_t>(j)] + hist[static_cast<std::size_t>(j)] / count;
    const double top = factor * m06::transducer_reference_max();
    const auto map = [&](float r) {
        const double b = bin(r);
        const std::size_t j = static_cast<std::size_t>(b);
        const double c = cdf[j] + (b - static_cast<double>(j)) * (cdf[j + 1] - cdf[j]);
        return static_cast<float>(r < 0 ? -top * c : top * c);
    };
    for (float& r : rx) r = map(r);
    for (float& r : ry) r = map(r);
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
        for_each_pixel(width, height, [&](std::size_t k) { pyr[k] = std::log10(std::max(lum[k], floor_l)); });
        m06::build_pyramid(pyr, layout);
        for (const m06::LevelSize& s : layout.levels)
            m06::gradients(std::span<const float>(pyr).subspan(s.offset, s.size()), s,
                           std::span<float>(gx).subspan(s.offset, s.size()), std::span<float>(gy).subspan(s.offset, s.size()));
        std::copy(pyr.begin(), pyr.begin() + static_cast<long>(lum.size()), lum.begin());  // x0 = input log luminance
    }
    // For Mantiuk 2009 colour: the overall compression, output decades over the input's robust range.
    double input_range = 0;
    if (contrast) {
        input_range = quantile(lum, high_quantile) - quantile(lum, low_quantile);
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
    const auto target = [&](float& g) {
        if (equalizing) return;
        to_r(g);
        g *= f;
        to_g(g);
    };
    // Each level's misfit counts per unit of image area (a level-k gradient stands for the
    // level-0 pixels of its cell), so every pyramid level weighs about equally in the total, as
    // in the reference implementations' sum of up-sampled divergences. Without it the coarse
    // levels would weigh 4^-k and the result would be nearly a single-level Poisson solve.
    m06::Plane wx = std::move(pyr), wy(layout.total);
    for (const m06::LevelSize& s : layout.levels)
        parallel_for_rows(s.height, s.width, [&](const RowChunk& ch) {
            for (int y = ch.y0; y < ch.y1; ++y)
                for (int x = 0; x < s.width; ++x) {
                    const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                    const float area = static_cast<float>(s.cols[static_cast<std::size_t>(x)] *
                                                          s.rows[static_cast<std::size_t>(y)]);
                    target(gx[i]);
                    target(gy[i]);
                    wx[i] = weight(gx[i]) * area;
                    wy[i] = weight(gy[i]) * area;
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
    const double l_min = quantile(lum, low_quantile), l_max = quantile(lum, high_quantile);
    const double c = l_max > l_min ? display_range / (l_max - l_min) : 1.0;
    const float cf = static_cast<float>(c), white = static_cast<float>(quantile(lum, white_quantile));
    for_each_pixel(width, height, [&](std::size_t k) { lum[k] = std::pow(10.0f, (lum[k] - white) * cf); });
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
