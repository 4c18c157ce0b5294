// SPDX-License-Identifier: MIT
// Gaussian pyramid and resampling (pyramid.hpp).

#include "core/pyramid.hpp"

#include <algorithm>
#include <cmath>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

Plane blur121(std::span<const float> plane, int width, int height) {
    Plane tmp(plane.size()), out(plane.size());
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
            const float* dn =
                tmp.data() + static_cast<std::size_t>(y + 1 < height ? y + 1 : height - 1) * width;
            float* o = out.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) o[x] = 0.25f * (up[x] + dn[x]) + 0.5f * mid[x];
        }
    });
    return out;
}

PlaneLevel downsample2(std::span<const float> plane, int width, int height) {
    // blur121 then the 2x2 box in one: along each axis the taps [1 3 3 1] / 8 at 2x - 1 .. 2x + 2
    // (indices clamped, as the blur's mirror does), so only a half-width plane is in between.
    PlaneLevel out{std::max(1, width / 2), std::max(1, height / 2), {}};
    const int ow = out.width, oh = out.height;
    auto taps = [](const float* v, int i, int n, std::size_t step) {
        auto at = [&](int j) {
            return v[static_cast<std::size_t>(std::clamp(j, 0, n - 1)) * step];
        };
        return 0.125f * (at(2 * i - 1) + at(2 * i + 2)) + 0.375f * (at(2 * i) + at(2 * i + 1));
    };
    Plane rows(static_cast<std::size_t>(ow) * height);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* in = plane.data() + static_cast<std::size_t>(y) * width;
            float* o = rows.data() + static_cast<std::size_t>(y) * ow;
            for (int x = 0; x < ow; ++x) o[x] = taps(in, x, width, 1);
        }
    });
    out.values.resize(static_cast<std::size_t>(ow) * oh);  // every value written below
    parallel_for_rows(oh, ow, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y)
            for (int x = 0; x < ow; ++x)
                out.values[static_cast<std::size_t>(y) * ow + x] =
                    taps(rows.data() + x, y, height, ow);
    });
    return out;
}

std::vector<PlaneLevel> gaussian_pyramid(std::span<const float> plane, int width, int height,
                                         int min_size, int max_levels) {
    std::vector<PlaneLevel> levels;
    levels.push_back({width, height, Plane(plane.begin(), plane.end())});
    while (static_cast<int>(levels.size()) < max_levels) {
        const PlaneLevel& last = levels.back();
        if (last.width / 2 < min_size || last.height / 2 < min_size) break;
        PlaneLevel next = downsample2(last.values, last.width, last.height);
        levels.push_back(std::move(next));
    }
    return levels;
}

Plane upsample2(std::span<const float> coarse, int cw, int ch, int width, int height) {
    // Replication then [1 2 1] / 4, fused: fine x reads coarse min(x' / 2, cw - 1) for its
    // clamped neighbours x' = x - 1, x, x + 1; the same along y. One half-height plane between.
    auto cx = [cw, width](int x) { return std::min(std::clamp(x, 0, width - 1) / 2, cw - 1); };
    Plane rows(static_cast<std::size_t>(width) * ch);
    parallel_for_rows(ch, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* src = coarse.data() + static_cast<std::size_t>(y) * cw;
            float* o = rows.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x)
                o[x] = 0.25f * (src[cx(x - 1)] + src[cx(x + 1)]) + 0.5f * src[cx(x)];
        }
    });
    auto cy = [ch, height](int y) { return std::min(std::clamp(y, 0, height - 1) / 2, ch - 1); };
    Plane out(static_cast<std::size_t>(width) * height);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* up = rows.data() + static_cast<std::size_t>(cy(y - 1)) * width;
            const float* mid = rows.data() + static_cast<std::size_t>(cy(y)) * width;
            const float* dn = rows.data() + static_cast<std::size_t>(cy(y + 1)) * width;
            float* o = out.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) o[x] = 0.25f * (up[x] + dn[x]) + 0.5f * mid[x];
        }
    });
    return out;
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

namespace {

// Per fine position along one side: the two coarse samples and the weight of the second.
std::vector<BilinearTap> bilinear_taps(int n, int cn, int factor) {
    std::vector<BilinearTap> t(n);
    for (int x = 0; x < n; ++x) {
        const double pos = (x + 0.5) / factor - 0.5;
        const int i0 = static_cast<int>(std::floor(pos));
        const double frac = pos - i0;
        const int a = std::clamp(i0, 0, cn - 1), b = std::clamp(i0 + 1, 0, cn - 1);
        t[x] = {a, b, static_cast<float>(frac)};
    }
    return t;
}

}  // namespace

Plane upsample_bilinear(std::span<const float> coarse, int cw, int ch, int width, int height,
                        int factor) {
    const std::vector<BilinearTap> tx = bilinear_taps(width, cw, factor),
                                   ty = bilinear_taps(height, ch, factor);
    Plane out(static_cast<std::size_t>(width) * height);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const float* r0 = coarse.data() + static_cast<std::size_t>(ty[y].i0) * cw;
            const float* r1 = coarse.data() + static_cast<std::size_t>(ty[y].i1) * cw;
            const float wy = ty[y].t;
            float* o = out.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) {
                const BilinearTap& t = tx[x];
                const float a = r0[t.i0] + t.t * (r0[t.i1] - r0[t.i0]);
                const float b = r1[t.i0] + t.t * (r1[t.i1] - r1[t.i0]);
                o[x] = a + wy * (b - a);
            }
        }
    });
    return out;
}

BilinearRows::BilinearRows(int cw, int ch, int width, int height, int factor)
    : cw_(cw), tx_(bilinear_taps(width, cw, factor)), ty_(bilinear_taps(height, ch, factor)) {}

void BilinearRows::row(std::span<const float> coarse, int y, float* out, float* work) const {
    const float* r0 = coarse.data() + static_cast<std::size_t>(ty_[y].i0) * cw_;
    const float* r1 = coarse.data() + static_cast<std::size_t>(ty_[y].i1) * cw_;
    const float wy = ty_[y].t;
    for (int i = 0; i < cw_; ++i) work[i] = r0[i] + wy * (r1[i] - r0[i]);
    const int n = static_cast<int>(tx_.size());
    for (int x = 0; x < n; ++x) {
        const BilinearTap& t = tx_[x];
        out[x] = work[t.i0] + t.t * (work[t.i1] - work[t.i0]);
    }
}

}  // namespace hdrtone
