// SPDX-License-Identifier: MIT
// Ferwerda et al. 1996, threshold-versus-intensity matching (operators.md section 2.12),
// written from the paper. Luminance HDR's version renders black with its defaults and swaps
// R and G (operators.md); none of that is reproduced here.

#include "hdrtone/tmo/ferwerda96.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <span>
#include <utility>

#include "core/map.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double rod_saturation = 100.0;                 // sigma of k, cd/m^2 (Walraven-Valeton)
constexpr std::array<double, 3> rod_tint{1.05, 0.97, 1.27};  // the rod signal's RGB
// The default L_wa: 5 x the log-average luminance, exp(mean ln(L + 1e-4)) - 1e-4, the
// adaptation level Pattanaik et al. 2000 (a co-author's successor model, pattanaik00.cpp)
// derive from an image. The log-average is the usual estimate of the level the eye adapts to
// (Ward 1994, whose contrast-matching scale factor this model extends); HDR Toolbox's max / 2
// puts one highlight in charge of the whole image (a sun or a lamp: the rest is near black).
constexpr double adaptation_factor = 5.0;
constexpr double log_delta = 1e-4;

}  // namespace

double ferwerda96_log_tvi_photopic(double l) {
    const double x = std::log10(std::max(l, 1e-30));
    if (x <= -2.6) return -0.72;
    if (x >= 1.9) return x - 1.255;
    return std::pow(0.249 * x + 0.65, 2.7) - 0.72;
}

double ferwerda96_log_tvi_scotopic(double l) {
    const double x = std::log10(std::max(l, 1e-30));
    if (x <= -3.94) return -2.86;
    if (x >= -1.44) return x - 0.395;
    return std::pow(0.405 * x + 1.6, 2.18) - 2.86;
}

std::unique_ptr<StatsGatherer> ferwerda96_gatherer(const Ferwerda96Params& params) {
    return luminance_gatherer(log_delta, params.luminance_scale);
}

std::unique_ptr<RowMapper> ferwerda96_mapper(std::span<const double> stats, const Ferwerda96Params& params) {
    const float s = params.luminance_scale;
    const double l_dmax = params.display_max;
    const double l_da = params.display_adaptation ? *params.display_adaptation : l_dmax / 2;
    const double l_wa = params.world_adaptation
                            ? *params.world_adaptation
                            : adaptation_factor * (luminance_stats_from(stats).log_average - log_delta);
    if (!(l_wa > 0)) {  // a black image (the default L_wa of a black image is 0)
        return row_mapper([](Image& band) { map_values_in_place(band, [](float) { return 0.0f; }); });
    }
    // The scale factors of eq. 7 (cones) and 8 (rods), and the rods' share k.
    const double m_c = std::pow(10.0, ferwerda96_log_tvi_photopic(l_da) - ferwerda96_log_tvi_photopic(l_wa));
    const double m_r = std::pow(10.0, ferwerda96_log_tvi_scotopic(l_da) - ferwerda96_log_tvi_scotopic(l_wa));
    const double k = std::max(0.0, (rod_saturation - l_wa / 4) / (rod_saturation + l_wa));
    const float cone = static_cast<float>(m_c / l_dmax);
    std::array<float, 3> rod{};
    for (int c = 0; c < 3; ++c) rod[c] = static_cast<float>(rod_tint[c] * m_r * k / l_dmax);
    return row_mapper([=](Image& band) {
        band = map_pixels(std::move(band), [&](const float* in, float* o) {
            // The input in cd/m^2 (--luminance-scale), in the same pass.
            const float v[3] = {in[0] * s, in[1] * s, in[2] * s};
            const float l = pixel_luminance(v);
            const float r = finite_non_negative(v[0]), g = finite_non_negative(v[1]), b = finite_non_negative(v[2]);
            o[0] = std::clamp(cone * r + rod[0] * l, 0.0f, 1.0f);
            o[1] = std::clamp(cone * g + rod[1] * l, 0.0f, 1.0f);
            o[2] = std::clamp(cone * b + rod[2] * l, 0.0f, 1.0f);
        });
    });
}

Image ferwerda96(Image image, const Ferwerda96Params& params) {
    image = map_with_stats(std::move(image), ferwerda96_gatherer(params),
                           [&](std::span<const double> s) { return ferwerda96_mapper(s, params); });
    return with_kind(std::move(image), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
