// SPDX-License-Identifier: MIT
// Mantiuk 2008, applying the tone curve: luminance through the curve (paper section 5, the
// curve is piecewise linear in log-log), colour by the Mantiuk 2009 correction
// C_out = (C / L)^s L_out with the exponent s of the local slope of the curve, then the inverse
// display model turns display luminance into pixel values (section 4).

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "hdrtone/color.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/mantiuk08_model.hpp"

namespace hdrtone::tmo {

namespace {

// Position of log10 luminance x between nodes: index and fraction, clamped to the node range.
struct NodePosition {
    int index;
    double fraction;
};

NodePosition node_position(double x) {
    const double f = (x - m08::log_min) / m08::node_step;
    if (!(f > 0)) return {0, 0};
    if (f >= m08::node_count - 1) return {m08::node_count - 2, 1};
    const int i = static_cast<int>(f);
    return {i, f - i};
}

double interpolate(const std::vector<double>& v, double x) {
    const NodePosition p = node_position(x);
    return v[p.index] + (v[p.index + 1] - v[p.index]) * p.fraction;
}

}  // namespace

double ToneCurve::log_display_at(double x) const { return interpolate(log_display, x); }
double ToneCurve::saturation_at(double x) const { return interpolate(saturation, x); }

namespace m08 {

// A fine table of log10 luminance -> (L_out, s) so the per-pixel work is one log10 and the
// colour powers; 32 entries per node keeps the error far below one 16-bit code value.
constexpr int per_node = 32;
constexpr int table_size = (node_count - 1) * per_node + 1;

CurveMap::CurveMap(const ToneCurve& curve, const DisplayModel& display)
    : table_l_(table_size),
      table_s_(table_size),
      offset_(static_cast<float>(display.black + display.reflected())),
      gain_(static_cast<float>(1 / (display.peak - display.black))),
      inv_gamma_(static_cast<float>(1 / display.gamma)) {
    for (int i = 0; i < table_size; ++i) {
        const double x = log_min + node_step * i / per_node;
        table_l_[i] = static_cast<float>(std::pow(10.0, curve.log_display_at(x)));
        table_s_[i] = static_cast<float>(curve.saturation_at(x));
    }
}

void CurveMap::map_rows(Image& band) const {
    // DisplayModel::pixel_value in float: the display's relative drive (l - offset) * gain,
    // clamped to [0, 1], then its gamma over the whole row (fast_pow_in_place keeps 0 and 1
    // exact and is within 0.55 ulp of pow in double).
    const float offset = offset_, gain = gain_;
    auto drive = [&](float l) {
        const float v = (l - offset) * gain;
        return v > 0 ? (v < 1 ? v : 1.0f) : 0.0f;  // NaN -> 0
    };
    constexpr float floor_value = static_cast<float>(luminance_floor);
    const int w = band.width();
    const std::vector<float>& table_l = table_l_;
    const std::vector<float>& table_s = table_s_;
    map_rows_in_place(band, [&](std::span<float> row) {
        for (int x = 0; x < w; ++x) {
            float* px = row.data() + 3 * x;
            const float l = std::max(luminance(px[0], px[1], px[2]), floor_value);  // NaN -> floor
            const float t = (std::log10(l) - static_cast<float>(log_min)) *
                            (per_node / static_cast<float>(node_step));
            float l_out, s;
            if (!(t > 0)) {
                l_out = table_l.front();
                s = table_s.front();
            } else if (t >= table_size - 1) {
                l_out = table_l.back();
                s = table_s.back();
            } else {
                const int i = static_cast<int>(t);
                const float a = t - i;
                l_out = table_l[i] + (table_l[i + 1] - table_l[i]) * a;
                s = table_s[i] + (table_s[i + 1] - table_s[i]) * a;
            }
            for (int ch = 0; ch < 3; ++ch) {
                const float ratio = std::max(px[ch] / l, floor_value);  // also NaN, negative
                px[ch] = drive(std::pow(ratio, s) * l_out);
            }
        }
        fast_pow_in_place(row, inv_gamma_);
    });
}

Image apply_tone_curve(Image image, const ToneCurve& curve, const DisplayModel& display) {
    CurveMap(curve, display).map_rows(image);
    return with_kind(std::move(image), ImageKind::display_encoded);
}

}  // namespace m08

Mantiuk08Result mantiuk08_with_curve(Image image, const Mantiuk08Params& params) {
    const m08::ConditionalDensity density =
        m08::conditional_density(image, params.pixels_per_degree, params.pfstmo_statistics);
    Mantiuk08Result result;
    result.curve = m08::optimise_tone_curve(density, params);
    result.image = m08::apply_tone_curve(std::move(image), result.curve, params.display);
    return result;
}

Image mantiuk08(Image image, const Mantiuk08Params& params) {
    return mantiuk08_with_curve(std::move(image), params).image;
}

}  // namespace hdrtone::tmo
