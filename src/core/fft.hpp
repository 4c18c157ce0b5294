// SPDX-License-Identifier: MIT
#pragma once
// Internal: discrete Fourier and cosine transforms of any length, in float or double.
//
// Complex DFT X[k] = sum_j x[j] exp(-2 pi i j k / n) (forward; the inverse uses +i and is not
// scaled, so inverse(forward(x)) = n x). Lengths whose prime factors are 2, 3 and 5 run as a
// Stockham autosort FFT with radix-4, 2, 3 and 5 stages (Stockham; see C. Van Loan,
// "Computational Frameworks for the Fast Fourier Transform", SIAM 1992, section 1.7); any other
// length by Bluestein's chirp z-transform (L. Bluestein, IEEE Trans. Audio Electroacoust. 18(4),
// 1970): x[j] w^(j^2/2) convolved with w^(-j^2/2) by a 5-smooth FFT of length >= 2n - 1.
// Twiddles are computed in double whatever T is. Plans are cached per length (plan<T>(n)).
//
// DCT-II X[k] = sum_n x[n] cos(pi k (2n + 1) / (2N)) and its exact inverse, by one complex FFT of
// length N (J. Makhoul, "A fast cosine transform in one and two dimensions", IEEE Trans. ASSP
// 28(1), 1980: the even samples forward, the odd ones reversed), two real lines per complex
// transform. All 2-D helpers are deterministic: every line is transformed independently, so the
// result does not depend on the thread count.

#include <complex>
#include <memory>
#include <span>
#include <vector>

namespace hdrtone::fft {

template <typename T>
class Plan {
  public:
    using Complex = std::complex<T>;
    explicit Plan(int n);  // n >= 1
    int size() const { return n_; }
    // In-place transform of n values; `work` is resized as needed and can be reused.
    void forward(Complex* data, std::vector<Complex>& work) const { run(data, work, false); }
    void inverse(Complex* data, std::vector<Complex>& work) const { run(data, work, true); }

  private:
    struct Stage {
        int radix, stride;             // stride = Ns, the product of the radices before this stage
        std::vector<Complex> twiddle;  // (radix - 1) per k < stride, forward sign
    };
    void run(Complex* data, std::vector<Complex>& work, bool inverse) const;
    void stockham(Complex* data, Complex* scratch, bool inverse) const;
    void bluestein(Complex* data, std::vector<Complex>& work, bool inverse) const;

    int n_;
    std::vector<Stage> stages_;  // empty when Bluestein is used
    // Bluestein: chirp c[j] = exp(-i pi j^2 / n), the transformed conjugate chirp / m, the plan.
    std::vector<Complex> chirp_, chirp_fft_;
    std::shared_ptr<const Plan<T>> inner_;
};

// The cached plan for length n (thread-safe; plans are immutable).
template <typename T>
std::shared_ptr<const Plan<T>> plan(int n);

// True when n has no prime factor above 5 (the fast Stockham path).
bool is_smooth(int n);
// The smallest 5-smooth number >= n.
int next_smooth(int n);

// Real-input forward DFT of n values: the n / 2 + 1 non-redundant bins. Even n runs as one
// complex FFT of n / 2 (even and odd samples packed as real and imaginary parts).
template <typename T>
void real_forward(std::span<const T> in, std::span<std::complex<T>> out);
// Its inverse (unscaled: real_inverse(real_forward(x)) = n x); `in` has n / 2 + 1 bins.
template <typename T>
void real_inverse(std::span<const std::complex<T>> in, std::span<T> out);

// DCT-II of one line, and its exact inverse (idct2(dct2(x)) = x).
template <typename T>
void dct2(std::span<T> line);
template <typename T>
void idct2(std::span<T> line);

// The same on every row of a row-major width x height plane (in parallel), and on both axes.
template <typename T>
void dct2_rows(std::span<T> plane, int width, int height, bool inverse);
template <typename T>
void dct2_2d(std::span<T> plane, int width, int height);  // DCT-II along x, then along y
template <typename T>
void idct2_2d(std::span<T> plane, int width, int height);  // the exact inverse of dct2_2d

// Complex 2-D DFT of a row-major width x height array, in place (inverse unscaled).
template <typename T>
void fft_2d(std::span<std::complex<T>> data, int width, int height, bool inverse);

// out(x, y) = in(y, x): `out` becomes height x width (row-major). Blocked, in parallel.
template <typename T>
void transpose(std::span<const T> in, int width, int height, std::span<T> out);

}  // namespace hdrtone::fft
