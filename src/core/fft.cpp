// SPDX-License-Identifier: MIT
// Mixed-radix Stockham FFT, Bluestein for other lengths, real FFT and DCT-II by FFT (fft.hpp).

#include "core/fft.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "hdrtone/image.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::fft {

namespace {

template <typename T>
std::complex<T> unit(double turns) {  // exp(-2 pi i turns), computed in double
    const double a = -2.0 * std::numbers::pi * turns;
    return {static_cast<T>(std::cos(a)), static_cast<T>(std::sin(a))};
}

// Multiply by -i (forward) or +i (inverse).
template <bool Inv, typename C>
C rot(C z) {
    return Inv ? C(-z.imag(), z.real()) : C(z.imag(), -z.real());
}

template <bool Inv, typename C>
C twiddled(C z, C w) {
    return Inv ? z * std::conj(w) : z * w;
}

// One Stockham stage of radix R: x (n values) -> y, current block length ns.
template <int R, bool Inv, typename T>
void stage(const std::complex<T>* x, std::complex<T>* y, int n, int ns, const std::complex<T>* tw) {
    using C = std::complex<T>;
    const int m = n / R;  // distance between the inputs of one butterfly
    const int blocks = m / ns;
    for (int q = 0; q < blocks; ++q) {
        for (int k = 0; k < ns; ++k) {
            const int j = q * ns + k;
            C v[R];
            v[0] = x[j];
            for (int r = 1; r < R; ++r)
                v[r] = ns > 1 ? twiddled<Inv>(x[j + r * m], tw[k * (R - 1) + r - 1]) : x[j + r * m];
            C* out = y + q * ns * R + k;
            if constexpr (R == 2) {
                out[0] = v[0] + v[1];
                out[ns] = v[0] - v[1];
            } else if constexpr (R == 4) {
                const C a = v[0] + v[2], b = v[0] - v[2], c = v[1] + v[3],
                        d = rot<Inv>(v[1] - v[3]);
                out[0] = a + c;
                out[ns] = b + d;
                out[2 * ns] = a - c;
                out[3 * ns] = b - d;
            } else if constexpr (R == 3) {
                constexpr T s = static_cast<T>(0.86602540378443864676);  // sin(2 pi / 3)
                const C t = v[1] + v[2];
                const C t1 = v[0] - t * T(0.5);
                const C t2 = rot<Inv>((v[1] - v[2]) * s);
                out[0] = v[0] + t;
                out[ns] = t1 + t2;
                out[2 * ns] = t1 - t2;
            } else {  // R == 5
                constexpr T c1 = static_cast<T>(0.30901699437494742410),
                            c2 = static_cast<T>(-0.80901699437494742410);
                constexpr T s1 = static_cast<T>(0.95105651629515357212),
                            s2 = static_cast<T>(0.58778525229247312917);
                const C t1 = v[1] + v[4], t2 = v[1] - v[4], t3 = v[2] + v[3], t4 = v[2] - v[3];
                const C m1 = v[0] + c1 * t1 + c2 * t3, m2 = v[0] + c2 * t1 + c1 * t3;
                const C n1 = rot<Inv>(s1 * t2 + s2 * t4), n2 = rot<Inv>(s2 * t2 - s1 * t4);
                out[0] = v[0] + t1 + t3;
                out[ns] = m1 + n1;
                out[4 * ns] = m1 - n1;
                out[2 * ns] = m2 + n2;
                out[3 * ns] = m2 - n2;
            }
        }
    }
}

std::vector<int> radices(int n) {  // 4s first, then 2, 3, 5; empty when n is not 5-smooth
    std::vector<int> r;
    while (n % 4 == 0) r.push_back(4), n /= 4;
    while (n % 2 == 0) r.push_back(2), n /= 2;
    while (n % 3 == 0) r.push_back(3), n /= 3;
    while (n % 5 == 0) r.push_back(5), n /= 5;
    if (n != 1) r.clear();
    return r;
}

}  // namespace

bool is_smooth(int n) { return n >= 1 && (n == 1 || !radices(n).empty()); }

int next_smooth(int n) {
    int m = std::max(n, 1);
    while (!is_smooth(m)) ++m;
    return m;
}

template <typename T>
Plan<T>::Plan(int n) : n_(n) {
    if (n < 1) throw std::invalid_argument("fft: length must be positive");
    if (n == 1) return;
    const std::vector<int> r = radices(n);
    if (!r.empty()) {
        int ns = 1;
        for (int radix : r) {
            Stage s{radix, ns, {}};
            s.twiddle.resize(static_cast<std::size_t>(ns) * (radix - 1));
            for (int k = 0; k < ns; ++k)
                for (int j = 1; j < radix; ++j)
                    s.twiddle[static_cast<std::size_t>(k) * (radix - 1) + j - 1] =
                        unit<T>(static_cast<double>(j) * k / (static_cast<double>(ns) * radix));
            stages_.push_back(std::move(s));
            ns *= radix;
        }
        return;
    }
    // Bluestein: j k = (j^2 + k^2 - (k - j)^2) / 2, so X[k] = c[k] sum_j (x[j] c[j]) conj(c[k -
    // j]).
    const int m = next_smooth(2 * n - 1);
    inner_ = plan<T>(m);
    chirp_.resize(n);
    for (int j = 0; j < n; ++j) {
        const long long sq = (static_cast<long long>(j) * j) % (2LL * n);  // exact phase, mod 2n
        chirp_[j] = unit<T>(static_cast<double>(sq) / (2.0 * n));
    }
    chirp_fft_.assign(m, Complex(0));
    chirp_fft_[0] = std::conj(chirp_[0]);
    for (int j = 1; j < n; ++j) chirp_fft_[j] = chirp_fft_[m - j] = std::conj(chirp_[j]);
    std::vector<Complex> w(m);
    inner_->stockham(chirp_fft_.data(), w.data(), false);
    for (auto& z : chirp_fft_) z /= static_cast<T>(m);
}

template <typename T>
void Plan<T>::run(Complex* data, std::vector<Complex>& work, bool inverse) const {
    if (n_ == 1) return;
    if (!stages_.empty()) {
        if (work.size() < static_cast<std::size_t>(n_)) work.resize(n_);
        stockham(data, work.data(), inverse);
    } else {
        bluestein(data, work, inverse);
    }
}

template <typename T>
void Plan<T>::stockham(Complex* data, Complex* scratch, bool inverse) const {
    Complex* x = data;
    Complex* y = scratch;
    for (const Stage& s : stages_) {
        const Complex* tw = s.twiddle.data();
        switch (s.radix * 2 + (inverse ? 1 : 0)) {
            case 4:
                stage<2, false>(x, y, n_, s.stride, tw);
                break;
            case 5:
                stage<2, true>(x, y, n_, s.stride, tw);
                break;
            case 6:
                stage<3, false>(x, y, n_, s.stride, tw);
                break;
            case 7:
                stage<3, true>(x, y, n_, s.stride, tw);
                break;
            case 8:
                stage<4, false>(x, y, n_, s.stride, tw);
                break;
            case 9:
                stage<4, true>(x, y, n_, s.stride, tw);
                break;
            case 10:
                stage<5, false>(x, y, n_, s.stride, tw);
                break;
            default:
                stage<5, true>(x, y, n_, s.stride, tw);
                break;
        }
        std::swap(x, y);
    }
    if (x != data) std::copy(x, x + n_, data);
}

template <typename T>
void Plan<T>::bluestein(Complex* data, std::vector<Complex>& work, bool inverse) const {
    const int m = inner_->size();
    if (work.size() < 2 * static_cast<std::size_t>(m)) work.resize(2 * static_cast<std::size_t>(m));
    Complex* a = work.data();
    // The inverse transform is conj(forward(conj(x))).
    for (int j = 0; j < n_; ++j) a[j] = (inverse ? std::conj(data[j]) : data[j]) * chirp_[j];
    std::fill(a + n_, a + m, Complex(0));
    inner_->stockham(a, a + m, false);
    for (int k = 0; k < m; ++k) a[k] *= chirp_fft_[k];
    inner_->stockham(a, a + m, true);
    for (int k = 0; k < n_; ++k) {
        const Complex z = a[k] * chirp_[k];
        data[k] = inverse ? std::conj(z) : z;
    }
}

template <typename T>
std::shared_ptr<const Plan<T>> plan(int n) {
    static std::mutex mutex;
    static std::map<int, std::shared_ptr<const Plan<T>>> cache;
    {
        std::lock_guard lock(mutex);
        if (auto it = cache.find(n); it != cache.end()) return it->second;
    }
    // Built outside the lock: a Bluestein plan asks for its inner plan. Two threads racing on
    // the same length build equal plans; the first stored wins.
    auto p = std::make_shared<const Plan<T>>(n);
    std::lock_guard lock(mutex);
    return cache.emplace(n, std::move(p)).first->second;
}

// Even n: the n real values as n / 2 complex ones z[k] = x[2k] + i x[2k + 1], one FFT of n / 2,
// then E[k] = (Z[k] + conj Z[m - k]) / 2, O[k] = (Z[k] - conj Z[m - k]) / 2i (the transforms of
// the even and odd samples) and X[k] = E[k] + exp(-2 pi i k / n) O[k]. Odd n: a complex FFT.
template <typename T>
void real_forward(std::span<const T> in, std::span<std::complex<T>> out) {
    using C = std::complex<T>;
    const int n = static_cast<int>(in.size());
    std::vector<C> work;
    if (n % 2 != 0) {
        std::vector<C> z(in.begin(), in.end());
        plan<T>(n)->forward(z.data(), work);
        std::copy(z.begin(), z.begin() + (n / 2 + 1), out.begin());
        return;
    }
    const int m = n / 2;
    std::vector<C> z(m);
    for (int k = 0; k < m; ++k) z[k] = {in[2 * k], in[2 * k + 1]};
    plan<T>(m)->forward(z.data(), work);
    for (int k = 0; k <= m; ++k) {
        const C zk = z[k % m], zr = std::conj(z[(m - k) % m]);
        const C e = (zk + zr) * T(0.5);
        const C o = (zk - zr) * C(0, T(-0.5));  // / 2i
        out[k] = e + unit<T>(static_cast<double>(k) / n) * o;
    }
}

// The inverse of the above: E[k] = (X[k] + conj X[m - k]) / 2, O[k] = (X[k] - conj X[m - k])
// exp(2 pi i k / n) / 2, z = IDFT_m(E + i O) = m (x_even + i x_odd); times 2 for the unscaled n x.
template <typename T>
void real_inverse(std::span<const std::complex<T>> in, std::span<T> out) {
    using C = std::complex<T>;
    const int n = static_cast<int>(out.size());
    std::vector<C> work;
    if (n % 2 != 0) {
        std::vector<C> z(n);
        for (int k = 0; k <= n / 2; ++k) z[k] = in[k];
        for (int k = n / 2 + 1; k < n; ++k) z[k] = std::conj(in[n - k]);
        plan<T>(n)->inverse(z.data(), work);
        for (int j = 0; j < n; ++j) out[j] = z[j].real();
        return;
    }
    const int m = n / 2;
    std::vector<C> z(m);
    for (int k = 0; k < m; ++k) {
        const C xk = in[k], xr = std::conj(in[m - k]);
        const C e = (xk + xr) * T(0.5);
        const C o = (xk - xr) * std::conj(unit<T>(static_cast<double>(k) / n)) * T(0.5);
        z[k] = e + C(-o.imag(), o.real());  // e + i o
    }
    plan<T>(m)->inverse(z.data(), work);
    for (int k = 0; k < m; ++k) {
        out[2 * k] = 2 * z[k].real();
        out[2 * k + 1] = 2 * z[k].imag();
    }
}

namespace {

// Makhoul's DCT-II of up to two real lines a and b (b may be null) of length n, through one
// complex FFT: v = (x[0], x[2], ..., x[3], x[1]), X[k] = Re(exp(-i pi k / 2n) V[k]).
template <typename T>
struct DctLines {
    explicit DctLines(int n) : n(n), p(plan<T>(n)), shift(n) {
        for (int k = 0; k < n; ++k) shift[k] = unit<T>(k / (4.0 * n));  // exp(-i pi k / 2n)
    }
    void forward(T* a, T* b) {
        z.resize(n);
        for (int k = 0; 2 * k < n; ++k) z[k] = {a[2 * k], b ? b[2 * k] : T(0)};
        for (int k = 0; 2 * k + 1 < n; ++k) z[n - 1 - k] = {a[2 * k + 1], b ? b[2 * k + 1] : T(0)};
        p->forward(z.data(), work);
        for (int k = 0; k < n; ++k) {
            const std::complex<T> zk = z[k], zr = std::conj(z[(n - k) % n]);
            const std::complex<T> va = (zk + zr) * T(0.5);
            a[k] = (va * shift[k]).real();
            if (b)
                b[k] = (std::complex<T>(zk.imag() - zr.imag(), zr.real() - zk.real()) * T(0.5) *
                        shift[k])
                           .real();
        }
    }
    // V[k] = exp(i pi k / 2n) (X[k] - i X[n - k]) (X[n] = 0); v = IDFT(V) / n.
    void inverse(T* a, T* b) {
        z.resize(n);
        const T scale = T(1) / static_cast<T>(n);
        for (int k = 0; k < n; ++k) {
            const std::complex<T> c = std::conj(shift[k]) * scale;
            const std::complex<T> va = c * std::complex<T>(a[k], k ? -a[n - k] : T(0));
            const std::complex<T> vb =
                b ? c * std::complex<T>(b[k], k ? -b[n - k] : T(0)) : std::complex<T>(0);
            z[k] = va + std::complex<T>(-vb.imag(), vb.real());  // va + i vb
        }
        p->inverse(z.data(), work);
        for (int k = 0; 2 * k < n; ++k) {
            a[2 * k] = z[k].real();
            if (b) b[2 * k] = z[k].imag();
        }
        for (int k = 0; 2 * k + 1 < n; ++k) {
            a[2 * k + 1] = z[n - 1 - k].real();
            if (b) b[2 * k + 1] = z[n - 1 - k].imag();
        }
    }
    int n;
    std::shared_ptr<const Plan<T>> p;
    std::vector<std::complex<T>> shift, z, work;
};

// About 4 chunks per thread at most; each chunk owns its buffers.
int chunk_count(int lines) { return std::max(1, std::min(lines, 64)); }

}  // namespace

template <typename T>
void dct2(std::span<T> line) {
    DctLines<T> d(static_cast<int>(line.size()));
    d.forward(line.data(), nullptr);
}

template <typename T>
void idct2(std::span<T> line) {
    DctLines<T> d(static_cast<int>(line.size()));
    d.inverse(line.data(), nullptr);
}

template <typename T>
void dct2_rows(std::span<T> plane, int width, int height, bool inverse) {
    const int pairs = (height + 1) / 2;
    const int chunks = chunk_count(pairs);
    parallel_for(chunks, [&](int c) {
        DctLines<T> d(width);
        const int p0 = static_cast<int>(static_cast<long long>(pairs) * c / chunks);
        const int p1 = static_cast<int>(static_cast<long long>(pairs) * (c + 1) / chunks);
        for (int p = p0; p < p1; ++p) {
            T* a = plane.data() + static_cast<std::size_t>(2 * p) * width;
            T* b = 2 * p + 1 < height ? a + width : nullptr;
            if (inverse)
                d.inverse(a, b);
            else
                d.forward(a, b);
        }
    });
}

template <typename T>
void transpose(std::span<const T> in, int width, int height, std::span<T> out) {
    constexpr int block = 32;
    const int row_blocks = (height + block - 1) / block;
    parallel_for(chunk_count(row_blocks), [&](int c) {
        const int chunks = chunk_count(row_blocks);
        const int b0 = static_cast<int>(static_cast<long long>(row_blocks) * c / chunks);
        const int b1 = static_cast<int>(static_cast<long long>(row_blocks) * (c + 1) / chunks);
        for (int by = b0 * block; by < std::min(height, b1 * block); by += block)
            for (int bx = 0; bx < width; bx += block)
                for (int y = by; y < std::min(height, by + block); ++y)
                    for (int x = bx; x < std::min(width, bx + block); ++x)
                        out[static_cast<std::size_t>(x) * height + y] =
                            in[static_cast<std::size_t>(y) * width + x];
    });
}

namespace {

// The DCT along y of every column, 16 adjacent columns at a time: each row contributes one
// 64-byte run per block, the block is transformed as 16 contiguous lines (stride padded so the
// lines do not alias in the cache), then written back. No transposed copy of the plane.
template <typename T>
void dct2_columns(std::span<T> plane, int width, int height, bool inverse) {
    constexpr int block = 16;
    const int blocks = (width + block - 1) / block;
    const std::size_t stride = static_cast<std::size_t>(height) + 16;
    const int chunks = chunk_count(blocks);
    parallel_for(chunks, [&](int c) {
        DctLines<T> d(height);
        std::vector<T> buf(stride * block);
        const int b0 = static_cast<int>(static_cast<long long>(blocks) * c / chunks);
        const int b1 = static_cast<int>(static_cast<long long>(blocks) * (c + 1) / chunks);
        for (int b = b0; b < b1; ++b) {
            const int x0 = b * block, n = std::min(block, width - x0);
            for (int y = 0; y < height; ++y) {
                const T* row = plane.data() + static_cast<std::size_t>(y) * width + x0;
                for (int i = 0; i < n; ++i) buf[i * stride + y] = row[i];
            }
            for (int i = 0; i < n; i += 2) {
                T* a = buf.data() + i * stride;
                T* bb = i + 1 < n ? a + stride : nullptr;
                if (inverse)
                    d.inverse(a, bb);
                else
                    d.forward(a, bb);
            }
            for (int y = 0; y < height; ++y) {
                T* row = plane.data() + static_cast<std::size_t>(y) * width + x0;
                for (int i = 0; i < n; ++i) row[i] = buf[i * stride + y];
            }
        }
    });
}

template <typename T>
void dct_2d(std::span<T> plane, int width, int height, bool inverse) {
    dct2_rows(plane, width, height, inverse);
    dct2_columns(plane, width, height, inverse);
}

}  // namespace

template <typename T>
void dct2_2d(std::span<T> plane, int width, int height) {
    dct_2d(plane, width, height, false);
}
template <typename T>
void idct2_2d(std::span<T> plane, int width, int height) {
    dct_2d(plane, width, height, true);
}

template <typename T>
void fft_2d(std::span<std::complex<T>> data, int width, int height, bool inverse) {
    using C = std::complex<T>;
    auto lines = [&](std::span<C> d, int w, int h) {
        const int chunks = chunk_count(h);
        parallel_for(chunks, [&](int c) {
            const auto p = plan<T>(w);
            std::vector<C> work;
            const int y0 = static_cast<int>(static_cast<long long>(h) * c / chunks);
            const int y1 = static_cast<int>(static_cast<long long>(h) * (c + 1) / chunks);
            for (int y = y0; y < y1; ++y) {
                C* row = d.data() + static_cast<std::size_t>(y) * w;
                if (inverse)
                    p->inverse(row, work);
                else
                    p->forward(row, work);
            }
        });
    };
    lines(data, width, height);
    std::vector<C, hdrtone::detail::DefaultInitAllocator<C>> t(data.size());
    transpose<C>(data, width, height, t);
    lines(t, height, width);
    transpose<C>(t, height, width, data);
}

#define HDRTONE_FFT_INSTANTIATE(T)                                                       \
    template class Plan<T>;                                                              \
    template std::shared_ptr<const Plan<T>> plan<T>(int);                                \
    template void real_forward<T>(std::span<const T>, std::span<std::complex<T>>);       \
    template void real_inverse<T>(std::span<const std::complex<T>>, std::span<T>);       \
    template void dct2<T>(std::span<T>);                                                 \
    template void idct2<T>(std::span<T>);                                                \
    template void dct2_rows<T>(std::span<T>, int, int, bool);                            \
    template void dct2_2d<T>(std::span<T>, int, int);                                    \
    template void idct2_2d<T>(std::span<T>, int, int);                                   \
    template void fft_2d<T>(std::span<std::complex<T>>, int, int, bool);                 \
    template void transpose<T>(std::span<const T>, int, int, std::span<T>);              \
    template void transpose<std::complex<T>>(std::span<const std::complex<T>>, int, int, \
                                             std::span<std::complex<T>>);

HDRTONE_FFT_INSTANTIATE(float)
HDRTONE_FFT_INSTANTIATE(double)

#undef HDRTONE_FFT_INSTANTIATE

}  // namespace hdrtone::fft
