// SPDX-License-Identifier: MIT
// Ashikhmin 2002 (operators.md section 2.8; formulas in include/hdrtone/tmo/ashikhmin02.hpp).

#include "hdrtone/tmo/ashikhmin02.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/gaussian.hpp"
#include "core/map.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/luminance_stats.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double display_max = 500.0;  // L_dmax, cd/m^2 (the paper's display)

// C(L) of eq. 3, in float for the per-pixel passes and in double for the public function.
template <typename T>
T capacity(T l) {
    if (l < T(0.0034)) return l / T(0.0014);
    if (l < T(1)) return T(2.4483) + std::log(l / T(0.0034)) / T(0.4027);
    if (l < T(7.2444)) return T(16.5630) + (l - T(1)) / T(0.4027);
    return T(32.0693) + std::log(l / T(7.2444)) / T(0.0556);
}

// The threshold-versus-intensity function of section 3, cd/m^2: the piecewise-linear fit of
// which C is the integral (C' = 1 / TVI; the pieces meet within 1e-3 of each other).
template <typename T>
T tvi(T l) {
    if (l < T(0.0034)) return T(0.0014);
    if (l < T(1)) return T(0.4027) * l;
    if (l < T(7.2444)) return T(0.4027);
    return T(0.0556) * l;
}

}  // namespace

double ashikhmin02_tvi(double l) { return tvi(l); }

double ashikhmin02_capacity(double l) { return capacity(l); }

namespace {

// ashikhmin02_adaptation into a plane that is not zero-filled first (the pass of s = 1 writes
// every value; a serial fill and its page faults, otherwise).
Plane adaptation(std::span<const float> lum, int width, int height, const Ashikhmin02Params& p) {
    const float undecided = std::numeric_limits<float>::quiet_NaN();
    Plane adapt(lum.size());
    if (lum.empty()) return adapt;
    if (p.max_scale < 1) {
        std::fill(adapt.begin(), adapt.end(), undecided);
        return adapt;
    }
    // G_sigma for sigma = 1 .. 2 max_scale, each blurred once: G_2s of step s is G_s of step 2s
    // (and G_{s-1} of step 2s + 1), so 3/4 of the 2 max_scale blurs are distinct. A plane is
    // released to `spare` after its last use and reused (fresh memory costs page faults).
    std::vector<Plane> blurred(2 * static_cast<std::size_t>(p.max_scale) + 1);
    std::vector<Plane> spare;
    Plane scratch;
    auto blur = [&](int sigma) -> const Plane& {
        Plane& g = blurred[sigma];
        if (g.empty()) {
            if (!spare.empty()) {
                g = std::move(spare.back());
                spare.pop_back();
            }
            gaussian_blur(lum, width, height, sigma, g, scratch);
        }
        return g;
    };
    auto release = [&](int sigma) {
        if (sigma < 1 || blurred[sigma].empty()) return;
        spare.push_back(std::move(blurred[sigma]));
        blurred[sigma] = Plane{};
    };
    const float t = p.threshold;
    int last = p.max_scale;  // the scale whose G_s the pixels still undecided take
    for (int s = 1; s <= p.max_scale; ++s) {
        const Plane& cur = blur(s);
        const Plane& twice = blur(2 * s);
        const Plane& chosen = s == 1 ? cur : blurred[s - 1];
        const std::size_t left = parallel_reduce_rows(height, width, std::size_t{0},
            [&](const RowChunk& c) {
                // Branch-free (an unconditional store, a count of 0 or 1), so that the loop
                // vectorises: on real images most pixels stay undecided to the largest scale.
                std::size_t n = 0;
                const std::size_t end = static_cast<std::size_t>(c.y1) * width;
                const bool first = s == 1;
                for (std::size_t k = static_cast<std::size_t>(c.y0) * width; k < end; ++k) {
                    const float g = cur[k], a = first ? undecided : adapt[k];
                    // LC(s) >= t, written without a division (G_s may be 0: then LC is
                    // undefined and the pixel keeps growing its neighbourhood, as a flat black
                    // area should).
                    const bool hit = std::abs(g - twice[k]) >= t * g && g > 0.0f;
                    const bool open = std::isnan(a);  // not decided by a smaller scale
                    adapt[k] = open && hit ? chosen[k] : a;
                    n += open && !hit;
                }
                return n;
            },
            [](std::size_t a, std::size_t b) { return a + b; });
        release(s - 1);
        if (2 * s > p.max_scale) release(2 * s);
        if (left == 0) {
            last = 0;
            break;
        }
    }
    if (last > 0) {
        const Plane& g = blurred[last];
        for_each_pixel(width, height, [&](std::size_t k) {
            if (std::isnan(adapt[k])) adapt[k] = g[k];  // every scale within the threshold
        });
    }
    return adapt;
}

}  // namespace

std::vector<float> ashikhmin02_adaptation(std::span<const float> lum, int width, int height,
                                          const Ashikhmin02Params& p) {
    const Plane adapt = adaptation(lum, width, height, p);
    return {adapt.begin(), adapt.end()};
}

void ashikhmin02_luminance(std::span<float> lum, int width, int height,
                           const Ashikhmin02Params& p) {
    if (lum.empty()) return;
    const LuminanceStats stats = luminance_stats(lum, width, height, 1e-4);
    const double c_min = ashikhmin02_capacity(stats.min_positive);
    const double c_range = ashikhmin02_capacity(stats.max) - c_min;
    if (!(stats.max > 0.0) || !(c_range > 0.0)) {  // black or flat: TM is undefined
        for_each_pixel(width, height, [&](std::size_t k) { lum[k] = lum[k] > 0.0f ? 1.0f : 0.0f; });
        return;
    }
    // TM(L) / L_dmax, so that the output is L_d / L_dmax.
    const float cmin = static_cast<float>(c_min), inv_range = static_cast<float>(1.0 / c_range);
    auto tm = [&](float l) { return std::max(0.0f, (capacity(l) - cmin) * inv_range); };
    if (p.simple) {
        for_each_pixel(width, height, [&](std::size_t k) { lum[k] = tm(lum[k]); });
        return;
    }
    const Plane adapt = adaptation(lum, width, height, p);
    const bool eq4 = p.detail == AshikhminDetail::capacity;
    const float dmax = static_cast<float>(display_max);
    for_each_pixel(width, height, [&](std::size_t k) {
        const float l = lum[k], la = adapt[k];
        if (!(la > 0.0f)) {
            lum[k] = tm(l);
            return;
        }
        const float tma = tm(la);
        if (eq4) {
            // Eq. 4: the detail L - L_a keeps its size in threshold steps, (L - L_a) / TVI(L_a)
            // in the world and the same count of TVI(TM(L_a)) on the display. In cd/m^2:
            // TM(L_a) = dmax tma; the result divided by dmax again. Where both levels are in
            // the Weber range (TVI proportional to L) this is eq. 2. Luminance HDR scales the
            // detail by C(TM(L_a)) / C(L_a), capacities instead of thresholds: about 2-10x less
            // detail (flat) on photopic scenes.
            const float gain = tvi(dmax * tma) / tvi(la);
            lum[k] = std::max(0.0f, tma + gain * (l - la) / dmax);
        } else {
            lum[k] = l * tma / la;
        }
    });
}

Image ashikhmin02(Image image, const Ashikhmin02Params& params) {
    Image out = map_luminance(std::move(image), params.color,
                              [&](std::span<float> lum, int w, int h, std::vector<float>*) {
                                  ashikhmin02_luminance(lum, w, h, params);
                              });
    return with_kind(std::move(out), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
