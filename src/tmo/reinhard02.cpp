// SPDX-License-Identifier: MIT
// Reinhard et al. 2002, photographic tone reproduction (operators.md section 2.1).
// Equation numbers are those of the SIGGRAPH paper unless marked JGT.

#include "hdrtone/tmo/reinhard02.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/gaussian.hpp"
#include "core/map.hpp"
#include "hdrtone/tmo/display_curves.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double log_delta = 1e-5;   // eq. 1: the delta of the log-average
constexpr double scale_ratio = 1.6;  // section 3: successive scales differ by 1.6
// eq. 5: R_i(x, y) = exp(-(x^2 + y^2) / (alpha s)^2) / (pi (alpha s)^2) with alpha = 1/(2 sqrt 2):
// a Gaussian of standard deviation sigma = alpha s / sqrt 2 = s / 4 pixels.
constexpr double sigma_per_scale = 0.25;

// The authors' code integrates the profile over each pixel (erf differences); over a unit
// pixel that adds the variance of a unit box, 1/12, which matters only at the finest scales.
double scale_sigma(double s) {
    const double sigma = sigma_per_scale * s;
    return std::sqrt(sigma * sigma + 1.0 / 12.0);
}

// Automatic dodging and burning (section 3.2): V_i = L_s (*) R_i for s_i = 1.6^i; per pixel,
// the first scale whose activity |V_i - V_{i+1}| / (2^phi a / s_i^2 + V_i) (eq. 7) exceeds
// epsilon (eq. 8) gives the adaptation V_{i*}; none: the last scale. As in the authors' code
// the pixel takes V of that first scale, and the result is L_s / (1 + V_{i*}) (eq. 9).
Plane local_adaptation(std::span<const float> scaled, int width, int height, const Reinhard02Params& p,
                       float key) {
    const int scales = std::max(1, p.scales);
    // Two planes and a scratch plane for all the scales, reused (not one fresh plane per scale).
    Plane centre, surround, scratch;
    gaussian_blur(scaled, width, height, scale_sigma(1.0), centre, scratch);
    if (scales == 1) return centre;
    // Written for every pixel by the first scale; NaN marks a pixel whose scale is not decided
    // yet (blurs of finite values are finite).
    Plane adapt(scaled.size());
    constexpr float undecided = std::numeric_limits<float>::quiet_NaN();
    const double two_phi_a = std::exp2(static_cast<double>(p.phi)) * key;
    double s = 1.0;
    for (int i = 0; i + 1 < scales; ++i, s *= scale_ratio) {
        gaussian_blur(scaled, width, height, scale_sigma(s * scale_ratio), surround, scratch);
        const float norm = static_cast<float>(two_phi_a / (s * s));
        const float eps = p.epsilon;
        const bool first = i == 0;
        for_each_pixel(width, height, [&](std::size_t k) {
            if (!first && !std::isnan(adapt[k])) return;
            const float activity = (centre[k] - surround[k]) / (norm + centre[k]);
            adapt[k] = std::abs(activity) > eps ? centre[k] : undecided;
        });
        std::swap(centre, surround);
    }
    for_each_pixel(width, height, [&](std::size_t k) {
        if (std::isnan(adapt[k])) adapt[k] = centre[k];
    });
    return adapt;
}

}  // namespace

float reinhard02_estimate_key(std::span<const float> lum, double log_average) {
    std::vector<float> positive;
    positive.reserve(lum.size());
    for (float l : lum)
        if (l > 0.0f) positive.push_back(l);
    if (positive.empty() || !(log_average > 0.0)) return 0.18f;
    auto percentile = [&](double q) {
        const std::size_t k = static_cast<std::size_t>(q * static_cast<double>(positive.size() - 1));
        std::nth_element(positive.begin(), positive.begin() + static_cast<long>(k), positive.end());
        return static_cast<double>(positive[k]);
    };
    const double lo = std::log2(percentile(0.01));
    const double hi = std::log2(percentile(0.99));
    if (!(hi > lo)) return 0.18f;
    // JGT eq. 6 (the key of a scene from where its log-average sits in its range).
    const double f = (2.0 * std::log2(log_average) - lo - hi) / (hi - lo);
    return static_cast<float>(0.18 * std::pow(4.0, f));
}

namespace {

// eq. 2: L_s = a / L_av * L, and the white point of eq. 4 in scaled luminance.
struct Scaling {
    float key, scale, white;
};

Scaling scaling(const LuminanceStats& stats, float key, const Reinhard02Params& p) {
    const float scale = static_cast<float>(key / stats.log_average);
    return {key, scale, p.white ? *p.white : static_cast<float>(scale * stats.max)};
}

}  // namespace

void reinhard02_luminance(std::span<float> lum, int width, int height, const Reinhard02Params& p,
                          std::vector<float>* contrast) {
    const std::size_t n = lum.size();
    if (n == 0) return;
    const LuminanceStats stats = luminance_stats(lum, width, height, log_delta);
    const Scaling sc = scaling(stats, p.auto_key ? reinhard02_estimate_key(lum, stats.log_average) : p.key, p);
    // In place: the plane holds L_s from here on.
    for_each_pixel(width, height, [&](std::size_t k) { lum[k] *= sc.scale; });
    if (contrast) contrast->assign(n, 1.0f);

    if (p.local) {
        const Plane adapt = local_adaptation(lum, width, height, p, sc.key);
        for_each_pixel(width, height, [&](std::size_t k) {
            const float v = std::max(adapt[k], 0.0f);
            lum[k] /= 1.0f + v;
            // The base layer is compressed like x / (1 + x) at x = V: slope 1 / (1 + V).
            if (contrast) (*contrast)[k] = 1.0f / (1.0f + v);
        });
        return;
    }
    // eq. 4: L_d = L_s (1 + L_s / L_white^2) / (1 + L_s)
    for_each_pixel(width, height, [&](std::size_t k) {
        if (contrast) (*contrast)[k] = reinhard_extended_slope(lum[k], sc.white);
        lum[k] = reinhard_extended(lum[k], sc.white);
    });
}

std::unique_ptr<StatsGatherer> reinhard02_gatherer(const Reinhard02Params& params) {
    if (params.local || params.auto_key) return nullptr;
    return luminance_gatherer(log_delta);
}

std::unique_ptr<RowMapper> reinhard02_mapper(std::span<const double> stats, const Reinhard02Params& params) {
    const Scaling sc = scaling(luminance_stats_from(stats), params.key, params);
    const ReinhardExtendedCurve curve(sc.white);
    const ColorParams color = params.color;
    return row_mapper([=](Image& band) {
        band = map_luminance_curve(
            std::move(band), color, [=](float l) { return curve(l * sc.scale); },
            [=](float l) { return curve.slope(l * sc.scale); });
    });
}

Image reinhard02(Image image, const Reinhard02Params& params) {
    if (params.local || image.empty()) {
        return map_luminance(std::move(image), params.color, [&](std::span<float> lum, int w, int h, std::vector<float>* c) {
            reinhard02_luminance(lum, w, h, params, c);
        });
    }
    // The global operator as statistics and a map, without a luminance plane (one only for
    // --auto-key's percentiles); the same arithmetic as reinhard02_luminance.
    if (!params.auto_key) {
        return map_with_stats(std::move(image), reinhard02_gatherer(params),
                              [&](std::span<const double> s) { return reinhard02_mapper(s, params); });
    }
    const LuminanceStats stats = luminance_stats(image, log_delta);
    Reinhard02Params with_key = params;
    with_key.key = reinhard02_estimate_key(luminance_plane(image), stats.log_average);
    reinhard02_mapper(luminance_stats_vector(stats), with_key)->map_rows(image);
    return image;
}

}  // namespace hdrtone::tmo
