// SPDX-License-Identifier: MIT
// Drago et al. 2003, adaptive logarithmic mapping (operators.md section 2.3).

#include "hdrtone/tmo/drago03.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double log_delta = 1e-4;  // the reference code's offset in the world adaptation log-average

}  // namespace

namespace {

// The curve L_w -> L_d for an image's statistics (the world adaptation log-average and max).
class DragoCurve {
public:
    DragoCurve(const LuminanceStats& stats, const Drago03Params& p) : black_(!(stats.max > 0.0)) {
        if (black_) return;
        // The world luminance is scaled by its log-average (section 4, L_w / L_wa), so L_wmax
        // is max(L) / L_wa.
        inv_avg_ = 1.0 / stats.log_average;
        l_max_ = stats.max * inv_avg_;
        // The final mapping (section 3) with L_dmax = 100 cd/m^2: the factor L_dmax * 0.01 is 1.
        norm_ = 1.0 / std::log10(l_max_ + 1.0);
        // The bias power function of Perlin and Hoffert, exponent log(b) / log(0.5).
        bias_p_ = std::log(static_cast<double>(p.bias)) / std::log(0.5);
    }

    float operator()(float l) const {
        if (black_) return 0.0f;
        const Terms t = terms(l);
        return static_cast<float>(norm_ * t.num / t.base);
    }

    // d ln L_d / d ln L_w = L_w / ((1 + L_w) ln(1 + L_w)) - 8 p t / ((2 + 8 t) ln(2 + 8 t))
    float slope(float l) const {
        if (black_) return 1.0f;
        const Terms t = terms(l);
        const double first = t.lw > 0 ? t.lw / ((1.0 + t.lw) * t.num) : 1.0;
        return static_cast<float>(first - 8.0 * bias_p_ * t.t / ((2.0 + 8.0 * t.t) * t.base));
    }

private:
    struct Terms {
        double lw, t, base, num;
    };
    Terms terms(float l) const {
        const double lw = l * inv_avg_;
        const double t = std::pow(lw / l_max_, bias_p_);
        // The log base moves from 2 to 10 with L_w / L_wmax.
        return {lw, t, std::log(2.0 + 8.0 * t), std::log1p(lw)};
    }

    bool black_;
    double inv_avg_ = 0, l_max_ = 0, norm_ = 0, bias_p_ = 0;
};

}  // namespace

void drago03_luminance(std::span<float> lum, int width, int height, const Drago03Params& p,
                       std::vector<float>* contrast) {
    const DragoCurve curve(luminance_stats(lum, width, height, log_delta), p);
    if (contrast) contrast->resize(lum.size());
    for_each_pixel(width, height, [&](std::size_t k) {
        if (contrast) (*contrast)[k] = curve.slope(lum[k]);
        lum[k] = curve(lum[k]);
    });
}

std::unique_ptr<StatsGatherer> drago03_gatherer() { return luminance_gatherer(log_delta); }

std::unique_ptr<RowMapper> drago03_mapper(std::span<const double> stats, const Drago03Params& params) {
    const DragoCurve curve(luminance_stats_from(stats), params);
    const ColorParams color = params.color;
    return row_mapper([=](Image& band) {
        band = map_luminance_curve(
            std::move(band), color, [&](float l) { return curve(l); }, [&](float l) { return curve.slope(l); });
    });
}

Image drago03(Image image, const Drago03Params& params) {
    return map_with_stats(std::move(image), drago03_gatherer(),
                          [&](std::span<const double> s) { return drago03_mapper(s, params); });
}

}  // namespace hdrtone::tmo
