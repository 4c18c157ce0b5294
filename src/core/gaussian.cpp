// SPDX-License-Identifier: MIT
#include "core/gaussian.hpp"

#include <algorithm>
#include <cmath>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

// Young & van Vliet 1995: coefficients of the recursive filter for a given sigma.
struct Recursive {
    double B, b1, b2, b3;  // b1..b3 already divided by b0
};

Recursive recursive_coefficients(double sigma) {
    // eq. 11b: q as a function of sigma (two branches, from the paper's fit).
    const double q = sigma >= 2.5 ? 0.98711 * sigma - 0.96330
                                  : 3.97156 - 4.14554 * std::sqrt(1.0 - 0.26891 * sigma);
    const double q2 = q * q, q3 = q2 * q;
    // eq. 8c
    const double b0 = 1.57825 + 2.44413 * q + 1.4281 * q2 + 0.422205 * q3;
    const double b1 = 2.44413 * q + 2.85619 * q2 + 1.26661 * q3;
    const double b2 = -(1.4281 * q2 + 1.26661 * q3);
    const double b3 = 0.422205 * q3;
    return {1.0 - (b1 + b2 + b3) / b0, b1 / b0, b2 / b0, b3 / b0};
}

std::vector<float> sampled_kernel(double sigma) {
    const int radius = std::max(1, static_cast<int>(std::ceil(4.0 * sigma)));
    std::vector<float> k(2 * radius + 1);
    double sum = 0;
    std::vector<double> w(k.size());
    for (int i = -radius; i <= radius; ++i) sum += w[i + radius] = std::exp(-0.5 * i * i / (sigma * sigma));
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<float>(w[i] / sum);
    return k;
}

// A line filter with its scratch space, one per chunk of rows.
class LineFilter {
public:
    explicit LineFilter(double sigma) : sigma_(sigma) {
        if (sigma >= recursive_sigma_min) {
            rec_ = recursive_coefficients(sigma);
            // The recursive impulse response is below 1e-7 of its peak past ~6 sigma.
            pad_ = static_cast<int>(std::ceil(6.0 * sigma)) + 4;
        } else {
            kernel_ = sampled_kernel(sigma);
        }
    }

    void run(const float* in, float* out, int n) {
        if (kernel_.empty()) run_recursive(in, out, n); else run_direct(in, out, n);
    }

private:
    void run_direct(const float* in, float* out, int n) const {
        const int r = static_cast<int>(kernel_.size() / 2);
        for (int x = 0; x < n; ++x) {
            float sum = 0.0f;
            if (x >= r && x + r < n) {
                for (int k = -r; k <= r; ++k) sum += kernel_[k + r] * in[x + k];
            } else {
                for (int k = -r; k <= r; ++k) sum += kernel_[k + r] * in[mirror_index(x + k, n)];
            }
            out[x] = sum;
        }
    }

    void run_recursive(const float* in, float* out, int n) {
        const int total = n + 2 * pad_;
        buf_.resize(total);
        for (int i = 0; i < total; ++i) buf_[i] = in[mirror_index(static_cast<long>(i) - pad_, n)];
        const auto [B, b1, b2, b3] = rec_;
        // eq. 9a, forward; the state before the padded line is its first value (steady state).
        double w1 = buf_[0], w2 = w1, w3 = w1;
        for (int i = 0; i < total; ++i) {
            const double w0 = B * buf_[i] + b1 * w1 + b2 * w2 + b3 * w3;
            buf_[i] = w0;
            w3 = w2; w2 = w1; w1 = w0;
        }
        // eq. 9b, backward.
        double y1 = buf_[total - 1], y2 = y1, y3 = y1;
        for (int i = total - 1; i >= 0; --i) {
            const double y0 = B * buf_[i] + b1 * y1 + b2 * y2 + b3 * y3;
            buf_[i] = y0;
            y3 = y2; y2 = y1; y1 = y0;
        }
        for (int x = 0; x < n; ++x) out[x] = static_cast<float>(buf_[x + pad_]);
    }

    double sigma_;
    Recursive rec_{};
    int pad_ = 0;
    std::vector<float> kernel_;
    std::vector<double> buf_;
};

// Filters every row of a width x height plane.
void blur_rows(const float* in, float* out, int width, int height, double sigma) {
    parallel_for_rows(height, width, [&](const RowChunk& c) {
        LineFilter f(sigma);
        for (int y = c.y0; y < c.y1; ++y) {
            const std::size_t off = static_cast<std::size_t>(y) * width;
            f.run(in + off, out + off, width);
        }
    });
}

void transpose(const float* in, float* out, int width, int height) {
    constexpr int tile = 32;
    parallel_for_rows(width, height, [&](const RowChunk& c) {  // rows of the output
        for (int x0 = c.y0; x0 < c.y1; x0 += tile) {
            for (int y0 = 0; y0 < height; y0 += tile) {
                const int x1 = std::min(c.y1, x0 + tile), y1 = std::min(height, y0 + tile);
                for (int x = x0; x < x1; ++x)
                    for (int y = y0; y < y1; ++y)
                        out[static_cast<std::size_t>(x) * height + y] = in[static_cast<std::size_t>(y) * width + x];
            }
        }
    });
}

}  // namespace

std::vector<float> gaussian_blur(std::span<const float> plane, int width, int height, double sigma) {
    std::vector<float> out(plane.begin(), plane.end());
    if (!(sigma > 0.0) || plane.empty()) return out;
    std::vector<float> tmp(plane.size());
    blur_rows(plane.data(), tmp.data(), width, height, sigma);
    transpose(tmp.data(), out.data(), width, height);
    blur_rows(out.data(), tmp.data(), height, width, sigma);
    transpose(tmp.data(), out.data(), height, width);
    return out;
}

std::vector<float> gaussian_blur_line(std::span<const float> line, double sigma) {
    std::vector<float> out(line.begin(), line.end());
    if (!(sigma > 0.0) || line.empty()) return out;
    LineFilter f(sigma);
    f.run(line.data(), out.data(), static_cast<int>(line.size()));
    return out;
}

}  // namespace hdrtone
