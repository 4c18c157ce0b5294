// SPDX-License-Identifier: MIT
// The FFT against a naive O(n^2) DFT in long double for many lengths (smooth, prime, and mixed),
// inverse round trips, the real FFT, DCT-II and its inverse against the direct formulas, the
// 2-D helpers against 1-D transforms, and thread-count independence.

#include "core/fft.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "hdrtone/parallel.hpp"

namespace hdrtone::fft {
namespace {

using CD = std::complex<double>;

std::vector<CD> random_signal(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<CD> x(n);
    for (auto& z : x) z = {u(rng), u(rng)};
    return x;
}

std::vector<CD> naive_dft(const std::vector<CD>& x, bool inverse) {
    const int n = static_cast<int>(x.size());
    std::vector<CD> out(n);
    std::vector<std::complex<long double>> w(n);  // exp(-+2 pi i m / n), each in long double
    for (int m = 0; m < n; ++m) {
        const long double a = (inverse ? 2 : -2) * std::numbers::pi_v<long double> * m / n;
        w[m] = {std::cos(a), std::sin(a)};
    }
    for (int k = 0; k < n; ++k) {
        std::complex<long double> s = 0;
        for (int j = 0; j < n; ++j) {
            const long long jk = (static_cast<long long>(j) * k) % n;  // exact phase
            s += std::complex<long double>(x[j].real(), x[j].imag()) * w[jk];
        }
        out[k] = {static_cast<double>(s.real()), static_cast<double>(s.imag())};
    }
    return out;
}

// max |a - b| / max |b|
double rel_error(const std::vector<CD>& a, const std::vector<CD>& b) {
    double e = 0, m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        e = std::max(e, std::abs(a[i] - b[i]));
        m = std::max(m, std::abs(b[i]));
    }
    return e / std::max(m, 1e-300);
}

std::vector<int> test_lengths() {
    std::vector<int> n;
    for (int i = 1; i <= 64; ++i) n.push_back(i);
    for (int i : {97, 101, 127, 128, 210, 243, 256, 625, 1000, 1021, 1024, 2047, 2310, 4096})
        n.push_back(i);
    return n;
}

TEST(Fft, MatchesNaiveDftInDouble) {
    for (int n : test_lengths()) {
        const auto x = random_signal(n, static_cast<unsigned>(n));
        for (bool inverse : {false, true}) {
            const auto ref = naive_dft(x, inverse);
            auto y = x;
            std::vector<CD> work;
            if (inverse)
                plan<double>(n)->inverse(y.data(), work);
            else
                plan<double>(n)->forward(y.data(), work);
            const double err = rel_error(y, ref);
            EXPECT_LT(err, 1e-12 * (1 + std::log2(n)))
                << "n = " << n << (inverse ? " inverse" : " forward")
                << (is_smooth(n) ? " (Stockham)" : " (Bluestein)");
        }
    }
}

TEST(Fft, FloatIsWithinSinglePrecision) {
    for (int n : {7, 60, 64, 97, 1000, 1024, 2047, 4096}) {
        const auto x = random_signal(n, 7u + n);
        const auto ref = naive_dft(x, false);
        std::vector<std::complex<float>> y(n), work;
        for (int i = 0; i < n; ++i) y[i] = std::complex<float>(x[i]);
        plan<float>(n)->forward(y.data(), work);
        std::vector<CD> yd(y.begin(), y.end());
        EXPECT_LT(rel_error(yd, ref), 2e-6 * (1 + std::log2(n))) << "n = " << n;
    }
}

TEST(Fft, InverseRoundTrip) {
    for (int n : {1, 2, 3, 17, 89, 360, 2047, 4096, 8191, 10000}) {
        const auto x = random_signal(n, 99u + n);
        auto y = x;
        std::vector<CD> work;
        const auto p = plan<double>(n);
        p->forward(y.data(), work);
        p->inverse(y.data(), work);
        for (auto& z : y) z /= n;
        EXPECT_LT(rel_error(y, x), 1e-12) << "n = " << n;
    }
}

TEST(Fft, PlansAreCachedPerLength) {
    EXPECT_EQ(plan<float>(1000).get(), plan<float>(1000).get());
    EXPECT_NE(plan<float>(1000).get(), plan<float>(1001).get());
    EXPECT_EQ(next_smooth(2047 * 2 - 1), 4096);
    EXPECT_TRUE(is_smooth(3000));
    EXPECT_FALSE(is_smooth(2047));
}

TEST(Fft, RealForwardAndInverse) {
    for (int n : {1, 2, 4, 5, 6, 16, 31, 100, 194, 2046, 2047, 4096}) {
        const auto xc = random_signal(n, 3u * n);
        std::vector<double> x(n);
        std::vector<CD> xr(n);
        for (int i = 0; i < n; ++i) x[i] = xc[i].real(), xr[i] = x[i];
        const auto ref = naive_dft(xr, false);
        std::vector<CD> bins(n / 2 + 1);
        real_forward<double>(x, bins);
        for (int k = 0; k <= n / 2; ++k)
            EXPECT_LT(std::abs(bins[k] - ref[k]), 1e-11 * n) << n << " bin " << k;
        std::vector<double> back(n);
        real_inverse<double>(bins, back);
        for (int i = 0; i < n; ++i) EXPECT_NEAR(back[i] / n, x[i], 1e-12) << n << " at " << i;
    }
}

std::vector<double> direct_dct2(const std::vector<double>& x) {
    const int n = static_cast<int>(x.size());
    std::vector<double> out(n);
    for (int k = 0; k < n; ++k) {
        long double s = 0;
        for (int j = 0; j < n; ++j)
            s += x[j] * std::cos(std::numbers::pi_v<long double> * k * (2 * j + 1) / (2.0L * n));
        out[k] = static_cast<double>(s);
    }
    return out;
}

// DCT-III with the inverse's scale: x[j] = (2/n) (X[0] / 2 + sum_k X[k] cos(pi k (2j + 1) / 2n)).
std::vector<double> direct_idct2(const std::vector<double>& c) {
    const int n = static_cast<int>(c.size());
    std::vector<double> out(n);
    for (int j = 0; j < n; ++j) {
        long double s = c[0] / 2.0L;
        for (int k = 1; k < n; ++k)
            s += c[k] * std::cos(std::numbers::pi_v<long double> * k * (2 * j + 1) / (2.0L * n));
        out[j] = static_cast<double>(2 * s / n);
    }
    return out;
}

TEST(Dct, Dct2AndInverseMatchDirectFormulas) {
    for (int n : {1, 2, 3, 4, 5, 7, 8, 13, 16, 31, 64, 100, 127, 1000, 2047}) {
        const auto xc = random_signal(n, 11u * n);
        std::vector<double> x(n);
        for (int i = 0; i < n; ++i) x[i] = xc[i].real();
        const auto ref = direct_dct2(x);
        auto y = x;
        dct2<double>(y);
        double scale = 0;
        for (double v : ref) scale = std::max(scale, std::abs(v));
        for (int k = 0; k < n; ++k)
            ASSERT_NEAR(y[k], ref[k], 1e-12 * scale * (1 + std::log2(n))) << n << " k " << k;
        const auto inv_ref = direct_idct2(x);
        auto z = x;
        idct2<double>(z);
        for (int k = 0; k < n; ++k)
            ASSERT_NEAR(z[k], inv_ref[k], 1e-12 * (1 + std::log2(n))) << n << " j " << k;
        idct2<double>(y);
        for (int k = 0; k < n; ++k) ASSERT_NEAR(y[k], x[k], 1e-12) << n << " round trip " << k;
    }
}

TEST(Dct, RowsPairsAndOddCountMatchSingleLines) {
    // Rows are transformed two at a time (real and imaginary parts): both members of a pair,
    // and the odd last row, must equal the single-line transform.
    const int w = 37, h = 5;
    std::vector<double> plane(w * h);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3, 3);
    for (auto& v : plane) v = u(rng);
    auto rows = plane;
    dct2_rows<double>(rows, w, h, false);
    for (int y = 0; y < h; ++y) {
        std::vector<double> line(plane.begin() + y * w, plane.begin() + (y + 1) * w);
        const auto ref = direct_dct2(line);
        for (int x = 0; x < w; ++x)
            ASSERT_NEAR(rows[y * w + x], ref[x], 1e-11) << "row " << y << " x " << x;
    }
}

TEST(Dct, TwoDimensionalIsSeparableAndInvertible) {
    const int w = 24, h = 15;
    std::vector<double> plane(w * h);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    for (auto& v : plane) v = u(rng);
    auto t = plane;
    dct2_2d<double>(t, w, h);
    // The direct 2-D DCT-II at a few coefficients.
    for (auto [kx, ky] : {std::pair{0, 0}, {3, 7}, {23, 14}, {11, 1}}) {
        long double s = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                s += plane[y * w + x] *
                     std::cos(std::numbers::pi_v<long double> * kx * (2 * x + 1) / (2.0L * w)) *
                     std::cos(std::numbers::pi_v<long double> * ky * (2 * y + 1) / (2.0L * h));
        EXPECT_NEAR(t[ky * w + kx], static_cast<double>(s), 1e-11) << kx << "," << ky;
    }
    idct2_2d<double>(t, w, h);
    for (int i = 0; i < w * h; ++i) ASSERT_NEAR(t[i], plane[i], 1e-13);
}

TEST(Fft, TwoDimensionalMatchesRowsThenColumns) {
    const int w = 12, h = 10;
    auto data = random_signal(w * h, 21);
    auto ref = data;
    for (int y = 0; y < h; ++y) {
        std::vector<CD> row(ref.begin() + y * w, ref.begin() + (y + 1) * w);
        row = naive_dft(row, false);
        std::copy(row.begin(), row.end(), ref.begin() + y * w);
    }
    for (int x = 0; x < w; ++x) {
        std::vector<CD> col(h);
        for (int y = 0; y < h; ++y) col[y] = ref[y * w + x];
        col = naive_dft(col, false);
        for (int y = 0; y < h; ++y) ref[y * w + x] = col[y];
    }
    fft_2d<double>(data, w, h, false);
    EXPECT_LT(rel_error(data, ref), 1e-13);
}

TEST(Fft, IdenticalAtOneAndFourThreads) {
    const int w = 300, h = 211;
    std::vector<float> plane(w * h);
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(-1, 1);
    for (auto& v : plane) v = u(rng);
    auto a = plane, b = plane;
    set_thread_limit(1);
    dct2_2d<float>(a, w, h);
    set_thread_limit(4);
    dct2_2d<float>(b, w, h);
    set_thread_limit(0);
    EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace hdrtone::fft
