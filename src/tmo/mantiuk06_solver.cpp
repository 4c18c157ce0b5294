// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006, section 5: the multi-level least squares that turns target contrasts
// back into log luminance, as normal equations A x = b solved by conjugate gradients with a
// multilevel preconditioner (see mantiuk06_model.hpp). Every reduction is deterministic.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/mantiuk06_model.hpp"

namespace hdrtone::tmo::m06 {

namespace {

// Row y of grad^T W grad v on one level (weights are 0 on the missing last column / row). The
// terms are added in the order left, right, up, down, one row-long loop each, so the interior
// has no branches.
void weighted_laplacian_row(std::span<const float> v, std::span<const float> wx,
                            std::span<const float> wy, const LevelSize& s, int y, float* o) {
    const int w = s.width, h = s.height;
    const std::size_t r = static_cast<std::size_t>(y) * w;
    const float* vr = v.data() + r;
    const float* wxr = wx.data() + r;
    if (w == 1) {
        o[0] = 0;
    } else {
        o[0] = -(wxr[0] * (vr[1] - vr[0]));
        for (int x = 1; x + 1 < w; ++x)
            o[x] = wxr[x - 1] * (vr[x] - vr[x - 1]) - wxr[x] * (vr[x + 1] - vr[x]);
        o[w - 1] = wxr[w - 2] * (vr[w - 1] - vr[w - 2]);
    }
    if (y > 0) {
        const float* vu = vr - w;
        const float* wyu = wy.data() + r - w;
        for (int x = 0; x < w; ++x) o[x] += wyu[x] * (vr[x] - vu[x]);
    }
    if (y + 1 < h) {
        const float* vd = vr + w;
        const float* wyr = wy.data() + r;
        for (int x = 0; x < w; ++x) o[x] -= wyr[x] * (vd[x] - vr[x]);
    }
}

void weighted_laplacian(std::span<const float> v, std::span<const float> wx, std::span<const float> wy,
                        const LevelSize& s, std::span<float> out) {
    parallel_for_rows(s.height, s.width, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y)
            weighted_laplacian_row(v, wx, wy, s, y,
                                   out.data() + static_cast<std::size_t>(y) * s.width);
    });
}

// out = grad^T p on one level for the field p = (px, py).
void divergence_adjoint(std::span<const float> px, std::span<const float> py, const LevelSize& s,
                        std::span<float> out) {
    const int w = s.width, h = s.height;
    parallel_for_rows(h, w, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y) {
            const std::size_t r = static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) {
                const std::size_t i = r + x;
                float acc = 0;
                if (x > 0) acc += px[i - 1];
                if (x + 1 < w) acc -= px[i];
                if (y > 0) acc += py[i - w];
                if (y + 1 < h) acc -= py[i];
                out[i] = acc;
            }
        }
    });
}

// arena levels k >= 1 folded into level 0: level k-1 += D^T level k, from the coarsest.
void fold_down(std::span<float> arena, const Layout& layout) {
    for (std::size_t k = layout.levels.size() - 1; k >= 1; --k) {
        const LevelSize& c = layout.levels[k];
        const LevelSize& f = layout.levels[k - 1];
        add_downsample_transpose(arena.subspan(c.offset, c.size()), c, arena.subspan(f.offset, f.size()), f);
    }
}

}  // namespace

namespace {

// sum a[i] b[i] over [0, n) in double, in eight interleaved sums (a fixed order, so
// deterministic): one double sum would wait on the adder's latency at every element.
double span_dot(const float* a, const float* b, std::size_t n) {
    constexpr std::size_t lanes = 8;
    double s[lanes] = {};
    std::size_t i = 0;
    for (; i + lanes <= n; i += lanes)
        for (std::size_t l = 0; l < lanes; ++l) s[l] += static_cast<double>(a[i + l]) * b[i + l];
    double t = 0;
    for (; i < n; ++i) t += static_cast<double>(a[i]) * b[i];
    for (double v : s) t += v;
    return t;
}

// Deterministic sum of f(chunk) -> double over the row chunks of a width x height plane,
// combined in chunk order. f may also write the chunk's rows (a fused pass).
template <typename F>
double chunk_sum(int width, int height, F f) {
    std::vector<double> part(static_cast<std::size_t>(row_chunk_count(height, width)), 0.0);
    parallel_for_rows(height, width,
                      [&](const RowChunk& c) { part[static_cast<std::size_t>(c.index)] = f(c); });
    double s = 0;
    for (double p : part) s += p;
    return s;
}

// f(i, x, y) for every value of every level of the arena, in parallel by rows of each level.
template <typename F>
void for_each_level_value(const Layout& layout, std::size_t first_level, F f) {
    for (std::size_t k = first_level; k < layout.levels.size(); ++k) {
        const LevelSize& s = layout.levels[k];
        parallel_for_rows(s.height, s.width, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y)
                for (int x = 0; x < s.width; ++x)
                    f(s, s.offset + static_cast<std::size_t>(y) * s.width + x, x, y);
        });
    }
}

// The level-m indices [first, last) inside index i of level k >= m, along one axis whose sizes
// per level `size` gives.
template <typename Size>
std::pair<int, int> descendants(int i, std::size_t k, std::size_t m, Size size) {
    int a = i, b = i + 1;
    for (std::size_t l = k; l > m; --l) {
        a = cell_first(a);
        b = cell_last(b - 1, size(l), size(l - 1));
    }
    return {a, b};
}

}  // namespace

double dot(std::span<const float> a, std::span<const float> b, int width, int height) {
    return chunk_sum(width, height, [&](const RowChunk& c) {
        const std::size_t i0 = static_cast<std::size_t>(c.y0) * width;
        return span_dot(a.data() + i0, b.data() + i0,
                        static_cast<std::size_t>(c.y1 - c.y0) * width);
    });
}

System make_system(const Layout& layout, Plane gx, Plane gy, Plane wx, Plane wy, Plane* spare) {
    System sys{layout, std::move(wx), std::move(wy), {}, {}};
    // Gradients that do not exist (last column of gx, last row of gy) carry no weight.
    for (const LevelSize& s : layout.levels)
        for (int y = 0; y < s.height; ++y) {
            sys.wx[s.offset + static_cast<std::size_t>(y) * s.width + s.width - 1] = 0;
            if (y == s.height - 1)
                for (int x = 0; x < s.width; ++x) sys.wy[s.offset + static_cast<std::size_t>(y) * s.width + x] = 0;
        }
    // b = sum_k D_k^T grad^T W_k G_k. The planes px, py reuse the targets' storage (fresh memory
    // costs page faults), and afterwards hold diag(A)'s pyramid and the incident weights.
    Plane px = std::move(gx), py = std::move(gy);
    for_each_level_value(layout, 0, [&](const LevelSize&, std::size_t i, int, int) {
        px[i] *= sys.wx[i];
        py[i] *= sys.wy[i];
    });
    Plane arena(layout.total);
    for (const LevelSize& s : layout.levels)
        divergence_adjoint(std::span<const float>(px).subspan(s.offset, s.size()),
                           std::span<const float>(py).subspan(s.offset, s.size()), s,
                           std::span<float>(arena).subspan(s.offset, s.size()));
    fold_down(arena, layout);
    const LevelSize& l0 = layout.levels[0];
    const std::size_t n0 = l0.size();
    arena.resize(n0);
    sys.b = std::move(arena);
    // b is orthogonal to A's null space (the constants) but for float rounding; remove that part,
    // which CG cannot reduce.
    {
        const float mean = static_cast<float>(
            chunk_sum(l0.width, l0.height,
                      [&](const RowChunk& c) {
                          double sum = 0;
                          for (std::size_t i = static_cast<std::size_t>(c.y0) * l0.width;
                               i < static_cast<std::size_t>(c.y1) * l0.width; ++i)
                              sum += sys.b[i];
                          return sum;
                      }) /
            static_cast<double>(n0));
        for_each_pixel(l0.width, l0.height, [&](std::size_t i) { sys.b[i] -= mean; });
    }
    // S_k(P): the sum of the weights of the level-k edges at cell P.
    Plane& incident = py;
    for_each_level_value(layout, 0, [&](const LevelSize& s, std::size_t i, int x, int y) {
        double sum = sys.wx[i] + sys.wy[i];
        if (x > 0) sum += sys.wx[i - 1];
        if (y > 0) sum += sys.wy[i - static_cast<std::size_t>(s.width)];
        incident[i] = static_cast<float>(sum);
    });
    const auto area = [&](const LevelSize& s, int x, int y) {
        return static_cast<double>(s.cols[static_cast<std::size_t>(x)]) * s.rows[static_cast<std::size_t>(y)];
    };
    // diag(A)_i = sum_k S_k(P) / area(P)^2, P the level-k cell of pixel i. D^T divides by the
    // area once per fold, so S_k / area goes in.
    Plane& diag = px;
    for_each_level_value(layout, 0, [&](const LevelSize& s, std::size_t i, int x, int y) {
        diag[i] = static_cast<float>(incident[i] / area(s, x, y));
    });
    fold_down(diag, layout);
    for_each_pixel(l0.width, l0.height,
                   [&](std::size_t i) { diag[i] = diag[i] > 0 ? 1.0f / diag[i] : 0.0f; });
    diag.resize(n0);
    sys.inv_diag = std::move(diag);

    // The multilevel preconditioner's coarse diagonals d_k(P) = 1_P^T A 1_P, 1_P the indicator
    // of P's level-0 pixels: level-m edges crossing P's border for m < k (weight 1 each: the
    // edges at P's left, right, top and bottom border inside P's rows or columns), and
    // (A_P / A_Q)^2 S_m(Q) for m >= k, Q the level-m cell holding P. Gathered per cell, so in
    // parallel and in a fixed order.
    const std::size_t levels = layout.levels.size();
    const auto width_of = [&](std::size_t l) { return layout.levels[l].width; };
    const auto height_of = [&](std::size_t l) { return layout.levels[l].height; };
    sys.coarse_scale.resize(layout.total - n0);
    for_each_level_value(layout, 1, [&](const LevelSize& s, std::size_t i, int x, int y) {
        const std::size_t k = static_cast<std::size_t>(&s - layout.levels.data());
        double sum = 0;
        for (std::size_t m = 0; m < k; ++m) {
            const LevelSize& e = layout.levels[m];
            const auto [cx0, cx1] = descendants(x, k, m, width_of);
            const auto [cy0, cy1] = descendants(y, k, m, height_of);
            const float* wxm = sys.wx.data() + e.offset;
            const float* wym = sys.wy.data() + e.offset;
            for (int r = cy0; r < cy1; ++r) {
                const std::size_t row = static_cast<std::size_t>(r) * e.width;
                if (cx0 > 0) sum += wxm[row + cx0 - 1];
                sum += wxm[row + cx1 - 1];  // 0 in the level's last column
            }
            for (int c = cx0; c < cx1; ++c) {
                if (cy0 > 0) sum += wym[static_cast<std::size_t>(cy0 - 1) * e.width + c];
                sum += wym[static_cast<std::size_t>(cy1 - 1) * e.width + c];  // 0 in the last row
            }
        }
        const double ap = area(s, x, y);
        int qx = x, qy = y;
        for (std::size_t m = k; m < levels; ++m) {
            const LevelSize& q = layout.levels[m];
            if (m > k) {
                qx = std::min(qx / 2, q.width - 1);
                qy = std::min(qy / 2, q.height - 1);
            }
            const double ratio = ap / area(q, qx, qy);
            sum += ratio * ratio * incident[q.offset + static_cast<std::size_t>(qy) * q.width + qx];
        }
        sys.coarse_scale[i - n0] =
            sum > 0 ? static_cast<float>(coarse_damping * ap * ap / sum) : 0.0f;
    });
    if (spare) *spare = std::move(incident);
    return sys;
}

double apply(const System& sys, std::span<const float> x, std::span<float> out, Plane& scratch) {
    const Layout& L = sys.layout;
    const LevelSize& l0 = L.levels[0];
    const std::size_t n0 = l0.size();
    const std::size_t coarse = L.total - n0;  // levels >= 1, in both halves of the scratch
    scratch.resize(2 * coarse);
    // Pyramid of x (levels >= 1 at offset - n0) and per-level q_k = grad^T W grad D_k x.
    std::span<float> pyr(scratch.data(), coarse), q(scratch.data() + coarse, coarse);
    const auto level = [&](std::span<float> arena, std::size_t k) {
        return arena.subspan(L.levels[k].offset - n0, L.levels[k].size());
    };
    for (std::size_t k = 1; k < L.levels.size(); ++k) {
        const std::span<const float> fine = k == 1 ? x : std::span<const float>(level(pyr, k - 1));
        downsample(fine, L.levels[k - 1], level(pyr, k), L.levels[k]);
    }
    const std::span<const float> wx(sys.wx), wy(sys.wy);
    for (std::size_t k = 1; k < L.levels.size(); ++k) {
        const LevelSize& s = L.levels[k];
        weighted_laplacian(level(pyr, k), wx.subspan(s.offset, s.size()),
                           wy.subspan(s.offset, s.size()), s, level(q, k));
    }
    for (std::size_t k = L.levels.size() - 1; k >= 2; --k)
        add_downsample_transpose(level(q, k), L.levels[k], level(q, k - 1), L.levels[k - 1]);
    // Level 0 in one pass: its own term, level 1's folded in, and x . out.
    const std::vector<float> shares =
        L.levels.size() > 1 ? column_shares(l0, L.levels[1]) : std::vector<float>{};
    return chunk_sum(l0.width, l0.height, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            float* o = out.data() + static_cast<std::size_t>(y) * l0.width;
            weighted_laplacian_row(x, wx, wy, l0, y, o);
            if (L.levels.size() > 1)
                add_downsample_transpose_row(level(q, 1), L.levels[1], l0, shares, y, o);
        }
        const std::size_t i0 = static_cast<std::size_t>(c.y0) * l0.width;
        return span_dot(x.data() + i0, out.data() + i0,
                        static_cast<std::size_t>(c.y1 - c.y0) * l0.width);
    });
}

double precondition(const System& sys, std::span<const float> r, std::span<float> z,
                    Plane& scratch) {
    const Layout& L = sys.layout;
    const LevelSize& l0 = L.levels[0];
    const std::size_t n0 = l0.size();
    const std::size_t coarse = L.total - n0;
    scratch.resize(coarse);
    const auto level = [&](std::size_t k) { return std::span<float>(scratch).subspan(L.levels[k].offset - n0, L.levels[k].size()); };
    for (std::size_t k = 1; k < L.levels.size(); ++k) {
        const std::span<const float> fine = k == 1 ? r : std::span<const float>(level(k - 1));
        downsample(fine, L.levels[k - 1], level(k), L.levels[k]);
    }
    constexpr std::size_t block = 65536;
    parallel_for(static_cast<int>((coarse + block - 1) / block), [&](int c) {
        const std::size_t i1 = std::min(coarse, (static_cast<std::size_t>(c) + 1) * block);
        for (std::size_t i = static_cast<std::size_t>(c) * block; i < i1; ++i)
            scratch[i] *= sys.coarse_scale[i];
    });
    for (std::size_t k = L.levels.size() - 1; k >= 2; --k)
        add_downsample_transpose(level(k), L.levels[k], level(k - 1), L.levels[k - 1]);
    // Level 0 in one pass: Jacobi, level 1 folded in, and r . z.
    const std::vector<float> shares =
        L.levels.size() > 1 ? column_shares(l0, L.levels[1]) : std::vector<float>{};
    return chunk_sum(l0.width, l0.height, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const std::size_t i0 = static_cast<std::size_t>(y) * l0.width;
            float* zr = z.data() + i0;
            for (int x = 0; x < l0.width; ++x) zr[x] = r[i0 + x] * sys.inv_diag[i0 + x];
            if (L.levels.size() > 1)
                add_downsample_transpose_row(level(1), L.levels[1], l0, shares, y, zr);
        }
        const std::size_t i0 = static_cast<std::size_t>(c.y0) * l0.width;
        return span_dot(r.data() + i0, z.data() + i0,
                        static_cast<std::size_t>(c.y1 - c.y0) * l0.width);
    });
}

SolveReport solve(const System& sys, std::span<float> x, double tol, int max_iterations) {
    Workspace ws;
    return solve(sys, x, tol, max_iterations, ws);
}

SolveReport solve(const System& sys, std::span<float> x, double tol, int max_iterations,
                  Workspace& ws) {
    const LevelSize& l0 = sys.layout.levels[0];
    const int w = l0.width, h = l0.height;
    const std::size_t n = l0.size();
    for (Plane* v : {&ws.r, &ws.z, &ws.p, &ws.ap}) v->resize(n);
    Plane &r = ws.r, &z = ws.z, &p = ws.p, &ap = ws.ap, &scratch = ws.scratch,
          &pre_scratch = ws.pre_scratch;
    const std::span<const float> b(sys.b);
    const double b_norm = std::sqrt(dot(b, b, w, h));
    SolveReport rep;
    if (!(b_norm > 0)) {
        rep.converged = true;
        return rep;
    }
    const auto rows = [&](auto f) {
        parallel_for_rows(h, w, [&](const RowChunk& c) {
            for (std::size_t i = static_cast<std::size_t>(c.y0) * w; i < static_cast<std::size_t>(c.y1) * w; ++i) f(i);
        });
    };
    // f(i) over a chunk, then the chunk's part of r . r: one pass over the planes.
    const auto rows_then_rr = [&](auto f) {
        return chunk_sum(w, h, [&](const RowChunk& c) {
            const std::size_t i0 = static_cast<std::size_t>(c.y0) * w,
                              i1 = static_cast<std::size_t>(c.y1) * w;
            for (std::size_t i = i0; i < i1; ++i) f(i);
            return span_dot(r.data() + i0, r.data() + i0, i1 - i0);
        });
    };
    constexpr int max_restarts = 4;
    for (int restart = 0; restart <= max_restarts; ++restart) {
        // The true residual; done when it is small enough.
        apply(sys, x, ap, scratch);
        double r_norm = std::sqrt(rows_then_rr([&](std::size_t i) { r[i] = b[i] - ap[i]; }));
        rep.relative_residual = r_norm / b_norm;
        if (r_norm <= tol * b_norm || rep.iterations >= max_iterations) break;
        double rz = precondition(sys, r, z, pre_scratch);
        std::copy(z.begin(), z.end(), p.begin());
        const int start = rep.iterations;
        while (r_norm > tol * b_norm && rep.iterations < max_iterations) {
            const double pap = apply(sys, p, ap, scratch);
            if (!(pap > 0)) break;
            const float alpha = static_cast<float>(rz / pap);
            r_norm = std::sqrt(rows_then_rr([&](std::size_t i) {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            }));
            ++rep.iterations;
            const double rz_new = precondition(sys, r, z, pre_scratch);
            const float beta = static_cast<float>(rz_new / rz);
            rz = rz_new;
            rows([&](std::size_t i) { p[i] = z[i] + beta * p[i]; });
        }
        if (rep.iterations == start) break;  // no progress possible
    }
    rep.converged = rep.relative_residual <= tol;
    return rep;
}

}  // namespace hdrtone::tmo::m06
