// SPDX-License-Identifier: MIT
// Mantiuk et al. 2006, section 5: the multi-level least squares that turns target contrasts
// back into log luminance, as normal equations A x = b solved by conjugate gradients with a
// multilevel preconditioner (see mantiuk06_model.hpp). Every reduction is deterministic.

#include <algorithm>
#include <cmath>

#include "hdrtone/parallel.hpp"
#include "tmo/mantiuk06_model.hpp"

namespace hdrtone::tmo::m06 {

namespace {

// out = grad^T W grad v on one level (weights are 0 on the missing last column / row).
void weighted_laplacian(std::span<const float> v, std::span<const float> wx, std::span<const float> wy,
                        const LevelSize& s, std::span<float> out) {
    const int w = s.width, h = s.height;
    parallel_for_rows(h, w, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y) {
            const std::size_t r = static_cast<std::size_t>(y) * w;
            for (int x = 0; x < w; ++x) {
                const std::size_t i = r + x;
                float acc = 0;
                if (x > 0) acc += wx[i - 1] * (v[i] - v[i - 1]);
                if (x + 1 < w) acc -= wx[i] * (v[i + 1] - v[i]);
                if (y > 0) acc += wy[i - w] * (v[i] - v[i - w]);
                if (y + 1 < h) acc -= wy[i] * (v[i + w] - v[i]);
                out[i] = acc;
            }
        }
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

double dot(std::span<const float> a, std::span<const float> b, int width, int height) {
    std::vector<double> part(static_cast<std::size_t>(row_chunk_count(height, width)), 0.0);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        double s = 0;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < static_cast<std::size_t>(c.y1) * width; ++i)
            s += static_cast<double>(a[i]) * b[i];
        part[static_cast<std::size_t>(c.index)] = s;
    });
    double s = 0;
    for (double p : part) s += p;
    return s;
}

System make_system(const Layout& layout, std::vector<float> gx, std::vector<float> gy, std::vector<float> wx,
                   std::vector<float> wy) {
    System sys{layout, std::move(wx), std::move(wy), {}, {}};
    // Gradients that do not exist (last column of gx, last row of gy) carry no weight.
    for (const LevelSize& s : layout.levels)
        for (int y = 0; y < s.height; ++y) {
            sys.wx[s.offset + static_cast<std::size_t>(y) * s.width + s.width - 1] = 0;
            if (y == s.height - 1)
                for (int x = 0; x < s.width; ++x) sys.wy[s.offset + static_cast<std::size_t>(y) * s.width + x] = 0;
        }
    // b = sum_k D_k^T grad^T W_k G_k.
    std::vector<float> px = std::move(gx), py = std::move(gy);
    for (std::size_t i = 0; i < layout.total; ++i) {
        px[i] *= sys.wx[i];
        py[i] *= sys.wy[i];
    }
    std::vector<float> arena(layout.total);
    for (const LevelSize& s : layout.levels)
        divergence_adjoint(std::span<const float>(px).subspan(s.offset, s.size()),
                           std::span<const float>(py).subspan(s.offset, s.size()), s,
                           std::span<float>(arena).subspan(s.offset, s.size()));
    px = {};
    py = {};
    fold_down(arena, layout);
    const LevelSize& l0 = layout.levels[0];
    sys.b.assign(arena.begin(), arena.begin() + static_cast<long>(l0.size()));
    // b is orthogonal to A's null space (the constants) but for float rounding; remove that part,
    // which CG cannot reduce.
    {
        const std::vector<float> ones(l0.size(), 1.0f);
        const float mean = static_cast<float>(dot(sys.b, ones, l0.width, l0.height) / static_cast<double>(l0.size()));
        for (float& v : sys.b) v -= mean;
    }
    // S_k(P): the sum of the weights of the level-k edges at cell P.
    std::vector<float> incident(layout.total);
    for (const LevelSize& s : layout.levels)
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                double sum = sys.wx[i] + sys.wy[i];
                if (x > 0) sum += sys.wx[i - 1];
                if (y > 0) sum += sys.wy[i - static_cast<std::size_t>(s.width)];
                incident[i] = static_cast<float>(sum);
            }
    const auto area = [&](const LevelSize& s, int x, int y) {
        return static_cast<double>(s.cols[static_cast<std::size_t>(x)]) * s.rows[static_cast<std::size_t>(y)];
    };
    // diag(A)_i = sum_k S_k(P) / area(P)^2, P the level-k cell of pixel i. D^T divides by the
    // area once per fold, so S_k / area goes in.
    for (const LevelSize& s : layout.levels)
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                arena[i] = static_cast<float>(incident[i] / area(s, x, y));
            }
    fold_down(arena, layout);
    sys.inv_diag.resize(l0.size());
    for (std::size_t i = 0; i < l0.size(); ++i) sys.inv_diag[i] = arena[i] > 0 ? 1.0f / arena[i] : 0.0f;

    // The multilevel preconditioner's coarse diagonals d_k(P) = 1_P^T A 1_P, 1_P the indicator
    // of P's level-0 pixels: level-m edges crossing P's border for m < k (weight 1 each), and
    // (A_P / A_Q)^2 S_m(Q) for m >= k, Q the level-m cell holding P.
    std::vector<double> d(layout.total, 0.0);
    const std::size_t levels = layout.levels.size();
    for (std::size_t m = 0; m + 1 < levels; ++m) {
        const LevelSize& s = layout.levels[m];
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                for (int dir = 0; dir < 2; ++dir) {
                    const float w = dir == 0 ? sys.wx[i] : sys.wy[i];
                    if (!(w > 0)) continue;
                    int ax = x, ay = y, bx = dir == 0 ? x + 1 : x, by = dir == 0 ? y : y + 1;
                    for (std::size_t k = m + 1; k < levels; ++k) {
                        const LevelSize& c = layout.levels[k];
                        ax = std::min(ax / 2, c.width - 1);
                        ay = std::min(ay / 2, c.height - 1);
                        bx = std::min(bx / 2, c.width - 1);
                        by = std::min(by / 2, c.height - 1);
                        if (ax == bx && ay == by) break;
                        d[c.offset + static_cast<std::size_t>(ay) * c.width + ax] += w;
                        d[c.offset + static_cast<std::size_t>(by) * c.width + bx] += w;
                    }
                }
            }
    }
    sys.coarse_scale.assign(layout.total - l0.size(), 0.0f);
    for (std::size_t k = 1; k < levels; ++k) {
        const LevelSize& s = layout.levels[k];
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const std::size_t i = s.offset + static_cast<std::size_t>(y) * s.width + x;
                const double ap = area(s, x, y);
                double sum = d[i];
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
                sys.coarse_scale[i - l0.size()] = sum > 0 ? static_cast<float>(ap * ap / sum) : 0.0f;
            }
    }
    return sys;
}

void apply(const System& sys, std::span<const float> x, std::span<float> out, std::vector<float>& scratch) {
    const Layout& L = sys.layout;
    const std::size_t n0 = L.levels[0].size();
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
    for (std::size_t k = 0; k < L.levels.size(); ++k) {
        const LevelSize& s = L.levels[k];
        weighted_laplacian(k == 0 ? x : std::span<const float>(level(pyr, k)), wx.subspan(s.offset, s.size()),
                           wy.subspan(s.offset, s.size()), s, k == 0 ? out : level(q, k));
    }
    for (std::size_t k = L.levels.size() - 1; k >= 1; --k)
        add_downsample_transpose(level(q, k), L.levels[k], k == 1 ? out : level(q, k - 1), L.levels[k - 1]);
}

void precondition(const System& sys, std::span<const float> r, std::span<float> z, std::vector<float>& scratch) {
    const Layout& L = sys.layout;
    const std::size_t n0 = L.levels[0].size();
    const std::size_t coarse = L.total - n0;
    scratch.resize(coarse);
    const auto level = [&](std::size_t k) { return std::span<float>(scratch).subspan(L.levels[k].offset - n0, L.levels[k].size()); };
    for (std::size_t k = 1; k < L.levels.size(); ++k) {
        const std::span<const float> fine = k == 1 ? r : std::span<const float>(level(k - 1));
        downsample(fine, L.levels[k - 1], level(k), L.levels[k]);
    }
    for (std::size_t i = 0; i < coarse; ++i) scratch[i] *= sys.coarse_scale[i];
    parallel_for_rows(L.levels[0].height, L.levels[0].width, [&](const RowChunk& c) {
        for (std::size_t i = static_cast<std::size_t>(c.y0) * L.levels[0].width;
             i < static_cast<std::size_t>(c.y1) * L.levels[0].width; ++i)
            z[i] = r[i] * sys.inv_diag[i];
    });
    for (std::size_t k = L.levels.size() - 1; k >= 1; --k)
        add_downsample_transpose(level(k), L.levels[k], k == 1 ? z : level(k - 1), L.levels[k - 1]);
}

SolveReport solve(const System& sys, std::span<float> x, double tol, int max_iterations) {
    const LevelSize& l0 = sys.layout.levels[0];
    const int w = l0.width, h = l0.height;
    const std::size_t n = l0.size();
    std::vector<float> r(n), z(n), p(n), ap(n), scratch, pre_scratch;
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
    constexpr int max_restarts = 4;
    for (int restart = 0; restart <= max_restarts; ++restart) {
        // The true residual; done when it is small enough.
        apply(sys, x, ap, scratch);
        rows([&](std::size_t i) { r[i] = b[i] - ap[i]; });
        double r_norm = std::sqrt(dot(r, r, w, h));
        rep.relative_residual = r_norm / b_norm;
        if (r_norm <= tol * b_norm || rep.iterations >= max_iterations) break;
        precondition(sys, r, z, pre_scratch);
        std::copy(z.begin(), z.end(), p.begin());
        double rz = dot(r, z, w, h);
        const int start = rep.iterations;
        while (r_norm > tol * b_norm && rep.iterations < max_iterations) {
            apply(sys, p, ap, scratch);
            const double pap = dot(p, ap, w, h);
            if (!(pap > 0)) break;
            const float alpha = static_cast<float>(rz / pap);
            rows([&](std::size_t i) {
                x[i] += alpha * p[i];
                r[i] -= alpha * ap[i];
            });
            ++rep.iterations;
            r_norm = std::sqrt(dot(r, r, w, h));
            precondition(sys, r, z, pre_scratch);
            const double rz_new = dot(r, z, w, h);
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
