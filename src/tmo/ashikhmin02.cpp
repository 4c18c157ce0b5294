// SPDX-License-Identifier: MIT
// Ashikhmin 2002 (operators.md section 2.8; formulas in include/hdrtone/tmo/ashikhmin02.hpp).

#include "hdrtone/tmo/ashikhmin02.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/gaussian.hpp"
#include "core/huge_pages.hpp"
#include "core/map.hpp"
#include "core/pyramid.hpp"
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

// The resolution each G_sigma is computed at: 1 (full), 2 or 4 (a box-averaged plane blurred
// there and enlarged bilinearly; the 1/4 plane is the 1/2 one box-averaged again, which is the
// 4 x 4 box but at odd edges). The f x f box and the bilinear enlargement add a variance of
// factor^2 / 4 pixels^2 between them (a box of f: (f^2 - 1) / 12; the bilinear weights, over
// the f phases: (2 f^2 + 1) / 12), so the coarse blur takes sigma_c = sqrt(sigma^2 - f^2 / 4) / f
// and the result is a Gaussian of sigma to within the interpolation's error, which shrinks as
// 1 / sigma^2 (measurements in bench/results/2026-12-18_ashikhmin02.md).
// From sigma 4 at 1/2 and from 8 at 1/4 (coarse sigma >= 1.9); sigma 1-3 stay at full
// resolution, where a coarse plane would have to carry most of the blur in the box and the
// interpolation. Planes under 16 coarse pixels a side stay at full resolution too.
int blur_factor(int sigma, int width, int height) {
    const int side = std::min(width, height);
    if (sigma >= 8 && side >= 64) return 4;
    if (sigma >= 4 && side >= 32) return 2;
    return 1;
}

// A full-size working plane, on transparent huge pages (a fresh 4 KiB page costs a fault).
using BigPlane = std::vector<float, detail::HugePageAllocator<float>>;

// G_sigma at its resolution: `full` (factor 1) or `coarse` (the factor's plane, blurred).
struct Blurred {
    int factor = 0;  // 0: not needed
    BigPlane full;
    PlaneLevel coarse;
};

// The adaptation luminance L_a row by row: on_row(y, la) for every row y (in parallel), la the
// row's L_a (NaN where max_scale < 1). Every G_sigma is blurred first; the scale search then
// runs along each row, so no full-size L_a plane is needed and the rows of the coarse G_sigma
// are enlarged only as far as the search goes.
template <typename OnRow>
void adaptation_rows(std::span<const float> lum, int width, int height, const Ashikhmin02Params& p,
                     OnRow on_row) {
    const float undecided = std::numeric_limits<float>::quiet_NaN();
    if (lum.empty()) return;
    const int top = 2 * std::max(p.max_scale, 0);
    // G_sigma for sigma = 1 .. 2 max_scale, each blurred once: G_2s of step s is G_s of step 2s
    // (and G_{s-1} of step 2s + 1), so 3/4 of the 2 max_scale blurs are distinct.
    std::vector<Blurred> g(static_cast<std::size_t>(top) + 1);
    PlaneLevel reduced[3];  // the luminance box-averaged by 2 ([1]) and by 2 again ([2])
    std::vector<BilinearRows> upsamplers;
    upsamplers.reserve(2);
    const BilinearRows* up[3] = {};
    BigPlane scratch;
    Plane coarse_scratch;
    for (int sigma = 1; sigma <= top; ++sigma) {
        if (sigma > p.max_scale && sigma % 2 != 0) continue;
        Blurred& b = g[sigma];
        b.factor = blur_factor(sigma, width, height);
        if (b.factor == 1) {
            b.full.resize(lum.size());
            scratch.resize(lum.size());
            gaussian_blur(lum, width, height, sigma, std::span<float>(b.full),
                          std::span<float>(scratch));
            continue;
        }
        const int level = b.factor == 2 ? 1 : 2;
        if (reduced[level].values.empty()) {
            if (reduced[1].values.empty()) reduced[1] = box_downsample(lum, width, height, 2);
            if (level == 2)
                reduced[2] =
                    box_downsample(reduced[1].values, reduced[1].width, reduced[1].height, 2);
            upsamplers.emplace_back(reduced[level].width, reduced[level].height, width, height,
                                    b.factor);
            up[level] = &upsamplers.back();
        }
        const PlaneLevel& base = reduced[level];
        const double f = b.factor, sc = std::sqrt(double(sigma) * sigma - f * f / 4) / f;
        b.coarse.width = base.width, b.coarse.height = base.height;
        gaussian_blur(base.values, base.width, base.height, sc, b.coarse.values, coarse_scratch);
    }
    scratch = BigPlane{};
    const float t = p.threshold;
    const int widest = reduced[1].values.empty() ? 1 : reduced[1].width;
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        // a[]: the row's L_a; rows[]: the rows of the coarse G_sigma, enlarged when first needed.
        std::vector<float> a(width), work(widest);
        std::vector<float> rows(static_cast<std::size_t>(top + 1) * width);
        std::vector<int> row_of(static_cast<std::size_t>(top) + 1, -1);
        for (int y = c.y0; y < c.y1; ++y) {
            const std::size_t at = static_cast<std::size_t>(y) * width;
            auto row = [&](int sigma) -> const float* {
                const Blurred& b = g[sigma];
                if (b.factor == 1) return b.full.data() + at;
                float* r = rows.data() + static_cast<std::size_t>(sigma) * width;
                if (row_of[sigma] != y) {
                    up[b.factor == 2 ? 1 : 2]->row(b.coarse.values, y, r, work.data());
                    row_of[sigma] = y;
                }
                return r;
            };
            std::fill(a.begin(), a.end(), undecided);
            std::size_t left = 0;
            for (int s = 1; s <= p.max_scale; ++s) {
                const float* cur = row(s);
                const float* twice = row(2 * s);
                const float* chosen = row(s == 1 ? 1 : s - 1);
                // Branch-free (an unconditional store, a count of 0 or 1), so that the loop
                // vectorises: on real images most pixels stay undecided to the largest scale.
                left = 0;
                for (int x = 0; x < width; ++x) {
                    const float gs = cur[x], ax = a[x];
                    // LC(s) >= t, written without a division (G_s may be 0: then LC is
                    // undefined and the pixel keeps growing its neighbourhood, as a flat black
                    // area should).
                    const bool hit = std::abs(gs - twice[x]) >= t * gs && gs > 0.0f;
                    const bool open = std::isnan(ax);  // not decided by a smaller scale
                    a[x] = open && hit ? chosen[x] : ax;
                    left += open && !hit;
                }
                if (left == 0) break;  // the whole row is decided
            }
            if (left > 0) {
                const float* last = row(p.max_scale);  // every scale within the threshold
                for (int x = 0; x < width; ++x)
                    if (std::isnan(a[x])) a[x] = last[x];
            }
            on_row(y, static_cast<const float*>(a.data()));
        }
    });
}

}  // namespace

std::vector<float> ashikhmin02_adaptation(std::span<const float> lum, int width, int height,
                                          const Ashikhmin02Params& p) {
    std::vector<float> adapt(lum.size());
    adaptation_rows(lum, width, height, p, [&](int y, const float* la) {
        std::copy(la, la + width, adapt.begin() + static_cast<std::ptrdiff_t>(y) * width);
    });
    return adapt;
}

void ashikhmin02_luminance(std::span<float> lum, int width, int height,
                           const Ashikhmin02Params& p) {
    if (lum.empty()) return;
    const LuminanceStats stats = luminance_stats(lum, width, height, 1e-4);
    // C, TVI and the display are in cd/m^2: the input times `scale`. (L_a / L and L - L_a need
    // it only where they meet an absolute level, so the plane itself is not scaled.)
    const float scale = p.luminance_scale;
    const double c_min = ashikhmin02_capacity(scale * stats.min_positive);
    const double c_range = ashikhmin02_capacity(scale * stats.max) - c_min;
    if (!(stats.max > 0.0) || !(c_range > 0.0)) {  // black or flat: TM is undefined
        for_each_pixel(width, height, [&](std::size_t k) { lum[k] = lum[k] > 0.0f ? 1.0f : 0.0f; });
        return;
    }
    // TM(L) / L_dmax, so that the output is L_d / L_dmax.
    const float cmin = static_cast<float>(c_min), inv_range = static_cast<float>(1.0 / c_range);
    auto tm = [&](float l) { return std::max(0.0f, (capacity(scale * l) - cmin) * inv_range); };
    if (p.simple) {
        for_each_pixel(width, height, [&](std::size_t k) { lum[k] = tm(lum[k]); });
        return;
    }
    const bool eq4 = p.detail == AshikhminDetail::capacity;
    const float dmax = static_cast<float>(display_max);
    // Row y of lum is read by the blurs only, which are done before the first row comes: it is
    // overwritten in place.
    adaptation_rows(lum, width, height, p, [&](int y, const float* adapt) {
        float* row = lum.data() + static_cast<std::size_t>(y) * width;
        for (int x = 0; x < width; ++x) {
            const float l = row[x], la = adapt[x];
            if (!(la > 0.0f)) {
                row[x] = tm(l);
                continue;
            }
            const float tma = tm(la);
            if (eq4) {
                // Eq. 4: the detail L - L_a keeps its size in threshold steps, (L - L_a) /
                // TVI(L_a) in the world and the same count of TVI(TM(L_a)) on the display. In
                // cd/m^2: TM(L_a) = dmax tma; the result divided by dmax again. Where both
                // levels are in the Weber range (TVI proportional to L) this is eq. 2. Luminance
                // HDR scales the detail by C(TM(L_a)) / C(L_a), capacities instead of
                // thresholds: about 2-10x less detail (flat) on photopic scenes.
                const float gain = tvi(dmax * tma) / tvi(scale * la);
                row[x] = std::max(0.0f, tma + gain * scale * (l - la) / dmax);
            } else {
                row[x] = l * tma / la;
            }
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
