// SPDX-License-Identifier: MIT
// Neumann Poisson solve by DCT-II (poisson.hpp).

#include "core/poisson.hpp"

#include <cmath>
#include <numbers>

#include "core/fft.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone {

template <typename T>
void solve_poisson_neumann(std::span<T> f, int width, int height) {
    if (width <= 0 || height <= 0) return;
    fft::dct2_2d<T>(f, width, height);
    // Eigenvalues per axis, in double.
    auto eig = [](int n) {
        std::vector<double> e(n);
        for (int k = 0; k < n; ++k) {
            const double s = std::sin(std::numbers::pi * k / (2.0 * n));
            e[k] = -4.0 * s * s;
        }
        return e;
    };
    const std::vector<double> ex = eig(width), ey = eig(height);
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            T* row = f.data() + static_cast<std::size_t>(y) * width;
            for (int x = 0; x < width; ++x) {
                const double l = ex[x] + ey[y];
                // The DC coefficient is the mean of f times W H: removing it makes f
                // compatible, and setting it to 0 gives the zero-mean solution.
                row[x] = (x == 0 && y == 0) ? T(0) : static_cast<T>(row[x] / l);
            }
        }
    });
    fft::idct2_2d<T>(f, width, height);
}

template void solve_poisson_neumann<float>(std::span<float>, int, int);
template void solve_poisson_neumann<double>(std::span<double>, int, int);

std::vector<double> neumann_laplacian(std::span<const float> u, int width, int height) {
    std::vector<double> out(u.size());
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        for (int y = c.y0; y < c.y1; ++y) {
            for (int x = 0; x < width; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * width + x;
                const double v = u[i];
                double s = 0;
                if (x > 0) s += u[i - 1] - v;
                if (x + 1 < width) s += u[i + 1] - v;
                if (y > 0) s += u[i - width] - v;
                if (y + 1 < height) s += u[i + width] - v;
                out[i] = s;
            }
        }
    });
    return out;
}

double poisson_residual(std::span<const float> u, std::span<const float> f, int width, int height) {
    const std::vector<double> lap = neumann_laplacian(u, width, height);
    double mean = 0;
    for (float v : f) mean += v;
    mean /= static_cast<double>(f.size());
    double num = 0, den = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
        const double g = f[i] - mean;
        num += (lap[i] - g) * (lap[i] - g);
        den += g * g;
    }
    if (den == 0) return num == 0 ? 0.0 : INFINITY;
    return std::sqrt(num / den);
}

}  // namespace hdrtone
