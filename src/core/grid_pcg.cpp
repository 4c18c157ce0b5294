// SPDX-License-Identifier: MIT
// Multigrid-preconditioned conjugate gradient on 5-point grid systems (see grid_pcg.hpp). The
// iteration is the textbook one (Saad, "Iterative Methods for Sparse Linear Systems", 2nd ed.,
// algorithm 9.1) with passes fused: q = A p together with p.q; x, r and r.r together; then
// z = M r (the V-cycle, into q's plane, which is free by then) and r.z; p = z + beta p.

#include "core/grid_pcg.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

#include "core/map.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

using Vec = std::vector<double>;

// The diagonal of A at pixel k = y * width + x.
inline double diagonal(const GridSystem& a, std::size_t k, int x, int y) {
    double d = a.data.empty() ? a.data_value : a.data[k];
    d += static_cast<double>(a.east[k]) + a.south[k];
    if (x > 0) d += a.east[k - 1];
    if (y > 0) d += a.south[k - static_cast<std::size_t>(a.width)];
    return d;
}

// (A v)_k, written data_k v_k + sum_q c_kq (v_k - v_q) (diag v_k - sum c v_q would cancel when
// the couplings are large). The vectors are double: with couplings 1e5 times the data weight,
// as edge-aware systems have, the rounding of a float x alone leaves a relative residual of
// 1e-3..1e-2, so no useful tolerance could be reached.
// Interior: the pixel has all 4 neighbours (no tests; the same sum in the same order).
template <bool Interior = false>
inline double apply_row_pixel(const GridSystem& a, std::span<const double> v, std::size_t k, int x,
                              int y) {
    const std::size_t w = static_cast<std::size_t>(a.width);
    const double vk = v[k];
    double s = static_cast<double>(a.data.empty() ? a.data_value : a.data[k]) * vk;
    if (Interior || x + 1 < a.width) s += a.east[k] * (vk - v[k + 1]);
    if (Interior || x > 0) s += a.east[k - 1] * (vk - v[k - 1]);
    if (Interior || y + 1 < a.height) s += a.south[k] * (vk - v[k + w]);
    if (Interior || y > 0) s += a.south[k - w] * (vk - v[k - w]);
    return s;
}

// fn(x, interior) for x = x0, x0 + step, ... < width on row y: interior (a
// std::true_type or std::false_type) says whether pixel x has all 4 neighbours, so that the
// pixel code can drop its edge tests for the bulk of the row.
template <typename Fn>
inline void for_row(const GridSystem& a, int y, int x0, int step, Fn fn) {
    const bool inner_row = y > 0 && y + 1 < a.height;
    int x = x0;
    if (inner_row) {
        for (; x < 1; x += step) fn(x, std::false_type{});
        for (; x + 1 < a.width; x += step) fn(x, std::true_type{});
    }
    for (; x < a.width; x += step) fn(x, std::false_type{});
}

// y = A v, and sum_k v_k y_k (or, with `minus`, y = minus - A v and sum y_k^2).
template <bool Residual>
double multiply(const GridSystem& a, std::span<const double> v, std::span<double> y,
                std::span<const double> minus) {
    return parallel_reduce_rows(
        a.height, a.width, 0.0,
        [&](const RowChunk& c) {
            double s = 0;
            for (int yy = c.y0; yy < c.y1; ++yy) {
                const std::size_t row = static_cast<std::size_t>(yy) * a.width;
                for_row(a, yy, 0, 1, [&](int x, auto interior) {
                    const std::size_t k = row + x;
                    const double av = apply_row_pixel<decltype(interior)::value>(a, v, k, x, yy);
                    if constexpr (Residual) {
                        const double r = minus[k] - av;
                        y[k] = r;
                        s += static_cast<double>(r) * r;
                    } else {
                        y[k] = av;
                        s += static_cast<double>(v[k]) * av;
                    }
                });
            }
            return s;
        },
        [](double p, double q) { return p + q; });
}

// u.v over the grid.
double dot(const GridSystem& a, std::span<const double> u, std::span<const double> v) {
    return parallel_reduce_rows(
        a.height, a.width, 0.0,
        [&](const RowChunk& c) {
            double s = 0;
            const std::size_t end = static_cast<std::size_t>(c.y1) * a.width;
            for (std::size_t k = static_cast<std::size_t>(c.y0) * a.width; k < end; ++k)
                s += u[k] * v[k];
            return s;
        },
        [](double p, double q) { return p + q; });
}

// The coarse grid of the V-cycle: 2x2 blocks, data summed over the block (the Galerkin
// product of the piecewise-constant prolongation), couplings summed over the two edges
// crossing between blocks and scaled by coarse_coupling_scale. The Galerkin couplings (not
// scaled) make the coarse operator of a Laplacian twice as stiff as the same Laplacian
// discretised on the coarse grid (the 2-D Dirichlet energy does not change with the grid
// spacing), so the coarse correction comes out too small, and more so on every level below;
// scaling them down is the usual rescaling of aggregation multigrid (Braess 1995), by 0.5 for
// the Laplacian. lischinski06's edge-aware systems converge faster with 0.7: PCG iterations to
// a relative residual of 1e-4 on the 683 x 342 grid of the 8.4 MP forest tile, with 2 sweep
// pairs: 0.5 -> 80, 0.6 -> 75, 0.7 -> 72, 0.8 -> 70 (and with 1 pair: 0.4 -> 157, 0.5 -> 137,
// 0.6 -> 124); 0.8 is within 3 % of 0.7 on mpi_atrium_3, kiara_1_dawn_1k and MtTamWest too.
// The cycle stays a symmetric positive definite operator.
constexpr double coarse_coupling_scale = 0.7;
GridSystem coarsen(const GridSystem& a) {
    GridSystem c;
    c.width = (a.width + 1) / 2;
    c.height = (a.height + 1) / 2;
    const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
    c.data.resize(n);
    c.east.resize(n);
    c.south.resize(n);
    const std::size_t w = static_cast<std::size_t>(a.width);
    parallel_for_rows(c.height, c.width, [&](const RowChunk& ch) {
        for (int y = ch.y0; y < ch.y1; ++y)
            for (int x = 0; x < c.width; ++x) {
                const int x1 = std::min(a.width, 2 * x + 2), y1 = std::min(a.height, 2 * y + 2);
                double data = 0, east = 0, south = 0;
                for (int j = 2 * y; j < y1; ++j)
                    for (int i = 2 * x; i < x1; ++i) {
                        const std::size_t k = j * w + i;
                        data += a.data.empty() ? a.data_value : a.data[k];
                        // Edges leaving the block to the right or below.
                        if (i == 2 * x + 1 && i + 1 < a.width) east += a.east[k];
                        if (j == 2 * y + 1 && j + 1 < a.height) south += a.south[k];
                    }
                const std::size_t kc = static_cast<std::size_t>(y) * c.width + x;
                c.data[kc] = static_cast<float>(data);
                c.east[kc] = static_cast<float>(coarse_coupling_scale * east);
                c.south[kc] = static_cast<float>(coarse_coupling_scale * south);
            }
    });
    return c;
}

// Red-black Gauss-Seidel half sweep over the pixels of one colour ((x + y) % 2 == colour):
// u_p = (f_p + sum_q c_pq u_q) / d_p. Pixels of one colour have no neighbours of that colour,
// so the rows can run in parallel.
// `inv_diag` holds 1 / diagonal() of every pixel (computed once per level, not per sweep: a
// product per pixel instead of a division).
void gauss_seidel(const GridSystem& a, std::span<const double> inv_diag, std::span<const double> f,
                  std::span<double> u, int colour) {
    const std::size_t w = static_cast<std::size_t>(a.width);
    parallel_for_rows(a.height, a.width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            const std::size_t row = static_cast<std::size_t>(y) * w;
            for_row(a, y, (y + colour) & 1, 2, [&](int x, auto interior) {
                constexpr bool in = decltype(interior)::value;
                const std::size_t k = row + x;
                double s = f[k];
                if (in || x + 1 < a.width) s += a.east[k] * u[k + 1];
                if (in || x > 0) s += a.east[k - 1] * u[k - 1];
                if (in || y + 1 < a.height) s += a.south[k] * u[k + w];
                if (in || y > 0) s += a.south[k - w] * u[k - w];
                u[k] = s * inv_diag[k];
            });
        }
    });
}

constexpr int coarsest_side = 4;
constexpr int coarsest_sweeps = 8;
// Red-black sweep pairs before and after each coarse correction. On the forest tile's grid
// (above) 1, 2 and 3 pairs took 137, 72 and 56 iterations: 2 costs the least CPU time.
constexpr int smoothing_sweeps = 2;

// The V-cycle preconditioner: the coarse systems and their working planes.
class Multigrid {
  public:
    explicit Multigrid(const GridSystem& a) : fine_(a) {
        const GridSystem* s = &a;
        while (std::max(s->width, s->height) > coarsest_side) {
            coarse_.push_back(coarsen(*s));
            s = &coarse_.back();
        }
        for (const GridSystem& c : coarse_) {
            const std::size_t n = static_cast<std::size_t>(c.width) * c.height;
            rhs_.emplace_back(n);
            u_.emplace_back(n);
        }
        diag_.push_back(inverse_diagonals(a));
        for (const GridSystem& c : coarse_) diag_.push_back(inverse_diagonals(c));
        scratch_.resize(static_cast<std::size_t>(a.width) * a.height);
    }

    // z = V(r), u starting from 0 on every level.
    void apply(std::span<const double> r, std::span<double> z) { cycle(0, fine_, r, z); }

  private:
    static Vec inverse_diagonals(const GridSystem& a) {
        Vec d(static_cast<std::size_t>(a.width) * a.height);
        parallel_for_rows(a.height, a.width, [&](const RowChunk& c) {
            for (int y = c.y0; y < c.y1; ++y)
                for (int x = 0; x < a.width; ++x) {
                    const std::size_t k = static_cast<std::size_t>(y) * a.width + x;
                    d[k] = 1.0 / diagonal(a, k, x, y);
                }
        });
        return d;
    }

    void cycle(std::size_t level, const GridSystem& a, std::span<const double> f,
               std::span<double> u) {
        std::fill(u.begin(), u.end(), 0.0f);
        const std::span<const double> d = diag_[level];
        if (level == coarse_.size()) {  // a few pixels: symmetric sweeps until nearly solved
            for (int i = 0; i < coarsest_sweeps; ++i) {
                gauss_seidel(a, d, f, u, 0);
                gauss_seidel(a, d, f, u, 1);
                gauss_seidel(a, d, f, u, 1);
                gauss_seidel(a, d, f, u, 0);
            }
            return;
        }
        for (int i = 0; i < smoothing_sweeps; ++i) {
            gauss_seidel(a, d, f, u, 0);
            gauss_seidel(a, d, f, u, 1);
        }
        // The residual, summed over each 2x2 block into the coarse right-hand side (P^T).
        const GridSystem& c = coarse_[level];
        std::span<double> res(scratch_.data(), u.size());
        multiply<true>(a, u, res, f);
        Vec& fc = rhs_[level];
        parallel_for_rows(c.height, c.width, [&](const RowChunk& ch) {
            for (int y = ch.y0; y < ch.y1; ++y)
                for (int x = 0; x < c.width; ++x) {
                    double s = 0;
                    for (int j = 2 * y; j < std::min(a.height, 2 * y + 2); ++j)
                        for (int i = 2 * x; i < std::min(a.width, 2 * x + 2); ++i)
                            s += res[static_cast<std::size_t>(j) * a.width + i];
                    fc[static_cast<std::size_t>(y) * c.width + x] = s;
                }
        });
        cycle(level + 1, c, fc, u_[level]);
        const Vec& uc = u_[level];  // + P u_c: each pixel gets its block's correction
        parallel_for_rows(a.height, a.width, [&](const RowChunk& ch) {
            for (int y = ch.y0; y < ch.y1; ++y) {
                const double* cr = uc.data() + static_cast<std::size_t>(y / 2) * c.width;
                double* ur = u.data() + static_cast<std::size_t>(y) * a.width;
                for (int x = 0; x < a.width; ++x) ur[x] += cr[x / 2];
            }
        });
        for (int i = 0; i < smoothing_sweeps; ++i) {
            gauss_seidel(a, d, f, u, 1);
            gauss_seidel(a, d, f, u, 0);
        }
    }

    const GridSystem& fine_;
    std::vector<GridSystem> coarse_;
    std::vector<Vec> rhs_, u_;
    std::vector<Vec> diag_;  // 1 / diagonal, per level, the fine grid first
    Vec scratch_;  // the fine residual (coarse levels use its first part)
};

}  // namespace

void grid_multiply(const GridSystem& a, std::span<const double> x, std::span<double> y) {
    multiply<false>(a, x, y, {});
}

double grid_relative_residual(const GridSystem& a, std::span<const double> b,
                              std::span<const double> x) {
    const std::size_t w = static_cast<std::size_t>(a.width);
    double rr = 0, bb = 0;
    for (int y = 0; y < a.height; ++y)
        for (int xx = 0; xx < a.width; ++xx) {
            const std::size_t k = y * w + xx;
            double d = a.data.empty() ? a.data_value : a.data[k];
            double s = 0;
            auto couple = [&](double c, std::size_t q) {
                d += c;
                s -= c * x[q];
            };
            if (xx + 1 < a.width) couple(a.east[k], k + 1);
            if (xx > 0) couple(a.east[k - 1], k - 1);
            if (y + 1 < a.height) couple(a.south[k], k + w);
            if (y > 0) couple(a.south[k - w], k - w);
            const double r = b[k] - (d * x[k] + s);
            rr += r * r;
            bb += static_cast<double>(b[k]) * b[k];
        }
    if (bb == 0) return rr == 0 ? 0.0 : 1.0;
    return std::sqrt(rr / bb);
}

PcgResult grid_pcg(const GridSystem& a, std::span<const double> b, std::span<double> x,
                   double tolerance, int max_iterations) {
    PcgResult result;
    const std::size_t n = static_cast<std::size_t>(a.width) * static_cast<std::size_t>(a.height);
    if (n == 0) {
        result.converged = true;
        return result;
    }
    const double b_norm = std::sqrt(dot(a, b, b));
    if (b_norm == 0) {  // A is definite: the solution of A x = 0 is 0
        std::fill(x.begin(), x.end(), 0.0);
        result.converged = true;
        return result;
    }
    Vec r(n), p(n), q(n);
    Multigrid mg(a);
    double rr = multiply<true>(a, x, r, b);
    const double goal = tolerance * b_norm;
    // z = M r into q, and r.z.
    auto precondition = [&]() {
        mg.apply(r, q);
        return dot(a, r, q);
    };
    // p = z + beta p (beta = 0: a fresh direction).
    auto update_direction = [&](double beta) {
        for_each_pixel(a.width, a.height,
                       [&](std::size_t k) { p[k] = beta == 0.0 ? q[k] : q[k] + beta * p[k]; });
    };
    double rz = precondition();
    update_direction(0.0);
    while (true) {
        if (std::sqrt(rr) <= goal) {
            // The recursive residual says done: check the true one.
            rr = multiply<true>(a, x, r, b);
            if (std::sqrt(rr) <= goal) {
                result.converged = true;
                break;
            }
            rz = precondition();
            update_direction(0.0);
        }
        if (result.iterations >= max_iterations) break;
        ++result.iterations;
        const double pq = multiply<false>(a, p, q, {});
        if (!(pq > 0)) break;  // p = 0: nothing left to reduce
        const double alpha = rz / pq;
        rr = parallel_reduce_rows(
            a.height, a.width, 0.0,
            [&](const RowChunk& c) {
                double t = 0;
                const std::size_t end = static_cast<std::size_t>(c.y1) * a.width;
                for (std::size_t k = static_cast<std::size_t>(c.y0) * a.width; k < end; ++k) {
                    x[k] += alpha * p[k];
                    r[k] -= alpha * q[k];
                    t += static_cast<double>(r[k]) * r[k];
                }
                return t;
            },
            [](double u, double v) { return u + v; });
        const double rz_new = precondition();
        update_direction(rz_new / rz);
        rz = rz_new;
    }
    result.relative_residual = std::sqrt(rr) / b_norm;
    return result;
}

}  // namespace hdrtone
