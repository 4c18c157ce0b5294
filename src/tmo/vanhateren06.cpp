// SPDX-License-Identifier: MIT
// van Hateren 2006, the static cone model (operators.md section 2.14).

#include "hdrtone/tmo/vanhateren06.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

// Nodes of the response table per decade of retinal illuminance: the response is smooth in
// log I (its second derivative in log10 I stays below 1.2), so linear interpolation over
// 1/256 decade is within 2e-6 of it.
constexpr int nodes_per_decade = 256;

// Below this many trolands the response is 1 - x(I)/x(0) < 2e-8: the table starts here.
constexpr double min_trolands = 1e-6;

// The response as a table over log2 I between the image's darkest positive and brightest
// retinal illuminance; I below the table's start maps to 0.
class ResponseTable {
public:
    ResponseTable(double i_min, double i_max) {
        lo_ = std::log2(std::max(i_min, min_trolands));
        const double hi = std::log2(std::max(i_max, std::max(i_min, min_trolands)));
        const int n = std::max(2, static_cast<int>(std::ceil((hi - lo_) * nodes_per_decade / std::log2(10.0))) + 2);
        step_ = std::max((hi - lo_) / (n - 2), 1e-9);
        inv_step_ = 1.0 / step_;
        values_.resize(n);
        for (int k = 0; k < n; ++k) values_[k] = static_cast<float>(vanhateren06_response(std::exp2(lo_ + k * step_)));
    }

    float operator()(float trolands) const {
        if (!(trolands > 0.0f)) return 0.0f;
        const double t = (fast_log2(trolands) - lo_) * inv_step_;
        if (!(t > 0.0)) return t > -1e-3 ? values_.front() : static_cast<float>(vanhateren06_response(trolands));
        // Also infinite or far beyond the table (a value near the largest float times the scale):
        // compared before the conversion, which would be undefined.
        if (!(t < static_cast<double>(values_.size() - 1))) return values_.back();
        const std::size_t i = static_cast<std::size_t>(t);
        const float f = static_cast<float>(t - static_cast<double>(i));
        return values_[i] + (values_[i + 1] - values_[i]) * f;
    }

    // d ln response / d ln I, for ColorMode::mantiuk09: from neighbouring nodes.
    float slope(float trolands) const {
        const float r = (*this)(trolands);
        const float up = (*this)(trolands * 1.01f);
        return r > 0.0f ? static_cast<float>(std::log(up / r) / std::log(1.01)) : 1.0f;
    }

private:
    double lo_ = 0, step_ = 1, inv_step_ = 1;
    std::vector<float> values_;
};

}  // namespace

double vanhateren06_outer_segment(double trolands) {
    const double rhs = 1.0 / (vanhateren06_c_beta + vanhateren06_k_beta * std::max(trolands, 0.0));
    // f(x) = a x^5 + x^4 - rhs is convex and increasing for x > 0, and both rhs^(1/4) and
    // (rhs / a)^(1/5) are at or above its root: Newton from the smaller one descends to it
    // monotonically.
    const double a = vanhateren06_a_c;
    double x = std::min(std::pow(rhs, 0.25), std::pow(rhs / a, 0.2));
    for (int it = 0; it < 100; ++it) {
        const double x3 = x * x * x;
        const double f = (a * x + 1.0) * x3 * x - rhs;
        const double df = (5.0 * a * x + 4.0) * x3;
        const double next = x - f / df;
        if (!(next < x)) break;  // converged: Newton from above stops decreasing
        x = next;
    }
    return x;
}

double vanhateren06_response(double trolands) {
    static const double x_max = vanhateren06_outer_segment(0.0);
    return std::clamp(1.0 - vanhateren06_outer_segment(trolands) / x_max, 0.0, 1.0);
}

std::unique_ptr<StatsGatherer> vanhateren06_gatherer() { return luminance_gatherer(0.0); }

std::unique_ptr<RowMapper> vanhateren06_mapper(std::span<const double> stats, const VanHateren06Params& params) {
    const LuminanceStats s = luminance_stats_from(stats);
    const float area = params.pupil_area * params.luminance_scale;
    const ColorParams color = params.color;
    return row_mapper([table = ResponseTable(s.min_positive * area, s.max * area), area, color](Image& band) {
        band = map_luminance_curve(
            std::move(band), color, [&](float l) { return table(l * area); },
            [&](float l) { return table.slope(l * area); });
        // The ratio can push a saturated pixel's channel above the response, and above 1: the
        // display cannot show it, so it is clipped here (the result is final display values).
        map_values_in_place(band, [](float v) { return std::min(v, 1.0f); });
    });
}

Image vanhateren06(Image image, const VanHateren06Params& params) {
    image = map_with_stats(std::move(image), vanhateren06_gatherer(),
                           [&](std::span<const double> s) { return vanhateren06_mapper(s, params); });
    return with_kind(std::move(image), ImageKind::display_encoded);
}

}  // namespace hdrtone::tmo
