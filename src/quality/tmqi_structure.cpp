// SPDX-License-Identifier: MIT
// TMQI structural fidelity of one scale (Yeganeh & Wang 2013, eqs. 1-5): local Gaussian moments
// of the HDR and LDR luminance over the valid region, the CSF-based visibility mapping of the
// deviations, and the mean of the local map.
//
// The moments come from separable passes in double precision: per output row a vertical pass
// (11 input rows -> 5 rows: h, l, h^2, l^2, h l), then a horizontal pass. HDR values reach 2^32,
// so E[h^2] - mu^2 cancels: its error is a few 1e-16 E[h^2]. Two defences:
//  - the HDR values are shifted by an offset c, one per output row and block of 256 columns
//    (the input at the block's centre): variance and covariance do not change, and the error
//    becomes a few 1e-16 E[(h - c)^2], small wherever the neighbourhood is smooth;
//  - a window whose variance is still below 1e-9 E[(h - c)^2] (relative error above ~1e-5) is
//    recomputed directly with centred sums, and a constant window gets exactly zero deviation
//    and covariance.
// Without the offset, a bright near-flat region (every window on the direct path) took 15x
// the time of a natural image.

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "hdrtone/parallel.hpp"
#include "quality/tmqi_internal.hpp"

namespace hdrtone::tmqi_detail {

namespace {

constexpr double c1 = 0.01;  // eq. 5
constexpr double c2 = 10.0;
constexpr double cancellation_guard = 1e-9;

// Phi(z) on [-3, 8.5] (sigma >= 0 gives z >= -3; above 8.3 Phi rounds to 1) as a cubic Hermite
// table of Phi and its derivative, built once from std::erfc: |error| < 1e-10 (h = 11.5 / 1024;
// the bound is h^4 / 384 times the largest fourth derivative), at a fraction of erfc's cost.
class PhiTable {
  public:
    static constexpr double z_min = -3.0, z_max = 8.5;
    static constexpr int intervals = 1024;
    PhiTable() {
        for (int i = 0; i <= intervals; ++i) {
            const double z = z_min + i * step;
            value_[i] = 0.5 * std::erfc(-z / std::sqrt(2.0));
            slope_[i] = step * std::exp(-0.5 * z * z) / std::sqrt(2 * 3.14159265358979323846);
        }
    }
    double operator()(double z) const {
        if (z >= z_max) return 1.0;
        if (z < z_min) return 0.5 * std::erfc(-z / std::sqrt(2.0));  // not reached from sigma >= 0
        const double t = (z - z_min) / step;
        const int i = std::min(static_cast<int>(t), intervals - 1);
        const double u = t - i, u2 = u * u, u3 = u2 * u;
        return (2 * u3 - 3 * u2 + 1) * value_[i] + (u3 - 2 * u2 + u) * slope_[i] +
               (-2 * u3 + 3 * u2) * value_[i + 1] + (u3 - u2) * slope_[i + 1];
    }

  private:
    static constexpr double step = (z_max - z_min) / intervals;
    std::array<double, intervals + 1> value_{}, slope_{};  // slope_: dPhi/dz times step
};

const PhiTable& phi_table() {
    static const PhiTable table;
    return table;
}

struct Moments {
    double mu_h, mu_l, var_h, var_l, cov;
};

// The moments of the window whose top-left input pixel is at hp (row stride w), directly with
// centred sums; a constant HDR window keeps the LDR moments of the separable pass (`fast`, exact
// enough for values <= 255) and gets exactly zero HDR deviation and covariance.
Moments exact_moments(const double* hp, const double* lp, std::size_t w, const Moments& fast) {
    const auto& g = gaussian_taps();
    const double first = hp[0];
    bool constant = true;
    for (int i = 0; i < window && constant; ++i)
        for (int j = 0; j < window; ++j)
            if (hp[i * w + j] != first) {
                constant = false;
                break;
            }
    if (constant) return {first, fast.mu_l, 0.0, fast.var_l, 0.0};
    double mu_h = 0, mu_l = 0;
    for (int i = 0; i < window; ++i)
        for (int j = 0; j < window; ++j) {
            mu_h += g[i] * g[j] * hp[i * w + j];
            mu_l += g[i] * g[j] * lp[i * w + j];
        }
    double var_h = 0, var_l = 0, cov = 0;
    for (int i = 0; i < window; ++i)
        for (int j = 0; j < window; ++j) {
            const double wij = g[i] * g[j];
            const double dh = hp[i * w + j] - mu_h, dl = lp[i * w + j] - mu_l;
            var_h += wij * dh * dh;
            var_l += wij * dl * dl;
            cov += wij * dh * dl;
        }
    return {mu_h, mu_l, var_h, var_l, cov};
}

// out[x] = sum_k g[k] in[x + k] for x < count, using the symmetry g[k] = g[10 - k].
void horizontal(const double* in, double* out, int count, const std::array<double, window>& g) {
    for (int x = 0; x < count; ++x) out[x] = g[radius] * in[x + radius];
    for (int k = 0; k < radius; ++k) {
        const double gk = g[k];
        for (int x = 0; x < count; ++x) out[x] += gk * (in[x + k] + in[x + window - 1 - k]);
    }
}

// S_f over the valid region of a width x height pair. rows(y0, count, h_buffer, l_buffer) gives
// pointers to input rows y0 .. y0 + count - 1 of both images (row stride width), either into
// existing planes or into the buffers it fills.
template <typename Rows>
double fidelity(int width, int height, double f, const Rows& rows, std::vector<float>* map) {
    const int out_width = width - (window - 1), out_height = height - (window - 1);
    const double tau = visibility_threshold(f);
    const auto& g = gaussian_taps();
    const PhiTable& phi = phi_table();
    const std::size_t w = static_cast<std::size_t>(width);
    if (map) map->assign(static_cast<std::size_t>(out_width) * out_height, 0.0f);

    // Chunks of output rows fixed by the size alone (deterministic sums); about 64k outputs
    // each, so a streamed source recomputes few of the 10 rows chunks share.
    const int rows_per_chunk = std::max(1, 65536 / out_width);
    const int chunks = (out_height + rows_per_chunk - 1) / rows_per_chunk;
    const double total = parallel_reduce(chunks, 0.0, [&](int index) {
        const int y0 = index * rows_per_chunk, y1 = std::min(out_height, y0 + rows_per_chunk);
        std::vector<double> h_buffer, l_buffer;
        const auto [h_rows, l_rows] = rows(y0, y1 - y0 + window - 1, h_buffer, l_buffer);
        // Blocks of `block` output columns: the vertical sums of the block's 10 + block input
        // columns (5 rows: h, l, h^2, l^2, h l) and the horizontal results stay in local arrays,
        // in L1 and visibly unaliased, so both passes vectorise.
        constexpr int block = 256;
        double vertical[5][block + window - 1];
        double result[5][block];
        double sum = 0;
        for (int y = y0; y < y1; ++y) {
            const double* h_top = h_rows + (y - y0) * w;
            const double* l_top = l_rows + (y - y0) * w;
            float* map_row = map ? map->data() + static_cast<std::size_t>(y) * out_width : nullptr;
            for (int x0 = 0; x0 < out_width; x0 += block) {
                const int count = std::min(block, out_width - x0);
                const int inputs = count + window - 1;
                const double* hc = h_top + radius * w + x0;
                const double* lc = l_top + radius * w + x0;
                const double offset = hc[inputs / 2];
                const double gc = g[radius];
                for (int x = 0; x < inputs; ++x) {
                    const double a = hc[x] - offset, b = lc[x];
                    vertical[0][x] = gc * a;
                    vertical[1][x] = gc * b;
                    vertical[2][x] = gc * (a * a);
                    vertical[3][x] = gc * (b * b);
                    vertical[4][x] = gc * (a * b);
                }
                for (int k = 0; k < radius; ++k) {
                    const double gk = g[k];
                    const double* h0 = h_top + k * w + x0;
                    const double* h1 = h_top + (window - 1 - k) * w + x0;
                    const double* l0 = l_top + k * w + x0;
                    const double* l1 = l_top + (window - 1 - k) * w + x0;
                    for (int x = 0; x < inputs; ++x) {
                        const double a0 = h0[x] - offset, a1 = h1[x] - offset;
                        const double b0 = l0[x], b1 = l1[x];
                        vertical[0][x] += gk * (a0 + a1);
                        vertical[1][x] += gk * (b0 + b1);
                        vertical[2][x] += gk * (a0 * a0 + a1 * a1);
                        vertical[3][x] += gk * (b0 * b0 + b1 * b1);
                        vertical[4][x] += gk * (a0 * b0 + a1 * b1);
                    }
                }
                for (int m = 0; m < 5; ++m) horizontal(vertical[m], result[m], count, g);
                for (int i = 0; i < count; ++i) {
                    const int x = x0 + i;
                    // mh and ehh are moments of h - offset; the variance and covariance are not.
                    const double mh = result[0][i], ml = result[1][i], ehh = result[2][i];
                    Moments m{mh, ml, ehh - mh * mh, result[3][i] - ml * ml,
                              result[4][i] - mh * ml};
                    if (m.var_h <= cancellation_guard * ehh)
                        m = exact_moments(h_top + x, l_top + x, w, m);
                    const double sigma_h = std::sqrt(std::max(0.0, m.var_h));
                    const double sigma_l = std::sqrt(std::max(0.0, m.var_l));
                    const double vis_h = phi((sigma_h - tau) / (tau / 3)),
                                 vis_l = phi((sigma_l - tau) / (tau / 3));
                    const double s = (2 * vis_h * vis_l + c1) /
                                     (vis_h * vis_h + vis_l * vis_l + c1) *
                                     ((m.cov + c2) / (sigma_h * sigma_l + c2));
                    sum += s;
                    if (map_row) map_row[x] = static_cast<float>(s);
                }
            }
        }
        return sum;
    }, [](double a, double b) { return a + b; });
    return total / (static_cast<double>(out_width) * out_height);
}

using RowPair = std::pair<const double*, const double*>;

}  // namespace

double visibility(double sigma, double tau) { return phi_table()((sigma - tau) / (tau / 3)); }

double structural_fidelity(const Luma& h, const Luma& l, double f, std::vector<float>* map) {
    const std::size_t w = static_cast<std::size_t>(h.width);
    auto rows = [&](int y0, int, std::vector<double>&, std::vector<double>&) {
        return RowPair{h.values.data() + y0 * w, l.values.data() + y0 * w};
    };
    return fidelity(h.width, h.height, f, rows, map);
}

double structural_fidelity(const Source& source, int level, double f, std::vector<float>* map) {
    const std::size_t w = static_cast<std::size_t>(source.width(level));
    auto rows = [&](int y0, int count, std::vector<double>& h, std::vector<double>& l) {
        h.resize(count * w);
        l.resize(count * w);
        std::vector<double> scratch;
        for (int r = 0; r < count; ++r)
            source.rows(level, y0 + r, h.data() + r * w, l.data() + r * w, scratch);
        return RowPair{h.data(), l.data()};
    };
    return fidelity(source.width(level), source.height(level), f, rows, map);
}

}  // namespace hdrtone::tmqi_detail
