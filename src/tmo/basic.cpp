// SPDX-License-Identifier: MIT
// The five operators of the assignment (section 2), per channel.

#include "hdrtone/tmo/basic.hpp"

#include <algorithm>
#include <cmath>

#include "core/map.hpp"
#include "hdrtone/stats.hpp"

namespace hdrtone::tmo {

namespace {

// Non-finite and negative values count as 0 before a power curve.
inline float non_negative(float v) { return v > 0.0f ? v : 0.0f; }

}  // namespace

Image clamp(const Image& image) {
    return map_values(image, [](float v) { return std::min(non_negative(v), 1.0f); });
}

Image equalize(const Image& image, const EqualizeParams& params) {
    const float hi = max_value(image);
    const float lo = params.from_min ? std::max(min_value(image), 0.0f) : 0.0f;
    if (!(hi > lo)) return Image(image.width(), image.height());
    const float range = hi - lo;
    return map_values(image, [=](float v) { return (std::clamp(non_negative(v), lo, hi) - lo) / range; });
}

Image equalize_clamp(const Image& image, const EqualizeClampParams& params) {
    const float value = params.value;
    return map_values(image, [=](float v) { return std::min(non_negative(v), value) / value; });
}

Image gamma(const Image& image, const GammaParams& params) {
    const float hi = max_value(image);
    if (!(hi > 0.0f)) return Image(image.width(), image.height());
    const float inv_gamma = 1.0f / params.gamma;
    return map_values(image, [=](float v) { return std::pow(std::min(non_negative(v), hi) / hi, inv_gamma); });
}

Image clamp_gamma(const Image& image, const ClampGammaParams& params) {
    const float value = params.value;
    const float inv_gamma = 1.0f / params.gamma;
    return map_values(image, [=](float v) { return std::pow(std::min(non_negative(v), value) / value, inv_gamma); });
}

}  // namespace hdrtone::tmo
