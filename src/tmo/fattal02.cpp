// SPDX-License-Identifier: MIT
// Fattal et al. 2002, gradient-domain compression (operators.md section 2.6; fattal02.hpp).

#include "hdrtone/tmo/fattal02.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

#include "core/map.hpp"
#include "core/plane.hpp"
#include "core/poisson.hpp"
#include "core/pyramid.hpp"
#include "core/select.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/fattal02_internal.hpp"

namespace hdrtone::tmo {

namespace {

constexpr int min_level_size = 8;  // pyramid levels down to a smaller side of 8 (pfstmo's FFT path)
constexpr float min_gradient = 1e-4f;  // below this phi = 1 (pfstmo)
constexpr double log_offset = 1e-4;

// j = floor(log2(smaller side / reference)): how many pyramid levels the image is above the
// reference size (negative: below). 0 when reference_size is 0.
int size_octaves(int width, int height, int reference_size) {
    if (reference_size <= 0) return 0;
    const double r = static_cast<double>(std::min(width, height)) / reference_size;
    return static_cast<int>(std::floor(std::log2(r)));
}


// phi_k of one level, multiplied into `phi` (same size as the level).
void attenuate_level(std::span<const float> level, int w, int h, int k, double gradient_scale,
                     const Fattal02Params& p, Plane& phi) {
    const float* v = level.data();
    // Central differences (clamped at the border), per level-0 pixel and per reference pixel.
    const float scale = static_cast<float>(gradient_scale / std::ldexp(1.0, k + 1));
    Plane g(static_cast<std::size_t>(w) * h);
    for_each_pixel(w, h, [&](std::size_t i) {
        const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
        const float gx = v[y * static_cast<std::size_t>(w) + std::min(x + 1, w - 1)] -
                         v[y * static_cast<std::size_t>(w) + std::max(x - 1, 0)];
        const float gy = v[std::min(y + 1, h - 1) * static_cast<std::size_t>(w) + x] -
                         v[std::max(y - 1, 0) * static_cast<std::size_t>(w) + x];
        g[i] = std::sqrt(gx * gx + gy * gy) * scale;
    });
    const double mean = plane_mean(g, w, h);
    const double threshold = p.alpha * mean;
    if (!(threshold > 0)) return;  // a flat level: nothing to attenuate
    const double e = p.beta - 1.0;
    for_each_pixel(w, h, [&](std::size_t i) {
        if (g[i] < min_gradient) return;
        phi[i] *= static_cast<float>(std::pow((g[i] + p.noise) / threshold, e));
    });
}

// The values at two fractions lo <= hi of the sorted plane, pfstmo's index floor(fraction N).
std::pair<float, float> percentiles(std::span<const float> values, double lo, double hi) {
    auto index = [&](double f) {
        return std::min(values.size() - 1,
                        static_cast<std::size_t>(f * static_cast<double>(values.size())));
    };
    return {kth_smallest(values, index(lo)), kth_smallest(values, index(hi))};
}

}  // namespace

Plane fattal02_attenuation(std::span<const float> h, int width, int height,
                           const Fattal02Params& p) {
    const int octaves = size_octaves(width, height, p.reference_size);
    const int detail = std::max(0, p.detail_level + octaves);
    const double gradient_scale = std::ldexp(1.0, octaves);  // gradients per reference pixel
    // Levels 1.. of the pyramid; level 0 is h itself.
    std::vector<PlaneLevel> levels;
    auto level = [&](int k) { return k == 0 ? h : std::span<const float>(levels[k - 1].values); };
    auto level_width = [&](int k) { return k == 0 ? width : levels[k - 1].width; };
    auto level_height = [&](int k) { return k == 0 ? height : levels[k - 1].height; };
    for (int k = 0; level_width(k) / 2 >= min_level_size && level_height(k) / 2 >= min_level_size;
         ++k)
        levels.push_back(downsample2(level(k), level_width(k), level_height(k)));
    const int count = static_cast<int>(levels.size()) + 1;
    Plane phi(static_cast<std::size_t>(level_width(count - 1)) * level_height(count - 1), 1.0f);
    for (int k = count - 1; k >= 0; --k) {
        if (k >= detail)
            attenuate_level(level(k), level_width(k), level_height(k), k, gradient_scale, p, phi);
        if (k > 0) {
            phi = upsample2(phi, level_width(k), level_height(k), level_width(k - 1),
                            level_height(k - 1));
            levels.pop_back();  // level k is no longer needed
        }
    }
    return phi;
}

Plane fattal02_divergence(std::span<const float> h, std::span<const float> phi, int width,
                          int height) {
    Plane div(h.size());
    // G_x(x) = (H(x + 1) - H(x)) (Phi(x) + Phi(x + 1)) / 2 for x < W - 1, 0 across the border;
    // div = G_x(x) - G_x(x - 1) + G_y(y) - G_y(y - 1).
    auto gx = [&](std::size_t i, int x) {
        return x + 1 < width ? (h[i + 1] - h[i]) * 0.5f * (phi[i] + phi[i + 1]) : 0.0f;
    };
    auto gy = [&](std::size_t i, int y) {
        return y + 1 < height ? (h[i + width] - h[i]) * 0.5f * (phi[i] + phi[i + width]) : 0.0f;
    };
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * width + x;
                float d = gx(i, x) + gy(i, y);
                if (x > 0) d -= gx(i - 1, x - 1);
                if (y > 0) d -= gy(i - width, y - 1);
                div[i] = d;
            }
    });
    return div;
}

void fattal02_luminance(std::span<float> lum, int width, int height, const Fattal02Params& p,
                        std::vector<float>* contrast) {
    if (lum.empty()) return;
    const auto [lo, hi] = std::minmax_element(lum.begin(), lum.end());
    const double y_min = *lo, range = *hi - *lo;
    if (!(range > 0)) {  // a flat image: no gradients; it maps to 1
        std::fill(lum.begin(), lum.end(), 1.0f);
        if (contrast) contrast->assign(lum.size(), p.gamma);
        return;
    }
    // H = ln(100 (Y - Ymin) / (Ymax - Ymin) + 1e-4), written into lum.
    const float scale = static_cast<float>(100.0 / range), y0 = static_cast<float>(y_min);
    for_each_pixel(width, height, [&](std::size_t i) {
        lum[i] = std::log(scale * (lum[i] - y0) + static_cast<float>(log_offset));
    });
    Plane phi = fattal02_attenuation(lum, width, height, p);
    Plane u = fattal02_divergence(lum, phi, width, height);
    if (contrast) {
        contrast->resize(phi.size());
        for_each_pixel(width, height, [&](std::size_t i) { (*contrast)[i] = p.gamma * phi[i]; });
    }
    Plane().swap(phi);
    solve_poisson_neumann<float>(u, width, height);
    const float u_max = *std::max_element(u.begin(), u.end());
    for_each_pixel(width, height, [&](std::size_t i) {
        lum[i] = std::exp(p.gamma * (u[i] - u_max)) - static_cast<float>(log_offset);
    });
    Plane().swap(u);
    // Plain variables, not a structured binding: lambdas may not capture those before C++20's
    // P1091 (clang 14, which builds the fuzzers, refuses it).
    const auto points = percentiles(lum, p.black_point / 100.0, 1.0 - p.white_point / 100.0);
    const float black = points.first, white = points.second;
    const float span = white - black;
    for_each_pixel(width, height, [&](std::size_t i) {
        // pfstmo replaces values <= 0 by 1e-4 and keeps those in (0, 1e-4), which makes the map
        // non-monotone right above the black point; a floor at 1e-4 keeps it monotone.
        const float v = span > 0 ? (lum[i] - black) / span : 1.0f;
        lum[i] = std::max(v, static_cast<float>(log_offset));
    });
}

Image fattal02(Image image, const Fattal02Params& params) {
    Image out = map_luminance(std::move(image), params.color,
                              [&](std::span<float> lum, int w, int h, std::vector<float>* contrast) {
                                  fattal02_luminance(lum, w, h, params, contrast);
                              });
    return with_kind(std::move(out), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
