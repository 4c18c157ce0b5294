// SPDX-License-Identifier: MIT
// Bilateral filters: the brute-force definition and the bilateral grid (see bilateral.hpp).

#include "core/bilateral.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

constexpr double exact_radius_sigmas = 4.0;  // window of the brute-force filter
constexpr double grid_radius_sigmas = 4.0;   // truncation of the grid blur
constexpr double cell_per_sigma = 0.5;       // grid cell = sigma / 2 (spatial and range)
// Grid size cap: 8 cells per input pixel or 4 Mi cells (32 MiB), whichever is larger.
constexpr double max_cells_per_pixel = 8.0;
constexpr double min_cell_cap = 4.0 * 1024 * 1024;
// From this cell size (pixels) on, a pixel row is splatted once into a grid row of its own,
// which then goes to the two grid rows around it, and sliced from the two grid rows around it
// interpolated once into one.
constexpr double line_min_cell = 4.0;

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
};

// The grid column left of every pixel column and the pixel's hat weight towards the next one.
struct Axis {
    std::vector<int> index;
    std::vector<float> frac;
};
Axis axis_positions(int width, double cell_s, int nx) {
    Axis a{std::vector<int>(static_cast<std::size_t>(width)), std::vector<float>(static_cast<std::size_t>(width))};
    for (int x = 0; x < width; ++x) {
        const double fx = x / cell_s;
        const int ix = std::min(static_cast<int>(fx), nx - 2);
        a.index[static_cast<std::size_t>(x)] = ix;
        a.frac[static_cast<std::size_t>(x)] = static_cast<float>(fx - ix);
    }
    return a;
}

// Adds the finite pixels of one row, times `weight`, to one grid row `dst` (nx x nr cells of
// (sum w v, sum w)) with hat weights in x and range.
void splat_row(const float* row, int width, const Axis& ax, float v0, float inv_cr, int nr, float weight,
               float* dst) {
    for (int x = 0; x < width; ++x) {
        const float v = row[x];
        if (!std::isfinite(v)) continue;
        const float fr = (v - v0) * inv_cr;
        const int ir = std::min(static_cast<int>(fr), nr - 2);
        const float ar = fr - static_cast<float>(ir);
        const float wx1 = weight * ax.frac[static_cast<std::size_t>(x)], wx0 = weight - wx1;
        float* c0 = dst + 2 * (static_cast<std::size_t>(ax.index[static_cast<std::size_t>(x)]) * nr + ir);
        float* c1 = c0 + 2 * static_cast<std::size_t>(nr);
        const float w00 = wx0 - wx0 * ar, w01 = wx0 * ar, w10 = wx1 - wx1 * ar, w11 = wx1 * ar;
        c0[0] += w00 * v; c0[1] += w00;
        c0[2] += w01 * v; c0[3] += w01;
        c1[0] += w10 * v; c1[1] += w10;
        c1[2] += w11 * v; c1[3] += w11;
    }
}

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

void bilateral_grid(std::span<const float> plane, int width, int height, const BilateralParams& params,
                    std::span<float> out) {
    if (out.size() != plane.size())
        throw std::logic_error("bilateral_grid: the output does not match the plane");
    if (width <= 0 || height <= 0) return;
    // The value range of the finite samples (per-chunk partials, combined in chunk order).
    struct Range {
        float lo = std::numeric_limits<float>::infinity(), hi = -std::numeric_limits<float>::infinity();
    };
    const Range range = parallel_reduce_rows(height, width, Range{}, [&](const RowChunk& c) {
        Range r;
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) {
            const float v = plane[i];
            const bool finite = std::isfinite(v);
            r.lo = std::min(r.lo, finite ? v : r.lo);
            r.hi = std::max(r.hi, finite ? v : r.hi);
        }
        return r;
    }, [](Range a, const Range& b) { return Range{std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; });
    const float vmin = range.lo, vmax = range.hi;
    if (!(vmin <= vmax)) {  // no finite sample
        std::copy(plane.begin(), plane.end(), out.begin());
        return;
    }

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
    const std::size_t row_floats = 2 * static_cast<std::size_t>(g.nx) * g.nr;  // one grid row
    g.data.assign(row_floats * static_cast<std::size_t>(g.ny), 0.0f);
    const Axis ax = axis_positions(width, g.cell_s, g.nx);
    const float v0 = static_cast<float>(g.v0), inv_cr = static_cast<float>(1.0 / g.cell_r);
    const float inv_cs = static_cast<float>(1.0 / g.cell_s);
    const int nr = g.nr;

    // Splat. Pixel row y lies between grid rows gy = floor(y / cell_s) and gy + 1 (hat weights
    // 1 - t and t): the rows of one such interval are one task, adding to those two grid rows.
    // The even intervals run first (no two share a grid row), then the odd ones, so every sum
    // runs in a fixed order whatever the thread count, and no grid row has two writers. With
    // big cells, each pixel row is first splatted in x and range only into `line` (one grid
    // row), which then goes to both grid rows (fewer scattered updates per pixel).
    const bool by_line = g.cell_s >= line_min_cell;
    auto splat_interval = [&](int gy) {
        float* lower_row = &g.data[row_floats * static_cast<std::size_t>(gy)];
        float* upper_row = lower_row + row_floats;
        std::vector<float> line(by_line ? row_floats : 0);
        const int y0 = std::max(0, static_cast<int>(std::floor(gy * g.cell_s)) - 1);
        const int y1 = std::min(height - 1, static_cast<int>(std::ceil((gy + 1) * g.cell_s)));
        for (int y = y0; y <= y1; ++y) {
            // The rows of this interval (a row exactly on grid row gy + 1 is the next one's).
            const double fy = y / g.cell_s;
            if (std::min(static_cast<int>(fy), g.ny - 2) != gy) continue;
            const float t = static_cast<float>(fy - gy);
            const float* row = plane.data() + static_cast<std::size_t>(y) * width;
            if (by_line) {
                std::fill(line.begin(), line.end(), 0.0f);
                splat_row(row, width, ax, v0, inv_cr, nr, 1.0f, line.data());
                for (std::size_t i = 0; i < row_floats; ++i) {
                    lower_row[i] += (1.0f - t) * line[i];
                    upper_row[i] += t * line[i];
                }
            } else {
                splat_row(row, width, ax, v0, inv_cr, nr, 1.0f - t, lower_row);
                if (t > 0.0f) splat_row(row, width, ax, v0, inv_cr, nr, t, upper_row);
            }
        }
    };
    const int intervals = g.ny - 1;
    for (int parity = 0; parity < 2; ++parity)
        parallel_for((intervals - parity + 1) / 2, [&](int i) { splat_interval(2 * i + parity); });

    // Blur: the splat and slice hats have added 2 cell^2 / 6 of variance per axis already.
    // Unit spatial cells sit on the pixels: there the hats add nothing.
    auto grid_taps = [](double sigma, double cell, bool on_samples) {
        const double added = on_samples ? 0.0 : cell * cell / 3.0;
        const double s = std::sqrt(std::max(sigma * sigma - added, 0.25 * cell * cell)) / cell;
        return gaussian_taps(s, static_cast<int>(std::ceil(grid_radius_sigmas * s)));
    };
    const std::vector<double> taps_s = grid_taps(params.sigma_spatial, g.cell_s, g.cell_s == 1.0);
    const std::vector<double> taps_r = grid_taps(params.sigma_range, g.cell_r, false);
    const std::size_t nrs = static_cast<std::size_t>(g.nr), nxs = static_cast<std::size_t>(g.nx);
    std::vector<float> tmp;
    blur_axis(g.data, tmp, g.ny * g.nx, g.nr, 2, taps_r, [&](int l) { return 2 * nrs * static_cast<std::size_t>(l); });
    blur_axis(g.data, tmp, g.ny * g.nr, g.nx, 2 * nrs, taps_s, [&](int l) {
        return 2 * (static_cast<std::size_t>(l / g.nr) * nxs * nrs + static_cast<std::size_t>(l % g.nr));
    });
    blur_axis(g.data, tmp, g.nx * g.nr, g.ny, 2 * nrs * nxs, taps_s,
              [&](int l) { return 2 * static_cast<std::size_t>(l); });

    // Slice: trilinear interpolation of both sums at (x, y, v), then their ratio. With big
    // cells, the two grid rows around pixel row y are first interpolated in y into `line`.
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        std::vector<float> line(by_line ? row_floats : 0);
        for (int y = c.y0; y < c.y1; ++y) {
            const float fy = static_cast<float>(y) * inv_cs;
            const int iy = std::min(static_cast<int>(fy), g.ny - 2);
            const float ay = fy - static_cast<float>(iy);
            const float* row0 = &g.data[row_floats * static_cast<std::size_t>(iy)];
            const float* row1 = row0 + row_floats;
            if (by_line)
                for (std::size_t i = 0; i < row_floats; ++i) line[i] = row0[i] + ay * (row1[i] - row0[i]);
            const std::size_t k0 = static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) {
                const float v = plane[k0 + x];
                if (!std::isfinite(v)) {
                    out[k0 + x] = v;
                    continue;
                }
                const float fr = (v - v0) * inv_cr;
                const int ir = std::min(static_cast<int>(fr), nr - 2);
                const float ar = fr - static_cast<float>(ir);
                const std::size_t o = 2 * (static_cast<std::size_t>(ax.index[static_cast<std::size_t>(x)]) * nr + ir);
                const std::size_t o1 = o + 2 * static_cast<std::size_t>(nr);
                const float wx1 = ax.frac[static_cast<std::size_t>(x)], wx0 = 1.0f - wx1;
                // (sum w v, sum w) in range, then in x, at one grid row; pairs side by side.
                auto at = [&](const float* r, int j) {
                    return wx0 * (r[o + j] + ar * (r[o + j + 2] - r[o + j])) +
                           wx1 * (r[o1 + j] + ar * (r[o1 + j + 2] - r[o1 + j]));
                };
                float num, den;
                if (by_line) {
                    num = at(line.data(), 0);
                    den = at(line.data(), 1);
                } else {
                    num = (1.0f - ay) * at(row0, 0) + ay * at(row1, 0);
                    den = (1.0f - ay) * at(row0, 1) + ay * at(row1, 1);
                }
                out[k0 + x] = den > 0 ? num / den : v;
            }
        }
    });
}

std::vector<float> bilateral_grid(std::span<const float> plane, int width, int height,
                                  const BilateralParams& params) {
    std::vector<float> out(plane.size());
    bilateral_grid(plane, width, height, params, out);
    return out;
}

}  // namespace hdrtone
