// SPDX-License-Identifier: MIT
#include "core/gaussian.hpp"

#include <algorithm>
#include <cmath>

#include "hdrtone/parallel.hpp"

namespace hdrtone {

namespace {

// Deriche 1993: the Gaussian fitted as a sum of two damped cosines and sines,
//   h(n) = (a0 cos(w0 n/s) + a1 sin(w0 n/s)) e^(-b0 n/s) + (c0 cos(w1 n/s) + c1 sin(w1 n/s)) e^(-b1 n/s),
// run as a causal and an anticausal fourth-order recursion whose outputs are added.
struct Recursive {
    double n[4];  // causal numerator n00..n33
    double m[4];  // anticausal numerator m11..m44
    double d[4];  // common denominator d11..d44
    double causal_gain, anticausal_gain;  // responses to a constant 1 (steady states)
    double scale;                         // 1 / total gain, so the filter preserves the mean
};

Recursive recursive_coefficients(double sigma) {
    constexpr double a0 = 1.680, a1 = 3.735, b0 = 1.783, b1 = 1.723;
    constexpr double w0 = 0.6318, w1 = 1.997, c0 = -0.6803, c1 = -0.2598;
    const double e0 = std::exp(-b0 / sigma), e1 = std::exp(-b1 / sigma);
    const double cw0 = std::cos(w0 / sigma), sw0 = std::sin(w0 / sigma);
    const double cw1 = std::cos(w1 / sigma), sw1 = std::sin(w1 / sigma);
    Recursive r{};
    r.n[0] = a0 + c0;
    r.n[1] = e1 * (c1 * sw1 - (c0 + 2 * a0) * cw1) + e0 * (a1 * sw0 - (2 * c0 + a0) * cw0);
    r.n[2] = 2 * e0 * e1 * ((a0 + c0) * cw1 * cw0 - a1 * cw1 * sw0 - c1 * cw0 * sw1) + c0 * e0 * e0 + a0 * e1 * e1;
    r.n[3] = e1 * e0 * e0 * (c1 * sw1 - c0 * cw1) + e0 * e1 * e1 * (a1 * sw0 - a0 * cw0);
    r.d[0] = -2 * e1 * cw1 - 2 * e0 * cw0;
    r.d[1] = 4 * cw1 * cw0 * e0 * e1 + e1 * e1 + e0 * e0;
    r.d[2] = -2 * cw0 * e0 * e1 * e1 - 2 * cw1 * e1 * e0 * e0;
    r.d[3] = e0 * e0 * e1 * e1;
    for (int i = 0; i < 3; ++i) r.m[i] = r.n[i + 1] - r.d[i] * r.n[0];
    r.m[3] = -r.d[3] * r.n[0];
    const double den = 1 + r.d[0] + r.d[1] + r.d[2] + r.d[3];
    r.causal_gain = (r.n[0] + r.n[1] + r.n[2] + r.n[3]) / den;
    r.anticausal_gain = (r.m[0] + r.m[1] + r.m[2] + r.m[3]) / den;
    r.scale = 1.0 / (r.causal_gain + r.anticausal_gain);
    return r;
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
    explicit LineFilter(double sigma) {
        if (sigma >= recursive_sigma_min) {
            rec_ = recursive_coefficients(sigma);
            // Mirrored padding of 6 sigma: the Gaussian is below 1e-7 of its peak beyond it.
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
        x_.resize(total);
        y_.resize(total);
        for (int i = 0; i < total; ++i) x_[i] = in[mirror_index(static_cast<long>(i) - pad_, n)];
        const Recursive& r = rec_;
        // Causal pass; before the padded line the input is its first value, in steady state.
        double xp[4], yp[4];  // x(i-1..i-4) / y(i-1..i-4)
        for (int k = 0; k < 4; ++k) xp[k] = x_[0], yp[k] = x_[0] * r.causal_gain;
        for (int i = 0; i < total; ++i) {
            const double x0 = x_[i];
            const double y0 = r.n[0] * x0 + r.n[1] * xp[0] + r.n[2] * xp[1] + r.n[3] * xp[2] -
                              r.d[0] * yp[0] - r.d[1] * yp[1] - r.d[2] * yp[2] - r.d[3] * yp[3];
            y_[i] = y0;
            xp[3] = xp[2]; xp[2] = xp[1]; xp[1] = xp[0]; xp[0] = x0;
            yp[3] = yp[2]; yp[2] = yp[1]; yp[1] = yp[0]; yp[0] = y0;
        }
        // Anticausal pass (x(i+1..i+4), y(i+1..i+4)), added to the causal one.
        for (int k = 0; k < 4; ++k) xp[k] = x_[total - 1], yp[k] = x_[total - 1] * r.anticausal_gain;
        for (int i = total - 1; i >= 0; --i) {
            const double y0 = r.m[0] * xp[0] + r.m[1] * xp[1] + r.m[2] * xp[2] + r.m[3] * xp[3] -
                              r.d[0] * yp[0] - r.d[1] * yp[1] - r.d[2] * yp[2] - r.d[3] * yp[3];
            xp[3] = xp[2]; xp[2] = xp[1]; xp[1] = xp[0]; xp[0] = x_[i];
            yp[3] = yp[2]; yp[2] = yp[1]; yp[1] = yp[0]; yp[0] = y0;
            y_[i] += y0;
        }
        for (int x = 0; x < n; ++x) out[x] = static_cast<float>(y_[x + pad_] * r.scale);
    }

    Recursive rec_{};
    int pad_ = 0;
    std::vector<float> kernel_;
    std::vector<double> x_, y_;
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

void gaussian_blur(std::span<const float> plane, int width, int height, double sigma,
                   std::vector<float>& out, std::vector<float>& scratch) {
    out.resize(plane.size());
    if (!(sigma > 0.0) || plane.empty()) {
        std::copy(plane.begin(), plane.end(), out.begin());
        return;
    }
    scratch.resize(plane.size());
    blur_rows(plane.data(), scratch.data(), width, height, sigma);
    transpose(scratch.data(), out.data(), width, height);
    blur_rows(out.data(), scratch.data(), height, width, sigma);
    transpose(scratch.data(), out.data(), height, width);
}

std::vector<float> gaussian_blur(std::span<const float> plane, int width, int height, double sigma) {
    std::vector<float> out, scratch;
    gaussian_blur(plane, width, height, sigma, out, scratch);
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
