// SPDX-License-Identifier: MIT
// Drago et al. 2003, adaptive logarithmic mapping (operators.md section 2.3).

#include "hdrtone/tmo/drago03.hpp"

#include <cmath>

#include "hdrtone/parallel.hpp"
#include "tmo/luminance_stats.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double log_delta = 1e-4;  // the reference code's offset in the world adaptation log-average

}  // namespace

std::vector<float> drago03_luminance(std::span<const float> lum, int width, int height,
                                     const Drago03Params& p, std::vector<float>* contrast) {
    const std::size_t n = lum.size();
    std::vector<float> out(n, 0.0f);
    if (contrast) contrast->assign(n, 1.0f);
    if (n == 0) return out;
    const LuminanceStats stats = luminance_stats(lum, width, height, log_delta);
    if (!(stats.max > 0.0)) return out;
    // The world luminance is scaled by its log-average (section 4, L_w / L_wa), so L_wmax is
    // max(L) / L_wa.
    const double inv_avg = 1.0 / stats.log_average;
    const double l_max = stats.max * inv_avg;
    // The final mapping (section 3) with L_dmax = 100 cd/m^2: the factor L_dmax * 0.01 is 1.
    const double norm = 1.0 / std::log10(l_max + 1.0);
    // The bias power function of Perlin and Hoffert, exponent log(b) / log(0.5).
    const double bias_p = std::log(static_cast<double>(p.bias)) / std::log(0.5);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t k = static_cast<std::size_t>(c.y0) * width; k < end; ++k) {
            const double lw = lum[k] * inv_avg;
            const double t = std::pow(lw / l_max, bias_p);
            const double base = std::log(2.0 + 8.0 * t);  // the log base moves from 2 to 10 with L_w / L_wmax
            const double num = std::log1p(lw);
            out[k] = static_cast<float>(norm * num / base);
            if (contrast) {
                // d ln L_d / d ln L_w = L_w / ((1 + L_w) ln(1 + L_w)) - 8 p t / ((2 + 8 t) ln(2 + 8 t))
                const double first = lw > 0 ? lw / ((1.0 + lw) * num) : 1.0;
                (*contrast)[k] = static_cast<float>(first - 8.0 * bias_p * t / ((2.0 + 8.0 * t) * base));
            }
        }
    });
    return out;
}

Image drago03(const Image& image, const Drago03Params& params) {
    return map_luminance(image, params.color, [&](std::span<const float> lum, int w, int h, std::vector<float>* c) {
        return drago03_luminance(lum, w, h, params, c);
    });
}

}  // namespace hdrtone::tmo
