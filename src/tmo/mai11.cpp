// SPDX-License-Identifier: MIT
// Mai et al. 2011, the MSE-optimal tone curve for a histogram (operators.md section 2.11).

#include "hdrtone/tmo/mai11.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <bit>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "core/fast_math.hpp"
#include "core/map.hpp"
#include "hdrtone/parallel.hpp"
#include "tmo/color_transfer.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

// Bins per decade (1 / Mai11Curve::delta) and, in float, bins per octave.
constexpr double bins_per_decade = 10.0;
constexpr float bins_per_octave = static_cast<float>(0.30102999566398119521 * bins_per_decade);
constexpr float bins_below_one = static_cast<float>(-Mai11Curve::log_min * bins_per_decade);

// The position in bins of log10 x for x at or above Mai11Curve::floor_value (pfstmo's floor:
// zeros and the darkest values share the bin of 1e-5), in float; fast_log2 of a positive
// normal x without its selects for zero, infinity and subnormals, which keeps the loops over
// it vectorisable. The histogram and the curve both use it, so a value is mapped through the
// bin it was counted in.
inline float floored_position(float x) {
    const fast_math_detail::Split xs = fast_math_detail::split_normal(x);
    return (static_cast<float>(xs.e) + fast_math_detail::log2_mantissa(xs.m)) * bins_per_octave + bins_below_one;
}
inline float floored(float v) { return v > Mai11Curve::floor_value ? v : Mai11Curve::floor_value; }  // NaN too

// finite_non_negative(v) floored at Mai11Curve::floor_value, on the bits as signed integers
// (one comparison each way, which vectorises): NaN, infinities, negative values and anything
// below the floor give the floor.
inline float finite_floored(float v) {
    const std::int32_t bits = std::bit_cast<std::int32_t>(v);
    const bool keep = bits > std::bit_cast<std::int32_t>(Mai11Curve::floor_value) && bits < 0x7f800000;
    return keep ? v : Mai11Curve::floor_value;
}

// The position of a floored value clamped to the curve's nodes, [0, bins]; and the curve
// there, interpolated between the nodes, without branches.
inline float node_position(float x) {
    const float t = floored_position(x);
    constexpr float last = static_cast<float>(Mai11Curve::bins);
    return t > 0.0f ? (t < last ? t : last) : 0.0f;
}
inline float interpolate(const float* nodes, float t) {
    const int i = std::min(static_cast<int>(t), Mai11Curve::bins - 1);
    const float f = t - static_cast<float>(i);
    return nodes[i] + (nodes[i + 1] - nodes[i]) * f;
}

using Histogram = std::array<double, Mai11Curve::bins>;

Histogram histogram_of(const Image& image) {
    const int w = image.width();
    return parallel_reduce_rows(
        image.height(), w, Histogram{},
        [&](const RowChunk& c) {
            Histogram h{};
            for (int y = c.y0; y < c.y1; ++y) {
                const float* px = image.row(y).data();
                for (int x = 0; x < w; ++x) {
                    const float t = floored_position(floored(pixel_luminance(px + 3 * x)));
                    if (t >= 0.0f && t < static_cast<float>(Mai11Curve::bins)) h[static_cast<int>(t)] += 1;
                }
            }
            return h;
        },
        [](Histogram a, const Histogram& b) {
            for (int k = 0; k < Mai11Curve::bins; ++k) a[k] += b[k];
            return a;
        });
}

// The histogram over bands of rows: whole counts, exact in double in any order.
class HistogramGatherer final : public StatsGatherer {
public:
    void add_rows(const Image& band) override {
        const Histogram h = histogram_of(band);
        for (int k = 0; k < Mai11Curve::bins; ++k) total_[k] += h[k];
    }
    std::vector<double> finish() override { return {total_.begin(), total_.end()}; }

private:
    Histogram total_{};
};

}  // namespace

float Mai11Curve::operator()(float value) const {
    return std::isnan(value) ? nodes.front() : interpolate(nodes.data(), node_position(floored(value)));
}

Mai11Curve mai11_curve(const std::vector<double>& counts) {
    // Eq. 17: with p_k the probability of bin k, the slope minimising the expected squared
    // error of the quantised curve is p_k^(1/3) / (delta sum_j p_j^(1/3)); the curve's rise
    // over bin k is s_k delta, so the rises sum to 1. (pfstmo accumulates the rise of bin k at
    // node k instead of k + 1, which moves its curve one bin, 0.1 decade, to the left.)
    Mai11Curve curve;
    curve.nodes.assign(Mai11Curve::bins + 1, 0.0f);
    double total = 0;
    for (double c : counts) total += c;
    std::array<double, Mai11Curve::bins> rise{};
    double sum = 0;
    for (int k = 0; k < Mai11Curve::bins; ++k) {
        const double p = total > 0 ? counts[k] / total : 1.0 / Mai11Curve::bins;
        rise[k] = std::cbrt(p);
        sum += rise[k];
    }
    double v = 0;
    for (int k = 0; k < Mai11Curve::bins; ++k) {
        v += rise[k] / sum;
        curve.nodes[k + 1] = static_cast<float>(std::min(v, 1.0));
    }
    curve.nodes.back() = 1.0f;
    return curve;
}

std::vector<double> mai11_histogram(const Image& image) {
    const Histogram h = histogram_of(image);
    return {h.begin(), h.end()};
}

std::unique_ptr<StatsGatherer> mai11_gatherer() { return std::make_unique<HistogramGatherer>(); }

std::unique_ptr<RowMapper> mai11_mapper(std::span<const double> stats) {
    return row_mapper([curve = mai11_curve(std::vector<double>(stats.begin(), stats.end()))](Image& band) {
        // Per channel (the paper's and pfstmo's choice: the 8-bit stream is the codec's base layer).
        // Three loops over each row: the first two vectorise (four values per SSE2 vector; GCC
        // 12 does not if-convert them as one loop), the table look-ups do not.
        const float* nodes = curve.nodes.data();
        map_rows_in_place(band, [nodes](std::span<float> row) {
            for (float& v : row) v = finite_floored(v);
            for (float& v : row) v = node_position(v);
            for (float& v : row) v = interpolate(nodes, v);
        });
    });
}

Image mai11(Image image, const Mai11Params&) {
    image = map_with_stats(std::move(image), mai11_gatherer(), [](std::span<const double> s) { return mai11_mapper(s); });
    return with_kind(std::move(image), ImageKind::display_encoded);
}

}  // namespace hdrtone::tmo
