// SPDX-License-Identifier: MIT
// The five operators of the assignment (section 2), per channel.

#include "hdrtone/tmo/basic.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/map.hpp"
#include "hdrtone/stats.hpp"
#include "tmo/operator_decl.hpp"
#include "tmo/splits.hpp"

namespace hdrtone::tmo {

namespace {

// NaN and negative values count as 0; +inf stays and is clamped by each curve.
inline float non_negative(float v) { return v > 0.0f ? v : 0.0f; }

}  // namespace

Image clamp(Image image) {
    return with_kind(map_values(std::move(image), [](float v) { return std::min(non_negative(v), 1.0f); }), ImageKind::display_encoded);
}

namespace {

// {max, min}: the largest and smallest finite channel values (max_value, min_value) of the
// bands, combined (min and max do not depend on the order).
class ValueRangeGatherer final : public StatsGatherer {
public:
    void add_rows(const Image& band) override {
        if (band.empty()) return;
        const float hi = max_value(band), lo = min_value(band);
        hi_ = any_ ? std::max(hi_, hi) : hi;
        lo_ = any_ ? std::min(lo_, lo) : lo;
        any_ = true;
    }
    std::vector<double> finish() override { return {hi_, lo_}; }

private:
    float hi_ = 0.0f, lo_ = 0.0f;
    bool any_ = false;
};

void equalize_rows(Image& image, float hi, float lo) {
    if (!(hi > lo)) {
        map_values_in_place(image, [](float) { return 0.0f; });
        return;
    }
    const float range = hi - lo;
    map_values_in_place(image, [=](float v) { return (std::clamp(non_negative(v), lo, hi) - lo) / range; });
    image.set_kind(ImageKind::display_encoded);
}

void gamma_rows(Image& image, float hi, const GammaParams& params) {
    if (!(hi > 0.0f)) {
        map_values_in_place(image, [](float) { return 0.0f; });
        return;
    }
    const float inv_gamma = 1.0f / params.gamma;
    map_values_in_place(image, [=](float v) { return std::pow(std::min(non_negative(v), hi) / hi, inv_gamma); });
    image.set_kind(ImageKind::display_encoded);
}

}  // namespace

std::unique_ptr<StatsGatherer> value_range_gatherer() { return std::make_unique<ValueRangeGatherer>(); }

std::unique_ptr<RowMapper> equalize_mapper(std::span<const double> stats, const EqualizeParams& params) {
    const float hi = static_cast<float>(stats[0]);
    const float lo = params.from_min ? non_negative(static_cast<float>(stats[1])) : 0.0f;
    return row_mapper([=](Image& band) { equalize_rows(band, hi, lo); });
}

std::unique_ptr<RowMapper> gamma_mapper(std::span<const double> stats, const GammaParams& params) {
    const float hi = static_cast<float>(stats[0]);
    return row_mapper([=](Image& band) { gamma_rows(band, hi, params); });
}

Image equalize(Image image, const EqualizeParams& params) {
    return map_with_stats(std::move(image), value_range_gatherer(),
                          [&](std::span<const double> s) { return equalize_mapper(s, params); });
}

Image equalize_clamp(Image image, const EqualizeClampParams& params) {
    const float value = params.value;
    return with_kind(map_values(std::move(image), [=](float v) { return std::min(non_negative(v), value) / value; }), ImageKind::display_encoded);
}

Image gamma(Image image, const GammaParams& params) {
    return map_with_stats(std::move(image), value_range_gatherer(),
                          [&](std::span<const double> s) { return gamma_mapper(s, params); });
}

Image clamp_gamma(Image image, const ClampGammaParams& params) {
    const float value = params.value;
    const float inv_gamma = 1.0f / params.gamma;
    return with_kind(map_values(std::move(image), [=](float v) { return std::pow(std::min(non_negative(v), value) / value, inv_gamma); }), ImageKind::display_encoded);
}

}  // namespace hdrtone::tmo
