// SPDX-License-Identifier: MIT
// Durand & Dorsey 2002, base/detail decomposition with the bilateral filter (operators.md
// section 2.5). Section numbers are the paper's.

#include "hdrtone/tmo/durand02.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/bilateral.hpp"
#include "core/fast_math.hpp"
#include "core/huge_pages.hpp"
#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "core/select.hpp"

namespace hdrtone::tmo {

namespace {

// Robust extremes of the base layer (pfstmo's choice; the paper takes the plain extremes,
// which a few specular pixels would decide).
constexpr double base_low_quantile = 0.01;
constexpr double base_high_quantile = 0.995;
constexpr double spatial_fraction = 0.02;  // section 6: sigma_s = 2 % of the image size
// The display white: the output's 99.9th percentile of luminance maps to 1. With the base top
// at 1 (the paper), the details above it clipped 11-30 % of the pixels of real scenes
// (bench/results/2026-12-18_display_scale.md); the base contrast is unchanged.
constexpr double output_white_quantile = 0.999;
constexpr float log10_of_2 = 0.30102999566f;
constexpr float log2_of_10 = 3.32192809489f;

// The largest value of a luminance plane and its smallest positive one (+inf when none is).
struct Extremes {
    float max = 0.0f, min_positive = std::numeric_limits<float>::infinity();
};
Extremes extremes(std::span<const float> lum, int width, int height) {
    return parallel_reduce_rows(height, width, Extremes{}, [&](const RowChunk& c) {
        Extremes e;
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) {
            const float l = lum[i];
            e.max = std::max(e.max, l);
            e.min_positive = std::min(e.min_positive, l > 0.0f ? l : e.min_positive);
        }
        return e;
    }, [](Extremes a, const Extremes& b) {
        return Extremes{std::max(a.max, b.max), std::min(a.min_positive, b.min_positive)};
    });
}

}  // namespace

float durand02_sigma_spatial(const Durand02Params& p, int width, int height) {
    if (p.sigma_spatial) return *p.sigma_spatial;
    return std::max(1.0f, static_cast<float>(spatial_fraction * std::max(width, height)));
}

void durand02_luminance(std::span<float> lum, int width, int height, const Durand02Params& p,
                        std::vector<float>* contrast) {
    if (lum.empty()) return;
    const Extremes ext = extremes(lum, width, height);
    if (!(ext.max > 0.0f)) {  // black stays black
        if (contrast) contrast->assign(lum.size(), 1.0f);
        return;
    }
    // Section 6: log10 luminance; zeros take the smallest positive value (the log of 0 has no
    // place in a bilateral filter).
    const float floor_l = ext.min_positive;
    // fast_math.hpp's log2 and exp2 (relative error 2e-7 and 1e-7) vectorise; std:: is a call
    // per value.
    for_each_pixel(width, height, [&](std::size_t k) { lum[k] = fast_log2(std::max(lum[k], floor_l)) * log10_of_2; });
    // Not zero-filled (the filter writes every value), on huge pages (fewer page faults).
    std::vector<float, detail::HugePageAllocator<float>> base(lum.size());
    bilateral_grid(lum, width, height,
                   {.sigma_spatial = durand02_sigma_spatial(p, width, height), .sigma_range = p.sigma_range}, base);
    float b_range[2];
    const double b_qs[2] = {base_low_quantile, base_high_quantile};
    quantiles(base, b_qs, b_range);
    const double b_min = b_range[0], b_max = b_range[1];
    // The compression factor; a base already within the target range is not expanded.
    const double target = std::log10(static_cast<double>(p.contrast));
    const double c = b_max > b_min ? std::min(1.0, target / (b_max - b_min)) : 1.0;
    const float cf = static_cast<float>(c), top = static_cast<float>(b_max);
    for_each_pixel(width, height, [&](std::size_t k) {
        const float detail = lum[k] - base[k];
        lum[k] = (base[k] - top) * cf + detail;  // l_out, log10
    });
    const float white = static_cast<float>(quantile(lum, output_white_quantile));
    for_each_pixel(width, height, [&](std::size_t k) { lum[k] = fast_exp2(log2_of_10 * (lum[k] - white)); });
    if (contrast) contrast->assign(lum.size(), cf);
}

Image durand02(Image image, const Durand02Params& params) {
    Image out = map_luminance(std::move(image), params.color,
                              [&](std::span<float> lum, int w, int h, std::vector<float>* contrast) {
                                  durand02_luminance(lum, w, h, params, contrast);
                              });
    return with_kind(std::move(out), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
