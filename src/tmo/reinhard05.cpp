// SPDX-License-Identifier: MIT
// Reinhard & Devlin 2005, photoreceptor-inspired dynamic range reduction (operators.md
// section 2.4).

#include "hdrtone/tmo/reinhard05.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hdrtone/color.hpp"
#include "tmo/color_transfer.hpp"
#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/luminance_stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

constexpr double log_delta = 2.3e-5;  // offset of the log-average in the reference code

}  // namespace

namespace {

using Sums = std::array<double, 3>;
using Range = std::array<float, 2>;  // the smallest and largest response

// Stats: the luminance statistics (luminance_stats_vector), the channel means, then the
// response range.
constexpr std::size_t mean_at = 4, range_at = 7;

// The model fixed by the first pass's statistics.
struct Model {
    float m;
    double f, c, l;
    std::array<double, 3> global;  // The global part of I_a per channel
};

Model model(std::span<const double> stats, const Reinhard05Params& p) {
    const LuminanceStats ls = luminance_stats_from(stats);
    // Key k = (ln L_max - L_log) / (ln L_max - ln L_min), contrast m = 0.3 + 0.7 k^1.4.
    // L_min is the smallest positive luminance (a zero would make k = 0).
    double m = p.contrast ? *p.contrast : 0.3;
    if (!p.contrast && ls.max > 0.0 && ls.min_positive < ls.max) {
        const double ln_max = std::log(ls.max), ln_min = std::log(ls.min_positive);
        const double k = std::clamp((ln_max - std::log(ls.log_average)) / (ln_max - ln_min), 0.0, 1.0);
        m = 0.3 + 0.7 * std::pow(k, 1.4);
    }
    Model md{.m = static_cast<float>(m), .f = std::exp(-static_cast<double>(p.brightness)), .c = p.chromatic,
             .l = p.light, .global = {}};
    for (int ch = 0; ch < 3; ++ch) md.global[ch] = md.c * stats[mean_at + ch] + (1.0 - md.c) * ls.mean;
    return md;
}

// Adaptation I_a = l (c C + (1 - c) L) + (1 - l) I_global; response C / (C + (f I_a)^m), of
// the rows of `in` into `out` (the same rows, or a scratch copy), with their range. Per row:
// the values (f I_a) first, then their m-th powers in one array pass (fast_math.hpp, within
// 0.55 ulp of pow in double), then the responses.
Range respond(const Image& in, Image& out, const Model& md) {
    const int w = in.width();
    constexpr float inf = std::numeric_limits<float>::infinity();
    return parallel_reduce_rows(in.height(), w, Range{inf, -inf}, [&](const RowChunk& rc) {
        float lo = inf, hi = -inf;
        std::vector<float> adapted(3 * static_cast<std::size_t>(w));
        for (int y = rc.y0; y < rc.y1; ++y) {
            const float* px = in.row(y).data();
            float* dst = out.row(y).data();
            for (int x = 0; x < w; ++x) {
                const double lx = pixel_luminance(px + 3 * x);
                for (int ch = 0; ch < 3; ++ch) {
                    const double col = finite_non_negative(px[3 * x + ch]);
                    const double ia = md.l * (md.c * col + (1.0 - md.c) * lx) + (1.0 - md.l) * md.global[ch];
                    adapted[3 * x + ch] = static_cast<float>(md.f * ia);
                }
            }
            fast_pow_in_place(adapted, md.m);
            for (int i = 0; i < 3 * w; ++i) {
                const float col = finite_non_negative(px[i]);
                const float rf = col > 0.0f ? static_cast<float>(col / (static_cast<double>(col) + adapted[i])) : 0.0f;
                dst[i] = rf;
                lo = std::min(lo, rf);
                hi = std::max(hi, rf);
            }
        }
        return Range{lo, hi};
    }, [](Range a, const Range& b) { return Range{std::min(a[0], b[0]), std::max(a[1], b[1])}; });
}

class Reinhard05Gatherer final : public StatsGatherer {
public:
    explicit Reinhard05Gatherer(const Reinhard05Params& p) : params_(p), luminance_(luminance_gatherer(log_delta)) {}

    void add_rows(const Image& band) override {
        const int w = band.width();
        if (pass_ == 0) {
            luminance_->add_rows(band);
            // Channel sums, deterministic per-chunk partials.
            sums_ = parallel_reduce_rows(band.height(), w, sums_, [&](const RowChunk& c) {
                Sums sum{};
                for (int y = c.y0; y < c.y1; ++y) {
                    const float* px = band.row(y).data();
                    for (int x = 0; x < 3 * w; ++x) sum[x % 3] += finite_non_negative(px[x]);
                }
                return sum;
            }, [](Sums a, const Sums& b) {
                for (int ch = 0; ch < 3; ++ch) a[ch] += b[ch];
                return a;
            });
            pixels_ += static_cast<double>(w) * band.height();
            return;
        }
        if (scratch_.width() != w || scratch_.height() != band.height())
            scratch_ = Image(w, band.height(), Image::Uninitialized{});
        const Range r = respond(band, scratch_, model_);
        range_ = {std::min(range_[0], r[0]), std::max(range_[1], r[1])};
    }

    bool next_pass() override {
        if (pass_ > 0) return false;
        stats_ = luminance_->finish();
        for (double s : sums_) stats_.push_back(s / pixels_);
        model_ = model(stats_, params_);
        pass_ = 1;
        return true;
    }

    std::vector<double> finish() override {
        std::vector<double> s = stats_;
        s.push_back(range_[0]);
        s.push_back(range_[1]);
        return s;
    }

private:
    Reinhard05Params params_;
    std::unique_ptr<StatsGatherer> luminance_;
    Sums sums_{};
    double pixels_ = 0;
    int pass_ = 0;
    std::vector<double> stats_;
    Model model_{};
    Image scratch_;
    Range range_{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
};

}  // namespace

std::unique_ptr<StatsGatherer> reinhard05_gatherer(const Reinhard05Params& params) {
    return std::make_unique<Reinhard05Gatherer>(params);
}

std::unique_ptr<RowMapper> reinhard05_mapper(std::span<const double> stats, const Reinhard05Params& params) {
    const Model md = model(stats, params);
    const float lo = static_cast<float>(stats[range_at]), hi = static_cast<float>(stats[range_at + 1]);
    return row_mapper([=](Image& band) {
        respond(band, band, md);
        // Normalise the responses of all three channels together to [0, 1].
        if (!(hi > lo)) return;
        const float inv = 1.0f / (hi - lo);
        map_values_in_place(band, [=](float v) { return std::clamp((v - lo) * inv, 0.0f, 1.0f); });
        band.set_kind(ImageKind::display_encoded);
    });
}

Image reinhard05(Image image, const Reinhard05Params& p) {
    if (image.pixel_count() == 0) return image;
    return map_with_stats(std::move(image), reinhard05_gatherer(p),
                          [&](std::span<const double> s) { return reinhard05_mapper(s, p); });
}

}  // namespace hdrtone::tmo
