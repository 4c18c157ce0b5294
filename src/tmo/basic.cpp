// SPDX-License-Identifier: MIT
// The five operators of the assignment (section 2), per channel.

#include "hdrtone/tmo/basic.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/map.hpp"
#include "hdrtone/stats.hpp"

namespace hdrtone::tmo {

namespace {

// NaN and negative values count as 0; +inf stays and is clamped by each curve.
inline float non_negative(float v) { return v > 0.0f ? v : 0.0f; }

}  // namespace

Image clamp(Image image) {
    return with_kind(map_values(std::move(image), [](float v) { return std::min(non_negative(v), 1.0f); }), ImageKind::display_encoded);
}

Image equalize(Image image, const EqualizeParams& params) {
    const float hi = max_value(image);
    const float lo = params.from_min ? non_negative(min_value(image)) : 0.0f;
    if (!(hi > lo)) return map_values(std::move(image), [](float) { return 0.0f; });
    const float range = hi - lo;
    return with_kind(map_values(std::move(image), [=](float v) { return (std::clamp(non_negative(v), lo, hi) - lo) / range; }), ImageKind::display_encoded);
}

Image equalize_clamp(Image image, const EqualizeClampParams& params) {
    const float value = params.value;
    return with_kind(map_values(std::move(image), [=](float v) { return std::min(non_negative(v), value) / value; }), ImageKind::display_encoded);
}

Image gamma(Image image, const GammaParams& params) {
    const float hi = max_value(image);
    if (!(hi > 0.0f)) return map_values(std::move(image), [](float) { return 0.0f; });
    const float inv_gamma = 1.0f / params.gamma;
    return with_kind(map_values(std::move(image), [=](float v) { return std::pow(std::min(non_negative(v), hi) / hi, inv_gamma); }), ImageKind::display_encoded);
}

Image clamp_gamma(Image image, const ClampGammaParams& params) {
    const float value = params.value;
    const float inv_gamma = 1.0f / params.gamma;
    return with_kind(map_values(std::move(image), [=](float v) { return std::pow(std::min(non_negative(v), value) / value, inv_gamma); }), ImageKind::display_encoded);
}

}  // namespace hdrtone::tmo
