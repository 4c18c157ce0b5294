// SPDX-License-Identifier: MIT
#include "tmo/luminance_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tmo/color_transfer.hpp"
#include "tmo/splits.hpp"
#include "hdrtone/parallel.hpp"

namespace hdrtone::tmo {

namespace {

// The running partial sums of a LuminanceAccumulator.
struct Partial {
    double log_sum = 0, sum = 0, max = 0;
    double min_pos = std::numeric_limits<double>::infinity();
};

// Folds the row chunks of the width x height luminances lum_at(i), i in row-major order, into
// `total` in chunk order.
template <typename LumAt>
Partial fold(Partial total, int width, int height, double delta, LumAt lum_at) {
    return parallel_reduce_rows(height, width, total, [&](const RowChunk& c) {
        Partial p;
        const std::size_t end = static_cast<std::size_t>(c.y1) * width;
        for (std::size_t i = static_cast<std::size_t>(c.y0) * width; i < end; ++i) {
            const double l = lum_at(i);
            p.log_sum += std::log(delta + l);
            p.sum += l;
            p.max = std::max(p.max, l);
            if (l > 0) p.min_pos = std::min(p.min_pos, l);
        }
        return p;
    }, [](Partial a, const Partial& p) {
        a.log_sum += p.log_sum;
        a.sum += p.sum;
        a.max = std::max(a.max, p.max);
        a.min_pos = std::min(a.min_pos, p.min_pos);
        return a;
    });
}

LuminanceStats stats_of(const Partial& total, double n) {
    LuminanceStats s;
    if (!(n > 0)) return s;
    s.log_average = std::exp(total.log_sum / n);
    s.max = total.max;
    s.min_positive = std::isfinite(total.min_pos) ? total.min_pos : 0.0;
    s.mean = total.sum / n;
    return s;
}

// The luminance of the pixel at rgb with every channel multiplied by `scale` first, as an
// operator that scales the image in place sees it (the same float products).
inline float scaled_luminance(const float* rgb, float scale) {
    const float v[3] = {rgb[0] * scale, rgb[1] * scale, rgb[2] * scale};
    return pixel_luminance(v);
}

class LuminanceGatherer final : public StatsGatherer {
public:
    LuminanceGatherer(double delta, float scale) : delta_(delta), scale_(scale) {}
    void add_rows(const Image& band) override {
        const float* v = band.values().data();
        if (scale_ == 1.0f) {
            total_ = fold(total_, band.width(), band.height(), delta_, [=](std::size_t i) { return pixel_luminance(v + 3 * i); });
        } else {
            total_ = fold(total_, band.width(), band.height(), delta_,
                          [v, s = scale_](std::size_t i) { return scaled_luminance(v + 3 * i, s); });
        }
        n_ += static_cast<double>(band.width()) * band.height();
    }
    std::vector<double> finish() override { return luminance_stats_vector(stats_of(total_, n_)); }

private:
    double delta_;
    float scale_;
    Partial total_;
    double n_ = 0;
};

}  // namespace

LuminanceStats luminance_stats(std::span<const float> lum, int width, int height, double delta) {
    return stats_of(fold(Partial{}, width, height, delta, [&](std::size_t i) { return lum[i]; }),
                  static_cast<double>(width) * height);
}

std::vector<double> luminance_stats_vector(const LuminanceStats& s) {
    return {s.log_average, s.max, s.min_positive, s.mean};
}

LuminanceStats luminance_stats_from(std::span<const double> v) {
    return {.log_average = v[0], .max = v[1], .min_positive = v[2], .mean = v[3]};
}

std::unique_ptr<StatsGatherer> luminance_gatherer(double delta, float scale) {
    return std::make_unique<LuminanceGatherer>(delta, scale);
}

float max_luminance(const Image& image) {
    return parallel_reduce_rows(image.height(), image.width(), 0.0f, [&](const RowChunk& c) {
        float m = 0.0f;
        for (int y = c.y0; y < c.y1; ++y) {
            const float* p = image.row(y).data();
            for (int x = 0; x < image.width(); ++x) m = std::max(m, pixel_luminance(p + 3 * x));
        }
        return m;
    }, [](float a, float b) { return std::max(a, b); });
}

LuminanceStats luminance_stats(const Image& image, double delta) {
    LuminanceGatherer g(delta, 1.0f);
    g.add_rows(image);
    return luminance_stats_from(g.finish());
}

}  // namespace hdrtone::tmo
