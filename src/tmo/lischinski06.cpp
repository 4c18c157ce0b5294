// SPDX-License-Identifier: MIT
// Lischinski et al. 2006, automatic zone-based local adjustment (operators.md section 2.15;
// the formulas are in include/hdrtone/tmo/lischinski06.hpp).

#include "hdrtone/tmo/lischinski06.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/lischinski06_internal.hpp"
#include "tmo/luminance_stats.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double log_average_delta = 1e-6;  // operators.md 0.4 (Lischinski, Kim-Kautz)
constexpr double low_quantile = 0.01, high_quantile = 0.99;
// Percentiles and medians come from a histogram of log2 L with this many bins per stop
// (1/2048 stop from the exact value at most; integer counts, so the same at every thread count).
constexpr int bins_per_stop = 1024;
constexpr int histogram_bands = 16;  // partial histograms, one per band of rows

// The value at quantile q (0..1) of `count` samples described by `hist` (bin i holds values in
// [lo + i / R, lo + (i + 1) / R)): the centre of the bin holding the sample of rank
// floor(q (count - 1)), counting from bin `first`.
double hist_quantile(const std::vector<std::uint32_t>& hist, std::size_t first, std::size_t last,
                     std::uint64_t count, double q, double lo) {
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count - 1));
    std::uint64_t seen = 0;
    for (std::size_t i = first; i < last; ++i) {
        seen += hist[i];
        if (seen > rank) return lo + (static_cast<double>(i) + 0.5) / bins_per_stop;
    }
    return lo + (static_cast<double>(last) - 0.5) / bins_per_stop;
}

}  // namespace

int ZonePlan::zone(double l) const {
    const double z = std::ceil(l - log2_min);
    if (!(z > 0)) return 0;  // also l = -inf
    return static_cast<int>(std::min<double>(z, zone_count - 1));
}

float ZonePlan::target_of(double l) const {
    if (!valid) return 0.0f;
    if (mode == ZoneTargets::zones)
        return static_cast<float>(target[static_cast<std::size_t>(zone(l))]);
    // Linear in l between the representatives of the non-empty zones, constant beyond.
    if (knot_l.empty()) return 0.0f;
    if (std::isnan(l)) return static_cast<float>(knot_g.back());
    if (!(l > knot_l[0])) return static_cast<float>(knot_g[0]);
    if (!(l < knot_l.back())) return static_cast<float>(knot_g.back());
    // The segment (knot_l[i - 1], knot_l[i]) from l's bucket, no search: the knots are bin
    // centres of the 1/bins_per_stop histogram, so they fall on bucket boundaries (where the
    // two segments meet and agree up to rounding).
    const auto t = static_cast<std::size_t>((l - knot_l[0]) * bins_per_stop);
    const std::size_t i = knot_segment[std::min(t, knot_segment.size() - 1)];
    return static_cast<float>(knot_g[i - 1] + knot_slope[i] * (l - knot_l[i - 1]));
}

ZonePlan lischinski06_zones(std::span<const float> lum, int width, int height,
                            const Lischinski06Params& p) {
    ZonePlan plan;
    plan.mode = p.targets;
    const LuminanceStats stats = luminance_stats(lum, width, height, log_average_delta);
    if (!(stats.max > 0.0) || !(stats.min_positive > 0.0)) return plan;
    plan.floor = static_cast<float>(stats.min_positive);
    // One histogram of log2 L over the positive pixels, from log2 of the smallest one.
    const double lo = std::floor(std::log2(stats.min_positive));
    const auto bin_count =
        static_cast<std::size_t>((std::log2(stats.max) - lo) * bins_per_stop) + 2;
    auto bin_of = [&](float l) {
        const double b = (std::log2(static_cast<double>(l)) - lo) * bins_per_stop;
        return std::min(bin_count - 1, static_cast<std::size_t>(std::max(0.0, b)));
    };
    using Hist = std::vector<std::uint32_t>;
    const Hist hist = parallel_reduce(
        histogram_bands, Hist(bin_count, 0),
        [&](int band) {
            Hist h(bin_count, 0);
            const std::size_t n = lum.size();
            const std::size_t k0 = n * static_cast<std::size_t>(band) / histogram_bands;
            const std::size_t k1 = n * static_cast<std::size_t>(band + 1) / histogram_bands;
            for (std::size_t k = k0; k < k1; ++k)
                if (lum[k] > 0.0f) ++h[bin_of(lum[k])];
            return h;
        },
        [](Hist a, const Hist& b) {
            for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
            return a;
        });
    std::uint64_t positive = 0;
    for (std::uint32_t c : hist) positive += c;
    plan.log2_min = hist_quantile(hist, 0, bin_count, positive, low_quantile, lo);
    plan.log2_max = hist_quantile(hist, 0, bin_count, positive, high_quantile, lo);
    plan.zone_count = 1 + static_cast<int>(std::max(0.0, std::ceil(plan.log2_max - plan.log2_min)));
    plan.log2_representative.assign(static_cast<std::size_t>(plan.zone_count),
                                    std::numeric_limits<double>::quiet_NaN());
    plan.target = plan.log2_representative;
    // Reinhard's automatic key and white (JGT 2002), from the same percentiles.
    const double range = plan.log2_max - plan.log2_min;
    const double log2_av = std::log2(stats.log_average);
    const double key =
        p.key_scale *
        (range > 0 ? 0.18 * std::pow(4.0, (2 * log2_av - plan.log2_min - plan.log2_max) / range)
                   : 0.18);
    const double white = 1.5 * std::exp2(range - 5.0);
    // The zones' bins: zone z holds l in (log2_min + z - 1, log2_min + z], zone 0 everything
    // up to log2_min, the last zone everything above; a bin belongs to the zone of its centre,
    // and zones are increasing with the bin, so zone z is bins [begin[z], begin[z + 1]).
    std::vector<std::size_t> begin(static_cast<std::size_t>(plan.zone_count) + 1, bin_count);
    int next = 0;
    for (std::size_t i = 0; i < bin_count && next < plan.zone_count; ++i)
        for (const int z = plan.zone(lo + (static_cast<double>(i) + 0.5) / bins_per_stop);
             next <= z; ++next)
            begin[static_cast<std::size_t>(next)] = i;
    for (int z = 0; z < plan.zone_count; ++z) {
        const auto zi = static_cast<std::size_t>(z);
        std::uint64_t pixels = 0;
        for (std::size_t i = begin[zi]; i < begin[zi + 1]; ++i) pixels += hist[i];
        if (pixels == 0) continue;
        const double lr = hist_quantile(hist, begin[zi], begin[zi + 1], pixels, 0.5, lo);
        const double r = std::exp2(lr);
        const double rs = key * r / stats.log_average;
        const double f = rs * (1 + rs / (white * white)) / (1 + rs);
        plan.log2_representative[zi] = lr;
        plan.target[zi] = std::log2(f / r);
    }
    for (int z = 0; z < plan.zone_count; ++z) {
        const auto zi = static_cast<std::size_t>(z);
        if (std::isnan(plan.log2_representative[zi])) continue;
        plan.knot_l.push_back(plan.log2_representative[zi]);
        plan.knot_g.push_back(plan.target[zi]);
    }
    plan.knot_slope.assign(plan.knot_l.size(), 0.0);
    for (std::size_t i = 1; i < plan.knot_l.size(); ++i)
        plan.knot_slope[i] =
            (plan.knot_g[i] - plan.knot_g[i - 1]) / (plan.knot_l[i] - plan.knot_l[i - 1]);
    if (plan.knot_l.size() > 1) {
        // knot_segment[t]: the i with knot_l[i - 1] <= m < knot_l[i] for the middle m of
        // bucket t, [knot_l[0] + t / R, knot_l[0] + (t + 1) / R).
        const auto buckets =
            static_cast<std::size_t>((plan.knot_l.back() - plan.knot_l[0]) * bins_per_stop) + 1;
        plan.knot_segment.resize(buckets);
        std::size_t i = 1;
        for (std::size_t t = 0; t < buckets; ++t) {
            const double m = plan.knot_l[0] + (static_cast<double>(t) + 0.5) / bins_per_stop;
            while (i + 1 < plan.knot_l.size() && plan.knot_l[i] <= m) ++i;
            plan.knot_segment[t] = static_cast<std::uint32_t>(i);
        }
    }
    plan.valid = true;
    return plan;
}

namespace {

// The coupling lambda / (|l_p - l_q|^alpha + eps) of two pixels whose log2 luminances differ
// by d.
struct Affinity {
    float lambda, eps, alpha;
    explicit Affinity(const Lischinski06Params& p)
        : lambda(p.lambda), eps(p.epsilon), alpha(p.edge_exponent) {}
    float operator()(float d) const {
        d = std::abs(d);
        return lambda / ((alpha == 1.0f ? d : std::pow(d, alpha)) + eps);
    }
};

// Joint bilateral upsampling (Kopf et al. 2007) of the exposure of the solve grid: each pixel
// averages the 3 x 3 cells around its own with a tent weight of 1.5 cells in x and y, each
// times a range weight 1 / (1 + ((l_p - l_cell) / sigma)^2)^2 on log2 luminance. The wide
// footprint matters at sharp edges: a pixel just outside the sun whose own cell is cut by the
// sun's edge (and has its mean luminance between the two sides) still finds cells wholly
// outside, and takes their exposure instead of the cut cell's (which would darken a ring
// around the sun: measured 0.17 stops with the four bilinear taps).
constexpr float upsample_sigma = 1.0f;  // stops of log2 luminance

// The solve grid's cells seen from one pixel column or row: the cell first tapped (the one
// before the pixel's own, clamped into the grid) and the tent weight of each of the 3 taps,
// 0 for a tap outside the grid or at 1.5 cells or more (the taps that used to be skipped: a
// weight of 0 adds exactly 0, so the sums are the same).
struct Taps {
    std::vector<int> index[3];  // per pixel and tap: the grid index (clamped into the grid)
    std::vector<float> weight[3];
};
Taps taps_of(int pixels, int cells, int factor) {
    Taps t;
    const float inv_f = 1.0f / static_cast<float>(factor);
    for (int i = 0; i < 3; ++i) {
        t.index[i].resize(static_cast<std::size_t>(pixels));
        t.weight[i].resize(static_cast<std::size_t>(pixels));
    }
    for (int x = 0; x < pixels; ++x) {
        const int c = x / factor;
        const float px = (x + 0.5f) * inv_f - 0.5f;  // position in cell units
        for (int i = 0; i < 3; ++i) {
            const int cell = c - 1 + i;
            const float w = 1.5f - std::abs(px - static_cast<float>(cell));
            const bool inside = cell >= 0 && cell < cells && w > 0;
            t.index[i][static_cast<std::size_t>(x)] = std::clamp(cell, 0, cells - 1);
            t.weight[i][static_cast<std::size_t>(x)] = inside ? w : 0.0f;
        }
    }
    return t;
}

// row_sink(y, e) receives the exposures e of row y (width values; it may overwrite them), once
// per row, from the row chunks in parallel (so that the caller can apply them on the spot instead
// of keeping a plane of them). Per row of cells, the 9 taps' cell values are spread out to one row
// of pixels each, so that the per-pixel loop reads them contiguously and vectorises; the arithmetic
// per pixel and its order are those of the loop over the 3 x 3 cells it replaced (bit-identical).
template <typename RowSink>
void upsample_exposure(std::span<const float> lum, int width, int height, LogLuminance logl,
                       const std::vector<double>& coarse, const Plane& coarse_logl, int cw, int ch,
                       int factor, RowSink row_sink) {
    const float inv_sigma = 1.0f / upsample_sigma;
    // The exposure of the cells in float once, not per tap (the same value the taps converted).
    Plane coarse_f(coarse.size());
    for_each_pixel(cw, ch, [&](std::size_t k) { coarse_f[k] = static_cast<float>(coarse[k]); });
    const Taps tx = taps_of(width, cw, factor), ty = taps_of(height, ch, factor);
    const std::size_t w = static_cast<std::size_t>(width);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        // cell_l[3 j + i], cell_e[3 j + i]: log2 luminance and exposure of tap (i, j) per pixel
        // of the row, for the row of cells `spread_cy` (rows of one cell row share them).
        std::vector<float> cell_l(9 * w), cell_e(9 * w), l(w), e(w);
        int spread_cy = -1;
        for (int y = c.y0; y < c.y1; ++y) {
            const int cy = y / factor;
            if (cy != spread_cy) {
                spread_cy = cy;
                for (int j = 0; j < 3; ++j) {
                    const std::size_t row =
                        static_cast<std::size_t>(ty.index[j][static_cast<std::size_t>(y)]) * cw;
                    for (int i = 0; i < 3; ++i) {
                        float* dl = cell_l.data() + (3 * j + i) * w;
                        float* de = cell_e.data() + (3 * j + i) * w;
                        const int* idx = tx.index[i].data();
                        for (std::size_t x = 0; x < w; ++x) {
                            dl[x] = coarse_logl[row + idx[x]];
                            de[x] = coarse_f[row + idx[x]];
                        }
                    }
                }
            }
            const std::size_t k0 = static_cast<std::size_t>(y) * w;
            for (std::size_t x = 0; x < w; ++x) l[x] = logl(lum[k0 + x]);
            float wy[3];
            for (int j = 0; j < 3; ++j) wy[j] = ty.weight[j][static_cast<std::size_t>(y)];
            for (std::size_t x = 0; x < w; ++x) {
                float sw = 0, se = 0;
                for (int j = 0; j < 3; ++j)
                    for (int i = 0; i < 3; ++i) {
                        const std::size_t t = static_cast<std::size_t>(3 * j + i) * w + x;
                        const float d = (l[x] - cell_l[t]) * inv_sigma;
                        const float q = 1.0f + d * d;
                        const float wgt = tx.weight[i][x] * wy[j] * (1.0f / (q * q) + 1e-6f);
                        sw += wgt;
                        se += wgt * cell_e[t];
                    }
                e[x] = se / sw;
            }
            row_sink(y, std::span<float>(e));
        }
    });
}

// row_sink(y, e) for every row: the solve's exposure, upsampled when the grid is coarser.
template <typename RowSink>
void lischinski06_for_each_exposure_row(std::span<const float> lum, int width, int height,
                                        const Lischinski06Params& p, RowSink row_sink) {
    const Lischinski06Solve s = lischinski06_solve(lum, width, height, p);
    if (s.factor > 1 && !s.exposure.empty()) {
        upsample_exposure(lum, width, height, LogLuminance{s.plan.floor}, s.exposure, s.mean_logl,
                          s.width, s.height, s.factor, row_sink);
        return;
    }
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        std::vector<float> e(static_cast<std::size_t>(width));
        for (int y = c.y0; y < c.y1; ++y) {  // (every row written: row_sink may change e)
            for (int x = 0; x < width; ++x)
                e[static_cast<std::size_t>(x)] =
                    s.exposure.empty()
                        ? 0.0f
                        : static_cast<float>(s.exposure[static_cast<std::size_t>(y) * width + x]);
            row_sink(y, std::span<float>(e));
        }
    });
}

}  // namespace

int lischinski06_factor(int width, int height, const Lischinski06Params& p) {
    const double n = static_cast<double>(width) * height;
    if (n <= p.solve_pixels) return 1;
    int f = static_cast<int>(std::ceil(std::sqrt(n / p.solve_pixels)));
    while (static_cast<double>((width + f - 1) / f) * ((height + f - 1) / f) > p.solve_pixels) ++f;
    return f;
}

GridSystem lischinski06_system(std::span<const float> lum, int width, int height,
                               const Lischinski06Params& p, const ZonePlan& plan, int factor,
                               std::vector<double>* b, Plane* mean_logl) {
    const LogLuminance logl{plan.floor};
    const Affinity affinity(p);
    GridSystem a;
    a.width = (width + factor - 1) / factor;
    a.height = (height + factor - 1) / factor;
    const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
    a.east.resize(n);
    a.south.resize(n);
    if (factor == 1) {
        a.data_value = p.data_weight;
    } else {
        a.data.resize(n);
        if (mean_logl) mean_logl->resize(n);
    }
    if (b) b->resize(n);
    // Row by row through each row of blocks, every log2 luminance computed once (the row below
    // a row of blocks is kept for the next one); each block's sums take its pixels in the same
    // order as a walk over the block would (y, then x).
    const std::size_t w = static_cast<std::size_t>(width), cw = static_cast<std::size_t>(a.width);
    parallel_for_rows(a.height, a.width, [&](const RowChunk& c) {
        std::vector<float> cur(w), below(w);
        std::vector<double> sum_l(cw), sum_g(cw), east(cw), south(cw);
        auto log_row = [&](int y, std::vector<float>& out) {
            const float* l = lum.data() + static_cast<std::size_t>(y) * w;
            for (std::size_t x = 0; x < w; ++x) out[x] = logl(l[x]);
        };
        log_row(c.y0 * factor, cur);
        for (int cy = c.y0; cy < c.y1; ++cy) {
            std::fill(sum_l.begin(), sum_l.end(), 0.0);
            std::fill(sum_g.begin(), sum_g.end(), 0.0);
            std::fill(east.begin(), east.end(), 0.0);
            std::fill(south.begin(), south.end(), 0.0);
            const int y0 = cy * factor, y1 = std::min(height, y0 + factor);
            for (int y = y0; y < y1; ++y) {
                const bool has_below = y + 1 < height;
                if (has_below) log_row(y + 1, below);
                const bool last_row = y == y1 - 1 && has_below;
                for (std::size_t cx = 0; cx < cw; ++cx) {
                    const std::size_t x0 = cx * factor, x1 = std::min(w, x0 + factor);
                    double sl = sum_l[cx], sg = sum_g[cx], se = east[cx], ss = south[cx];
                    for (std::size_t x = x0; x < x1; ++x) {
                        const float l = cur[x];
                        sl += l;
                        sg += plan.target_of(l);
                        // P^T A P: the fine edges leaving the block to the right and below
                        // (the couplings inside it cancel).
                        if (x == x1 - 1 && x + 1 < w) se += affinity(cur[x + 1] - l);
                        if (last_row) ss += affinity(below[x] - l);
                    }
                    sum_l[cx] = sl;
                    sum_g[cx] = sg;
                    east[cx] = se;
                    south[cx] = ss;
                }
                std::swap(cur, below);
            }
            for (std::size_t cx = 0; cx < cw; ++cx) {
                const std::size_t k = static_cast<std::size_t>(cy) * cw + cx;
                const std::size_t x0 = cx * factor, x1 = std::min(w, x0 + factor);
                const double count = static_cast<double>(x1 - x0) * (y1 - y0);
                a.east[k] = static_cast<float>(east[cx]);
                a.south[k] = static_cast<float>(south[cx]);
                if (factor > 1) a.data[k] = static_cast<float>(p.data_weight * count);
                if (b) (*b)[k] = p.data_weight * sum_g[cx];
                if (factor > 1 && mean_logl)
                    (*mean_logl)[k] = static_cast<float>(sum_l[cx] / count);
            }
        }
    });
    return a;
}

Lischinski06Solve lischinski06_solve(std::span<const float> lum, int width, int height,
                                     const Lischinski06Params& p) {
    Lischinski06Solve s;
    s.plan = lischinski06_zones(lum, width, height, p);
    s.factor = lischinski06_factor(width, height, p);
    if (!s.plan.valid || lum.empty()) {
        s.result.converged = true;
        return s;
    }
    std::vector<double> b;
    const GridSystem a =
        lischinski06_system(lum, width, height, p, s.plan, s.factor, &b, &s.mean_logl);
    s.width = a.width;
    s.height = a.height;
    // Initial guess: the constant that best fits the targets (sum b / sum data; the smoothness
    // term is 0 for it), whose residual is at most ||b||. The targets themselves (b / data) left
    // one of 59 ||b|| on the forest tile, whose smoothness term is large; PCG iterations to the
    // same tolerance, targets -> constant: forest tile 72 -> 63, kiara_1_dawn_1k 57 -> 46,
    // mpi_atrium_3 46 -> 44, adams_place_bridge_1k 84 -> 83, MtTamWest 21 -> 22.
    double sum_b = 0, sum_data = 0;
    for (std::size_t k = 0; k < b.size(); ++k) {
        sum_b += b[k];
        sum_data += a.data.empty() ? a.data_value : a.data[k];
    }
    s.exposure.assign(b.size(), sum_b / sum_data);
    s.result = grid_pcg(a, b, s.exposure, p.tolerance, p.max_iterations);
    return s;
}

std::vector<float> lischinski06_exposure(std::span<const float> lum, int width, int height,
                                         const Lischinski06Params& p) {
    std::vector<float> e(lum.size());
    lischinski06_for_each_exposure_row(lum, width, height, p, [&](int y, std::span<float> ey) {
        std::copy(ey.begin(), ey.end(), e.begin() + static_cast<std::ptrdiff_t>(y) * width);
    });
    return e;
}

Image lischinski06(Image image, const Lischinski06Params& params) {
    Plane lum(image.pixel_count());  // filled in parallel, not zero-filled first
    fill_luminance_plane(image, lum);
    const int w = image.width();
    if (params.color.mode != ColorMode::mantiuk09 && params.color.saturation == 1.0f) {
        // The colour put back as each row's exposure arrives: apply_color's plain ratio
        // (detail::recolor with s = 1, L_in = lum, L_out = L_in 2^e) without a plane for L_out.
        lischinski06_for_each_exposure_row(
            lum, w, image.height(), params, [&](int y, std::span<float> e) {
                float* px = image.row(y).data();
                const float* ly = lum.data() + static_cast<std::size_t>(y) * w;
                for (float& v : e) v = fast_exp2(v);  // vectorised, within 1.3 ulp of exp2
                for (int x = 0; x < w; ++x)
                    detail::recolor(px + 3 * x, ly[x], ly[x] * e[static_cast<std::size_t>(x)],
                                    1.0f);
            });
        return with_kind(std::move(image), ImageKind::display_linear);
    }
    // The exposure applied as it is computed: the upsampling reads a row of lum before its
    // exposures are written back into it.
    lischinski06_for_each_exposure_row(lum, w, image.height(), params,
                                       [&](int y, std::span<float> e) {
                                           float* ly = lum.data() + static_cast<std::size_t>(y) * w;
                                           for (int x = 0; x < w; ++x)
                                               ly[x] *= fast_exp2(e[static_cast<std::size_t>(x)]);
                                       });
    return with_kind(apply_color(std::move(image), lum, params.color), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
