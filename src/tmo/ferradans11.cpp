// SPDX-License-Identifier: MIT
// Ferradans et al. 2011: visual adaptation, then variational contrast enhancement
// (operators.md section 2.10; ferradans11.hpp).

#include "hdrtone/tmo/ferradans11.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "core/fft.hpp"
#include "core/map.hpp"
#include "core/plane.hpp"
#include "hdrtone/color.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/ferradans11_internal.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double dt = 0.2;                 // gradient-descent step
constexpr double attach = 255.0 / 253.0;   // alpha, the weight of the attachment to mean(u0)
constexpr double stop_change = dt / 20.0;  // summed per-channel mean |change| that ends the descent
constexpr int powers = 7;                  // u^1 .. u^7

// q[b][m]: s(t - v) = sum_b (-1)^b v^b sum_m q[b][m] t^m, from the binomial expansion of the odd
// polynomial: q[b][a - b] = c_a C(a, b).
constexpr std::array<std::array<double, 8>, 8> expansion() {
    std::array<std::array<double, 8>, 8> q{};
    for (int i = 0; i < 4; ++i) {
        const int a = 2 * i + 1;
        double binom = 1;  // C(a, b)
        for (int b = 0; b <= a; ++b) {
            q[b][a - b] += ferradans11_poly[i] * binom;
            binom = binom * (a - b) / (b + 1);
        }
    }
    return q;
}
constexpr auto q_coeffs = expansion();

// The DCT-domain multipliers of the normalised sampled Gaussian on a mirrored line of n samples:
// sum_j g(j) cos(pi k j / n) over |j| <= 8 sigma (the period-2n extension is what mirrored
// borders mean, and the cosine is 2n-periodic, so wider kernels wrap correctly).
std::vector<double> gaussian_multipliers(int n, double sigma) {
    const int m = static_cast<int>(std::ceil(8 * sigma));
    std::vector<double> g(m + 1);
    double sum = 0;
    for (int j = 0; j <= m; ++j) {
        g[j] = std::exp(-0.5 * j * j / (sigma * sigma));
        sum += j ? 2 * g[j] : g[j];
    }
    std::vector<double> k(n);
    for (int i = 0; i < n; ++i) {
        double s = g[0];
        for (int j = 1; j <= m; ++j) s += 2 * g[j] * std::cos(std::numbers::pi * i * j / n);
        k[i] = s / sum;
    }
    return k;
}

struct Tap {
    int i0, i1;
    float t;
};

// Fine positions onto coarse cell centres ((i + 0.5) f - 0.5), clamped at the ends.
std::vector<Tap> taps(int n, int cn, int f) {
    std::vector<Tap> t(n);
    for (int x = 0; x < n; ++x) {
        const double pos = (x + 0.5) / f - 0.5;
        const int i0 = static_cast<int>(std::floor(pos));
        t[x] = {std::clamp(i0, 0, cn - 1), std::clamp(i0 + 1, 0, cn - 1),
                static_cast<float>(pos - i0)};
    }
    return t;
}

// The convolutions w * u^b of one plane, on the coarse grid, reused from iteration to iteration.
class Smoother {
  public:
    Smoother(int width, int height, double sigma)
        : w_(width),
          h_(height),
          f_(ferradans11_factor(sigma, width, height)),
          cw_((width + f_ - 1) / f_),
          ch_((height + f_ - 1) / f_),
          kx_(gaussian_multipliers(cw_, sigma / f_)),
          ky_(gaussian_multipliers(ch_, sigma / f_)),
          tx_(taps(width, cw_, f_)),
          ty_(taps(height, ch_, f_)) {
        for (auto& p : conv_) p.resize(static_cast<std::size_t>(cw_) * ch_);
        cell_.resize(width);
        for (int x = 0; x < width; ++x) cell_[x] = x / f_;
    }

    void convolve_powers(std::span<const float> u) {
        // Box means of u^b over f x f cells (edge cells over the pixels they have), in double.
        parallel_for(ch_, [&](int cy) {
            std::vector<double> acc(static_cast<std::size_t>(powers) * cw_, 0.0);
            const int y0 = cy * f_, y1 = std::min(h_, y0 + f_);
            for (int y = y0; y < y1; ++y) {
                const float* row = u.data() + static_cast<std::size_t>(y) * w_;
                for (int x = 0; x < w_; ++x) {
                    const double v = row[x];
                    double p = v;
                    double* a = acc.data() + cell_[x];
                    for (int b = 0; b < powers; ++b, p *= v)
                        a[static_cast<std::size_t>(b) * cw_] += p;
                }
            }
            for (int cx = 0; cx < cw_; ++cx) {
                const double n =
                    static_cast<double>(std::min(w_, (cx + 1) * f_) - cx * f_) * (y1 - y0);
                for (int b = 0; b < powers; ++b)
                    conv_[b][static_cast<std::size_t>(cy) * cw_ + cx] =
                        static_cast<float>(acc[static_cast<std::size_t>(b) * cw_ + cx] / n);
            }
        });
        for (auto& p : conv_) {
            fft::dct2_2d<float>(p, cw_, ch_);
            for (int ky = 0; ky < ch_; ++ky)
                for (int kx = 0; kx < cw_; ++kx)
                    p[static_cast<std::size_t>(ky) * cw_ + kx] *=
                        static_cast<float>(kx_[kx] * ky_[ky]);
            fft::idct2_2d<float>(p, cw_, ch_);
        }
        // R(x) = P(u(x)) with P(t) = sum_m A_m t^m, A_m = sum_b (-1)^b q[b][m] I_b linear in the
        // (smooth) convolutions: A_0 .. A_6 replace I_1 .. I_7 on the coarse grid (A_7 = c_7).
        for (std::size_t c = 0; c < conv_[0].size(); ++c) {
            std::array<double, 8> in{};
            in[0] = 1;  // I_0 = sum w = 1
            for (int b = 1; b <= powers; ++b) in[b] = conv_[b - 1][c];
            for (int m = 0; m < powers; ++m) {
                double a = 0, sign = 1;
                for (int b = 0; b + m < 8; ++b, sign = -sign) a += sign * q_coeffs[b][m] * in[b];
                conv_[m][c] = static_cast<float>(a);
            }
        }
    }

    // For row y: fn(x, A) with A[m] the coefficient of t^m of R's polynomial (see
    // convolve_powers) interpolated at (x, y), for every x.
    // `rows` is scratch of powers * cw floats.
    template <typename Fn>
    void for_row(int y, std::vector<float>& rows, Fn fn) const {
        rows.resize(static_cast<std::size_t>(powers) * cw_);
        const Tap& t = ty_[y];
        for (int b = 0; b < powers; ++b) {
            const float* r0 = conv_[b].data() + static_cast<std::size_t>(t.i0) * cw_;
            const float* r1 = conv_[b].data() + static_cast<std::size_t>(t.i1) * cw_;
            float* o = rows.data() + static_cast<std::size_t>(b) * cw_;
            for (int cx = 0; cx < cw_; ++cx) o[cx] = r0[cx] + t.t * (r1[cx] - r0[cx]);
        }
        std::array<float, powers> v;
        for (int x = 0; x < w_; ++x) {
            const Tap& s = tx_[x];
            for (int b = 0; b < powers; ++b) {
                const float* o = rows.data() + static_cast<std::size_t>(b) * cw_;
                v[b] = o[s.i0] + s.t * (o[s.i1] - o[s.i0]);
            }
            fn(x, v);
        }
    }

  private:
    int w_, h_, f_, cw_, ch_;
    std::vector<double> kx_, ky_;
    std::vector<Tap> tx_, ty_;
    std::vector<int> cell_;
    std::array<Plane, powers> conv_;
};

// sum_y w(x - y) s(u(x) - u(y)) = P(u(x)), Horner on the interpolated coefficients.
inline double contrast_term(double ip, const std::array<float, powers>& a) {
    double r = q_coeffs[0][7];
    for (int m = powers - 1; m >= 0; --m) r = r * ip + a[m];
    return r;
}


// Min-max normalisation to [0, 1] (a constant plane becomes 0), as the paper's code does.
void normalise(std::span<float> p) {
    const auto [lo, hi] = std::minmax_element(p.begin(), p.end());
    const float m = *lo, scale = static_cast<float>(1.0 / (static_cast<double>(*hi) - m + 1e-12));
    for (float& v : p) v = (v - m) * scale;
}

}  // namespace

int ferradans11_factor(double sigma, int width, int height) {
    const int by_kernel =
        static_cast<int>(std::floor(sigma / 16.0));                 // >= 16 coarse pixels per sigma
    const int by_size = std::max(1, std::min(width, height) / 16);  // >= 16 coarse pixels across
    return std::max(1, std::min(by_kernel, by_size));
}

void ferradans11_adaptation(std::span<float> c, int channel_index, float rho) {
    const std::size_t n = c.size();
    if (n == 0) return;
    for (float& v : c) v += 1e-6f;
    double mean = 0;
    for (float v : c) mean += v;
    mean /= static_cast<double>(n);
    Plane sorted(c.begin(), c.end());
    const std::size_t mid = (n - 1) / 2;  // the lower median
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(mid), sorted.end());
    double mu = std::sqrt(mean) * std::sqrt(static_cast<double>(sorted[mid]));
    Plane().swap(sorted);
    const double z = -0.37 * (std::log10(mu) + 4.0 - rho) + 1.9;
    mu *= std::pow(10.0, z);
    // Valeton and van Norren: n = 0.74 over r = 2 decades either side; Weber-Fechner below
    // I_r = 10^r mu with the Fechner fractions of Wyszecki and Stiles (1.85 %, 8.7 % for blue).
    constexpr double n_exp = 0.74, r = 2.0;
    const double log_mu = std::log10(mu), i0 = mu / std::pow(10.0, 1.2), mu_n = std::pow(mu, n_exp);
    const double k = channel_index == 2 ? 100.0 / 8.7 : 100.0 / 1.85;
    const double ir = std::pow(10.0, log_mu + r), ir_n = std::pow(ir, n_exp);
    const double offset = ir_n / (ir_n + mu_n) - k * std::log10(ir + i0);
    for (float& v : c) {
        const double x = v;
        if (x <= ir) {
            v = static_cast<float>(k * std::log10(x + i0) + offset);
        } else {
            const double xn = std::pow(x, n_exp);
            v = static_cast<float>(xn / (xn + mu_n));
        }
    }
    normalise(c);
}

Plane ferradans11_contrast(std::span<const float> u, int width, int height, double sigma) {
    Smoother s(width, height, sigma);
    s.convolve_powers(u);
    Plane r(u.size());
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        std::vector<float> rows;
        for (int y = c.y0; y < c.y1; ++y) {
            const std::size_t base = static_cast<std::size_t>(y) * width;
            s.for_row(y, rows, [&](int x, const std::array<float, powers>& conv) {
                r[base + x] = static_cast<float>(contrast_term(u[base + x], conv));
            });
        }
    });
    return r;
}

Image ferradans11(Image image, const Ferradans11Params& p) {
    const int w = image.width(), h = image.height();
    if (image.empty()) return with_kind(std::move(image), ImageKind::display_linear);
    const std::size_t n = image.pixel_count();
    // Planar channels: u0 (stage 1) and u (the descent).
    std::array<Plane, 3> u0, u;
    for (int ch = 0; ch < 3; ++ch) {
        u0[ch].resize(n);
        for_each_pixel(w, h, [&](std::size_t i) {
            u0[ch][i] = finite_non_negative(image.values()[3 * i + ch]);
        });
        ferradans11_adaptation(u0[ch], ch, p.rho);
        u[ch] = u0[ch];
    }
    std::array<double, 3> mean0;
    for (int ch = 0; ch < 3; ++ch) mean0[ch] = plane_mean(u0[ch], w, h);
    const double sigma = std::min(w, h) / static_cast<double>(p.inv_alpha);
    Smoother smoother(w, h, sigma);
    const double denom = 1.0 + dt * (1.0 + attach);
    for (int it = 0; it < p.max_iterations; ++it) {
        double change = 0;
        for (int ch = 0; ch < 3; ++ch) {
            smoother.convolve_powers(u[ch]);
            const double fixed = attach * mean0[ch];
            float* uc = u[ch].data();
            const float* u0c = u0[ch].data();
            const double total = parallel_reduce_rows(h, w, 0.0, [&](const RowChunk& c) {
                std::vector<float> rows;
                double sum = 0;
                for (int y = c.y0; y < c.y1; ++y) {
                    const std::size_t base = static_cast<std::size_t>(y) * w;
                    // R at x uses the convolutions of the previous iterate and u(x) itself, so the
                    // update can be in place.
                    smoother.for_row(y, rows, [&](int x, const std::array<float, powers>& conv) {
                        const std::size_t i = base + x;
                        const double old = uc[i];
                        const double r = contrast_term(old, conv);
                        const double next =
                            std::clamp((old + dt * (u0c[i] + 0.5 * r + fixed)) / denom, 0.0, 1.0);
                        sum += std::abs(next - old);
                        uc[i] = static_cast<float>(next);
                    });
                }
                return sum;
            }, [](double a, double b) { return a + b; });
            change += total / static_cast<double>(n);
        }
        if (change < stop_change) break;
    }
    for (int ch = 0; ch < 3; ++ch) {
        normalise(u[ch]);
        Plane().swap(u0[ch]);
    }
    // The result is a display (encoded) value; hand it on display-linear.
    for_each_pixel(w, h, [&](std::size_t i) {
        for (int ch = 0; ch < 3; ++ch) image.values()[3 * i + ch] = decode_srgb(u[ch][i]);
    });
    return with_kind(std::move(image), ImageKind::display_linear);
}

}  // namespace hdrtone::tmo
