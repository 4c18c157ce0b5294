// SPDX-License-Identifier: MIT
// Bilateral filters: the brute-force definition and the bilateral grid (see bilateral.hpp).

#include "core/bilateral.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

constexpr double exact_radius_sigmas = 4.0;  // window of the brute-force filter
constexpr double grid_radius_sigmas = 4.0;   // truncation of the grid blur
constexpr double cell_per_sigma = 0.5;       // grid cell = sigma / 2 (spatial and range)
// Grid size cap: 8 cells per input pixel or 4 Mi cells (32 MiB), whichever is larger.
constexpr double max_cells_per_pixel = 8.0;
constexpr double min_cell_cap = 4.0 * 1024 * 1024;

std::vector<double> gaussian_taps(double sigma, int radius) {
    std::vector<double> taps(static_cast<std::size_t>(2 * radius + 1));
    for (int i = -radius; i <= radius; ++i)
        taps[static_cast<std::size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
    return taps;
}

// The grid: ny x nx x nr cells of (sum w v, sum w), range index fastest.
struct Grid {
    int nx = 0, ny = 0, nr = 0;
    double cell_s = 1, cell_r = 1, v0 = 0;
    std::vector<float> data;  // 2 floats per cell
    std::size_t index(int gy, int gx, int gr) const {
        return 2 * ((static_cast<std::size_t>(gy) * nx + gx) * nr + gr);
    }
};

// One separable pass of the grid blur along an axis given by the strides: `lines` lines of
// `n` cells, line l starting at line_start(l), cells `stride` floats apart. Zero outside.
template <typename Start>
void blur_axis(std::vector<float>& data, std::vector<float>& tmp, int lines, int n, std::size_t stride,
               const std::vector<double>& taps, Start line_start) {
    const int radius = static_cast<int>(taps.size() / 2);
    tmp.resize(data.size());
    parallel_for(lines, [&](int l) {
        const std::size_t s0 = line_start(l);
        for (int i = 0; i < n; ++i) {
            double a = 0, b = 0;
            const int k0 = std::max(-radius, -i), k1 = std::min(radius, n - 1 - i);
            for (int k = k0; k <= k1; ++k) {
                const double t = taps[static_cast<std::size_t>(k + radius)];
                const std::size_t j = s0 + static_cast<std::size_t>(i + k) * stride;
                a += t * data[j];
                b += t * data[j + 1];
            }
            const std::size_t o = s0 + static_cast<std::size_t>(i) * stride;
            tmp[o] = static_cast<float>(a);
            tmp[o + 1] = static_cast<float>(b);
        }
    });
    data.swap(tmp);
}

}  // namespace

std::vector<float> bilateral_exact(std::span<const float> plane, int width, int height,
                                   const BilateralParams& params) {
    std::vector<float> out(plane.begin(), plane.end());
    const int radius = static_cast<int>(std::ceil(exact_radius_sigmas * params.sigma_spatial));
    const std::vector<double> gs = gaussian_taps(params.sigma_spatial, radius);
    const double inv_2r2 = 0.5 / (params.sigma_range * params.sigma_range);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (int x = 0; x < width; ++x) {
                const float vp = plane[static_cast<std::size_t>(y) * width + x];
                if (!std::isfinite(vp)) continue;
                double num = 0, den = 0;
                for (int qy = std::max(0, y - radius); qy <= std::min(height - 1, y + radius); ++qy) {
                    const double wy = gs[static_cast<std::size_t>(qy - y + radius)];
                    const float* row = plane.data() + static_cast<std::size_t>(qy) * width;
                    for (int qx = std::max(0, x - radius); qx <= std::min(width - 1, x + radius); ++qx) {
                        const float vq = row[qx];
                        if (!std::isfinite(vq)) continue;
                        const double d = static_cast<double>(vp) - vq;
                        const double w = wy * gs[static_cast<std::size_t>(qx - x + radius)] * std::exp(-d * d * inv_2r2);
                        num += w * vq;
                        den += w;
                    }
                }
                out[static_cast<std::size_t>(y) * width + x] = static_cast<float>(num / den);
            }
    });
    return out;
}

std::vector<float> bilateral_grid(std::span<const float> plane, int width, int height,
                                  const BilateralParams& params) {
    std::vector<float> out(plane.begin(), plane.end());
    if (width <= 0 || height <= 0) return out;
    // The value range of the finite samples (per-chunk partials, combined in chunk order).
    const int chunks = row_chunk_count(height, width);
    std::vector<float> lo(static_cast<std::size_t>(chunks), std::numeric_limits<float>::infinity());
    std::vector<float> hi(static_cast<std::size_t>(chunks), -std::numeric_limits<float>::infinity());
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < static_cast<std::size_t>(c.y1) * width; ++i)
            if (std::isfinite(plane[i])) {
                lo[static_cast<std::size_t>(c.index)] = std::min(lo[static_cast<std::size_t>(c.index)], plane[i]);
                hi[static_cast<std::size_t>(c.index)] = std::max(hi[static_cast<std::size_t>(c.index)], plane[i]);
            }
    });
    const float vmin = *std::min_element(lo.begin(), lo.end());
    const float vmax = *std::max_element(hi.begin(), hi.end());
    if (!(vmin <= vmax)) return out;  // no finite sample

    Grid g;
    g.v0 = vmin;
    g.cell_r = cell_per_sigma * params.sigma_range;
    g.nr = static_cast<int>(std::floor((static_cast<double>(vmax) - vmin) / g.cell_r)) + 2;
    g.cell_s = std::max(1.0, cell_per_sigma * params.sigma_spatial);
    const double pixels = static_cast<double>(width) * height;
    for (;;) {
        g.nx = static_cast<int>(std::floor((width - 1) / g.cell_s)) + 2;
        g.ny = static_cast<int>(std::floor((height - 1) / g.cell_s)) + 2;
        if (static_cast<double>(g.nx) * g.ny * g.nr <= std::max(max_cells_per_pixel * pixels, min_cell_cap)) break;
        g.cell_s *= 1.25;
    }
    g.data.assign(2 * static_cast<std::size_t>(g.nx) * g.ny * g.nr, 0.0f);

    // Splat: grid row gy gathers the pixel rows within one cell of it (hat weight in y), so
    // each grid row has one writer.
    const double inv_cs = 1.0 / g.cell_s, inv_cr = 1.0 / g.cell_r;
    parallel_for(g.ny, [&](int gy) {
        const int y0 = std::max(0, static_cast<int>(std::ceil((gy - 1) * g.cell_s)));
        const int y1 = std::min(height - 1, static_cast<int>(std::floor((gy + 1) * g.cell_s)));
        for (int y = y0; y <= y1; ++y) {
            const double wy = 1.0 - std::abs(y * inv_cs - gy);
            if (wy <= 0) continue;
            const float* row = plane.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) {
                const float v = row[x];
                if (!std::isfinite(v)) continue;
                const double fx = x * inv_cs, fr = (v - g.v0) * inv_cr;
                const int ix = std::min(static_cast<int>(fx), g.nx - 2);
                const int ir = std::min(static_cast<int>(fr), g.nr - 2);
                const double ax = fx - ix, ar = fr - ir;
                const float w00 = static_cast<float>(wy * (1 - ax) * (1 - ar));
                const float w01 = static_cast<float>(wy * (1 - ax) * ar);
                const float w10 = static_cast<float>(wy * ax * (1 - ar));
                const float w11 = static_cast<float>(wy * ax * ar);
                float* c0 = &g.data[g.index(gy, ix, ir)];
                float* c1 = &g.data[g.index(gy, ix + 1, ir)];
                c0[0] += w00 * v; c0[1] += w00;
                c0[2] += w01 * v; c0[3] += w01;
                c1[0] += w10 * v; c1[1] += w10;
                c1[2] += w11 * v; c1[3] += w11;
            }
        }
    });

    // Blur: the splat and slice hats have added 2 cell^2 / 6 of variance per axis already.
    // Unit spatial cells sit on the pixels: there the hats add nothing.
    auto grid_taps = [](double sigma, double cell, bool on_samples) {
        const double added = on_samples ? 0.0 : cell * cell / 3.0;
        const double s = std::sqrt(std::max(sigma * sigma - added, 0.25 * cell * cell)) / cell;
        return gaussian_taps(s, static_cast<int>(std::ceil(grid_radius_sigmas * s)));
    };
    const std::vector<double> taps_s = grid_taps(params.sigma_spatial, g.cell_s, g.cell_s == 1.0);
    const std::vector<double> taps_r = grid_taps(params.sigma_range, g.cell_r, false);
    const std::size_t nr = static_cast<std::size_t>(g.nr), nx = static_cast<std::size_t>(g.nx);
    std::vector<float> tmp;
    blur_axis(g.data, tmp, g.ny * g.nx, g.nr, 2, taps_r, [&](int l) { return 2 * nr * static_cast<std::size_t>(l); });
    blur_axis(g.data, tmp, g.ny * g.nr, g.nx, 2 * nr, taps_s, [&](int l) {
        return 2 * (static_cast<std::size_t>(l / g.nr) * nx * nr + static_cast<std::size_t>(l % g.nr));
    });
    blur_axis(g.data, tmp, g.nx * g.nr, g.ny, 2 * nr * nx, taps_s,
              [&](int l) { return 2 * static_cast<std::size_t>(l); });

    // Slice: trilinear interpolation of both sums at (x, y, v), then their ratio.
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const double fy = y * inv_cs;
            const int iy = std::min(static_cast<int>(fy), g.ny - 2);
            const double ay = fy - iy;
            for (int x = 0; x < width; ++x) {
                const std::size_t k = static_cast<std::size_t>(y) * width + x;
                const float v = plane[k];
                if (!std::isfinite(v)) continue;
                const double fx = x * inv_cs, fr = (v - g.v0) * inv_cr;
                const int ix = std::min(static_cast<int>(fx), g.nx - 2);
                const int ir = std::min(static_cast<int>(fr), g.nr - 2);
                const double ax = fx - ix, ar = fr - ir;
                double num = 0, den = 0;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const float* cell = &g.data[g.index(iy + dy, ix + dx, ir)];
                        const double wxy = (dy ? ay : 1 - ay) * (dx ? ax : 1 - ax);
                        num += wxy * ((1 - ar) * cell[0] + ar * cell[2]);
                        den += wxy * ((1 - ar) * cell[1] + ar * cell[3]);
                    }
                out[k] = den > 0 ? static_cast<float>(num / den) : v;
            }
        }
    });
    return out;
}

}  // namespace hdrtone
