// SPDX-License-Identifier: MIT
// Primal-dual interior point for  min 1/2 x'Qx + q'x  s.t.  Cx >= d  (see qp.hpp).
//
// With slacks s = Cx - d >= 0 and multipliers z >= 0 the KKT conditions are
//     Qx + q - C'z = 0,   Cx - s - d = 0,   s_i z_i = 0.
// Each Newton step eliminates ds and dz and solves the n x n system
//     (Q + C' diag(z/s) C) dx = -r_d - C' diag(1/s) (r_c + Z r_p)
// by Cholesky; the predictor (affine) step and the corrector reuse one factorisation
// (Nocedal & Wright, Algorithm 16.4).

#include "core/qp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hdrtone::qp {

namespace {

using Vec = std::vector<double>;

double dot(std::span<const double> a, std::span<const double> b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

double norm_inf(std::span<const double> a) {
    double m = 0;
    for (double v : a) m = std::max(m, std::abs(v));
    return m;
}

// In-place Cholesky factorisation A = LL' (lower triangle of `a`, row-major n x n). Returns
// false when A is not numerically positive definite.
bool cholesky(std::vector<double>& a, int n) {
    for (int j = 0; j < n; ++j) {
        double diag = a[j * n + j];
        for (int k = 0; k < j; ++k) diag -= a[j * n + k] * a[j * n + k];
        if (!(diag > 0)) return false;
        const double l = std::sqrt(diag);
        a[j * n + j] = l;
        for (int i = j + 1; i < n; ++i) {
            double v = a[i * n + j];
            for (int k = 0; k < j; ++k) v -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = v / l;
        }
    }
    return true;
}

// Solves LL'x = b with the factor from cholesky(); b is overwritten with x.
void cholesky_solve(const std::vector<double>& l, int n, Vec& b) {
    for (int i = 0; i < n; ++i) {
        double v = b[i];
        for (int k = 0; k < i; ++k) v -= l[i * n + k] * b[k];
        b[i] = v / l[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double v = b[i];
        for (int k = i + 1; k < n; ++k) v -= l[k * n + i] * b[k];
        b[i] = v / l[i * n + i];
    }
}

// The largest step in (0, 1] that keeps v + step * dv >= 0.
double max_step(const Vec& v, const Vec& dv) {
    double step = 1;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (dv[i] < 0) step = std::min(step, -v[i] / dv[i]);
    return step;
}

// Sparse view of C: the non-zero entries of each row, so that C'DC costs O(nnz^2 per row)
// instead of O(m n^2) (the Mantiuk08 constraints are an identity and one dense row).
struct SparseRows {
    std::vector<int> start;  // m + 1 offsets into col/value
    std::vector<int> col;
    Vec value;
};

SparseRows sparse_rows(const Problem& p) {
    SparseRows s;
    const int m = p.constraint_count();
    s.start.reserve(m + 1);
    for (int i = 0; i < m; ++i) {
        s.start.push_back(static_cast<int>(s.col.size()));
        for (int j = 0; j < p.n; ++j) {
            const double c = p.C[static_cast<std::size_t>(i) * p.n + j];
            if (c != 0) {
                s.col.push_back(j);
                s.value.push_back(c);
            }
        }
    }
    s.start.push_back(static_cast<int>(s.col.size()));
    return s;
}

void multiply(const SparseRows& c, std::span<const double> x, Vec& out) {  // out = Cx
    for (std::size_t i = 0; i + 1 < c.start.size(); ++i) {
        double v = 0;
        for (int k = c.start[i]; k < c.start[i + 1]; ++k) v += c.value[k] * x[c.col[k]];
        out[i] = v;
    }
}

void multiply_transposed(const SparseRows& c, std::span<const double> y, Vec& out) {  // out = C'y
    std::fill(out.begin(), out.end(), 0.0);
    for (std::size_t i = 0; i + 1 < c.start.size(); ++i)
        for (int k = c.start[i]; k < c.start[i + 1]; ++k) out[c.col[k]] += c.value[k] * y[i];
}

}  // namespace

double objective(const Problem& p, std::span<const double> x) {
    double f = 0;
    for (int i = 0; i < p.n; ++i) {
        double row = 0;
        for (int j = 0; j < p.n; ++j) row += p.Q[static_cast<std::size_t>(i) * p.n + j] * x[j];
        f += x[i] * (0.5 * row + p.q[i]);
    }
    return f;
}

Result solve(const Problem& p, const Options& options, std::span<const double> start) {
    const int n = p.n;
    const int m = p.constraint_count();
    if (n <= 0 || p.Q.size() != static_cast<std::size_t>(n) * n ||
        p.q.size() != static_cast<std::size_t>(n) ||
        p.C.size() != static_cast<std::size_t>(m) * n ||
        (!start.empty() && start.size() != static_cast<std::size_t>(n)))
        throw std::invalid_argument("qp::solve: inconsistent problem sizes");

    const SparseRows c = sparse_rows(p);
    Result r;
    r.x.assign(n, 0.0);
    if (!start.empty()) std::copy(start.begin(), start.end(), r.x.begin());

    // Starting slacks and multipliers: strictly positive, of the size of the data.
    Vec s(m), z(m, 1.0);
    multiply(c, r.x, s);
    for (int i = 0; i < m; ++i) s[i] = std::max(s[i] - p.d[i], 1.0);

    const double scale_q = 1 + norm_inf(p.q);
    const double scale_d = 1 + norm_inf(p.d);

    Vec r_d(n), r_p(m), qx(n), ctz(n), cx(m), rhs(n), dx(n), ds(m), dz(m), dx_aff(n), ds_aff(m),
        dz_aff(m);
    Vec w(m), tmp(m), tmp_n(n);
    std::vector<double> k(static_cast<std::size_t>(n) * n);

    // One Newton direction for a complementarity target r_c (the residual of s_i z_i).
    auto direction = [&](const Vec& r_c, Vec& out_dx, Vec& out_ds, Vec& out_dz) {
        // rhs = -r_d - C' diag(1/s) (r_c + Z r_p)
        for (int i = 0; i < m; ++i) tmp[i] = (r_c[i] + z[i] * r_p[i]) / s[i];
        multiply_transposed(c, tmp, tmp_n);
        for (int j = 0; j < n; ++j) out_dx[j] = -r_d[j] - tmp_n[j];
        cholesky_solve(k, n, out_dx);
        multiply(c, out_dx, out_ds);
        for (int i = 0; i < m; ++i) {
            out_ds[i] += r_p[i];                              // ds = C dx + r_p
            out_dz[i] = (-r_c[i] - z[i] * out_ds[i]) / s[i];  // Z ds + S dz = -r_c
        }
    };

    for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
        for (int i = 0; i < n; ++i) {
            double v = 0;
            for (int j = 0; j < n; ++j) v += p.Q[static_cast<std::size_t>(i) * n + j] * r.x[j];
            qx[i] = v;
        }
        multiply_transposed(c, z, ctz);
        for (int i = 0; i < n; ++i) r_d[i] = qx[i] + p.q[i] - ctz[i];
        multiply(c, r.x, cx);
        for (int i = 0; i < m; ++i) r_p[i] = cx[i] - s[i] - p.d[i];
        const double mu = m > 0 ? dot(s, z) / m : 0.0;
        if (mu <= options.tolerance && norm_inf(r_d) <= options.tolerance * scale_q &&
            norm_inf(r_p) <= options.tolerance * scale_d) {
            r.converged = true;
            break;
        }

        // K = Q + C' diag(z/s) C, regularised slightly if the factorisation fails.
        for (double regularisation = 0;; regularisation = std::max(1e-12, regularisation * 100)) {
            std::copy(p.Q.begin(), p.Q.end(), k.begin());
            for (int i = 0; i < m; ++i) {
                const double wi = z[i] / s[i];
                for (int a = c.start[i]; a < c.start[i + 1]; ++a)
                    for (int b = c.start[i]; b < c.start[i + 1]; ++b)
                        k[static_cast<std::size_t>(c.col[a]) * n + c.col[b]] +=
                            wi * c.value[a] * c.value[b];
            }
            const double diag_scale = 1 + norm_inf(k);
            for (int j = 0; j < n; ++j)
                k[static_cast<std::size_t>(j) * n + j] += regularisation * diag_scale;
            if (cholesky(k, n)) break;
            if (regularisation > 1) return r;  // hopeless: not convex
        }

        // Predictor: the pure Newton (affine-scaling) step.
        for (int i = 0; i < m; ++i) w[i] = s[i] * z[i];
        direction(w, dx_aff, ds_aff, dz_aff);
        const double step_aff = std::min(max_step(s, ds_aff), max_step(z, dz_aff));
        double mu_aff = 0;
        for (int i = 0; i < m; ++i)
            mu_aff += (s[i] + step_aff * ds_aff[i]) * (z[i] + step_aff * dz_aff[i]);
        mu_aff = m > 0 ? mu_aff / m : 0.0;
        const double sigma = mu > 0 ? std::pow(mu_aff / mu, 3) : 0.0;

        // Corrector: centring plus the second-order term of the complementarity.
        for (int i = 0; i < m; ++i) w[i] = s[i] * z[i] + ds_aff[i] * dz_aff[i] - sigma * mu;
        direction(w, dx, ds, dz);
        const double step = std::min(1.0, 0.995 * std::min(max_step(s, ds), max_step(z, dz)));
        for (int j = 0; j < n; ++j) r.x[j] += step * dx[j];
        for (int i = 0; i < m; ++i) {
            s[i] += step * ds[i];
            z[i] += step * dz[i];
        }
    }
    r.multipliers = z;
    return r;
}

}  // namespace hdrtone::qp
