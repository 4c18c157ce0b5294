// SPDX-License-Identifier: MIT
// Gaussian pyramid and resampling (pyramid.hpp).

#include "core/pyramid.hpp"

#include <algorithm>
#include <cmath>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

std::vector<float> blur121(std::span<const float> plane, int width, int height) {
    std::vector<float> tmp(plane.size()), out(plane.size());
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* in = plane.data() + static_cast<std::size_t>(y) * width;
            float* o = tmp.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) {
                const float l = in[x > 0 ? x - 1 : 0], r = in[x + 1 < width ? x + 1 : width - 1];
                o[x] = 0.25f * (l + r) + 0.5f * in[x];
            }
        }
    });
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* up = tmp.data() + static_cast<std::size_t>(y > 0 ? y - 1 : 0) * width;
            const float* mid = tmp.data() + static_cast<std::size_t>(y) * width;
            const float* dn = tmp.data() + static_cast<std::size_t>(y + 1 < height ? y + 1 : height - 1) * width;
            float* o = out.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) o[x] = 0.25f * (up[x] + dn[x]) + 0.5f * mid[x];
        }
    });
    return out;
}

PlaneLevel downsample2(std::span<const float> plane, int width, int height) {
    const std::vector<float> b = blur121(plane, width, height);
    PlaneLevel out{std::max(1, width / 2), std::max(1, height / 2), {}};
    out.values.resize(static_cast<std::size_t>(out.width) * out.height);
    parallel_for_rows(out.height, out.width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const int y0 = std::min(2 * y, height - 1), y1 = std::min(2 * y + 1, height - 1);
            for (int x = 0; x < out.width; ++x) {
                const int x0 = std::min(2 * x, width - 1), x1 = std::min(2 * x + 1, width - 1);
                out.values[static_cast<std::size_t>(y) * out.width + x] =
                    0.25f * (b[static_cast<std::size_t>(y0) * width + x0] + b[static_cast<std::size_t>(y0) * width + x1] +
                             b[static_cast<std::size_t>(y1) * width + x0] + b[static_cast<std::size_t>(y1) * width + x1]);
            }
        }
    });
    return out;
}

std::vector<PlaneLevel> gaussian_pyramid(std::span<const float> plane, int width, int height, int min_size,
                                         int max_levels) {
    std::vector<PlaneLevel> levels;
    levels.push_back({width, height, std::vector<float>(plane.begin(), plane.end())});
    while (static_cast<int>(levels.size()) < max_levels) {
        const PlaneLevel& last = levels.back();
        if (last.width / 2 < min_size || last.height / 2 < min_size) break;
        PlaneLevel next = downsample2(last.values, last.width, last.height);
        levels.push_back(std::move(next));
    }
    return levels;
}

std::vector<float> upsample2(std::span<const float> coarse, int cw, int ch, int width, int height) {
    std::vector<float> big(static_cast<std::size_t>(width) * height);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* src = coarse.data() + static_cast<std::size_t>(std::min(y / 2, ch - 1)) * cw;
            float* o = big.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) o[x] = src[std::min(x / 2, cw - 1)];
        }
    });
    return blur121(big, width, height);
}

PlaneLevel box_downsample(std::span<const float> plane, int width, int height, int factor) {
    PlaneLevel out{(width + factor - 1) / factor, (height + factor - 1) / factor, {}};
    out.values.assign(static_cast<std::size_t>(out.width) * out.height, 0.0f);
    parallel_for_rows(out.height, out.width * factor, [&](const RowChunk& c) {
        std::vector<double> acc(out.width);
        for (int cy = c.y0; cy < c.y1; ++cy) {
            std::fill(acc.begin(), acc.end(), 0.0);
            const int y0 = cy * factor, y1 = std::min(height, y0 + factor);
            for (int y = y0; y < y1; ++y) {
                const float* row = plane.data() + static_cast<std::size_t>(y) * width;
                for (int x = 0; x < width; ++x) acc[x / factor] += row[x];
            }
            for (int cx = 0; cx < out.width; ++cx) {
                const int nx = std::min(width, (cx + 1) * factor) - cx * factor;
                out.values[static_cast<std::size_t>(cy) * out.width + cx] =
                    static_cast<float>(acc[cx] / (static_cast<double>(nx) * (y1 - y0)));
            }
        }
    });
    return out;
}

std::vector<float> upsample_bilinear(std::span<const float> coarse, int cw, int ch, int width, int height,
                                     int factor) {
    // Per fine column: the two coarse columns and the weight of the second.
    struct Tap {
        int i0, i1;
        float t;
    };
    auto taps = [factor](int n, int cn) {
        std::vector<Tap> t(n);
        for (int x = 0; x < n; ++x) {
            const double pos = (x + 0.5) / factor - 0.5;
            const int i0 = static_cast<int>(std::floor(pos));
            const double frac = pos - i0;
            const int a = std::clamp(i0, 0, cn - 1), b = std::clamp(i0 + 1, 0, cn - 1);
            t[x] = {a, b, static_cast<float>(frac)};
        }
        return t;
    };
    const std::vector<Tap> tx = taps(width, cw), ty = taps(height, ch);
    std::vector<float> out(static_cast<std::size_t>(width) * height);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* r0 = coarse.data() + static_cast<std::size_t>(ty[y].i0) * cw;
            const float* r1 = coarse.data() + static_cast<std::size_t>(ty[y].i1) * cw;
            const float wy = ty[y].t;
            float* o = out.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) {
                const Tap& t = tx[x];
                const float a = r0[t.i0] + t.t * (r0[t.i1] - r0[t.i0]);
                const float b = r1[t.i0] + t.t * (r1[t.i1] - r1[t.i0]);
                o[x] = a + wy * (b - a);
            }
        }
    });
    return out;
}

}  // namespace hdrtone
