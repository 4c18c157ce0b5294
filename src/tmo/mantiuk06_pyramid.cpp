// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006: the contrast pyramid's layout, down-sampling and its transpose, and
// forward differences (see mantiuk06_model.hpp).

#include <algorithm>
#include <utility>

#include "hdrtone/parallel.hpp"
#include "tmo/mantiuk06_model.hpp"

namespace hdrtone::tmo::m06 {

namespace {

constexpr int min_level_side = 3;

}  // namespace

Layout make_layout(int width, int height) {
    Layout l;
    int w = width, h = height;
    for (;;) {
        LevelSize s{w, h, l.total, {}, {}};
        if (l.levels.empty()) {
            s.cols.assign(static_cast<std::size_t>(w), 1);
            s.rows.assign(static_cast<std::size_t>(h), 1);
        } else {
            const LevelSize& f = l.levels.back();
            s.cols.assign(static_cast<std::size_t>(w), 0);
            s.rows.assign(static_cast<std::size_t>(h), 0);
            for (int i = 0; i < w; ++i)
                for (int j = cell_first(i); j < cell_last(i, w, f.width); ++j)
                    s.cols[static_cast<std::size_t>(i)] += f.cols[static_cast<std::size_t>(j)];
            for (int i = 0; i < h; ++i)
                for (int j = cell_first(i); j < cell_last(i, h, f.height); ++j)
                    s.rows[static_cast<std::size_t>(i)] += f.rows[static_cast<std::size_t>(j)];
        }
        l.total += s.size();
        l.levels.push_back(std::move(s));
        if (w / 2 < min_level_side || h / 2 < min_level_side) break;
        w /= 2;
        h /= 2;
    }
    return l;
}

void downsample(std::span<const float> fine, const LevelSize& f, std::span<float> coarse, const LevelSize& c) {
    parallel_for_rows(c.height, c.width * 4, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y) {
            const int y0 = cell_first(y), y1 = cell_last(y, c.height, f.height);
            for (int x = 0; x < c.width; ++x) {
                const int x0 = cell_first(x), x1 = cell_last(x, c.width, f.width);
                float s = 0;
                for (int j = y0; j < y1; ++j) {
                    const float* row = fine.data() + static_cast<std::size_t>(j) * f.width;
                    float sr = 0;
                    for (int i = x0; i < x1; ++i) sr += static_cast<float>(f.cols[static_cast<std::size_t>(i)]) * row[i];
                    s += static_cast<float>(f.rows[static_cast<std::size_t>(j)]) * sr;
                }
                const float area = static_cast<float>(c.cols[static_cast<std::size_t>(x)]) *
                                   static_cast<float>(c.rows[static_cast<std::size_t>(y)]);
                coarse[static_cast<std::size_t>(y) * c.width + x] = s / area;
            }
        }
    });
}

void add_downsample_transpose(std::span<const float> coarse, const LevelSize& c, std::span<float> fine,
                              const LevelSize& f) {
    parallel_for_rows(f.height, f.width, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y) {
            const int cy = std::min(y / 2, c.height - 1);
            const float ry = static_cast<float>(f.rows[static_cast<std::size_t>(y)]) /
                             static_cast<float>(c.rows[static_cast<std::size_t>(cy)]);
            const float* crow = coarse.data() + static_cast<std::size_t>(cy) * c.width;
            float* frow = fine.data() + static_cast<std::size_t>(y) * f.width;
            for (int x = 0; x < f.width; ++x) {
                const int cx = std::min(x / 2, c.width - 1);
                const float rx = static_cast<float>(f.cols[static_cast<std::size_t>(x)]) /
                                 static_cast<float>(c.cols[static_cast<std::size_t>(cx)]);
                frow[x] += crow[cx] * (ry * rx);
            }
        }
    });
}

void build_pyramid(std::span<float> arena, const Layout& layout) {
    for (std::size_t k = 1; k < layout.levels.size(); ++k) {
        const LevelSize& f = layout.levels[k - 1];
        const LevelSize& c = layout.levels[k];
        downsample(arena.subspan(f.offset, f.size()), f, arena.subspan(c.offset, c.size()), c);
    }
}

void gradients(std::span<const float> v, const LevelSize& s, std::span<float> gx, std::span<float> gy) {
    parallel_for_rows(s.height, s.width, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y) {
            const std::size_t r = static_cast<std::size_t>(y) * s.width;
            for (int x = 0; x + 1 < s.width; ++x) gx[r + x] = v[r + x + 1] - v[r + x];
            gx[r + s.width - 1] = 0;
            for (int x = 0; x < s.width; ++x) gy[r + x] = y + 1 < s.height ? v[r + s.width + x] - v[r + x] : 0.0f;
        }
    });
}

}  // namespace hdrtone::tmo::m06
