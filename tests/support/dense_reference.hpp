// SPDX-License-Identifier: MIT
#pragma once
// Straightforward reference pieces shared by the tests of ashikhmin02, lischinski06 and
// core/grid_pcg: a box-downscaled luminance plane of a real image, and a dense Cholesky solve.

#include <cmath>
#include <cstddef>
#include <vector>

#include "hdrtone/image.hpp"
#include "tmo/color_transfer.hpp"

namespace hdrtone::test {

// The luminance of `img` averaged over factor x factor blocks (w x h of them).
inline std::vector<float> downscaled_luminance(const Image& img, int factor, int& w, int& h) {
    w = img.width() / factor;
    h = img.height() / factor;
    std::vector<float> lum(static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            for (int j = 0; j < factor; ++j)
                for (int i = 0; i < factor; ++i)
                    s += pixel_luminance(img.at(x * factor + i, y * factor + j).data());
            lum[static_cast<std::size_t>(y) * w + x] = static_cast<float>(s / (factor * factor));
        }
    return lum;
}

// Solves m x = b for a dense symmetric positive definite n x n matrix (row-major) by
// Cholesky, m = L L^T; `pivots_ok` is false when a pivot is not positive.
inline std::vector<double> cholesky_solve(std::vector<double> m, std::vector<double> b,
                                          bool* pivots_ok = nullptr) {
    const std::size_t n = b.size();
    if (pivots_ok) *pivots_ok = true;
    for (std::size_t j = 0; j < n; ++j) {
        double d = m[j * n + j];
        for (std::size_t k = 0; k < j; ++k) d -= m[j * n + k] * m[j * n + k];
        if (!(d > 0) && pivots_ok) *pivots_ok = false;
        m[j * n + j] = std::sqrt(d);
        for (std::size_t i = j + 1; i < n; ++i) {
            double s = m[i * n + j];
            for (std::size_t k = 0; k < j; ++k) s -= m[i * n + k] * m[j * n + k];
            m[i * n + j] = s / m[j * n + j];
        }
    }
    for (std::size_t i = 0; i < n; ++i) {  // L y = b
        for (std::size_t k = 0; k < i; ++k) b[i] -= m[i * n + k] * b[k];
        b[i] /= m[i * n + i];
    }
    for (std::size_t i = n; i-- > 0;) {  // L^T x = y
        for (std::size_t k = i + 1; k < n; ++k) b[i] -= m[k * n + i] * b[k];
        b[i] /= m[i * n + i];
    }
    return b;
}

}  // namespace hdrtone::test
