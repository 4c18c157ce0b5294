// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006: the contrast pyramid's layout, down-sampling and its transpose, and
// forward differences (see mantiuk06_model.hpp).

#include <algorithm>
#include <utility>
#include <vector>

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
    // Rows first (weighted by their level-0 heights) into one fine-width row, then column pairs:
    // contiguous loops the compiler vectorises (the cells' variable bounds stay in the last cell).
    const int last = c.width - 1;
    parallel_for_rows(c.height, c.width * 4, [&](const RowChunk& ch) {
        std::vector<float> acc(static_cast<std::size_t>(f.width));
        for (int y = ch.y0; y < ch.y1; ++y) {
            const int y0 = cell_first(y), y1 = cell_last(y, c.height, f.height);
            {
                const float* row = fine.data() + static_cast<std::size_t>(y0) * f.width;
                const float wr = static_cast<float>(f.rows[static_cast<std::size_t>(y0)]);
                for (int i = 0; i < f.width; ++i) acc[static_cast<std::size_t>(i)] = wr * row[i];
            }
            for (int j = y0 + 1; j < y1; ++j) {
                const float* row = fine.data() + static_cast<std::size_t>(j) * f.width;
                const float wr = static_cast<float>(f.rows[static_cast<std::size_t>(j)]);
                for (int i = 0; i < f.width; ++i) acc[static_cast<std::size_t>(i)] += wr * row[i];
            }
            const float cell_rows = static_cast<float>(c.rows[static_cast<std::size_t>(y)]);
            float* out = coarse.data() + static_cast<std::size_t>(y) * c.width;
            const int* fc = f.cols.data();
            const int* cc = c.cols.data();
            const float* a = acc.data();
            for (int x = 0; x < last; ++x)
                out[x] = (static_cast<float>(fc[2 * x]) * a[2 * x] +
                          static_cast<float>(fc[2 * x + 1]) * a[2 * x + 1]) /
                         (static_cast<float>(cc[x]) * cell_rows);
            float s = 0;
            for (int i = cell_first(last); i < f.width; ++i) s += static_cast<float>(fc[i]) * a[i];
            out[last] = s / (static_cast<float>(cc[last]) * cell_rows);
        }
    });
}

std::vector<float> column_shares(const LevelSize& f, const LevelSize& c) {
    std::vector<float> rx(static_cast<std::size_t>(f.width));
    for (int x = 0; x < f.width; ++x)
        rx[static_cast<std::size_t>(x)] =
            static_cast<float>(f.cols[static_cast<std::size_t>(x)]) /
            static_cast<float>(c.cols[static_cast<std::size_t>(std::min(x / 2, c.width - 1))]);
    return rx;
}

void add_downsample_transpose_row(std::span<const float> coarse, const LevelSize& c,
                                  const LevelSize& f, std::span<const float> shares, int y,
                                  float* frow) {
    const int cy = std::min(y / 2, c.height - 1);
    const float ry = static_cast<float>(f.rows[static_cast<std::size_t>(y)]) /
                     static_cast<float>(c.rows[static_cast<std::size_t>(cy)]);
    const float* crow = coarse.data() + static_cast<std::size_t>(cy) * c.width;
    const float* r = shares.data();
    const int last = c.width - 1;
    for (int cx = 0; cx < last; ++cx) {
        frow[2 * cx] += crow[cx] * (ry * r[2 * cx]);
        frow[2 * cx + 1] += crow[cx] * (ry * r[2 * cx + 1]);
    }
    for (int x = cell_first(last); x < f.width; ++x) frow[x] += crow[last] * (ry * r[x]);
}

void add_downsample_transpose(std::span<const float> coarse, const LevelSize& c, std::span<float> fine,
                              const LevelSize& f) {
    const std::vector<float> shares = column_shares(f, c);
    parallel_for_rows(f.height, f.width, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y)
            add_downsample_transpose_row(coarse, c, f, shares, y,
                                         fine.data() + static_cast<std::size_t>(y) * f.width);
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
