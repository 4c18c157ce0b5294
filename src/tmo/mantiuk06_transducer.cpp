// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006, section 3: the transducer that turns a log10 contrast G into a response
// in JND units, computed here from the paper's contrast discrimination threshold (no copied
// table): R(W) = integral_0^W dw / dW(w) with W = 10^|G| - 1 and
// dW(W) = 0.0928 W^1.08 + 0.0046 W^-0.183.

#include <algorithm>
#include <cmath>
#include <vector>

#include "tmo/mantiuk06_model.hpp"

namespace hdrtone::tmo::m06 {

namespace {

double threshold(double w) { return 0.0928 * std::pow(w, 1.08) + 0.0046 * std::pow(w, -0.183); }

constexpr double g_max = 12.0;          // decades covered by the tables (beyond: extrapolated)
constexpr int g_steps_per_decade = 1024;  // forward table step 1/1024 decade
constexpr int r_steps = 1 << 15;          // inverse table entries

struct Tables {
    std::vector<double> forward;  // T at G = i / g_steps_per_decade
    std::vector<double> inverse;  // G at R = j * r_step
    double r_step = 0;
    double forward_end_slope = 0, inverse_end_slope = 0;

    Tables() {
        const int n = static_cast<int>(g_max * g_steps_per_decade);
        forward.resize(static_cast<std::size_t>(n) + 1);
        const auto weber = [](double g) { return std::pow(10.0, g) - 1.0; };
        // First interval: the integrand w^0.183 / 0.0046 near 0 is not smooth; integrate in
        // u = ln w (dw = w du) from w = 1e-12, where the rest is below 1e-12 JND.
        const double w1 = weber(1.0 / g_steps_per_decade);
        forward[0] = 0;
        {
            const double u0 = std::log(1e-12), u1 = std::log(w1);
            constexpr int n1 = 4096;
            double sum = 0;
            for (int i = 0; i < n1; ++i) {
                const double w = std::exp(u0 + (i + 0.5) * (u1 - u0) / n1);
                sum += w / threshold(w);
            }
            forward[1] = sum * (u1 - u0) / n1;
        }
        for (int i = 2; i <= n; ++i) {
            // Simpson's rule on [w_a, w_b]; the integrand is smooth away from 0.
            const double wa = weber(static_cast<double>(i - 1) / g_steps_per_decade);
            const double wb = weber(static_cast<double>(i) / g_steps_per_decade);
            const double wm = 0.5 * (wa + wb);
            forward[static_cast<std::size_t>(i)] =
                forward[static_cast<std::size_t>(i) - 1] +
                (wb - wa) / 6.0 * (1.0 / threshold(wa) + 4.0 / threshold(wm) + 1.0 / threshold(wb));
        }
        forward_end_slope = (forward[n] - forward[n - 1]) * g_steps_per_decade;
        // Inverse on a uniform grid of R by walking the monotone forward table.
        r_step = forward[n] / r_steps;
        inverse.resize(static_cast<std::size_t>(r_steps) + 1);
        int i = 0;
        for (int j = 0; j <= r_steps; ++j) {
            const double r = std::min(j * r_step, forward[n]);
            while (i < n - 1 && forward[static_cast<std::size_t>(i) + 1] < r) ++i;
            const double r0 = forward[static_cast<std::size_t>(i)], r1 = forward[static_cast<std::size_t>(i) + 1];
            const double t = r1 > r0 ? std::clamp((r - r0) / (r1 - r0), 0.0, 1.0) : 0.0;
            inverse[static_cast<std::size_t>(j)] = (i + t) / g_steps_per_decade;
        }
        inverse_end_slope = 1.0 / forward_end_slope;
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

double lookup(const std::vector<double>& table, double pos, double end_slope_per_step) {
    const double last = static_cast<double>(table.size() - 1);
    if (pos >= last) return table.back() + (pos - last) * end_slope_per_step;
    const std::size_t i = static_cast<std::size_t>(pos);
    const double t = pos - static_cast<double>(i);
    return table[i] + t * (table[i + 1] - table[i]);
}

}  // namespace

double transducer(double g) {
    const Tables& t = tables();
    const double a = std::abs(g);
    const double r = lookup(t.forward, a * g_steps_per_decade, t.forward_end_slope / g_steps_per_decade);
    return g < 0 ? -r : r;
}

double inverse_transducer(double r) {
    const Tables& t = tables();
    const double a = std::abs(r);
    const double g = lookup(t.inverse, a / t.r_step, t.inverse_end_slope * t.r_step);
    return r < 0 ? -g : g;
}

void map_contrast_in_place(std::span<float> g, double detail, float factor) {
    const Tables& t = tables();
    const double fwd_slope = t.forward_end_slope / g_steps_per_decade;
    const double inv_slope = t.inverse_end_slope * t.r_step;
    for (float& v : g) {
        const double dg = detail * v;
        const double r = lookup(t.forward, std::abs(dg) * g_steps_per_decade, fwd_slope);
        const float rf = static_cast<float>(dg < 0 ? -r : r) * factor;
        const double back = lookup(t.inverse, std::abs(static_cast<double>(rf)) / t.r_step, inv_slope);
        v = static_cast<float>((rf < 0 ? -back : back) / detail);
    }
}

double transducer_reference_max() { return transducer(std::log10(1.0 + 10510.0)); }

}  // namespace hdrtone::tmo::m06
